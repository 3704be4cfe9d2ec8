"""The bogie assembly: reduction to part 1, convergence, exact kinematics, Jacobian, geometry."""

from __future__ import annotations

import math

import numpy as np
import pytest

from frenet.errors import UsageError
from frenet.sim import simulate
from frenet.sim.bogie import BogieModel, NoSuspension, geometry_columns
from frenet.sim.bogie_run import PARAMETER_TABLES, body_kinematics, build_model, record
from frenet.sim.contact import ContactTables
from frenet.sim.recording import sample_times
from frenet.sim.wheelset import WheelsetParameters
from frenet.track import get_track
from frenet.trajectory import Recording


def test_one_wheelset_at_zero_wheelbase_is_part_one(
    concept_recording: Recording, apta_tables: ContactTables
) -> None:
    """A bogie of one wheelset at offset 0 with no structure is part 1's free wheelset:
    the seed's concept demonstration (15 m/s, 0.3 m/s kick, 20 s, flange contacts in the
    curve) through the bogie's state layout, loads, Jacobian, integrator and recording.
    Same method and tolerance; the two runs differ only in the Jacobian LSODA uses
    (the bogie's own forward differences), measured 7e-8 m apart at most."""
    model = BogieModel(
        get_track("seed-300m"), apta_tables, WheelsetParameters(), 15.0, 0.0,
        (0.0,), ("wheelset",), NoSuspension(),
    )  # fmt: skip
    t = sample_times(model.duration_max_s, 200.0)
    states = model.integrate(model.initial_state(0.0, 0.3), t, method="LSODA", rtol=1e-6)
    body = record(model, t, states, 0.005)[0]
    reference = concept_recording["wheelset"]
    assert body.t == pytest.approx(reference.t, abs=0.0)
    assert np.abs(body.position - reference.position).max() < 1e-6
    assert np.abs(body.velocity - reference.velocity).max() < 1e-4
    ours, theirs = body.metadata["channels"], reference.metadata["channels"]
    for name in ("lateral_offset_m", "yaw_rad", "flange_force_right_N", "normal_force_left_N"):
        scale = np.abs(theirs[name]).max()
        assert np.abs(ours[name] - theirs[name]).max() < 1e-4 * scale, name
    assert np.array_equal(ours["flange_contact_right"], theirs["flange_contact_right"])
    assert not ours["suspension_force_lateral_N"].any()


def _peaks(recording: Recording) -> dict[str, float]:
    values = {}
    for name in ("wheelset_front", "wheelset_rear"):
        channels = recording[name].metadata["channels"]
        values[f"{name} |y|"] = float(np.abs(channels["lateral_offset_m"]).max())
        values[f"{name} |ψ|"] = float(np.abs(channels["yaw_rad"]).max())
        values[f"{name} flange"] = float(np.max(channels["flange_force_right_N"]))
        values[f"{name} contact"] = float(np.count_nonzero(channels["flange_contact_right"]))
    return values


@pytest.mark.parametrize("fixture", ["three_piece_recording", "y25_recording"])
def test_convergence(fixture: str, request: pytest.FixtureRequest) -> None:
    """Halving the tolerance, or another stiff method (BDF at rtol 1e-5), moves the peak
    offsets, yaws and flange forces of both wheelsets by < 1 %, the flange contact time
    by < 1 %, and the front wheelset's offset anywhere by < 1 % of its peak (measured
    < 0.01 % down to BDF at 1e-7)."""
    reference: Recording = request.getfixturevalue(fixture)
    preset = reference.metadata["preset"]
    base = _peaks(reference)
    front = reference["wheelset_front"].metadata["channels"]["lateral_offset_m"]
    for options in ({"rtol": 5e-5}, {"method": "BDF", "rtol": 1e-5}):
        recording = simulate(preset, **options)
        for key, value in _peaks(recording).items():
            assert value == pytest.approx(base[key], rel=0.01, abs=1e-9), (options, key)
        other = recording["wheelset_front"].metadata["channels"]["lateral_offset_m"]
        assert np.abs(other - front).max() < 0.01 * np.abs(front).max()


