"""EuRoC / ASL ground truth: ns stamps, scalar-first quaternions, velocity, errors, probe."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest
from analytic_curves import circle

from frenet.analysis import analyze
from frenet.errors import DataError, UsageError
from ingest.euroc import looks_like_euroc, read_euroc

RADIUS_M = 3.0
SPEED_MPS = 1.5
START_NS = 1_403_636_579_758_555_392  # MH_01_easy's first ground-truth stamp
STEP_NS = 5_000_000  # 200 Hz
HEADER = (
    "#timestamp, p_RS_R_x [m], p_RS_R_y [m], p_RS_R_z [m], q_RS_w [], q_RS_x [], q_RS_y [], "
    "q_RS_z [], v_RS_R_x [m s^-1], v_RS_R_y [m s^-1], v_RS_R_z [m s^-1], "
    "b_w_RS_S_x [rad s^-1], b_w_RS_S_y [rad s^-1], b_w_RS_S_z [rad s^-1], "
    "b_a_RS_S_x [m s^-2], b_a_RS_S_y [m s^-2], b_a_RS_S_z [m s^-2]"
)
BIASES = ["b_w_RS_S_x", "b_w_RS_S_y", "b_w_RS_S_z", "b_a_RS_S_x", "b_a_RS_S_y", "b_a_RS_S_z"]


def _exact(message: str) -> str:
    return f"^{re.escape(message)}$"


def _write_circle(path: Path) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Write a left circle at 200 Hz, 1.2 m up; return t, positions, xyzw quats, velocity."""
    curve = circle(RADIUS_M, SPEED_MPS, duration=8.0, rate_hz=200.0).translated((0.0, 0.0, 1.2))
    half_yaw = curve.t * SPEED_MPS / RADIUS_M / 2
    zero = np.zeros_like(half_yaw)
    xyzw = np.column_stack([zero, zero, np.sin(half_yaw), np.cos(half_yaw)])
    lines = [HEADER]
    for i, (p, q, v) in enumerate(zip(curve.position, xyzw, curve.velocity, strict=True)):
        wxyz = (q[3], q[0], q[1], q[2])
        numbers = (*p, *wxyz, *v, -0.0022, 0.0208, 0.0758, -0.0123, 0.1037, 0.0938)
        lines.append(",".join([str(START_NS + i * STEP_NS), *(repr(float(x)) for x in numbers)]))
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return curve.t, curve.position, xyzw, curve.velocity


def test_ground_truth_reads_back_exactly(tmp_path: Path) -> None:
    path = tmp_path / "data.csv"
    t, position, xyzw, velocity = _write_circle(path)
    recording = read_euroc(path)
    assert recording.metadata["format"] == "euroc"
    units = ["rad s^-1"] * 3 + ["m s^-2"] * 3
    ignored = [f"{name} [{unit}]" for name, unit in zip(BIASES, units, strict=True)]
    assert recording.metadata["ignored_columns"] == ignored
    assert recording.metadata["columns"][:2] == ["#timestamp", "p_RS_R_x [m]"]
    body = recording["data"]
    assert body.start_ns == START_NS
    np.testing.assert_allclose(body.t, t, rtol=0, atol=1e-12)
    np.testing.assert_array_equal(body.position, position)
    # Scalar first in the file, scalar last in the trajectory.
    np.testing.assert_allclose(body.orientation, xyzw, rtol=0, atol=1e-15)
    np.testing.assert_array_equal(body.velocity, velocity)
    assert body.acceleration is None


def test_analysis_with_recorded_velocity_finds_the_curvature(tmp_path: Path) -> None:
    path = tmp_path / "data.csv"
    _write_circle(path)
    results = analyze(read_euroc(path, body="mav"))
    curvature = results.frames["mav"]["curvature_1pm"].to_numpy()[200:-200]  # 1 s off each end
    np.testing.assert_allclose(curvature, 1.0 / RADIUS_M, rtol=1e-3)


