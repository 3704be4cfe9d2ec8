"""Read TUM RGB-D trajectory files (``.tum``, and ``.txt`` told apart by content).

File layout: one pose a line, ``timestamp tx ty tz qx qy qz qw`` separated by
white space. Lines starting with ``#`` are comments; blank lines are skipped.

* ``timestamp``: time in seconds (the Unix epoch in the TUM RGB-D ground truth),
  read exactly from its decimal text to the nanosecond.
* ``tx ty tz``: position in metres, world frame.
* ``qx qy qz qw``: orientation, scalar last, rotating body axes into the world
  frame; the toolkit's own order, so taken unchanged.

The world frame is taken as written, z up like everywhere in the toolkit. For a
file whose up axis is y or -y (a camera-frame estimate), apply
:meth:`frenet.trajectory.Trajectory.with_up_axis` (``frenet analyze --up``).

Repeated time stamps (real TUM files such as ``fr2/desk`` have them) are handled
as for CSV files, by :func:`ingest.timebase.regularize_time`: rows are sorted, a
row repeating an earlier one exactly is dropped with a DataWarning that counts
them, and two rows at one time in different places are an error naming both
lines.

Errors name the file and line, e.g.
``fr1_xyz.txt: line 17: expected 8 fields (timestamp tx ty tz qx qy qz qw), found 7``.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from frenet.trajectory import Recording
from ingest.plaintext import body_name, check_options, head, numbered_lines, split_rows

__all__ = ["FIELDS", "looks_like_tum", "read_tum"]

#: The fields of a line, in file order.
FIELDS = ("timestamp", "tx", "ty", "tz", "qx", "qy", "qz", "qw")

_NS_PER_S = 1_000_000_000
_OPTIONS = ("body",)
_PROBE_QUATERNION_TOLERANCE = 0.01


def read_tum(path: Path | str, *, body: str | None = None, **unknown: Any) -> Recording:
    """Read a TUM trajectory file into a one-body Recording.

    Args:
        path: The ``.tum`` or ``.txt`` file. It is only read, never changed.
        body: Name of the body (default: the file stem).
        **unknown: Any other option is a usage error.

    Returns:
        One Trajectory with positions and orientation (N, 4), scalar last.
        ``Recording.metadata`` holds ``source`` and ``format`` ("tum"); the
        trajectory's metadata holds ``source`` and the
        :class:`ingest.timebase.TimeReport` fields.

    Raises:
        DataError: If the file holds fewer than 2 poses, a line has other than 8
            fields, a field is not a finite number, a quaternion is zero or two lines
            share a time stamp but differ; the message names the file and line.
        UsageError: If an option is unknown or ``body`` is not a non-empty name.

    Warns:
        DataWarning: If lines were sorted, exact repeats dropped or time gaps found.
    """
    check_options("read_tum", unknown, _OPTIONS)
    path = Path(path)
    name = body_name("read_tum", body, path)
    rows = split_rows(path, numbered_lines(path), FIELDS)
    values = rows.numbers(range(1, len(FIELDS)))
    orientation = values[:, 3:7]
    rows.check_quaternions(orientation, "qx qy qz qw")
    trajectory = rows.trajectory(
        name,
        rows.stamps_ns(0, _NS_PER_S),
        {"position": values[:, 0:3], "orientation": orientation},
    )
    return Recording.of(trajectory, source=str(path), format="tum")


def looks_like_tum(path: Path) -> bool:
    """Whether the first data lines of ``path`` look like a TUM trajectory.

    True when each of the first (up to 5) non-comment lines holds 8 numbers
    separated by white space, the last four a unit quaternion (within 1 %).
    Reads only the start of the file and never raises.
    """
    lines = head(path)
    if not lines:
        return False
    for line in lines:
        fields = line.split()
        if len(fields) != len(FIELDS):
            return False
        try:
            numbers = np.array(fields, dtype=np.float64)
        except ValueError:
            return False
        norm = float(np.linalg.norm(numbers[4:]))
        if not np.isfinite(numbers).all() or abs(norm - 1.0) > _PROBE_QUATERNION_TOLERANCE:
            return False
    return True
