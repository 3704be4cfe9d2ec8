"""Read and write trajectories as delimited text (``.csv``, ``.txt``).

File layout: one header row, then one row per sample. Column names are matched
case-insensitively, surrounding spaces ignored:

* ``time_s`` (also t, time, timestamp): time, in ``time_unit``. An integer
  column is converted to integer nanoseconds exactly; a float column to seconds.
  Without a ``time_unit``, an integer column whose median step is at least 1e5 is
  read as nanoseconds (as seconds it would be a sample every 28 hours), with a
  warning that says so; anything else as seconds.
* ``x_m, y_m, z_m`` (also x, y, z): position, in ``length_unit``.
* ``vx_mps, vy_mps, vz_mps`` (also vx, vy, vz): velocity, optional, all three
  or none.
* ``ax_mps2, ay_mps2, az_mps2`` (also ax, ay, az): acceleration, optional, all
  three or none.
* ``qx, qy, qz, qw``: orientation quaternion, scalar last, optional, all four
  or none.
* ``mass_kg`` (also mass): body mass in kg, optional, constant per body.
* ``body``: body name, optional; one Trajectory per name, in order of first
  appearance. Without it the body is named by the ``body`` option or the file
  stem.
* ``start_ns``: optional integer, constant per body, added to the absolute start;
  :func:`write_csv` stores each body's ``start_ns`` here and ``time_s`` from
  that body's first sample.

Other columns are ignored (their names go to ``metadata["ignored_columns"]``).
A track file beside the recording, ``NAME_track.json`` for ``NAME.csv`` (as ``frenet
simulate -o NAME.csv`` writes it), becomes the recording's track.
The separator is taken from the header line: comma, else tab, else semicolon,
else runs of white space. Blank lines are skipped, and so are fields beyond the
header's (such as a trailing separator).

Quaternions are ``(x, y, z, w)``, scalar last, rotating body axes into the world
frame (the ROS and scipy order). Velocity is in ``length_unit`` per second and
acceleration in ``length_unit`` per second squared; ``time_unit`` applies to the
time column only.

Errors name the file, the line as an editor shows it (line 1 is the header) and
the column as written in the header, e.g.
``data.csv: line 17, column "y_m": "abc" is not a number``.

:func:`write_csv` writes the canonical columns, always with a ``body`` column and
a ``start_ns`` column, so that reading the file back restores body names,
absolute start times and bit-identical ``t`` and positions.
"""

from __future__ import annotations

import csv
import math
import re
import warnings
from collections.abc import Callable, Iterator, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from frenet.errors import DataError, DataWarning, UsageError, printable, shorten
from frenet.fileio import atomic_path
from frenet.trajectory import Recording, Trajectory
from ingest.timebase import regularize_time

if TYPE_CHECKING:
    import pandas as pd

__all__ = ["ALIASES", "LENGTH_UNITS", "TIME_UNITS", "read_csv", "track_path_for", "write_csv"]

FloatArray = NDArray[np.float64]

#: Canonical column name -> other accepted names (all matched case-insensitively).
ALIASES: dict[str, tuple[str, ...]] = {
    "time_s": ("t", "time", "timestamp"),
    "x_m": ("x",),
    "y_m": ("y",),
    "z_m": ("z",),
    "vx_mps": ("vx",),
    "vy_mps": ("vy",),
    "vz_mps": ("vz",),
    "ax_mps2": ("ax",),
    "ay_mps2": ("ay",),
    "az_mps2": ("az",),
    "qx": (),
    "qy": (),
    "qz": (),
    "qw": (),
    "mass_kg": ("mass",),
    "body": (),
    "start_ns": (),
}

#: Time unit -> nanoseconds per unit.
TIME_UNITS: dict[str, int] = {"s": 1_000_000_000, "ms": 1_000_000, "us": 1_000, "ns": 1}

#: Length unit -> units per metre.
LENGTH_UNITS: dict[str, float] = {"m": 1.0, "mm": 1000.0}

