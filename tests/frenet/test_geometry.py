"""Frenet geometry against analytic curves with exact derivatives.

Tolerances: exact derivatives leave only floating-point error, so values are checked
to 1e-9 relative (1e-12 absolute for angles) unless stated.
"""

from __future__ import annotations

import numpy as np
import pytest
from analytic_curves import (
    Curve,
    circle,
    clothoid,
    helix,
    hunting,
    straight_line,
    tilted_circle,
    vertical_curve,
    wavy_curve,
)
from hypothesis import given, settings
from hypothesis import strategies as st

from frenet.geometry import (
    DEFAULT_CURVATURE_FLOOR_MPS2,
    DEFAULT_JERK_FLOOR_MPS3,
    SampleFlag,
    frenet_frame,
)


def frame_of(curve: Curve):  # type: ignore[no-untyped-def]
    return frenet_frame(curve.velocity, curve.acceleration, curve.jerk)


def test_straight_line_has_zero_curvature_and_undefined_phi() -> None:
    curve = straight_line(direction=(3.0, 4.0, 0.5), speed=12.0)
    geo = frame_of(curve)
    np.testing.assert_allclose(geo.curvature, 0.0, atol=1e-15)
    np.testing.assert_allclose(geo.speed, 12.0, rtol=1e-12)
    assert np.isnan(geo.phi).all()
    assert np.isnan(geo.normal).all()
    assert np.isnan(geo.torsion).all()
    assert (geo.flags & SampleFlag.PHI_UNDEFINED).all()
    assert (geo.flags & SampleFlag.ZERO_CURVATURE_LIMIT).all()
    assert not (geo.flags & SampleFlag.STATIONARY).any()
    np.testing.assert_allclose(geo.theta, np.arctan2(0.5, 5.0), atol=1e-12)
    assert np.isinf(geo.radius).all()


@pytest.mark.parametrize(("turn", "sign"), [("left", 1.0), ("right", -1.0)])
def test_horizontal_circle_has_phi_zero_and_signed_curvature(turn: str, sign: float) -> None:
    radius = 582.0
    geo = frame_of(circle(radius=radius, speed=17.4, turn=turn))
    np.testing.assert_allclose(geo.curvature, 1.0 / radius, rtol=1e-9)
    np.testing.assert_allclose(geo.curvature_signed, sign / radius, rtol=1e-9)
    np.testing.assert_allclose(geo.phi, 0.0, atol=1e-12)
    np.testing.assert_allclose(geo.theta, 0.0, atol=1e-12)
    np.testing.assert_allclose(geo.torsion, 0.0, atol=1e-12)
    # Signed normal points left of the tangent: binormal up.
    np.testing.assert_allclose(geo.binormal[:, 2], 1.0, rtol=1e-12)
    assert geo.flags.max() == 0


def test_helix_matches_closed_form() -> None:
    a, c = 3.0, 0.8
    geo = frame_of(helix(a=a, c=c, rate=2.0))
    np.testing.assert_allclose(geo.curvature, a / (a**2 + c**2), rtol=1e-9)
    np.testing.assert_allclose(geo.torsion, c / (a**2 + c**2), rtol=1e-9)
    np.testing.assert_allclose(geo.theta, np.arctan(c / a), atol=1e-12)
    np.testing.assert_allclose(geo.phi, 0.0, atol=1e-12)


@pytest.mark.parametrize("beta_deg", [2.0, 10.0, 35.0])
def test_tilted_circle_phi_matches_closed_form(beta_deg: float) -> None:
    beta = np.radians(beta_deg)
    curve = tilted_circle(radius=50.0, beta=beta, speed=10.0)
    geo = frame_of(curve)
    # tan φ = cos u tan β, and φ = +β where the velocity is horizontal (u = 0).
    np.testing.assert_allclose(geo.phi, np.arctan(np.cos(curve.u) * np.tan(beta)), atol=1e-12)
    horizontal = np.argmin(np.abs(curve.u))
    assert curve.u[horizontal] == 0.0
    assert geo.phi[horizontal] == pytest.approx(beta, abs=1e-12)
    np.testing.assert_allclose(geo.curvature, 1.0 / 50.0, rtol=1e-9)


