"""Body masses and a track definition carried inside a recording, as JSON.

A recording may carry what the analysis needs besides the motion. The writers in
:mod:`ingest.writers` (and the simulator) store it; the readers hand it on:
masses go into each ``Trajectory.mass``, the track dict into
``Recording.metadata["track"]``, and command-line options override both.

The document (JSON, UTF-8)::

    {
      "format": "frenet-metadata",
      "version": 1,
      "bodies": {
        "wheelset": {"topic": "/wheelset/odom", "mass_kg": 1568.0}
      },
      "track": {"format": "frenet-track", "version": 1, ...}
    }

* ``bodies`` maps a body name to its ``topic`` (a topic selector such as
  ``"/tf:odom->base_link"``, optional) and ``mass_kg`` (optional: a number from
  :data:`MIN_MASS_KG` = 1e-3 kg to :data:`MAX_MASS_KG` = 1e7 kg, a gram to ten
  thousand tonnes; anything else, including 1e308 or an integer too big for a float,
  is refused).
  A reader names the body read from that topic after the key, unless the user
  names it otherwise.
* ``track`` is optional; it is the dict of ``frenet.track.Track.to_dict()``.
* Unknown keys are kept in ``extra`` and ignored.
* The JSON text may nest at most ``frenet.fileio.MAX_DOCUMENT_DEPTH`` levels deep.

Where it lives:

* **MCAP**, a Metadata record named ``frenet`` (string values): ``format``,
  ``version``, ``bodies`` (the bodies object as JSON text) and, optionally,
  ``track`` (the track dict as JSON text). Or an Attachment named
  ``frenet.json`` (media type ``application/json``) holding the whole document.
  An attachment whose JSON document has ``"format": "frenet-track"`` is taken as
  the track. Where both a record and an attachment are present, the record wins
  field by field.
* **ROS 2 bag**: ``custom_data["frenet"]`` in ``metadata.yaml``, the whole document
  as JSON text.
* **ROS 1 bag**: the topic ``/frenet/metadata`` (``std_msgs/String``), one message
  holding the whole document.
"""

from __future__ import annotations

import json
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from typing import Any

from frenet.errors import DataError, shorten
from frenet.fileio import MAX_DOCUMENT_DEPTH

__all__ = [
    "ATTACHMENT_NAME",
    "BAG_TOPIC",
    "FORMAT",
    "MAX_MASS_KG",
    "MIN_MASS_KG",
    "RECORD_NAME",
    "VERSION",
    "BodyInfo",
    "FrenetMetadata",
    "from_document",
    "from_json_text",
    "from_mcap",
    "to_record",
]

FORMAT = "frenet-metadata"
VERSION = 1
RECORD_NAME = "frenet"
ATTACHMENT_NAME = "frenet.json"
BAG_TOPIC = "/frenet/metadata"
TRACK_FORMAT = "frenet-track"
#: The masses accepted in ``mass_kg``, in kg.
MIN_MASS_KG = 1e-3
MAX_MASS_KG = 1e7


@dataclass(frozen=True)
class BodyInfo:
    """What the metadata says about one body.

    Attributes:
        topic: Topic selector the body is read from, or None.
        mass_kg: Mass in kg, or None.
    """

    topic: str | None = None
    mass_kg: float | None = None


@dataclass(frozen=True)
class FrenetMetadata:
    """The parsed document.

    Attributes:
        bodies: Body name -> :class:`BodyInfo`.
        track: The track dict (``frenet-track`` schema), or None.
        extra: Unknown top-level keys, kept as found.
    """

    bodies: Mapping[str, BodyInfo] = field(default_factory=dict)
    track: Mapping[str, Any] | None = None
    extra: Mapping[str, Any] = field(default_factory=dict)

    def to_document(self) -> dict[str, Any]:
        """Return the JSON-ready document."""
        bodies: dict[str, dict[str, Any]] = {}
        for name, info in self.bodies.items():
            entry: dict[str, Any] = {}
            if info.topic is not None:
                entry["topic"] = info.topic
            if info.mass_kg is not None:
                entry["mass_kg"] = info.mass_kg
            bodies[name] = entry
        document: dict[str, Any] = {"format": FORMAT, "version": VERSION, "bodies": bodies}
        if self.track is not None:
            document["track"] = dict(self.track)
        return document

    def to_json(self) -> str:
        """Return the document as JSON text."""
        return json.dumps(self.to_document(), sort_keys=True)

    def name_for(self, selector: str) -> str | None:
        """Return the body name the metadata gives the topic ``selector``, or None."""
        for name, info in self.bodies.items():
            if info.topic == selector:
                return name
        return None

    def merged(self, other: FrenetMetadata) -> FrenetMetadata:
        """Return this document with fields it lacks taken from ``other``."""
        bodies = dict(other.bodies)
        bodies.update(self.bodies)
        return FrenetMetadata(
            bodies=bodies,
            track=self.track if self.track is not None else other.track,
            extra={**other.extra, **self.extra},
        )


