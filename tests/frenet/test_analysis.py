"""End-to-end analysis of sampled positions (differentiation + geometry + forces).

Positions are sampled from analytic curves and go through the differentiation stage,
so the tolerances here are those of the numerical derivatives (stated per case).
"""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
from analytic_curves import (
    circle,
    clothoid,
    helix,
    hunting,
    straight_line,
    tilted_circle,
    vertical_curve,
)
from hypothesis import given, settings
from hypothesis import strategies as st

import frenet
from frenet.analysis import COLUMNS
from frenet.errors import UsageError
from frenet.geometry import SampleFlag
from frenet.trajectory import Recording, Trajectory

MASS = 1568.0
CONTRACT_COLUMNS = [
    "time_s", "s_m", "x_m", "y_m", "z_m", "speed_mps",
    "accel_tangential_mps2", "accel_normal_mps2",
    "curvature_1pm", "curvature_signed_1pm", "radius_m", "torsion_1pm",
    "tangent_x", "tangent_y", "tangent_z", "normal_x", "normal_y", "normal_z",
    "binormal_x", "binormal_y", "binormal_z",
    "psi_rad", "theta_rad", "phi_rad",
    "centrifugal_force_N", "centrifugal_x_N", "centrifugal_y_N", "centrifugal_z_N",
    "gravity_motion_plane_N", "unbalanced_accel_mps2", "balance_speed_path_mps", "flags",
]  # fmt: skip


def interior(values: np.ndarray, margin: int = 10) -> np.ndarray:
    return values[margin:-margin]


def run(curve, **options) -> pd.DataFrame:  # type: ignore[no-untyped-def]
    options.setdefault("smoothing", "finite")
    results = frenet.analyze_arrays(curve.t, curve.position, mass=MASS, **options)
    return results.frames["body"]


def test_public_columns_are_present_and_documented() -> None:
    frame = run(circle(radius=100.0, speed=10.0, duration=2.0))
    for name in CONTRACT_COLUMNS:
        assert name in frame.columns, name
    assert set(frame.columns) == set(COLUMNS)
    assert frame["flags"].dtype.kind == "i"


def test_sampled_straight_line_flags_undefined_phi() -> None:
    frame = run(straight_line(direction=(1.0, 2.0, 0.0), speed=15.0))
    assert (frame["curvature_1pm"] < 1e-9).all()
    assert frame["phi_rad"].isna().all()
    assert ((frame["flags"] & int(SampleFlag.PHI_UNDEFINED)) != 0).all()
    assert (frame["centrifugal_force_N"] == 0.0).all()
    assert frame["s_m"].iloc[-1] == pytest.approx(15.0 * frame["time_s"].iloc[-1], rel=1e-9)


@pytest.mark.parametrize(("turn", "sign"), [("left", 1.0), ("right", -1.0)])
def test_sampled_circles(turn: str, sign: float) -> None:
    frame = run(circle(radius=582.0, speed=17.4, turn=turn))
    # finite differences on 100 Hz samples: κ to 1e-6 relative, φ to 1e-9 rad.
    np.testing.assert_allclose(frame["curvature_signed_1pm"], sign / 582.0, rtol=1e-6)
    np.testing.assert_allclose(frame["phi_rad"], 0.0, atol=1e-9)
    np.testing.assert_allclose(frame["centrifugal_force_N"], MASS * 17.4**2 / 582.0, rtol=1e-6)


def test_sampled_helix() -> None:
    a, c = 3.0, 0.8
    frame = run(helix(a=a, c=c, rate=2.0))
    np.testing.assert_allclose(interior(frame["curvature_1pm"]), a / (a**2 + c**2), rtol=1e-5)
    np.testing.assert_allclose(interior(frame["torsion_1pm"]), c / (a**2 + c**2), rtol=1e-4)
    np.testing.assert_allclose(frame["theta_rad"], np.arctan(c / a), atol=1e-7)
    np.testing.assert_allclose(frame["phi_rad"], 0.0, atol=1e-7)
    np.testing.assert_allclose(frame["gravity_motion_plane_N"], 0.0, atol=1e-3)


