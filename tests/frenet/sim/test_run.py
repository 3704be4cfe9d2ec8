"""simulate(): the Recording it returns, exact kinematics, options and refusals."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from frenet.errors import UsageError
from frenet.sim import CHANNELS, simulate
from frenet.sim.contact import ContactTables
from frenet.sim.recording import wheelset_kinematics
from frenet.sim.wheelset import WheelsetModel, WheelsetParameters
from frenet.track import get_track
from frenet.trajectory import Recording


def test_recording_holds_the_wheelset_track_and_channels(concept_recording: Recording) -> None:
    body = concept_recording["wheelset"]
    assert concept_recording.names == ["wheelset"]
    assert concept_recording.track.name == "seed-300m"
    assert body.mass == 1568.0
    assert body.frame_id == "world"
    # 200 Hz over the whole track: 300 m at 15 m/s is 20 s.
    assert len(body) == 4001
    assert body.t[1] - body.t[0] == pytest.approx(0.005)
    assert body.duration == pytest.approx(20.0)
    channels = body.metadata["channels"]
    assert set(channels) == set(CHANNELS)
    for name, values in channels.items():
        assert values.shape == (len(body),), name
        assert not values.flags.writeable
    assert channels["flange_contact_left"].dtype == bool
    assert channels["s_m"][-1] == pytest.approx(300.0)
    meta = concept_recording.metadata
    assert meta["source"] == "sim:wheelset?speed=15&track=seed-300m"
    assert meta["format"] == "sim"
    assert meta["parameters"]["mass_kg"] == 1568.0
    assert meta["contact"]["flangeway_clearance_m"] == pytest.approx(0.0119, abs=5e-4)
    # Normal forces carry the weight; the quaternions are unit and scalar-last.
    weight = 1568.0 * 9.80665
    total = channels["normal_force_left_N"] + channels["normal_force_right_N"]
    assert np.median(total) == pytest.approx(weight, rel=0.01)
    assert np.linalg.norm(body.orientation, axis=1) == pytest.approx(1.0)


def test_position_follows_the_track_offsets(concept_recording: Recording) -> None:
    body = concept_recording["wheelset"]
    channels = body.metadata["channels"]
    track = concept_recording.track
    projection = track.project(body.position)
    inside = np.isfinite(projection.s_track_m)
    assert projection.lateral_offset_m[inside] == pytest.approx(
        channels["lateral_offset_m"][inside], abs=2e-6
    )
    assert projection.vertical_offset_m[inside] == pytest.approx(
        channels["centre_height_m"][inside], abs=2e-6
    )


def test_orientation_is_the_track_frame_turned_by_yaw_and_roll(
    concept_recording: Recording,
) -> None:
    body = concept_recording["wheelset"]
    channels = body.metadata["channels"]
    state = concept_recording.track.evaluate(channels["s_m"])
    axes = Rotation.from_quat(body.orientation).as_matrix()
    forward, axle = axes[:, :, 0], axes[:, :, 1]
    # On a joint the track frame kinks (the low-rail pivot); compare elsewhere.
    away = ~np.isin(channels["s_m"], concept_recording.track.section_starts_m)
    along = np.einsum("ij,ij->i", forward, state.tangent)
    yaw = np.arctan2(np.einsum("ij,ij->i", forward, state.lateral), along)
    assert yaw[away] == pytest.approx(channels["yaw_rad"][away], abs=1e-8)
    roll = np.arcsin(np.einsum("ij,ij->i", axle, state.up))
    assert roll[away] == pytest.approx(channels["roll_rad"][away], abs=1e-8)


def _central(values: np.ndarray, h: float) -> np.ndarray:
    """4th-order central difference of samples spaced h apart (drops two at each end)."""
    return (values[:-4] - 8 * values[1:-3] + 8 * values[3:-1] - values[4:]) / (12 * h)


def _relative(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return np.linalg.norm(a - b, axis=1) / np.linalg.norm(b, axis=1)


@pytest.mark.parametrize("start", [5.0, 55.0, 120.0])
def test_kinematics_are_exact_derivatives_of_the_position(
    start: float, apta_tables: ContactTables
) -> None:
    """Velocity and acceleration from the states against a fine difference of positions.

    States are smooth analytic functions here so that the check isolates the kinematic
    map (eq. 2 of frenet.sim.wheelset) on a tangent, a spiral (cant ramp) and the curve.
    """
    model = WheelsetModel(get_track("seed-300m"), apta_tables, WheelsetParameters(), 15.0, start)
    h = 1e-3
    t = np.arange(0.0, 0.5, h)
    omega = 5.7
    y = 0.008 * np.sin(omega * t + 0.3)
    yd = 0.008 * omega * np.cos(omega * t + 0.3)
    ydd = -(omega**2) * y
    psi = 0.004 * np.cos(omega * t)
    states = np.vstack([y, psi, yd, np.zeros_like(t), np.zeros_like(t)])
    kin = wheelset_kinematics(model, t, states, ydd)
    velocity = _central(kin["position"], h)
    acceleration = _central(kin["velocity"], h)
    assert _relative(velocity, kin["velocity"][2:-2]).max() < 1e-6
    assert _relative(acceleration, kin["acceleration"][2:-2]).max() < 1e-6


@pytest.mark.parametrize(("start", "offset"), [(60.0, -0.003), (150.0, -0.0111)])
def test_simulated_kinematics_match_fine_differences(start: float, offset: float) -> None:
    """The recorded velocity is the derivative of the recorded position, and the recorded
    acceleration that of the velocity, to < 1e-6 (sampled at 1 kHz, tight tolerance).

    The first 0.1 s are left out: the fast creep modes (decay rates 200 to 400 1/s) set
    off by the initial state make the 1 ms differences themselves inaccurate there.
    """
    recording = simulate(
        start_m=start, duration_s=0.6, sample_rate_hz=1000.0, rtol=1e-10,
        lateral_offset_m=offset, lateral_velocity_mps=0.0,
    )  # fmt: skip
    body = recording["wheelset"]
    h = body.t[1] - body.t[0]
    keep = body.t[2:-2] > 0.1
    velocity = _central(body.position, h)[keep]
    acceleration = _central(body.velocity, h)[keep]
    assert _relative(velocity, body.velocity[2:-2][keep]).max() < 1e-6
    assert _relative(acceleration, body.acceleration[2:-2][keep]).max() < 1e-6


def test_runs_are_deterministic() -> None:
    first = simulate(duration_s=2.0)["wheelset"]
    second = simulate(duration_s=2.0)["wheelset"]
    assert np.array_equal(first.position, second.position)
    assert np.array_equal(
        first.metadata["channels"]["normal_force_left_N"],
        second.metadata["channels"]["normal_force_left_N"],
    )


def test_options_change_the_run() -> None:
    recording = simulate(
        "cone", track="seed-300m", speed=10.0, duration_s=1.0, sample_rate_hz=50.0, mass_kg=1000.0
    )
    body = recording["wheelset"]
    assert len(body) == 51
    assert body.mass == 1000.0
    assert recording.metadata["contact"]["name"] == "pure cone γ = 0.05"
    assert body.metadata["channels"]["lateral_offset_m"][0] == 0.001
    assert body.metadata["channels"]["s_m"][-1] == pytest.approx(10.0)


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"preset": "bogie"}, "unknown preset"),
        ({"springs": 3}, "unknown simulation option 'springs'"),
        ({"speed": -1.0}, "speed must be a positive"),
        ({"duration_s": 50.0}, "duration_s must be in"),
        ({"mass_kg": 0.0}, "mass_kg must be a positive"),
        ({"sample_rate_hz": 0.0}, "sample_rate_hz must be a positive"),
        ({"track": "no-such-track"}, "unknown track"),
        ({"profiles": "nope"}, "unknown profile pair"),
    ],
)
def test_bad_options_are_refused(kwargs: dict, message: str) -> None:
    with pytest.raises(UsageError, match=message):
        simulate(**{"duration_s": 1.0, **kwargs})


def test_a_wheelset_thrown_at_its_flange_is_refused() -> None:
    with pytest.raises(UsageError, match=r"left the contact model at t = .* flange overlap"):
        simulate(lateral_velocity_mps=1.0, duration_s=1.0)


def test_sampling_covers_the_requested_duration() -> None:
    body = simulate("cone", duration_s=1.0, sample_rate_hz=200.0)["wheelset"]
    assert body.t[-1] == pytest.approx(1.0)
    assert math.isclose(body.t[1], 0.005)
