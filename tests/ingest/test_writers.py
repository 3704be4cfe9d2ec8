"""Writers: atomic output, options, message choice and the metadata they carry."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from frenet.errors import UsageError
from frenet.trajectory import Recording, Trajectory
from ingest.mcap import read_mcap
from ingest.rosbag import read_bag
from ingest.writers import (
    write_mcap,
    write_mcap_foxglove,
    write_ros1_bag,
    write_ros2_bag,
)


def recording(start_ns: int = 1_000_000_000, velocity: bool = True) -> Recording:
    t = np.arange(20) * 0.01
    position = np.column_stack([t, t**2, np.zeros(20)])
    v = np.column_stack([np.ones(20), 2 * t, np.zeros(20)]) if velocity else None
    return Recording.of(Trajectory("cart", t, position, velocity=v, mass=12.5, start_ns=start_ns))


def test_message_choice_pose_drops_velocity(tmp_path: Path) -> None:
    path = write_mcap(recording(), tmp_path / "p.mcap", message="pose")
    body = read_mcap(path)["cart"]
    assert body.velocity is None
    assert body.metadata["message_type"] == "geometry_msgs/PoseStamped"
    assert body.metadata["topic"] == "/cart/pose"


def test_odometry_without_orientation_keeps_world_velocity(tmp_path: Path) -> None:
    rec = recording()
    body = read_mcap(write_mcap(rec, tmp_path / "o.mcap"))["cart"]
    assert body.orientation is not None  # identity, written so the twist can be rotated
    np.testing.assert_array_equal(body.orientation, np.tile([0.0, 0.0, 0.0, 1.0], (20, 1)))
    np.testing.assert_array_equal(body.velocity, rec["cart"].velocity)


def test_custom_topics_and_frame(tmp_path: Path) -> None:
    path = write_mcap(
        recording(), tmp_path / "c.mcap", topics={"cart": "/vehicle/odometry"}, frame_id="site"
    )
    back = read_mcap(path)
    assert back.names == ["cart"]
    assert back["cart"].metadata["topic"] == "/vehicle/odometry"
    assert back["cart"].frame_id == "site"
    assert back["cart"].mass == 12.5


def test_metadata_record_holds_the_documented_json(tmp_path: Path) -> None:
    from mcap.reader import make_reader

    track = {"format": "frenet-track", "version": 1, "sections": []}
    path = write_mcap(recording(), tmp_path / "m.mcap", track=track, metadata_in="both")
    with path.open("rb") as handle:
        reader = make_reader(handle)
        records = {m.name: m.metadata for m in reader.iter_metadata()}
        attachments = {a.name: (a.media_type, a.data) for a in reader.iter_attachments()}
    assert records["frenet"]["format"] == "frenet-metadata"
    assert records["frenet"]["version"] == "1"
    assert json.loads(records["frenet"]["bodies"]) == {
        "cart": {"topic": "/cart/odom", "mass_kg": 12.5}
    }
    assert json.loads(records["frenet"]["track"]) == track
    media_type, data = attachments["frenet.json"]
    assert media_type == "application/json"
    assert json.loads(data) == {
        "format": "frenet-metadata",
        "version": 1,
        "bodies": {"cart": {"topic": "/cart/odom", "mass_kg": 12.5}},
        "track": track,
    }


def test_track_object_with_to_dict(tmp_path: Path) -> None:
    class FakeTrack:
        def to_dict(self) -> dict[str, Any]:
            return {"format": "frenet-track", "version": 1, "name": "loop"}

    rec = recording().replace(track=FakeTrack())
    back = read_mcap(write_mcap(rec, tmp_path / "t.mcap"))
    assert back.metadata["track"] == {"format": "frenet-track", "version": 1, "name": "loop"}


def test_failed_write_leaves_nothing(tmp_path: Path) -> None:
    target = tmp_path / "x.mcap"
    with pytest.raises(UsageError, match="unknown compression 'gzip'"):
        write_mcap(recording(), target, compression="gzip")
    assert list(tmp_path.iterdir()) == []
    with pytest.raises(UsageError, match="unknown message choice 'twist'"):
        write_ros2_bag(recording(), tmp_path / "bag", message="twist")  # type: ignore[arg-type]
    assert list(tmp_path.iterdir()) == []


def test_existing_output_is_replaced_atomically(tmp_path: Path) -> None:
    target = write_mcap(recording(), tmp_path / "x.mcap")
    write_mcap(recording(start_ns=5_000_000_000), target)
    assert read_mcap(target)["cart"].start_ns == 5_000_000_000
    bag = write_ros2_bag(recording(), tmp_path / "bag")
    write_ros2_bag(recording(start_ns=7_000_000_000), bag)
    assert read_bag(bag)["cart"].start_ns == 7_000_000_000
    assert sorted(p.name for p in tmp_path.iterdir()) == ["bag", "x.mcap"]


def test_missing_output_directory_is_a_usage_error(tmp_path: Path) -> None:
    with pytest.raises(UsageError, match="does not exist"):
        write_mcap(recording(), tmp_path / "no" / "x.mcap")
    with pytest.raises(UsageError, match="does not exist"):
        write_ros2_bag(recording(), tmp_path / "no" / "bag")


def test_ros1_bag_rejects_stamps_before_1970(tmp_path: Path) -> None:
    with pytest.raises(UsageError, match="before 1970"):
        write_ros1_bag(recording(start_ns=-5), tmp_path / "x.bag")


def test_two_streams_on_one_topic_are_refused(tmp_path: Path) -> None:
    t = np.arange(3.0)
    rec = Recording.of(Trajectory("a", t, np.zeros((3, 3))), Trajectory("b", t, np.ones((3, 3))))
    with pytest.raises(UsageError, match="two streams would be written on topic /same"):
        write_mcap(rec, tmp_path / "x.mcap", topics={"a": "/same", "b": "/same"})


def test_foxglove_writer_rejects_unknown_encoding(tmp_path: Path) -> None:
    with pytest.raises(UsageError, match="unknown Foxglove encoding 'cbor'"):
        write_mcap_foxglove(recording(), tmp_path / "f.mcap", encoding="cbor")  # type: ignore[arg-type]


def test_writers_do_not_touch_the_recording(tmp_path: Path) -> None:
    rec = recording()
    before = rec["cart"].position.copy()
    write_mcap(rec, tmp_path / "a.mcap")
    write_ros1_bag(rec, tmp_path / "a.bag")
    write_ros2_bag(rec, tmp_path / "a", storage="mcap")
    np.testing.assert_array_equal(rec["cart"].position, before)


@pytest.mark.parametrize("kind", ["ros2", "streamed", "foxglove"])
def test_mcap_writers_write_the_data_end_and_summary_crcs(tmp_path: Path, kind: str) -> None:
    import zlib

    path = tmp_path / "r.mcap"
    if kind == "foxglove":
        write_mcap_foxglove(recording(), path)
    else:
        write_mcap(recording(), path, summary=kind == "ros2")
    data = path.read_bytes()
    footer = len(data) - 8 - 29
    summary_start = int.from_bytes(data[footer + 9 : footer + 17], "little")
    data_end = (summary_start or footer) - 13
    assert data[data_end] == 15  # the DataEnd record ends the data section
    crc = int.from_bytes(data[data_end + 9 : data_end + 13], "little")
    assert crc == zlib.crc32(data[:data_end])
    if summary_start:
        summary_crc = int.from_bytes(data[footer + 25 : footer + 29], "little")
        assert summary_crc == zlib.crc32(data[summary_start : footer + 25])
