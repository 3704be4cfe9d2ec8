from __future__ import annotations

import re
import warnings
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

import ingest
from frenet.errors import DataError, DataWarning, UsageError
from frenet.trajectory import Recording, Trajectory
from ingest.csv import read_csv, write_csv


def _write(path: Path, text: str) -> Path:
    path.write_text(text, encoding="utf-8")
    return path


def _exact(message: str) -> str:
    return f"^{re.escape(message)}$"


# ---------------------------------------------------------------- good files


def test_canonical_columns(tmp_path: Path) -> None:
    path = _write(
        tmp_path / "run.csv",
        "time_s,x_m,y_m,z_m\n10.0,0.0,0.0,0.0\n10.5,1.0,2.0,3.0\n11.0,2.0,4.0,6.0\n",
    )
    recording = read_csv(path)
    assert recording.names == ["run"]
    body = recording["run"]
    np.testing.assert_array_equal(body.t, [0.0, 0.5, 1.0])
    np.testing.assert_array_equal(body.position[:, 1], [0.0, 2.0, 4.0])
    assert body.start_ns == 10_000_000_000
    assert body.velocity is None
    assert body.acceleration is None
    assert body.orientation is None
    assert body.mass is None
    assert recording.metadata["source"] == str(path)
    assert recording.metadata["format"] == "csv"
    assert body.metadata["rows_sorted"] == 0
    assert body.metadata["duplicates_dropped"] == 0
    assert body.metadata["gaps"] == ()
    assert body.metadata["median_step_s"] == 0.5


@pytest.mark.parametrize(
    "header",
    ["t,x,y,z", "Time,X,Y,Z", " timestamp , x , y , z ", "TIME_S,X_M,Y_m,z_M"],
)
def test_aliases_are_case_insensitive(tmp_path: Path, header: str) -> None:
    path = _write(tmp_path / "a.csv", f"{header}\n0,1,2,3\n1,4,5,6\n")
    body = read_csv(path)["a"]
    np.testing.assert_array_equal(body.position, [[1, 2, 3], [4, 5, 6]])
    np.testing.assert_array_equal(body.t, [0.0, 1.0])


def test_extra_columns_are_ignored_and_listed(tmp_path: Path) -> None:
    path = _write(tmp_path / "a.csv", "t,note,x,y,z,speed\n0,start,1,2,3,9\n1,,4,5,6,9\n")
    recording = read_csv(path)
    assert recording.metadata["ignored_columns"] == ["note", "speed"]
    assert recording.metadata["columns"] == {"time_s": "t", "x_m": "x", "y_m": "y", "z_m": "z"}


def test_column_mapping_option(tmp_path: Path) -> None:
    path = _write(tmp_path / "enu.csv", "stamp,east,north,up,x\n0,1,2,3,99\n2,4,5,6,99\n")
    body = read_csv(path, columns={"time_s": "stamp", "x_m": "east", "y_m": "North", "z_m": "up"})[
        "enu"
    ]
    np.testing.assert_array_equal(body.position, [[1, 2, 3], [4, 5, 6]])
    np.testing.assert_array_equal(body.t, [0.0, 2.0])


def test_units_ms_and_mm_scale_positions_and_derivatives(tmp_path: Path) -> None:
    path = _write(
        tmp_path / "mm.csv",
        "t,x,y,z,vx,vy,vz,ax,ay,az\n"
        "0,1000,2000,-500,10,20,30,1,2,3\n"
        "250,1500,2000,-500,10,20,30,1,2,3\n",
    )
    body = read_csv(path, time_unit="ms", length_unit="mm")["mm"]
    np.testing.assert_array_equal(body.t, [0.0, 0.25])
    np.testing.assert_array_equal(body.position, [[1.0, 2.0, -0.5], [1.5, 2.0, -0.5]])
    assert body.velocity is not None
    assert body.acceleration is not None
    np.testing.assert_allclose(body.velocity[0], [0.01, 0.02, 0.03], rtol=1e-15)
    np.testing.assert_allclose(body.acceleration[1], [0.001, 0.002, 0.003], rtol=1e-15)