def test_sampled_tilted_circle() -> None:
    beta = np.radians(8.0)
    curve = tilted_circle(radius=50.0, beta=beta, speed=10.0)
    frame = run(curve)
    expected = np.arctan(np.cos(curve.u) * np.tan(beta))
    np.testing.assert_allclose(frame["phi_rad"], expected, atol=1e-7)


def test_sampled_clothoid() -> None:
    rate = 1.0 / (60.0 * 582.0)
    curve = clothoid(rate=rate, speed=15.0, length=120.0)
    frame = run(curve)
    expected = interior(rate * curve.s)
    np.testing.assert_allclose(interior(frame["curvature_1pm"]), expected, atol=1e-8)
    np.testing.assert_allclose(frame["phi_rad"].dropna(), 0.0, atol=1e-6)


def test_sampled_hunting_force_matches_klingel() -> None:
    speed, amplitude, wavelength = 15.0, 0.005, 16.45
    curve = hunting(speed=speed, amplitude=amplitude, wavelength=wavelength, duration=4.0)
    frame = run(curve)
    omega = 2 * np.pi * speed / wavelength
    peak = MASS * omega**2 * amplitude
    klingel = peak * np.abs(np.sin(omega * curve.t))
    error = np.abs(frame["centrifugal_force_N"].to_numpy() - klingel)
    assert interior(error).max() < 0.01 * peak


def test_mass_mapping_and_missing_mass() -> None:
    curve = circle(radius=100.0, speed=10.0, duration=1.0)
    body = Trajectory(name="bogie", t=curve.t, position=curve.position)
    other = Trajectory(name="frame", t=curve.t, position=curve.position + 1.0)
    results = frenet.analyze(Recording.of(body, other), smoothing="finite", mass={"bogie": 2.0})
    assert results.frames["frame"]["centrifugal_force_N"].isna().all()
    np.testing.assert_allclose(results.frames["bogie"]["centrifugal_force_N"], 2.0, rtol=1e-6)
    summary = results.summary.set_index("body")
    assert summary.loc["frame", "forces"].startswith("no mass")
    assert summary.loc["bogie", "forces"] == "computed"
    assert list(results.to_frame()["body"].unique()) == ["bogie", "frame"]
    with pytest.raises(UsageError, match="unknown body 'rotor'"):
        frenet.analyze(body, smoothing="finite", mass={"rotor": 1.0})


def test_frames_can_be_written_to_without_touching_another_body() -> None:
    curve = circle(radius=100.0, speed=10.0, duration=1.0)
    # Both bodies share the time axis and the (read-only) position array.
    body = Trajectory(name="bogie", t=curve.t, position=curve.position)
    other = Trajectory(name="frame", t=curve.t, position=curve.position)
    results = frenet.analyze(Recording.of(body, other), smoothing="finite", mass=MASS)
    frame, kept = results.frames["bogie"], results.frames["frame"].copy()
    for column in ("time_s", "x_m", "vx_mps", "curvature_1pm", "tangent_x", "flags"):
        frame.loc[3, column] = 7
        frame[column] = frame[column] * 2
        assert frame.loc[3, column] == 14
    pd.testing.assert_frame_equal(results.frames["frame"], kept)
    np.testing.assert_array_equal(body.t, curve.t)
    np.testing.assert_array_equal(body.position, curve.position)


def test_recorded_derivatives_are_used_as_given() -> None:
    curve = tilted_circle(radius=50.0, beta=0.1, speed=10.0)
    results = frenet.analyze_arrays(
        curve.t,
        curve.position,
        velocity=curve.velocity,
        acceleration=curve.acceleration,
        mass=MASS,
    )
    assert results.summary["smoothing"].iloc[0] == "recorded"
    frame = results.frames["body"]
    np.testing.assert_allclose(frame["vx_mps"], curve.velocity[:, 0])
    np.testing.assert_allclose(frame["curvature_1pm"], 1 / 50.0, rtol=1e-9)


