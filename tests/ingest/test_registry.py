"""The reader registry: suffixes, content probes, schemes and lazy imports."""

from __future__ import annotations

import subprocess
import sys
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import ingest
from frenet.errors import DataError, UsageError
from frenet.trajectory import Recording, Trajectory
from ingest.registry import ReaderFunction


@pytest.fixture(autouse=True)
def registry() -> Iterator[None]:
    """Leave the registry as the test found it."""
    saved = dict(ingest.READERS)
    yield
    ingest.READERS.clear()
    ingest.READERS.update(saved)


def reader_named(name: str, calls: list[str] | None = None) -> ReaderFunction:
    """A reader giving one body called ``name``, noting each path it reads in ``calls``."""

    def read(path: Path | str, **options: Any) -> Recording:
        if calls is not None:
            calls.append(str(path))
        body = Trajectory(name, np.arange(3.0), np.zeros((3, 3)))
        return Recording.of(body).replace(metadata={"source": str(path), **options})

    return read


def starts_with(text: str) -> Any:
    """A content probe: does the file start with ``text``?"""
    return lambda path: path.read_text().startswith(text)


def test_built_in_readers_by_suffix(tmp_path: Path) -> None:
    for name in ("a.csv", "b.TXT"):
        (tmp_path / name).write_text("t,x,y,z\n0,0,0,0\n1,1,1,1\n")
        assert ingest.entry_for(tmp_path / name).name == "csv"
    for name, reader in (("r.mcap", "mcap"), ("r.bag", "rosbag"), ("r.db3", "rosbag")):
        (tmp_path / name).write_bytes(b"")
        assert ingest.entry_for(str(tmp_path / name)).name == reader
    assert ingest.entry_for(tmp_path).name == "rosbag"
    assert ingest.load(tmp_path / "a.csv").names == ["a"]


def test_registered_reader_is_loaded_only_when_used(tmp_path: Path) -> None:
    loads: list[str] = []
    calls: list[str] = []

    def load_pos() -> ReaderFunction:
        loads.append("pos")
        return reader_named("pos", calls)

    entry = ingest.register_reader("pos", load_pos, suffixes=[".POS"])
    assert entry.suffixes == (".pos",)
    assert ingest.READERS["pos"] is entry
    assert loads == []
    path = tmp_path / "run.pos"
    path.write_text("anything")
    recording = ingest.load(path, colour="red")
    assert recording.names == ["pos"]
    assert recording.metadata["colour"] == "red"
    assert loads == ["pos"]
    assert calls == [str(path)]
    assert ingest.load(str(path)).names == ["pos"]


def test_content_probe_chooses_between_readers_of_one_suffix(tmp_path: Path) -> None:
    ingest.register_reader(
        "poses-a", lambda: reader_named("poses-a"), suffixes=[".txt"], probe=starts_with("AAA ")
    )
    ingest.register_reader(
        "poses-b", lambda: reader_named("poses-b"), suffixes=[".txt"], probe=starts_with("#bbb")
    )
    first = tmp_path / "poses.txt"
    first.write_text("AAA 1 0 0 0 0 1 0 0 0 0 1 0\n")
    second = tmp_path / "traj.txt"
    second.write_text("#bbb\nB\n")
    plain = tmp_path / "log.txt"
    plain.write_text("t,x,y,z\n0,0,0,0\n1,1,1,1\n")
    assert ingest.load(first).names == ["poses-a"]
    assert ingest.load(second).names == ["poses-b"]
    # The CSV reader claims .txt without a probe: the fallback.
    assert ingest.entry_for(plain).name == "csv"
    assert ingest.load(plain).names == ["log"]


def test_text_formats_are_told_apart_by_content(tmp_path: Path) -> None:
    tum = tmp_path / "groundtruth.txt"
    tum.write_text("# timestamp tx ty tz qx qy qz qw\n1.0 0 0 0 0 0 0 1\n")
    kitti = tmp_path / "00.txt"
    kitti.write_text("1 0 0 0 0 1 0 0 0 0 1 0\n")
    nmea = tmp_path / "drive.txt"
    nmea.write_text("$GPRMC,123519,A,4807.038,N,01131.000,E,022.4,084.4,230394,003.1,W*6A\n")
    euroc = tmp_path / "data.csv"
    euroc.write_text(
        "#timestamp [ns],p_RS_R_x [m],p_RS_R_y [m],p_RS_R_z [m],q_RS_w [],q_RS_x [],"
        "q_RS_y [],q_RS_z []\n1403636579758555392,0,0,0,1,0,0,0\n"
    )
    plain = tmp_path / "log.csv"
    plain.write_text("t,x,y,z\n0,0,0,0\n1,1,1,1\n")
    named = {path.name: ingest.entry_for(path).name for path in (tum, kitti, nmea, euroc, plain)}
    assert named == {
        "groundtruth.txt": "tum-text",
        "00.txt": "kitti",
        "drive.txt": "nmea-text",
        "data.csv": "euroc",
        "log.csv": "csv",
    }
    for suffix, name in ((".tum", "tum"), (".gpx", "gpx"), (".nmea", "nmea")):
        path = tmp_path / f"x{suffix}"
        path.write_text("")
        assert ingest.entry_for(path).name == name