@pytest.mark.parametrize(
    ("unit", "values", "expected_t", "expected_start_ns"),
    [
        ("s", "1.5,2.0", [0.0, 0.5], 1_500_000_000),
        ("ms", "1500,2000", [0.0, 0.5], 1_500_000_000),
        ("us", "1500000.0,2000000.0", [0.0, 0.5], 1_500_000_000),
        ("ns", "1700000000123456789,1700000000623456789", [0.0, 0.5], 1_700_000_000_123_456_789),
    ],
)
def test_time_units(
    tmp_path: Path, unit: str, values: str, expected_t: list[float], expected_start_ns: int
) -> None:
    first, second = values.split(",")
    path = _write(tmp_path / "u.csv", f"timestamp,x,y,z\n{first},0,0,0\n{second},1,0,0\n")
    body = read_csv(path, time_unit=unit)["u"]
    np.testing.assert_array_equal(body.t, expected_t)
    assert body.start_ns == expected_start_ns


def test_integer_nanoseconds_keep_one_ns_steps(tmp_path: Path) -> None:
    rows = "".join(f"{1_700_000_000_000_000_000 + k},{k},0,0\n" for k in range(5))
    path = _write(tmp_path / "ns.csv", "timestamp,x,y,z\n" + rows)
    body = read_csv(path, time_unit="ns")["ns"]
    assert body.start_ns == 1_700_000_000_000_000_000
    np.testing.assert_array_equal(body.t, np.arange(5) / 1e9)


def test_velocity_acceleration_quaternion_and_mass(tmp_path: Path) -> None:
    path = _write(
        tmp_path / "ws.csv",
        "time_s,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps,ax_mps2,ay_mps2,az_mps2,qx,qy,qz,qw,mass_kg\n"
        "0.0,0,0,0,20,0,0,0,0.5,0,0,0,0,2,1568\n"
        "0.1,2,0,0,20,0.05,0,0,0.5,0,0,0,0.7071067811865476,0.7071067811865476,1568\n",
    )
    body = read_csv(path)["ws"]
    assert body.velocity is not None
    assert body.acceleration is not None
    assert body.orientation is not None
    np.testing.assert_array_equal(body.velocity, [[20, 0, 0], [20, 0.05, 0]])
    np.testing.assert_array_equal(body.acceleration[:, 1], [0.5, 0.5])
    # Scalar-last (x, y, z, w), normalised: (0, 0, 0, 2) is the identity.
    np.testing.assert_allclose(body.orientation[0], [0, 0, 0, 1], atol=0)
    np.testing.assert_allclose(body.orientation[1], [0, 0, np.sqrt(0.5), np.sqrt(0.5)], rtol=1e-15)
    assert body.mass == 1568.0


def test_body_column_gives_bodies_in_first_appearance_order(tmp_path: Path) -> None:
    path = _write(
        tmp_path / "bogie.csv",
        "body,t,x,y,z,mass\n"
        "rear,0.0,0,0,0,1500\n"
        "front,0.0,2.5,0,0,1600\n"
        "rear,0.1,1,0,0,1500\n"
        "front,0.1,3.5,0,0,1600\n"
        " rear ,0.2,2,0,0,1500\n",
    )
    recording = read_csv(path)
    assert recording.names == ["rear", "front"]
    np.testing.assert_array_equal(recording["rear"].position[:, 0], [0, 1, 2])
    np.testing.assert_array_equal(recording["front"].position[:, 0], [2.5, 3.5])
    assert recording["rear"].mass == 1500.0
    assert recording["front"].mass == 1600.0


def test_numeric_body_names_stay_text(tmp_path: Path) -> None:
    path = _write(tmp_path / "n.csv", "body,t,x,y,z\n1,0,0,0,0\n1,1,1,0,0\n2,0,0,0,0\n2,1,1,0,0\n")
    assert read_csv(path).names == ["1", "2"]


