"""Damaged bags: one error line naming the file (and topic or byte offset), no traceback.

Each bag is written with the real writers (rosbags', through ingest.writers), then
damaged: truncated, bytes flipped or zeroed in a chunk, a header length zeroed,
broken compression, sqlite pages overwritten, ``metadata.yaml`` fields of the wrong
type. ``frenet analyze`` and ``frenet inspect`` must both exit 1 with one
``frenet: error:`` line, and leave the input as it was.
"""

from __future__ import annotations

import hashlib
import re
import sqlite3
import struct
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest

from frenet.cli import main
from frenet.trajectory import Recording, Trajectory
from ingest.bag_bulk import Ros1Bag
from ingest.writers import write_ros1_bag, write_ros2_bag

START_NS = 1_700_000_000_000_000_000
COMMANDS = [["analyze", "{input}", "-q"], ["inspect", "{input}"], ["inspect", "{input}", "--json"]]


def recording(n: int = 300) -> Recording:
    t = np.arange(n) * 0.01
    omega = 2 * np.pi * 0.9
    position = np.column_stack([15.0 * t, 0.005 * np.sin(omega * t), np.zeros(n)])
    wheelset = Trajectory("wheelset", t, position, mass=1568.0, frame_id="odom", start_ns=START_NS)
    return Recording.of(wheelset)


def digest(path: Path) -> str:
    hasher = hashlib.sha256()
    for item in sorted(path.rglob("*")) if path.is_dir() else [path]:
        hasher.update(item.name.encode() + b"\0")
        if item.is_file():
            hasher.update(item.read_bytes())
    return hasher.hexdigest()


def run(argv: list[str], capsys: pytest.CaptureFixture[str]) -> tuple[int, list[str]]:
    code = main(argv)
    return code, capsys.readouterr().err.splitlines()


def assert_fails_cleanly(
    path: Path, capsys: pytest.CaptureFixture[str], *expected: str, named: Path | None = None
) -> list[str]:
    """Run every command on ``path``: exit 1, one short error line naming the file."""
    lines = []
    before = digest(path)
    for command in COMMANDS:
        code, err = run([part.replace("{input}", str(path)) for part in command], capsys)
        errors = [line for line in err if line.startswith("frenet: error:")]
        assert code == 1, (command, err)
        assert len(errors) == 1, err
        assert not [line for line in err if not line.startswith("frenet:")], err
        line = errors[0]
        assert str(named or path) in line
        assert len(line.replace(str(path.parent), "CASE")) <= 300, line
        assert line.isprintable()
        for text in expected:
            assert re.search(text, line), (text, line)
        lines.append(line)
        assert digest(path) == before
    return lines


# ---------------------------------------------------------------- ROS 1


def ros1_bag(tmp_path: Path, compression: str = "none") -> Path:
    """A ROS 1 bag of several chunks, written by rosbags (recompressed from ingest.writers)."""
    from rosbags.rosbag1 import Reader, Writer

    plain = write_ros1_bag(recording(), tmp_path / "plain.bag")
    path = tmp_path / f"run-{compression}.bag"
    writer = Writer(path)
    if compression != "none":
        writer.set_compression(getattr(Writer.CompressionFormat, compression.upper()))
    writer.chunk_threshold = 4096
    with Reader(plain) as reader, writer:
        connections = {
            c.id: writer.add_connection(c.topic, c.msgtype, msgdef=c.msgdef.data, md5sum=c.digest)
            for c in reader.connections
        }
        for connection, stamp, raw in reader.messages():
            writer.write(connections[connection.id], stamp, raw)
    plain.unlink()
    return path


def chunk_of(path: Path, number: int = 1) -> tuple[int, int, int]:
    """(record offset, data start, data end) of a chunk of the bag."""
    with Ros1Bag.open(path) as bag:
        assert len(bag.chunks) > number
        chunk = bag.chunks[number]
        return chunk.at, chunk.data_start, chunk.data_end


def patch(path: Path, at: int, data: bytes) -> None:
    content = bytearray(path.read_bytes())
    content[at : at + len(data)] = data
    path.write_bytes(bytes(content))


def first_message_record(path: Path) -> int:
    """File offset of the first message data record of chunk 1 (an uncompressed bag)."""
    _, start, end = chunk_of(path)
    data = path.read_bytes()
    at = start
    while at < end:
        header = struct.unpack_from("<I", data, at)[0]
        if b"op=\x02" in data[at + 4 : at + 4 + header]:
            return at
        at += 8 + header + struct.unpack_from("<I", data, at + 4 + header)[0]
    raise AssertionError("no message record")


def truncate(path: Path, keep: float) -> None:
    path.write_bytes(path.read_bytes()[: int(path.stat().st_size * keep)])