def test_content_fitting_no_probe_is_a_data_error(tmp_path: Path) -> None:
    ingest.register_reader(
        "a", lambda: reader_named("a"), suffixes=[".pos"], probe=starts_with("A")
    )
    ingest.register_reader(
        "b", lambda: reader_named("b"), suffixes=[".pos"], probe=starts_with("B")
    )
    path = tmp_path / "x.pos"
    path.write_text("C")
    with pytest.raises(DataError) as excinfo:
        ingest.load(path)
    assert (
        str(excinfo.value)
        == f"{path}: the content fits none of the readers for '.pos' inputs (a, b)"
    )
    path.write_text("B")
    assert ingest.load(path).names == ["b"]


def test_sim_sources_go_through_the_registry() -> None:
    entry = ingest.entry_for("sim:cone?duration_s=0.2")
    assert entry.name == "sim"
    assert entry.schemes == ("sim:",)
    recording = ingest.load("sim:cone?duration_s=0.2&sample_rate_hz=100")
    assert recording.metadata["source"] == "sim:cone?duration_s=0.2&sample_rate_hz=100"
    assert recording.track is not None
    calls: list[str] = []
    order = list(ingest.READERS)
    ingest.register_reader(
        "sim", lambda: reader_named("fake", calls), schemes=["sim:"], replace=True
    )
    assert list(ingest.READERS) == order  # replaced in place
    assert ingest.load("sim:wheelset?speed=3", speed=4).metadata == {
        "source": "sim:wheelset?speed=3",
        "speed": 4,
    }
    assert calls == ["sim:wheelset?speed=3"]  # the text itself, not a Path


def test_a_new_scheme(tmp_path: Path) -> None:
    ingest.register_reader("replay", lambda: reader_named("replay"), schemes=["replay:"])
    assert ingest.load("replay:run-7").names == ["replay"]
    assert ingest.reader_for("replay:run-7")("replay:x").names == ["replay"]
    # A Path is never a scheme source.
    with pytest.raises(DataError, match="no such file or directory"):
        ingest.load(Path("replay:run-7"))


def test_unknown_suffix_lists_the_known_ones(tmp_path: Path) -> None:
    path = tmp_path / "track.xyz"
    path.write_text("")
    message = (
        f"{path}: no reader for '.xyz' inputs "
        "(known: .bag, .csv, .db3, .gpx, .log, .mcap, .nmea, .tum, .txt, dir, sim:)"
    )
    with pytest.raises(UsageError) as excinfo:
        ingest.load(path)
    assert str(excinfo.value) == message
    with pytest.raises(UsageError) as excinfo:
        ingest.reader_for(path)
    assert str(excinfo.value) == message
    ingest.register_reader("xyz", lambda: reader_named("xyz"), suffixes=[".xyz"])
    bare = tmp_path / "README"
    bare.write_text("")
    with pytest.raises(UsageError) as excinfo:
        ingest.load(bare)
    assert str(excinfo.value) == (
        f"{bare}: no reader for '' inputs "
        "(known: .bag, .csv, .db3, .gpx, .log, .mcap, .nmea, .tum, .txt, .xyz, dir, sim:)"
    )


def test_missing_path_is_a_data_error(tmp_path: Path) -> None:
    path = tmp_path / "gone.mcap"
    with pytest.raises(DataError) as excinfo:
        ingest.load(path)
    assert str(excinfo.value) == f"{path}: no such file or directory"


@pytest.mark.parametrize(
    ("arguments", "message"),
    [
        ({"name": "csv", "suffixes": [".tab"]}, "a reader named 'csv' is registered already"),
        ({"name": "", "suffixes": [".tab"]}, "a reader needs a name"),
        ({"name": "tab"}, "reader 'tab': claims no suffix and no scheme"),
        (
            {"name": "tab", "suffixes": ["tab"]},
            "reader 'tab': suffix 'tab' is not a lower-case suffix such as '.csv' or 'dir'",
        ),
        (
            {"name": "tab", "schemes": ["tab"]},
            "reader 'tab': scheme 'tab' does not end with ':' (e.g. 'sim:')",
        ),
        (
            {"name": "tab", "schemes": ["sim:"]},
            "reader 'tab': scheme 'sim:' belongs to reader 'sim'",
        ),
    ],
)
def test_bad_registrations(arguments: dict[str, Any], message: str) -> None:
    before = dict(ingest.READERS)
    with pytest.raises(UsageError) as excinfo:
        ingest.register_reader(load=lambda: reader_named("x"), **arguments)
    assert str(excinfo.value) == message
    assert before == ingest.READERS


def test_import_ingest_stays_light() -> None:
    code = (
        "import sys, ingest; "
        "heavy = ('mcap', 'mcap_ros2', 'rosbags', 'pandas', 'ingest.mcap', 'ingest.rosbag', "
        "'ingest.csv', 'frenet.sim'); "
        "print([m for m in heavy if m in sys.modules])"
    )
    result = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True
    )
    assert result.stdout.strip() == "[]"