def test_body_option_names_a_single_body(tmp_path: Path) -> None:
    path = _write(tmp_path / "a.csv", "t,x,y,z\n0,0,0,0\n1,1,0,0\n")
    assert read_csv(path, body="wheelset_1").names == ["wheelset_1"]


def test_body_option_selects_from_body_column(tmp_path: Path) -> None:
    path = _write(tmp_path / "a.csv", "body,t,x,y,z\na,0,0,0,0\nb,0,5,0,0\na,1,1,0,0\nb,1,6,0,0\n")
    recording = read_csv(path, body="b")
    assert recording.names == ["b"]
    np.testing.assert_array_equal(recording["b"].position[:, 0], [5, 6])
    with pytest.raises(UsageError, match=_exact(f"{path}: no body 'c'; bodies are a, b")):
        read_csv(path, body="c")


def test_whitespace_separated_txt(tmp_path: Path) -> None:
    path = _write(tmp_path / "log.txt", "t   x  y  z\n0.0 1.0 2.0 3.0\n\n0.5\t4.0  5.0 6.0\n")
    body = ingest.load(path)["log"]
    np.testing.assert_array_equal(body.position, [[1, 2, 3], [4, 5, 6]])


@pytest.mark.parametrize("sep", [";", "\t"])
def test_other_separators(tmp_path: Path, sep: str) -> None:
    path = _write(tmp_path / "s.csv", sep.join("txyz") + "\n" + sep.join("0123") + "\n")
    path.write_text(path.read_text() + sep.join("1456") + "\n")
    np.testing.assert_array_equal(read_csv(path)["s"].position, [[1, 2, 3], [4, 5, 6]])


def test_utf8_bom_header(tmp_path: Path) -> None:
    path = tmp_path / "bom.csv"
    path.write_bytes(b"\xef\xbb\xbftime_s,x_m,y_m,z_m\n0,0,0,0\n1,1,1,1\n")
    assert len(read_csv(path)["bom"]) == 2


def test_unsorted_rows_are_sorted_with_warning(tmp_path: Path) -> None:
    path = _write(tmp_path / "u.csv", "t,x,y,z\n0,0,0,0\n2,2,0,0\n1,1,0,0\n3,3,0,0\n")
    with pytest.warns(
        DataWarning, match=_exact(f"{path}: 1 rows were out of time order and were sorted")
    ):
        body = read_csv(path)["u"]
    np.testing.assert_array_equal(body.position[:, 0], [0, 1, 2, 3])
    assert body.metadata["rows_sorted"] == 1


def test_identical_duplicate_rows_are_dropped(tmp_path: Path) -> None:
    path = _write(tmp_path / "d.csv", "t,x,y,z\n0,0,0,0\n1,1,0,0\n1,1,0,0\n2,2,0,0\n")
    with pytest.warns(DataWarning, match="1 rows repeated an earlier time stamp"):
        body = read_csv(path)["d"]
    assert len(body) == 3
    assert body.metadata["duplicates_dropped"] == 1


def test_conflicting_duplicate_names_lines_of_the_body(tmp_path: Path) -> None:
    path = _write(
        tmp_path / "d.csv",
        "body,t,x,y,z\na,0,0,0,0\nb,0,0,0,0\n\na,0.41,1,0,0\nb,1,0,0,0\na,0.41,1.5,0,0\n",
    )
    message = (
        f'{path}: body "a": line 5 and line 7 share t = 0.41 s but their position values differ'
    )
    with pytest.raises(DataError, match=_exact(message)):
        read_csv(path)


def test_time_gap_is_reported(tmp_path: Path) -> None:
    rows = "".join(f"{k * 0.1!r},{k},0,0\n" for k in range(10)) + "30.0,10,0,0\n"
    path = _write(tmp_path / "g.csv", "t,x,y,z\n" + rows)
    with pytest.warns(DataWarning, match="1 time gaps"):
        body = read_csv(path)["g"]
    assert body.metadata["gaps"] == (pytest.approx((0.9, 29.1)),)