def damage_truncated(path: Path) -> tuple[str, ...]:
    truncate(path, 0.6)
    return (r"cannot open bag \(index position \d+ is beyond the end of the file at byte 13\)",)


def damage_truncated_index(path: Path) -> tuple[str, ...]:
    path.write_bytes(path.read_bytes()[:-20])
    return (r"cannot open bag \(.* at byte \d+\)",)


def damage_zeroed_header_length(path: Path) -> tuple[str, ...]:
    patch(path, 13, bytes(4))
    return (r"cannot open bag \(header field 'op' is missing at byte 13\)",)


def damage_message_connection(path: Path) -> tuple[str, ...]:
    at = first_message_record(path)
    data = path.read_bytes()
    conn = data.index(b"conn=", at) + 5
    patch(path, conn, struct.pack("<I", 256))
    chunk = chunk_of(path)[0]
    return (
        rf"chunk at byte {chunk} is corrupt \(message record disagrees with the index "
        rf"at byte \d+ of the chunk\)",
    )


def damage_message_time(path: Path) -> tuple[str, ...]:
    at = first_message_record(path)
    data = path.read_bytes()
    time = data.index(b"time=", at) + 5
    patch(path, time, bytes(x ^ 0xFF for x in data[time : time + 2]))
    return (rf"chunk at byte {chunk_of(path)[0]} is corrupt",)


def damage_message_length(path: Path) -> tuple[str, ...]:
    at = first_message_record(path)
    header = struct.unpack_from("<I", path.read_bytes(), at)[0]
    patch(path, at + 4 + header, struct.pack("<I", 10**9))
    return (rf"chunk at byte {chunk_of(path)[0]} is corrupt \(.* runs past the ",)


def damage_unknown_compression(path: Path) -> tuple[str, ...]:
    chunk = chunk_of(path, 0)[0]
    patch(path, path.read_bytes().index(b"compression=none"), b"compression=zzzz")
    return (rf"chunk at byte {chunk} uses unsupported compression 'zzzz'",)


def damage_declared_size(path: Path) -> tuple[str, ...]:
    data = path.read_bytes()
    chunk = chunk_of(path)[0]
    size = data.index(b"size=", chunk) + 5
    patch(path, size, struct.pack("<I", struct.unpack_from("<I", data, size)[0] + 7))
    return (rf"chunk at byte {chunk} is corrupt \(.*size",)


def damage_index_count(path: Path) -> tuple[str, ...]:
    _, _, end = chunk_of(path)
    data = path.read_bytes()
    count = data.index(b"count=", end) + 6
    patch(path, count, struct.pack("<I", struct.unpack_from("<I", data, count)[0] + 1))
    return (r"cannot open bag \(index data of the wrong length for \d+ entries at byte \d+\)",)


def damage_compressed_stream(path: Path) -> tuple[str, ...]:
    chunk, start, _ = chunk_of(path)
    patch(path, start, bytes(16))
    return (rf"chunk at byte {chunk} is corrupt \((lz4|bz2): ",)


def damage_compressed_tail(path: Path) -> tuple[str, ...]:
    chunk, _, end = chunk_of(path)
    data = path.read_bytes()
    patch(path, end - 40, bytes(b ^ 0x5A for b in data[end - 40 : end]))
    return (rf"chunk at byte {chunk} is corrupt \(",)


ROS1_DAMAGES: list[tuple[str, Callable[[Path], tuple[str, ...]]]] = [
    ("none", damage_truncated),
    ("none", damage_truncated_index),
    ("none", damage_zeroed_header_length),
    ("none", damage_message_connection),
    ("none", damage_message_time),
    ("none", damage_message_length),
    ("none", damage_unknown_compression),
    ("none", damage_declared_size),
    ("none", damage_index_count),
    ("lz4", damage_compressed_stream),
    ("lz4", damage_compressed_tail),
    ("lz4", damage_declared_size),
    ("bz2", damage_compressed_stream),
    ("bz2", damage_compressed_tail),
]


@pytest.mark.parametrize(
    ("compression", "damage"), ROS1_DAMAGES, ids=[f"{c}-{d.__name__[7:]}" for c, d in ROS1_DAMAGES]
)
def test_damaged_ros1_bag(
    tmp_path: Path,
    capsys: pytest.CaptureFixture[str],
    compression: str,
    damage: Callable[[Path], tuple[str, ...]],
) -> None:
    path = ros1_bag(tmp_path, compression)
    code, err = run(["analyze", str(path), "-q"], capsys)
    assert code == 0, err  # intact, the bag reads
    expected = damage(path)
    assert_fails_cleanly(path, capsys, *expected)


