"""Read GNSS tracks: GPX files (``.gpx``, gpxpy) and NMEA 0183 logs (``.nmea``, pynmea2).

Both give WGS-84 latitude and longitude (degrees) and altitude (m). They become a
local east-north-up frame in metres (``frame_id`` ``"enu"``) through the same
conversion as ``sensor_msgs/NavSatFix`` topics,
:func:`ingest.messages.geodetic_to_enu` (pymap3d), about ``enu_origin`` or else
the first fix of the file; ``Trajectory.metadata["enu_origin"]`` records it as
for NavSatFix. All bodies of one file share the origin.

GPX: each ``<trk>`` is one body, its ``<trkseg>`` segments joined in order (a
pause between segments shows as a time gap). Time is the points' ``<time>``
(ISO 8601; a zone offset is honoured, none means UTC), altitude their ``<ele>``:
when no point has one, 0 m is used with a warning. A point without a valid
``<time>``, or without ``<ele>`` while others have one, is an error naming its
line. Routes and waypoints are not read.

NMEA: GGA sentences give the samples when the log has any: latitude, longitude
and altitude, the height above mean sea level plus the geoid separation (the
ellipsoidal height, as NavSatFix; a missing separation counts as 0); GGA with
fix quality 0 are dropped with a warning. Without GGA, RMC sentences give the
samples (altitude 0 m, with a warning; status V dropped). Valid RMC sentences
give the date, since GGA carries only the UTC time of day: every sentence takes
the day that puts it nearest (within 12 h) to the sentence before it, counting
from the first dated RMC (backwards for the ones before it), so midnight
rollovers are followed. A log without a dated RMC uses the ``date`` option; if
that is not given either, times are counted from 1970-01-01 (start_ns is then
the time of day only) with a warning. A sentence whose checksum does not match
is skipped, and one warning counts them; sentences without a checksum are
accepted. Other sentence types (GSV, VTG...) are ignored and counted in
``metadata["ignored_sentences"]``. A line that is not an NMEA sentence, or a
GGA/RMC sentence with a malformed field, is an error naming its line.
"""

from __future__ import annotations

import datetime as dt
import re
import warnings
from collections import Counter
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from decimal import Decimal, InvalidOperation
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from frenet.errors import DataError, DataWarning, UsageError
from frenet.trajectory import Recording, Trajectory
from ingest.messages import geodetic_to_enu
from ingest.plaintext import MIN_ROWS, body_name, check_options, head, numbered_lines
from ingest.timebase import regularize_time

__all__ = ["looks_like_gpx", "looks_like_nmea", "read_gpx", "read_nmea"]

FloatArray = NDArray[np.float64]
Origin = tuple[float, float, float]

_NS_PER_S = 1_000_000_000
_NS_PER_DAY = 86_400 * _NS_PER_S
_EPOCH = dt.datetime(1970, 1, 1, tzinfo=dt.timezone.utc)
_GPX_OPTIONS = ("body", "enu_origin")
_GPX_PROBE_BYTES = 4096
_NMEA_OPTIONS = ("body", "date", "enu_origin")
_TRKPT = re.compile(r"<(?:[\w.-]+:)?trkpt\b")
_BAD_VALUE = re.compile(r"\.\.\. (.*) \(")
_SENTENCE = re.compile(r"^\$[A-Z0-9]{5},")
_TIME_OF_DAY = re.compile(r"^(\d{2})(\d{2})(\d{2}(?:\.\d*)?)$")


# ---------------------------------------------------------------- shared


def _origin(reader: str, value: Any) -> Origin | None:
    """Validate the ``enu_origin`` option: (latitude°, longitude°, altitude m) or None."""
    if value is None:
        return None
    try:
        latitude, longitude, altitude = (float(part) for part in value)
    except (TypeError, ValueError):
        raise UsageError(
            f"{reader}: enu_origin must be (latitude°, longitude°, altitude m), got {value!r}"
        ) from None
    if not (np.isfinite([latitude, longitude, altitude]).all() and abs(latitude) <= 90):
        raise UsageError(f"{reader}: enu_origin {value!r} is not a valid WGS-84 position")
    return (latitude, longitude, altitude)