def test_summary_reports_ranges() -> None:
    curve = tilted_circle(radius=50.0, beta=0.2, speed=10.0)
    summary = frenet.analyze_arrays(curve.t, curve.position, mass=MASS, smoothing="finite").summary
    row = summary.iloc[0]
    assert row["radius_min_m"] == pytest.approx(50.0, rel=1e-5)
    assert row["phi_max_rad"] == pytest.approx(0.2, abs=1e-6)
    assert row["centrifugal_force_max_N"] == pytest.approx(MASS * 2.0, rel=1e-5)
    assert row["distance_m"] == pytest.approx(10.0 * (curve.t[-1] - curve.t[0]), rel=1e-6)


# ---- property tests on sampled positions ------------------------------------------


@settings(max_examples=25, deadline=None)
@given(
    st.tuples(st.floats(-1e4, 1e4), st.floats(-1e4, 1e4), st.floats(-100.0, 100.0)),
)
def test_translation_changes_nothing(offset) -> None:  # type: ignore[no-untyped-def]
    curve = tilted_circle(radius=40.0, beta=0.15, speed=8.0, duration=4.0)
    base = run(curve)
    moved = run(curve.translated(offset))
    for name in ("curvature_1pm", "psi_rad", "theta_rad", "phi_rad"):
        np.testing.assert_allclose(moved[name], base[name], atol=1e-6, err_msg=name)
    # Far from the origin the positions keep ~1e-12 m; the one-sided end stencils of the
    # third derivative amplify that, so torsion is compared on interior samples.
    np.testing.assert_allclose(
        interior(moved["torsion_1pm"], 3), interior(base["torsion_1pm"], 3), atol=1e-6
    )


@settings(max_examples=25, deadline=None)
@given(st.floats(0.05, 0.6), st.floats(0.2, 3.0))
def test_time_reparametrisation_keeps_shape_quantities(depth, frequency) -> None:  # type: ignore[no-untyped-def]
    # The vehicle runs the tilted circle with a varying speed u(t) = ω (t − d sin(2πf t)/(2πf)).
    radius, beta, speed = 40.0, 0.15, 8.0
    rate_hz = 200.0
    t = np.arange(0.0, 6.0, 1.0 / rate_hz)
    w = speed / radius
    u = w * (t - depth * np.sin(2 * np.pi * frequency * t) / (2 * np.pi * frequency))
    e1, e2 = np.array([1.0, 0, 0]), np.array([0.0, np.cos(beta), -np.sin(beta)])
    position = radius * (np.sin(u)[:, None] * e1 - np.cos(u)[:, None] * e2)
    frame = frenet.analyze_arrays(t, position, smoothing="finite").frames["body"]
    np.testing.assert_allclose(interior(frame["curvature_1pm"]), 1 / radius, rtol=1e-4)
    np.testing.assert_allclose(
        interior(frame["phi_rad"]), interior(np.arctan(np.cos(u) * np.tan(beta))), atol=1e-5
    )


# ---- noisy positions: error bounds per method ------------------------------------
# Hunting at 15 m/s (Y = 5 mm, L = 16.45 m, κ peak 7.3e-4 1/m, φ = 0 exactly), 20 s,
# white position noise. κ and φ are reported only where the noise resolves κ to 20 %
# (|a_n| ≥ 5 times its noise, frenet.geometry): near the inflections, and at 1 cm almost
# everywhere at 100 Hz, they are NaN. Bounds are ~1.3× the errors measured (seeded noise)
# over the samples that carry a value, and ~0.97× the share of samples that do.
NOISY_BOUNDS = [
    # rate_hz, noise_m, method, κ RMS (1/m), φ RMS (deg), share of samples with κ and φ
    (100.0, 1e-3, "auto", 4.3e-5, 6.5, 0.88),
    (100.0, 1e-3, "spline", 4.3e-5, 6.5, 0.88),
    (100.0, 1e-3, "savgol", 6.3e-5, 7.1, 0.85),
    (100.0, 1e-2, "auto", 1.75e-4, 15.5, 0.11),
    (100.0, 1e-2, "savgol", 1.3e-4, 16.5, 0.045),
    (1000.0, 1e-3, "auto", 1.6e-5, 3.2, 0.97),
    (1000.0, 1e-3, "savgol", 2.7e-5, 3.8, 0.97),
    (1000.0, 1e-2, "auto", 9.1e-5, 8.4, 0.74),
    (1000.0, 1e-2, "spline", 9.1e-5, 8.4, 0.74),
    (1000.0, 1e-2, "savgol", 1.15e-4, 9.4, 0.67),
]


