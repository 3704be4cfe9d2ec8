"""The frenet metadata document: parsing, validation and where MCAP files carry it."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from frenet.errors import DataError
from frenet.fileio import MAX_DOCUMENT_DEPTH
from frenet.trajectory import Recording, Trajectory
from ingest.mcap import read_mcap
from ingest.metadata import (
    MAX_MASS_KG,
    MIN_MASS_KG,
    BodyInfo,
    FrenetMetadata,
    from_document,
    from_json_text,
    from_mcap,
    to_record,
)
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


@pytest.mark.parametrize(
    ("mass", "shown"),
    [
        (10**400, "1000000000000000"),
        (1.0e308, "1e+308"),
        (1e-9, "1e-09"),
        (float("nan"), "nan"),
        (float("inf"), "inf"),
    ],
    ids=["10^400", "1e308", "1e-9", "nan", "inf"],
)
def test_mass_outside_the_physical_range_is_refused(mass: float, shown: str) -> None:
    document = {"format": "frenet-metadata", "version": 1, "bodies": {"a": {"mass_kg": mass}}}
    with pytest.raises(DataError) as excinfo:
        from_document(document, "w")
    message = str(excinfo.value)
    assert message.startswith(
        "w: frenet metadata body 'a': mass_kg must be from 0.001 to 1e+07 kg, got "
    )
    assert shown in message
    assert len(message) < 200
    # The same from JSON text (an integer of 401 digits stays an int; NaN is JSON's NaN).
    with pytest.raises(DataError):
        from_json_text(json.dumps(document), "w")


def test_masses_at_the_bounds_are_kept() -> None:
    for mass in (MIN_MASS_KG, MAX_MASS_KG, 10**7):
        document = {"format": "frenet-metadata", "version": 1, "bodies": {"a": {"mass_kg": mass}}}
        assert from_document(document, "w").bodies["a"].mass_kg == float(mass)


def test_deep_nesting_is_refused_without_recursion() -> None:
    deep = '{"a": ' * 100_000 + "1" + "}" * 100_000
    text = '{"format": "frenet-metadata", "version": 1, "bodies": {}, "extra": ' + deep + "}"
    with pytest.raises(DataError) as excinfo:
        from_json_text(text, "w")
    assert str(excinfo.value) == "w: frenet metadata is nested too deeply"
    just_over = "[" * MAX_DOCUMENT_DEPTH + "]" * MAX_DOCUMENT_DEPTH
    text = '{"format": "frenet-metadata", "version": 1, "x": ' + just_over + "}"
    with pytest.raises(DataError) as excinfo:
        from_json_text(text, "w")
    assert str(excinfo.value) == (
        f"w: frenet metadata is nested more than {MAX_DOCUMENT_DEPTH} levels deep"
    )
    fits = "[" * (MAX_DOCUMENT_DEPTH - 1) + "]" * (MAX_DOCUMENT_DEPTH - 1)
    text = '{"format": "frenet-metadata", "version": 1, "x": ' + fits + "}"
    assert from_json_text(text, "w").bodies == {}
    # A deep track in an MCAP record, and a deep .json attachment (skipped: not ours).
    record = {"format": "frenet-metadata", "version": "1", "bodies": "{}", "track": deep}
    with pytest.raises(DataError) as excinfo:
        from_mcap([("frenet", record)], [], "f.mcap")
    assert str(excinfo.value) == (
        "f.mcap, metadata record 'frenet': frenet metadata is nested too deeply"
    )
    assert from_mcap([], [("t.json", "application/json", deep.encode())], "f.mcap") is None


@pytest.mark.parametrize(
    "version", ["²", "1" * 5000, "-1", ""], ids=["sup2", "long", "neg", "empty"]
)
def test_record_version_that_is_not_a_number_is_refused(version: str) -> None:
    record = {"format": "frenet-metadata", "version": version, "bodies": "{}"}
    with pytest.raises(DataError) as excinfo:
        from_mcap([("frenet", record)], [], "f.mcap")
    assert str(excinfo.value) == (
        "f.mcap, metadata record 'frenet': frenet metadata version None is not supported"
    )
