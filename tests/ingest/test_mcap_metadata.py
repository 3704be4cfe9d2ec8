"""The frenet metadata document: parsing, validation and where MCAP files carry it."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from frenet.errors import DataError
from frenet.trajectory import Recording, Trajectory
from ingest.mcap import read_mcap
from ingest.metadata import BodyInfo, FrenetMetadata, from_document, from_mcap, to_record
from ingest.writers import write_mcap


def test_document_round_trip() -> None:
    meta = FrenetMetadata(
        bodies={"a": BodyInfo("/a/odom", 10.0), "b": BodyInfo(None, None)},
        track={"format": "frenet-track", "version": 1},
    )
    assert from_document(json.loads(meta.to_json()), "w") == meta
    assert from_mcap([("frenet", to_record(meta))], [], "w") == meta
    assert meta.name_for("/a/odom") == "a"
    assert meta.name_for("/c") is None


@pytest.mark.parametrize(
    ("document", "message"),
    [
        ([], "w: frenet metadata is not a 'frenet-metadata' JSON object"),
        ({"format": "other"}, "w: frenet metadata is not a 'frenet-metadata' JSON object"),
        (
            {"format": "frenet-metadata", "version": 2},
            "w: frenet metadata version 2 is not supported",
        ),
        (
            {"format": "frenet-metadata", "version": 1, "bodies": []},
            "w: frenet metadata 'bodies' must be an object",
        ),
        (
            {"format": "frenet-metadata", "version": 1, "bodies": {"a": {"mass_kg": -1}}},
            "w: frenet metadata body 'a': mass_kg must be positive, got -1",
        ),
        (
            {"format": "frenet-metadata", "version": 1, "bodies": {"a": {"mass_kg": "9"}}},
            "w: frenet metadata body 'a': mass_kg must be a number",
        ),
        (
            {"format": "frenet-metadata", "version": 1, "bodies": {"a": {"topic": 3}}},
            "w: frenet metadata body 'a': topic must be a string",
        ),
        (
            {"format": "frenet-metadata", "version": 1, "track": [1]},
            "w: frenet metadata 'track' must be an object",
        ),
    ],
)
def test_bad_documents(document: object, message: str) -> None:
    with pytest.raises(DataError) as excinfo:
        from_document(document, "w")
    assert str(excinfo.value) == message


def test_record_wins_over_attachment_and_track_attachment_is_found() -> None:
    record = to_record(FrenetMetadata(bodies={"a": BodyInfo("/a", 1.0)}))
    attachment = FrenetMetadata(bodies={"a": BodyInfo("/a", 2.0), "b": BodyInfo("/b", 3.0)})
    track = {"format": "frenet-track", "version": 1, "name": "t"}
    found = from_mcap(
        [("frenet", record), ("other", {"x": "y"})],
        [
            ("frenet.json", "application/json", attachment.to_json().encode()),
            ("track.json", "application/json", json.dumps(track).encode()),
            ("notes.json", "application/json", b"not json"),
        ],
        "w",
    )
    assert found is not None
    assert found.bodies["a"].mass_kg == 1.0
    assert found.bodies["b"].mass_kg == 3.0
    assert found.track == track
    assert from_mcap([], [], "w") is None


def test_broken_metadata_in_a_file_is_one_line(mcap_files: Any, tmp_path: Path) -> None:
    t = np.arange(3.0)
    path = write_mcap(
        Recording.of(Trajectory("a", t, np.zeros((3, 3)))), tmp_path / "a.mcap", metadata_in="none"
    )
    broken = mcap_files.raw(
        "b.mcap",
        metadata={"frenet": {"format": "frenet-metadata", "version": "1", "bodies": "{oops"}},
    )
    with pytest.raises(DataError) as excinfo:
        read_mcap(broken)
    message = str(excinfo.value)
    assert message.startswith(
        f"{broken}, metadata record 'frenet': frenet metadata is not valid JSON ("
    )
    assert "\n" not in message
    assert read_mcap(path).names == ["a/pose"]
