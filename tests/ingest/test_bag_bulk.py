"""Bulk bag readers (ingest.bag_bulk): identical to rosbags' per-message path.

Bags are written with rosbags' own writers (and ingest.writers, which use them);
the reference is rosbags reading them message by message (``fast=False``).
"""

from __future__ import annotations

import hashlib
import shutil
import struct
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from frenet.trajectory import Recording, Trajectory
from ingest.bag_bulk import Ros1Bag
from ingest.cdr_fast import LAYOUTS, Columns, encode_bulk
from ingest.rosbag import BagSource, read_bag
from ingest.writers import write_ros1_bag, write_ros2_bag

START_NS = 1_700_000_000_000_000_000
SAMPLES = Path(__file__).resolve().parents[2] / "sample_data"


def recording(n: int = 200) -> Recording:
    t = np.arange(n) * 0.01
    omega = 2 * np.pi * 0.9
    position = np.column_stack([15.0 * t, 0.005 * np.sin(omega * t), np.zeros(n)])
    velocity = np.column_stack([np.full(n, 15.0), 0.005 * omega * np.cos(omega * t), np.zeros(n)])
    wheelset = Trajectory(
        "wheelset",
        t,
        position,
        velocity=velocity,
        acceleration=np.zeros((n, 3)),
        mass=1568.0,
        frame_id="odom",
        start_ns=START_NS,
    )
    marker = Trajectory("marker", t, position - 1.0, frame_id="map", start_ns=START_NS)
    return Recording.of(wheelset, marker)


def assert_same_columns(fast: Columns, slow: Columns) -> None:
    """Row for row the same: stamps, log times, message indices, frame ids and values."""
    np.testing.assert_array_equal(fast.stamp_ns, slow.stamp_ns)
    np.testing.assert_array_equal(fast.log_ns, slow.log_ns)
    np.testing.assert_array_equal(fast.message, slow.message)
    assert [fast.frames[i] for i in fast.frame] == [slow.frames[i] for i in slow.frame]
    assert (fast.child is None) == (slow.child is None)
    if fast.child is not None and slow.child is not None:
        assert [fast.children[i] for i in fast.child] == [slow.children[i] for i in slow.child]
    assert list(fast.values) == list(slow.values)
    for name in fast.values:
        np.testing.assert_array_equal(fast.values[name], slow.values[name])


def assert_bulk_matches_reference(path: Path) -> None:
    with BagSource(path) as source:
        topics = list(source.catalog())
        assert topics
        for topic in topics:
            assert_same_columns(source.columns(topic), source.columns(topic, fast=False))


def ros1_connections(path: Path) -> list[tuple[Any, ...]]:
    from rosbags.rosbag1 import Reader

    with Reader(path) as reader:
        return [tuple(c[:7]) for c in reader.connections]


def ros1_messages(path: Path, topic: str | None = None) -> list[tuple[int, int, bytes]]:
    from rosbags.rosbag1 import Reader

    with Reader(path) as reader:
        wanted = [c for c in reader.connections if topic is None or c.topic == topic]
        return [(c.id, t, raw) for c, t, raw in reader.messages(connections=wanted)]


def pose_rows(stamps: np.ndarray, frame: str, *, ros1: bool) -> np.ndarray:
    doubles = np.random.default_rng(len(stamps)).normal(size=(len(stamps), 7))
    return encode_bulk(LAYOUTS["geometry_msgs/PoseStamped"], stamps, frame, doubles, ros1=ros1)


def write_ros1(
    path: Path,
    streams: list[tuple[str, str, np.ndarray]],
    *,
    compression: str = "none",
    chunk_bytes: int = 1 << 20,
) -> Path:
    """A ROS 1 bag of PoseStamped streams (topic, frame, log times ns), written in turns.

    Streams on the same topic become connections of their own (callerids differ).
    """
    from rosbags.rosbag1 import Writer
    from rosbags.typesys import Stores, get_typestore

    store = get_typestore(Stores.ROS1_NOETIC)
    writer = Writer(path)
    if compression != "none":
        writer.set_compression(getattr(Writer.CompressionFormat, compression.upper()))
    writer.chunk_threshold = chunk_bytes
    with writer:
        connections = [
            writer.add_connection(
                topic, "geometry_msgs/msg/PoseStamped", typestore=store, callerid=f"/node{i}"
            )
            for i, (topic, _, _) in enumerate(streams)
        ]
        rows = [pose_rows(stamps, frame, ros1=True) for _, frame, stamps in streams]
        for i in range(max(len(s[2]) for s in streams)):
            for connection, (_, _, stamps), blob in zip(connections, streams, rows, strict=True):
                if i < len(stamps):
                    writer.write(connection, int(stamps[i]), blob[i].tobytes())
    return path


