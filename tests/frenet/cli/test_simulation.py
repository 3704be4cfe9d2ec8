"""The ``frenet simulate`` front end: options, outputs by suffix, live stream, progress."""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np
import pytest

import frenet
import ingest
from frenet.cli._simulation import run_simulate
from frenet.errors import DataError, UsageError
from frenet.sim import simulate, write_params
from frenet.sim.params import read_params_file
from frenet.sim.run import parameter_table
from frenet.sim.session import live_sample, summary_lines

SHORT = ("duration_s=0.5",)


def test_mcap_output_analyses_without_options(tmp_path: Path) -> None:
    """MCAP: Odometry and AccelStamped per body, masses and track in the metadata, so
    frenet.analyze needs nothing else (the track-relative tables appear)."""
    out = tmp_path / "tp.mcap"
    recording = run_simulate("three-piece", sets=SHORT, out=out, progress=False)
    loaded = ingest.load(out)
    assert loaded.names == recording.names
    assert [body.mass for body in loaded] == [body.mass for body in recording]
    assert loaded.track is not None
    assert loaded.track.name == "seed-300m"
    for body in recording:
        back = loaded[body.name]
        assert back.position == pytest.approx(body.position, abs=0.0)
        assert back.velocity == pytest.approx(body.velocity, rel=1e-12, abs=1e-12)
        assert back.acceleration == pytest.approx(body.acceleration, rel=1e-12, abs=1e-12)
        assert back.orientation == pytest.approx(body.orientation, abs=1e-15)
    results = frenet.analyze(loaded)
    assert {"sections", "flange", "bogie"} <= set(results.tables)
    assert len(results.tables["bogie"]) > 0
    frame = results.frames["wheelset_front"]
    assert np.isfinite(frame["yaw_relative_rad"].to_numpy()).all()


@pytest.mark.parametrize("name", ["y25.csv", "y25.bag", "bag_directory"])
def test_csv_bag_and_directory_outputs(tmp_path: Path, name: str) -> None:
    recording = run_simulate("y25", sets=SHORT, out=tmp_path / name, rate_hz=100.0)
    loaded = ingest.load(tmp_path / name)
    assert loaded.names == ["wheelset_front", "wheelset_rear", "frame"]
    assert len(loaded["frame"]) == len(recording["frame"]) == 51
    assert loaded["frame"].mass == 2500.0
    assert loaded["frame"].position == pytest.approx(recording["frame"].position, abs=1e-12)
    # The track travels inside MCAP and bags, and beside a CSV as NAME_track.json.
    assert loaded.track is not None
    assert loaded.track.to_dict() == recording.track.to_dict()
    assert sorted(p.name for p in tmp_path.iterdir() if p.suffix == ".json") == (
        ["y25_track.json"] if name.endswith(".csv") else []
    )


def test_an_existing_directory_is_replaced_only_if_it_is_a_bag(tmp_path: Path) -> None:
    folder = tmp_path / "notes"
    folder.mkdir()
    (folder / "keep.txt").write_text("mine")
    with pytest.raises(UsageError, match="exists and is not a ROS 2 bag"):
        run_simulate("y25", sets=SHORT, out=folder)
    assert (folder / "keep.txt").read_text() == "mine"
    bag = tmp_path / "bag"
    run_simulate("y25", sets=SHORT, out=bag)
    run_simulate("y25", sets=("duration_s=0.2",), out=bag)
    assert len(ingest.load(bag)["frame"]) == 41


@pytest.mark.parametrize(
    ("options", "error", "message"),
    [
        ({"out": Path("run.txt")}, UsageError, "unknown output kind '.txt'"),
        ({"out": Path("/no/such/dir/run.mcap")}, UsageError, "does not exist"),
        ({"speed": -3.0}, UsageError, "--speed must be a positive number of m/s"),
        ({"rate_hz": 0.0}, UsageError, "--rate must be a positive number of Hz"),
        ({"rate_hz": 1e9}, UsageError, "--rate: 1000000000.0 is outside the physical range"),
        ({"speed": 1e9}, UsageError, "--speed 1000000000.0 is outside the physical range"),
        ({"speed": 0.01}, UsageError, "--speed 0.01 is outside .* ≥ 0.1 and ≤ 150 m/s"),
        ({"sets": ["gravity_mps2=1e9"]}, UsageError, "--set: gravity_mps2: '1e9' is outside"),
        ({"sets": [], "speed": 0.1, "rate_hz": 1e4}, UsageError,
         "would record .* samples per body .* at most 1e\\+07"),
        ({"sets": ["bolster_mass_kg=-1"]}, UsageError, "--set: bolster_mass_kg: must be"),
        ({"sets": ["springs=3"]}, UsageError, "--set: unknown parameter 'springs'"),
        ({"track": "nowhere-9km"}, UsageError, "unknown track 'nowhere-9km'"),
        ({"params": Path("missing.yaml")}, DataError, "no such parameter file"),
        ({"spawn": True, "connect": "rerun+http://x"}, UsageError, "at most one of"),
    ],
)  # fmt: skip
def test_bad_requests_fail_before_simulating(
    options: dict, error: type[Exception], message: str
) -> None:
    with pytest.raises(error, match=message):
        run_simulate("three-piece", **{"sets": SHORT, **options})


def test_unknown_preset() -> None:
    with pytest.raises(UsageError, match="unknown preset 'four-piece'; use one of"):
        run_simulate("four-piece")


