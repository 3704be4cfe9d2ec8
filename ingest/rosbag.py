"""Read trajectories from ROS bags with rosbags' ``AnyReader``.

Inputs:

* a ROS 1 ``.bag`` file;
* a ROS 2 bag directory (``metadata.yaml`` plus sqlite3 ``.db3`` or ``.mcap``
  storage files);
* a standalone ROS 2 ``.db3`` storage file (no ``metadata.yaml``).

Message types, selection, time and pairing are as for MCAP (see
:mod:`ingest.messages`). Fixed-layout types are parsed in bulk from the raw
message bytes (:mod:`ingest.cdr_fast`); in a ROS 2 bag with MCAP storage the raw
messages come from the MCAP chunk layer of :mod:`ingest.mcap`, the fastest path.

Message definitions: the ones embedded in the bag are used; a ROS 2 bag without
them (older rosbag2 versions) falls back to the standard ROS 2 Humble types, and
a type that is neither embedded nor standard is an error.

The frenet metadata (masses, track; :mod:`ingest.metadata`) is read from
``custom_data["frenet"]`` of a ROS 2 bag and from the ``/frenet/metadata`` topic
of a ROS 1 bag.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from frenet.errors import DataError
from frenet.trajectory import Recording
from ingest.cdr_fast import LAYOUTS, Columns, concat_columns, decode_bulk
from ingest.messages import TopicInfo, assemble_recording, extract_columns, normalize_type
from ingest.metadata import BAG_TOPIC, FrenetMetadata, from_json_text
from ingest.options import ReadOptions

__all__ = ["BagSource", "read_bag"]


def _standard_types() -> Any:
    from rosbags.typesys import Stores, get_typestore

    return get_typestore(Stores.ROS2_HUMBLE)


def _check_path(path: Path) -> None:
    """Fail with one line for inputs that are not bags."""
    if not path.exists():
        raise DataError(f"{path}: no such file or directory")
    if path.is_dir():
        if not (path / "metadata.yaml").is_file():
            storage = sorted(p.name for p in path.iterdir() if p.suffix in (".db3", ".mcap"))
            hint = f"; open the storage file {storage[0]} directly" if storage else ""
            raise DataError(f"{path}: not a ROS 2 bag directory: metadata.yaml is missing{hint}")
    elif path.suffix.lower() not in (".bag", ".db3"):
        raise DataError(f"{path}: not a ROS bag (expected a .bag or .db3 file or a bag directory)")


class BagSource:
    """An open bag: its topics, raw messages and metadata.

    Use as a context manager.

    Args:
        path: A ``.bag`` file, a ROS 2 bag directory or a ``.db3`` file.

    Raises:
        DataError: If the path is not a readable bag.
    """

    def __init__(self, path: Path) -> None:
        from rosbags.highlevel import AnyReader

        _check_path(path)
        self.path = path
        self.where = str(path)
        try:
            self.reader = AnyReader([path], default_typestore=_standard_types())
        except Exception as exc:  # rosbags raises several error types here
            raise DataError(f"{path}: cannot open bag ({_reason(exc)})") from None

    def __enter__(self) -> BagSource:
        try:
            self.reader.open()
        except Exception as exc:  # rosbags raises several error types here
            raise DataError(f"{self.where}: cannot open bag ({_reason(exc)})") from None
        if self.is_ros2:
            self._add_standard_types()
        return self

    def __exit__(self, *exc: object) -> None:
        self.reader.close()

    @property
    def is_ros2(self) -> bool:
        """Whether this is a ROS 2 bag (else ROS 1)."""
        return bool(self.reader.is2)

    def _add_standard_types(self) -> None:
        """Register standard ROS 2 types the bag uses but does not define."""
        from rosbags.typesys import get_types_from_msg

        store = self.reader.typestore
        standard = _standard_types()
        for connection in self.reader.connections:
            name = connection.msgtype
            if name in store.fielddefs or name not in standard.fielddefs:
                continue
            text, _ = standard.generate_msgdef(name, ros_version=2)
            try:
                store.register(get_types_from_msg(text, name))
            except Exception as exc:  # a clash with a definition embedded in the bag
                raise DataError(
                    f"{self.where}, topic {connection.topic}: message type {name} "
                    f"cannot be registered ({_reason(exc)})"
                ) from None

    def _problem(self, connection: Any) -> str | None:
        if connection.msgtype not in self.reader.typestore.fielddefs:
            return (
                f"message type {connection.msgtype} has no definition in the bag and is not "
                f"a standard ROS 2 type"
            )
        if self.is_ros2:
            encoding = getattr(connection.ext, "serialization_format", "cdr")
            if encoding != "cdr":
                return f"unsupported serialization format {encoding!r}"
        return None

    def catalog(self) -> dict[str, TopicInfo]:
        """Return the bag's topics (the metadata topic of ROS 1 bags left out).

        Raises:
            DataError: If one topic carries several message types.
        """
        catalog: dict[str, TopicInfo] = {}
        by_topic: dict[str, list[Any]] = {}
        for connection in self.reader.connections:
            by_topic.setdefault(connection.topic, []).append(connection)
        for topic, connections in by_topic.items():
            if topic == BAG_TOPIC:
                continue
            types = sorted({normalize_type(c.msgtype) for c in connections})
            if len(types) > 1:
                raise DataError(
                    f"{self.where}, topic {topic}: connections carry different message types "
                    f"({', '.join(types)})"
                )
            problems = [p for p in (self._problem(c) for c in connections) if p]
            catalog[topic] = TopicInfo(
                topic=topic,
                type_name=connections[0].msgtype,
                encoding="cdr" if self.is_ros2 else "ros1",
                count=sum(c.msgcount for c in connections),
                problem=problems[0] if problems else None,
            )
        return catalog

    def frenet_metadata(self) -> FrenetMetadata | None:
        """Return the frenet metadata carried by the bag, or None."""
        if self.is_ros2:
            storage: Any = getattr(self.reader.readers[0], "storage", None)
            custom = getattr(getattr(storage, "metadata", None), "custom", None) or {}
            text = custom.get("frenet")
            if text is None:
                return None
            return from_json_text(text, f"{self.where}, custom_data 'frenet'")
        connections = [c for c in self.reader.connections if c.topic == BAG_TOPIC]
        if not connections:
            return None  # an empty filter would mean every connection
        for connection, _, raw in self.reader.messages(connections=connections):
            message: Any = self.reader.deserialize(raw, connection.msgtype)
            return from_json_text(str(message.data), f"{self.where}, topic {BAG_TOPIC}")
        return None

    def mcap_storage(self) -> list[Path] | None:
        """The MCAP storage files of an uncompressed ROS 2 bag directory, or None."""
        if not (self.is_ros2 and self.path.is_dir()):
            return None
        import yaml

        try:
            info = yaml.safe_load((self.path / "metadata.yaml").read_text())
            bag = info["rosbag2_bagfile_information"]
            if bag.get("storage_identifier") != "mcap" or bag.get("compression_mode"):
                return None
            return [self.path / Path(name).name for name in bag["relative_file_paths"]]
        except (OSError, KeyError, TypeError, ValueError, AttributeError, yaml.YAMLError):
            return None

    def columns(self, topic: str, *, fast: bool = True) -> Columns:
        """Read one topic's messages into columns.

        Args:
            topic: Topic name.
            fast: Decode supported message types in bulk (else message by message).

        Raises:
            DataError: If a message cannot be decoded.
        """
        here = f"{self.where}, topic {topic}"
        connections = [c for c in self.reader.connections if c.topic == topic]
        type_name = connections[0].msgtype
        layout = LAYOUTS.get(normalize_type(type_name))
        if fast and layout is not None:
            storage = self.mcap_storage()
            if storage is not None:
                bulk = self._mcap_columns(storage, topic, here)
                if bulk is not None:
                    return bulk
            raws: list[bytes] = []
            logs: list[int] = []
            for _, timestamp, raw in self.reader.messages(connections=connections):
                raws.append(raw)
                logs.append(timestamp)
            if raws:
                lengths = np.fromiter((len(r) for r in raws), dtype=np.int64, count=len(raws))
                starts = np.concatenate([[0], np.cumsum(lengths)[:-1]]).astype(np.int64)
                buf = np.frombuffer(b"".join(raws), dtype=np.uint8)
                columns = decode_bulk(
                    layout,
                    buf,
                    starts,
                    lengths,
                    np.array(logs, np.int64),
                    ros1=not self.is_ros2,
                    where=here,
                )
                if columns is not None:
                    return columns
        decoded = []
        for index, (connection, timestamp, raw) in enumerate(
            self.reader.messages(connections=connections)
        ):
            try:
                decoded.append((timestamp, self.reader.deserialize(raw, connection.msgtype)))
            except Exception as exc:  # rosbags raises several error types on bad bytes
                raise DataError(
                    f"{here}: message {index} cannot be decoded ({_reason(exc)})"
                ) from None
        return extract_columns(type_name, decoded, where=here)

    def _mcap_columns(self, storage: Sequence[Path], topic: str, where: str) -> Columns | None:
        from ingest.mcap import McapFile, topic_columns

        parts = []
        for path in storage:
            with McapFile.open(path) as source:
                if not any(c.topic == topic for c in source.channels.values()):
                    continue
                parts.append(topic_columns(source, topic, fast=True, where=where))
        return concat_columns(parts) if parts else None


def _reason(exc: BaseException) -> str:
    """A one-line reason from a library exception."""
    text = " ".join(str(exc).split()) or type(exc).__name__
    return text


def read_bag(path: Path | str, *, options: ReadOptions | None = None, **keywords: Any) -> Recording:
    """Read a ROS 1 bag, a ROS 2 bag directory or a ``.db3`` file into a Recording.

    Args:
        path: The bag.
        options: What to read and how (:class:`ingest.options.ReadOptions`); default
            every usable topic, header time, bulk path.
        **keywords: Fields of :class:`~ingest.options.ReadOptions` (``topics``,
            ``bodies``, ``time``, ``fast``, ``enu_origin``, ``accel_pairs``),
            overriding ``options``; any other keyword is a usage error.

    Returns:
        The recording; ``metadata["format"]`` is ``"ros1-bag"``, ``"ros2-bag"`` or
        ``"ros2-db3"``.

    Raises:
        DataError: For a malformed bag or topic, a directory without
            ``metadata.yaml`` or a message type without a definition.
        UsageError: For an unknown option, a malformed selector or time source.
    """
    chosen = ReadOptions.of("read_bag", options, **keywords)
    path = Path(path)
    with BagSource(path) as source:
        fmt = "ros2-bag" if path.is_dir() else ("ros2-db3" if source.is_ros2 else "ros1-bag")
        recording = assemble_recording(
            source.catalog(),
            lambda topic: source.columns(topic, fast=chosen.fast),
            where=source.where,
            topics=chosen.selectors,
            bodies=chosen.bodies,
            time=chosen.time,
            enu_origin=chosen.enu_origin,
            accel_pairs=chosen.accel_pairs,
            frenet=source.frenet_metadata(),
            metadata={"format": fmt},
        )
    assert isinstance(recording, Recording)
    return recording
