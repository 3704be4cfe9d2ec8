"""Read EuRoC / ASL ground-truth CSV files (``data.csv``, told apart by content).

File layout: a header line, then one sample a line, separated by commas. Header
names are matched case-insensitively, without the leading ``#`` and the unit in
brackets (``#timestamp [ns]`` is ``timestamp``, ``p_RS_R_x [m]`` is ``p_RS_R_x``):

* ``timestamp``: time in integer nanoseconds (the Unix epoch), read exactly.
* ``p_RS_R_x, p_RS_R_y, p_RS_R_z``: position of the sensor body S in the world
  frame R, in metres.
* ``q_RS_w, q_RS_x, q_RS_y, q_RS_z``: optional, all four or none: orientation of
  S in R, **scalar first** in the file; the reader reorders it to the toolkit's
  scalar-last ``(x, y, z, w)``.
* ``v_RS_R_x, v_RS_R_y, v_RS_R_z``: optional, all three or none: velocity of S in
  the world frame R, m/s, kept as the trajectory's recorded velocity.

Other columns (the gyroscope and accelerometer biases ``b_w_RS_S_*``,
``b_a_RS_S_*``) are ignored; their names go to ``metadata["ignored_columns"]``.
The world frame R (Vicon or Leica) is z up, as the toolkit expects; the body axes
are those of the sensor frame S (the IMU), not necessarily x forward.

Errors name the file and line, e.g.
``data.csv: line 17, field 3 (p_RS_R_y): "abc" is not a number``.
"""

from __future__ import annotations

import re
from pathlib import Path
from typing import Any

import numpy as np

from frenet.errors import DataError
from frenet.trajectory import Recording
from ingest.plaintext import body_name, check_options, head, numbered_lines, split_rows

__all__ = ["ORIENTATION", "POSITION", "VELOCITY", "looks_like_euroc", "read_euroc"]

#: Column names (as matched, case-insensitive) of each group.
POSITION = ("p_RS_R_x", "p_RS_R_y", "p_RS_R_z")
ORIENTATION = ("q_RS_w", "q_RS_x", "q_RS_y", "q_RS_z")
VELOCITY = ("v_RS_R_x", "v_RS_R_y", "v_RS_R_z")

_TIME = "timestamp"
_OPTIONS = ("body",)
_UNIT = re.compile(r"\s*\[[^\]]*\]\s*$")


def _column_name(raw: str) -> str:
    """Return a header name without the leading ``#``, the unit and surrounding space."""
    return _UNIT.sub("", raw.strip().lstrip("#")).strip()


def read_euroc(path: Path | str, *, body: str | None = None, **unknown: Any) -> Recording:
    """Read a EuRoC / ASL ground-truth CSV file into a one-body Recording.

    Args:
        path: The ``.csv`` file. It is only read, never changed.
        body: Name of the body (default: the file stem, ``data`` for EuRoC's
            ``state_groundtruth_estimate0/data.csv``).
        **unknown: Any other option is a usage error.

    Returns:
        One Trajectory with positions, and orientation (N, 4, scalar last) and
        recorded velocity (N, 3) when the file has them. ``Recording.metadata``
        holds ``source``, ``format`` ("euroc"), ``columns`` (the header names used)
        and ``ignored_columns``; the trajectory's metadata holds ``source`` and the
        :class:`ingest.timebase.TimeReport` fields.

    Raises:
        DataError: If the header lacks a needed column or has part of a group, a
            line has another number of fields than the header, a field is not a
            finite number, a quaternion is zero, two lines share a time stamp but
            differ, or
            fewer than 2 samples remain; the message names the file and line.
        UsageError: If an option is unknown or ``body`` is not a non-empty name.

    Warns:
        DataWarning: If lines were sorted, exact repeats dropped or time gaps found.
    """
    check_options("read_euroc", unknown, _OPTIONS)
    path = Path(path)
    name = body_name("read_euroc", body, path)
    lines = numbered_lines(path)
    first = next(lines, None)
    if first is None:
        raise DataError(f"{path}: the file is empty")
    header_line, header = first
    raw_names = [field.strip() for field in header.split(",")]
    names = [_column_name(raw) for raw in raw_names]
    index = _column_indices(path, header_line, names)
    rows = split_rows(path, lines, names, sep=",")

    arrays = {"position": rows.numbers([index[key] for key in POSITION])}
    if ORIENTATION[0] in index:
        wxyz = rows.numbers([index[key] for key in ORIENTATION])
        rows.check_quaternions(wxyz, " ".join(ORIENTATION))
        arrays["orientation"] = np.roll(wxyz, -1, axis=1)
    if VELOCITY[0] in index:
        arrays["velocity"] = rows.numbers([index[key] for key in VELOCITY])
    trajectory = rows.trajectory(name, rows.stamps_ns(index[_TIME], 1), arrays)
    used = set(index.values())
    return Recording.of(
        trajectory,
        source=str(path),
        format="euroc",
        columns=[raw_names[i] for i in sorted(used)],
        ignored_columns=[raw for i, raw in enumerate(raw_names) if i not in used],
    )


def _column_indices(path: Path, line: int, names: list[str]) -> dict[str, int]:
    """Map the wanted column names (canonical spelling) to their header indices.

    Raises:
        DataError: If the time or a position column is missing, a name repeats, or
            an optional group is incomplete.
    """
    where = f"{path}: line {line}"
    lowered = [name.lower() for name in names]
    index: dict[str, int] = {}
    for key in (_TIME, *POSITION, *ORIENTATION, *VELOCITY):
        count = lowered.count(key.lower())
        if count > 1:
            raise DataError(f'{where}: the header has {count} columns named "{key}"')
        if count:
            index[key] = lowered.index(key.lower())
    listing = ", ".join(names)
    for key in (_TIME, *POSITION):
        if key not in index:
            raise DataError(
                f'{where}: no "{key}" column in the header; a EuRoC file starts with '
                f"#timestamp [ns], p_RS_R_x [m], p_RS_R_y [m], p_RS_R_z [m], ...; "
                f"columns are: {listing}"
            )
    for group in (ORIENTATION, VELOCITY):
        present = [key for key in group if key in index]
        if present and len(present) < len(group):
            missing = next(key for key in group if key not in index)
            raise DataError(
                f"{where}: the header has {', '.join(present)} but no {missing}; "
                f"give all of {', '.join(group)} or none"
            )
    return index


def looks_like_euroc(path: Path) -> bool:
    """Whether ``path`` starts with a EuRoC header (``#timestamp``, ``p_RS_R_x``...).

    Reads only the first line and never raises.
    """
    lines = head(path, count=1, comment=None)
    if not lines:
        return False
    names = [_column_name(raw).lower() for raw in lines[0].split(",")]
    return bool(names) and names[0] == _TIME and all(key.lower() in names for key in POSITION)
