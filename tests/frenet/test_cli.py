"""The ``frenet`` command, run as a subprocess on real files."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest


def frenet_cli(*args: str | Path) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "frenet", *map(str, args)],
        capture_output=True,
        text=True,
        timeout=120,
        check=False,
    )


def write_circle_csv(path: Path, *, rows: int = 400, body: str | None = None) -> Path:
    t = np.arange(rows) * 0.01
    radius, speed = 100.0, 10.0
    angle = speed / radius * t
    table = pd.DataFrame(
        {
            "time_s": t,
            "x_m": radius * np.sin(angle),
            "y_m": radius * (1 - np.cos(angle)),
            "z_m": 0.0,
        }
    )
    if body:
        table.insert(0, "body", body)
    table.to_csv(path, index=False, float_format="%.17g")
    return path


def assert_one_line_error(
    result: subprocess.CompletedProcess[str], status: int, *parts: str
) -> None:
    assert result.returncode == status, result.stderr
    assert "Traceback" not in result.stderr
    lines = [line for line in result.stderr.splitlines() if line.startswith("frenet: error")]
    assert len(lines) == 1, result.stderr
    for part in parts:
        assert part in lines[0], lines[0]


def test_analyze_good_file_prints_summary_and_writes_outputs(tmp_path: Path) -> None:
    source = write_circle_csv(tmp_path / "circle.csv")
    before = source.read_bytes()
    out, summary = tmp_path / "out.csv", tmp_path / "summary.json"
    result = frenet_cli(
        "analyze",
        source,
        "--mass",
        "1500",
        "--smoothing",
        "finite",
        "--out",
        out,
        "--summary",
        summary,
    )
    assert result.returncode == 0, result.stderr
    assert "minimum radius       100.0 m" in result.stdout
    assert "max centrifugal      1500.0 N" in result.stdout
    table = pd.read_csv(out)
    assert len(table) == 400
    np.testing.assert_allclose(table["curvature_1pm"], 0.01, rtol=1e-5)
    assert '"centrifugal_force_max_N"' in summary.read_text()
    assert source.read_bytes() == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["circle.csv", "out.csv", "summary.json"]


def test_analyze_parquet_and_quiet(tmp_path: Path) -> None:
    source = write_circle_csv(tmp_path / "circle.csv")
    out = tmp_path / "out.parquet"
    result = frenet_cli("analyze", source, "--out", out, "-q", "--smoothing", "finite")
    assert result.returncode == 0, result.stderr
    assert result.stdout == ""
    table = pd.read_parquet(out)
    assert table["centrifugal_force_N"].isna().all()  # no mass given
    assert (table["body"] == "circle").all()


def test_mass_per_body_and_body_selection(tmp_path: Path) -> None:
    first = write_circle_csv(tmp_path / "a.csv", body="front")
    text = (
        first.read_text()
        + write_circle_csv(tmp_path / "b.csv", body="rear").read_text().split("\n", 1)[1]
    )
    source = tmp_path / "both.csv"
    source.write_text(text)
    result = frenet_cli(
        "analyze", source, "--mass", "front=10", "--mass", "rear=20", "--smoothing", "finite"
    )
    assert result.returncode == 0, result.stderr
    assert "front  [10 kg]" in result.stdout
    assert "rear  [20 kg]" in result.stdout
    only = frenet_cli("analyze", source, "--body", "rear", "--smoothing", "finite")
    assert "rear" in only.stdout
    assert "front" not in only.stdout


@pytest.mark.parametrize(
    ("content", "parts"),
    [
        ("time_s,x_m,y_m,z_m\n0,0,0,0\n0.1,1,0,abc\n0.2,2,0,0\n", ["bad.csv", "z_m"]),
        ("time_s,x_m,y_m\n0,0,0\n0.1,1,0\n0.2,2,0\n", ["bad.csv", "z_m"]),
        ("time_s,x_m,y_m,z_m\n0,0,0,0\n0.1,,0,0\n0.2,2,0,0\n", ["bad.csv", "x_m"]),
        ("", ["bad.csv"]),
    ],
    ids=["non-numeric", "missing-column", "empty-cell", "empty-file"],
)
def test_bad_input_gives_one_line_and_status_1(
    tmp_path: Path, content: str, parts: list[str]
) -> None:
    source = tmp_path / "bad.csv"
    source.write_text(content)
    assert_one_line_error(frenet_cli("analyze", source), 1, *parts)


def test_missing_file_is_a_data_error(tmp_path: Path) -> None:
    assert_one_line_error(frenet_cli("analyze", tmp_path / "nope.csv"), 1, "nope.csv")


@pytest.mark.parametrize(
    "args",
    [
        ["--smoothing", "magic"],
        ["--mass", "heavy"],
        ["--mass", "-5"],
        ["--body", "rotor"],
        ["--up", "x"],
    ],
)
def test_usage_errors_exit_2(tmp_path: Path, args: list[str]) -> None:
    source = write_circle_csv(tmp_path / "circle.csv")
    result = frenet_cli("analyze", source, *args)
    assert result.returncode == 2, result.stderr
    assert "Traceback" not in result.stderr


def test_unknown_output_suffix_is_a_usage_error(tmp_path: Path) -> None:
    source = write_circle_csv(tmp_path / "circle.csv")
    result = frenet_cli("analyze", source, "--out", tmp_path / "out.xlsx", "--smoothing", "finite")
    assert_one_line_error(result, 2, ".xlsx")
    assert not (tmp_path / "out.xlsx").exists()


def test_version_and_no_verb() -> None:
    assert frenet_cli("--version").stdout.startswith("frenet ")
    assert frenet_cli().returncode == 2


def test_track_verb_prints_sections_and_exports_table(tmp_path: Path) -> None:
    out = tmp_path / "track.csv"
    result = frenet_cli("track", "seed-300m", "--out", out, "--step", "0.5")
    assert result.returncode == 0, result.stderr
    assert "seed-300m: 300.000 m, gauge 1.435 m" in result.stdout
    assert "2:curve         90.000   180.000        +582.0      76.2" in result.stdout
    table = pd.read_csv(out)
    expected = ["s_m", "x_m", "y_m", "z_m", "curvature_1pm", "superelevation_m", "bank_rad"]
    assert set(expected) <= set(table.columns)
    assert len(table) == 601
    curve = table[table["section"] == "2:curve"]
    np.testing.assert_allclose(curve["curvature_1pm"], 1 / 582.0, rtol=1e-12)
    np.testing.assert_allclose(curve["bank_rad"], np.arctan(0.0762 / 1.435), rtol=1e-12)


def test_track_verb_unknown_track_is_usage_error() -> None:
    assert_one_line_error(frenet_cli("track", "nowhere-9km"), 2, "nowhere-9km")


def test_analyze_with_track_prints_sections(tmp_path: Path) -> None:
    sample = Path(__file__).parents[2] / "sample_data" / "wheelset_hunting.csv"
    out = tmp_path / "out.csv"
    result = frenet_cli("analyze", sample, "--track", "seed-300m", "--out", out)
    assert result.returncode == 0, result.stderr
    assert "2:curve" in result.stdout
    table = pd.read_csv(out)
    curve = table[table["section"] == "2:curve"]
    # The seed wheelset at 15 m/s in the 582 m curve: m V²/R_t = 606.2 N.
    np.testing.assert_allclose(curve["track_centrifugal_force_N"], 606.2, rtol=1e-3)
    assert abs(curve["centrifugal_force_N"].mean() - 606.2) < 10.0


def test_analyze_writes_rerun_plots_and_report(tmp_path: Path) -> None:
    sample = Path(__file__).parents[2] / "sample_data" / "wheelset_hunting.csv"
    rrd, plots, report = tmp_path / "run.rrd", tmp_path / "figures", tmp_path / "report.html"
    result = frenet_cli(
        "analyze", sample, "--track", "seed-300m", "--rrd", rrd, "--plots", plots,
        "--report", report, "-q",
    )  # fmt: skip
    assert result.returncode == 0, result.stderr
    assert rrd.read_bytes()[:4] == b"RRF2"
    pngs = sorted(plots.glob("*.png"))
    assert "frenet_bank_angle.png" in [p.name for p in pngs]
    assert all(p.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" for p in pngs)
    assert "<table" in report.read_text()


def test_compare_writes_overlays(tmp_path: Path) -> None:
    first = write_circle_csv(tmp_path / "a.csv")
    second = write_circle_csv(tmp_path / "b.csv", rows=300)
    result = frenet_cli("compare", first, second, "--plots", tmp_path / "cmp", "--mass", "2")
    assert result.returncode == 0, result.stderr
    written = [Path(line) for line in result.stdout.splitlines()]
    assert written
    assert all(p.exists() and p.suffix == ".png" for p in written)


SAMPLES = Path(__file__).parents[2] / "sample_data"


def test_inspect_lists_topics_and_metadata() -> None:
    result = frenet_cli("inspect", SAMPLES / "wheelset_ros2.mcap")
    assert result.returncode == 0, result.stderr
    assert "/wheelset/pose" in result.stdout
    assert "geometry_msgs/PoseStamped" in result.stdout
    assert "2001" in result.stdout
    as_json = frenet_cli("inspect", SAMPLES / "wheelset_ros1.bag", "--json")
    assert as_json.returncode == 0, as_json.stderr
    assert '"/wheelset/pose"' in as_json.stdout


def test_unknown_topic_lists_the_usable_ones() -> None:
    result = frenet_cli("analyze", SAMPLES / "wheelset_ros2.mcap", "--topic", "/nope")
    assert_one_line_error(result, 1, "wheelset_ros2.mcap", "/nope", "/wheelset/pose")


def test_truncated_mcap_is_read_up_to_the_damage_or_refused(tmp_path: Path) -> None:
    data = (SAMPLES / "wheelset_ros2.mcap").read_bytes()
    cut = tmp_path / "cut.mcap"
    cut.write_bytes(data[: len(data) // 2])
    result = frenet_cli("analyze", cut, "-q")
    assert "Traceback" not in result.stderr
    if result.returncode == 0:
        assert "frenet: warning:" in result.stderr  # says what was dropped
    else:
        assert_one_line_error(result, 1, "cut.mcap")


def test_named_body_from_topic_keeps_its_recorded_mass(tmp_path: Path) -> None:
    out = tmp_path / "axle.csv"
    result = frenet_cli(
        "analyze", SAMPLES / "wheelset_ros2.mcap", "--body", "axle=/wheelset/pose",
        "--out", out,
    )  # fmt: skip
    assert result.returncode == 0, result.stderr
    assert "axle  [1568 kg]" in result.stdout
    assert (pd.read_csv(out)["body"] == "axle").all()


def test_hunting_against_klingel_from_the_command_line() -> None:
    result = frenet_cli(
        "analyze", SAMPLES / "wheelset_hunting.csv", "--track", "seed-300m",
        "--klingel", "0.457,0.75,0.05", "--flange-threshold", "0.012",
    )  # fmt: skip
    assert result.returncode == 0, result.stderr
    assert "4:tangent: wavelength 16.45 m (Klingel 16.45 m)" in result.stdout
    bad = frenet_cli("analyze", SAMPLES / "wheelset_hunting.csv", "--klingel", "1,2")
    assert_one_line_error(bad, 2, "--klingel")


def test_simulate_writes_an_mcap_that_analyze_reads_without_options(tmp_path: Path) -> None:
    out = tmp_path / "run.mcap"
    result = frenet_cli("simulate", "wheelset", "--speed", "15", "--rate", "100", "-o", out)
    assert result.returncode == 0, result.stderr
    assert "wheelset:" in result.stdout
    table_out = tmp_path / "table.csv"
    analysed = frenet_cli("analyze", out, "--out", table_out)
    assert analysed.returncode == 0, analysed.stderr
    assert "[1568 kg]" in analysed.stdout  # mass and track travel inside the file
    curve = pd.read_csv(table_out).query("section == '2:curve'")
    np.testing.assert_allclose(curve["track_centrifugal_force_N"], 606.2, rtol=2e-3)


def test_simulate_parameters_round_trip_and_bad_values(tmp_path: Path) -> None:
    params = tmp_path / "wheelset.yaml"
    written = frenet_cli("simulate", "wheelset", "--write-params", params)
    assert written.returncode == 0, written.stderr
    assert params.exists()
    bad = frenet_cli("simulate", "wheelset", "--set", "no_such_key=3")
    assert bad.returncode == 2, bad.stderr
    assert "no_such_key" in bad.stderr
    assert "Traceback" not in bad.stderr


def test_simulated_bogie_analyses_with_every_body_in_the_section_table(tmp_path: Path) -> None:
    out = tmp_path / "run.mcap"
    simulated = frenet_cli("simulate", "three-piece", "--rate", "100", "-o", out)
    assert simulated.returncode == 0, simulated.stderr
    result = frenet_cli("analyze", out)
    assert result.returncode == 0, result.stderr
    assert "Traceback" not in result.stderr
    # Side frames ride off the centreline: no flange row, shown as n/a, not a KeyError.
    side = result.stdout.split("  side_frame_left\n", 1)[1].splitlines()[0]
    assert side.startswith("  0:tangent"), side
    assert side.split()[-2:] == ["n/a", "n/a"], side
    wheelset = result.stdout.split("  wheelset_front\n", 1)[1].splitlines()[0]
    assert "n/a" not in wheelset


def test_up_minus_y_as_a_separate_argument(tmp_path: Path) -> None:
    # A circle in a camera frame with y down: x-z is the ground plane.
    t = np.arange(400) * 0.01
    angle = 10.0 / 100.0 * t
    pd.DataFrame(
        {"time_s": t, "x_m": 100 * np.sin(angle), "y_m": 0.0, "z_m": 100 * (1 - np.cos(angle))}
    ).to_csv(tmp_path / "camera.csv", index=False, float_format="%.17g")
    out = tmp_path / "out.csv"
    result = frenet_cli(
        "analyze", tmp_path / "camera.csv", "--up", "-y", "--smoothing", "finite", "--out", out
    )
    assert result.returncode == 0, result.stderr
    frame = pd.read_csv(out)
    np.testing.assert_allclose(frame["z_m"], 0.0, atol=1e-12)  # y (down) became -z
    np.testing.assert_allclose(frame["curvature_1pm"].iloc[5:-5], 0.01, rtol=1e-6)


def test_outputs_are_checked_before_the_input_is_read(tmp_path: Path) -> None:
    missing_input = tmp_path / "missing.mcap"
    for args, part in (
        (["--out", tmp_path / "out.txt"], "--out"),
        (["--out", tmp_path / "no" / "out.csv"], "does not exist"),
        (["--summary", tmp_path / "s.yaml"], "--summary"),
        (["--rrd", tmp_path / "r.mcap"], "--rrd"),
        (["--report", tmp_path / "nodir" / "r.html"], "--report"),
    ):
        result = frenet_cli("analyze", missing_input, *args)
        assert_one_line_error(result, 2, part)


def test_columns_and_time_unit_from_the_command_line(tmp_path: Path) -> None:
    t_ms = np.arange(400) * 10  # integer milliseconds
    angle = 10.0 / 100.0 * t_ms * 1e-3
    path = tmp_path / "log.csv"
    pd.DataFrame(
        {"stamp": t_ms, "east": 100 * np.sin(angle), "north": 100 * (1 - np.cos(angle)), "up": 0.0}
    ).to_csv(path, index=False, float_format="%.17g")
    out = tmp_path / "out.csv"
    result = frenet_cli(
        "analyze", path, "--columns", "time=stamp,x=east,y=north,z=up", "--time-unit", "ms",
        "--smoothing", "finite", "--out", out,
    )  # fmt: skip
    assert result.returncode == 0, result.stderr
    assert "duration             3.990 s" in result.stdout
    np.testing.assert_allclose(pd.read_csv(out)["speed_mps"], 10.0, rtol=1e-6)
    bad = frenet_cli("analyze", path, "--columns", "time")
    assert_one_line_error(bad, 2, "--columns")


@pytest.mark.parametrize(("signal_number", "status"), [(15, 143), (2, 130)])
def test_a_signal_mid_run_leaves_no_output_and_no_temporary(
    tmp_path: Path, signal_number: int, status: int
) -> None:
    import signal as signals
    import time

    out = tmp_path / "slow.mcap"
    process = subprocess.Popen(
        [sys.executable, "-m", "frenet", "simulate", "three-piece", "--speed", "2", "-o", out],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    time.sleep(3.0)  # tables built, integrating: 150 s of simulated time take far longer
    assert process.poll() is None, "the run ended before the signal"
    process.send_signal(signals.Signals(signal_number))
    _, stderr = process.communicate(timeout=60)
    assert process.returncode == status, stderr
    assert "Traceback" not in stderr
    assert stderr.strip().splitlines()[-1].startswith("frenet: ")
    assert list(tmp_path.iterdir()) == []


def test_ground_truth_text_formats_from_the_command_line(tmp_path: Path) -> None:
    from scipy.spatial.transform import Rotation

    radius, speed, rate = 50.0, 5.0, 20.0
    t = np.arange(400) / rate
    angle = speed / radius * t
    x, y = radius * np.sin(angle), radius * (1 - np.cos(angle))
    quaternions = Rotation.from_euler("z", angle[:, None]).as_quat()
    tum = tmp_path / "groundtruth.txt"
    rows = [
        f"{a:.9f} {b:.17g} {c:.17g} 0 " + " ".join(f"{v:.17g}" for v in q)
        for a, b, c, q in zip(1700000000 + t, x, y, quaternions, strict=True)
    ]
    tum.write_text("# timestamp tx ty tz qx qy qz qw\n" + "\n".join(rows) + "\n")
    # KITTI: camera frame x right, y down, z forward; the ground is the x-z plane.
    kitti = tmp_path / "00.txt"
    kitti.write_text(
        "\n".join(f"1 0 0 {-b:.17g} 0 1 0 0 0 0 1 {a:.17g}" for a, b in zip(x, y, strict=True))
        + "\n"
    )
    times = tmp_path / "times.txt"
    times.write_text("\n".join(f"{value:.6e}" for value in t) + "\n")
    for args in ([tum], [kitti, "--rate", str(rate)], [kitti, "--times", times]):
        out = tmp_path / "out.csv"
        result = frenet_cli("analyze", *args, "--smoothing", "finite", "--out", out)
        assert result.returncode == 0, result.stderr
        frame = pd.read_csv(out)
        np.testing.assert_allclose(frame["curvature_1pm"].iloc[5:-5], 1 / radius, rtol=1e-4)
        np.testing.assert_allclose(frame["speed_mps"].iloc[5:-5], speed, rtol=1e-4)
    missing = frenet_cli("analyze", kitti)
    assert_one_line_error(missing, 2, "rate")


def test_write_params_keeps_the_sets_of_the_command_line(tmp_path: Path) -> None:
    params = tmp_path / "wheelset.yaml"
    result = frenet_cli(
        "simulate", "wheelset", "--set", "mass_kg=1500", "--rate", "100", "--write-params", params
    )
    assert result.returncode == 0, result.stderr
    from frenet.sim.params import read_params_file
    from frenet.sim.run import parameter_table

    values = read_params_file(params, parameter_table("wheelset"))
    assert values["mass_kg"] == 1500.0
    assert values["sample_rate_hz"] == 100.0