_POSITION = ("x_m", "y_m", "z_m")
_GROUPS: dict[str, tuple[str, ...]] = {
    "velocity": ("vx_mps", "vy_mps", "vz_mps"),
    "acceleration": ("ax_mps2", "ay_mps2", "az_mps2"),
    "orientation": ("qx", "qy", "qz", "qw"),
}
#: Canonical column name, or one of its short aliases -> the canonical name.
_CANONICAL = {
    **{alias: name for name, aliases in ALIASES.items() for alias in aliases},
    **{name: name for name in ALIASES},
}
_OPTIONS = ("body", "columns", "length_unit", "time_unit")
#: See the module docstring: the smallest median step of integer nanosecond stamps.
_INTEGER_NS_MIN_STEP = 100_000
_MIN_ROWS = 2
_INT64_MAX = np.iinfo(np.int64).max


@dataclass(frozen=True)
class _Source:
    """The file being read and how to find a data row's line in it."""

    path: Path
    sep: str | None  # None: runs of white space

    def cell(self, data_row: int, column: int) -> tuple[int, str]:
        """Return the line number and raw text of one cell (0-based data row and column)."""
        for index, (line, fields) in enumerate(self._records()):
            if index == data_row:
                return line, fields[column].strip() if column < len(fields) else ""
        raise AssertionError(f"{self.path}: data row {data_row} not found")

    def line(self, data_row: int) -> int:
        """Return the 1-based line number of 0-based data row ``data_row``."""
        return self.cell(data_row, 0)[0]

    def _records(self) -> Iterator[tuple[int, list[str]]]:
        """Yield (first line, fields) of each data record, skipping the header and blanks."""
        with self.path.open(encoding="utf-8-sig", newline="") as handle:
            records: Iterator[tuple[int, list[str]]]
            if self.sep is None:
                records = ((n, line.split()) for n, line in enumerate(handle, start=1))
            else:
                records = _csv_records(
                    self.path, csv.reader(handle, delimiter=self.sep, skipinitialspace=True)
                )
            header_seen = False
            for line, fields in records:
                if not fields or (len(fields) == 1 and not fields[0].strip()):
                    continue
                if header_seen:
                    yield line, fields
                header_seen = True


def _csv_records(path: Path, reader: Any) -> Iterator[tuple[int, list[str]]]:
    """Yield (first line, fields) for each record of a ``csv.reader``.

    Raises:
        DataError: If the csv module cannot split a record (a field over its size limit).
    """
    previous = 0
    while True:
        try:
            fields = next(reader)
        except StopIteration:
            return
        except csv.Error as error:
            raise DataError(f"{path}: line {previous + 1}: {error}") from None
        yield previous + 1, fields
        previous = reader.line_num