def test_params_file_then_sets_then_rate(tmp_path: Path) -> None:
    path = write_params("three-piece", tmp_path / "variant.yaml")
    text = path.read_text().replace("bolster_mass_kg: 500.0", "bolster_mass_kg: 0.55 t")
    path.write_text(text.replace("duration_s: null", "duration_s: 0.3"))
    recording = run_simulate(
        "three-piece", params=path, sets=["sample_rate_hz=50", "wedge_friction=0.4"],
        rate_hz=100.0, speed=12.0,
    )  # fmt: skip
    meta = recording.metadata
    assert recording["bolster"].mass == 550.0
    assert meta["parameters"]["wedge_friction"] == 0.4
    assert meta["options"]["sample_rate_hz"] == 100.0
    assert meta["speed_mps"] == 12.0
    assert len(recording["bolster"]) == 31
    assert meta["source"] == "sim:three-piece?speed=12&track=seed-300m"


@pytest.mark.parametrize("suffix", [".yaml", ".json"])
def test_written_parameters_are_those_of_the_run(tmp_path: Path, suffix: str) -> None:
    """write_params (``frenet simulate PRESET --params F --set K=V --rate R --write-params
    OUT``) writes what that run would use, and OUT passed back as ``--params`` gives the
    same run."""
    variant = tmp_path / "variant.yaml"
    variant.write_text("preset: three-piece\nbolster_mass_kg: 0.55 t\nwedge_friction: 0.3\n")
    sets = ["wedge_friction=0.4", "duration_s=0.3", "bearing_stiffness_n_per_m=20 MN/m"]
    options = {"params": variant, "sets": sets, "rate_hz": 100.0}
    written = write_params("three-piece", tmp_path / f"run{suffix}", **options)
    table = parameter_table("three-piece")
    assert read_params_file(written, table) == {
        **table.defaults(),
        "bolster_mass_kg": 550.0,
        "wedge_friction": 0.4,
        "duration_s": 0.3,
        "bearing_stiffness_n_per_m": 2e7,
        "sample_rate_hz": 100.0,
    }
    if suffix == ".yaml":
        text = written.read_text()
        assert "bearing_stiffness_n_per_m: 20000000.0  # [N/m] seed 8.1 (default 17500000.0)" in (
            text
        )
        assert "bearing_damping_ns_per_m: 175000.0  # [N s/m] seed 8.1\n" in text
    direct = run_simulate("three-piece", progress=False, **options)
    again = run_simulate("three-piece", params=written, progress=False)
    assert again.metadata["parameters"] == direct.metadata["parameters"]
    assert again.metadata["options"] == direct.metadata["options"]
    assert again["bolster"].mass == 550.0
    assert again["bolster"].position == pytest.approx(direct["bolster"].position, abs=0.0)


def test_free_wheelset_presets_take_the_same_options(tmp_path: Path) -> None:
    recording = run_simulate(
        "wheelset", sets=["duration_s=1", "mass_kg=1.6 t"], out=tmp_path / "ws.mcap"
    )
    assert recording["wheelset"].mass == 1600.0
    assert recording.metadata["speed_mps"] == 15.0
    assert "mass_kg" in parameter_table("wheelset").parameters


def test_live_stream_to_an_rrd_file(tmp_path: Path) -> None:
    """Streaming while simulating (issue 7): every body's position and series reach the
    .rrd file, and the throttle keeps what it guarantees whatever the machine's speed
    (benchmarks/simulate.py --live measures the slow-down): it is asked at every
    integration step, the first ask is granted, grants are at least 1/rate apart, and the
    time spent logging exceeds its budget (10 % of the wall time) by at most one log."""
    from rrd_chunks import read_chunks, rows

    from frenet.rerun_bridge import LiveLogger, Throttle

    path = tmp_path / "live.rrd"
    recording = run_simulate("three-piece", sets=("duration_s=3",), live_rrd=path, progress=False)
    chunks = read_chunks(path)
    for body in recording.names:
        assert rows(chunks[f"/world/bodies/{body}/position"]) >= 1, body
        for series in ("lateral_offset_m", "yaw_rad"):
            assert rows(chunks[f"/series/{body}/{series}"]) >= 1, (body, series)
    for side in ("left", "right"):
        assert rows(chunks[f"/series/wheelset_front/flange_gap_{side}_m"]) >= 1

    class Recorded(Throttle):
        """A throttle that also records the cost of every log it allowed."""

        def __init__(self, max_rate_hz: float, max_overhead: float) -> None:
            super().__init__(max_rate_hz, max_overhead)
            self.costs: list[float] = []

        def spent(self, seconds: float) -> None:
            self.costs.append(seconds)
            super().spent(seconds)

    models: list = []
    steps = 0
    throttle = Recorded(max_rate_hz=2000.0, max_overhead=0.1)
    with LiveLogger.open(path=tmp_path / "again.rrd", throttle=throttle) as live:
        start = time.perf_counter()

        def on_step(t: float, state: np.ndarray) -> None:
            nonlocal steps
            steps += 1
            if models and live.due():
                positions, series = live_sample(models[0], t, state)
                live.log(t, positions, series)

        simulate("y25", duration_s=3.0, on_step=on_step, model_hook=models.append)
        wall = time.perf_counter() - start
    assert throttle.granted + throttle.refused == steps > 0
    assert live.samples_logged == throttle.granted == len(throttle.costs) >= 1
    assert throttle.granted <= 1 + wall * 2000.0
    assert throttle.spent_s <= 0.1 * wall + max(throttle.costs)


def test_progress_bar_and_summary(capsys: pytest.CaptureFixture[str]) -> None:
    recording = run_simulate("y25", sets=SHORT, progress=True)
    lines = summary_lines(recording)
    assert len(lines) == 3
    assert lines[0].startswith("wheelset_front: 101 samples over 0.50 s, 1225 kg; flange")
    assert lines[2] == "frame: 101 samples over 0.50 s, 2500 kg"