def test_position_only_file(tmp_path: Path) -> None:
    path = tmp_path / "leica.csv"
    path.write_text(
        "#timestamp [ns],p_RS_R_x [m],p_RS_R_y [m],p_RS_R_z [m]\n"
        "1403636580013555456,4.6,-1.8,0.8\n1403636580063555584,4.7,-1.8,0.8\n",
        encoding="utf-8",
    )
    body = read_euroc(path)["leica"]
    assert body.start_ns == 1_403_636_580_013_555_456
    np.testing.assert_array_equal(body.t, [0.0, 50_000_128 / 1e9])
    assert body.orientation is None
    assert body.velocity is None


@pytest.mark.parametrize(
    ("header", "row", "message"),
    [
        (
            "#timestamp,p_RS_R_x,p_RS_R_y",
            "1,0,0",
            'line 1: no "p_RS_R_z" column in the header; a EuRoC file starts with #timestamp [ns], '
            "p_RS_R_x [m], p_RS_R_y [m], p_RS_R_z [m], ...; columns are: timestamp, p_RS_R_x, "
            "p_RS_R_y",
        ),
        (
            "#timestamp,p_RS_R_x,p_RS_R_y,p_RS_R_z,q_RS_w,q_RS_x,q_RS_y",
            "1,0,0,0,1,0,0",
            "line 1: the header has q_RS_w, q_RS_x, q_RS_y but no q_RS_z; "
            "give all of q_RS_w, q_RS_x, q_RS_y, q_RS_z or none",
        ),
        (
            "#timestamp,p_RS_R_x,p_RS_R_y,p_RS_R_z,p_rs_r_x",
            "1,0,0,0,0",
            'line 1: the header has 2 columns named "p_RS_R_x"',
        ),
        (
            "#timestamp [ns],p_RS_R_x [m],p_RS_R_y [m],p_RS_R_z [m]",
            "3,0,0",
            "line 3: expected 4 fields (timestamp p_RS_R_x p_RS_R_y p_RS_R_z), found 3",
        ),
        (
            "#timestamp [ns],p_RS_R_x [m],p_RS_R_y [m],p_RS_R_z [m]",
            "3,0,,0",
            'line 3, field 3 (p_RS_R_y): "" is not a number',
        ),
        (
            "#timestamp [ns],p_RS_R_x [m],p_RS_R_y [m],p_RS_R_z [m]",
            "3.5e,0,0,0",
            'line 3, field 1 (timestamp): "3.5e" is not a number',
        ),
        (
            "#timestamp,p_RS_R_x,p_RS_R_y,p_RS_R_z,q_RS_w,q_RS_x,q_RS_y,q_RS_z",
            "3,0,0,0,0,0,0,0",
            "line 3: quaternion q_RS_w q_RS_x q_RS_y q_RS_z is zero",
        ),
    ],
)
def test_malformed_files_name_file_and_line(
    tmp_path: Path, header: str, row: str, message: str
) -> None:
    path = tmp_path / "data.csv"
    width = header.count(",")
    path.write_text(f"{header}\n1{',1' * width}\n{row}\n", encoding="utf-8")
    with pytest.raises(DataError, match=_exact(f"{path}: {message}")):
        read_euroc(path)


def test_empty_file_and_unknown_option(tmp_path: Path) -> None:
    path = tmp_path / "data.csv"
    path.write_text("\n", encoding="utf-8")
    with pytest.raises(DataError, match=_exact(f"{path}: the file is empty")):
        read_euroc(path)
    with pytest.raises(UsageError, match="read_euroc: unknown option 'time_unit'"):
        read_euroc(path, time_unit="ns")


def test_probe_tells_euroc_from_other_csv_files(tmp_path: Path) -> None:
    euroc = tmp_path / "data.csv"
    _write_circle(euroc)
    leica = tmp_path / "leica.csv"
    leica.write_text("#timestamp [ns],p_RS_R_x [m],p_RS_R_y [m],p_RS_R_z [m]\n", encoding="utf-8")
    csv = tmp_path / "run.csv"
    csv.write_text("timestamp,x,y,z\n0,1,2,3\n", encoding="utf-8")
    imu = tmp_path / "imu.csv"
    imu.write_text("#timestamp [ns],w_RS_S_x [rad s^-1],w_RS_S_y [rad s^-1]\n", encoding="utf-8")
    assert looks_like_euroc(euroc)
    assert looks_like_euroc(leica)
    for other in (csv, imu, tmp_path, tmp_path / "missing.csv"):
        assert not looks_like_euroc(other), other