def read_csv(path: Path, **options: Any) -> Recording:
    """Read a delimited text file of trajectory samples into a Recording.

    Args:
        path: The ``.csv`` or ``.txt`` file. It is only read, never changed.
        **options: ``columns``: mapping of canonical names to the file's column
            names, e.g. ``{"time_s": "stamp", "x_m": "east"}``. ``time_unit``:
            one of s, ms, us, ns (default s). ``length_unit``: m or mm (default m).
            ``body``: name of the body for a file without a ``body`` column
            (default: the file stem); with a ``body`` column, read only that body.

    Returns:
        One Trajectory per body in order of first appearance. ``Recording.metadata``
        holds ``source``, ``format`` ("csv"), ``columns`` (canonical -> file name),
        ``time_unit``, ``length_unit`` and ``ignored_columns``; each trajectory's
        metadata holds ``source`` and the :class:`ingest.timebase.TimeReport` fields.

    Raises:
        DataError: If the file is empty, has fewer than 2 data rows, lacks a needed
            column, or holds an empty, non-numeric or non-finite cell; the message
            names the file, line and column.
        UsageError: If an option or option value is unknown.

    Warns:
        DataWarning: If rows were sorted, exact repeats dropped or time gaps found.
    """
    path = Path(path)
    time_unit, length_unit, body_option, mapping = _parse_options(options)
    source = _Source(path, _separator(path))
    header = _read(source, nrows=0).columns.tolist()
    columns = _resolve_columns(path, header, mapping)
    frame = _read(source, usecols=list(columns.values()), body=columns.get("body"))
    if len(frame) < _MIN_ROWS:
        rows = "no data rows" if len(frame) == 0 else f"only {len(frame)} data row"
        raise DataError(f"{path}: {rows} after the header; need at least {_MIN_ROWS}")
    table = _Table(source, frame, header, columns)
    values = {key: table.number(key) for key in columns if key != "body"}
    table.check_finite({key: value for key, value in values.items() if value.dtype.kind == "f"})
    raw_time = values.pop("time_s")
    if time_unit is None:
        time_unit = _default_time_unit(path, columns["time_s"], raw_time)
    time = _time_values(path, raw_time, time_unit)
    scale = LENGTH_UNITS[length_unit]
    arrays: dict[str, NDArray[Any]] = {
        "position": np.column_stack([values[key] for key in _POSITION]) / scale
    }
    for field_name, keys in _GROUPS.items():
        if keys[0] in values:
            stacked = np.column_stack([values[key].astype(np.float64) for key in keys])
            arrays[field_name] = stacked if field_name == "orientation" else stacked / scale
    if "orientation" in arrays:
        table.check_quaternions(arrays["orientation"])

    groups = table.bodies(body_option) if "body" in columns else {body_option or path.stem: None}
    bodies = [
        _trajectory(table, name, rows, time, arrays, values, several=len(groups) > 1)
        for name, rows in groups.items()
    ]
    used = set(columns.values())
    beside = track_path_for(path)
    carried: dict[str, Any] = {}
    if beside.is_file():
        from frenet.track import load_track

        carried = {"track": load_track(beside), "track_file": str(beside)}
    return Recording.of(
        *bodies,
        source=str(path),
        format="csv",
        columns={key: str(name).strip() for key, name in columns.items()},
        time_unit=time_unit,
        length_unit=length_unit,
        ignored_columns=[str(name).strip() for name in header if name not in used],
        **carried,
    )


def _parse_options(
    options: Mapping[str, Any],
) -> tuple[str | None, str, str | None, dict[str, str]]:
    """Validate reader options; return (time_unit, length_unit, body, columns)."""
    unknown = sorted(set(options) - set(_OPTIONS))
    if unknown:
        raise UsageError(
            f"read_csv: unknown option {unknown[0]!r}; options are {', '.join(_OPTIONS)}"
        )
    time_unit = options.get("time_unit")
    if time_unit is not None and time_unit not in TIME_UNITS:
        raise UsageError(
            f"read_csv: unknown time_unit {time_unit!r}; use one of {', '.join(TIME_UNITS)}"
        )
    length_unit = options.get("length_unit", "m")
    if length_unit not in LENGTH_UNITS:
        raise UsageError(
            f"read_csv: unknown length_unit {length_unit!r}; use one of {', '.join(LENGTH_UNITS)}"
        )
    body = options.get("body")
    if body is not None and (not isinstance(body, str) or not body.strip()):
        raise UsageError(f"read_csv: body must be a non-empty name, got {body!r}")
    mapping = options.get("columns") or {}
    if not isinstance(mapping, Mapping) or not all(
        isinstance(value, str) for value in mapping.values()
    ):
        raise UsageError("read_csv: columns must map canonical names to column names (strings)")
    canonical: dict[str, str] = {}
    for key, column in mapping.items():
        name = _CANONICAL.get(str(key).lower())
        if name is None:
            raise UsageError(
                f"read_csv: unknown column key {key!r} in columns; use one of {', '.join(ALIASES)}"
            )
        canonical[name] = column
    return time_unit, length_unit, body.strip() if body else None, canonical


