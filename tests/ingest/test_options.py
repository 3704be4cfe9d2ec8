"""ReadOptions: the options read_mcap and read_bag share."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest

import ingest
from frenet.errors import UsageError
from frenet.trajectory import Recording, Trajectory
from ingest.mcap import read_mcap
from ingest.options import ReadOptions
from ingest.rosbag import read_bag
from ingest.writers import write_mcap, write_ros1_bag

START_NS = 1_700_000_000_000_000_000


def two_bodies(n: int = 50) -> Recording:
    ns = np.arange(n, dtype=np.int64) * 10_000_000
    t = ns / 1e9
    position = np.column_stack([15.0 * t, np.zeros(n), np.zeros(n)])
    front = Trajectory("front", t, position, frame_id="map", start_ns=START_NS + 3)
    rear = Trajectory("rear", t, position - 2.0, frame_id="map", start_ns=START_NS + 3)
    return Recording.of(front, rear)


def test_keywords_override_options() -> None:
    base = ReadOptions(topics=("/a", "/b"), time="log", fast=False)
    merged = ReadOptions.of("read_x", base, topics="/c", accel_pairs={"/acc": "/c"})
    assert merged == ReadOptions(topics="/c", time="log", fast=False, accel_pairs={"/acc": "/c"})
    assert merged.selectors == ["/c"]
    assert base.selectors == ["/a", "/b"]
    assert ReadOptions.of("read_x") == ReadOptions()
    assert ReadOptions().selectors is None


@pytest.mark.parametrize(
    ("keywords", "message"),
    [
        (
            {"time_unit": "ms", "topics": "/a"},
            "read_x: unknown option 'time_unit'; options are topics, bodies, time, fast, "
            "enu_origin, accel_pairs",
        ),
        ({"topics": ["/a", ""]}, "read_x: topics must be non-empty strings, got ['/a', '']"),
        (
            {"bodies": {"front": 3}},
            "read_x: bodies must map body names to topic selectors (NAME=TOPIC)",
        ),
    ],
)
def test_bad_keywords(keywords: dict[str, object], message: str) -> None:
    with pytest.raises(UsageError) as excinfo:
        ReadOptions.of("read_x", **keywords)
    assert str(excinfo.value) == message


def test_options_are_frozen() -> None:
    options = ReadOptions()
    with pytest.raises(AttributeError):
        options.time = "log"  # type: ignore[misc]


@pytest.mark.parametrize(
    ("write", "read"),
    [
        (lambda rec, tmp: write_mcap(rec, tmp / "r.mcap"), read_mcap),
        (lambda rec, tmp: write_ros1_bag(rec, tmp / "r.bag"), read_bag),
    ],
    ids=["mcap", "bag"],
)
def test_readers_take_options_or_keywords(
    tmp_path: Path,
    write: Callable[[Recording, Path], Path],
    read: Callable[..., Recording],
) -> None:
    path = write(two_bodies(), tmp_path)
    options = ReadOptions(bodies={"axle": "/rear/pose"}, time="log", fast=False)
    by_options = read(path, options=options)
    by_keywords = read(path, bodies={"axle": "/rear/pose"}, time="log", fast=False)
    assert by_options.names == by_keywords.names == ["axle"]
    np.testing.assert_array_equal(by_options["axle"].position, by_keywords["axle"].position)
    assert by_options["axle"].metadata["time_source"] == "log"
    # A keyword overrides the field of options; the front door passes both on.
    assert read(path, options=options, bodies={"nose": "/front/pose"}).names == ["nose"]
    assert ingest.load(path, options=options, time="header").names == ["axle"]
    assert ingest.load(path, options=options, time="header")["axle"].start_ns == START_NS + 3