# ---------------------------------------------------------------- bad files


@pytest.mark.parametrize(
    ("text", "problem"),
    [
        ("t,x,y_m,z\n0,0,0,0\n1,1,abc,0\n", 'line 3, column "y_m": "abc" is not a number'),
        ("t,x,y_m,z\n0,0,0,0\n1,1,,0\n", 'line 3, column "y_m" is empty'),
        ("t,x,y_m,z\n0,0,0,0\n1,1,NaN,0\n", 'line 3, column "y_m": "NaN" is not a finite number'),
        ("t,x,y_m,z\n0,0,0,0\n1,1,inf,0\n", 'line 3, column "y_m": "inf" is not a finite number'),
        ("t,x,y,z\n0,0,0,0\n1,1,0\n", 'line 3, column "z" is empty'),
        ("t,x,y,z\n0,0,0,0\n\n\n1,1,2,3\n2,x2,0,0\n", 'line 6, column "x": "x2" is not a number'),
        ("t,x,y,z\n0,0,0,0\n1.5s,1,2,3\n", 'line 3, column "t": "1.5s" is not a number'),
        ("t,x,y,z\n0,0,0,0\n1,true,2,3\n", 'line 3, column "x": "true" is not a number'),
        ('t,x,y,z\n0,0,0,0\n1,"1,5",2,3\n', 'line 3, column "x": "1,5" is not a number'),
        ('t,x,y,z\n0,0,0,0\n\n1,"1,0,0\n2,2,0,0\n', "line 4: a quoted field is never closed"),
        ("t;x;y;z\n0;0;0;0\n1;1;2;?\n", 'line 3, column "z": "?" is not a number'),
        ("t x y z\n0 0 0 0\n\n1 1 2 ?\n", 'line 4, column "z": "?" is not a number'),
    ],
)
def test_bad_cell_names_file_line_and_column(tmp_path: Path, text: str, problem: str) -> None:
    path = _write(tmp_path / "data.csv", text)
    with pytest.raises(DataError, match=_exact(f"{path}: {problem}")):
        read_csv(path)


def test_fields_beyond_the_header_are_ignored(tmp_path: Path) -> None:
    path = _write(tmp_path / "data.csv", "t,x,y,z\n0,0,0,0,\n1,1,2,3,7\n")
    np.testing.assert_array_equal(read_csv(path)["data"].position, [[0, 0, 0], [1, 2, 3]])


def test_first_bad_cell_in_file_order_is_reported(tmp_path: Path) -> None:
    rows = ["0,0,0,0"] * 20
    rows[15] = "15,0,,0"
    rows[16] = "16,,0,0"
    rows[12] = "12,0,0,abc"
    path = _write(tmp_path / "data.csv", "time_s,x_m,y_m,z_m\n" + "\n".join(rows) + "\n")
    with pytest.raises(
        DataError, match=_exact(f'{path}: line 14, column "z_m": "abc" is not a number')
    ):
        read_csv(path)
    rows[12] = "12,0,0,0"
    path.write_text("time_s,x_m,y_m,z_m\n" + "\n".join(rows) + "\n")
    with pytest.raises(DataError, match=_exact(f'{path}: line 17, column "y_m" is empty')):
        read_csv(path)


def test_bad_cell_deep_in_a_large_file(tmp_path: Path) -> None:
    rows = [f"{k},{k},0,0" for k in range(300_000)]
    rows[299_990] = "299990,1,2,x9"
    path = _write(tmp_path / "big.csv", "t,x,y,z\n" + "\n".join(rows) + "\n")
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        with pytest.raises(
            DataError, match=_exact(f'{path}: line 299992, column "z": "x9" is not a number')
        ):
            read_csv(path)
    assert caught == []


