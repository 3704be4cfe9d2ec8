"""Shared fixtures of the ingest tests: small MCAP files written with the real mcap writers."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import pytest

#: A schema as (name, encoding, data), or the id of a schema the file lacks, or none.
Schema = tuple[str, str, bytes] | int | None


class McapFiles:
    """Writes small MCAP files into one folder with mcap's own writers.

    The writers are independent of ``ingest.writers``, so files from here test the
    readers against another implementation.

    Args:
        folder: Where the files go.
    """

    def __init__(self, folder: Path) -> None:
        self.folder = folder

    def ros2(
        self,
        name: str,
        type_name: str,
        messages: Sequence[tuple[str, dict[str, Any], int]],
        *,
        extra_types: Sequence[str] = (),
        chunk_size: int = 1024 * 1024,
        empty_topics: Sequence[str] = (),
    ) -> Path:
        """Write ROS 2 CDR messages with mcap_ros2's writer.

        Args:
            name: File name in the folder.
            type_name: ROS 2 type of the messages, e.g. ``geometry_msgs/msg/PoseStamped``.
            messages: (topic, message dict, log time ns); a ``"_type"`` key in the dict
                (removed) names one of ``extra_types`` instead.
            extra_types: More ROS 2 types used by messages.
            chunk_size: Chunk size in bytes.
            empty_topics: Topics of ``type_name`` registered without messages.
        """
        from mcap_ros2.writer import Writer
        from rosbags.typesys import Stores, get_typestore

        store = get_typestore(Stores.ROS2_HUMBLE)
        path = self.folder / name
        with path.open("wb") as handle:
            writer = Writer(handle, chunk_size=chunk_size)
            schemas = {}
            for type_ in (type_name, *extra_types):
                text, _ = store.generate_msgdef(type_, ros_version=2)
                schemas[type_] = writer.register_msgdef(type_, text)
            for topic, message, log_time in messages:
                schema = schemas[message.pop("_type", type_name)]
                writer.write_message(topic, schema, message, log_time=log_time)
            for topic in empty_topics:
                writer._writer.register_channel(
                    topic=topic, message_encoding="cdr", schema_id=schemas[type_name].id
                )
            writer.finish()
        return path

    def ros1(self, name: str, messages: Sequence[tuple[str, str, Any, int]]) -> Path:
        """Write ROS 1 encoded messages with ``ros1msg`` schemas.

        Args:
            name: File name in the folder.
            messages: (topic, ROS type such as ``geometry_msgs/msg/PoseStamped``,
                rosbags ROS 1 message, log time ns).
        """
        from rosbags.typesys import Stores, get_typestore

        store = get_typestore(Stores.ROS1_NOETIC)
        raw: list[tuple[str, str, Schema, bytes, int]] = []
        for topic, type_name, message, log in messages:
            text, _ = store.generate_msgdef(type_name, ros_version=1)
            schema = (type_name.replace("/msg/", "/"), "ros1msg", text.encode())
            data = bytes(store.serialize_ros1(message, type_name))
            raw.append((topic, "ros1", schema, data, log))
        return self.raw(name, raw, profile="ros1")

    def protobuf(self, name: str, messages: Sequence[tuple[str, Any, int]]) -> Path:
        """Write protobuf messages with mcap_protobuf's writer.

        Args:
            name: File name in the folder.
            messages: (topic, protobuf message, log and publish time ns).
        """
        from mcap_protobuf.writer import Writer

        path = self.folder / name
        with path.open("wb") as handle, Writer(handle) as writer:
            for topic, message, log_time in messages:
                writer.write_message(topic, message, log_time=log_time, publish_time=log_time)
        return path

    def raw(
        self,
        name: str,
        messages: Sequence[tuple[str, str, Schema, bytes, int]] = (),
        *,
        metadata: Mapping[str, Mapping[str, str]] | None = None,
        profile: str = "",
    ) -> Path:
        """Write records as given with mcap's plain writer.

        Args:
            name: File name in the folder.
            messages: (topic, message encoding, schema, data, log and publish time ns);
                a topic's channel is registered with its first message.
            metadata: Metadata records, name -> string map.
            profile: The header's profile.
        """
        from mcap.writer import Writer

        path = self.folder / name
        with path.open("wb") as handle:
            writer = Writer(handle)
            writer.start(profile=profile)
            schema_ids: dict[tuple[str, str, bytes], int] = {}
            channels: dict[str, int] = {}
            for topic, encoding, schema, data, log in messages:
                if topic not in channels:
                    if isinstance(schema, tuple) and schema not in schema_ids:
                        schema_ids[schema] = writer.register_schema(*schema)
                    channels[topic] = writer.register_channel(
                        topic=topic,
                        message_encoding=encoding,
                        schema_id=schema_ids[schema] if isinstance(schema, tuple) else schema or 0,
                    )
                writer.add_message(
                    channel_id=channels[topic], log_time=log, publish_time=log, data=data
                )
            for record, values in (metadata or {}).items():
                writer.add_metadata(record, dict(values))
            writer.finish()
        return path


@pytest.fixture
def mcap_files(tmp_path: Path) -> McapFiles:
    """MCAP files written into ``tmp_path`` with mcap's own writers."""
    return McapFiles(tmp_path)