def test_clothoid_curvature_linear_in_arc_length() -> None:
    rate = 1.0 / (60.0 * 582.0)
    curve = clothoid(rate=rate, speed=15.0, length=120.0)
    geo = frame_of(curve)
    np.testing.assert_allclose(geo.curvature_signed, rate * curve.s, rtol=1e-9, atol=1e-15)
    np.testing.assert_allclose(geo.phi, 0.0, atol=1e-12)
    # At s = 0 the curvature vanishes and the jerk gives the normal.
    assert geo.flags[0] == SampleFlag.ZERO_CURVATURE_LIMIT
    np.testing.assert_allclose(geo.normal[0], [0.0, 1.0, 0.0], atol=1e-12)


def test_hunting_normal_is_continuous_through_inflections() -> None:
    curve = hunting(speed=15.0, amplitude=0.005, wavelength=16.45, duration=4.0)
    geo = frame_of(curve)
    # The principal normal flips at each inflection; the signed normal must not.
    assert np.all(geo.normal[:, 1] > 0.99)
    np.testing.assert_allclose(geo.phi[np.isfinite(geo.phi)], 0.0, atol=1e-12)
    lateral = curve.position[:, 1]
    np.testing.assert_array_equal(
        np.sign(geo.curvature_signed[np.abs(lateral) > 1e-4]),
        -np.sign(lateral[np.abs(lateral) > 1e-4]),
    )


def test_stationary_samples_are_flagged_without_warnings() -> None:
    velocity = np.zeros((5, 3))
    velocity[3] = [1.0, 0.0, 0.0]
    geo = frenet_frame(velocity, np.zeros((5, 3)), np.zeros((5, 3)))
    stationary = (geo.flags & SampleFlag.STATIONARY) != 0
    np.testing.assert_array_equal(stationary, [True, True, True, False, True])
    assert np.isnan(geo.tangent[stationary]).all()
    assert np.isnan(geo.curvature[stationary]).all()
    np.testing.assert_allclose(geo.tangent[3], [1.0, 0.0, 0.0])


def test_vertical_crest_gives_phi_half_pi() -> None:
    # A crest in a vertical plane: the normal points straight down.
    velocity = np.array([[10.0, 0.0, 0.0]])
    acceleration = np.array([[0.0, 0.0, -2.0]])
    geo = frenet_frame(velocity, acceleration, np.zeros((1, 3)))
    assert geo.phi[0] == pytest.approx(np.pi / 2)
    assert geo.curvature[0] == pytest.approx(2.0 / 100.0)


# ---- property tests: invariances of the geometry ------------------------------------

curve_parameters = st.fixed_dictionaries(
    {
        "speed": st.floats(2.0, 40.0),
        "lateral": st.floats(0.01, 2.0),
        "vertical": st.floats(0.0, 0.5),
        "wavelength": st.floats(5.0, 80.0),
        "phase": st.floats(0.0, 2 * np.pi),
    }
)


def _comparable(geo_a, geo_b, *, atol=1e-9):  # type: ignore[no-untyped-def]
    # The zero-curvature floor is absolute (m/s²), so samples right at an inflection may
    # fall on different sides of it; compare everywhere else, and there must be few such.
    limit = SampleFlag.ZERO_CURVATURE_LIMIT
    regular = ((geo_a.flags & limit) == 0) & ((geo_b.flags & limit) == 0)
    assert np.count_nonzero((geo_a.flags & limit) != (geo_b.flags & limit)) <= 4
    for name in ("curvature", "torsion", "theta", "phi"):
        a, b = getattr(geo_a, name)[regular], getattr(geo_b, name)[regular]
        np.testing.assert_allclose(a, b, atol=atol, rtol=1e-7, err_msg=name)


