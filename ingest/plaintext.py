"""Shared parsing of numeric text files, for the TUM, KITTI and EuRoC readers.

:func:`numbered_lines` yields a file's lines with their numbers, :func:`split_rows`
splits the data lines into a fixed number of fields, and :class:`Rows` turns
fields into numbers and exact nanosecond stamps and builds the trajectory. Every
error names the file, the line as an editor shows it (line 1 is the first) and
the field, e.g. ``poses.txt: line 17, field 4 (tx): "abc" is not a number``.

:func:`head` reads the first few lines for the readers' content probes; it never
raises.
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator, Mapping, Sequence
from dataclasses import dataclass
from decimal import ROUND_HALF_EVEN, Decimal, InvalidOperation
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from frenet.errors import DataError, UsageError
from frenet.trajectory import Trajectory
from ingest.timebase import regularize_time

__all__ = [
    "MIN_ROWS",
    "Rows",
    "body_name",
    "check_options",
    "head",
    "numbered_lines",
    "split_rows",
]

FloatArray = NDArray[np.float64]

#: Fewest samples a trajectory file must hold.
MIN_ROWS = 2

_INT64_MAX = int(np.iinfo(np.int64).max)
_HEAD_BYTES = 65_536


def numbered_lines(path: Path) -> Iterator[tuple[int, str]]:
    """Yield ``(line number, text)`` of every non-blank line, stripped of surrounding space.

    Args:
        path: The text file (UTF-8; a byte-order mark is ignored).

    Raises:
        DataError: If the file cannot be read or a line is not UTF-8 text.
    """
    try:
        with Path(path).open("rb") as handle:
            for number, raw in enumerate(handle, start=1):
                try:
                    text = raw.decode("utf-8-sig" if number == 1 else "utf-8").strip()
                except UnicodeDecodeError:
                    raise DataError(f"{path}: line {number}: not UTF-8 text") from None
                if text:
                    yield number, text
    except OSError as exc:
        raise DataError(f"{path}: cannot read ({exc.strerror})") from None


@dataclass(frozen=True)
class Rows:
    """The data lines of a text file, split into fields.

    Attributes:
        path: The file.
        names: Field names, for messages, e.g. ``("timestamp", "tx", ...)``.
        lines: 1-based line number of each row, shape (N,).
        fields: The text of each row's fields, N lists of ``len(names)`` strings.
    """

    path: Path
    names: tuple[str, ...]
    lines: NDArray[np.int64]
    fields: list[list[str]]

    def __len__(self) -> int:
        return len(self.fields)

    def label(self, row: int) -> str:
        """Return ``"line L"`` for 0-based row ``row``."""
        return f"line {int(self.lines[row])}"

    def fail(self, row: int, problem: str) -> DataError:
        """Return the DataError for one row: ``"<file>: line L<problem>"``."""
        return DataError(f"{self.path}: {self.label(row)}{problem}")

    def _cell_problem(self, row: int, column: int, problem: str) -> DataError:
        text = self.fields[row][column]
        return self.fail(row, f', field {column + 1} ({self.names[column]}): "{text}" {problem}')

    def numbers(self, columns: Sequence[int]) -> FloatArray:
        """Return the given fields as float64 numbers, shape (N, len(columns)).

        Raises:
            DataError: At the first field (in file order) that is not a finite number.
        """
        picked = [[row[column] for column in columns] for row in self.fields]
        try:
            values = np.array(picked, dtype=np.float64)
        except ValueError:
            for row, texts in enumerate(picked):
                for index, text in enumerate(texts):
                    if not _is_float(text):
                        raise self._cell_problem(row, columns[index], "is not a number") from None
            raise
        bad = ~np.isfinite(values)
        if bad.any():
            row, index = (int(i) for i in np.argwhere(bad)[0])
            raise self._cell_problem(row, columns[index], "is not a finite number")
        return values

    def stamps_ns(self, column: int, ns_per_unit: int) -> NDArray[np.int64]:
        """Return a time field as integer nanoseconds, read exactly from its decimal text.

        Args:
            column: Index of the time field.
            ns_per_unit: Nanoseconds per unit of the field (10**9 for seconds, 1 for ns).
                Values are rounded to the nearest ns (ties to even).

        Returns:
            The stamps, shape (N,).

        Raises:
            DataError: At the first field that is not a finite number or lies outside
                the int64 nanosecond range.
        """
        stamps = np.empty(len(self.fields), dtype=np.int64)
        for row, fields in enumerate(self.fields):
            text = fields[column]
            try:
                value = Decimal(text)
            except InvalidOperation:
                raise self._cell_problem(row, column, "is not a number") from None
            if not value.is_finite():
                raise self._cell_problem(row, column, "is not a finite number")
            ns = int((value * ns_per_unit).to_integral_value(ROUND_HALF_EVEN))
            if abs(ns) > _INT64_MAX:
                raise self._cell_problem(row, column, "exceeds the int64 nanosecond range")
            stamps[row] = ns
        return stamps

    def check_quaternions(self, quaternions: FloatArray, order: str) -> None:
        """Raise at the first all-zero quaternion of ``quaternions`` (N, 4).

        Args:
            quaternions: One quaternion per row, in any component order.
            order: The components as the file names them, for the message ("qx qy qz qw").
        """
        zero = np.linalg.norm(quaternions, axis=1) < 1e-9
        if zero.any():
            raise self.fail(int(np.argmax(zero)), f": quaternion {order} is zero")

    def trajectory(
        self,
        name: str,
        stamps_ns: NDArray[np.int64],
        arrays: Mapping[str, FloatArray],
        metadata: Mapping[str, Any] | None = None,
    ) -> Trajectory:
        """Build a trajectory from per-row arrays, sorting and dropping repeats by time.

        Time is cleaned up by :func:`ingest.timebase.regularize_time`, as for CSV
        files: rows are sorted, exact repeats dropped (with a DataWarning) and two
        rows at one time in different places are an error naming both lines.

        Args:
            name: Body name.
            stamps_ns: Absolute time of each row in ns, shape (N,).
            arrays: ``position`` (N, 3) and optionally ``velocity`` (N, 3) and
                ``orientation`` (N, 4, scalar last).
            metadata: Extra ``Trajectory.metadata`` beside ``source`` and the time report.

        Raises:
            DataError: If fewer than :data:`MIN_ROWS` distinct stamps remain or two
                rows share a stamp but differ.
        """
        where = str(self.path)
        t, start_ns, ordered, report = regularize_time(
            stamps_ns, arrays, where=where, row_label=self.label
        )
        if t.size < MIN_ROWS:
            raise DataError(f"{where}: fewer than {MIN_ROWS} distinct time stamps")
        return Trajectory(
            name=name,
            t=t,
            position=ordered["position"],
            velocity=ordered.get("velocity"),
            orientation=ordered.get("orientation"),
            start_ns=start_ns,
            metadata={"source": where, **report.as_dict(), **(metadata or {})},
        )


def _is_float(text: str) -> bool:
    """Whether ``float(text)`` succeeds."""
    try:
        float(text)
    except ValueError:
        return False
    return True


def split_rows(
    path: Path,
    lines: Iterable[tuple[int, str]],
    names: Sequence[str],
    *,
    sep: str | None = None,
    comment: str | None = "#",
) -> Rows:
    """Split data lines into exactly ``len(names)`` fields each.

    Args:
        path: The file, for messages.
        lines: ``(line number, text)`` pairs, as from :func:`numbered_lines`.
        names: Field names, for messages.
        sep: Field separator; None splits on runs of white space.
        comment: Lines starting with this are skipped; None keeps every line.

    Returns:
        The rows.

    Raises:
        DataError: At the first line with a different number of fields, or if fewer
            than :data:`MIN_ROWS` data lines are found.
    """
    numbers: list[int] = []
    fields: list[list[str]] = []
    width = len(names)
    for number, text in lines:
        if comment is not None and text.startswith(comment):
            continue
        row = text.split() if sep is None else [field.strip() for field in text.split(sep)]
        if len(row) != width:
            raise DataError(
                f"{path}: line {number}: expected {width} fields ({' '.join(names)}), "
                f"found {len(row)}"
            )
        numbers.append(number)
        fields.append(row)
    if len(fields) < MIN_ROWS:
        found = "no data lines" if not fields else f"only {len(fields)} data line"
        raise DataError(f"{path}: {found}; need at least {MIN_ROWS}")
    return Rows(Path(path), tuple(names), np.array(numbers, dtype=np.int64), fields)


def head(path: Path, count: int = 5, comment: str | None = "#") -> list[str]:
    """Return up to ``count`` non-blank lines from the start of a file, for content probes.

    Reads at most 64 KiB. Never raises: a directory, an unreadable or a binary
    file gives an empty list.

    Args:
        path: The file.
        count: Lines wanted.
        comment: Lines starting with this are skipped; None keeps them.
    """
    try:
        with Path(path).open("rb") as handle:
            chunk = handle.read(_HEAD_BYTES)
        text = chunk.decode("utf-8-sig")
    except (OSError, UnicodeDecodeError):
        return []
    lines = text.splitlines()
    if len(chunk) == _HEAD_BYTES and lines:
        lines.pop()  # may be cut short
    kept = [
        line.strip()
        for line in lines
        if line.strip() and not (comment is not None and line.strip().startswith(comment))
    ]
    return kept[:count]


def check_options(reader: str, unknown: Mapping[str, Any], known: Sequence[str]) -> None:
    """Raise a UsageError naming the first unknown option of ``reader``.

    Args:
        reader: The reader function's name, e.g. ``"read_tum"``.
        unknown: Options the reader did not take.
        known: The options it takes, for the message.
    """
    if unknown:
        raise UsageError(
            f"{reader}: unknown option {sorted(unknown)[0]!r}; options are {', '.join(known)}"
        )


def body_name(reader: str, body: Any, path: Path) -> str:
    """Return the body name: the ``body`` option (stripped), else the file stem.

    Raises:
        UsageError: If ``body`` is given but is not a non-empty string.
    """
    if body is None:
        return Path(path).stem
    if not isinstance(body, str) or not body.strip():
        raise UsageError(f"{reader}: body must be a non-empty name, got {body!r}")
    return body.strip()