def _enu_trajectory(
    name: str,
    stamps_ns: NDArray[np.int64],
    geodetic: FloatArray,
    origin: Origin,
    *,
    where: str,
    labels: Sequence[str],
    metadata: Mapping[str, Any],
) -> Trajectory:
    """Build a trajectory in the local ENU frame from fixes.

    Args:
        name: Body name.
        stamps_ns: Absolute time of each fix in ns, shape (N,).
        geodetic: Latitude°, longitude°, altitude m of each fix, shape (N, 3).
        origin: The ENU origin (latitude°, longitude°, altitude m).
        where: The file, starting every message.
        labels: Where each fix is in the file ("line 17"), for messages.
        metadata: Extra ``Trajectory.metadata``.

    Raises:
        DataError: If fewer than 2 distinct stamps remain, or two fixes share a
            stamp but differ.
    """
    position = geodetic_to_enu(geodetic, origin)
    t, start_ns, ordered, report = regularize_time(
        stamps_ns, {"position": position}, where=where, row_label=lambda row: labels[row]
    )
    if t.size < MIN_ROWS:
        raise DataError(f"{where}: fewer than {MIN_ROWS} fixes at distinct times")
    return Trajectory(
        name=name,
        t=t,
        position=ordered["position"],
        frame_id="enu",
        start_ns=start_ns,
        metadata={
            "source": where,
            **report.as_dict(),
            "enu_origin": {
                "latitude_deg": origin[0],
                "longitude_deg": origin[1],
                "altitude_m": origin[2],
            },
            **metadata,
        },
    )


def _read_text(path: Path) -> str:
    """Return the file's text (UTF-8), as DataError when it cannot be read."""
    try:
        return path.read_text(encoding="utf-8-sig")
    except UnicodeDecodeError:
        raise DataError(f"{path}: not UTF-8 text") from None
    except OSError as exc:
        raise DataError(f"{path}: cannot read ({exc.strerror})") from None


def _line_of(text: str, offset: int) -> int:
    """Return the 1-based line number of character ``offset`` of ``text``."""
    return text.count("\n", 0, offset) + 1


def _lines_of(text: str, offsets: Sequence[int]) -> list[int]:
    """Return the 1-based line numbers of increasing character ``offsets`` of ``text``."""
    lines: list[int] = []
    line, previous = 1, 0
    for offset in offsets:
        line += text.count("\n", previous, offset)
        lines.append(line)
        previous = offset
    return lines


# ---------------------------------------------------------------- GPX


def read_gpx(
    path: Path | str,
    *,
    body: str | None = None,
    enu_origin: Sequence[float] | None = None,
    **unknown: Any,
) -> Recording:
    """Read the tracks of a GPX file into a Recording, one body per ``<trk>``.

    Args:
        path: The ``.gpx`` file. It is only read, never changed.
        body: For a file with one track, the body's name (default: the file stem);
            with several, read only the track of that name.
        enu_origin: (latitude°, longitude°, altitude m) of the local ENU frame;
            default the first track point.
        **unknown: Any other option is a usage error.

    Returns:
        One Trajectory per track with ENU positions in metres. A track is named by
        its ``<name>``, else (or when the name repeats) ``STEM:K`` for the K-th track
        (1-based); a single track by ``body`` or the file stem. ``Recording.metadata``
        holds ``source`` and ``format`` ("gpx"); each trajectory's metadata holds
        ``source``, the :class:`ingest.timebase.TimeReport` fields and ``enu_origin``.

    Raises:
        DataError: If the file is not valid GPX, has no track points, a point has no
            valid ``<time>`` or lacks ``<ele>`` while others have one, a value is
            malformed, or a track has fewer than 2 points at distinct times.
        UsageError: If an option is unknown or invalid, or no track is named ``body``.

    Warns:
        DataWarning: If no point has an altitude, or points were sorted, repeats
            dropped or time gaps found.
    """
    check_options("read_gpx", unknown, _GPX_OPTIONS)
    path = Path(path)
    origin = _origin("read_gpx", enu_origin)
    wanted = None if body is None else body_name("read_gpx", body, path)
    text = _read_text(path)
    tracks = _gpx_tracks(path, text)
    if origin is None:
        origin = _first_fix(tracks)
    names = _track_names(path, tracks, wanted)
    bodies = []
    for track, name in zip(tracks, names, strict=True):
        if name is None:
            continue
        where = str(path) if len(tracks) == 1 else f"{path}: track {track.index}"
        bodies.append(
            _enu_trajectory(
                name,
                track.stamps_ns,
                track.geodetic,
                origin,
                where=where,
                labels=track.labels,
                metadata={"track": track.index},
            )
        )
    return Recording.of(*bodies, source=str(path), format="gpx")


