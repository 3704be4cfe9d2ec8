"""Read KITTI odometry pose files (``poses/NN.txt``, told apart from CSV by content).

File layout: one pose a line, 12 numbers separated by white space: the row-major
3x4 matrix ``[R | t]`` of the camera (left camera 0) in the frame of its first
pose, ``r11 r12 r13 tx r21 r22 r23 ty r31 r32 r33 tz``. Positions in metres.
The file has no times: pass ``times=`` (KITTI's ``sequences/NN/times.txt``, one
time in seconds a line, one line per pose) or ``rate_hz=`` (sample ``i`` at
``i / rate_hz`` s; KITTI odometry is about 10 Hz).

Frames (the choice made for KITTI):

* World: KITTI's camera frame is x right, y down, z forward, so up is ``-y``.
  By default the reader applies :meth:`frenet.trajectory.Trajectory.with_up_axis`
  with ``up="-y"``, so the recording is in the toolkit's z-up world: x right,
  y forward (of the first pose), z up, and gravity acts along -z as the analysis
  expects. ``Recording.metadata["up"]`` records the axis applied. Do not also
  pass ``frenet analyze --up -y``: that would rotate a second time. ``up="z"``
  keeps the file's camera frame unchanged.
* Body: ``orientation`` rotates vehicle-style body axes into the world: x forward
  (camera z), y left (camera -x), z up (camera -y), so that track-relative yaw
  compares the viewing direction with the track. It is
  ``Rotation.from_matrix(R @ B)`` with ``B`` the camera-from-body matrix below,
  then the up rotation.

Errors name the file and line, e.g.
``00.txt: line 17: the 3x3 part is not a rotation (|R^T R - I| = 0.4, det R = 1.2)``.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from frenet.errors import DataError, UsageError
from frenet.trajectory import Recording, UpAxis
from ingest.plaintext import Rows, body_name, check_options, head, numbered_lines, split_rows

__all__ = ["BODY_AXES", "FIELDS", "looks_like_kitti", "read_kitti"]

#: The fields of a line, in file order.
FIELDS = (
    "r11", "r12", "r13", "tx",
    "r21", "r22", "r23", "ty",
    "r31", "r32", "r33", "tz",
)  # fmt: skip

#: Camera-from-body rotation: its columns are the body's x (forward = camera z),
#: y (left = camera -x) and z (up = camera -y) axes in camera coordinates.
BODY_AXES = np.array([[0.0, -1.0, 0.0], [0.0, 0.0, -1.0], [1.0, 0.0, 0.0]])

_NS_PER_S = 1_000_000_000
_OPTIONS = ("body", "rate_hz", "times", "up")
_UP_AXES = ("-y", "y", "z")
#: Largest |R^T R - I| entry (and |det R - 1|) accepted as a rotation.
_ROTATION_TOLERANCE = 0.01


def read_kitti(
    path: Path | str,
    *,
    times: Path | str | None = None,
    rate_hz: float | None = None,
    up: UpAxis = "-y",
    body: str | None = None,
    **unknown: Any,
) -> Recording:
    """Read a KITTI odometry pose file into a one-body Recording.

    Args:
        path: The pose file (12 numbers a line). It is only read, never changed.
        times: The times file: one time in seconds a line, as many lines as poses.
        rate_hz: Sampling rate in Hz, when there is no times file.
        up: Which input axis points up, made world +z (default ``"-y"``, KITTI's
            camera frame; ``"z"`` keeps the frame of the file).
        body: Name of the body (default: the file stem).
        **unknown: Any other option is a usage error.

    Returns:
        One Trajectory with positions and orientation (N, 4), scalar last, in the
        frames of the module docstring. ``Recording.metadata`` holds ``source``,
        ``format`` ("kitti"), ``times`` (path or None), ``rate_hz`` (or None),
        ``up`` and ``body_axes``.

    Raises:
        DataError: If a line has other than 12 fields, a field is not a finite
            number, a 3x3 part is not a rotation, the times file is malformed or its
            line count differs from the poses', or fewer than 2 poses remain; the
            message names the file and line.
        UsageError: If neither or both of ``times`` and ``rate_hz`` are given,
            ``rate_hz`` is not positive, ``up`` is unknown or an option is unknown.

    Warns:
        DataWarning: If the times were out of order or had gaps.
    """
    check_options("read_kitti", unknown, _OPTIONS)
    path = Path(path)
    name = body_name("read_kitti", body, path)
    if up not in _UP_AXES:
        raise UsageError(f"read_kitti: unknown up {up!r}; use one of {', '.join(_UP_AXES)}")
    if times is None and rate_hz is None:
        raise UsageError(
            f"{path}: KITTI poses carry no times; pass times=PATH (the sequence's times.txt, "
            f"one time in seconds a line) or rate_hz=HZ (e.g. rate_hz=10)"
        )
    if times is not None and rate_hz is not None:
        raise UsageError("read_kitti: pass times= or rate_hz=, not both")
    if rate_hz is not None and not (
        isinstance(rate_hz, (int, float)) and np.isfinite(rate_hz) and rate_hz > 0
    ):
        raise UsageError(f"read_kitti: rate_hz must be a positive number of Hz, got {rate_hz!r}")
    rows = split_rows(path, numbered_lines(path), FIELDS)
    values = rows.numbers(range(len(FIELDS)))
    matrices = values.reshape(-1, 3, 4)
    rotations = matrices[:, :, :3]
    _check_rotations(rows, rotations)
    stamps = _stamps(path, len(rows), times, rate_hz)

    from scipy.spatial.transform import Rotation

    orientation = np.asarray(Rotation.from_matrix(rotations @ BODY_AXES).as_quat())
    trajectory = rows.trajectory(
        name, stamps, {"position": matrices[:, :, 3], "orientation": orientation}
    )
    return Recording.of(
        trajectory.with_up_axis(up),
        source=str(path),
        format="kitti",
        times=None if times is None else str(times),
        rate_hz=None if rate_hz is None else float(rate_hz),
        up=up,
        body_axes="x forward (camera z), y left (camera -x), z up (camera -y)",
    )


def _check_rotations(rows: Rows, rotations: NDArray[np.float64]) -> None:
    """Raise at the first line whose 3x3 part (N, 3, 3) is not a rotation matrix."""
    gram = np.einsum("nji,njk->nik", rotations, rotations) - np.eye(3)
    error = np.abs(gram).max(axis=(1, 2))
    determinant = np.linalg.det(rotations)
    bad = (error > _ROTATION_TOLERANCE) | (np.abs(determinant - 1.0) > _ROTATION_TOLERANCE)
    if bad.any():
        row = int(np.argmax(bad))
        raise rows.fail(
            row,
            f": the 3x3 part is not a rotation (|R^T R - I| = {error[row]:.3g}, "
            f"det R = {determinant[row]:.3g})",
        )


def _stamps(
    path: Path, count: int, times: Path | str | None, rate_hz: float | None
) -> NDArray[np.int64]:
    """Return the absolute time of each of ``count`` poses in ns, shape (count,)."""
    if times is not None:
        times_path = Path(times)
        rows = split_rows(times_path, numbered_lines(times_path), ("time_s",))
        if len(rows) != count:
            raise DataError(
                f"{times_path}: {len(rows)} times for {count} poses in {path}; "
                f"need one time per pose"
            )
        return rows.stamps_ns(0, _NS_PER_S)
    assert rate_hz is not None
    steps = np.arange(count, dtype=np.float64) * (_NS_PER_S / float(rate_hz))
    return np.asarray(np.rint(steps), dtype=np.int64)


def looks_like_kitti(path: Path) -> bool:
    """Whether the first lines of ``path`` look like KITTI poses.

    True when each of the first (up to 5) non-comment lines holds 12 numbers
    separated by white space whose 3x3 part is a rotation (within 0.01). Reads
    only the start of the file and never raises.
    """
    lines = head(path)
    if not lines:
        return False
    for line in lines:
        fields = line.split()
        if len(fields) != len(FIELDS):
            return False
        try:
            rotation = np.array(fields, dtype=np.float64).reshape(3, 4)[:, :3]
        except ValueError:
            return False
        if not np.isfinite(rotation).all():
            return False
        error = np.abs(rotation.T @ rotation - np.eye(3)).max()
        if error > _ROTATION_TOLERANCE or abs(np.linalg.det(rotation) - 1.0) > _ROTATION_TOLERANCE:
            return False
    return True
