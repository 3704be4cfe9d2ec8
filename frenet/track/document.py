"""Checks shared by the track-document readers: the common header and field values.

A track document (schema in :mod:`frenet.track.files`) starts with the fields every
track has (``format``, ``version``, ``name``, ``gauge_m``, and optionally
``cant_reference_m`` and ``cant_rule``) and then holds either
``sections`` (a designed track, :meth:`frenet.track.Track.from_dict`) or a
``centreline`` (a measured one, :meth:`frenet.track.MeasuredTrack.from_dict`). Every
error starts with the source and the field path, e.g. ``track.yaml: gauge_m: must be > 0``.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any, NamedTuple

from frenet.errors import DataError, shorten
from frenet.track.base import (
    DEFAULT_GAUGE_M,
    MAX_GAUGE_M,
    CantRule,
    cant_problem,
    default_cant_reference_m,
    number_or_nan,
)

__all__ = [
    "COMMON_FIELDS",
    "FORMAT",
    "VERSION",
    "Header",
    "check_fields",
    "field_name",
    "finite_number",
    "read_header",
]

FORMAT = "frenet-track"
VERSION = 1
#: Fields of every track document.
COMMON_FIELDS = ("format", "version", "name", "gauge_m", "cant_reference_m", "cant_rule")
#: Longest key quoted as is in a message.
_FIELD_NAME_LIMIT = 40


class Header(NamedTuple):
    """The common fields of a checked track document.

    Attributes:
        name: Track name.
        gauge_m: Gauge in m, > 0.
        measured: True for a measured track (``centreline``), False for a designed one.
        cant_reference_m: Cant reference (rail-head centre distance) in m; default
            gauge + 0.065 (1.500 for standard gauge).
        cant_rule: ``"sine"`` (default) or ``"tangent"``.
    """

    name: str
    gauge_m: float
    measured: bool
    cant_reference_m: float
    cant_rule: CantRule


def finite_number(
    value: Any, where: str, *, low: float = -math.inf, high: float = math.inf
) -> float:
    """Return ``value`` as a float.

    Args:
        value: The field's value.
        where: Source and field path for the message, e.g. ``"track.yaml: start.x_m"``.
        low: Smallest accepted value, in the field's unit.
        high: Largest accepted value, in the field's unit.

    Raises:
        DataError: If the value is not a finite number (booleans are refused; so are
            integers too large for a float) or lies outside ``[low, high]``.
    """
    number = number_or_nan(value)
    if not math.isfinite(number):
        raise DataError(f"{where}: must be a finite number, got {shorten(value)}")
    if not low <= number <= high:
        raise DataError(f"{where}: must be from {low:g} to {high:g}, got {shorten(value)}")
    return number


def field_name(key: str) -> str:
    """Return a document key as it may appear in a message: as is if short and printable.

    Other keys are quoted by :func:`frenet.errors.shorten`.

    Args:
        key: A mapping key of the document, as text.
    """
    return key if len(key) <= _FIELD_NAME_LIMIT and key.isprintable() else shorten(key)


def check_fields(data: Mapping[str, Any], allowed: tuple[str, ...], where: str) -> None:
    """Refuse fields of ``data`` that are not in ``allowed``.

    Args:
        data: A mapping of the document.
        allowed: Its known fields.
        where: Prefix of the message, ending in ``": "`` or ``"."``.

    Raises:
        DataError: Naming the first unknown field (in sorted order) and the known ones.
    """
    unknown = sorted(str(key) for key in data if key not in allowed)
    if unknown:
        raise DataError(
            f"{where}{field_name(unknown[0])}: unknown field; fields are {', '.join(allowed)}"
        )


def read_header(data: Any, source: str, default_name: str) -> Header:
    """Check the common fields of a track document and tell its kind.

    Args:
        data: The parsed document.
        source: Name used in messages (the file name).
        default_name: Track name when the document has none.

    Raises:
        DataError: If the document is not a mapping, a common field is bad, or it holds
            both or neither of ``sections`` and ``centreline``.
    """
    if not isinstance(data, Mapping):
        raise DataError(f"{source}: a track file must hold a mapping, got {type(data).__name__}")
    if data.get("format") != FORMAT:
        raise DataError(f"{source}: format: must be {FORMAT!r}, got {shorten(data.get('format'))}")
    if data.get("version") != VERSION or isinstance(data.get("version"), bool):
        raise DataError(
            f"{source}: version: unsupported {shorten(data.get('version'))}; "
            f"this reader knows {VERSION}"
        )
    name = data.get("name", default_name)
    if not isinstance(name, str) or not name:
        raise DataError(f"{source}: name: must be a non-empty string, got {shorten(name)}")
    gauge = finite_number(data.get("gauge_m", DEFAULT_GAUGE_M), f"{source}: gauge_m")
    if gauge <= 0:
        raise DataError(f"{source}: gauge_m: must be > 0, got {gauge!r}")
    if gauge > MAX_GAUGE_M:
        raise DataError(f"{source}: gauge_m: must be at most {MAX_GAUGE_M:g} m, got {gauge!r}")
    reference = data.get("cant_reference_m", default_cant_reference_m(gauge))
    rule = data.get("cant_rule", "sine")
    problem = cant_problem(gauge, reference, rule)
    if problem is not None:
        raise DataError(f"{source}: {problem[0]}: {problem[1]}")
    has_sections, has_centreline = "sections" in data, "centreline" in data
    if has_sections == has_centreline:
        raise DataError(
            f"{source}: sections: give either sections (designed track) or centreline "
            "(measured track)"
        )
    return Header(name, gauge, has_centreline, float(reference), rule)