@dataclass(frozen=True)
class _Track:
    """The points of one ``<trk>``: 1-based ``index``, ``name``, stamps, fixes and labels."""

    index: int
    name: str | None
    stamps_ns: NDArray[np.int64]
    geodetic: FloatArray
    labels: list[str]


def _gpx_tracks(path: Path, text: str) -> list[_Track]:
    """Parse the GPX text into its tracks with points.

    Raises:
        DataError: For invalid XML or values, no track points, a point without time,
            or altitude on some points only.
    """
    import gpxpy
    import gpxpy.gpx

    try:
        gpx = gpxpy.parse(text)
    except gpxpy.gpx.GPXXMLSyntaxException as exc:
        raise DataError(f"{path}: not a valid GPX file ({exc})") from None
    except gpxpy.gpx.GPXException as exc:
        raise DataError(f"{path}: {_value_place(text, str(exc))}{exc}") from None
    starts = [match.start() for match in _TRKPT.finditer(text)]
    total = sum(len(segment.points) for track in gpx.tracks for segment in track.segments)
    if total == 0:
        raise DataError(f"{path}: no track points (<trk><trkseg><trkpt>)")
    lines = _lines_of(text, starts) if len(starts) == total else None
    tracks: list[_Track] = []
    heights: list[tuple[bool, str]] = []
    number = 0
    for k, track in enumerate(gpx.tracks, start=1):
        stamps: list[int] = []
        fixes: list[tuple[float, float, float]] = []
        labels: list[str] = []
        for segment in track.segments:
            for point in segment.points:
                label = f"line {lines[number]}" if lines else f"track {k}, point {len(labels) + 1}"
                number += 1
                if point.time is None:
                    raise DataError(f"{path}: {label}: track point has no valid <time>")
                heights.append((point.elevation is not None, label))
                stamps.append(_datetime_ns(point.time))
                fixes.append((point.latitude, point.longitude, point.elevation or 0.0))
                labels.append(label)
        if labels:
            tracks.append(
                _Track(
                    k,
                    track.name.strip() if track.name and track.name.strip() else None,
                    np.array(stamps, dtype=np.int64),
                    np.array(fixes, dtype=np.float64),
                    labels,
                )
            )
    have = [has for has, _ in heights]
    if not any(have):
        warnings.warn(
            f"{path}: no track point has an <ele>; altitude taken as 0 m",
            DataWarning,
            stacklevel=3,
        )
    elif not all(have):
        label = heights[have.index(False)][1]
        raise DataError(f"{path}: {label}: track point has no <ele> but others have one")
    return tracks


def _value_place(text: str, message: str) -> str:
    """Return ``"line L: "`` of the first line holding the bad value gpxpy names, or ``""``."""
    found = _BAD_VALUE.search(message)
    if found:
        value = found.group(1)
        for pattern in (f'"{value}"', f"'{value}'", f">{value}<"):
            offset = text.find(pattern)
            if offset >= 0:
                return f"line {_line_of(text, offset)}: "
    return ""


def _datetime_ns(stamp: dt.datetime) -> int:
    """Return a datetime as integer ns since the Unix epoch (a naive one is taken as UTC)."""
    if stamp.utcoffset() is None:
        stamp = stamp.replace(tzinfo=dt.timezone.utc)
    delta = stamp - _EPOCH
    return (delta.days * 86_400 + delta.seconds) * _NS_PER_S + delta.microseconds * 1_000


def _first_fix(tracks: Sequence[_Track]) -> Origin:
    """Return the first point of the first track, as an ENU origin."""
    first = tracks[0].geodetic[0]
    return (float(first[0]), float(first[1]), float(first[2]))