def test_missing_column(tmp_path: Path) -> None:
    path = _write(tmp_path / "data.csv", "t,x,z\n0,0,0\n1,1,1\n")
    message = f'{path}: no y_m column (accepted names: "y_m", "y"); columns are: t, x, z'
    with pytest.raises(DataError, match=_exact(message)):
        read_csv(path)


def test_missing_mapped_column(tmp_path: Path) -> None:
    path = _write(tmp_path / "data.csv", "t,x,y,z\n0,0,0,0\n1,1,1,1\n")
    message = f'{path}: no column "east" (given for x_m in columns); columns are: t, x, y, z'
    with pytest.raises(DataError, match=_exact(message)):
        read_csv(path, columns={"x_m": "east"})


def test_ambiguous_alias(tmp_path: Path) -> None:
    path = _write(tmp_path / "data.csv", "t,time,x,y,z\n0,0,0,0,0\n1,1,1,1,1\n")
    message = (
        f'{path}: columns "t" and "time" could both be time_s; '
        'choose one with columns={"time_s": ...}'
    )
    with pytest.raises(DataError, match=_exact(message)):
        read_csv(path)
    assert len(read_csv(path, columns={"time_s": "time"})["data"]) == 2


@pytest.mark.parametrize(
    ("extra", "present", "missing", "group"),
    [
        ("vx,vy", "vx_mps, vy_mps", "vz_mps", "vx_mps, vy_mps, vz_mps"),
        ("ax_mps2", "ax_mps2", "ay_mps2", "ax_mps2, ay_mps2, az_mps2"),
        ("qx,qy,qw", "qx, qy, qw", "qz", "qx, qy, qz, qw"),
    ],
)
def test_partial_triple_names_missing_column(
    tmp_path: Path, extra: str, present: str, missing: str, group: str
) -> None:
    width = extra.count(",") + 1
    zeros = ",".join(["0"] * width)
    path = _write(tmp_path / "data.csv", f"t,x,y,z,{extra}\n0,0,0,0,{zeros}\n1,1,1,1,{zeros}\n")
    message = f"{path}: has {present} but no {missing} column; give all of {group} or none"
    with pytest.raises(DataError, match=_exact(message)):
        read_csv(path)


def test_differing_mass_names_lines(tmp_path: Path) -> None:
    path = _write(
        tmp_path / "data.csv",
        "body,t,x,y,z,mass_kg\na,0,0,0,0,1200\nb,0,0,0,0,900\na,1,1,0,0,1200\na,2,2,0,0,1250\n",
    )
    message = (
        f'{path}: column "mass_kg" must be constant per body but is 1200 on line 2 '
        "and 1250 on line 5"
    )
    with pytest.raises(DataError, match=_exact(message)):
        read_csv(path)


def test_non_positive_mass(tmp_path: Path) -> None:
    path = _write(tmp_path / "data.csv", "t,x,y,z,mass\n0,0,0,0,0\n1,1,0,0,0\n")
    with pytest.raises(DataError, match=_exact(f"{path}: mass_kg must be positive, got 0.0")):
        read_csv(path)


def test_zero_quaternion_names_line(tmp_path: Path) -> None:
    path = _write(tmp_path / "data.csv", "t,x,y,z,qx,qy,qz,qw\n0,0,0,0,0,0,0,1\n1,1,0,0,0,0,0,0\n")
    with pytest.raises(
        DataError, match=_exact(f"{path}: line 3: quaternion qx, qy, qz, qw is zero")
    ):
        read_csv(path)


def test_empty_body_cell(tmp_path: Path) -> None:
    path = _write(tmp_path / "data.csv", "body,t,x,y,z\na,0,0,0,0\n,1,1,0,0\na,1,1,0,0\n")
    with pytest.raises(DataError, match=_exact(f'{path}: line 3, column "body" is empty')):
        read_csv(path)


def test_body_with_one_row(tmp_path: Path) -> None:
    path = _write(tmp_path / "data.csv", "body,t,x,y,z\na,0,0,0,0\nb,0,0,0,0\na,1,1,0,0\n")
    with pytest.raises(
        DataError, match=_exact(f'{path}: body "b": only 1 data row; need at least 2')
    ):
        read_csv(path)