def shuffled_stamps(n: int, seed: int) -> np.ndarray:
    """Log times out of order, with ties."""
    rng = np.random.default_rng(seed)
    return START_NS + rng.integers(0, n // 2, size=n).astype(np.int64) * 1_000_000


# ---------------------------------------------------------------- ROS 1


@pytest.mark.parametrize("compression", ["none", "lz4", "bz2"])
def test_ros1_index_and_messages_equal_rosbags(tmp_path: Path, compression: str) -> None:
    path = write_ros1(
        tmp_path / "r.bag",
        [
            ("/a", "map", START_NS + np.arange(3000) * 10**7),
            ("/b", "odom", shuffled_stamps(500, 1)),
        ],
        compression=compression,
        chunk_bytes=8192,
    )
    with Ros1Bag.open(path) as bag:
        assert len(bag.chunks) > 10
        assert [tuple(c[:7]) for c in bag.connections] == ros1_connections(path)
        for topic in ("/a", "/b"):
            ids = [c.id for c in bag.connections if c.topic == topic]
            assert bag.raw_messages(ids) == ros1_messages(path, topic)
        assert bag.raw_messages([c.id for c in bag.connections]) == ros1_messages(path)
    assert_bulk_matches_reference(path)


def test_ros1_out_of_order_chunks_and_connections_sharing_a_topic(tmp_path: Path) -> None:
    # Two connections on one topic, log times shuffled with ties, chunks overlapping in time:
    # rosbags reads them by time, ties by connection then file order.
    path = write_ros1(
        tmp_path / "mixed.bag",
        [
            ("/pose", "map", shuffled_stamps(2000, 2)),
            ("/pose", "odom", shuffled_stamps(1500, 3)),
            ("/other", "map", shuffled_stamps(700, 4)),
        ],
        chunk_bytes=4096,
    )
    with BagSource(path) as source:
        assert source.bag is not None
        ids = [c.id for c in source.connections if c.topic == "/pose"]
        assert len(ids) == 2
        assert source.bag.raw_messages(ids) == ros1_messages(path, "/pose")
        read_order = np.concatenate([batch[1] for batch in source.bag.batches(ids)])
        assert (np.diff(read_order) < 0).any()  # chunk order is not time order
        assert_same_columns(source.columns("/pose"), source.columns("/pose", fast=False))
    assert_bulk_matches_reference(path)


def _record_ends(data: bytes, at: int, end: int) -> list[tuple[int, int, int]]:
    """(record start, header end, record end) of the records in ``data[at:end]``."""
    found = []
    while at < end:
        header = struct.unpack_from("<I", data, at)[0]
        size = struct.unpack_from("<I", data, at + 4 + header)[0]
        found.append((at, at + 4 + header, at + 8 + header + size))
        at = at + 8 + header + size
    return found


def reorder_message_headers(path: Path) -> None:
    """Rewrite an uncompressed bag's message record headers with their fields reversed.

    rosbag (C++) writes header fields in another order than rosbags; lengths do not
    change, so the index stays valid.
    """
    data = bytearray(path.read_bytes())
    with Ros1Bag.open(path) as bag:
        chunks = [(c.data_start, c.data_end) for c in bag.chunks]
    for start, end in chunks:
        for at, header_end, _ in _record_ends(bytes(data), start, end):
            fields, cursor = [], at + 4
            while cursor < header_end:
                size = struct.unpack_from("<I", data, cursor)[0]
                fields.append(bytes(data[cursor : cursor + 4 + size]))
                cursor += 4 + size
            if any(f[4:].startswith(b"op=\x02") for f in fields):
                data[at + 4 : header_end] = b"".join(reversed(fields))
    path.write_bytes(bytes(data))


def test_ros1_message_headers_in_another_field_order(tmp_path: Path) -> None:
    path = write_ros1_bag(recording(), tmp_path / "order.bag")
    before = ros1_messages(path)
    reorder_message_headers(path)
    assert ros1_messages(path) == before  # still the same bag for rosbags
    with Ros1Bag.open(path) as bag:
        assert bag.raw_messages([c.id for c in bag.connections]) == before
    assert_bulk_matches_reference(path)


def test_ros1_fast_path_reads_without_rosbags_reader(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    from rosbags.highlevel import AnyReader

    path = write_ros1_bag(recording(), tmp_path / "r.bag")
    reference = read_bag(path, fast=False)

    def refuse(self: Any) -> None:
        raise AssertionError("the bulk path opened rosbags' reader")

    monkeypatch.setattr(AnyReader, "open", refuse)
    fast = read_bag(path)
    assert fast.names == reference.names
    for name in fast.names:
        np.testing.assert_array_equal(fast[name].position, reference[name].position)
        np.testing.assert_array_equal(fast[name].t, reference[name].t)
    assert fast["wheelset"].mass == 1568.0


def test_ros1_tf_messages_fall_back_per_message(tmp_path: Path) -> None:
    """Several transforms per message: no bulk layout; the raw bytes still come in bulk."""
    from rosbags.rosbag1 import Writer
    from rosbags.typesys import Stores, get_types_from_msg, get_typestore

    store = get_typestore(Stores.ROS1_NOETIC)
    store.register(
        get_types_from_msg("geometry_msgs/TransformStamped[] transforms", "tf2_msgs/msg/TFMessage")
    )
    t = store.types
    path = tmp_path / "tf.bag"
    writer = Writer(path)
    writer.set_compression(Writer.CompressionFormat.LZ4)
    writer.chunk_threshold = 2048
    with writer:
        connection = writer.add_connection("/tf", "tf2_msgs/msg/TFMessage", typestore=store)
        for i in range(120):
            ns = START_NS + i * 10_000_000
            transforms = [
                t["geometry_msgs/msg/TransformStamped"](
                    header=t["std_msgs/msg/Header"](
                        seq=i,
                        stamp=t["builtin_interfaces/msg/Time"](sec=ns // 10**9, nanosec=ns % 10**9),
                        frame_id=parent,
                    ),
                    child_frame_id=child,
                    transform=t["geometry_msgs/msg/Transform"](
                        translation=t["geometry_msgs/msg/Vector3"](x=float(i), y=k, z=0.0),
                        rotation=t["geometry_msgs/msg/Quaternion"](x=0.0, y=0.0, z=0.0, w=1.0),
                    ),
                )
                for k, (parent, child) in enumerate([("odom", "base"), ("map", "odom")])
            ]
            message = t["tf2_msgs/msg/TFMessage"](transforms=transforms)
            writer.write(
                connection, ns, bytes(store.serialize_ros1(message, "tf2_msgs/msg/TFMessage"))
            )
    assert_bulk_matches_reference(path)


def test_sample_ros1_bag(tmp_path: Path) -> None:
    path = SAMPLES / "wheelset_ros1.bag"
    with Ros1Bag.open(path) as bag:
        assert [tuple(c[:7]) for c in bag.connections] == ros1_connections(path)
        assert bag.raw_messages([c.id for c in bag.connections]) == ros1_messages(path)
    assert_bulk_matches_reference(path)


# ---------------------------------------------------------------- ROS 2 sqlite3


def write_sqlite(path: Path, streams: list[tuple[str, str, np.ndarray]]) -> Path:
    """A ROS 2 sqlite3 bag of PoseStamped streams (topic, frame, log times), written in turns."""
    from rosbags.rosbag2 import Writer
    from rosbags.typesys import Stores, get_typestore

    store = get_typestore(Stores.ROS2_HUMBLE)
    with Writer(path, version=9) as writer:
        connections = [
            writer.add_connection(topic, "geometry_msgs/msg/PoseStamped", typestore=store)
            for topic, _, _ in streams
        ]
        rows = [pose_rows(stamps, frame, ros1=False) for _, frame, stamps in streams]
        for i in range(max(len(s[2]) for s in streams)):
            for connection, (_, _, stamps), blob in zip(connections, streams, rows, strict=True):
                if i < len(stamps):
                    writer.write(connection, int(stamps[i]), blob[i].tobytes())
    return path


def digest(folder: Path) -> str:
    hasher = hashlib.sha256()
    for path in sorted(folder.rglob("*")):
        hasher.update(path.name.encode() + b"\0")
        if path.is_file():
            hasher.update(path.read_bytes())
    return hasher.hexdigest()


def test_sqlite_out_of_order_with_ties_equals_rosbags(tmp_path: Path) -> None:
    path = write_sqlite(
        tmp_path / "bag",
        [("/a", "map", shuffled_stamps(3000, 5)), ("/b", "odom", shuffled_stamps(1000, 6))],
    )
    before = digest(path)
    assert_bulk_matches_reference(path)
    assert_bulk_matches_reference(path / "bag.db3")
    assert digest(path) == before  # nothing written, no -wal or -shm beside the file


def test_sqlite_bulk_reads_in_batches(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    from ingest.bag_bulk import SqliteStorage

    path = write_sqlite(
        tmp_path / "bag",
        [("/a", "map", shuffled_stamps(1000, 8)), ("/b", "odom", shuffled_stamps(300, 9))],
    )
    calls: list[int] = []
    original = SqliteStorage.batches

    def counted(self: SqliteStorage, *args: Any, **keywords: Any) -> Any:
        for batch in original(self, *args, rows=7):
            calls.append(len(batch[1]))
            yield batch

    monkeypatch.setattr(SqliteStorage, "batches", counted)
    with BagSource(path) as source:
        assert_same_columns(source.columns("/a"), source.columns("/a", fast=False))
    assert sum(calls) == 1000
    assert max(calls) == 7


def test_sqlite_fast_path_does_not_iterate_through_rosbags(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    from rosbags.highlevel import AnyReader

    path = write_ros2_bag(recording(), tmp_path / "bag", storage="sqlite3")
    reference = read_bag(path, fast=False)

    def refuse(*args: Any, **keywords: Any) -> None:
        raise AssertionError("the bulk path iterated rosbags' messages")

    monkeypatch.setattr(AnyReader, "messages", refuse)
    fast = read_bag(path)
    for name in fast.names:
        np.testing.assert_array_equal(fast[name].position, reference[name].position)
        np.testing.assert_array_equal(fast[name].t, reference[name].t)
    with BagSource(path) as source:  # inspect's spans, from one SQL query per file
        assert set(source.spans()) == {"/wheelset/odom", "/wheelset/accel", "/marker/pose"}


def test_sample_ros2_bag(tmp_path: Path) -> None:
    copy = tmp_path / "wheelset_ros2_bag"
    shutil.copytree(SAMPLES / "wheelset_ros2_bag", copy)
    assert_bulk_matches_reference(copy)
    assert_bulk_matches_reference(copy / "wheelset_ros2_bag.db3")
    assert digest(copy) == digest(SAMPLES / "wheelset_ros2_bag")


@pytest.mark.parametrize("kind", ["ros1", "sqlite3", "mcap"])
def test_spans_equal_a_pass_over_rosbags_messages(tmp_path: Path, kind: str) -> None:
    rec = recording()
    if kind == "ros1":
        path = write_ros1_bag(rec, tmp_path / "r.bag")
    else:
        path = write_ros2_bag(rec, tmp_path / "bag", storage=kind)  # type: ignore[arg-type]
    from rosbags.highlevel import AnyReader

    expected: dict[str, tuple[int, int]] = {}
    with AnyReader([path]) as reader:
        for connection, stamp, _ in reader.messages():
            low, high = expected.get(connection.topic, (stamp, stamp))
            expected[connection.topic] = (min(low, stamp), max(high, stamp))
    with BagSource(path) as source:
        assert source.spans() == expected