@pytest.mark.parametrize(
    ("rate_hz", "noise_m", "method", "kappa_rms", "phi_rms_deg", "defined"), NOISY_BOUNDS
)
def test_noisy_hunting_error_bounds(
    rate_hz, noise_m, method, kappa_rms, phi_rms_deg, defined
) -> None:  # type: ignore[no-untyped-def]
    curve = hunting(speed=15.0, amplitude=0.005, wavelength=16.45, duration=20.0, rate_hz=rate_hz)
    exact = frenet.analyze_arrays(curve.t, curve.position, velocity=curve.velocity,
                                  acceleration=curve.acceleration).frames["body"]  # fmt: skip
    noisy = curve.position + np.random.default_rng(7).normal(0.0, noise_m, curve.position.shape)
    frame = frenet.analyze_arrays(curve.t, noisy, smoothing=method).frames["body"]
    trim = len(frame) // 20  # the ends carry the smoothers' boundary layers
    kappa_error = (frame["curvature_1pm"] - exact["curvature_1pm"]).to_numpy()[trim:-trim]
    phi = np.degrees(frame["phi_rad"].to_numpy()[trim:-trim])
    assert np.sqrt(np.nanmean(kappa_error**2)) < kappa_rms
    assert np.sqrt(np.nanmean(phi**2)) < phi_rms_deg
    assert np.isfinite(kappa_error).mean() > defined
    assert np.isfinite(phi).mean() > defined
    # A reported φ is within 3.5 times its 0.2 rad tolerance of the truth (0).
    assert np.nanmax(np.abs(phi)) < np.degrees(3.5 * 0.2)


@pytest.mark.parametrize(("rate_hz", "speed"), [(100.0, 15.0), (10.0, 10.0)])
@pytest.mark.parametrize("noise_m", [5e-4, 5e-3])
def test_straight_track_with_noise_has_no_motion_plane(rate_hz, speed, noise_m) -> None:  # type: ignore[no-untyped-def]
    # A straight line has no motion plane: fewer than 1 % of the samples may carry a φ,
    # and no motion-plane gravity may stand out of its noise, m g times the normal's
    # angular error (3σ).
    t = np.arange(0.0, 20.0 if rate_hz > 50 else 120.0, 1.0 / rate_hz)
    position = np.c_[speed * t, 0.2 * speed * t, 0 * t]
    noisy = position + np.random.default_rng(11).normal(0.0, noise_m, position.shape)
    results = frenet.analyze_arrays(t, noisy, mass=1000.0)
    frame = results.frames["body"]
    assert np.isfinite(frame["phi_rad"]).mean() < 0.01
    gravity = frame["gravity_motion_plane_N"].to_numpy()
    noise = 1000.0 * 9.80665 * results.bodies["body"].frame.normal_error
    shown = np.isfinite(gravity)
    assert (np.abs(gravity[shown]) <= 3.0 * noise[shown]).all()
    assert frame["balance_speed_path_mps"].isna().all()


def test_stop_and_go_on_a_curve_reports_only_resolved_curvature() -> None:
    # R = 200 m, 2 mm noise, 20 Hz; the speed drops to 0 three times. κ = |a_n|/ṡ² blows up
    # with noise at low speed; it must be reported only where it is resolved to 20 %.
    radius, rate_hz = 200.0, 20.0
    t = np.arange(0.0, 60.0, 1.0 / rate_hz)
    arc = 2.0 * (t - 20.0 / (2 * np.pi) * np.sin(2 * np.pi * t / 20.0))  # ṡ = 2 (1 − cos)
    u = arc / radius
    position = np.c_[radius * np.sin(u), radius * (1 - np.cos(u)), 0 * t]
    noisy = position + np.random.default_rng(5).normal(0.0, 2e-3, position.shape)
    results = frenet.analyze_arrays(t, noisy, mass=1000.0)
    frame = results.frames["body"]
    kappa = frame["curvature_1pm"].to_numpy()
    reported = np.isfinite(kappa) & (kappa > 0)
    error = np.abs(kappa[reported] * radius - 1.0)
    assert reported.mean() > 0.5
    assert np.percentile(error, 95) < 0.35
    assert error.max() < 3.5 * 0.2
    slow = frame["speed_mps"].to_numpy() < 0.1
    assert not (np.isfinite(kappa) & slow).any()
    flags = frame["flags"].to_numpy()
    unknown = (flags & int(SampleFlag.CURVATURE_UNRESOLVED)) != 0
    assert (unknown | ~np.isnan(kappa) | ((flags & int(SampleFlag.STATIONARY)) != 0)).all()
    assert results.summary["radius_min_m"].iloc[0] > 0.5 * radius