def _body(name: str, value: Any, where: str) -> BodyInfo:
    here = f"{where}: frenet metadata body {shorten(name)}"
    if not isinstance(value, Mapping):
        raise DataError(f"{here} must be an object")
    topic = value.get("topic")
    if topic is not None and not isinstance(topic, str):
        raise DataError(f"{here}: topic must be a string")
    mass = value.get("mass_kg")
    if mass is not None:
        if isinstance(mass, bool) or not isinstance(mass, (int, float)):
            raise DataError(f"{here}: mass_kg must be a number")
        # Compared before any conversion: an integer may be too big for a float.
        if mass <= 0:
            raise DataError(f"{here}: mass_kg must be positive, got {shorten(mass)}")
        if not MIN_MASS_KG <= mass <= MAX_MASS_KG:
            raise DataError(
                f"{here}: mass_kg must be from {MIN_MASS_KG:g} to {MAX_MASS_KG:g} kg, "
                f"got {shorten(mass)}"
            )
        mass = float(mass)
    return BodyInfo(topic=topic, mass_kg=mass)


def from_document(document: Any, where: str) -> FrenetMetadata:
    """Parse a ``frenet-metadata`` document (already decoded from JSON).

    Args:
        document: The decoded JSON value.
        where: File (and topic), for messages.

    Raises:
        DataError: If the document is not a ``frenet-metadata`` object of a known
            version, or a field has the wrong type.
    """
    if not isinstance(document, Mapping) or document.get("format") != FORMAT:
        raise DataError(f"{where}: frenet metadata is not a {FORMAT!r} JSON object")
    version = document.get("version")
    if version != VERSION:
        raise DataError(f"{where}: frenet metadata version {shorten(version)} is not supported")
    bodies_value = document.get("bodies", {})
    if not isinstance(bodies_value, Mapping):
        raise DataError(f"{where}: frenet metadata 'bodies' must be an object")
    track = document.get("track")
    if track is not None and not isinstance(track, Mapping):
        raise DataError(f"{where}: frenet metadata 'track' must be an object")
    extra = {k: v for k, v in document.items() if k not in {"format", "version", "bodies", "track"}}
    return FrenetMetadata(
        bodies={str(k): _body(str(k), v, where) for k, v in bodies_value.items()},
        track=track,
        extra=extra,
    )


def _loads(text: str | bytes, where: str) -> Any:
    problem: str | None
    try:
        document = json.loads(text)
    except RecursionError:
        document = None
        problem = "nested too deeply"
    except (ValueError, UnicodeDecodeError) as exc:
        raise DataError(
            f"{where}: frenet metadata is not valid JSON ({shorten(str(exc), 200)})"
        ) from None
    else:
        problem = _depth_problem(document)
    if problem:
        raise DataError(f"{where}: frenet metadata is {problem}")
    return document


def _depth_problem(document: Any) -> str | None:
    """Say so if ``document`` nests deeper than ``MAX_DOCUMENT_DEPTH`` (checked iteratively)."""
    pending: list[tuple[Any, int]] = [(document, 1)]
    while pending:
        value, depth = pending.pop()
        if isinstance(value, (dict, list)):
            if depth > MAX_DOCUMENT_DEPTH:
                return f"nested more than {MAX_DOCUMENT_DEPTH} levels deep"
            items = value.values() if isinstance(value, dict) else value
            pending.extend((item, depth + 1) for item in items)
    return None


def _version(text: str) -> int | None:
    """The version number in a record's string map (ASCII digits), or None."""
    return int(text) if text.isascii() and text.isdigit() and len(text) <= 9 else None


def to_record(metadata: FrenetMetadata) -> dict[str, str]:
    """Return the string map of the MCAP Metadata record named :data:`RECORD_NAME`."""
    document = metadata.to_document()
    record = {
        "format": FORMAT,
        "version": str(VERSION),
        "bodies": json.dumps(document["bodies"], sort_keys=True),
    }
    if "track" in document:
        record["track"] = json.dumps(document["track"], sort_keys=True)
    return record


def from_mcap(
    records: Iterable[tuple[str, Mapping[str, str]]],
    attachments: Iterable[tuple[str, str, bytes]],
    where: str,
) -> FrenetMetadata | None:
    """Find the frenet metadata among an MCAP file's metadata records and attachments.

    Args:
        records: ``(name, string map)`` of each Metadata record.
        attachments: ``(name, media type, data)`` of each Attachment.
        where: The file, starting error messages.

    Returns:
        The metadata, or None if the file carries none.

    Raises:
        DataError: If a ``frenet`` record or ``frenet.json`` attachment is malformed.
    """
    found: FrenetMetadata | None = None
    for name, values in records:
        if name != RECORD_NAME:
            continue
        here = f"{where}, metadata record {name!r}"
        document: dict[str, Any] = {
            "format": values.get("format"),
            "version": _version(values.get("version", "")),
            "bodies": _loads(values.get("bodies", "{}"), here),
        }
        if "track" in values:
            document["track"] = _loads(values["track"], here)
        found = from_document(document, here)
    for name, _media_type, data in attachments:
        here = f"{where}, attachment {shorten(name)}"
        if name == ATTACHMENT_NAME:
            parsed = from_document(_loads(data, here), here)
        elif name.endswith(".json"):
            try:
                document = json.loads(data)
            except (ValueError, UnicodeDecodeError, RecursionError):
                continue
            if _depth_problem(document):
                continue
            if not isinstance(document, Mapping) or document.get("format") != TRACK_FORMAT:
                continue
            parsed = FrenetMetadata(track=document)
        else:
            continue
        found = parsed if found is None else found.merged(parsed)
    return found


def from_json_text(text: str | bytes, where: str) -> FrenetMetadata:
    """Parse the document from JSON text (bag ``custom_data`` or metadata topic).

    Args:
        text: JSON text (UTF-8 bytes or str).
        where: File (and topic), for messages.

    Raises:
        DataError: If the text is not a valid document.
    """
    return from_document(_loads(text, where), where)