def _separator(path: Path) -> str | None:
    """Return the separator used by the file's header line (None: white space)."""
    try:
        with path.open(encoding="utf-8-sig", newline="") as handle:
            header = next((line for line in handle if line.strip()), "")
    except UnicodeDecodeError:
        raise DataError(f"{path}: not a UTF-8 text file") from None
    except OSError as exc:
        raise DataError(f"{path}: cannot read ({exc.strerror})") from None
    if not header:
        raise DataError(f"{path}: the file is empty")
    return next((sep for sep in (",", "\t", ";") if sep in header), None)


_OPEN_QUOTE = re.compile(r"EOF inside string starting at row (\d+)")


def _read(
    source: _Source,
    *,
    nrows: int | None = None,
    usecols: list[Any] | None = None,
    body: Any = None,
) -> pd.DataFrame:
    """Run ``pandas.read_csv`` on the source, turning parser failures into DataError.

    Args:
        source: The file and its separator.
        nrows: Read only this many data rows (0: header only).
        usecols: Header names of the columns to parse.
        body: Header name of the body column, kept as text.
    """
    import pandas as pd

    try:
        with warnings.catch_warnings():
            # Mixed-type columns are reported cell by cell by the caller.
            warnings.simplefilter("ignore", pd.errors.DtypeWarning)
            return pd.read_csv(
                source.path,
                sep=source.sep or r"\s+",
                engine="c",
                encoding="utf-8-sig",
                skipinitialspace=True,
                nrows=nrows,
                usecols=usecols,
                dtype=None if body is None else {body: str},
            )
    except pd.errors.EmptyDataError:
        raise DataError(f"{source.path}: the file is empty") from None
    except pd.errors.ParserError as exc:
        found = _OPEN_QUOTE.search(str(exc))
        if found:  # pandas counts rows from 0 here, header included
            line = int(found.group(1)) + 1
            raise DataError(f"{source.path}: line {line}: a quoted field is never closed") from None
        raise DataError(f"{source.path}: cannot parse ({exc})") from None
    except UnicodeDecodeError:
        raise DataError(f"{source.path}: not a UTF-8 text file") from None


def _listing(header: list[Any], most: int = 20) -> str:
    """The header's column names for a message, printable, the first ``most`` of them."""
    names = [printable(str(name).strip(), 40) for name in header[:most]]
    more = f", … ({len(header) - most} more)" if len(header) > most else ""
    return ", ".join(names) + more


def _to_float(value: Any) -> float:
    """``float(value)``, NaN where it is not a number (huge integers give ±inf)."""
    try:
        return float(value)
    except (TypeError, ValueError):
        return math.nan
    except OverflowError:
        return math.inf if str(value).strip()[:1] != "-" else -math.inf


