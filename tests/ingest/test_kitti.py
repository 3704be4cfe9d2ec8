"""KITTI odometry poses: camera frame to z up, body axes, times, errors and the probe."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest
from analytic_curves import circle
from scipy.spatial.transform import Rotation

from frenet.analysis import analyze
from frenet.errors import DataError, UsageError
from ingest.kitti import BODY_AXES, looks_like_kitti, read_kitti

RADIUS_M = 80.0
SPEED_MPS = 8.0
RATE_HZ = 10.0
#: World (x right, y forward, z up) from KITTI camera (x right, y down, z forward).
WORLD_FROM_CAMERA = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, -1.0, 0.0]])


def _exact(message: str) -> str:
    return f"^{re.escape(message)}$"


def _write_poses(path: Path, matrices: np.ndarray) -> None:
    """Write 3x4 matrices (N, 3, 4) as KITTI lines of 12 numbers."""
    lines = [" ".join(repr(float(v)) for v in matrix.ravel()) for matrix in matrices]
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")


def _circle_poses(path: Path) -> tuple[np.ndarray, np.ndarray, Rotation]:
    """Write a left circle in the horizontal plane as seen by a forward camera.

    Returns:
        t (N,), world positions (N, 3) and world-from-body rotations (N) of the
        vehicle (x forward, y left, z up), with the first pose at the origin
        heading world +y (camera z).
    """
    curve = circle(RADIUS_M, SPEED_MPS, duration=40.0, rate_hz=RATE_HZ)
    heading = Rotation.from_euler("z", np.pi / 2)  # the circle starts along +x; turn to +y
    position = heading.apply(curve.position)
    body = heading * Rotation.from_euler("z", (curve.t * SPEED_MPS / RADIUS_M)[:, None])
    camera_from_world = WORLD_FROM_CAMERA.T
    matrices = np.empty((curve.t.size, 3, 4))
    matrices[:, :, :3] = camera_from_world @ body.as_matrix() @ BODY_AXES.T
    matrices[:, :, 3] = position @ camera_from_world.T
    _write_poses(path, matrices)
    return curve.t, position, body


def test_camera_frame_becomes_z_up_with_vehicle_body_axes(tmp_path: Path) -> None:
    path = tmp_path / "00.txt"
    t, position, body = _circle_poses(path)
    # KITTI ground truth starts at the identity pose.
    np.testing.assert_allclose(np.loadtxt(path)[0], np.eye(3, 4).ravel(), atol=1e-15)
    recording = read_kitti(path, rate_hz=RATE_HZ)
    assert recording.metadata["format"] == "kitti"
    assert recording.metadata["up"] == "-y"
    assert recording.metadata["rate_hz"] == RATE_HZ
    assert recording.metadata["times"] is None
    trajectory = recording["00"]
    np.testing.assert_allclose(trajectory.t, t, rtol=0, atol=1e-12)
    assert trajectory.start_ns == 0
    np.testing.assert_allclose(trajectory.position, position, rtol=0, atol=1e-9)
    read = Rotation.from_quat(trajectory.orientation)
    np.testing.assert_allclose((read.inv() * body).magnitude(), 0.0, atol=1e-9)
    # The first pose is the identity: forward (camera z) is world +y, up is +z.
    first = read[0].as_matrix()
    np.testing.assert_allclose(first[:, 0], [0, 1, 0], atol=1e-12)
    np.testing.assert_allclose(first[:, 2], [0, 0, 1], atol=1e-12)


def test_up_z_keeps_the_camera_frame(tmp_path: Path) -> None:
    path = tmp_path / "00.txt"
    _write_poses(path, np.array([np.eye(3, 4), np.hstack([np.eye(3), [[1.0], [2.0], [3.0]]])]))
    trajectory = read_kitti(path, rate_hz=10, up="z")["00"]
    np.testing.assert_array_equal(trajectory.position, [[0, 0, 0], [1, 2, 3]])
    np.testing.assert_allclose(Rotation.from_quat(trajectory.orientation[0]).as_matrix(), BODY_AXES)
    default = read_kitti(path, rate_hz=10)["00"]
    np.testing.assert_allclose(default.position[1], [1, 3, -2], atol=1e-15)


def test_analysis_of_a_circle_finds_its_curvature_and_no_bank(tmp_path: Path) -> None:
    path = tmp_path / "05.txt"
    _circle_poses(path)
    frame = analyze(read_kitti(path, rate_hz=RATE_HZ)).frames["05"]
    inner = frame.iloc[20:-20]  # 2 s off each end
    np.testing.assert_allclose(inner["curvature_1pm"], 1.0 / RADIUS_M, rtol=1e-3)
    # Left turn in a z-up world: positive signed curvature, binormal up.
    assert (inner["curvature_signed_1pm"] > 0).all()
    np.testing.assert_allclose(inner["binormal_z"], 1.0, atol=1e-6)


def test_times_file_gives_the_times(tmp_path: Path) -> None:
    path = tmp_path / "poses.txt"
    matrices = np.tile(np.eye(3, 4), (3, 1, 1))
    matrices[:, 2, 3] = [0.0, 1.0, 2.5]
    _write_poses(path, matrices)
    times = tmp_path / "times.txt"
    times.write_text("0.000000e+00\n1.036594e-01\n2.072549e-01\n", encoding="utf-8")
    recording = read_kitti(path, times=times, body="car")
    assert recording.metadata["times"] == str(times)
    assert recording.metadata["rate_hz"] is None
    trajectory = recording["car"]
    np.testing.assert_allclose(trajectory.t, [0.0, 0.1036594, 0.2072549], rtol=0, atol=1e-15)
    np.testing.assert_array_equal(trajectory.position[:, 1], [0.0, 1.0, 2.5])


def test_without_times_or_rate_the_error_names_both_options(tmp_path: Path) -> None:
    path = tmp_path / "00.txt"
    _write_poses(path, np.tile(np.eye(3, 4), (2, 1, 1)))
    with pytest.raises(UsageError, match=r"pass times=PATH .* or rate_hz=HZ") as caught:
        read_kitti(path)
    assert str(caught.value).startswith(f"{path}: KITTI poses carry no times")
    with pytest.raises(UsageError, match="not both"):
        read_kitti(path, times=path, rate_hz=10)
    for rate in (0, -1.0, float("nan"), "10"):
        with pytest.raises(UsageError, match="rate_hz must be a positive number"):
            read_kitti(path, rate_hz=rate)  # type: ignore[arg-type]
    with pytest.raises(UsageError, match="unknown up 'x'"):
        read_kitti(path, rate_hz=10, up="x")  # type: ignore[arg-type]
    with pytest.raises(UsageError, match="unknown option 'speed'"):
        read_kitti(path, rate_hz=10, speed=3)


def test_times_file_errors_name_that_file(tmp_path: Path) -> None:
    path = tmp_path / "00.txt"
    _write_poses(path, np.tile(np.eye(3, 4), (3, 1, 1)))
    times = tmp_path / "times.txt"
    times.write_text("0.0\n0.1\n", encoding="utf-8")
    with pytest.raises(
        DataError, match=_exact(f"{times}: 2 times for 3 poses in {path}; need one time per pose")
    ):
        read_kitti(path, times=times)
    times.write_text("0.0\n0.1\nx\n", encoding="utf-8")
    with pytest.raises(
        DataError, match=_exact(f'{times}: line 3, field 1 (time_s): "x" is not a number')
    ):
        read_kitti(path, times=times)


@pytest.mark.parametrize(
    ("second", "message"),
    [
        (
            "1 0 0 0 0 1 0 0 0 0 1",
            "line 2: expected 12 fields (r11 r12 r13 tx r21 r22 r23 ty r31 r32 r33 tz), found 11",
        ),
        ("1 0 0 0 0 1 0 y 0 0 1 0", 'line 2, field 8 (ty): "y" is not a number'),
        (
            "2 0 0 0 0 1 0 0 0 0 1 0",
            "line 2: the 3x3 part is not a rotation (|R^T R - I| = 3, det R = 2)",
        ),
        (
            "-1 0 0 0 0 1 0 0 0 0 1 0",
            "line 2: the 3x3 part is not a rotation (|R^T R - I| = 0, det R = -1)",
        ),
    ],
)
def test_malformed_lines_are_named(tmp_path: Path, second: str, message: str) -> None:
    path = tmp_path / "00.txt"
    path.write_text(f"1 0 0 0 0 1 0 0 0 0 1 0\n{second}\n", encoding="utf-8")
    with pytest.raises(DataError, match=_exact(f"{path}: {message}")):
        read_kitti(path, rate_hz=10)


def test_probe_tells_kitti_from_other_text_files(tmp_path: Path) -> None:
    kitti = tmp_path / "00.txt"
    _circle_poses(kitti)
    tum = tmp_path / "tum.txt"
    tum.write_text("1.0 0 0 0 0 0 0 1\n", encoding="utf-8")
    twelve = tmp_path / "twelve.txt"
    twelve.write_text("1 2 3 4 5 6 7 8 9 10 11 12\n", encoding="utf-8")
    csv = tmp_path / "run.txt"
    csv.write_text("t,x,y,z\n0,1,2,3\n", encoding="utf-8")
    assert looks_like_kitti(kitti)
    for other in (tum, twelve, csv, tmp_path, tmp_path / "missing.txt"):
        assert not looks_like_kitti(other), other