@pytest.mark.parametrize(
    ("text", "problem"),
    [
        ("", "the file is empty"),
        ("\n\n  \n", "the file is empty"),
        ("t,x,y,z\n", "no data rows after the header; need at least 2"),
        ("t,x,y,z\n0,1,2,3\n", "only 1 data row after the header; need at least 2"),
        ("t,x,y,z\n1,0,0,0\n1,0,0,0\n", "fewer than 2 distinct time stamps"),
    ],
)
def test_too_little_data(tmp_path: Path, text: str, problem: str) -> None:
    path = _write(tmp_path / "data.csv", text)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", DataWarning)
        with pytest.raises(DataError, match=_exact(f"{path}: {problem}")):
            read_csv(path)


def test_not_utf8(tmp_path: Path) -> None:
    path = tmp_path / "data.csv"
    path.write_bytes(b"t,x,y,z\n0,0,0,0\n1,\xff\xfe,0,0\n")
    with pytest.raises(DataError, match=_exact(f"{path}: not a UTF-8 text file")):
        read_csv(path)


def test_start_ns_must_be_whole_and_constant(tmp_path: Path) -> None:
    path = _write(tmp_path / "data.csv", "t,x,y,z,start_ns\n0,0,0,0,1.5\n1,1,0,0,1.5\n")
    with pytest.raises(
        DataError, match=_exact(f'{path}: column "start_ns" must hold whole nanoseconds')
    ):
        read_csv(path)
    path.write_text("t,x,y,z,start_ns\n0,0,0,0,5\n1,1,0,0,6\n")
    message = (
        f'{path}: column "start_ns" must be constant per body but is 5 on line 2 and 6 on line 3'
    )
    with pytest.raises(DataError, match=_exact(message)):
        read_csv(path)


# ---------------------------------------------------------------- options


@pytest.mark.parametrize(
    ("options", "message"),
    [
        (
            {"units": "ms"},
            "read_csv: unknown option 'units'; options are body, columns, length_unit, time_unit",
        ),
        ({"time_unit": "sec"}, "read_csv: unknown time_unit 'sec'; use one of s, ms, us, ns"),
        ({"length_unit": "cm"}, "read_csv: unknown length_unit 'cm'; use one of m, mm"),
        ({"body": ""}, "read_csv: body must be a non-empty name, got ''"),
        (
            {"columns": {"east": "x"}},
            "read_csv: unknown column key 'east' in columns; use one of "
            "time_s, x_m, y_m, z_m, vx_mps, vy_mps, vz_mps, ax_mps2, ay_mps2, az_mps2, "
            "qx, qy, qz, qw, mass_kg, body, start_ns",
        ),
        (
            {"columns": ["x"]},
            "read_csv: columns must map canonical names to column names (strings)",
        ),
    ],
)
def test_bad_options(tmp_path: Path, options: dict[str, object], message: str) -> None:
    path = _write(tmp_path / "data.csv", "t,x,y,z\n0,0,0,0\n1,1,1,1\n")
    with pytest.raises(UsageError, match=_exact(message)):
        ingest.load(path, **options)


# ---------------------------------------------------------------- round trip


def _recording() -> Recording:
    rng = np.random.default_rng(3)
    n = 500
    t = np.cumsum(rng.uniform(0.009, 0.011, n))
    t -= t[0]
    heading = rng.uniform(0, 2 * np.pi, n)
    quaternion = np.column_stack(
        [np.zeros(n), np.zeros(n), np.sin(heading / 2), np.cos(heading / 2)]
    )
    front = Trajectory(
        "front",
        t,
        rng.normal(size=(n, 3)) * [1e3, 1e2, 1e-3],
        velocity=rng.normal(size=(n, 3)),
        acceleration=rng.normal(size=(n, 3)),
        orientation=quaternion,
        mass=1568.25,
        start_ns=1_700_000_000_123_456_789,
    )
    rear = Trajectory(
        "rear wheelset",
        t[:300] * 1.000001,
        rng.normal(size=(300, 3)),
        velocity=rng.normal(size=(300, 3)),
        acceleration=rng.normal(size=(300, 3)),
        orientation=quaternion[:300],
        mass=1600.0,
        start_ns=1_700_000_000_623_456_789,
    )
    return Recording.of(front, rear)