def _central(values: np.ndarray, h: float) -> np.ndarray:
    """4th-order central difference of samples spaced h apart (drops two at each end)."""
    return (values[:-4] - 8 * values[1:-3] + 8 * values[3:-1] - values[4:]) / (12 * h)


@pytest.mark.parametrize("start", [40.0, 120.0])
def test_body_kinematics_are_exact_derivatives(start: float) -> None:
    """The map from a structural body's states to its position, velocity and acceleration
    (frenet.sim.bogie_run) is exact: smooth analytic states (lateral, yaw and
    longitudinal offsets) on the first spiral and in the curve, 4th-order differences at
    1 kHz against the recorded derivatives, < 1e-6 relative."""
    model, _ = build_model(
        "three-piece", get_track("seed-300m"), 17.4,
        {**PARAMETER_TABLES["three-piece"].defaults(), "start_m": start},
    )  # fmt: skip
    h = 1e-3
    t = np.arange(0.0, 0.5, h)
    omega = 6.3
    states = np.zeros((model.state_count, len(t)))
    index, count = model.body_slices[0]  # side_frame_left: y, ψ, u and rates
    amplitudes = (0.004, 0.002, 0.003)
    for k, amplitude in enumerate(amplitudes):
        states[index + k] = amplitude * np.sin(omega * t + k)
        states[index + count + k] = amplitude * omega * np.cos(omega * t + k)
    accelerations = {
        "ydd": -(omega**2) * states[index],
        "udd": -(omega**2) * states[index + 2],
    }
    kin = body_kinematics(model, 0, t, states, accelerations)
    for value, derivative in (
        (kin["position"], kin["velocity"]),
        (kin["velocity"], kin["acceleration"]),
    ):
        estimate = _central(value, h)
        exact = derivative[2:-2]
        error = np.linalg.norm(estimate - exact, axis=1) / np.linalg.norm(exact, axis=1)
        assert error.max() < 1e-6


@pytest.mark.parametrize("preset", ["three-piece", "y25"])
def test_simulated_kinematics_match_fine_differences(preset: str) -> None:
    """Simulated bodies on the first spiral, whose growing cant and curvature set every
    body moving (the side frames also longitudinally, as the bogie starts to warp),
    before any flange contact: velocity against 4th-order differences of the position
    at 1 kHz < 1e-8 relative; acceleration against differences of the velocity < 1e-5
    in the median and < 3e-3 at worst (measured 1.1e-3, the bolster: where a wedge's
    sliding velocity reverses, the friction force turns within a millisecond, too sharp
    a corner for 1 ms differences). The first 0.1 s are left out (fast bearing and creep modes)."""
    recording = simulate(
        preset, start_m=32.0, duration_s=0.5, sample_rate_hz=1000.0, method="LSODA", rtol=1e-9
    )
    side = recording.bodies.get("side_frame_left")
    if side is not None:
        assert np.abs(side.metadata["channels"]["longitudinal_velocity_mps"]).max() > 1e-4
    for channels in (recording[name].metadata["channels"] for name in ("wheelset_front",)):
        assert not channels["flange_contact_right"].any()
        assert not channels["flange_contact_left"].any()
    for body in recording:
        h = body.t[1] - body.t[0]
        keep = body.t[2:-2] > 0.1
        for value, derivative, bound in (
            (body.position, body.velocity, 1e-8),
            (body.velocity, body.acceleration, 1e-5),
        ):
            assert derivative is not None
            estimate = _central(value, h)[keep]
            exact = derivative[2:-2][keep]
            error = np.linalg.norm(estimate - exact, axis=1) / np.linalg.norm(exact, axis=1)
            assert np.median(error) < bound, body.name
            assert error.max() < max(3e-3, bound), body.name