def test_exact_curve_at_walking_pace_is_never_called_straight() -> None:
    # Exact derivatives of R = 200 m at 5 mm/s: |a_n| = 1.25e-7 m/s² is below the round-off
    # floor, so κ cannot be resolved; it must be NaN (flagged), not zero.
    curve = circle(radius=200.0, speed=0.005, duration=100.0, rate_hz=10.0)
    geo = frenet.geometry.frenet_frame(curve.velocity, curve.acceleration, curve.jerk)
    assert np.isnan(geo.curvature).all()
    assert (geo.flags & SampleFlag.CURVATURE_UNRESOLVED).all()
    fast = frenet.geometry.frenet_frame(curve.velocity * 100, curve.acceleration * 1e4, curve.jerk)
    np.testing.assert_allclose(fast.curvature, 1 / 200.0, rtol=1e-9)


def test_noisy_standstill_has_no_curvature() -> None:
    # A robot standing still for 20 s, 2 mm noise at 100 Hz.
    t = np.arange(0.0, 20.0, 0.01)
    noisy = np.random.default_rng(2).normal(0.0, 2e-3, (t.size, 3)) + np.array([3.0, 4.0, 0.5])
    results = frenet.analyze_arrays(t, noisy, mass=50.0)
    frame = results.frames["body"]
    assert not (frame["curvature_1pm"] > 0).any()
    assert frame["phi_rad"].isna().all()
    assert np.isnan(results.summary["radius_min_m"].iloc[0])


def test_frenet_balance_speed_has_a_ceiling() -> None:
    # A nearly straight, tilted path: √(R g sinφ) = 542 m/s is no vehicle's balance speed.
    frame = run(tilted_circle(radius=1e5, beta=0.3, speed=20.0, duration=20.0))
    assert frame["balance_speed_path_mps"].isna().all()
    assert np.isfinite(frame["phi_rad"]).all()
    balanced = run(tilted_circle(radius=400.0, beta=0.3, speed=20.0, duration=20.0))
    assert np.isfinite(balanced["balance_speed_path_mps"]).any()


@pytest.mark.parametrize("sag", [True, False])
def test_sampled_vertical_curve_is_heading_independent(sag: bool) -> None:
    # From sampled positions (finite differences): the same φ and F_gn at every heading.
    phis, gravities = [], []
    for heading_deg in (0.0, 30.0, 137.0, 270.0):
        curve = vertical_curve(radius=2000.0, speed=20.0, heading=np.radians(heading_deg), sag=sag)
        frame = run(curve)
        phis.append(frame["phi_rad"].to_numpy())
        gravities.append(frame["gravity_motion_plane_N"].to_numpy())
    for phi, gravity in zip(phis, gravities, strict=True):
        np.testing.assert_allclose(phi, np.pi / 2, atol=1e-6)
        np.testing.assert_allclose(gravity, gravities[0], rtol=1e-9)
    np.testing.assert_allclose(gravities[0], MASS * 9.80665 * np.cos(run(curve)["theta_rad"]),
                               rtol=1e-9)  # fmt: skip


