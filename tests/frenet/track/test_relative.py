"""Track-relative columns and the track-plane force balance on analytic motions."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from frenet.errors import DataError, DataWarning
from frenet.track import Section, Track, track_forces, track_relative
from frenet.track.relative import TRACK_FORCE_COLUMNS, TRACK_RELATIVE_COLUMNS

G = 9.80665
MASS = 1568.0  # seed concept wheelset, kg


def _follower(
    track: Track, s: np.ndarray, height: float, speed: float
) -> tuple[np.ndarray, np.ndarray]:
    """Position and velocity of a point `height` above the centreline along U, moving at `speed`."""
    step = 1e-4

    def path(values: np.ndarray) -> np.ndarray:
        state = track.evaluate(values)
        return state.position + height * state.up

    ahead = path(np.minimum(s + step, track.length))
    behind = path(np.maximum(s - step, 0.0))
    span = np.minimum(s + step, track.length) - np.maximum(s - step, 0.0)
    return path(s), speed * (ahead - behind) / span[:, None]


def test_body_following_the_canted_centreline(seed: Track, away_from_joints) -> None:
    s = np.linspace(0.0, 300.0, 6001)
    position, velocity = _follower(seed, s, 0.457, 15.0)
    columns = track_relative(seed, position, velocity)
    assert list(columns) == [name for name in TRACK_RELATIVE_COLUMNS if name != "yaw_relative_rad"]
    assert np.abs(columns["lateral_offset_m"]).max() <= 1e-6
    np.testing.assert_allclose(columns["vertical_offset_m"], 0.457, atol=1e-6)
    clear = away_from_joints(s, 2e-4)
    # On tangents and the curve the frame turns only about U: t = T exactly.
    steady = clear & ((s < 30) | ((s > 90) & (s < 180)) | (s > 240))
    assert np.abs(columns["r_s1"][steady] - 1.0).max() < 1e-9
    # In the spirals the banking frame rolls, so the point above moves a little sideways.
    assert np.abs(columns["r_s1"][clear] - 1.0).max() < 1e-6
    np.testing.assert_allclose(columns["velocity_angle_rad"][steady], 0.0, atol=1e-7)
    assert np.isnan(columns["angle_of_attack_rad"]).all()  # no orientation
    bank = columns["track_bank_rad"]
    in_curve = (s > 90) & (s < 180)
    np.testing.assert_allclose(bank[in_curve], np.arctan(0.0762 / 1.435), rtol=1e-12)
    assert (bank[s < 30] == 0).all()
    assert columns["section"][0] == "0:tangent"
    assert columns["section"][3000] == "2:curve"
    assert set(columns["section"]) == {"0:tangent", "1:spiral", "2:curve", "3:spiral", "4:tangent"}


def test_seed_wheelset_track_forces_in_the_curve(seed: Track) -> None:
    s = np.array([10.0, 60.0, 135.0, 270.0])
    state = seed.evaluate(s)
    position = state.position + 0.457 * state.up
    columns = track_relative(seed, position, 15.0 * state.tangent)
    np.testing.assert_allclose(columns["forward_speed_mps"], 15.0, rtol=1e-12)
    forces = track_forces(columns, MASS)
    assert list(forces) == list(TRACK_FORCE_COLUMNS)
    centrifugal = forces["track_centrifugal_force_N"]
    assert centrifugal[2] == pytest.approx(1568 * 15**2 / 582, rel=1e-9)
    assert centrifugal[2] == pytest.approx(606.2, abs=0.05)
    assert centrifugal[1] == pytest.approx(606.19 / 2, rel=1e-3)  # mid-spiral: κ = 1/(2R)
    assert centrifugal[0] == 0.0
    assert centrifugal[3] == 0.0
    bank = np.arctan(0.0762 / 1.435)
    assert forces["track_gravity_N"][2] == pytest.approx(MASS * G * np.sin(bank), rel=1e-12)
    balance = forces["track_balance_speed_mps"]
    assert balance[2] == pytest.approx(17.4, abs=0.05)
    assert balance[2] == pytest.approx(np.sqrt(G * 582 * 0.0762 / 1.435), rel=1e-12)
    assert balance[1] == pytest.approx(balance[2], rel=1e-12)  # κ and h ramp together
    assert np.isnan(balance[[0, 3]]).all()
    # Below the balance speed: cant excess (negative deficiency); the low rail takes the rest.
    assert forces["cant_deficiency_rad"][2] == pytest.approx(
        np.arctan(225 / 582 / G) - bank, rel=1e-12
    )
    assert forces["cant_deficiency_rad"][2] < 0
    assert forces["unbalanced_lateral_accel_mps2"][2] == pytest.approx(
        225 / 582 * np.cos(bank) - G * np.sin(bank), rel=1e-12
    )


def test_balance_speed_zeroes_cant_deficiency_and_unbalanced_acceleration(seed: Track) -> None:
    state = seed.evaluate([135.0])
    balance = np.sqrt(G * 582 * 0.0762 / 1.435)
    columns = track_relative(seed, state.position, balance * state.tangent)
    forces = track_forces(columns, None)
    assert forces["cant_deficiency_rad"][0] == pytest.approx(0.0, abs=1e-15)
    assert forces["unbalanced_lateral_accel_mps2"][0] == pytest.approx(0.0, abs=1e-13)
    assert np.isnan(forces["track_centrifugal_force_N"]).all()
    assert np.isnan(forces["track_gravity_N"]).all()
    assert forces["track_balance_speed_mps"][0] == pytest.approx(balance, rel=1e-12)


def test_right_curve_signs() -> None:
    track = Track(
        [Section("curve", 100.0, "right", radius_m=300.0, superelevation_m=0.1)], pivot="centreline"
    )
    state = track.evaluate([50.0])
    columns = track_relative(track, state.position, 20.0 * state.tangent)
    forces = track_forces(columns, 1000.0)
    assert columns["track_curvature_1pm"][0] == pytest.approx(-1 / 300)
    bank = np.arcsin(0.1 / 1.5)  # the default: h over the rail-head centres, 1.500 m
    assert columns["track_bank_rad"][0] == pytest.approx(-bank)
    assert columns["superelevation_m"][0] == pytest.approx(-0.1)
    assert forces["track_centrifugal_force_N"][0] == pytest.approx(-1000 * 400 / 300)
    assert forces["track_gravity_N"][0] < 0
    assert forces["track_balance_speed_mps"][0] == pytest.approx(np.sqrt(G * 300 * np.tan(bank)))


@pytest.mark.parametrize("angle", [0.01, -0.004, 0.3])
def test_angle_of_attack_and_relative_yaw_are_signed_left(seed: Track, angle: float) -> None:
    state = seed.evaluate([60.0, 135.0, 270.0])
    direction = np.cos(angle) * state.tangent + np.sin(angle) * state.lateral
    velocity = 12.0 * direction
    yaw = -0.5 * angle
    body_x = np.cos(yaw) * state.tangent + np.sin(yaw) * state.lateral
    matrices = np.stack([body_x, np.cross(state.up, body_x), state.up], axis=2)
    quaternions = Rotation.from_matrix(matrices).as_quat()  # scalar-last
    columns = track_relative(seed, state.position, velocity, orientation=quaternions)
    np.testing.assert_allclose(columns["velocity_angle_rad"], angle, atol=1e-12)
    np.testing.assert_allclose(columns["angle_of_attack_rad"], yaw, atol=1e-12)
    np.testing.assert_allclose(columns["yaw_relative_rad"], yaw, atol=1e-12)
    np.testing.assert_allclose(columns["r_s1"], np.cos(angle), atol=1e-12)
    np.testing.assert_allclose(columns["forward_speed_mps"], 12.0 * np.cos(angle), atol=1e-11)


def _quaternions(body_x: np.ndarray, up: np.ndarray) -> np.ndarray:
    matrices = np.stack([body_x, np.cross(up, body_x), up], axis=2)
    return Rotation.from_matrix(matrices).as_quat()  # scalar-last


def test_angle_of_attack_is_the_yaw_in_steady_curving(seed: Track) -> None:
    # The wheelset's centre follows the curve (velocity along T) while the wheelset is yawed
    # by −0.242° against it: the angle of attack is the yaw, the velocity angle is zero.
    state = seed.evaluate(np.linspace(100.0, 170.0, 8))
    yaw = np.radians(-0.242)
    body_x = np.cos(yaw) * state.tangent + np.sin(yaw) * state.lateral
    columns = track_relative(
        seed, state.position, 17.4 * state.tangent, orientation=_quaternions(body_x, state.up)
    )
    np.testing.assert_allclose(columns["angle_of_attack_rad"], yaw, atol=1e-12)
    np.testing.assert_allclose(columns["velocity_angle_rad"], 0.0, atol=1e-12)


def test_angle_of_attack_of_a_body_running_backwards(seed: Track) -> None:
    # An axle has no front: x_b against −T gives the same angle of the line, folded.
    state = seed.evaluate([135.0])
    yaw = 0.01
    body_x = -(np.cos(yaw) * state.tangent + np.sin(yaw) * state.lateral)
    columns = track_relative(
        seed, state.position, -10.0 * state.tangent, orientation=_quaternions(body_x, state.up)
    )
    assert columns["angle_of_attack_rad"][0] == pytest.approx(yaw, abs=1e-12)
    assert abs(columns["yaw_relative_rad"][0]) == pytest.approx(np.pi - yaw, abs=1e-12)
    assert abs(columns["velocity_angle_rad"][0]) == pytest.approx(np.pi, abs=1e-12)


def test_given_tangent_and_stationary_samples(seed: Track) -> None:
    state = seed.evaluate([10.0, 20.0])
    velocity = np.array([[0.0, 0.0, 0.0], 3.0 * state.tangent[1]])
    columns = track_relative(seed, state.position, velocity)
    assert np.isnan(columns["r_s1"][0])
    assert np.isnan(columns["velocity_angle_rad"][0])
    assert columns["r_s1"][1] == pytest.approx(1.0, abs=1e-15)
    tangent = np.array([state.tangent[0], [np.nan] * 3])
    given = track_relative(seed, state.position, velocity, tangent=tangent)
    assert given["r_s1"][0] == pytest.approx(1.0, abs=1e-15)
    assert given["forward_speed_mps"][0] == 0.0
    assert np.isnan(given["r_s1"][1])


def test_samples_beyond_the_track_get_nan_columns(seed: Track) -> None:
    state = seed.evaluate([0.0, 5.0])
    position = np.array([state.position[0] - 1.0 * state.tangent[0], state.position[1]])
    with pytest.warns(DataWarning, match="1 samples before its start"):
        columns = track_relative(seed, position, 10.0 * state.tangent)
    forces = track_forces(columns, MASS)
    assert columns["section"][0] == ""
    assert columns["section"][1] == "0:tangent"
    for name in (
        "s_track_m",
        "track_curvature_1pm",
        "r_s1",
        "forward_speed_mps",
        "velocity_angle_rad",
    ):
        assert np.isnan(columns[name][0]), name
        assert np.isfinite(columns[name][1]), name
    assert all(np.isnan(values[0]) for values in forces.values())


def test_bad_inputs_are_refused(seed: Track) -> None:
    position = seed.evaluate([5.0, 6.0]).position
    with pytest.raises(DataError, match=r"velocity must have shape \(2, 3\)"):
        track_relative(seed, position, np.zeros((3, 3)))
    with pytest.raises(DataError, match=r"orientation must have shape \(2, 4\)"):
        track_relative(seed, position, np.zeros((2, 3)), orientation=np.zeros((2, 3)))
    with pytest.raises(DataError, match="lack 'forward_speed_mps'"):
        track_forces({"track_curvature_1pm": np.zeros(2)}, MASS)
    columns = track_relative(seed, position, np.ones((2, 3)))
    with pytest.raises(DataError, match="mass must be a positive number"):
        track_forces(columns, -1.0)


def test_cant_deficiency_is_positive_above_balance_speed_on_either_hand() -> None:
    from frenet.track import Section, Track

    for hand in ("left", "right"):
        track = Track(
            [
                Section("tangent", 10.0),
                Section("curve", 100.0, hand, radius_m=582.0, superelevation_m=0.0762),
            ]
        )
        state = track.evaluate([60.0])
        forces = track_forces(track_relative(track, state.position, 20.0 * state.tangent), MASS)
        bank = np.arcsin(0.0762 / 1.5)
        expected = np.arctan(20.0**2 / 582.0 / G) - bank  # 20 m/s > 17.0 m/s balance speed
        assert forces["cant_deficiency_rad"][0] == pytest.approx(expected, rel=1e-12), hand
        assert forces["cant_deficiency_rad"][0] > 0
