"""Figures of the seed's kinds: the plotted data checked through the Figure objects."""

from __future__ import annotations

import struct
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from inspection_data import seed_results

from frenet.errors import UsageError
from frenet.plots import (
    COMPARE_KINDS,
    DPI,
    KINDS,
    WIDTH_IN,
    compare_figures,
    figures,
    write_compare_plots,
    write_plots,
)
from frenet.summaries import section_table
from frenet.track import get_track

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


@pytest.fixture(scope="module")
def track() -> Any:
    return get_track("seed-300m")


@pytest.fixture(scope="module")
def run_a() -> Any:
    return seed_results(("front", "rear"), flange=True)


@pytest.fixture(scope="module")
def run_b() -> Any:
    return seed_results(("front", "rear"), phase=1.3, duration_s=14.0)


def lines_by_gid(figure: Any) -> dict[str, Any]:
    found = {}
    every_axes = [*figure.axes, *(child for axes in figure.axes for child in axes.child_axes)]
    for axes in every_axes:
        for line in axes.lines:
            if line.get_gid():
                found.setdefault(line.get_gid(), line)
    return found


def boundaries(axes: Any) -> list[float]:
    return sorted(
        float(line.get_xdata()[0]) for line in axes.lines if line.get_gid() == "section_boundary"
    )


def png_size(path: Path) -> tuple[int, int]:
    data = path.read_bytes()
    assert data[:8] == PNG_SIGNATURE
    assert data[12:16] == b"IHDR"
    width, height = struct.unpack(">II", data[16:24])
    return int(width), int(height)


def test_every_kind_with_track_columns_draws_the_data(run_a: Any, track: Any) -> None:
    built = figures(run_a, track=track)
    assert list(built) == list(KINDS)
    front = run_a.frames["front"]
    s = front["s_track_m"].to_numpy()

    lines = lines_by_gid(built["frenet_bank_angle"])
    phi = lines["front:phi_rad"]
    np.testing.assert_array_equal(phi.get_xdata(), s)
    np.testing.assert_allclose(phi.get_ydata(), np.degrees(front["phi_rad"]), rtol=1e-12)
    np.testing.assert_allclose(
        lines["rear:track_bank_rad"].get_ydata(),
        np.degrees(run_a.frames["rear"]["track_bank_rad"]),
    )
    assert "front:phi_rad:inset" in lines  # the zoomed inset on the first tangent
    inset = lines["front:phi_rad:inset"]
    assert inset.get_xdata().min() >= 0.0
    assert inset.get_xdata().max() <= 30.0

    centrifugal = lines_by_gid(built["centrifugal_force"])
    np.testing.assert_allclose(
        centrifugal["front:track_centrifugal_force_N"].get_ydata(),
        np.abs(front["track_centrifugal_force_N"]),
    )
    np.testing.assert_allclose(
        centrifugal["front:centrifugal_force_N"].get_ydata(), front["centrifugal_force_N"]
    )
    gravity = lines_by_gid(built["gravity_component"])
    assert {"front:gravity_motion_plane_N", "front:track_gravity_N"} <= set(gravity)
    aoa = lines_by_gid(built["angle_of_attack"])["rear:angle_of_attack_rad"]
    np.testing.assert_allclose(
        aoa.get_ydata(), np.degrees(run_a.frames["rear"]["angle_of_attack_rad"])
    )
    lateral = lines_by_gid(built["lateral_deviation"])["front:lateral_offset_m"]
    np.testing.assert_allclose(lateral.get_ydata(), 1e3 * front["lateral_offset_m"])
    flange = lines_by_gid(built["flange_forces"])
    assert {"front:flange_force_left_N", "front:flange_force_right_N"} <= set(flange)
    bank = lines_by_gid(built["track_bank_angle"])["track:bank_rad"]
    assert max(bank.get_ydata()) == pytest.approx(np.degrees(np.arctan(0.0762 / 1.435)))


def test_section_boundaries_are_dashed_at_the_section_starts(run_a: Any, track: Any) -> None:
    built = figures(run_a, track=track)
    starts = list(track.section_starts_m[1:])
    for kind in ("frenet_bank_angle", "angle_of_attack", "track_bank_angle"):
        axes = built[kind].axes[0]
        assert boundaries(axes) == pytest.approx(starts)
        dashed = [line for line in axes.lines if line.get_gid() == "section_boundary"]
        assert all(line.get_linestyle() == "--" for line in dashed)
    axes = built["frenet_bank_angle"].axes[0]
    assert axes.get_ylabel() == "angle (deg)"
    assert "distance along the track" in built["frenet_bank_angle"].axes[-1].get_xlabel()