def test_noisy_standstill_is_flagged_stationary() -> None:
    # 2 s at rest, then 2 m/s along x, with 1 mm position noise: the stationary threshold
    # rises to the velocity noise the smoothing leaves, so the rest is not read as motion.
    t = np.arange(400) * 0.01
    position = np.zeros((400, 3))
    position[200:, 0] = 2.0 * (t[200:] - t[200])
    noisy = position + np.random.default_rng(3).normal(0.0, 1e-3, position.shape)
    results = frenet.analyze_arrays(t, noisy)
    stationary = (results.frames["body"]["flags"].to_numpy() & int(SampleFlag.STATIONARY)) != 0
    assert stationary[:200].mean() > 0.9
    assert not stationary[220:].any()
    floors = results.metadata["differentiation"]["body"]
    assert floors["stationary_speed_mps"] > 1e-3  # raised above the default


def test_no_frenet_balance_speed_from_round_off_on_a_level_circle() -> None:
    # φ = 0 up to round-off: √(R g sinφ) must not be reported from the sign of noise.
    frame = run(circle(radius=300.0, speed=15.0))
    assert frame["balance_speed_path_mps"].isna().all()


def test_simulated_contact_geometry_sets_flange_threshold_and_klingel() -> None:
    import ingest

    recording = ingest.load("sim:wheelset?duration_s=3")
    contact = recording.metadata["contact"]
    tables = frenet.analyze(recording).tables
    assert (tables["flange"]["threshold_m"] == contact["flangeway_clearance_m"]).all()
    r0, e, gamma = (
        contact["nominal_radius_m"], contact["semi_spacing_m"], contact["equivalent_conicity_3mm"]
    )  # fmt: skip
    expected = 2 * np.pi * np.sqrt(r0 * e / gamma)
    np.testing.assert_allclose(tables["hunting"]["klingel_wavelength_m"], expected, rtol=1e-12)
    given = frenet.analyze(recording, flange_threshold_m=0.02).tables["flange"]
    assert (given["threshold_m"] == 0.02).all()


def test_results_keep_the_track_model_used() -> None:
    curve = circle(radius=100.0, speed=10.0, duration=1.0)
    assert frenet.analyze_arrays(curve.t, curve.position, smoothing="finite").track is None
    import ingest

    results = frenet.analyze(ingest.load("sim:cone?duration_s=2"))
    assert results.track is not None
    assert results.track.name == results.metadata["track"] == "seed-300m"


def test_mass_of_the_wrong_type_names_the_parameter() -> None:
    t = np.arange(50) * 0.1
    with pytest.raises(UsageError, match=r"^mass must be a number of kg .* got 'heavy'"):
        frenet.analyze_arrays(t, np.c_[t, 0 * t, 0 * t], mass="heavy")  # type: ignore[arg-type]
    body = Trajectory(name="a", t=t, position=np.c_[t, 0 * t, 0 * t])
    with pytest.raises(UsageError, match=r"mass\['a'\] must be a number of kg"):
        frenet.analyze(body, mass={"a": "1 t"})  # type: ignore[dict-item]


def test_analyze_arrays_names_itself_for_an_unknown_keyword() -> None:
    t = np.arange(50) * 0.1
    with pytest.raises(TypeError, match=r"analyze_arrays\(\) .* 'massa' \(did you mean 'mass'\?\)"):
        frenet.analyze_arrays(t, np.c_[t, 0 * t, 0 * t], massa=3)


