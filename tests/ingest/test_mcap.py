"""MCAP reader: message types, selection, time, metadata and bad input.

Files are written into tmp_path with the real writers: mcap's own (independent of
ours, the mcap_files fixture of conftest.py) for message-type tests, ingest.writers
for round trips.
"""

from __future__ import annotations

import warnings
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import ingest
from frenet.errors import DataError, DataWarning, UsageError
from frenet.trajectory import Recording, Trajectory
from ingest.mcap import McapFile, read_mcap
from ingest.writers import write_mcap

START_NS = 1_700_000_000_000_000_000


def stamp(ns: int) -> dict[str, int]:
    return {"sec": ns // 1_000_000_000, "nanosec": ns % 1_000_000_000}


def header(ns: int, frame: str = "map") -> dict[str, Any]:
    return {"stamp": stamp(ns), "frame_id": frame}


def vec(x: float, y: float, z: float) -> dict[str, float]:
    return {"x": x, "y": y, "z": z}


def quat(q: Sequence[float]) -> dict[str, float]:
    return {"x": q[0], "y": q[1], "z": q[2], "w": q[3]}


def pose(p: Sequence[float], q: Sequence[float] = (0.0, 0.0, 0.0, 1.0)) -> dict[str, Any]:
    return {"position": vec(*p), "orientation": quat(q)}


def transform(ns: int, parent: str, child: str, p: Sequence[float]) -> dict[str, Any]:
    return {
        "header": header(ns, parent),
        "child_frame_id": child,
        "transform": {"translation": vec(*p), "rotation": quat((0.0, 0.0, 0.0, 1.0))},
    }


def helix(n: int = 50, step_ns: int = 10_000_000) -> tuple[np.ndarray, np.ndarray]:
    ns = START_NS + np.arange(n, dtype=np.int64) * step_ns
    t = (ns - ns[0]) / 1e9
    return ns, np.column_stack([np.cos(t), np.sin(t), 0.1 * t])


def pose_messages(
    topic: str, ns: np.ndarray, xyz: np.ndarray, make: Callable[[int, np.ndarray], dict[str, Any]]
) -> list[tuple[str, dict[str, Any], int]]:
    return [(topic, make(int(s), p), int(s)) for s, p in zip(ns, xyz, strict=True)]


def one_line(excinfo: pytest.ExceptionInfo[BaseException]) -> str:
    message = str(excinfo.value)
    assert "\n" not in message
    return message


# ---------------------------------------------------------------- message types


@pytest.mark.parametrize(
    ("type_name", "make", "has_orientation"),
    [
        (
            "geometry_msgs/msg/PoseStamped",
            lambda s, p: {"header": header(s), "pose": pose(p)},
            True,
        ),
        (
            "geometry_msgs/msg/PoseWithCovarianceStamped",
            lambda s, p: {
                "header": header(s),
                "pose": {"pose": pose(p), "covariance": [0.0] * 36},
            },
            True,
        ),
        (
            "geometry_msgs/msg/PointStamped",
            lambda s, p: {"header": header(s), "point": vec(*p)},
            False,
        ),
        (
            "geometry_msgs/msg/TransformStamped",
            lambda s, p: transform(s, "map", "base_link", p),
            True,
        ),
    ],
)
@pytest.mark.parametrize("fast", [True, False])
def test_pose_like_types_give_exact_positions_and_times(
    mcap_files: Any, type_name: str, make: Any, has_orientation: bool, fast: bool
) -> None:
    ns, xyz = helix()
    path = mcap_files.ros2("a.mcap", type_name, pose_messages("/body", ns, xyz, make))
    recording = read_mcap(path, fast=fast)
    body = recording["body"]
    np.testing.assert_array_equal(body.position, xyz)
    np.testing.assert_array_equal(body.t, (ns - ns[0]) / 1e9)
    assert body.start_ns == START_NS
    assert body.frame_id == "map"
    assert (body.orientation is not None) == has_orientation
    assert body.metadata["topic"] == "/body"
    assert body.metadata["encoding"] == "cdr"
    assert body.metadata["time_source"] == "header"
    assert recording.metadata["format"] == "mcap"
    assert recording.metadata["topics"] == ["/body"]


def test_odometry_twist_is_rotated_from_child_frame_into_world(mcap_files: Any) -> None:
    # Body yawed +90°: body x is world y, so a forward twist of 2 m/s is world (0, 2, 0).
    yaw = np.pi / 2
    q = (0.0, 0.0, np.sin(yaw / 2), np.cos(yaw / 2))
    ns, xyz = helix(5)
    messages = [
        (
            "/odom",
            {
                "header": header(int(s), "odom"),
                "child_frame_id": "base_link",
                "pose": {"pose": pose(p, q), "covariance": [0.0] * 36},
                "twist": {
                    "twist": {"linear": vec(2.0, 0.0, 0.0), "angular": vec(0.0, 0.0, 0.5)},
                    "covariance": [0.0] * 36,
                },
            },
            int(s),
        )
        for s, p in zip(ns, xyz, strict=True)
    ]
    path = mcap_files.ros2("o.mcap", "nav_msgs/msg/Odometry", messages)
    for fast in (True, False):
        body = read_mcap(path, fast=fast)["odom"]
        assert body.velocity is not None
        np.testing.assert_allclose(body.velocity, np.tile([0.0, 2.0, 0.0], (5, 1)), atol=1e-12)
        assert body.metadata["child_frame_id"] == "base_link"
        np.testing.assert_array_equal(body.position, xyz)


def test_tf_keeps_every_transform_of_multi_transform_messages(mcap_files: Any) -> None:
    ns, xyz = helix(20)
    messages = [
        (
            "/tf",
            {
                "transforms": [
                    transform(int(s), "odom", "base_link", p),
                    transform(int(s), "map", "odom", p + 10.0),
                ]
            },
            int(s),
        )
        for s, p in zip(ns, xyz, strict=True)
    ]
    path = mcap_files.ros2("tf.mcap", "tf2_msgs/msg/TFMessage", messages)
    every = read_mcap(path)
    assert sorted(every.names) == ["base_link", "odom"]
    np.testing.assert_array_equal(every["base_link"].position, xyz)
    np.testing.assert_array_equal(every["odom"].position, xyz + 10.0)
    picked = read_mcap(path, topics=["/tf:map->odom"])
    assert picked.names == ["odom"]
    assert picked["odom"].metadata["topic"] == "/tf:map->odom"
    assert picked["odom"].frame_id == "map"
    np.testing.assert_array_equal(picked["odom"].position, xyz + 10.0)


def test_tf_unknown_pair_lists_pairs_present(mcap_files: Any) -> None:
    ns, xyz = helix(3)
    messages = [
        ("/tf", {"transforms": [transform(int(s), "odom", "base_link", p)]}, int(s))
        for s, p in zip(ns, xyz, strict=True)
    ]
    path = mcap_files.ros2("tf.mcap", "tf2_msgs/msg/TFMessage", messages)
    with pytest.raises(DataError) as excinfo:
        read_mcap(path, topics=["/tf:world->base_link"])
    assert one_line(excinfo) == (
        f"{path}, topic /tf: no transform world->base_link on /tf; pairs present: odom->base_link"
    )


def test_single_transform_tf_fast_path_matches_reference(mcap_files: Any) -> None:
    ns, xyz = helix(30)
    messages = [
        (
            "/tf",
            {"transforms": [transform(int(s), "odom", "base_link" if i % 2 else "arm", p)]},
            int(s),
        )
        for i, (s, p) in enumerate(zip(ns, xyz, strict=True))
    ]
    path = mcap_files.ros2("tf.mcap", "tf2_msgs/msg/TFMessage", messages)
    fast = read_mcap(path)
    slow = read_mcap(path, fast=False)
    assert sorted(fast.names) == ["arm", "base_link"]
    for name in fast.names:
        np.testing.assert_array_equal(fast[name].position, slow[name].position)
        np.testing.assert_array_equal(fast[name].t, slow[name].t)
    np.testing.assert_array_equal(fast["arm"].position, xyz[::2])


def test_accel_topic_pairs_with_pose_topic_in_same_namespace(mcap_files: Any) -> None:
    ns, xyz = helix(10)
    accel = np.column_stack([np.arange(10.0), np.zeros(10), np.ones(10)])
    messages = pose_messages(
        "/wheelset/pose", ns, xyz, lambda s, p: {"header": header(s), "pose": pose(p)}
    )
    messages += [
        (
            "/wheelset/accel",
            {
                "_type": "geometry_msgs/msg/AccelStamped",
                "header": header(int(s)),
                "accel": {"linear": vec(*a), "angular": vec(0.0, 0.0, 0.0)},
            },
            int(s),
        )
        for s, a in zip(ns, accel, strict=True)
    ]
    messages += pose_messages(
        "/other/pose", ns, xyz + 1, lambda s, p: {"header": header(s), "pose": pose(p)}
    )
    path = mcap_files.ros2(
        "a.mcap",
        "geometry_msgs/msg/PoseStamped",
        messages,
        extra_types=["geometry_msgs/msg/AccelStamped"],
    )
    recording = read_mcap(path)
    assert sorted(recording.names) == ["other/pose", "wheelset/pose"]
    wheelset = recording["wheelset/pose"]
    assert wheelset.acceleration is not None
    np.testing.assert_array_equal(wheelset.acceleration, accel)
    assert recording["other/pose"].acceleration is None


# ---------------------------------------------------------------- round trips and fast path


def wheelset_recording(n: int = 400, *, mass: float | None = 1568.0) -> Recording:
    ns = np.arange(n, dtype=np.int64) * 5_000_000
    t = ns / 1e9
    omega = 2 * np.pi * 15.0 / 16.45
    position = np.column_stack([15.0 * t, 0.005 * np.sin(omega * t), np.zeros(n)])
    velocity = np.column_stack([np.full(n, 15.0), 0.005 * omega * np.cos(omega * t), np.zeros(n)])
    acceleration = np.column_stack(
        [np.zeros(n), -0.005 * omega**2 * np.sin(omega * t), np.zeros(n)]
    )
    yaw = np.arctan2(velocity[:, 1], velocity[:, 0])
    orientation = np.column_stack([np.zeros(n), np.zeros(n), np.sin(yaw / 2), np.cos(yaw / 2)])
    wheelset = Trajectory(
        "wheelset",
        t,
        position,
        velocity=velocity,
        acceleration=acceleration,
        orientation=orientation,
        mass=mass,
        frame_id="map",
        start_ns=START_NS,
    )
    marker = Trajectory("marker", t[::2], position[::2] + 2.0, frame_id="map", start_ns=START_NS)
    return Recording.of(wheelset, marker)


@pytest.mark.parametrize("compression", ["zstd", "lz4", "none"])
def test_round_trip_is_bit_identical(tmp_path: Path, compression: str) -> None:
    recording = wheelset_recording()
    path = write_mcap(recording, tmp_path / "r.mcap", compression=compression, chunk_size=4096)
    back = read_mcap(path)
    assert back.names == ["wheelset", "marker"]
    for name in back.names:
        np.testing.assert_array_equal(back[name].position, recording[name].position)
        np.testing.assert_array_equal(back[name].t, recording[name].t)
        assert back[name].start_ns == START_NS
    wheelset = back["wheelset"]
    assert wheelset.mass == 1568.0
    assert back["marker"].mass is None
    assert back["marker"].orientation is None
    assert wheelset.acceleration is not None
    assert wheelset.velocity is not None
    np.testing.assert_array_equal(wheelset.acceleration, recording["wheelset"].acceleration)
    np.testing.assert_allclose(wheelset.velocity, recording["wheelset"].velocity, atol=1e-13)
    np.testing.assert_allclose(wheelset.orientation, recording["wheelset"].orientation, atol=1e-15)


def test_fast_and_reference_paths_give_identical_trajectories(tmp_path: Path) -> None:
    path = write_mcap(wheelset_recording(), tmp_path / "r.mcap", chunk_size=2048)
    fast = read_mcap(path, fast=True)
    slow = read_mcap(path, fast=False)
    for name in fast.names:
        for field in ("t", "position", "velocity", "acceleration", "orientation"):
            a, b = getattr(fast[name], field), getattr(slow[name], field)
            assert (a is None) == (b is None)
            if a is not None:
                np.testing.assert_array_equal(a, b)
        assert fast[name].start_ns == slow[name].start_ns


def test_names_come_from_topics_without_metadata(tmp_path: Path) -> None:
    path = write_mcap(wheelset_recording(), tmp_path / "r.mcap", metadata_in="none")
    assert read_mcap(path).names == ["wheelset/odom", "marker/pose"]


def test_body_option_names_bodies_and_selects_topics(tmp_path: Path) -> None:
    path = write_mcap(wheelset_recording(), tmp_path / "r.mcap")
    recording = read_mcap(path, bodies={"front": "/wheelset/odom"})
    assert recording.names == ["front"]
    assert recording["front"].acceleration is not None  # accel still pairs by namespace
    # The metadata records the mass for the topic /wheelset/odom: the renamed body keeps it.
    assert recording["front"].mass == 1568.0


def test_metadata_track_and_masses_from_attachment(tmp_path: Path) -> None:
    track = {"format": "frenet-track", "version": 1, "sections": [{"kind": "tangent"}]}
    path = write_mcap(
        wheelset_recording(), tmp_path / "r.mcap", track=track, metadata_in="attachment"
    )
    recording = read_mcap(path)
    assert recording.metadata["track"] == track
    assert recording["wheelset"].mass == 1568.0


def test_time_log_uses_log_time(mcap_files: Any) -> None:
    ns, xyz = helix(10)
    messages = [
        ("/p", {"header": header(int(s)), "pose": pose(p)}, int(s) + 3_000_000 * i)
        for i, (s, p) in enumerate(zip(ns, xyz, strict=True))
    ]
    path = mcap_files.ros2("t.mcap", "geometry_msgs/msg/PoseStamped", messages)
    body = read_mcap(path, time="log")["p"]
    np.testing.assert_array_equal(body.t, np.arange(10) * 13_000_000 / 1e9)
    assert body.metadata["time_source"] == "log"
    with pytest.raises(UsageError):
        read_mcap(path, time="receive")  # type: ignore[arg-type]


def test_unsorted_and_duplicate_stamps_are_repaired_and_reported(mcap_files: Any) -> None:
    ns, xyz = helix(10)
    order = [0, 1, 2, 5, 3, 4, 6, 7, 7, 8, 9]
    messages = [
        ("/p", {"header": header(int(ns[i])), "pose": pose(xyz[i])}, START_NS + k)
        for k, i in enumerate(order)
    ]
    path = mcap_files.ros2("t.mcap", "geometry_msgs/msg/PoseStamped", messages)
    with pytest.warns(DataWarning) as record:
        body = read_mcap(path)["p"]
    texts = [str(w.message) for w in record]
    assert any("1 rows were out of time order" in text for text in texts)
    assert any("1 rows repeated an earlier time stamp" in text for text in texts)
    np.testing.assert_array_equal(body.position, xyz)
    assert body.metadata["time_report"]["duplicates_dropped"] == 1


def test_conflicting_duplicate_stamp_fails(mcap_files: Any) -> None:
    ns, xyz = helix(3)
    messages = pose_messages("/p", ns, xyz, lambda s, p: {"header": header(s), "pose": pose(p)})
    messages.append(("/p", {"header": header(int(ns[1])), "pose": pose(xyz[1] + 1.0)}, START_NS))
    path = mcap_files.ros2("t.mcap", "geometry_msgs/msg/PoseStamped", messages)
    with pytest.raises(DataError) as excinfo:
        read_mcap(path)
    message = one_line(excinfo)
    assert message.startswith(f"{path}, topic /p: message 1 and message 3 share t = ")
    assert message.endswith(" but their position values differ")


def test_changing_frame_id_warns_once_with_counts(mcap_files: Any) -> None:
    ns, xyz = helix(5)
    messages = pose_messages(
        "/p",
        ns,
        xyz,
        lambda s, p: {"header": header(s, "map" if s < ns[3] else "odom"), "pose": pose(p)},
    )
    path = mcap_files.ros2("f.mcap", "geometry_msgs/msg/PoseStamped", messages)
    with pytest.warns(DataWarning) as record:
        body = read_mcap(path)["p"]
    texts = [str(w.message) for w in record if "frame_id" in str(w.message)]
    assert texts == [
        f"{path}, topic /p: frame_id changes within the topic: 'map' in 3 messages, "
        f"'odom' in 2 messages; positions are used as recorded"
    ]
    assert body.frame_id == "map"


# ---------------------------------------------------------------- bad input


def plain_file(tmp_path: Path, **options: Any) -> Path:
    return write_mcap(wheelset_recording(2000), tmp_path / "w.mcap", **options)


def test_truncated_in_chunk_reads_intact_chunks_and_says_so(tmp_path: Path) -> None:
    path = plain_file(tmp_path, chunk_size=8192)
    data = path.read_bytes()
    with McapFile.open(path) as source:
        offsets = sorted(chunk.offset for chunk in source.chunks)
    cut = offsets[3] + 100  # inside the fourth chunk
    broken = tmp_path / "cut.mcap"
    broken.write_bytes(data[:cut])
    with pytest.warns(DataWarning) as record:
        recording = read_mcap(broken)
    texts = [str(w.message) for w in record]
    assert any(
        text.startswith(f"{broken}: file is truncated at byte {offsets[3]} inside a chunk; read ")
        and text.endswith(" messages from 3 intact chunks and dropped the rest")
        for text in texts
    )
    full = read_mcap(path)
    # The metadata record sits at the end of the data section, so names come from topics.
    kept = len(recording["wheelset/odom"])
    assert 0 < kept < len(full["wheelset"])
    np.testing.assert_array_equal(
        recording["wheelset/odom"].position, full["wheelset"].position[:kept]
    )
    assert recording.metadata["truncated"] is True


def test_truncated_before_any_chunk_fails(tmp_path: Path) -> None:
    path = plain_file(tmp_path)
    with McapFile.open(path) as source:
        first = min(chunk.offset for chunk in source.chunks)
    broken = tmp_path / "cut.mcap"
    broken.write_bytes(path.read_bytes()[: first + 50])
    with pytest.raises(DataError) as excinfo:
        read_mcap(broken)
    assert one_line(excinfo) == (
        f"{broken}: file is truncated at byte {first} before any complete chunk; "
        f"nothing can be read safely"
    )


@pytest.mark.parametrize("compression", ["zstd", "none"])
def test_corrupt_chunk_fails(tmp_path: Path, compression: str) -> None:
    path = plain_file(tmp_path, chunk_size=8192, compression=compression)
    with McapFile.open(path) as source:
        chunk = sorted(source.chunks, key=lambda c: c.offset)[1]
        target = chunk.data_start + chunk.data_length // 2
    data = bytearray(path.read_bytes())
    data[target] ^= 0xFF
    broken = tmp_path / "bad.mcap"
    broken.write_bytes(bytes(data))
    with pytest.raises(DataError) as excinfo:
        read_mcap(broken)
    message = one_line(excinfo)
    assert message.startswith(f"{broken}: chunk at byte {chunk.offset} is corrupt (")


def test_file_without_summary_is_scanned(tmp_path: Path) -> None:
    recording = wheelset_recording()
    path = write_mcap(recording, tmp_path / "s.mcap", summary=False, chunk_size=4096)
    with McapFile.open(path) as source:
        assert not source.has_summary
    back = read_mcap(path)
    assert back.metadata["summary"] is False
    np.testing.assert_array_equal(back["wheelset"].position, recording["wheelset"].position)
    assert back["wheelset"].mass == 1568.0  # the metadata record is found by the scan


def test_not_an_mcap_file(tmp_path: Path) -> None:
    path = tmp_path / "x.mcap"
    path.write_bytes(b"hello world, not mcap")
    with pytest.raises(DataError) as excinfo:
        read_mcap(path)
    assert one_line(excinfo) == f"{path}: not an MCAP file (bad magic bytes)"


def x_messages(encoding: str, schema: Any) -> list[tuple[str, str, Any, bytes, int]]:
    """Three messages on topic /x with bytes no decoder is asked to read."""
    return [("/x", encoding, schema, b"\0\1\0\0", i) for i in range(3)]


def test_missing_schema_fails(mcap_files: Any) -> None:
    path = mcap_files.raw("m.mcap", x_messages("cdr", None))
    with pytest.raises(DataError) as excinfo:
        read_mcap(path, topics=["/x"])
    assert one_line(excinfo) == (
        f"{path}, topic /x: channel has no schema; cdr messages cannot be decoded without one"
    )


def test_dangling_schema_id_fails(mcap_files: Any) -> None:
    path = mcap_files.raw("m.mcap", x_messages("cdr", 7))
    with pytest.raises(DataError) as excinfo:
        read_mcap(path, topics=["/x"])
    assert one_line(excinfo) == (
        f"{path}, topic /x: channel refers to schema id 7, which the file lacks"
    )


def test_unknown_schema_type_fails(mcap_files: Any) -> None:
    schema = ("my_msgs/msg/Thing", "ros2msg", b"int32 a\n")
    path = mcap_files.raw("m.mcap", x_messages("cdr", schema))
    with pytest.raises(DataError) as excinfo:
        read_mcap(path, topics=["/x"])
    assert one_line(excinfo) == (
        f"{path}, topic /x: message type my_msgs/Thing cannot be read as a trajectory; "
        f"usable topics: none"
    )
    with pytest.raises(DataError) as excinfo:
        read_mcap(path)
    assert one_line(excinfo) == (
        f"{path}: no topic can be read as a trajectory; topics: /x (my_msgs/Thing)"
    )


def test_unknown_encoding_fails(mcap_files: Any) -> None:
    schema = ("geometry_msgs/msg/PoseStamped", "flatbuffer", b"")
    path = mcap_files.raw("m.mcap", x_messages("flatbuffer", schema))
    with pytest.raises(DataError) as excinfo:
        read_mcap(path, topics=["/x"])
    assert one_line(excinfo) == (
        f"{path}, topic /x: unsupported message encoding 'flatbuffer' "
        f"(supported: cdr, ros1, protobuf, json)"
    )


def test_missing_topic_lists_usable_topics(tmp_path: Path) -> None:
    path = plain_file(tmp_path)
    with pytest.raises(DataError) as excinfo:
        read_mcap(path, topics=["/nope"])
    assert one_line(excinfo) == (
        f"{path}: no topic '/nope'; usable topics: /wheelset/odom (nav_msgs/Odometry), "
        f"/marker/pose (geometry_msgs/PoseStamped)"
    )


def test_empty_topic_fails(mcap_files: Any) -> None:
    path = mcap_files.ros2(
        "e.mcap",
        "geometry_msgs/msg/PoseStamped",
        [("/full", {"header": header(1), "pose": pose((0, 0, 0))}, 1)],
        empty_topics=["/empty"],
    )
    with pytest.raises(DataError) as excinfo:
        read_mcap(path, topics=["/empty"])
    assert one_line(excinfo) == f"{path}, topic /empty: no messages"
    assert read_mcap(path).names == ["full"]


def test_partly_zero_header_stamps_fail(mcap_files: Any) -> None:
    ns, xyz = helix(4)
    messages = [
        ("/p", {"header": header(0 if i == 2 else int(s)), "pose": pose(p)}, int(s))
        for i, (s, p) in enumerate(zip(ns, xyz, strict=True))
    ]
    path = mcap_files.ros2("z.mcap", "geometry_msgs/msg/PoseStamped", messages)
    with pytest.raises(DataError) as excinfo:
        read_mcap(path)
    assert one_line(excinfo) == (
        f"{path}, topic /p: 1 of 4 header stamps are zero (first in message 2); "
        f"use time='log' (--time log)"
    )
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert len(read_mcap(path, time="log")["p"]) == 4


def test_bad_selector_is_a_usage_error(tmp_path: Path) -> None:
    path = plain_file(tmp_path)
    with pytest.raises(UsageError):
        read_mcap(path, topics=["/tf:odom"])


def test_load_front_door_reads_mcap(tmp_path: Path) -> None:
    path = write_mcap(wheelset_recording(), tmp_path / "r.mcap")
    recording = ingest.load(path, topics=["/wheelset/odom"])
    assert recording.names == ["wheelset"]


def test_unknown_option_and_single_topic_string(tmp_path: Path) -> None:
    path = write_mcap(wheelset_recording(), tmp_path / "r.mcap")
    with pytest.raises(UsageError) as excinfo:
        read_mcap(path, time_unit="ms")
    assert str(excinfo.value) == (
        "read_mcap: unknown option 'time_unit'; options are topics, bodies, time, fast, "
        "enu_origin, accel_pairs"
    )
    assert read_mcap(path, topics="/marker/pose").names == ["marker"]
    with pytest.raises(UsageError, match="bodies must map body names to topic selectors"):
        read_mcap(path, bodies={"a": 3})  # type: ignore[dict-item]


# ---------------------------------------------------------------- damage inside a file

SAMPLE = Path(__file__).resolve().parents[2] / "sample_data" / "wheelset_ros2.mcap"
FOOTER = 29  # opcode, length, summary start, summary offset start, summary CRC


def records(data: bytes | bytearray, start: int, end: int) -> list[tuple[int, int, int, int]]:
    """(opcode, offset, content start, content end) of the records from start to end."""
    found = []
    offset = start
    while offset < end:
        opcode = data[offset]
        length = int.from_bytes(data[offset + 1 : offset + 9], "little")
        found.append((opcode, offset, offset + 9, offset + 9 + length))
        offset += 9 + length
    return found


def summary_start(data: bytes | bytearray) -> int:
    return int.from_bytes(data[len(data) - 8 - FOOTER + 9 :][:8], "little")


def without_crcs(data: bytes | bytearray) -> bytearray:
    """The file with its data-end and summary CRCs zeroed (as writers that skip them)."""
    out = bytearray(data)
    start = summary_start(out)
    out[start - 4 : start] = bytes(4)
    footer = len(out) - 8 - FOOTER
    out[footer + 25 : footer + 29] = bytes(4)
    return out


def test_writer_crcs_are_real_and_checked(tmp_path: Path) -> None:
    import zlib

    path = plain_file(tmp_path, chunk_size=8192)
    data = path.read_bytes()
    start = summary_start(data)
    footer = len(data) - 8 - FOOTER
    assert data[start - 13] == 15  # the DataEnd record
    assert int.from_bytes(data[start - 4 : start], "little") == zlib.crc32(data[: start - 13])
    assert int.from_bytes(data[footer + 25 : footer + 29], "little") == zlib.crc32(
        data[start : footer + 25]
    )
    # A byte changed outside any chunk (here in a message index) fails the data-end CRC.
    index = next(r for r in records(data, 8, start) if r[0] == 7)
    broken = bytearray(data)
    broken[index[3] - 1] ^= 0x01
    bad = tmp_path / "bad.mcap"
    bad.write_bytes(bytes(broken))
    with pytest.raises(DataError) as excinfo:
        read_mcap(bad)
    assert one_line(excinfo) == (
        f"{bad}: data section (bytes 0 to {start - 13}) is corrupt "
        f"(CRC mismatch in the data-end record at byte {start - 13})"
    )


@pytest.mark.parametrize("where", ["insert", "delete"])
def test_byte_inserted_or_deleted_inside_is_corrupt_not_truncated(
    tmp_path: Path, where: str
) -> None:
    data = plain_file(tmp_path, chunk_size=8192).read_bytes()
    middle = len(data) // 2
    changed = (
        data[:middle] + b"\x00" + data[middle:]
        if where == "insert"
        else data[:middle] + data[middle + 1 :]
    )
    for name, content in (("crc.mcap", changed), ("nocrc.mcap", without_crcs(changed))):
        broken = tmp_path / name
        broken.write_bytes(bytes(content))
        with warnings.catch_warnings():
            warnings.simplefilter("error")  # no truncation warning with partial data
            with pytest.raises(DataError) as excinfo:
                read_mcap(broken)
        message = one_line(excinfo)
        assert message.startswith(f"{broken}: ")
        assert " corrupt" in message
        assert " byte " in message


def test_byte_deleted_from_the_sample_is_corrupt(tmp_path: Path) -> None:
    data = SAMPLE.read_bytes()
    for cut in (len(data) // 3, len(data) // 2):
        broken = tmp_path / f"cut{cut}.mcap"
        broken.write_bytes(data[:cut] + data[cut + 1 :])
        with pytest.raises(DataError) as excinfo:
            read_mcap(broken)
        message = one_line(excinfo)
        assert message.startswith(f"{broken}: ")
        assert " corrupt" in message


def test_scanned_record_overrunning_a_file_that_ends_properly_is_corrupt(tmp_path: Path) -> None:
    data = bytearray(
        write_mcap(wheelset_recording(), tmp_path / "s.mcap", summary=False).read_bytes()
    )
    chunk = next(r for r in records(data, 8, len(data) - 8 - FOOTER) if r[0] == 6)
    data[chunk[1] + 1 : chunk[1] + 9] = (len(data)).to_bytes(8, "little")
    broken = tmp_path / "bad.mcap"
    broken.write_bytes(bytes(data))
    with pytest.raises(DataError) as excinfo:
        read_mcap(broken)
    assert one_line(excinfo) == (
        f"{broken}: record at byte {chunk[1]} is corrupt (its length runs past the end "
        f"of the file, which ends with a footer: not a truncation)"
    )


def test_message_index_offset_beyond_int64_is_an_error(tmp_path: Path) -> None:
    data = without_crcs(plain_file(tmp_path, chunk_size=8192).read_bytes())
    index = next(r for r in records(data, 8, summary_start(data)) if r[0] == 7)
    first_offset = index[2] + 6 + 8  # channel u16, entries length u32, log time u64
    data[first_offset : first_offset + 8] = (2**63 - 1).to_bytes(8, "little")
    broken = tmp_path / "bad.mcap"
    broken.write_bytes(bytes(data))
    with pytest.raises(DataError) as excinfo:
        read_mcap(broken)
    assert one_line(excinfo).endswith(" is corrupt (message offset out of range)")


def test_chunk_index_offset_outside_the_file_is_an_error(tmp_path: Path) -> None:
    data = plain_file(tmp_path, chunk_size=8192).read_bytes()
    start = summary_start(data)
    chunk_index = next(r for r in records(data, start, len(data) - 8 - FOOTER) if r[0] == 8)
    changed = bytearray(data)
    at = chunk_index[2] + 16  # message start and end times, then the chunk's offset
    changed[at : at + 8] = (2**63).to_bytes(8, "little")
    broken = tmp_path / "bad.mcap"
    broken.write_bytes(bytes(changed))
    with pytest.raises(DataError) as excinfo:
        McapFile.open(broken)
    assert one_line(excinfo) == (
        f"{broken}: summary section at byte {start} is corrupt (CRC mismatch)"
    )
    broken.write_bytes(bytes(without_crcs(changed)))
    with pytest.raises(DataError) as excinfo:
        McapFile.open(broken)
    assert one_line(excinfo) == (
        f"{broken}: a record offset ({2**63}) lies outside the file ({len(data)} bytes)"
    )


def test_huge_length_in_the_summary_allocates_nothing(tmp_path: Path) -> None:
    import resource

    data = plain_file(tmp_path, chunk_size=8192).read_bytes()
    start = summary_start(data)
    changed = bytearray(without_crcs(data))
    # The first summary record's length says 2**62 bytes.
    changed[start + 1 : start + 9] = (2**62).to_bytes(8, "little")
    broken = tmp_path / "bad.mcap"
    broken.write_bytes(bytes(changed))
    before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    back = read_mcap(broken)  # the summary is unusable; the intact data section is scanned
    assert resource.getrusage(resource.RUSAGE_SELF).ru_maxrss - before < 200_000  # KiB
    assert back.metadata["summary"] is False
    np.testing.assert_array_equal(
        back["wheelset"].position, read_mcap(plain_file(tmp_path))["wheelset"].position
    )


def test_summary_message_count_beyond_the_chunks_is_an_error(tmp_path: Path) -> None:
    data = without_crcs(plain_file(tmp_path, chunk_size=8192).read_bytes())
    statistics = next(
        r for r in records(data, summary_start(data), len(data) - 8 - FOOTER) if r[0] == 11
    )
    # message count u64, schema u16, channel u32, attachment u32, metadata u32, chunk u32,
    # start u64, end u64, map byte length u32, then (channel u16, count u64) pairs.
    first_count = statistics[2] + 8 + 2 + 4 * 4 + 16 + 4 + 2
    data[first_count : first_count + 8] = (2**62).to_bytes(8, "little")
    broken = tmp_path / "bad.mcap"
    broken.write_bytes(bytes(data))
    with pytest.raises(DataError) as excinfo:
        read_mcap(broken)
    assert f"has {2**62} messages; the chunks hold at most " in one_line(excinfo)


def test_unreadable_metadata_record_is_a_warning_naming_what_is_lost(tmp_path: Path) -> None:
    data = plain_file(tmp_path, chunk_size=8192).read_bytes()
    start = summary_start(data)
    record = next(r for r in records(data, 8, start) if r[0] == 12)
    name_at = record[2] + 4  # after the name's length
    assert data[name_at : name_at + 6] == b"frenet"
    changed = bytearray(data)
    changed[name_at : name_at + 4] = bytes(4)
    broken = tmp_path / "bad.mcap"
    broken.write_bytes(bytes(changed))
    with pytest.raises(DataError) as excinfo:  # the data-end CRC finds it
        read_mcap(broken)
    assert "data section (bytes 0 to" in one_line(excinfo)
    broken.write_bytes(bytes(without_crcs(changed)))
    with pytest.warns(DataWarning) as caught:
        back = read_mcap(broken)
    assert [str(w.message) for w in caught if "metadata record" in str(w.message)] == [
        f"{broken}: metadata record 'frenet' at byte {record[1]} cannot be read (its name "
        f"reads '\\x00\\x00\\x00\\x00et'); its contents (the frenet metadata: body names, "
        f"masses and track) are ignored"
    ]
    assert back["wheelset/odom"].mass is None


def test_attachment_failing_its_crc_is_a_warning(tmp_path: Path) -> None:
    path = write_mcap(
        wheelset_recording(), tmp_path / "a.mcap", metadata_in="attachment", chunk_size=8192
    )
    data = path.read_bytes()
    start = summary_start(data)
    record = next(r for r in records(data, 8, start) if r[0] == 9)
    changed = without_crcs(data)
    changed[record[3] - 10] ^= 0x01  # inside the attachment's data
    broken = tmp_path / "bad.mcap"
    broken.write_bytes(bytes(changed))
    with pytest.warns(DataWarning) as caught:
        back = read_mcap(broken)
    assert any(
        str(w.message).startswith(
            f"{broken}: attachment 'frenet.json' at byte {record[1]} cannot be read ("
        )
        for w in caught
    )
    assert back["wheelset/odom"].mass is None


def test_file_refused_while_opening_is_released(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    data = bytearray(plain_file(tmp_path).read_bytes())
    data[summary_start(data) + 20] ^= 0x01
    broken = tmp_path / "bad.mcap"
    broken.write_bytes(bytes(data))
    closed: list[bool] = []
    close = McapFile.close
    monkeypatch.setattr(McapFile, "close", lambda self: closed.append(True) or close(self))
    with pytest.raises(DataError):
        McapFile.open(broken)
    assert closed == [True]