def _track_names(path: Path, tracks: Sequence[_Track], wanted: str | None) -> list[str | None]:
    """Name each track; None marks a track not to read (not the ``wanted`` one).

    Raises:
        UsageError: If ``wanted`` names none of several tracks.
    """
    if len(tracks) == 1:
        return [wanted or path.stem]
    counts = Counter(track.name for track in tracks)
    names: list[str | None] = [
        track.name
        if track.name is not None and counts[track.name] == 1
        else f"{path.stem}:{track.index}"
        for track in tracks
    ]
    if wanted is None:
        return names
    if wanted not in names:
        raise UsageError(f"{path}: no track {wanted!r}; tracks are {', '.join(map(str, names))}")
    return [name if name == wanted else None for name in names]


def looks_like_gpx(path: Path) -> bool:
    """Whether ``path`` starts like a GPX document (a ``<gpx`` element in its first 4 KiB).

    Never raises.
    """
    try:
        with Path(path).open("rb") as handle:
            start = handle.read(_GPX_PROBE_BYTES)
    except OSError:
        return False
    return b"<gpx" in start


# ---------------------------------------------------------------- NMEA


@dataclass(frozen=True)
class _Sentence:
    """A GGA or RMC sentence: line, kind, UTC time of day in ns, date, fix (or None)."""

    line: int
    kind: str
    time_ns: int
    date: dt.date | None
    fix: tuple[float, float, float] | None


def read_nmea(
    path: Path | str,
    *,
    body: str | None = None,
    date: dt.date | str | None = None,
    enu_origin: Sequence[float] | None = None,
    **unknown: Any,
) -> Recording:
    """Read an NMEA 0183 log (GGA and RMC sentences) into a one-body Recording.

    Args:
        path: The log, one sentence a line. It is only read, never changed.
        body: Name of the body (default: the file stem).
        date: UTC date of the first fix (``"YYYY-MM-DD"`` or a date), used only
            when no RMC sentence dates it.
        enu_origin: (latitude°, longitude°, altitude m) of the local ENU frame;
            default the first fix.
        **unknown: Any other option is a usage error.

    Returns:
        One Trajectory with ENU positions in metres. ``Recording.metadata`` holds
        ``source``, ``format`` ("nmea"), ``samples_from`` ("GGA" or "RMC"),
        ``dated`` ("RMC", "date option" or None), ``checksum_errors`` and
        ``ignored_sentences`` (type -> count); the trajectory's metadata holds
        ``source``, the :class:`ingest.timebase.TimeReport` fields and ``enu_origin``.

    Raises:
        DataError: If a line is not an NMEA sentence, a GGA/RMC field is malformed,
            there is no GGA or RMC fix, or fewer than 2 fixes at distinct times.
        UsageError: If an option is unknown or invalid.

    Warns:
        DataWarning: For skipped checksum errors (one warning with the count),
            dropped sentences without a fix, a log without date or altitude, and
            sorted lines, dropped repeats or time gaps.
    """
    check_options("read_nmea", unknown, _NMEA_OPTIONS)
    path = Path(path)
    name = body_name("read_nmea", body, path)
    origin = _origin("read_nmea", enu_origin)
    start_date = _date_option(date)
    sentences, checksum_lines, ignored = _nmea_sentences(path)
    where = str(path)
    if checksum_lines:
        warnings.warn(
            f"{where}: {len(checksum_lines)} sentences with a wrong checksum were skipped "
            f"(the first on line {checksum_lines[0]})",
            DataWarning,
            stacklevel=2,
        )
    kind = "GGA" if any(s.kind == "GGA" for s in sentences) else "RMC"
    candidates = [s for s in sentences if s.kind == kind]
    if not candidates:
        raise DataError(f"{where}: no GGA or RMC sentence")
    samples = [s for s in candidates if s.fix is not None]
    if len(samples) < len(candidates):
        warnings.warn(
            f"{where}: {len(candidates) - len(samples)} of {len(candidates)} {kind} sentences "
            f"have no fix and were dropped",
            DataWarning,
            stacklevel=2,
        )
    if not samples:
        raise DataError(f"{where}: no {kind} sentence has a fix")
    if kind == "RMC":
        warnings.warn(
            f"{where}: no GGA sentences; positions from RMC with altitude taken as 0 m",
            DataWarning,
            stacklevel=2,
        )
    dated = "RMC" if any(s.date is not None for s in sentences) else None
    if dated is None and start_date is not None:
        dated = "date option"
    elif dated is None:
        warnings.warn(
            f"{where}: no RMC sentence gives the date; times counted from 1970-01-01 "
            f"(pass date=YYYY-MM-DD for absolute times)",
            DataWarning,
            stacklevel=2,
        )
    stamps = _absolute_times(sentences, start_date or dt.date(1970, 1, 1))
    chosen = [i for i, s in enumerate(sentences) if s.kind == kind and s.fix is not None]
    geodetic = np.array([sentences[i].fix for i in chosen], dtype=np.float64)
    first = geodetic[0]
    trajectory = _enu_trajectory(
        name,
        np.array([stamps[i] for i in chosen], dtype=np.int64),
        geodetic,
        origin or (float(first[0]), float(first[1]), float(first[2])),
        where=where,
        labels=[f"line {sentences[i].line}" for i in chosen],
        metadata={},
    )
    return Recording.of(
        trajectory,
        source=where,
        format="nmea",
        samples_from=kind,
        dated=dated,
        checksum_errors=len(checksum_lines),
        ignored_sentences=dict(ignored),
    )


