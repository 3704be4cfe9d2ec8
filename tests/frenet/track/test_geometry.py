"""Designed track geometry against closed forms.

Tolerances: positions are exact up to quadrature and rounding, checked to 1e-9 m over
1 km (the requirement is 1 mm); angles and unit vectors to 1e-12.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import quad
from scipy.special import fresnel

from frenet.errors import DataError
from frenet.track import Section, Track

G = 9.80665


def test_clothoid_closes_on_fresnel_integrals_over_1_km() -> None:
    length, radius = 1000.0, 200.0
    track = Track([Section("spiral", length, "left", radius_m=radius)])
    s = np.linspace(0.0, length, 4001)
    state = track.evaluate(s)
    # x + iy = ∫ exp(i a u²/2) du, a = 1/(R L): x = C(k s)/k, y = S(k s)/k, k = sqrt(a/π).
    k = np.sqrt(1.0 / (radius * length) / np.pi)
    fresnel_s, fresnel_c = fresnel(k * s)
    error = np.hypot(state.position[:, 0] - fresnel_c / k, state.position[:, 1] - fresnel_s / k)
    assert error.max() < 1e-9
    assert state.heading_rad[-1] == pytest.approx(length / (2 * radius), rel=1e-14)
    assert state.curvature_1pm[-1] == pytest.approx(1 / radius, rel=1e-14)


def test_circle_closes_on_the_exact_arc_over_1_km() -> None:
    radius = 150.0
    track = Track([Section("curve", 1000.0, "right", radius_m=radius)], start_heading_rad=0.3)
    s = np.linspace(0.0, 1000.0, 2001)
    state = track.evaluate(s)
    heading = 0.3 - s / radius
    x = radius * (np.sin(0.3) - np.sin(heading))
    y = radius * (np.cos(heading) - np.cos(0.3))
    assert np.hypot(state.position[:, 0] - x, state.position[:, 1] - y).max() < 1e-9
    np.testing.assert_allclose(state.heading_rad, heading, atol=1e-12)
    np.testing.assert_allclose(state.curvature_1pm, -1 / radius, rtol=1e-14)


def test_spiral_between_two_curves_matches_adaptive_quadrature() -> None:
    # Compound spiral from R = 300 m left to R = 120 m right: heading quadratic in s.
    track = Track(
        [
            Section("curve", 50.0, "left", radius_m=300.0),
            Section("spiral", 400.0, "right", radius_m=120.0),
        ]
    )
    k0, k1 = 1 / 300.0, -1 / 120.0

    def heading(u: float) -> float:
        return 50.0 / 300.0 + k0 * u + (k1 - k0) * u * u / 800.0

    end = track.evaluate(450.0).position[0]
    start = track.evaluate(50.0).position[0]
    dx = quad(lambda u: np.cos(heading(u)), 0.0, 400.0, epsabs=1e-13, limit=200)[0]
    dy = quad(lambda u: np.sin(heading(u)), 0.0, 400.0, epsabs=1e-13, limit=200)[0]
    assert np.hypot(end[0] - start[0] - dx, end[1] - start[1] - dy) < 1e-9


def test_seed_300m_layout(seed: Track) -> None:
    assert seed.length == 300.0
    assert [section.kind for section in seed.sections] == [
        "tangent",
        "spiral",
        "curve",
        "spiral",
        "tangent",
    ]
    assert seed.section_labels == ("0:tangent", "1:spiral", "2:curve", "3:spiral", "4:tangent")
    np.testing.assert_array_equal(seed.section_starts_m, [0.0, 30.0, 90.0, 180.0, 240.0])
    assert seed.gauge_m == 1.435
    curve = seed.evaluate(np.linspace(90.0, 180.0, 91))
    radius = 1 / curve.curvature_1pm
    np.testing.assert_allclose(radius, 582.0, atol=0.2)
    h = curve.superelevation_m
    np.testing.assert_allclose(h, 0.0762, rtol=1e-15)
    np.testing.assert_allclose(curve.bank_rad, np.arctan(0.0762 / 1.435), rtol=1e-15)
    balance = np.sqrt(G * radius * h / seed.gauge_m)
    np.testing.assert_allclose(balance, 17.4, atol=0.05)
    assert list(np.unique(curve.label)) == ["2:curve", "3:spiral"]  # 180 m starts the spiral


def test_seed_300m_ramps_and_labels(seed: Track) -> None:
    state = seed.evaluate([0.0, 29.999, 60.0, 135.0, 210.0, 270.0, 300.0])
    np.testing.assert_allclose(
        state.curvature_1pm, [0, 0, 0.5 / 582, 1 / 582, 0.5 / 582, 0, 0], atol=1e-15
    )
    np.testing.assert_allclose(
        state.superelevation_m, [0, 0, 0.0381, 0.0762, 0.0381, 0, 0], atol=1e-15
    )
    assert list(state.label) == [
        "0:tangent",
        "0:tangent",
        "1:spiral",
        "2:curve",
        "3:spiral",
        "4:tangent",
        "4:tangent",
    ]
    # Total heading change: half of each spiral plus the curve.
    assert state.heading_rad[-1] == pytest.approx((30.0 + 90.0 + 30.0) / 582.0, rel=1e-14)


def test_curvature_is_continuous_at_the_joints(seed: Track) -> None:
    ds = 0.01
    s = np.arange(0.0, 300.0 + ds / 2, ds)
    kappa = seed.evaluate(s).curvature_1pm
    slope = (1 / 582.0) / 60.0  # steepest curvature change, in the spirals
    assert np.abs(np.diff(kappa)).max() <= slope * ds * (1 + 1e-9)
    # The heading (integral of κ) is smooth too: its second difference stays below slope ds².
    heading = seed.evaluate(s).heading_rad
    assert np.abs(np.diff(heading, 2)).max() <= slope * ds * ds * (1 + 1e-6)


def test_frame_is_orthonormal_and_right_handed(seed: Track) -> None:
    state = seed.evaluate(np.linspace(0.0, 300.0, 601))
    frame = np.stack([state.tangent, state.lateral, state.up], axis=2)
    np.testing.assert_allclose(
        frame.transpose(0, 2, 1) @ frame, np.broadcast_to(np.eye(3), frame.shape), atol=1e-12
    )
    np.testing.assert_allclose(np.cross(state.tangent, state.lateral), state.up, atol=1e-12)
    np.testing.assert_allclose(
        state.tangent,
        state.dposition_ds / np.linalg.norm(state.dposition_ds, axis=1)[:, None],
        atol=1e-15,
    )


def test_bank_sign_follows_the_frenet_convention(seed: Track) -> None:
    # Left curve: right rail raised, left side lower -> L points down, U leans left, φ_t > 0.
    curve = seed.evaluate([135.0])
    bank = np.arctan(0.0762 / 1.435)
    assert curve.bank_rad[0] == pytest.approx(bank, rel=1e-15)
    assert curve.lateral[0, 2] == pytest.approx(-np.sin(bank), rel=1e-12)
    assert curve.up[0, 2] == pytest.approx(np.cos(bank), rel=1e-12)
    horizontal_left = np.array([-np.sin(curve.heading_rad[0]), np.cos(curve.heading_rad[0]), 0.0])
    assert curve.up[0] @ horizontal_left == pytest.approx(np.sin(bank), rel=1e-12)
    mirrored = Track(
        [
            Section("tangent", 30.0),
            Section("spiral", 60.0, "right", radius_m=582.0, superelevation_m=0.0762),
            Section("curve", 90.0, "right", radius_m=582.0, superelevation_m=0.0762),
        ],
        cant_reference_m=1.435,
        cant_rule="tangent",  # the seed's convention, as seed-300m
    ).evaluate([135.0])
    assert mirrored.curvature_1pm[0] == pytest.approx(-1 / 582.0)
    assert mirrored.bank_rad[0] == pytest.approx(-bank, rel=1e-15)
    assert mirrored.superelevation_m[0] == pytest.approx(-0.0762)
    assert mirrored.lateral[0, 2] == pytest.approx(np.sin(bank), rel=1e-12)
    np.testing.assert_allclose(mirrored.position[0] * [1, -1, 1], curve.position[0], atol=1e-12)


def test_low_rail_pivot_lifts_the_centreline_by_half_the_superelevation(seed: Track) -> None:
    s = np.array([10.0, 60.0, 135.0, 210.0, 280.0])
    z = seed.evaluate(s).position[:, 2]
    np.testing.assert_allclose(z, [0.0, 0.0381 / 2, 0.0762 / 2, 0.0381 / 2, 0.0], atol=1e-15)
    centred = Track(
        seed.sections, pivot="centreline", cant_reference_m=1.435, cant_rule="tangent"
    ).evaluate(s)
    np.testing.assert_allclose(centred.position[:, 2], 0.0, atol=1e-15)
    np.testing.assert_allclose(centred.bank_rad, seed.evaluate(s).bank_rad, rtol=1e-15)
    # The low (left) rail keeps the design profile, the high rail is h above it.
    state = seed.evaluate([135.0])
    half = 1.435 / 2 / np.cos(state.bank_rad[0])  # half gauge measured in the plan
    low_rail = state.position[0] + half * state.lateral[0]
    high_rail = state.position[0] - half * state.lateral[0]
    assert low_rail[2] == pytest.approx(0.0, abs=1e-15)
    assert high_rail[2] == pytest.approx(0.0762, rel=1e-12)


def test_cant_is_measured_over_the_rail_head_centres() -> None:
    # EN 13803 / AREMA: h over the rail-head centres, b = 1.500 m for standard gauge, and
    # the cross-section turns rigidly: sin φ_t = h/b. h = 100 mm gives 3.823°, not the
    # 3.986° of atan(h/1.435).
    track = Track([Section("curve", 100.0, "left", radius_m=300.0, superelevation_m=0.1)])
    assert track.cant_reference_m == 1.5
    assert track.cant_rule == "sine"
    state = track.evaluate([50.0])
    assert np.degrees(state.bank_rad[0]) == pytest.approx(3.8226, abs=5e-5)
    # The rail-head centres, b/2 either side along L, differ in height by h exactly.
    left = state.position[0] + 0.75 * state.lateral[0]
    right = state.position[0] - 0.75 * state.lateral[0]
    assert right[2] - left[2] == pytest.approx(0.1, rel=1e-12)
    # Other gauges: b = G + 0.065 m unless given; the tangent rule is the seed's eq. 6.2.
    metre = Track([Section("curve", 100.0, "left", radius_m=300.0)], gauge_m=1.0)
    assert metre.cant_reference_m == pytest.approx(1.065)
    seed_like = Track(
        [Section("curve", 100.0, "left", radius_m=300.0, superelevation_m=0.1)],
        cant_reference_m=1.435,
        cant_rule="tangent",
    )
    assert seed_like.evaluate([50.0]).bank_rad[0] == pytest.approx(np.arctan(0.1 / 1.435))


def test_seed_track_keeps_the_seeds_cant_convention(seed: Track) -> None:
    assert (seed.cant_reference_m, seed.cant_rule) == (1.435, "tangent")
    assert seed.evaluate([135.0]).bank_rad[0] == pytest.approx(np.arctan(0.0762 / 1.435))


@pytest.mark.parametrize(
    ("reference", "rule", "message"),
    [
        (1.4, "sine", r"cant_reference_m: must be a number >= gauge_m"),
        (1.5, "cosine", r"cant_rule: must be one of sine, tangent"),
    ],
)
def test_bad_cant_convention_is_refused(reference: float, rule: str, message: str) -> None:
    with pytest.raises(DataError, match=message):
        Track([Section("tangent", 10.0)], cant_reference_m=reference, cant_rule=rule)  # type: ignore[arg-type]


def test_grade_ramps_in_spirals_and_carries_on() -> None:
    track = Track(
        [
            Section("tangent", 100.0, grade=0.01),
            Section("spiral", 50.0, "left", radius_m=400.0, grade=-0.01),
            Section("curve", 50.0, "left", radius_m=400.0),
        ],
        pivot="centreline",
        start_position_m=(1.0, 2.0, 3.0),
    )
    state = track.evaluate([0.0, 100.0, 125.0, 150.0, 200.0])
    # z: +1 m on the tangent, the spiral's mean grade 0 adds nothing, then -0.5 m.
    np.testing.assert_allclose(
        state.position[:, 2], [3.0, 4.0, 4.0 + 0.01 * 25 - 0.02 * 25**2 / 100, 4.0, 3.5], atol=1e-12
    )
    np.testing.assert_allclose(
        state.dposition_ds[:, 2], [0.01, 0.01, 0.0, -0.01, -0.01], atol=1e-15
    )
    assert state.position[0, 0] == 1.0
    assert state.position[0, 1] == 2.0
    climb = state.tangent[0]
    np.testing.assert_allclose(climb, [1, 0, 0.01] / np.sqrt(1.0001), rtol=1e-15)


def test_evaluate_refuses_chainages_off_the_track(seed: Track) -> None:
    with pytest.raises(
        DataError, match=r"s = 300\.5 m \(index 1\) is outside the track, 0 to 300 m"
    ):
        seed.evaluate([10.0, 300.5])
    with pytest.raises(DataError, match="NaN"):
        seed.evaluate([np.nan])
    assert seed.evaluate(300.0 + 1e-10).s_m[0] == 300.0  # rounding at the end is accepted


def test_track_level_validation_names_the_field() -> None:
    with pytest.raises(DataError, match=r"sections\[1\]\.superelevation_m: must be < gauge_m"):
        Track(
            [
                Section("tangent", 1.0),
                Section("curve", 1.0, "left", radius_m=9.0, superelevation_m=1.5),
            ]
        )
    with pytest.raises(DataError, match="pivot: must be one of low-rail, centreline"):
        Track([Section("tangent", 1.0)], pivot="middle")  # type: ignore[arg-type]
    with pytest.raises(DataError, match="sections: must hold at least one section"):
        Track([])
    with pytest.raises(DataError, match="gauge_m: must be > 0"):
        Track([Section("tangent", 1.0)], gauge_m=0.0)


def test_track_size_and_ranges_are_bounded() -> None:
    # A track is at most 1000 km long with at most 5000 sections: the piece and knot
    # tables built along it stay bounded.
    with pytest.raises(DataError, match=r"^track 'long': sections: the track is 1\.2e\+06 m long"):
        Track([Section("tangent", 6e5), Section("tangent", 6e5)], name="long")
    with pytest.raises(DataError, match="sections: must hold at most 5000 sections, got 5001"):
        Track([Section("tangent", 1.0)] * 5001)
    with pytest.raises(DataError, match="gauge_m: must be at most 3 m"):
        Track([Section("tangent", 1.0)], gauge_m=3.5)
    with pytest.raises(DataError, match=r"cant_reference_m: must be at most twice gauge_m"):
        Track([Section("tangent", 1.0)], cant_reference_m=3.0)
    with pytest.raises(DataError, match=r"start: position must be 3 numbers from -1e\+08"):
        Track([Section("tangent", 1.0)], start_position_m=(1e300, 0.0, 0.0))
    longest = Track([Section("tangent", 5e5), Section("spiral", 5e5, "left", radius_m=5e3)])
    assert longest.length == 1e6


def test_messages_quote_the_track_name_short_and_printable() -> None:
    track = Track([Section("tangent", 10.0)], name="\x00\x1b[2J" * 500)
    with pytest.raises(DataError) as caught:
        track.evaluate([20.0])
    assert str(caught.value).startswith("track '\\x00\\x1b[2J")
    assert len(str(caught.value)) < 200
    assert str(caught.value).isprintable()