def test_round_trip_is_bit_identical(tmp_path: Path) -> None:
    original = _recording()
    path = tmp_path / "out.csv"
    write_csv(original, path)
    first = ingest.load(path)
    assert first.names == ["front", "rear wheelset"]
    for name in original.names:
        want, got = original[name], first[name]
        assert got.t.tobytes() == want.t.tobytes()
        assert got.position.tobytes() == want.position.tobytes()
        assert got.velocity is not None
        assert want.velocity is not None
        assert got.velocity.tobytes() == want.velocity.tobytes()
        assert got.acceleration is not None
        assert want.acceleration is not None
        assert got.acceleration.tobytes() == want.acceleration.tobytes()
        assert got.orientation is not None
        assert want.orientation is not None
        np.testing.assert_allclose(got.orientation, want.orientation, rtol=0, atol=1e-15)
        assert got.mass == want.mass
        assert got.start_ns == want.start_ns
    second_path = tmp_path / "again.csv"
    write_csv(first, second_path)
    second = ingest.load(second_path)
    for name in original.names:
        assert second[name].t.tobytes() == original[name].t.tobytes()
        assert second[name].position.tobytes() == original[name].position.tobytes()
    assert second_path.read_bytes() == path.read_bytes()


def test_written_layout(tmp_path: Path) -> None:
    body = Trajectory("solo", [0.0, 0.1, 0.30000000000000004], np.eye(3), start_ns=42)
    path = tmp_path / "solo.csv"
    write_csv(Recording.of(body), path)
    assert path.read_text().splitlines() == [
        "body,time_s,x_m,y_m,z_m,start_ns",
        "solo,0.0,1.0,0.0,0.0,42",
        "solo,0.1,0.0,1.0,0.0,42",
        "solo,0.30000000000000004,0.0,0.0,1.0,42",
    ]
    frame = pd.read_csv(path)
    assert frame["time_s"].iloc[2] == 0.30000000000000004


def test_write_refuses_bodies_with_different_fields(tmp_path: Path) -> None:
    a = Trajectory("a", [0.0, 1.0], np.zeros((2, 3)), velocity=np.zeros((2, 3)))
    b = Trajectory("b", [0.0, 1.0], np.zeros((2, 3)))
    path = tmp_path / "out.csv"
    message = (
        f"cannot write {path}: body 'a' has velocity but 'b' has none; "
        "a CSV has the same columns for every body"
    )
    with pytest.raises(DataError, match=_exact(message)):
        write_csv(Recording.of(a, b), path)
    assert not path.exists()


def test_write_into_missing_directory(tmp_path: Path) -> None:
    body = Trajectory("a", [0.0, 1.0], np.zeros((2, 3)))
    with pytest.raises(UsageError, match="does not exist"):
        write_csv(Recording.of(body), tmp_path / "missing" / "out.csv")


def test_reading_leaves_input_bytes_unchanged(tmp_path: Path) -> None:
    text = "body,T,X,Y,Z,mass\nb,2,1,0,0,5\nb,1,0,0,0,5\nb,1,0,0,0,5\nb,3,2,0,0,5\n"
    path = _write(tmp_path / "in.csv", text)
    before = path.read_bytes()
    mtime = path.stat().st_mtime_ns
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", DataWarning)
        read_csv(path, length_unit="mm")
    bad = _write(tmp_path / "bad.csv", "t,x,y,z\n0,0,0,0\n1,oops,0,0\n")
    bad_before = bad.read_bytes()
    with pytest.raises(DataError):
        read_csv(bad)
    assert path.read_bytes() == before
    assert path.stat().st_mtime_ns == mtime
    assert bad.read_bytes() == bad_before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["bad.csv", "in.csv"]