def _date_option(value: Any) -> dt.date | None:
    """Validate the ``date`` option: a date, a ``YYYY-MM-DD`` text or None."""
    if value is None or (isinstance(value, dt.date) and not isinstance(value, dt.datetime)):
        return value
    if isinstance(value, str):
        try:
            return dt.date.fromisoformat(value.strip())
        except ValueError:
            pass
    raise UsageError(f"read_nmea: date must be YYYY-MM-DD, got {value!r}")


def _nmea_sentences(path: Path) -> tuple[list[_Sentence], list[int], Counter[str]]:
    """Parse the log's GGA and RMC sentences.

    Returns:
        The GGA and RMC sentences in file order, the line numbers of sentences
        with a wrong checksum, and the count of each other sentence type.

    Raises:
        DataError: At a line that is not a sentence or a malformed GGA/RMC field.
    """
    import pynmea2

    sentences: list[_Sentence] = []
    checksum_lines: list[int] = []
    ignored: Counter[str] = Counter()
    for line, text in numbered_lines(path):
        try:
            message = pynmea2.parse(text)
        except pynmea2.ChecksumError:
            checksum_lines.append(line)
            continue
        except pynmea2.SentenceTypeError:
            ignored[_sentence_type(text)] += 1
            continue
        except pynmea2.ParseError:
            shown = text if len(text) <= 40 else f"{text[:40]}..."
            raise DataError(f"{path}: line {line}: not an NMEA sentence: {shown!r}") from None
        kind = getattr(message, "sentence_type", None)
        if kind not in ("GGA", "RMC"):
            ignored[str(kind or type(message).__name__)] += 1
            continue
        try:
            sentences.append(_gga(line, message) if kind == "GGA" else _rmc(line, message))
        except (ValueError, IndexError) as exc:
            raise DataError(f"{path}: line {line}: malformed {kind} sentence ({exc})") from None
    return sentences, checksum_lines, ignored


def _sentence_type(text: str) -> str:
    """Return the type of a sentence (``GSV`` of ``$GPGSV,...``), for the ignored counts."""
    return text.lstrip("$").split(",", 1)[0][2:] or "?"


def _field(message: Any, name: str) -> str:
    """Return a sentence field's raw text ("" when the sentence is shorter)."""
    index = message.name_to_idx[name]
    data: list[str] = message.data
    return data[index].strip() if index < len(data) else ""