def test_damaged_ros1_bag_reference_path_fails_cleanly(tmp_path: Path) -> None:
    """rosbags' own errors on the per-message path are DataErrors too."""
    from frenet.errors import DataError
    from ingest.rosbag import read_bag

    path = ros1_bag(tmp_path, "lz4")
    damage_compressed_stream(path)
    with pytest.raises(DataError) as excinfo:
        read_bag(path, fast=False)
    message = str(excinfo.value)
    assert message.startswith(f"{path}")
    assert "\n" not in message


# ---------------------------------------------------------------- ROS 2


def ros2_bag(tmp_path: Path, storage: str = "sqlite3") -> Path:
    return write_ros2_bag(recording(), tmp_path / "bag", storage=storage)  # type: ignore[arg-type]


def overwrite_pages(db3: Path) -> None:
    data = bytearray(db3.read_bytes())
    rng = np.random.default_rng(7)
    start = len(data) // 2
    data[start : start + 8192] = rng.integers(0, 256, 8192, dtype=np.uint8).tobytes()
    db3.write_bytes(bytes(data))


def test_sqlite_pages_overwritten(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    bag = ros2_bag(tmp_path)
    overwrite_pages(bag / "bag.db3")
    assert_fails_cleanly(bag, capsys, named=bag)
    assert_fails_cleanly(bag / "bag.db3", capsys)


def test_sqlite_truncated(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    bag = ros2_bag(tmp_path)
    truncate(bag / "bag.db3", 0.5)
    assert_fails_cleanly(bag, capsys)


@pytest.mark.parametrize(
    ("update", "expected"),
    [
        ("data = 5", r"message \d+ is truncated"),
        ("data = 'text'", r"message \d+ cannot be decoded"),
        ("timestamp = 'abc'", r"messages 0 to 299 are corrupt \(a timestamp is not an integer\)"),
        ("timestamp = 1.5", r"messages 0 to 299 are corrupt \(a timestamp is not an integer\)"),
        ("timestamp = NULL", r"messages 0 to 299 are corrupt \(a message or timestamp is NULL\)"),
    ],
)
def test_sqlite_rows_of_the_wrong_type(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], update: str, expected: str
) -> None:
    bag = ros2_bag(tmp_path)
    with sqlite3.connect(bag / "bag.db3") as db:
        db.execute("PRAGMA ignore_check_constraints = ON")
        db.execute("CREATE TABLE m AS SELECT * FROM messages")  # without NOT NULL
        db.execute("DROP TABLE messages")
        db.execute("ALTER TABLE m RENAME TO messages")
        db.execute(f"UPDATE messages SET {update} WHERE id = 3")
    lines = assert_fails_cleanly(bag, capsys)
    assert re.search(expected, lines[0]), lines[0]  # analyze
    for line in lines[1:]:  # inspect: its pass over the rows checks their types
        assert re.search(r"bag\.db3, topic /wheelset/\w+: 1 messages (hold no|have a)", line), line


@pytest.mark.parametrize(
    ("field", "value", "expected"),
    [
        ("message_count", "abc", r"metadata\.yaml, topic /wheelset/\w+: message_count 'abc' "),
        ("message_count", "-4", r"message_count -4 is not a number of messages"),
        ("type", "0", r"metadata\.yaml, topic /wheelset/\w+: message type 0 is not a name"),
        ("name", "[1, 2]", r"metadata\.yaml: topic name \[1, 2\] is not a name"),
    ],
)
def test_metadata_yaml_fields_of_the_wrong_type(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], field: str, value: str, expected: str
) -> None:
    bag = ros2_bag(tmp_path)
    metadata = bag / "metadata.yaml"
    head, topics = metadata.read_text().split("\n  topics_with_message_count:", 1)
    pattern = rf"(\n\s+(?:- )?{field}: )([^\n]+)"  # the field of the first topic
    assert re.search(pattern, topics)
    topics = re.sub(pattern, rf"\g<1>{value}", topics, count=1)
    metadata.write_text(head + "\n  topics_with_message_count:" + topics)
    assert_fails_cleanly(bag, capsys, expected)


def test_mcap_storage_damaged(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    bag = ros2_bag(tmp_path, "mcap")
    storage = next(bag.glob("*.mcap"))
    data = bytearray(storage.read_bytes())
    # Zero the middle of the file: chunk records and their lengths.
    data[len(data) // 3 : len(data) // 3 + 512] = bytes(512)
    storage.write_bytes(bytes(data))
    before = digest(bag)
    for command in COMMANDS:
        code, err = run([part.replace("{input}", str(bag)) for part in command], capsys)
        assert not [line for line in err if not line.startswith("frenet:")], err
        if code:
            errors = [line for line in err if line.startswith("frenet: error:")]
            assert code == 1
            assert len(errors) == 1
            assert str(bag) in errors[0]
    assert digest(bag) == before
