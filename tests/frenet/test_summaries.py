"""Summaries of the track-relative analysis on synthetic frames with known answers."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pandas as pd
import pytest
from inspection_data import seed_results

from frenet.errors import DataError, DataWarning, UsageError
from frenet.summaries import (
    ALL_SECTIONS,
    BOGIE_COLUMNS,
    CENTRIFUGAL_GAP_COLUMNS,
    DEFAULT_FLANGE_THRESHOLD_M,
    FLANGE_COLUMNS,
    HUNTING_COLUMNS,
    SECTION_COLUMNS,
    SECTION_TABLE_COLUMNS,
    Klingel,
    bogie_centrifugal_sum,
    centrifugal_gap,
    flange_contact_time,
    hunting_summary,
    klingel_wavelength_m,
    section_summary,
    section_table,
    track_summaries,
)
from frenet.track import get_track, track_forces, track_relative

MASS = 1568.0  # seed concept wheelset, kg
SPEED = 15.0  # m/s
SEED_KLINGEL = Klingel(rolling_radius_m=0.457, contact_half_distance_m=0.75, conicity=0.05)


def _hunting_frame(
    cycles: float, wavelength: float, amplitude: float, phase: float, samples: int = 4000
) -> pd.DataFrame:
    """A body running along x at SPEED with y = Y sin(2πs/L + phase) + 1 mm on a tangent.

    The Frenet force is analytic: ṡ² = V²(1 + y'²), κ = |y''|/(1 + y'²)^1.5, so
    m ṡ²κ = m V² |y''| / √(1 + y'²), whose peak at a crest is m V² Y k² = m ω² Y.
    """
    k = 2.0 * math.pi / wavelength
    s = np.linspace(0.0, cycles * wavelength, samples)
    y = amplitude * np.sin(k * s + phase) + 0.001
    slope = amplitude * k * np.cos(k * s + phase)
    bend = amplitude * k * k * np.abs(np.sin(k * s + phase))
    return pd.DataFrame(
        {
            "time_s": s / SPEED,
            "s_track_m": s,
            "lateral_offset_m": y,
            "section": "0:tangent",
            "forward_speed_mps": SPEED,
            "centrifugal_force_N": MASS * SPEED**2 * bend / np.sqrt(1.0 + slope**2),
        }
    )


@pytest.mark.parametrize(("cycles", "phase"), [(2.0, 0.0), (2.0, 1.1), (2.37, -2.0), (5.5, 0.4)])
def test_hunting_wavelength_and_amplitude_of_a_sinusoid(cycles: float, phase: float) -> None:
    wavelength, amplitude = 16.45, 0.004
    frame = _hunting_frame(cycles, wavelength, amplitude, phase)
    table = hunting_summary({"wheelset": frame})
    assert list(table.columns) == list(HUNTING_COLUMNS)
    row = table.iloc[0]
    assert row["section"] == "0:tangent"
    assert row["samples"] == len(frame)
    assert row["wavelength_m"] == pytest.approx(wavelength, rel=1e-4)
    assert row["amplitude_m"] == pytest.approx(amplitude, rel=1e-4)
    assert row["frequency_Hz"] == pytest.approx(SPEED / wavelength, rel=1e-4)
    assert row["cycles"] == pytest.approx(cycles, rel=1e-4)
    assert row["distance_m"] == pytest.approx(cycles * wavelength, rel=1e-12)
    # Sampled peak of |1 mm + Y sin|: within the sampling of a crest.
    assert row["lateral_offset_peak_m"] == pytest.approx(amplitude + 0.001, rel=1e-3)
    assert math.isnan(row["klingel_wavelength_m"])
    assert math.isnan(row["centrifugal_estimate_N"])  # no mass given


def test_hunting_on_decreasing_chainage_and_only_on_tangents() -> None:
    frame = _hunting_frame(3.0, 12.0, 0.003, 0.5)
    # Running the other way: the chainage decreases while time increases.
    for column in ("s_track_m", "lateral_offset_m"):
        frame[column] = frame[column].to_numpy()[::-1]
    frame.loc[frame.index[:200], "section"] = "1:curve"
    table = hunting_summary({"a": frame})
    assert list(table["section"]) == ["0:tangent"]
    assert table.iloc[0]["samples"] == len(frame) - 200
    assert table.iloc[0]["wavelength_m"] == pytest.approx(12.0, rel=1e-4)
    assert table.iloc[0]["amplitude_m"] == pytest.approx(0.003, rel=1e-4)


def test_klingel_wavelength_and_force_estimates() -> None:
    expected = 2.0 * math.pi * math.sqrt(0.457 * 0.75 / 0.05)
    assert SEED_KLINGEL.wavelength_m == pytest.approx(expected, rel=1e-15)
    assert klingel_wavelength_m(0.457, 0.75, 0.05) == pytest.approx(16.45, abs=0.005)

    wavelength, amplitude = 14.0, 0.005
    frame = _hunting_frame(4.0, wavelength, amplitude, 0.3, samples=8001)
    row = hunting_summary({"w": frame}, masses={"w": MASS}, klingel=SEED_KLINGEL).iloc[0]
    omega = 2.0 * math.pi * SPEED / wavelength
    omega_klingel = 2.0 * math.pi * SPEED / expected
    assert row["mass_kg"] == MASS
    assert row["klingel_wavelength_m"] == pytest.approx(expected, rel=1e-15)
    assert row["klingel_frequency_Hz"] == pytest.approx(SPEED / expected, rel=1e-12)
    assert row["wavelength_ratio"] == pytest.approx(wavelength / expected, rel=1e-4)
    assert row["centrifugal_estimate_N"] == pytest.approx(MASS * omega**2 * amplitude, rel=1e-3)
    assert row["centrifugal_estimate_klingel_N"] == pytest.approx(
        MASS * omega_klingel**2 * amplitude, rel=1e-3
    )
    # The measured peak m ṡ²κ at a crest is m ω² Y (seed eq. 7.1).
    assert row["centrifugal_peak_N"] == pytest.approx(MASS * omega**2 * amplitude, rel=1e-3)
    assert row["centrifugal_estimate_N"] == pytest.approx(row["centrifugal_peak_N"], rel=1e-3)


def test_no_hunting_below_the_amplitude_floor() -> None:
    frame = _hunting_frame(3.0, 16.0, 0.0, 0.0)
    row = hunting_summary({"w": frame}, masses={"w": MASS}).iloc[0]
    assert math.isnan(row["wavelength_m"])
    assert math.isnan(row["frequency_Hz"])
    assert row["amplitude_m"] < 1e-12
    assert row["lateral_offset_peak_m"] == pytest.approx(0.001, rel=1e-12)


@pytest.mark.parametrize("bad", [0.0, -0.4, math.nan, math.inf])
def test_klingel_parameters_must_be_positive(bad: float) -> None:
    with pytest.raises(UsageError, match="conicity"):
        Klingel(0.457, 0.75, bad)


def _sectioned_frame(rng: np.random.Generator) -> tuple[pd.DataFrame, dict[str, int], float]:
    """Samples at 100 Hz: 10 before the track, then sections of known sizes, 5 after it."""
    blocks = {"": 10, "0:tangent": 40, "1:spiral": 25, "2:curve": 60, "10:tangent": 30}
    labels = np.concatenate([np.full(n, name, dtype=object) for name, n in blocks.items()])
    labels = np.concatenate((labels, np.full(5, "", dtype=object)))
    count = len(labels)
    dt = 0.01
    phi = rng.normal(0.0, 0.01, count)
    phi[[15, 80]] = np.nan
    frame = pd.DataFrame(
        {
            "time_s": np.arange(count) * dt,
            "section": labels,
            "phi_rad": phi,
            "centrifugal_force_N": rng.uniform(0.0, 900.0, count),
            "track_centrifugal_force_N": -rng.uniform(0.0, 900.0, count),
            "lateral_offset_m": rng.normal(0.0, 0.004, count),
            "flags": np.zeros(count, dtype=np.int64),
        }
    )
    return frame, {k: v for k, v in blocks.items() if k}, dt


def test_section_statistics_match_numpy() -> None:
    frame, blocks, dt = _sectioned_frame(np.random.default_rng(7))
    original = frame.copy()
    table = section_summary({"wheelset": frame})
    pd.testing.assert_frame_equal(frame, original)  # input untouched
    assert list(table.columns) == list(SECTION_COLUMNS)
    # Track order by section index (10 after 2), then the whole track.
    assert list(dict.fromkeys(table["section"])) == [*blocks, ALL_SECTIONS]
    assert set(table["quantity"]) == {
        "phi_rad",
        "centrifugal_force_N",
        "track_centrifugal_force_N",
        "lateral_offset_m",
    }
    labels = frame["section"].to_numpy()
    for section, n in [*blocks.items(), (ALL_SECTIONS, sum(blocks.values()))]:
        mask = labels != "" if section == ALL_SECTIONS else labels == section
        # Every on-track sample sits between two samples: a full interval each.
        rows = table[table["section"] == section]
        np.testing.assert_allclose(rows["duration_s"], n * dt, rtol=1e-12)
        for quantity in ("phi_rad", "track_centrifugal_force_N", "lateral_offset_m"):
            values = frame[quantity].to_numpy()[mask]
            values = values[np.isfinite(values)]
            row = rows[rows["quantity"] == quantity].iloc[0]
            assert row["samples"] == values.size
            assert row["min"] == pytest.approx(values.min(), rel=1e-15)
            assert row["max"] == pytest.approx(values.max(), rel=1e-15)
            assert row["mean"] == pytest.approx(values.mean(), rel=1e-12)
            assert row["rms"] == pytest.approx(np.sqrt(np.mean(values**2)), rel=1e-12)
            assert row["abs_max"] == np.abs(values).max()
            assert (row["first"], row["last"]) == (values[0], values[-1])
            assert row["median"] == pytest.approx(np.median(values), rel=1e-12)
            assert row["abs_p95"] == pytest.approx(np.percentile(np.abs(values), 95), rel=1e-12)
    units = dict(zip(table["quantity"], table["unit"], strict=True))
    assert units == {
        "phi_rad": "rad",
        "centrifugal_force_N": "N",
        "track_centrifugal_force_N": "N",
        "lateral_offset_m": "m",
    }
    phi_curve = table[(table["section"] == "2:curve") & (table["quantity"] == "phi_rad")]
    assert phi_curve.iloc[0]["samples"] == 59  # one NaN in the curve


def test_section_median_is_robust_to_a_glitch() -> None:
    # One glitched sample in a steady curve sets the largest magnitude, not the median.
    count = 200
    force = np.full(count, 600.0)
    force[77] = 26_900.0
    frame = pd.DataFrame(
        {"time_s": 0.01 * np.arange(count), "section": "2:curve", "centrifugal_force_N": force}
    )
    row = section_summary({"car": frame}, quantities=("centrifugal_force_N",)).iloc[0]
    assert row["abs_max"] == 26_900.0
    assert row["median"] == 600.0
    assert row["abs_p95"] == 600.0
    wide = section_table({"car": frame}).iloc[0]
    assert wide["centrifugal_force_median_N"] == 600.0


def test_section_durations_add_up_to_the_time_on_track() -> None:
    times = np.array([0.0, 0.1, 0.3, 0.35, 0.9, 1.4])
    frame = pd.DataFrame({"time_s": times, "section": ["0:tangent"] * 3 + ["1:curve"] * 3})
    table = section_summary({"b": frame}, quantities=["time_s"])
    durations = dict(zip(table["section"], table["duration_s"], strict=True))
    assert durations["0:tangent"] == pytest.approx(0.05 + 0.15 + 0.125, rel=1e-12)
    assert durations["1:curve"] == pytest.approx(0.3 + 0.525 + 0.25, rel=1e-12)
    assert durations[ALL_SECTIONS] == pytest.approx(1.4, rel=1e-12)


@pytest.fixture(scope="module")
def seed_run() -> Any:
    return seed_results(("front", "rear"), flange=True, duration_s=16.0, rate_hz=40.0)


def test_section_table_statistics(seed_run: Any) -> None:
    track = get_track("seed-300m")
    table = section_table(seed_run.frames)
    front = seed_run.frames["front"]
    rows = table[table["body"] == "front"].set_index("section")
    assert list(rows.index) == list(track.section_labels)
    assert rows["samples"].sum() == np.count_nonzero(front["section"] != "")
    curve = front[front["section"] == "2:curve"]
    assert rows.loc["2:curve", "phi_abs_max_rad"] == pytest.approx(curve["phi_rad"].abs().max())
    assert rows.loc["2:curve", "track_bank_mean_rad"] == pytest.approx(np.arctan(0.0762 / 1.435))
    assert rows.loc["2:curve", "s_track_start_m"] == pytest.approx(curve["s_track_m"].iloc[0])
    assert rows.loc["0:tangent", "track_centrifugal_force_max_N"] == pytest.approx(0.0, abs=1e-9)
    assert set(SECTION_TABLE_COLUMNS) <= set(table.columns)


def test_section_table_lays_out_the_section_summary(seed_run: Any) -> None:
    table = section_table(seed_run.frames).set_index(["body", "section"])
    tidy = section_summary(seed_run.frames, quantities=["time_s", "phi_rad", "s_track_m"])
    tidy = tidy[tidy["section"] != ALL_SECTIONS].set_index(["body", "section", "quantity"])
    for (body, section), row in table.iterrows():
        for name in ("samples", "time_start_s", "phi_mean_rad", "s_track_end_m"):
            quantity, statistic = SECTION_TABLE_COLUMNS[name]
            assert row[name] == tidy.loc[(body, section, quantity), statistic], name
    assert len(table) == len(tidy) // 3


def test_section_table_is_empty_without_sections() -> None:
    plain = seed_results(("solo",), track=False, mass=None, duration_s=3.0)
    assert section_table(plain.frames).empty
    assert list(section_table(plain.frames).columns) == ["body", "section"]


def test_missing_columns_and_bad_time_are_named() -> None:
    with pytest.raises(DataError, match=r"'w'.*'section'"):
        section_summary({"w": pd.DataFrame({"time_s": [0.0, 1.0]})})
    with pytest.raises(DataError, match=r"'w'.*'time_s'"):
        section_summary({"w": pd.DataFrame({"section": ["0:tangent"]})})
    with pytest.raises(DataError, match="row 2"):
        section_summary(
            {"w": pd.DataFrame({"time_s": [0.0, 1.0, 1.0], "section": ["0:tangent"] * 3})}
        )


def _square_wave() -> pd.DataFrame:
    """100 Hz: +12 mm for 1 s, 0 for 1 s, -15 mm for 1 s, 0 for 1 s (+1 sample)."""
    t = np.arange(401) * 0.01
    y = np.select([t < 0.995, t < 1.995, t < 2.995], [0.012, 0.0, -0.015], 0.0)
    section = np.where(t < 1.995, "0:tangent", "1:curve")
    return pd.DataFrame({"time_s": t, "section": section, "lateral_offset_m": y})


def test_flange_time_of_a_square_wave() -> None:
    frame = _square_wave()
    table = flange_contact_time({"w": frame})
    assert list(table.columns) == list(FLANGE_COLUMNS)
    rows = table.set_index("section")
    dt = 0.01
    # The offset is linear between samples: a step from 12 mm to 0 in one interval stays
    # beyond 9.5 mm for 2.5/12 of it, a step from 0 to -15 mm for 5.5/15 of it.
    left = 0.99 + dt * 2.5 / 12.0
    right_edge = dt * 5.5 / 15.0
    right = 0.99 + 2.0 * right_edge
    total = rows.loc[ALL_SECTIONS]
    assert total["threshold_m"] == DEFAULT_FLANGE_THRESHOLD_M
    assert total["flange_time_left_s"] == pytest.approx(left, rel=1e-12)
    assert total["flange_time_right_s"] == pytest.approx(right, rel=1e-12)
    assert total["flange_time_s"] == pytest.approx(left + right, rel=1e-12)
    assert abs(total["flange_time_s"] - 2.0) <= 4 * dt  # the ideal square wave: 2 s
    assert total["duration_s"] == pytest.approx(4.0, rel=1e-12)
    assert total["flange_fraction"] == pytest.approx((left + right) / 4.0, rel=1e-12)
    assert total["lateral_offset_max_abs_m"] == 0.015
    # The interval 1.99 s → 2.00 s straddles the joint: half of it for each section.
    assert rows.loc["0:tangent", "flange_time_left_s"] == pytest.approx(left, rel=1e-12)
    assert rows.loc["0:tangent", "flange_time_right_s"] == pytest.approx(
        0.5 * right_edge, rel=1e-12
    )
    assert rows.loc["1:curve", "flange_time_right_s"] == pytest.approx(
        right - 0.5 * right_edge, rel=1e-12
    )
    assert rows.loc["1:curve", "flange_time_left_s"] == 0.0


def test_flange_threshold_option() -> None:
    row = flange_contact_time({"w": _square_wave()}, threshold_m=0.013).set_index("section")
    assert row.loc[ALL_SECTIONS, "flange_time_left_s"] == 0.0
    assert row.loc[ALL_SECTIONS, "flange_time_right_s"] == pytest.approx(
        0.99 + 2 * 0.01 * 2.0 / 15.0, rel=1e-12
    )
    with pytest.raises(UsageError, match="threshold"):
        flange_contact_time({"w": _square_wave()}, threshold_m=0.0)


def test_flange_time_skips_nan_offsets() -> None:
    frame = _square_wave()
    frame.loc[50:59, "lateral_offset_m"] = np.nan
    row = flange_contact_time({"w": frame}).set_index("section").loc[ALL_SECTIONS]
    # Samples 50..59 lose their 11 intervals (49→50 ... 59→60).
    assert row["flange_time_left_s"] == pytest.approx(0.99 - 0.11 + 0.01 * 2.5 / 12.0, rel=1e-12)


def test_centrifugal_gap_per_section() -> None:
    frame, blocks, _ = _sectioned_frame(np.random.default_rng(11))
    frame.loc[20, "centrifugal_force_N"] = np.nan
    table = centrifugal_gap({"w": frame})
    assert list(table.columns) == list(CENTRIFUGAL_GAP_COLUMNS)
    assert list(table["section"]) == [*blocks, ALL_SECTIONS]
    labels = frame["section"].to_numpy()
    frenet = frame["centrifugal_force_N"].to_numpy()
    track = np.abs(frame["track_centrifugal_force_N"].to_numpy())
    for section in [*blocks, ALL_SECTIONS]:
        mask = (labels != "") if section == ALL_SECTIONS else (labels == section)
        mask &= np.isfinite(frenet)
        gap = frenet[mask] - track[mask]
        row = table[table["section"] == section].iloc[0]
        assert row["samples"] == mask.sum()
        assert row["centrifugal_mean_N"] == pytest.approx(frenet[mask].mean(), rel=1e-12)
        assert row["track_centrifugal_mean_N"] == pytest.approx(track[mask].mean(), rel=1e-12)
        assert row["gap_mean_N"] == pytest.approx(gap.mean(), rel=1e-12, abs=1e-9)
        assert row["gap_min_N"] == pytest.approx(gap.min(), rel=1e-15)
        assert row["gap_max_N"] == pytest.approx(gap.max(), rel=1e-15)
        assert row["gap_rms_N"] == pytest.approx(np.sqrt(np.mean(gap**2)), rel=1e-12)


def _force_frame(t: np.ndarray, sign: float) -> pd.DataFrame:
    """Centrifugal force linear in time (so linear interpolation is exact), times sign."""
    force = sign * np.column_stack((1000.0 + 50.0 * t, -300.0 * t, np.full_like(t, 20.0)))
    return pd.DataFrame(
        {
            "time_s": t,
            "centrifugal_x_N": force[:, 0],
            "centrifugal_y_N": force[:, 1],
            "centrifugal_z_N": force[:, 2],
            "centrifugal_force_N": np.linalg.norm(force, axis=1),
            "track_centrifugal_force_N": sign * 600.0 + 0.0 * t,
        }
    )


def test_bogie_sum_of_opposite_forces_vanishes() -> None:
    front = _force_frame(np.arange(1001) * 0.01, 1.0)  # 0..10 s at 100 Hz
    rear = _force_frame(1.0 + np.arange(2201) * 0.005, -1.0)  # 1..12 s at 200 Hz
    table = bogie_centrifugal_sum({"front": front, "rear": rear})
    assert list(table.columns) == list(BOGIE_COLUMNS)
    t = table["time_s"].to_numpy()
    assert t[0] == 1.0
    assert t[-1] == pytest.approx(10.0, abs=1e-9)
    np.testing.assert_allclose(np.diff(t), 0.005, rtol=1e-9)  # the finest rate
    for column in ("centrifugal_sum_x_N", "centrifugal_sum_y_N", "centrifugal_sum_z_N"):
        np.testing.assert_allclose(table[column], 0.0, atol=1e-9)
    np.testing.assert_allclose(table["centrifugal_sum_N"], 0.0, atol=1e-9)
    expected = 2.0 * np.linalg.norm(
        np.column_stack((1000.0 + 50.0 * t, -300.0 * t, np.full_like(t, 20.0))), axis=1
    )
    # Magnitudes are not linear in t: interpolation error of the 100 Hz body only.
    np.testing.assert_allclose(table["centrifugal_magnitude_sum_N"], expected, rtol=1e-6)
    np.testing.assert_allclose(table["track_centrifugal_sum_N"], 1200.0, rtol=1e-12)


def test_bogie_sum_of_equal_forces_doubles_and_aligns_start_times() -> None:
    front = _force_frame(np.arange(501) * 0.02, 1.0)
    # Same motion recorded from 2 s on, its own time counting from its first sample.
    later = _force_frame(2.0 + np.arange(401) * 0.02, 1.0)
    later["time_s"] -= 2.0
    table = bogie_centrifugal_sum(
        {"a": front, "b": later}, rate_hz=10.0, start_ns={"a": 5_000_000_000, "b": 7_000_000_000}
    )
    t = table["time_s"].to_numpy()
    np.testing.assert_allclose(t, 2.0 + 0.1 * np.arange(81), atol=1e-12)
    np.testing.assert_allclose(table["centrifugal_sum_x_N"], 2.0 * (1000.0 + 50.0 * t), rtol=1e-12)
    np.testing.assert_allclose(
        table["centrifugal_sum_y_N"], 2.0 * (-300.0 * t), rtol=1e-12, atol=1e-9
    )
    np.testing.assert_allclose(
        table["centrifugal_sum_N"], table["centrifugal_magnitude_sum_N"], rtol=1e-12
    )


def test_bogie_sum_needs_two_overlapping_bodies() -> None:
    alone = bogie_centrifugal_sum({"a": _force_frame(np.arange(10.0), 1.0)})
    assert alone.empty
    assert list(alone.columns) == list(BOGIE_COLUMNS)
    apart = {"a": _force_frame(np.arange(10.0), 1.0), "b": _force_frame(20 + np.arange(10.0), 1.0)}
    with pytest.raises(DataError, match="no common time range"):
        bogie_centrifugal_sum(apart)
    with pytest.raises(UsageError, match="'c'"):
        bogie_centrifugal_sum(apart, bodies=["a", "c"])
    with pytest.raises(UsageError, match="rate"):
        bogie_centrifugal_sum(apart, rate_hz=-1.0)


def test_track_summaries_returns_every_table() -> None:
    frame, _, _ = _sectioned_frame(np.random.default_rng(5))
    tables = track_summaries({"w": frame}, masses={"w": MASS}, klingel=SEED_KLINGEL)
    assert list(tables) == ["sections", "flange", "centrifugal_gap", "bogie", "hunting"]
    assert not tables["sections"].empty
    assert set(tables["flange"]["section"]) >= {"2:curve", ALL_SECTIONS}
    assert tables["bogie"].empty  # one body, no force vectors
    assert list(tables["hunting"]["section"]) == []  # no s_track_m column
    assert list(tables["hunting"].columns) == list(HUNTING_COLUMNS)


def test_hunting_of_a_body_offset_sinusoidally_from_the_seed_track() -> None:
    track = get_track("seed-300m")
    wavelength, amplitude = 16.45, 0.004
    s = np.linspace(0.5, 299.5, 6001)
    state = track.evaluate(s)
    lateral = amplitude * np.sin(2.0 * math.pi * s / wavelength)
    position = state.position + lateral[:, None] * state.lateral
    # Chainage and lateral offset are what matter here; the velocity follows the tangent.
    columns = track_relative(track, position, SPEED * state.tangent)
    columns |= track_forces(columns, MASS)
    frame = pd.DataFrame({"time_s": s / SPEED, **columns})
    tables = track_summaries({"wheelset": frame}, masses={"wheelset": MASS}, klingel=SEED_KLINGEL)
    hunting = tables["hunting"].set_index("section")
    assert list(hunting.index) == ["0:tangent", "4:tangent"]
    np.testing.assert_allclose(hunting["wavelength_m"], wavelength, rtol=1e-2)
    np.testing.assert_allclose(hunting["amplitude_m"], amplitude, rtol=1e-2)
    np.testing.assert_allclose(hunting["wavelength_ratio"], wavelength / 16.4507, rtol=1e-2)
    flange = tables["flange"].set_index("section")
    assert (flange["flange_time_s"] == 0.0).all()  # 4 mm < 9.5 mm
    assert flange.loc[ALL_SECTIONS, "duration_s"] == pytest.approx(299.0 / SPEED, rel=1e-9)
    sections = tables["sections"]
    curve_force = sections[
        (sections["section"] == "2:curve") & (sections["quantity"] == "track_centrifugal_force_N")
    ].iloc[0]
    assert curve_force["mean"] == pytest.approx(606.0, abs=1.0)  # seed: m V²/R at 15 m/s


def test_track_summaries_warns_when_bodies_share_no_time() -> None:
    frame, _, _ = _sectioned_frame(np.random.default_rng(5))
    frame = frame.assign(centrifugal_x_N=1.0, centrifugal_y_N=0.0, centrifugal_z_N=0.0)
    with pytest.warns(DataWarning, match="no common time range"):
        tables = track_summaries({"a": frame, "b": frame}, start_ns={"a": 0, "b": 10**15})
    assert tables["bogie"].empty
    assert not tables["sections"].empty


def test_noise_alone_is_not_called_hunting_when_the_noise_is_known() -> None:
    rng = np.random.default_rng(11)
    frame = _hunting_frame(3.0, 16.45, 0.0, 0.0, samples=450)
    frame["lateral_offset_m"] = rng.normal(0.0, 1e-3, len(frame))
    assert not math.isnan(hunting_summary({"w": frame}).iloc[0]["wavelength_m"])  # fixed 0.1 mm
    table = hunting_summary({"w": frame}, noise_std_m={"w": 1e-3})
    assert math.isnan(table.iloc[0]["wavelength_m"])
    # A real 1 mm hunting in the same noise is still found.
    hunting = _hunting_frame(3.0, 16.45, 0.001, 0.0, samples=450)
    hunting["lateral_offset_m"] += rng.normal(0.0, 1e-3, len(hunting))
    found = hunting_summary({"w": hunting}, noise_std_m={"w": 1e-3}).iloc[0]
    assert found["wavelength_m"] == pytest.approx(16.45, rel=0.03)


def test_flange_time_leaves_out_bodies_that_do_not_ride_on_the_centreline() -> None:
    t = np.arange(100) * 0.01
    centred = pd.DataFrame({"time_s": t, "section": "0:tangent", "lateral_offset_m": 0.0})
    side_frame = centred.assign(lateral_offset_m=1.0)  # a side frame 1 m left of the centre
    table = flange_contact_time({"wheelset": centred, "side_frame_left": side_frame})
    assert set(table["body"]) == {"wheelset"}
    assert (table["flange_time_s"] == 0.0).all()


def test_flange_time_keeps_a_wheelset_that_flanges_most_of_the_run() -> None:
    t = np.arange(100) * 0.01
    flanging = pd.DataFrame({"time_s": t, "section": "2:curve", "lateral_offset_m": -0.012})
    table = flange_contact_time({"wheelset_front": flanging}, threshold_m=0.006)
    row = table[table["section"] == "2:curve"].iloc[0]
    assert row["flange_time_right_s"] == pytest.approx(row["duration_s"])
