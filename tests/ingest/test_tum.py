"""TUM trajectory files: exact times, poses, duplicate stamps, errors and the probe."""

from __future__ import annotations

import re
import warnings
from pathlib import Path

import numpy as np
import pytest
from analytic_curves import circle

from frenet.analysis import analyze
from frenet.errors import DataError, DataWarning, UsageError
from ingest.tum import looks_like_tum, read_tum

RADIUS_M = 50.0
SPEED_MPS = 10.0
START_S = "1311868164.3630"  # as the fr2 ground truth writes it: 4 decimals
START_NS = 1_311_868_164_363_000_000


def _heading_quaternions(yaw: np.ndarray) -> np.ndarray:
    """Quaternions (x, y, z, w) of a rotation by ``yaw`` about z, (N, 4)."""
    zero = np.zeros_like(yaw)
    return np.column_stack([zero, zero, np.sin(yaw / 2), np.cos(yaw / 2)])


def _write_circle(path: Path, header: str = "") -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Write a left circle sampled at 100 Hz; return its t (N,), positions (N, 3), quats (N, 4)."""
    curve = circle(RADIUS_M, SPEED_MPS, duration=10.0, rate_hz=100.0)
    quaternions = _heading_quaternions(curve.t * SPEED_MPS / RADIUS_M)
    lines = [header] if header else []
    base = int(START_S.replace(".", ""))  # tenths of milliseconds
    for i, (p, q) in enumerate(zip(curve.position, quaternions, strict=True)):
        stamp = base + 100 * i  # 0.01 s steps, in units of 1e-4 s
        fields = [f"{stamp // 10_000}.{stamp % 10_000:04d}", *(repr(float(v)) for v in (*p, *q))]
        lines.append(" ".join(fields))
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return curve.t, curve.position, quaternions


def _exact(message: str) -> str:
    return f"^{re.escape(message)}$"


def test_circle_reads_back_exactly(tmp_path: Path) -> None:
    path = tmp_path / "fr2_desk.txt"
    t, position, quaternions = _write_circle(path, "# timestamp tx ty tz qx qy qz qw")
    recording = read_tum(path)
    assert recording.names == ["fr2_desk"]
    assert recording.metadata["format"] == "tum"
    assert recording.metadata["source"] == str(path)
    body = recording["fr2_desk"]
    # The stamps are read from their decimal text: the start is exact to the ns and
    # the time steps carry no float64 rounding of the 1.3e9 s epoch values.
    assert body.start_ns == START_NS
    np.testing.assert_allclose(body.t, t, rtol=0, atol=1e-12)
    np.testing.assert_array_equal(body.position, position)
    np.testing.assert_allclose(body.orientation, quaternions, rtol=0, atol=1e-15)
    assert body.velocity is None
    assert body.metadata["duplicates_dropped"] == 0
    assert body.metadata["source"] == str(path)


def test_analysis_of_a_circle_finds_its_curvature(tmp_path: Path) -> None:
    path = tmp_path / "circle.tum"
    _write_circle(path)
    frame = analyze(read_tum(path)).frames["circle"]
    curvature = frame["curvature_1pm"].to_numpy()[100:-100]  # 1 s off each end
    np.testing.assert_allclose(curvature, 1.0 / RADIUS_M, rtol=1e-3)


def test_comments_blank_lines_and_the_body_option(tmp_path: Path) -> None:
    path = tmp_path / "gt.txt"
    path.write_text(
        "# ground truth trajectory\n# timestamp tx ty tz qx qy qz qw\n\n"
        "1.5 1 2 3 0 0 0 1\n\n  2.0\t4 5 6 0 0 0 2\n",
        encoding="utf-8",
    )
    body = read_tum(path, body=" camera ")["camera"]
    np.testing.assert_array_equal(body.t, [0.0, 0.5])
    assert body.start_ns == 1_500_000_000
    np.testing.assert_array_equal(body.position, [[1, 2, 3], [4, 5, 6]])
    np.testing.assert_array_equal(body.orientation, [[0, 0, 0, 1], [0, 0, 0, 1]])


def test_exact_duplicate_stamps_are_dropped_with_one_warning(tmp_path: Path) -> None:
    path = tmp_path / "dup.txt"
    path.write_text(
        "1.00 0 0 0 0 0 0 1\n1.01 1 0 0 0 0 0 1\n1.01 1 0 0 0 0 0 1\n1.02 2 0 0 0 0 0 1\n",
        encoding="utf-8",
    )
    with pytest.warns(DataWarning, match="1 rows repeated an earlier time stamp") as caught:
        body = read_tum(path)["dup"]
    assert len(caught) == 1
    assert body.metadata["duplicates_dropped"] == 1
    np.testing.assert_allclose(body.t, [0.0, 0.01, 0.02], atol=1e-15)
    np.testing.assert_array_equal(body.position[:, 0], [0, 1, 2])


def test_duplicate_stamps_with_different_poses_name_both_lines(tmp_path: Path) -> None:
    path = tmp_path / "dup.txt"
    path.write_text(
        "# header\n1.00 0 0 0 0 0 0 1\n1.01 1 0 0 0 0 0 1\n1.01 1.5 0 0 0 0 0 1\n",
        encoding="utf-8",
    )
    with pytest.raises(DataError, match=r"line 3 and line 4 share t = 1010000000 ns"):
        read_tum(path)


def test_unsorted_lines_are_sorted_with_a_warning(tmp_path: Path) -> None:
    path = tmp_path / "late.txt"
    path.write_text(
        "1.0 0 0 0 0 0 0 1\n3.0 2 0 0 0 0 0 1\n2.0 1 0 0 0 0 0 1\n4.0 3 0 0 0 0 0 1\n",
        encoding="utf-8",
    )
    with pytest.warns(DataWarning, match="out of time order"):
        body = read_tum(path)["late"]
    np.testing.assert_array_equal(body.position[:, 0], [0, 1, 2, 3])


@pytest.mark.parametrize(
    ("text", "message"),
    [
        (
            "# c\n1 0 0 0 0 0 0 1\n2 0 0 0 0 0 1\n",
            "line 3: expected 8 fields (timestamp tx ty tz qx qy qz qw), found 7",
        ),
        (
            "1 0 0 0 0 0 0 1\n2 0 abc 0 0 0 0 1\n",
            'line 2, field 3 (ty): "abc" is not a number',
        ),
        (
            "1 0 0 0 0 0 0 1\n2 0 0 inf 0 0 0 1\n",
            'line 2, field 4 (tz): "inf" is not a finite number',
        ),
        (
            "1 0 0 0 0 0 0 1\n\n2x 0 0 0 0 0 0 1\n",
            'line 3, field 1 (timestamp): "2x" is not a number',
        ),
        ("1 0 0 0 0 0 0 1\n2 0 0 0 0 0 0 0\n", "line 2: quaternion qx qy qz qw is zero"),
        ("# only a comment\n1 0 0 0 0 0 0 1\n", "only 1 data line; need at least 2"),
        ("", "no data lines; need at least 2"),
    ],
)
def test_malformed_files_name_file_and_line(tmp_path: Path, text: str, message: str) -> None:
    path = tmp_path / "bad.txt"
    path.write_text(text, encoding="utf-8")
    with pytest.raises(DataError, match=_exact(f"{path}: {message}")):
        read_tum(path)


def test_non_utf8_line_is_named(tmp_path: Path) -> None:
    path = tmp_path / "bin.txt"
    path.write_bytes(b"1 0 0 0 0 0 0 1\n2 0 0 0 0 0 0 1 \xff\n")
    with pytest.raises(DataError, match=_exact(f"{path}: line 2: not UTF-8 text")):
        read_tum(path)


def test_missing_file_and_unknown_option(tmp_path: Path) -> None:
    with pytest.raises(DataError, match="cannot read"):
        read_tum(tmp_path / "nothing.txt")
    path = tmp_path / "a.txt"
    _write_circle(path)
    with pytest.raises(UsageError, match="read_tum: unknown option 'time_unit'; options are body"):
        read_tum(path, time_unit="ms")
    with pytest.raises(UsageError, match="body must be a non-empty name"):
        read_tum(path, body=" ")


def test_probe_tells_tum_from_other_text_files(tmp_path: Path) -> None:
    tum = tmp_path / "tum.txt"
    _write_circle(tum, "# timestamp tx ty tz qx qy qz qw")
    csv = tmp_path / "csv.txt"
    csv.write_text("t x y z qx qy qz qw\n0 1 2 3 0 0 0 1\n", encoding="utf-8")
    kitti = tmp_path / "kitti.txt"
    kitti.write_text("1 0 0 0 0 1 0 0 0 0 1 0\n", encoding="utf-8")
    not_unit = tmp_path / "eight.txt"
    not_unit.write_text("0 1 2 3 4 5 6 7\n", encoding="utf-8")
    binary = tmp_path / "binary.txt"
    binary.write_bytes(b"\x00\xff\xfe" * 10)
    empty = tmp_path / "empty.txt"
    empty.write_text("", encoding="utf-8")
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert looks_like_tum(tum)
        for other in (csv, kitti, not_unit, binary, empty, tmp_path, tmp_path / "missing.txt"):
            assert not looks_like_tum(other), other