def test_integer_nanosecond_times_are_read_as_nanoseconds() -> None:
    start_ns = 1_700_000_000_123_456_789
    stamps = start_ns + np.arange(400, dtype=np.int64) * 10_000_000  # 100 Hz
    x = np.arange(400) * 0.1  # 10 m/s
    position = np.c_[x, 0 * x, 0 * x]
    with pytest.warns(frenet.DataWarning, match="read as nanoseconds"):
        results = frenet.analyze_arrays(stamps, position, smoothing="finite")
    frame = results.frames["body"]
    assert frame["time_s"].iloc[-1] == pytest.approx(3.99, abs=1e-12)
    assert np.allclose(frame["speed_mps"], 10.0, rtol=1e-9)
    assert results.bodies["body"].trajectory.start_ns == start_ns
    # Stated units win, and integer seconds stay seconds.
    explicit = frenet.analyze_arrays(stamps // 1_000_000, position, time_unit="ms")
    assert explicit.frames["body"]["time_s"].iloc[-1] == pytest.approx(3.99)
    seconds = frenet.analyze_arrays(np.arange(400), position * 10, smoothing="finite")
    assert np.allclose(seconds.frames["body"]["speed_mps"], 1.0, rtol=1e-9)
    with pytest.raises(UsageError, match="unknown time_unit 'min'"):
        frenet.analyze_arrays(stamps, position, time_unit="min")


def test_summary_leads_with_robust_figures_and_marks_an_isolated_maximum() -> None:
    # R = 100 m at 10 m/s, 10 Hz, exact positions and one 0.3 m pose glitch: 7-point
    # differences keep the glitch, whose centrifugal spike must not be the headline.
    curve = circle(radius=100.0, speed=10.0, duration=60.0, rate_hz=10.0)
    position = curve.position.copy()
    position[300] += [0.0, 0.3, 0.0]
    results = frenet.analyze_arrays(curve.t, position, mass=1500.0, smoothing="finite")
    row = results.summary.iloc[0]
    steady = 1500.0 * 10.0**2 / 100.0
    assert row["centrifugal_force_median_N"] == pytest.approx(steady, rel=1e-6)
    assert row["centrifugal_force_p95_N"] < 1.01 * steady
    assert row["centrifugal_force_max_N"] > 5 * steady
    assert row["centrifugal_force_max_isolated"]
    assert row["centrifugal_force_max_time_s"] == pytest.approx(30.0, abs=0.15)
    assert row["centrifugal_force_max_s_m"] == pytest.approx(300.0, abs=1.5)
    assert np.isnan(row["centrifugal_force_max_s_track_m"])
    assert row["radius_median_m"] == pytest.approx(100.0, rel=1e-6)
    assert row["radius_min_isolated"]
    # A steady curve has no isolated extreme.
    clean = frenet.analyze_arrays(curve.t, curve.position, mass=1500.0, smoothing="finite")
    assert not clean.summary["centrifugal_force_max_isolated"].iloc[0]


def test_missing_orientation_is_said_once_and_leaves_the_angle_of_attack_nan() -> None:
    import warnings

    from frenet.track import get_track

    state = get_track("seed-300m").evaluate(np.linspace(100.0, 160.0, 200))
    t = np.linspace(0.0, 60.0 / 15.0, 200)
    bodies = [Trajectory(name=name, t=t, position=state.position) for name in ("a", "b")]
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        results = frenet.analyze(Recording.of(*bodies), track="seed-300m", smoothing="finite")
    said = [w for w in caught if issubclass(w.category, frenet.DataWarning)]
    assert len(said) == 1
    assert "no orientation recorded for a, b" in str(said[0].message)
    for frame in results.frames.values():
        assert frame["angle_of_attack_rad"].isna().all()
        assert np.isfinite(frame["velocity_angle_rad"]).all()


def test_noise_rule_options_are_taken_and_recorded() -> None:
    curve = hunting(speed=15.0, amplitude=0.005, wavelength=16.45, duration=20.0, rate_hz=100.0)
    noisy = curve.position + np.random.default_rng(7).normal(0.0, 1e-2, curve.position.shape)
    strict = frenet.analyze_arrays(curve.t, noisy)
    loose = frenet.analyze_arrays(curve.t, noisy, curvature_tolerance=0.5)
    shares = [np.isfinite(r.frames["body"]["curvature_1pm"]).mean() for r in (strict, loose)]
    assert shares[1] > shares[0] + 0.2
    assert loose.metadata["options"]["curvature_tolerance"] == 0.5
    assert strict.metadata["options"]["balance_speed_ceiling_mps"] == 160.0


def test_a_body_too_short_to_differentiate_is_named_with_its_topic_and_file() -> None:
    t = np.arange(5) * 0.1
    body = Trajectory(
        name="amcl",
        t=t,
        position=np.c_[t, t, t],
        metadata={"topic": "/amcl_pose", "source": "nav.mcap"},
    )
    with pytest.raises(frenet.DataError) as caught:
        frenet.analyze(body)
    assert str(caught.value).startswith(
        "body 'amcl' (topic /amcl_pose, file nav.mcap): differentiate (auto): needs at least 7"
    )