def test_without_track_boundaries_come_from_the_section_column(run_a: Any) -> None:
    built = figures(run_a, x="time")
    front = run_a.frames["front"]
    labels = front["section"].to_numpy()
    change = np.flatnonzero(labels[1:] != labels[:-1])
    t = front["time_s"].to_numpy()
    expected = 0.5 * (t[change] + t[change + 1])
    assert boundaries(built["angle_of_attack"].axes[0]) == pytest.approx(list(expected))
    line = lines_by_gid(built["angle_of_attack"])["front:angle_of_attack_rad"]
    np.testing.assert_array_equal(line.get_xdata(), t)


def test_untracked_massless_run_draws_what_exists() -> None:
    plain = seed_results(("solo",), track=False, mass=None, duration_s=4.0)
    built = figures(plain)
    assert list(built) == ["curvature", "frenet_bank_angle"]
    line = lines_by_gid(built["curvature"])["solo:curvature_signed_1pm"]
    np.testing.assert_array_equal(line.get_xdata(), plain.frames["solo"]["time_s"])
    assert built["curvature"].axes[0].get_xlabel() == "time t (s)"
    with pytest.raises(UsageError, match="s_track_m"):
        figures(plain, x="distance")
    with pytest.raises(UsageError, match="unknown body"):
        figures(plain, bodies=["nobody"])


def test_write_plots_writes_png_files(tmp_path: Path, run_a: Any, track: Any) -> None:
    written = write_plots(run_a, tmp_path, track=track, dpi=60, progress=False)
    assert [path.stem for path in written] == list(KINDS)
    for path in written:
        width, height = png_size(path)
        assert width == round(WIDTH_IN * 60)
        assert height > 100
    assert not list(tmp_path.glob(".*"))  # no temporary files left
    assert DPI >= 100
    with pytest.raises(UsageError, match="does not exist"):
        write_plots(run_a, tmp_path / "missing", progress=False)


def test_compare_overlays_both_runs(run_a: Any, run_b: Any, track: Any) -> None:
    built = compare_figures(run_a, run_b, labels=("three-piece", "Y25"), track=track)
    # run_b has no flange columns: that kind is left out.
    assert list(built) == [kind for kind in COMPARE_KINDS if kind != "flange_forces"]
    lines = lines_by_gid(built["angle_of_attack"])
    for run, results in (("three-piece", run_a), ("Y25", run_b)):
        line = lines[f"{run}:front:angle_of_attack_rad"]
        frame = results.frames["front"]
        np.testing.assert_array_equal(line.get_xdata(), frame["s_track_m"])
        np.testing.assert_allclose(line.get_ydata(), np.degrees(frame["angle_of_attack_rad"]))
    colours = {
        lines[f"{run}:front:angle_of_attack_rad"].get_color() for run in ("three-piece", "Y25")
    }
    assert len(colours) == 2

    # Per-section peaks: bar heights are the section table's maxima.
    peaks = built["section_peaks"]
    bars = {patch.get_gid(): [] for axes in peaks.axes for patch in axes.patches if patch.get_gid()}
    for axes in peaks.axes:
        for patch in axes.patches:
            bars[patch.get_gid()].append(patch.get_height())
    table = section_table(run_a.frames)
    expected = np.degrees(table.groupby("section")["angle_of_attack_abs_max_rad"].max())
    np.testing.assert_allclose(
        bars["three-piece:angle_of_attack_abs_max_rad"], expected.to_numpy(), rtol=1e-12
    )
    assert [t.get_text() for t in peaks.axes[-1].get_xticklabels()] == list(track.section_labels)


def test_compare_pairs_bodies_in_order_when_names_differ(run_a: Any) -> None:
    other = seed_results(("leading", "trailing"), duration_s=10.0)
    built = compare_figures(run_a, other, labels=("A", "B"))
    lines = lines_by_gid(built["frenet_bank_angle"])
    assert {"A:front:phi_rad", "B:leading:phi_rad", "A:rear:phi_rad", "B:trailing:phi_rad"} <= set(
        lines
    )
    with pytest.raises(UsageError, match="different labels"):
        compare_figures(run_a, other, labels=("A", "A"))


def test_write_compare_plots(tmp_path: Path) -> None:
    one = seed_results(("front",), duration_s=6.0)
    two = seed_results(("front",), duration_s=5.0, phase=0.4)
    written = write_compare_plots(one, two, tmp_path, labels=("A", "B"), dpi=40, progress=False)
    assert [path.stem for path in written] == [
        f"compare_{kind}" for kind in COMPARE_KINDS if kind != "flange_forces"
    ]
    assert all(path.name.startswith("compare_") for path in written)
    assert all(path.read_bytes()[:8] == PNG_SIGNATURE for path in written)
