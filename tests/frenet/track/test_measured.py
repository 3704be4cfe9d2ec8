"""Measured centreline: spline fit of a surveyed track, smoothing, CSV reading."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from frenet.errors import DataError
from frenet.track import MeasuredTrack, Track, load_track, project, track_relative


@pytest.fixture(scope="module")
def survey(seed: Track) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """seed-300m sampled every 0.5 m: s, centreline positions, signed cant."""
    s = np.linspace(0.0, 300.0, 601)
    state = seed.evaluate(s)
    return s, state.position, state.superelevation_m


@pytest.fixture(scope="module")
def survey_track(survey) -> MeasuredTrack:
    """The survey fitted with cross-validated smoothing."""
    s, position, cant = survey
    # A survey of seed-300m, its cant measured in the seed's convention (tan φ_t = h/G).
    return MeasuredTrack(
        position, s, cant, name="survey", cant_reference_m=1.435, cant_rule="tangent"
    )


def test_exact_survey_reproduces_the_design(seed: Track, survey_track, away_from_joints) -> None:
    measured = survey_track
    assert measured.length == 300.0
    assert measured.section_labels == ("0:measured",)
    fine = np.linspace(0.0, 300.0, 3001)
    clear = away_from_joints(fine, 1.0)
    design, fitted = seed.evaluate(fine), measured.evaluate(fine)
    assert np.abs(fitted.position - design.position).max() < 2e-4
    assert np.abs(fitted.position - design.position)[clear].max() < 1e-6
    # Curvature to 2 % of the curve's 1/582 m⁻¹, away from the spiral ends where κ' jumps.
    assert np.abs(fitted.curvature_1pm - design.curvature_1pm)[clear].max() < 0.02 / 582
    np.testing.assert_allclose(fitted.bank_rad[clear], design.bank_rad[clear], atol=1e-5)
    # The spline rounds the z kinks at the joints; its ringing decays over a few samples.
    np.testing.assert_allclose(fitted.tangent[clear], design.tangent[clear], atol=1e-5)
    frame = np.stack([fitted.tangent, fitted.lateral, fitted.up], axis=2)
    np.testing.assert_allclose(np.linalg.det(frame), 1.0, atol=1e-12)
    assert set(fitted.label) == {"0:measured"}


def test_projection_on_a_measured_track_matches_the_design(seed: Track, survey_track) -> None:
    measured = survey_track
    rng = np.random.default_rng(11)
    chainage = rng.uniform(1.0, 299.0, 5000)
    state = seed.evaluate(chainage)
    points = state.position + 0.3 * state.lateral + 0.457 * state.up
    on_design, on_survey = project(seed, points), measured.project(points)
    np.testing.assert_allclose(on_survey.s_track_m, on_design.s_track_m, atol=2e-3)
    np.testing.assert_allclose(on_survey.lateral_offset_m, 0.3, atol=1e-3)
    np.testing.assert_allclose(on_survey.vertical_offset_m, 0.457, atol=1e-3)
    columns = track_relative(measured, points, 15.0 * state.tangent)
    np.testing.assert_allclose(columns["r_s1"], 1.0, atol=1e-5)


def test_smoothing_wavelength_is_the_half_power_wavelength() -> None:
    s = np.arange(0.0, 400.0, 0.25)
    wavelength = 10.0
    lateral = 0.01 * np.sin(2 * np.pi * s / wavelength)
    position = np.column_stack([s, lateral, np.zeros(len(s))])
    track = MeasuredTrack(position, s, smoothing_wavelength_m=wavelength)
    middle = np.linspace(100.0, 300.0, 2001)
    amplitude = np.abs(track.evaluate(middle).position[:, 1]).max()
    assert amplitude == pytest.approx(0.005, rel=0.05)
    long_waves = MeasuredTrack(position, s, smoothing_wavelength_m=wavelength / 4)
    assert np.abs(long_waves.evaluate(middle).position[:, 1]).max() == pytest.approx(0.01, rel=0.01)


def test_cross_validation_removes_survey_noise(seed: Track) -> None:
    s = np.linspace(0.0, 300.0, 601)
    state = seed.evaluate(s)
    rng = np.random.default_rng(5)
    noisy = state.position + rng.normal(0.0, 0.003, state.position.shape)
    track = MeasuredTrack(noisy, s, state.superelevation_m)
    error = track.evaluate(s).position - state.position
    assert np.sqrt(np.mean(error**2)) < 0.0015  # half the 3 mm noise
    kappa = track.evaluate(np.linspace(100.0, 170.0, 71)).curvature_1pm
    np.testing.assert_allclose(kappa, 1 / 582.0, rtol=0.25)


def test_chainage_defaults_to_chord_length_and_starts_at_zero() -> None:
    t = np.linspace(0.0, 1.0, 50)
    position = np.column_stack([30.0 * t, np.zeros(50), 0.5 * t])
    track = MeasuredTrack(position)
    assert track.length == pytest.approx(np.hypot(30.0, 0.5), rel=1e-12)
    shifted = MeasuredTrack(position, 1000.0 + 30.0 * t)
    assert shifted.length == pytest.approx(30.0, rel=1e-12)
    state = shifted.evaluate([0.0, 30.0])
    np.testing.assert_allclose(state.position, [[0.0, 0.0, 0.0], [30.0, 0.0, 0.5]], atol=1e-9)
    np.testing.assert_allclose(state.curvature_1pm, 0.0, atol=1e-12)
    np.testing.assert_allclose(state.bank_rad, 0.0)


def test_csv_centreline(tmp_path: Path, survey) -> None:
    s, position, cant = (column[::4] for column in survey)
    path = tmp_path / "survey.csv"
    lines = ["# surveyed 2024", "S_m,X,Y,Z,cant_m,quality"]
    rows = np.column_stack([s, position, cant]).tolist()
    lines += [",".join(repr(value) for value in row) + ",good" for row in rows]
    path.write_text("\n".join(lines) + "\n\n")
    from_csv = load_track(path)
    assert isinstance(from_csv, MeasuredTrack)
    assert from_csv.name == "survey"
    direct = MeasuredTrack(position, s, cant, name="survey")
    assert from_csv.to_dict() == direct.to_dict()
    probe = np.linspace(0.0, 300.0, 99)
    np.testing.assert_array_equal(
        from_csv.evaluate(probe).position, direct.evaluate(probe).position
    )


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("s,x,y\n0,0,0\n", "missing column 'z' (header: s, x, y)"),
        ("x,y,z\n0,0,0\n1,abc,0\n", "line 3, column 'y': 'abc' is not a number"),
        ("x,y,z\n0,0,0\n1,0\n", "line 3: missing value for column 'z'"),
        (
            "s,x,y,z\n0,0,0,0\n1,1,0,0\n1,2,0,0\n",
            "line 4, column 's': s = 1.0 m does not increase (previous 1.0 m)",
        ),
        ("x,x_m,y,z\n", "more than one x column (x, x_m)"),
        ("", "empty centreline CSV (needs a header row s, x, y, z[, cant])"),
        (
            "x,y,z\n0,0,0\n1,0,0\n",
            "track 'bad': centreline must have shape (N, 3) with N >= 5, got (2, 3)",
        ),
        # Header cells and values are quoted short and printable.
        (
            "s_m,x_m,y_m,\x00,cant_m\n0.0,\n",
            "missing column 'z' (header: s_m, x_m, y_m, '\\x00', cant_m)",
        ),
        (
            ",".join(f"c{index}" for index in range(20)) + ",x,y\n",
            "missing column 'z' (header: c0, c1, c2, c3, c4, c5, c6, c7, …)",
        ),
        ("x,y,z\n0,0,0\n1,\x1b[2J,0\n", "line 3, column 'y': '\\x1b[2J' is not a number"),
        # Coordinates, chainages and the length are bounded.
        (
            "s,x,y,z\n0,0,0,0\n5,5,0,0\n10,10,0,0\n15,15,0,0\n18446744073709551616,20,0,0\n",
            "track 'bad': s holds a value beyond ±1e+08 m (first at sample 4)",
        ),
        (
            "x,y,z\n0,0,0\n5,0,0\n10,-1e308,0\n15,0,0\n20,0,0\n",
            "track 'bad': position holds a value beyond ±1e+08 m (first at sample 2)",
        ),
        (
            "s,x,y,z\n0,0,0,0\n5,5,0,0\n10,10,0,0\n15,15,0,0\n2e6,20,0,0\n",
            "track 'bad': s: the centreline is 2e+06 m long, more than the limit of 1e+06 m "
            "(1000 km)",
        ),
    ],
)
def test_csv_errors_name_the_line_and_column(tmp_path: Path, text: str, message: str) -> None:
    path = tmp_path / "bad.csv"
    path.write_text(text)
    with pytest.raises(DataError) as caught:
        MeasuredTrack.from_csv(path)
    assert str(caught.value) == f"{path}: {message}"


def test_invalid_arrays_are_refused() -> None:
    position = np.zeros((6, 3))
    position[:, 0] = np.arange(6)
    with pytest.raises(DataError, match=r"cant must have shape \(6,\)"):
        MeasuredTrack(position, cant_m=np.zeros(5))
    position[4, 2] = np.nan
    with pytest.raises(DataError, match="position holds NaN or inf \\(first at sample 4\\)"):
        MeasuredTrack(position)
    with pytest.raises(DataError, match="outside the track"):
        MeasuredTrack(np.column_stack([np.arange(6.0), np.zeros(6), np.zeros(6)])).evaluate([5.5])
    line = np.column_stack([np.arange(6.0), np.zeros(6), np.zeros(6)])
    with pytest.raises(DataError, match="gauge_m: must be at most 3 m"):
        MeasuredTrack(line, gauge_m=4.0)
    with pytest.raises(DataError, match=r"smoothing_wavelength_m: must be at most 1e\+06 m"):
        MeasuredTrack(line, smoothing_wavelength_m=1e7)


def test_spline_failures_are_data_errors() -> None:
    # Chainages packed into 4e-300 m, then a 1e5 m jump: scipy's fit fails.
    s = np.array([0.0, 1e-300, 2e-300, 3e-300, 4e-300, 1e5])
    position = np.column_stack([np.arange(6.0), np.zeros(6), np.zeros(6)])
    with pytest.raises(DataError, match=r"^track 'gap': x: cannot fit the smoothing spline \("):
        MeasuredTrack(position, s, name="gap")
    with pytest.raises(
        DataError, match=r"smoothing_wavelength_m: 1000000\.0 m is too long for the"
    ):
        MeasuredTrack(position, s, smoothing_wavelength_m=1e6)
    spread = np.array([0.0, 1e-12, 2e-12, 3e-12, 1e5, 1e6])
    with pytest.raises(DataError, match="cannot fit the smoothing spline"):
        MeasuredTrack(position, spread, name="gap")