def _resolve_columns(path: Path, header: list[Any], mapping: Mapping[str, str]) -> dict[str, Any]:
    """Map canonical names to the file's header names (as pandas holds them).

    Raises:
        DataError: If a required column is missing, a name is ambiguous, or an
            optional group (velocity, acceleration, quaternion) is incomplete.
    """
    by_name: dict[str, list[Any]] = {}
    for name in header:
        by_name.setdefault(str(name).strip().lower(), []).append(name)
    listing = _listing(header)
    claimed: set[Any] = set()
    columns: dict[str, Any] = {}
    for key, wanted in mapping.items():
        exact = [name for name in header if str(name).strip() == wanted.strip()]
        found = exact or by_name.get(wanted.strip().lower(), [])
        if len(found) != 1:
            problem = "no column" if not found else "several columns named"
            raise DataError(
                f'{path}: {problem} "{printable(wanted)}" (given for {key} in columns); '
                f"columns are: {listing}"
            )
        columns[key] = found[0]
        claimed.add(found[0])
    for key, aliases in ALIASES.items():
        if key in columns:
            continue
        canonical = [name for name in by_name.get(key, []) if name not in claimed]
        matches = canonical or [
            name for alias in aliases for name in by_name.get(alias, []) if name not in claimed
        ]
        if len(matches) > 1:
            names = " and ".join(f'"{printable(str(name).strip())}"' for name in matches)
            raise DataError(
                f"{path}: columns {names} could both be {key}; "
                f'choose one with columns={{"{key}": ...}}'
            )
        if matches:
            columns[key] = matches[0]
            claimed.add(matches[0])
    for key in ("time_s", *_POSITION):
        if key not in columns:
            accepted = ", ".join(f'"{name}"' for name in (key, *ALIASES[key]))
            raise DataError(
                f"{path}: no {key} column (accepted names: {accepted}); columns are: {listing}"
            )
    for keys in _GROUPS.values():
        present = [key for key in keys if key in columns]
        if present and len(present) < len(keys):
            missing = next(key for key in keys if key not in columns)
            raise DataError(
                f"{path}: has {', '.join(present)} but no {missing} column; "
                f"give all of {', '.join(keys)} or none"
            )
    return columns


class _Table:
    """The parsed frame with its source, for vectorised checks that name the bad cell."""

    def __init__(
        self, source: _Source, frame: pd.DataFrame, header: list[Any], columns: Mapping[str, Any]
    ) -> None:
        self.source = source
        self.frame = frame
        self.columns = dict(columns)  # canonical name -> header name as pandas holds it
        self.header = header

    def label(self, key: str) -> str:
        """Return the column's name as written in the file's header."""
        return str(self.columns[key]).strip()

    def fail(self, data_row: int, key: str, problem: Callable[[str], str]) -> DataError:
        """Return the DataError for one cell; ``problem`` turns the raw text into the message."""
        line, raw = self.source.cell(data_row, self.header.index(self.columns[key]))
        return DataError(
            f'{self.source.path}: line {line}, column "{printable(self.label(key))}"'
            f"{problem(printable(raw))}"
        )

    def number(self, key: str) -> NDArray[Any]:
        """Return a column as int64 or float64 values.

        Raises:
            DataError: At the first cell that is not a number.
        """
        import pandas as pd

        series = self.frame[self.columns[key]]
        if series.dtype.kind in "iuf":
            return np.asarray(series.to_numpy())
        if series.dtype.kind == "b":  # a column of true/false only
            bad = np.ones(len(series), dtype=bool)
        else:
            try:
                converted = pd.to_numeric(series, errors="coerce")
            except OverflowError:  # integers past int64 and float range: inf, refused later
                converted = pd.Series([_to_float(value) for value in series], index=series.index)
            bad = (converted.isna() & series.notna()).to_numpy()
            if not bad.any():
                return np.asarray(converted.to_numpy(dtype=np.float64))
        raise self.fail(int(np.argmax(bad)), key, lambda raw: f': "{raw}" is not a number')

    def check_finite(self, values: Mapping[str, FloatArray]) -> None:
        """Raise at the first empty, NaN or infinite cell (in file order) of ``values``."""
        first: tuple[int, int, str] | None = None
        for key, value in values.items():
            bad = ~np.isfinite(value)
            if bad.any():
                here = (int(np.argmax(bad)), self.header.index(self.columns[key]), key)
                first = here if first is None or here < first else first
        if first is not None:
            row, _, key = first
            raise self.fail(
                row,
                key,
                lambda raw: " is empty" if not raw else f': "{raw}" is not a finite number',
            )

    def check_quaternions(self, quaternions: FloatArray) -> None:
        """Raise at the first all-zero quaternion (N, 4)."""
        zero = np.linalg.norm(quaternions, axis=1) < 1e-9
        if zero.any():
            line = self.source.line(int(np.argmax(zero)))
            raise DataError(f"{self.source.path}: line {line}: quaternion qx, qy, qz, qw is zero")

    def bodies(self, wanted: str | None) -> dict[str, NDArray[np.intp] | None]:
        """Return the data rows of each body, in order of first appearance.

        Raises:
            DataError: At the first empty body cell.
            UsageError: If ``wanted`` is given and no row has that body.
        """
        import pandas as pd

        names = self.frame[self.columns["body"]].str.strip()
        empty = (names.isna() | (names == "")).to_numpy()
        if empty.any():
            raise self.fail(int(np.argmax(empty)), "body", lambda raw: " is empty")
        codes, uniques = pd.factorize(names, sort=False)
        order = np.argsort(codes, kind="stable")
        splits = np.split(order, np.cumsum(np.bincount(codes))[:-1])
        groups: dict[str, NDArray[np.intp] | None] = {
            str(name): rows for name, rows in zip(uniques, splits, strict=True)
        }
        if wanted is None:
            return groups
        if wanted not in groups:
            raise UsageError(
                f"{self.source.path}: no body {shorten(wanted)}; bodies are "
                f"{', '.join(printable(name, 40) for name in list(groups)[:20])}"
            )
        return {wanted: groups[wanted]}

    def constant(self, key: str, value: NDArray[Any], rows: NDArray[np.intp] | None) -> Any:
        """Return the single value of a per-body constant column.

        Raises:
            DataError: If the body's rows hold two different values.
        """
        part = value if rows is None else value[rows]
        differs = part != part[0]
        if differs.any():
            at = int(np.argmax(differs))
            first_row, other_row = (0, at) if rows is None else (int(rows[0]), int(rows[at]))
            raise DataError(
                f'{self.source.path}: column "{self.label(key)}" must be constant per body but is '
                f"{part[0].item()!r} on line {self.source.line(first_row)} and "
                f"{part[at].item()!r} on line {self.source.line(other_row)}"
            )
        return part[0].item()


