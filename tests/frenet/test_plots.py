"""Figures of the seed's kinds: the plotted data checked through the Figure objects."""

from __future__ import annotations

import struct
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from inspection_data import seed_results

from frenet.analysis import Results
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
    # Without an orientation the angle of attack is NaN: the velocity's angle is drawn.
    aoa = lines_by_gid(built["angle_of_attack"])["rear:velocity_angle_rad"]
    np.testing.assert_allclose(
        aoa.get_ydata(), np.degrees(run_a.frames["rear"]["velocity_angle_rad"])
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
    line = lines_by_gid(built["angle_of_attack"])["front:velocity_angle_rad"]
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
        line = lines[f"{run}:front:velocity_angle_rad"]
        frame = results.frames["front"]
        np.testing.assert_array_equal(line.get_xdata(), frame["s_track_m"])
        np.testing.assert_allclose(line.get_ydata(), np.degrees(frame["velocity_angle_rad"]))
    colours = {
        lines[f"{run}:front:velocity_angle_rad"].get_color() for run in ("three-piece", "Y25")
    }
    assert len(colours) == 2

    # Per-section peaks: bar heights are the section table's maxima.
    peaks = built["section_peaks"]
    bars = {patch.get_gid(): [] for axes in peaks.axes for patch in axes.patches if patch.get_gid()}
    for axes in peaks.axes:
        for patch in axes.patches:
            bars[patch.get_gid()].append(patch.get_height())
    table = section_table(run_a.frames)
    expected = np.degrees(table.groupby("section")["velocity_angle_abs_max_rad"].max())
    np.testing.assert_allclose(
        bars["three-piece:velocity_angle_abs_max_rad"], expected.to_numpy(), rtol=1e-12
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


def test_one_title_one_legend_and_named_sections(run_a: Any, track: Any) -> None:
    built = figures(run_a, track=track)
    figure = built["frenet_bank_angle"]
    assert figure.get_suptitle() == "Frenet bank angle"
    assert [axes.get_title(loc="left") for axes in figure.axes[:2]] == ["front", "rear"]
    assert len(figure.legends) == 1
    assert all(axes.get_legend() is None for axes in figure.axes)
    names = [t.get_text() for t in figure.axes[0].texts if t.get_gid() == "section_name"]
    assert names == list(track.section_labels)
    assert not [t for t in figure.axes[1].texts if t.get_gid() == "section_name"]


def test_frenet_kinds_hide_flagged_samples_and_open_on_a_robust_range(run_a: Any) -> None:
    front = run_a.frames["front"]
    flags = np.zeros(len(front), dtype=np.int64)
    flags[100:110] = 2  # φ undefined
    flags[150] = 32  # a bit the toolkit may add later: not trusted
    phi = front["phi_rad"].to_numpy().copy()
    phi[100:110] = np.radians(90.0)
    phi[300] = np.radians(-90.0)  # an unflagged spike
    frames = {"front": front.assign(flags=flags, phi_rad=phi)}
    changed = Results(frames=frames, summary=run_a.summary, metadata=run_a.metadata, bodies={})
    built = figures(changed)
    axes = built["frenet_bank_angle"].axes[0]
    line = lines_by_gid(built["frenet_bank_angle"])["front:phi_rad"]
    drawn = np.asarray(line.get_ydata(), dtype=float)
    hidden = flags != 0
    assert np.isnan(drawn[hidden]).all()
    np.testing.assert_allclose(drawn[~hidden], np.degrees(phi[~hidden]))
    low, high = axes.get_ylim()
    assert low > -90.0
    assert high < 10.0
    beyond = [t.get_text() for t in axes.texts if t.get_gid() == "beyond_the_axis"]
    assert len(beyond) == 1
    assert "samples beyond the axis (-90 … " in beyond[0]  # the spike, said
    # Track-relative kinds show every value.
    lateral = built["lateral_deviation"].axes[0]
    assert not [t for t in lateral.texts if t.get_gid() == "beyond_the_axis"]


def test_compare_figures_fit_their_legend(run_a: Any, run_b: Any, track: Any) -> None:
    import warnings

    from matplotlib.backends.backend_agg import FigureCanvasAgg

    labels = ("three-piece bogie at 17.4 m per s", "Y25 bogie at 17.4 m per s")
    built = compare_figures(run_a, run_b, labels=labels, track=track)
    for kind, figure in built.items():
        canvas = FigureCanvasAgg(figure)
        with warnings.catch_warnings():
            warnings.simplefilter("error")  # e.g. "constrained_layout not applied"
            canvas.draw()
        renderer = canvas.get_renderer()
        width = figure.bbox.width
        (legend,) = figure.legends
        box = legend.get_window_extent(renderer)
        assert box.x0 >= 0, kind
        assert box.x1 <= width, kind
        texts = [t.get_text() for t in legend.get_texts()]
        assert kind == "track_bank_angle" or labels[0] in texts, kind  # bank: from the track
        for axes in figure.axes:
            span = axes.get_position()
            assert span.width > 0.8, kind  # the panels use the figure's width