def _time_of_day_ns(text: str) -> int:
    """Return ``hhmmss[.sss]`` UTC as ns since midnight, exactly.

    Raises:
        ValueError: If the text is not a time of day.
    """
    found = _TIME_OF_DAY.match(text)
    if not found:
        raise ValueError(f"time {text!r} is not hhmmss.sss")
    hours, minutes = int(found.group(1)), int(found.group(2))
    try:
        seconds = Decimal(found.group(3))
    except InvalidOperation:
        raise ValueError(f"time {text!r} is not hhmmss.sss") from None
    if hours > 23 or minutes > 59 or seconds >= 61:
        raise ValueError(f"time {text!r} is out of range")
    return (hours * 3600 + minutes * 60) * _NS_PER_S + int(seconds * _NS_PER_S)


def _latitude_longitude(message: Any) -> tuple[float, float] | None:
    """Return (latitude°, longitude°), or None when the fields are empty."""
    fields = [_field(message, name) for name in ("lat", "lat_dir", "lon", "lon_dir")]
    if not all(fields):
        return None
    if fields[1] not in ("N", "S") or fields[3] not in ("E", "W"):
        raise ValueError(f"hemisphere {fields[1]!r}/{fields[3]!r} is not N/S and E/W")
    return float(message.latitude), float(message.longitude)


def _gga(line: int, message: Any) -> _Sentence:
    """Read a GGA sentence; ``fix`` is None for quality 0 (no fix) or no position."""
    quality = _field(message, "gps_qual")
    position = _latitude_longitude(message)
    if quality in ("", "0") or position is None:
        return _Sentence(line, "GGA", 0, None, None)
    if not quality.isdigit():
        raise ValueError(f"fix quality {quality!r} is not a number")
    altitude_text = _field(message, "altitude")
    if not altitude_text:
        raise ValueError("a fix without altitude")
    separation = _field(message, "geo_sep")
    height = float(altitude_text) + (float(separation) if separation else 0.0)
    time_ns = _time_of_day_ns(_field(message, "timestamp"))
    return _Sentence(line, "GGA", time_ns, None, (*position, height))


def _rmc(line: int, message: Any) -> _Sentence:
    """Read an RMC sentence; void (status V) ones have neither fix nor date."""
    if _field(message, "status") != "A":
        return _Sentence(line, "RMC", 0, None, None)
    position = _latitude_longitude(message)
    time_ns = _time_of_day_ns(_field(message, "timestamp"))
    date_text = _field(message, "datestamp")
    date = dt.datetime.strptime(date_text, "%d%m%y").date() if date_text else None
    fix = None if position is None else (*position, 0.0)
    return _Sentence(line, "RMC", time_ns, date, fix)


def _absolute_times(sentences: Sequence[_Sentence], start_date: dt.date) -> list[int]:
    """Return each sentence's UTC time in ns since the epoch (0 for those without a fix).

    Dated sentences (valid RMC) give their own date; every other one takes the day
    that puts it nearest to the sentence before it (after it, before the first
    dated one). Without a dated sentence the first fix is on ``start_date``.
    """
    timed = [i for i, s in enumerate(sentences) if s.fix is not None or s.date is not None]
    stamps = [0] * len(sentences)
    if not timed:
        return stamps
    dated = [i for i in timed if sentences[i].date is not None]
    anchor = dated[0] if dated else timed[0]
    day = sentences[anchor].date or start_date
    reference = (day - _EPOCH.date()).days * _NS_PER_DAY + sentences[anchor].time_ns
    position = timed.index(anchor)
    for order in (timed[position:], timed[position::-1]):
        previous = reference
        for i in order:
            sentence = sentences[i]
            if sentence.date is not None:
                stamp = (sentence.date - _EPOCH.date()).days * _NS_PER_DAY + sentence.time_ns
            else:
                days = (previous - sentence.time_ns + _NS_PER_DAY // 2) // _NS_PER_DAY
                stamp = days * _NS_PER_DAY + sentence.time_ns
            stamps[i] = previous = stamp
    return stamps


def looks_like_nmea(path: Path) -> bool:
    """Whether the first lines of ``path`` look like NMEA 0183 sentences.

    True when each of the first (up to 5) non-blank lines starts like ``$GPGGA,``
    (``$``, talker and sentence type, comma). Reads only the start of the file and
    never raises.
    """
    lines = head(path, comment=None)
    return bool(lines) and all(_SENTENCE.match(line) for line in lines)