def track_path_for(path: Path) -> Path:
    """The track file that travels beside a CSV recording: ``NAME_track.json`` for ``NAME.csv``."""
    return path.with_name(f"{path.stem}_track.json")


def _default_time_unit(path: Path, column: str, raw: NDArray[Any]) -> str:
    """Return "ns" for an integer time column with steps of nanoseconds, else "s"."""
    if raw.dtype.kind not in "iu" or raw.size < 2:
        return "s"
    step = float(np.median(np.diff(np.sort(raw.astype(np.float64)))))
    if step < _INTEGER_NS_MIN_STEP:
        return "s"
    warnings.warn(
        f'{path}: integer time column "{str(column).strip()}" (median step {step:.0f}) read as '
        "nanoseconds; give the time unit (--time-unit s|ms|us|ns) if it is not",
        DataWarning,
        stacklevel=3,
    )
    return "ns"


def _time_values(path: Path, raw: NDArray[Any], unit: str) -> NDArray[Any]:
    """Return time as int64 ns (integer column) or float64 s (float column)."""
    per_unit = TIME_UNITS[unit]
    if raw.dtype.kind in "iu":
        limit = _INT64_MAX // per_unit
        # Python integers: np.abs(-2**63) overflows to a negative number.
        low, high = (int(raw.min()), int(raw.max())) if raw.size else (0, 0)
        if max(-low, high) > limit or (high - low) * per_unit > _INT64_MAX:
            raise DataError(f"{path}: time values {low} … {high} exceed the int64 nanosecond range")
        return raw.astype(np.int64) * per_unit
    seconds = raw.astype(np.float64)
    return seconds if unit == "s" else seconds / (TIME_UNITS["s"] // per_unit)


def _trajectory(
    table: _Table,
    name: str,
    rows: NDArray[np.intp] | None,
    time: NDArray[Any],
    arrays: Mapping[str, NDArray[Any]],
    values: Mapping[str, NDArray[Any]],
    *,
    several: bool,
) -> Trajectory:
    """Build one body's Trajectory from its data rows (None: all rows)."""
    path = table.source.path
    where = f'{path}: body "{printable(name)}"' if several else str(path)
    if rows is not None and rows.size < _MIN_ROWS:
        raise DataError(f"{where}: only {rows.size} data row; need at least {_MIN_ROWS}")
    mass = None
    if "mass_kg" in values:
        mass = float(table.constant("mass_kg", values["mass_kg"], rows))
        if mass <= 0:
            raise DataError(f"{where}: mass_kg must be positive, got {mass!r}")
    offset_ns = 0
    if "start_ns" in values:
        if values["start_ns"].dtype.kind not in "iu":
            raise DataError(f'{path}: column "start_ns" must hold whole nanoseconds')
        offset_ns = int(table.constant("start_ns", values["start_ns"], rows))

    def label(index: int) -> str:
        return f"line {table.source.line(index if rows is None else int(rows[index]))}"

    own = {key: array if rows is None else array[rows] for key, array in arrays.items()}
    t, start_ns, own, report = regularize_time(
        time if rows is None else time[rows], own, where=where, row_label=label
    )
    if t.size < _MIN_ROWS:
        raise DataError(f"{where}: fewer than {_MIN_ROWS} distinct time stamps")
    return Trajectory(
        name=name,
        t=t,
        position=own["position"],
        velocity=own.get("velocity"),
        acceleration=own.get("acceleration"),
        orientation=own.get("orientation"),
        mass=mass,
        start_ns=offset_ns + start_ns,
        metadata={"source": str(path), **report.as_dict()},
    )


def write_csv(recording: Recording, path: Path) -> None:
    """Write a recording as one CSV file that :func:`read_csv` reads back exactly.

    Columns: ``body``, ``time_s`` (seconds from each body's first sample),
    ``x_m, y_m, z_m``, then ``vx_mps...``, ``ax_mps2...``, ``qx, qy, qz, qw`` and
    ``mass_kg`` when the bodies have them, and ``start_ns`` (each body's absolute
    start). The body column is always written, so names survive a round trip.
    Floats use the shortest repr that round-trips, so ``t`` and positions read
    back bit-identical. The track and free-form metadata are not written.

    Args:
        recording: The recording to write.
        path: Output file; its directory must exist. Written atomically.

    Raises:
        DataError: If the bodies differ in which fields they have (one CSV has the
            same columns for every row).
        UsageError: If the output directory does not exist.
    """
    import pandas as pd

    bodies = list(recording)
    first = bodies[0]
    for body in bodies[1:]:
        for field_name in (*_GROUPS, "mass"):
            if (getattr(body, field_name) is None) != (getattr(first, field_name) is None):
                having, lacking = (
                    (body, first) if getattr(first, field_name) is None else (first, body)
                )
                raise DataError(
                    f"cannot write {path}: body {having.name!r} has {field_name} but "
                    f"{lacking.name!r} has none; a CSV has the same columns for every body"
                )
    lengths = [len(body) for body in bodies]
    data: dict[str, Any] = {
        "body": np.repeat(np.array([body.name for body in bodies], dtype=object), lengths),
        "time_s": np.concatenate([body.t for body in bodies]),
    }
    position = np.concatenate([body.position for body in bodies])
    data.update({key: position[:, i] for i, key in enumerate(_POSITION)})
    for field_name, keys in _GROUPS.items():
        if getattr(first, field_name) is not None:
            stacked = np.concatenate([getattr(body, field_name) for body in bodies])
            data.update({key: stacked[:, i] for i, key in enumerate(keys)})
    if first.mass is not None:
        data["mass_kg"] = np.repeat(np.array([body.mass for body in bodies], dtype=float), lengths)
    data["start_ns"] = np.repeat(
        np.array([body.start_ns for body in bodies], dtype=np.int64), lengths
    )
    with atomic_path(path) as temporary:
        pd.DataFrame(data).to_csv(temporary, index=False, lineterminator="\n")
