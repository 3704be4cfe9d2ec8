"""`frenet inspect`: topics, counts, spans, readability and metadata."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from frenet.errors import DataError, UsageError
from frenet.trajectory import Recording, Trajectory
from ingest.inspect import format_inspection, inspect_path
from ingest.mcap import McapFile
from ingest.writers import write_mcap, write_ros1_bag, write_ros2_bag

START_NS = 1_700_000_000_000_000_000


def recording(n: int = 500) -> Recording:
    t = np.arange(n, dtype=np.int64) * 10_000_000 / 1e9
    position = np.column_stack([15.0 * t, np.zeros(n), np.zeros(n)])
    velocity = np.tile([15.0, 0.0, 0.0], (n, 1))
    acceleration = np.zeros((n, 3))
    wheelset = Trajectory(
        "wheelset",
        t,
        position,
        velocity=velocity,
        acceleration=acceleration,
        mass=1568.0,
        frame_id="map",
        start_ns=START_NS,
    )
    marker = Trajectory("marker", t[::5], position[::5], frame_id="map", start_ns=START_NS)
    return Recording.of(wheelset, marker)


def by_topic(path: Path) -> dict[str, object]:
    return {topic.topic: topic for topic in inspect_path(path).topics}


def test_mcap_counts_and_spans_come_from_the_summary_without_decompression(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    path = write_mcap(
        recording(),
        tmp_path / "r.mcap",
        chunk_size=4096,
        track={"format": "frenet-track", "version": 1},
    )

    def refuse(self: McapFile, chunk: object) -> None:
        raise AssertionError("inspect decompressed a chunk")

    monkeypatch.setattr(McapFile, "decompress", refuse)
    inspection = inspect_path(path)
    assert inspection.counts_from == "summary"
    topics = {t.topic: t for t in inspection.topics}
    odom = topics["/wheelset/odom"]
    assert (odom.count, odom.message_type, odom.encoding, odom.readable) == (
        500,
        "nav_msgs/Odometry",
        "cdr",
        "trajectory",
    )
    assert odom.start_ns == START_NS
    assert odom.span_s == pytest.approx(4.99, abs=1e-12)
    assert odom.rate_hz == pytest.approx(100.0, rel=1e-12)
    assert topics["/wheelset/accel"].readable == "acceleration"
    assert topics["/marker/pose"].count == 100
    assert topics["/marker/pose"].rate_hz == pytest.approx(20.0, rel=1e-12)
    assert inspection.metadata == (("frenet", ("bodies", "format", "track", "version")),)
    assert inspection.frenet is not None
    assert inspection.frenet["bodies"]["wheelset"] == {"topic": "/wheelset/odom", "mass_kg": 1568.0}

    text = format_inspection(inspection).splitlines()
    assert text[0] == f"{path}: mcap, counts from the summary"
    assert text[1] == "first message: 2023-11-14 22:13:20.000 UTC"
    assert text[2].split() == [
        "topic",
        "type",
        "encoding",
        "count",
        "span_s",
        "rate_hz",
        "readable",
    ]
    assert text[3].split() == [
        "/wheelset/odom",
        "nav_msgs/Odometry",
        "cdr",
        "500",
        "4.990",
        "100.0",
        "trajectory",
    ]
    assert text[-1] == (
        "frenet metadata: bodies marker on /marker/pose; wheelset on "
        "/wheelset/odom, 1568 kg; track: yes"
    )
    json.dumps(inspection.as_dict())  # JSON-ready


def test_mcap_without_summary_is_scanned(tmp_path: Path) -> None:
    path = write_mcap(recording(), tmp_path / "s.mcap", summary=False, chunk_size=4096)
    inspection = inspect_path(path)
    assert inspection.counts_from == "scan"
    topics = {t.topic: t for t in inspection.topics}
    assert topics["/wheelset/odom"].count == 500
    assert topics["/wheelset/odom"].span_s == pytest.approx(4.99, abs=1e-12)


def test_tf_pairs_and_unreadable_topics(mcap_files: Any) -> None:
    messages: list[tuple[str, dict[str, Any], int]] = []
    for i in range(8):
        transforms = [
            {
                "header": {"stamp": {"sec": 1, "nanosec": i}, "frame_id": parent},
                "child_frame_id": child,
                "transform": {
                    "translation": {"x": float(i), "y": 0.0, "z": 0.0},
                    "rotation": {"x": 0.0, "y": 0.0, "z": 0.0, "w": 1.0},
                },
            }
            for parent, child in (("odom", "base_link"), ("map", "odom"))
        ]
        messages.append(("/tf", {"transforms": transforms}, i))
        messages.append(("/chatter", {"_type": "std_msgs/msg/String", "data": "hi"}, i))
    path = mcap_files.ros2(
        "tf.mcap", "tf2_msgs/msg/TFMessage", messages, extra_types=["std_msgs/msg/String"]
    )
    topics = {t.topic: t for t in inspect_path(path).topics}
    assert topics["/tf"].pairs == ("map->odom", "odom->base_link")
    assert topics["/tf"].note == "one body per transform; select /tf:PARENT->CHILD"
    assert topics["/chatter"].readable == "no"
    assert topics["/chatter"].note == "message type not readable as a trajectory"
    text = format_inspection(inspect_path(path))
    assert "  /tf: transforms map->odom, odom->base_link" in text.splitlines()


@pytest.mark.parametrize("kind", ["ros1", "sqlite3", "mcap"])
def test_bags(tmp_path: Path, kind: str) -> None:
    rec = recording(100)
    if kind == "ros1":
        path = write_ros1_bag(rec, tmp_path / "r.bag")
    else:
        path = write_ros2_bag(rec, tmp_path / "bag", storage=kind)  # type: ignore[arg-type]
    inspection = inspect_path(path)
    assert inspection.format == ("ros1-bag" if kind == "ros1" else "ros2-bag")
    topics = {t.topic: t for t in inspection.topics}
    assert sorted(topics) == ["/marker/pose", "/wheelset/accel", "/wheelset/odom"]
    assert topics["/wheelset/odom"].count == 100
    assert topics["/wheelset/odom"].encoding == ("ros1" if kind == "ros1" else "cdr")
    assert topics["/wheelset/odom"].span_s == pytest.approx(0.99, abs=1e-12)
    assert inspection.frenet is not None
    assert inspection.frenet["bodies"]["wheelset"]["mass_kg"] == 1568.0


def test_other_inputs(tmp_path: Path) -> None:
    csv = tmp_path / "a.csv"
    csv.write_text("t,x,y,z\n0,0,0,0\n")
    with pytest.raises(UsageError, match="inspect reads MCAP files and ROS bags"):
        inspect_path(csv)
    with pytest.raises(DataError) as excinfo:
        inspect_path(tmp_path / "missing.mcap")
    assert str(excinfo.value) == f"{tmp_path / 'missing.mcap'}: no such file or directory"


def test_a_count_too_large_for_a_float_has_no_rate() -> None:
    from ingest.inspect import TopicSummary

    summary = TopicSummary(
        topic="/a",
        message_type="geometry_msgs/PoseStamped",
        encoding="cdr",
        count=10**400,
        start_ns=0,
        end_ns=1_000_000_000,
        readable="no",
    )
    assert summary.rate_hz is None