@settings(max_examples=40, deadline=None)
@given(curve_parameters, st.floats(-np.pi, np.pi))
def test_rotation_about_vertical_shifts_psi_only(params, angle) -> None:  # type: ignore[no-untyped-def]
    curve = wavy_curve(**params)
    rotated = curve.rotated_about_z(angle)
    geo, geo_rot = frame_of(curve), frame_of(rotated)
    _comparable(geo, geo_rot)
    shift = np.angle(np.exp(1j * (geo_rot.psi - geo.psi - angle)))
    np.testing.assert_allclose(shift, 0.0, atol=1e-9)
    np.testing.assert_allclose(
        geo.curvature_signed, geo_rot.curvature_signed, atol=1e-12, rtol=1e-7
    )


@settings(max_examples=40, deadline=None)
@given(curve_parameters, st.floats(0.1, 10.0))
def test_uniform_time_scaling_keeps_shape_quantities(params, factor) -> None:  # type: ignore[no-untyped-def]
    curve = wavy_curve(**params)
    geo = frame_of(curve)
    # The floors are dimensional (m/s², m/s³): they scale with the time unit too.
    faster = frenet_frame(
        curve.velocity * factor,
        curve.acceleration * factor**2,
        curve.jerk * factor**3,
        curvature_floor_mps2=DEFAULT_CURVATURE_FLOOR_MPS2 * factor**2,
        jerk_floor_mps3=DEFAULT_JERK_FLOOR_MPS3 * factor**3,
    )
    _comparable(geo, faster)
    np.testing.assert_allclose(faster.speed, geo.speed * factor, rtol=1e-12)


@settings(max_examples=40, deadline=None)
@given(curve_parameters)
def test_reversing_direction_flips_signed_curvature(params) -> None:  # type: ignore[no-untyped-def]
    curve = wavy_curve(**params)
    geo = frame_of(curve)
    backwards = frenet_frame(-curve.velocity, curve.acceleration, -curve.jerk)
    np.testing.assert_allclose(backwards.curvature, geo.curvature, rtol=1e-9, atol=1e-15)
    # σ follows n_z where the motion plane is vertical (flagged); elsewhere it flips.
    vertical = ((geo.flags | backwards.flags) & SampleFlag.VERTICAL_PLANE) != 0
    curved = (geo.curvature > 1e-9) & ~vertical
    np.testing.assert_allclose(
        backwards.curvature_signed[curved], -geo.curvature_signed[curved], rtol=1e-9
    )


# ---- vertical motion planes ------------------------------------------------------


@pytest.mark.parametrize("sag", [True, False])
def test_vertical_curve_gives_the_same_phi_at_every_heading(sag: bool) -> None:
    # The horizontal part of n is zero up to round-off, whose sign depends on the heading:
    # σ must come from n_z there (n_s points down), so φ = +π/2 on sag and crest alike.
    results = []
    for heading_deg in (0.0, 30.0, 137.0, 270.0):
        curve = vertical_curve(radius=2000.0, speed=20.0, heading=np.radians(heading_deg), sag=sag)
        results.append(frame_of(curve))
    for geo in results:
        np.testing.assert_allclose(geo.phi, np.pi / 2, atol=1e-9)
        assert (geo.flags & SampleFlag.VERTICAL_PLANE).all()
        np.testing.assert_allclose(geo.normal[:, 2], -np.cos(geo.theta), atol=1e-9)
        # κ_s > 0 on a crest (centre below, along n_s), < 0 in a sag.
        np.testing.assert_allclose(geo.curvature_signed, (-1 if sag else 1) / 2000.0, rtol=1e-9)
        np.testing.assert_allclose(geo.phi, results[0].phi, atol=1e-12)