@pytest.mark.parametrize("preset", ["three-piece", "y25"])
def test_jacobian_matches_central_differences(preset: str) -> None:
    """The one-call forward-difference Jacobian against central differences of the
    float right-hand side, at a disturbed state in the curve (columns to 1e-4)."""
    model, _ = build_model(
        preset, get_track("seed-300m"), 17.4, PARAMETER_TABLES[preset].defaults()
    )
    scales = np.asarray(model.state_scales())
    state = np.asarray(model.initial_state(-0.004, 0.02, 1e-3))
    state += np.random.default_rng(3).normal(0.0, 0.2, len(state)) * scales
    t = 6.0
    jacobian = model.jacobian(t, state)
    central = np.empty_like(jacobian)
    for j in range(len(state)):
        step = np.zeros(len(state))
        step[j] = 1e-6 * scales[j]
        central[:, j] = (
            np.asarray(model.rhs(t, state + step)) - np.asarray(model.rhs(t, state - step))
        ) / (2 * step[j])
    columns = np.abs(central).max(axis=0)
    assert (np.abs(jacobian - central).max(axis=0) <= 1e-4 * columns + 1e-9).all()
    vectorised = model.rhs(t, np.column_stack([state, state + scales]))
    assert vectorised[:, 0] == pytest.approx(np.asarray(model.rhs(t, state)), rel=1e-12, abs=1e-12)


def test_connection_geometry_on_the_curve() -> None:
    """In the circular curve the centreline at s0 ± a lies e ≈ a²/(2R) to the left of the
    tangent at s0, measured along the banked L (e = R(1 − cos(a/R)) cos φ_t on a circle),
    and turns about the banked U by h = ±(a/R) cos φ_t."""
    track = get_track("seed-300m")
    radius = 582.0
    bank = math.atan(0.0762 / 1.435)
    a = 1.2955
    s = np.array([120.0, 135.0, 150.0])
    for offset in (a, -a):
        e, h, x_minus_d, de, dh, _ = geometry_columns(track, s, offset).T
        assert e == pytest.approx(radius * (1 - math.cos(a / radius)) * math.cos(bank), rel=1e-6)
        assert h == pytest.approx(offset / radius * math.cos(bank), rel=1e-6)
        assert x_minus_d == pytest.approx(radius * math.sin(offset / radius) - offset, abs=1e-9)
        assert de == pytest.approx(0.0, abs=1e-9)
        assert dh == pytest.approx(0.0, abs=1e-9)


@pytest.mark.parametrize(
    ("options", "message"),
    [
        ({"start_m": 0.5}, "start_m must put every wheelset on the track"),
        ({"duration_s": 30.0}, "duration_s must be in"),
        ({"speed": 0.0}, "speed must be a positive"),
        ({"method": "Euler"}, "unknown integration method"),
        ({"bolster_mass_kg": -500.0}, "bolster_mass_kg: must be greater than 0"),
        ({"wedge_angle_rad": "95 deg"}, "wedge_angle_rad: must be at most"),
        ({"springs_per_side": 1.5}, "springs_per_side: expected a whole number"),
        ({"tables": "apta"}, "tables must be a ContactTables"),
    ],
)
def test_bad_options_are_refused(options: dict, message: str) -> None:
    with pytest.raises(UsageError, match=message):
        simulate("three-piece", **{"duration_s": 0.2, **options})


def test_car_body_load_raises_wheel_loads_and_wedge_friction() -> None:
    """A car body (vertical load only) adds its weight to the wheels and, through the
    wedge springs, to the wedges: 30 t per bogie add 147 kN per wheelset and multiply
    the wedge force (≈ 0.66 kN empty) by about 56."""
    empty = simulate("three-piece", duration_s=0.2)
    loaded = simulate("three-piece", duration_s=0.2, car_body_mass_kg="30 t")
    load = {
        name: recording["wheelset_rear"].metadata["channels"]["suspension_vertical_load_N"][0]
        for name, recording in (("empty", empty), ("loaded", loaded))
    }
    assert load["loaded"] - load["empty"] == pytest.approx(15000 * 9.80665, rel=1e-9)
    wedge = {
        name: recording["side_frame_left"].metadata["channels"]["wedge_normal_force_front_N"][0]
        for name, recording in (("empty", empty), ("loaded", loaded))
    }
    assert wedge["empty"] == pytest.approx(540 * 9.80665 / 8, rel=1e-6)
    assert wedge["loaded"] / wedge["empty"] == pytest.approx(30540 / 540, rel=1e-6)