def test_integer_nanosecond_stamps_are_detected_and_said(tmp_path: Path) -> None:
    path = tmp_path / "stamps.csv"
    stamps = 1_700_000_000_000_000_000 + np.arange(50, dtype=np.int64) * 10_000_000
    pd.DataFrame({"stamp": stamps, "x": np.arange(50) * 0.1, "y": 0.0, "z": 0.0}).to_csv(
        path, index=False
    )
    with pytest.warns(DataWarning, match=r'integer time column "stamp" .* read as nanoseconds'):
        body = read_csv(path, columns={"time": "stamp"})["stamps"]
    assert body.start_ns == int(stamps[0])
    assert body.t[-1] == pytest.approx(0.49, abs=1e-12)
    # A stated unit is used as given, without a warning.
    seconds = read_csv(path, columns={"time_s": "stamp"}, time_unit="ns")["stamps"]
    assert seconds.t[-1] == pytest.approx(0.49, abs=1e-12)


def test_a_field_over_the_csv_modules_limit_is_one_line(tmp_path: Path) -> None:
    path = tmp_path / "long.csv"
    path.write_text(
        "time_s,x_m,y_m,z_m\n0,0,0,0\n1,1,0,0\n2," + "1" * 200_000 + ",0,0\n3,abc,0,0\n"
    )
    with pytest.raises(DataError, match=r"long.csv: line 4: field larger than field limit"):
        read_csv(path)


def test_integer_times_beyond_int64_nanoseconds_are_refused(tmp_path: Path) -> None:
    path = tmp_path / "wrap.csv"
    rows = ["-9223372036854775808,0,0,0", *(f"{i * 10**7},{i * 0.1},0,0" for i in range(1, 50))]
    path.write_text("time_s,x_m,y_m,z_m\n" + "\n".join(rows) + "\n")
    with pytest.raises(DataError, match=r"wrap.csv: time values -9223372036854775808 … "):
        read_csv(path, time_unit="ns")


def test_huge_integers_and_control_characters_give_short_printable_errors(tmp_path: Path) -> None:
    huge = tmp_path / "huge.csv"
    huge.write_text("time_s,x_m,y_m,z_m\n0,0,0,0\n1,1," + "9" * 400 + ",0\n2,2,0,0\n")
    with pytest.raises(DataError, match=r'huge.csv: line 3, column "y_m": "9{20,}…" is not a'):
        read_csv(huge)
    control = tmp_path / "control.csv"
    control.write_text("time_s,x_m,y_m,z_m\n0,0,0,0\n1,\x1b[2J\x00" + "x" * 500 + ",0,0\n")
    with pytest.raises(DataError) as caught:
        read_csv(control)
    message = str(caught.value)
    assert "\x1b" not in message
    assert "\x00" not in message
    assert "\\x1b[2J\\x00" in message
    assert len(message) < 200
    header = tmp_path / "header.csv"
    header.write_text(
        ",".join(f"\x00col{i}" for i in range(100)) + "\n" + ",".join("1" * 100) + "\n"
    )
    with pytest.raises(DataError, match=r"columns are: \\x00col0, .*\(80 more\)$") as caught:
        read_csv(header)
    assert "\x00" not in str(caught.value)


def test_body_names_from_the_file_are_quoted_printable(tmp_path: Path) -> None:
    path = tmp_path / "bodies.csv"
    path.write_text("body,time_s,x_m,y_m,z_m\n\x1b[2Jred,0,0,0,0\nok,0,0,0,0\nok,1,1,0,0\n")
    with pytest.raises(DataError) as caught:
        read_csv(path)
    message = str(caught.value)
    assert 'body "\\x1b[2Jred": only 1 data row' in message
    assert "\x1b" not in message
