"""Figures of the seed paper's kinds from analysis results (matplotlib, imported here only).

:func:`figures` builds them for one run, :func:`compare_figures` overlays two runs (for
example a three-piece bogie against a Y25); :func:`write_plots` and
:func:`write_compare_plots` save them as PNG files, atomically. Figures are
``matplotlib.figure.Figure`` objects drawn with the Agg canvas, never through pyplot, so
no global backend or figure registry is touched.

Kinds (file stems), each drawn only when its columns exist and hold numbers:

=======================  ==================================================================
``track_bank_angle``     track bank angle φ_t (deg) along the run (seed Fig. 6)
``curvature``            signed curvature of the motion and of the track (1/m), per body
``centrifugal_force``    m ṡ²/R (motion) against m V²/R_t (track), N, per body (Figs. 7, 17)
``frenet_bank_angle``    Frenet bank angle φ with φ_t (deg), per body, with a zoomed inset
                         on the first tangent section (Figs. 8, 19-22)
``gravity_component``    m g cosθ sinφ (osculating plane) against m g sinφ_t (track plane),
                         N, per body (Fig. 9)
``angle_of_attack``      angle of attack (deg), per body (Figs. 13-14), with the velocity's
                         angle against the track (drawn alone without an orientation)
``flange_forces``        flange contact force per wheel (N), per body, from the columns
                         ``flange_force_left_N`` and ``flange_force_right_N`` (Figs. 15-16)
``lateral_deviation``    lateral offset from the centreline y_t (mm), per body
``section_peaks``        (comparisons only) per-section peaks of both runs side by side
=======================  ==================================================================

The x axis is the track chainage s (m) when every body has ``s_track_m``, otherwise the
time t (s) (``x="distance"`` or ``x="time"`` chooses). Section boundaries are dashed
vertical lines: the track's section starts on a distance axis when a track is given,
otherwise where the ``section`` column changes; the sections are named along the top of
the first panel (texts with the gid ``"section_name"``). Every data line carries a ``gid``
``"{body}:{column}"`` (comparisons: ``"{run}:{body}:{column}"``) and section lines the
gid ``"section_boundary"``, so the drawn data can be inspected through the figure.

Each figure has one title (the kind; panels are named by their body) and one legend, at
the top. As in the viewer (:mod:`frenet.display`), motion-plane quantities (φ, the
motion-plane gravity) are not drawn at samples whose flags do not let them through, and
the Frenet kinds (curvature, centrifugal force, φ, gravity) open on a robust y range, the
1st–99th percentile plus 10 %; a panel says how many samples lie beyond it and their
extremes. Track-relative kinds (angle of attack, offsets, flange forces) show every value.
"""

from __future__ import annotations

import math
import os
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any, Literal

import numpy as np
import pandas as pd

from frenet.display import PLANE_FLAGS, TANGENT_FLAGS, flags_of, robust_range, untrusted
from frenet.errors import UsageError

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

    from frenet.analysis import Results
    from frenet.track.base import TrackModel

__all__ = [
    "COMPARE_KINDS",
    "DPI",
    "KINDS",
    "compare_figures",
    "figures",
    "save_figure",
    "write_compare_plots",
    "write_plots",
]

XAxis = Literal["auto", "distance", "time"]
FloatArray = np.ndarray[Any, np.dtype[np.float64]]

#: PNG resolution in dots per inch.
DPI = 120
#: Figure width in inches, and height per panel.
WIDTH_IN, PANEL_HEIGHT_IN = 10.0, 2.4
SECTION_STYLE: dict[str, Any] = {"color": "0.45", "linestyle": "--", "linewidth": 0.8}
RUN_COLOURS = ("tab:blue", "tab:orange")


@dataclass(frozen=True)
class _Series:
    """One drawn quantity: column, label, scale, colour, magnitude and the bits that hide it.

    ``scale`` converts to display units; ``mask`` holds the flag bits that hide a sample
    (:mod:`frenet.display`; 0: none).
    """

    column: str
    label: str
    scale: float = 1.0
    colour: str = "tab:blue"
    magnitude: bool = False
    mask: int = 0

    def values(self, frame: pd.DataFrame) -> FloatArray | None:
        if self.column not in frame.columns:
            return None
        values = self.scale * np.asarray(frame[self.column], dtype=np.float64)
        if self.magnitude:
            values = np.abs(values)
        if self.mask:
            values = np.where(untrusted(flags_of(frame), self.mask), np.nan, values)
        return values if np.isfinite(values).any() else None


@dataclass(frozen=True)
class _Kind:
    """A per-body figure kind: title, y label, its series and whether the y range is robust.

    A body is drawn when one of the series has numbers; a robust range suits the Frenet
    quantities, which spike where the curvature is small.
    """

    name: str
    title: str
    ylabel: str
    series: tuple[_Series, ...]
    inset: bool = False
    robust: bool = False


_DEG = math.degrees(1.0)
_PER_BODY: tuple[_Kind, ...] = (
    _Kind(
        "curvature",
        "Curvature",
        "κ (1/m)",
        (
            _Series("curvature_signed_1pm", "κ_s motion (signed)", mask=TANGENT_FLAGS),
            _Series("track_curvature_1pm", "κ_t track", colour="tab:red"),
        ),
        robust=True,
    ),
    _Kind(
        "centrifugal_force",
        "Centrifugal force",
        "force (N)",
        (
            _Series("centrifugal_force_N", "m ṡ²/R (motion trajectory)", mask=TANGENT_FLAGS),
            _Series(
                "track_centrifugal_force_N",
                "m V²/R_t (track geometry)",
                colour="tab:red",
                magnitude=True,
            ),
        ),
        robust=True,
    ),
    _Kind(
        "frenet_bank_angle",
        "Frenet bank angle",
        "angle (deg)",
        (
            _Series("phi_rad", "φ Frenet bank", _DEG, mask=PLANE_FLAGS),
            _Series("track_bank_rad", "φ_t track bank", _DEG, colour="tab:red"),
        ),
        inset=True,
        robust=True,
    ),
    _Kind(
        "gravity_component",
        "Gravity component",
        "force (N)",
        (
            _Series("gravity_motion_plane_N", "m g cosθ sinφ (osculating plane)", mask=PLANE_FLAGS),
            _Series("track_gravity_N", "m g sinφ_t (track plane)", colour="tab:red"),
        ),
        robust=True,
    ),
    _Kind(
        "angle_of_attack",
        "Angle of attack",
        "angle (deg)",
        (
            _Series("angle_of_attack_rad", "angle of attack", _DEG),
            _Series("velocity_angle_rad", "velocity angle", _DEG, colour="tab:orange"),
        ),
    ),
    _Kind(
        "flange_forces",
        "Flange contact forces",
        "force (N)",
        (
            _Series("flange_force_left_N", "left wheel"),
            _Series("flange_force_right_N", "right wheel", colour="tab:red"),
        ),
    ),
    _Kind(
        "lateral_deviation",
        "Lateral deviation from the centreline",
        "y_t (mm)",
        (_Series("lateral_offset_m", "lateral offset y_t", 1e3),),
    ),
)

#: File stems of :func:`figures`, in order.
KINDS: tuple[str, ...] = ("track_bank_angle", *(kind.name for kind in _PER_BODY))
#: File stems of :func:`compare_figures`, in order.
COMPARE_KINDS: tuple[str, ...] = (*KINDS, "section_peaks")


# --- helpers -----------------------------------------------------------------------------


def _new_figure(panels: int) -> Figure:
    from matplotlib.figure import Figure

    height = PANEL_HEIGHT_IN * panels + 0.9
    figure = Figure(figsize=(WIDTH_IN, height), layout="constrained")
    return figure


def _x_mode(frames: Sequence[pd.DataFrame], x: XAxis) -> Literal["distance", "time"]:
    if x not in ("auto", "distance", "time"):
        raise UsageError(f"x axis must be 'auto', 'distance' or 'time', got {x!r}")
    has_chainage = all(
        "s_track_m" in frame.columns and np.isfinite(frame["s_track_m"].to_numpy(float)).any()
        for frame in frames
    )
    if x == "distance" and not has_chainage:
        raise UsageError("x='distance' needs the s_track_m column (analyse with a track)")
    if x == "auto":
        return "distance" if has_chainage and frames else "time"
    return x


def _x_values(frame: pd.DataFrame, mode: str) -> FloatArray:
    column = "s_track_m" if mode == "distance" else "time_s"
    return np.asarray(frame[column], dtype=np.float64)


def _x_label(mode: str) -> str:
    return "distance along the track s (m)" if mode == "distance" else "time t (s)"


def _boundaries(frame: pd.DataFrame, mode: str, track: TrackModel | None) -> FloatArray:
    """Section boundaries on the x axis of ``frame``'s panel."""
    if mode == "distance" and track is not None:
        return np.asarray(track.section_starts_m, dtype=np.float64)[1:]
    if "section" not in frame.columns:
        return np.empty(0)
    labels = frame["section"].astype(str).to_numpy()
    x = _x_values(frame, mode)
    change = np.flatnonzero((labels[1:] != labels[:-1]) & (labels[1:] != "") & (labels[:-1] != ""))
    return 0.5 * (x[change] + x[change + 1])


def _draw_boundaries(axes: Axes, boundaries: FloatArray) -> None:
    for position in boundaries:
        axes.axvline(position, gid="section_boundary", **SECTION_STYLE)


def _section_spans(
    frame: pd.DataFrame, mode: str, track: TrackModel | None
) -> list[tuple[float, float, str]]:
    """The sections on the x axis of ``frame``'s panel: (start, end, label) each."""
    if mode == "distance" and track is not None:
        starts = np.asarray(track.section_starts_m, dtype=np.float64)
        ends = np.append(starts[1:], float(track.length))
        return [
            (float(a), float(b), str(label))
            for a, b, label in zip(starts, ends, track.section_labels, strict=True)
        ]
    if "section" not in frame.columns:
        return []
    labels = frame["section"].astype(str).to_numpy()
    x = _x_values(frame, mode)
    cuts = np.flatnonzero(labels[1:] != labels[:-1]) + 1
    spans = []
    for first, stop in zip(np.r_[0, cuts], np.r_[cuts, len(labels)], strict=True):
        if labels[first] and np.isfinite(x[first]) and np.isfinite(x[stop - 1]):
            spans.append((float(x[first]), float(x[stop - 1]), str(labels[first])))
    return spans


def _name_sections(axes: Axes, spans: Sequence[tuple[float, float, str]]) -> None:
    """Name the sections along the top of ``axes``, those wide enough for their name."""
    low, high = axes.get_xlim()
    for start, end, label in spans:
        start, end = max(start, low), min(end, high)
        if end - start < 0.04 * (high - low):
            continue
        axes.text(
            0.5 * (start + end),
            0.97,
            label,
            transform=axes.get_xaxis_transform(),
            ha="center",
            va="top",
            fontsize=7,
            color="0.3",
            bbox={"facecolor": "white", "edgecolor": "none", "alpha": 0.7, "pad": 1.0},
            gid="section_name",
        )


def _robust_limits(axes: Axes, values: Sequence[FloatArray]) -> None:
    """Open ``axes`` on the robust range of ``values``; say what lies beyond it."""
    extent = robust_range(values)
    if extent is None:
        return
    low, high = extent
    every = np.concatenate([np.asarray(v, dtype=np.float64).ravel() for v in values])
    every = every[np.isfinite(every)]
    beyond = every[(every < low) | (every > high)]
    if beyond.size == 0:
        return
    axes.set_ylim(low, high)
    axes.text(
        0.995,
        0.03,
        f"{beyond.size} samples beyond the axis ({every.min():.4g} … {every.max():.4g})",
        transform=axes.transAxes,
        ha="right",
        va="bottom",
        fontsize=7,
        color="0.3",
        bbox={"facecolor": "white", "edgecolor": "none", "alpha": 0.7, "pad": 1.0},
        gid="beyond_the_axis",
    )


def _finish(axes: Axes, title: str, ylabel: str) -> None:
    axes.set_title(title, fontsize=10, loc="left")
    axes.set_ylabel(ylabel)
    axes.grid(True, linewidth=0.3, alpha=0.6)


def _title(figure: Figure, text: str) -> None:
    """The figure's one title, at the top left (the legend takes the top right)."""
    figure.suptitle(text, x=0.01, ha="left", fontsize=12)


def _figure_legend(figure: Figure, handles: Sequence[Any] | None = None) -> None:
    """One legend above the panels: ``handles``, or the labelled lines of every panel."""
    if handles is None:
        found: dict[str, Any] = {}
        for axes in figure.axes:
            for handle, label in zip(*axes.get_legend_handles_labels(), strict=True):
                found.setdefault(label, handle)
        handles = list(found.values())
    if handles:
        figure.legend(
            handles=list(handles),
            loc="outside upper right",
            ncols=min(len(handles), 4),
            fontsize=8,
            frameon=False,
        )


def _inset_window(frame: pd.DataFrame, x: FloatArray) -> tuple[float, float]:
    """X range of the zoomed inset: the first tangent section, else the first fifth."""
    finite = np.isfinite(x)
    if "section" in frame.columns:
        labels = frame["section"].astype(str).to_numpy()
        tangent = np.flatnonzero(np.char.endswith(labels.astype(str), ":tangent") & finite)
        if tangent.size >= 2:
            run_end = np.flatnonzero(np.diff(tangent) > 1)
            last = tangent[run_end[0]] if run_end.size else tangent[-1]
            return float(x[tangent[0]]), float(x[last])
    low, high = float(np.min(x[finite])), float(np.max(x[finite]))
    return low, low + 0.2 * (high - low)


def _add_inset(axes: Axes, frame: pd.DataFrame, x: FloatArray, y: FloatArray, gid: str) -> None:
    """Draw a zoomed inset of ``y`` on the inner 80 % of :func:`_inset_window`.

    The inner part keeps away from the joints, and the y limits span the 2-98 % range,
    so the small oscillations show.
    """
    start, end = _inset_window(frame, x)
    start, end = start + 0.1 * (end - start), end - 0.1 * (end - start)
    inside = (x >= start) & (x <= end) & np.isfinite(y)
    if np.count_nonzero(inside) < 2 or end <= start:
        return
    low, high = np.percentile(y[inside], [2.0, 98.0])
    margin = 0.15 * (high - low) or 0.05
    inset = axes.inset_axes((0.06, 0.52, 0.32, 0.42))
    inset.plot(x[inside], y[inside], linewidth=0.8, color="tab:blue", gid=f"{gid}:inset")
    inset.set_xlim(start, end)
    inset.set_ylim(low - margin, high + margin)
    inset.tick_params(labelsize=7)
    inset.grid(True, linewidth=0.3, alpha=0.6)
    axes.indicate_inset_zoom(inset, edgecolor="0.5")


def _present(kind: _Kind, frames: Mapping[str, pd.DataFrame]) -> list[str]:
    """Bodies whose frame has numbers in one of the kind's series."""
    return [
        name
        for name, frame in frames.items()
        if any(series.values(frame) is not None for series in kind.series)
    ]


def _run_handles(kind: _Kind, runs: Sequence[tuple[str, Mapping[str, pd.DataFrame]]]) -> list[Any]:
    """Legend of a comparison: one colour per run, one line style per series."""
    from matplotlib.lines import Line2D

    handles: list[Any] = [
        Line2D([], [], color=RUN_COLOURS[index], linewidth=1.5, label=run)
        for index, (run, _) in enumerate(runs)
    ]
    handles += [
        Line2D([], [], color="0.25", linestyle="-" if index == 0 else ":", label=series.label)
        for index, series in enumerate(kind.series)
    ]
    return handles


def _per_body_figure(
    kind: _Kind,
    runs: Sequence[tuple[str, Mapping[str, pd.DataFrame]]],
    pairs: Sequence[Sequence[str]],
    mode: str,
    track: TrackModel | None,
) -> Figure:
    """One panel per body (or body pair across runs); every series of every run drawn."""
    figure = _new_figure(len(pairs))
    axes_list = figure.subplots(len(pairs), 1, sharex=True, squeeze=False)[:, 0]
    comparing = len(runs) > 1
    for axes, names in zip(axes_list, pairs, strict=True):
        drawn = []
        for run_index, ((_, frames), body) in enumerate(zip(runs, names, strict=True)):
            run = runs[run_index][0]
            frame = frames[body]
            x = _x_values(frame, mode)
            for series_index, series in enumerate(kind.series):
                y = series.values(frame)
                if y is None:
                    continue
                colour = RUN_COLOURS[run_index] if comparing else series.colour
                style = "-" if series_index == 0 else ":"
                gid = f"{run}:{body}:{series.column}" if comparing else f"{body}:{series.column}"
                axes.plot(x, y, style, color=colour, linewidth=0.9, label=series.label, gid=gid)
                drawn.append(y)
                if kind.inset and series_index == 0 and not comparing:
                    _add_inset(axes, frame, x, y, gid)
        _draw_boundaries(axes, _boundaries(runs[0][1][names[0]], mode, track))
        if kind.robust:
            _robust_limits(axes, drawn)
        _finish(axes, " / ".join(dict.fromkeys(names)), kind.ylabel)
    axes_list[-1].set_xlabel(_x_label(mode))
    _name_sections(axes_list[0], _section_spans(runs[0][1][pairs[0][0]], mode, track))
    heading = kind.title if not comparing else f"{kind.title}: {runs[0][0]} vs {runs[1][0]}"
    _title(figure, heading)
    _figure_legend(figure, _run_handles(kind, runs) if comparing else None)
    return figure


def _track_bank_figure(
    runs: Sequence[tuple[str, Mapping[str, pd.DataFrame]]],
    mode: str,
    track: TrackModel | None,
) -> Figure | None:
    """Track bank angle: from the track on a distance axis, else from the first body."""
    figure = _new_figure(1)
    axes = figure.subplots()
    drawn = False
    first_frame: pd.DataFrame | None = None
    if mode == "distance" and track is not None:
        s = np.linspace(0.0, float(track.length), 1500)
        axes.plot(
            s,
            np.degrees(track.evaluate(s).bank_rad),
            color="tab:red",
            label="φ_t",
            gid="track:bank_rad",
        )
        drawn = True
    else:
        for run_index, (run, frames) in enumerate(runs):
            for body, frame in frames.items():
                y = _Series("track_bank_rad", "φ_t", _DEG).values(frame)
                if y is None:
                    continue
                label = f"{run}: φ_t ({body})" if len(runs) > 1 else f"φ_t ({body})"
                gid = f"{run}:{body}:track_bank_rad" if len(runs) > 1 else f"{body}:track_bank_rad"
                axes.plot(
                    _x_values(frame, mode), y, color=RUN_COLOURS[run_index], label=label, gid=gid
                )
                first_frame = frame if first_frame is None else first_frame
                drawn = True
                break
    if not drawn:
        return None
    frame = first_frame if first_frame is not None else pd.DataFrame()
    _draw_boundaries(axes, _boundaries(frame, mode, track))
    _finish(axes, "", "φ_t (deg)")
    axes.set_xlabel(_x_label(mode))
    _name_sections(axes, _section_spans(frame, mode, track))
    _title(figure, "Track bank angle")
    _figure_legend(figure)
    return figure


# --- public API --------------------------------------------------------------------------


def figures(
    results: Results,
    *,
    track: TrackModel | None = None,
    x: XAxis = "auto",
    bodies: Sequence[str] | None = None,
) -> dict[str, Figure]:
    """Build the figures of one run (kinds in the module docstring).

    Args:
        results: Output of :func:`frenet.analyze`.
        track: The track, for exact section boundaries and the bank angle, or None.
        x: ``"distance"`` (track chainage), ``"time"`` or ``"auto"``.
        bodies: The bodies to draw (default: all, in results order).

    Returns:
        Kind name → figure, for the kinds whose columns exist, in :data:`KINDS` order.

    Raises:
        UsageError: If a body is unknown or the x axis cannot be drawn.
    """
    frames = _select(results.frames, bodies)
    mode = _x_mode(list(frames.values()), x)
    built: dict[str, Figure] = {}
    bank = _track_bank_figure([("", frames)], mode, track)
    if bank is not None:
        built["track_bank_angle"] = bank
    for kind in _PER_BODY:
        names = _present(kind, frames)
        if names:
            built[kind.name] = _per_body_figure(
                kind, [("", frames)], [[n] for n in names], mode, track
            )
    return built


def _select(
    frames: Mapping[str, pd.DataFrame], bodies: Sequence[str] | None
) -> dict[str, pd.DataFrame]:
    if bodies is None:
        return dict(frames)
    unknown = [name for name in bodies if name not in frames]
    if unknown:
        raise UsageError(f"unknown body {unknown[0]!r}; bodies are {', '.join(frames)}")
    return {name: frames[name] for name in bodies}


def _pair_bodies(a: Mapping[str, Any], b: Mapping[str, Any]) -> list[tuple[str, str]]:
    """Bodies of two runs side by side: by common name, else in order."""
    common = [name for name in a if name in b]
    if common:
        return [(name, name) for name in common]
    return list(zip(a, b, strict=False))


def _section_peaks_figure(
    runs: Sequence[tuple[str, Results]], pairs: Sequence[tuple[str, str]]
) -> Figure | None:
    """Per-section peaks of both runs as grouped bars (one panel per quantity)."""
    from frenet.summaries import section_table

    quantities = (
        ("phi_abs_max_rad", "peak |φ| (deg)", _DEG),
        ("centrifugal_force_max_N", "peak m ṡ²/R (N)", 1.0),
        ("angle_of_attack_abs_max_rad", "peak |angle of attack| (deg)", _DEG),
        ("velocity_angle_abs_max_rad", "peak |velocity angle| (deg)", _DEG),
        ("lateral_offset_abs_max_m", "peak |y_t| (mm)", 1e3),
    )
    tables = []
    for run_index, (_, results) in enumerate(runs):
        keep = [pair[run_index] for pair in pairs]
        table = section_table(results.frames)
        tables.append(table[table["body"].isin(keep)] if not table.empty else table)
    if any(table.empty for table in tables):
        return None
    sections = sorted(
        set(tables[0]["section"]) | set(tables[1]["section"]),
        key=lambda label: _section_order(label),
    )
    present = [q for q in quantities if all(q[0] in t.columns for t in tables)]
    present = [q for q in present if any(t[q[0]].notna().any() for t in tables)]
    if not present:
        return None
    figure = _new_figure(len(present))
    axes_list = figure.subplots(len(present), 1, sharex=True, squeeze=False)[:, 0]
    positions = np.arange(len(sections), dtype=np.float64)
    width = 0.38
    for axes, (column, ylabel, scale) in zip(axes_list, present, strict=True):
        for run_index, ((run, _), table) in enumerate(zip(runs, tables, strict=True)):
            peaks = table.groupby("section")[column].max()
            heights = np.array([scale * float(peaks.get(label, np.nan)) for label in sections])
            axes.bar(
                positions + (run_index - 0.5) * width,
                np.nan_to_num(heights),
                width,
                color=RUN_COLOURS[run_index],
                label=run,
                gid=f"{run}:{column}",
            )
        _finish(axes, ylabel, ylabel.rpartition(" ")[2])
    axes_list[-1].set_xticks(positions, sections)
    axes_list[-1].set_xlabel("track section")
    _title(figure, f"Per-section peaks: {runs[0][0]} vs {runs[1][0]}")
    _figure_legend(figure)
    return figure


def _section_order(label: str) -> tuple[int, str]:
    head, _, _ = label.partition(":")
    return (int(head), label) if head.isdigit() else (1 << 30, label)


def compare_figures(
    a: Results,
    b: Results,
    *,
    labels: tuple[str, str] = ("A", "B"),
    track: TrackModel | None = None,
    x: XAxis = "auto",
) -> dict[str, Figure]:
    """Overlay two runs: the kinds of :func:`figures` plus per-section peaks.

    Bodies are paired by name where the runs share names, otherwise in order (the
    leading wheelset of one bogie against the leading wheelset of the other).

    Args:
        a: The first run's results.
        b: The second run's results.
        labels: Legend names of the runs.
        track: The track both ran on, or None.
        x: ``"distance"``, ``"time"`` or ``"auto"``.

    Returns:
        Kind name → figure, in :data:`COMPARE_KINDS` order, for the kinds both runs have.

    Raises:
        UsageError: If the runs have no bodies to pair or the labels are equal.
    """
    if labels[0] == labels[1]:
        raise UsageError(f"the two runs need different labels, got {labels!r}")
    pairs = _pair_bodies(a.frames, b.frames)
    if not pairs:
        raise UsageError("the two runs have no bodies to compare")
    runs = [(labels[0], a.frames), (labels[1], b.frames)]
    mode = _x_mode([a.frames[p[0]] for p in pairs] + [b.frames[p[1]] for p in pairs], x)
    built: dict[str, Figure] = {}
    bank = _track_bank_figure(runs, mode, track)
    if bank is not None:
        built["track_bank_angle"] = bank
    for kind in _PER_BODY:
        in_a, in_b = set(_present(kind, a.frames)), set(_present(kind, b.frames))
        kept = [pair for pair in pairs if pair[0] in in_a and pair[1] in in_b]
        if kept:
            built[kind.name] = _per_body_figure(kind, runs, kept, mode, track)
    peaks = _section_peaks_figure([(labels[0], a), (labels[1], b)], pairs)
    if peaks is not None:
        built["section_peaks"] = peaks
    return built


def save_figure(figure: Figure, path: str | os.PathLike[str], *, dpi: int = DPI) -> Path:
    """Save a figure as PNG atomically.

    Args:
        figure: The matplotlib figure.
        path: Target file (``.png``).
        dpi: Resolution in dots per inch.

    Returns:
        The path written.

    Raises:
        UsageError: If the directory does not exist.
    """
    from frenet.fileio import atomic_path

    target = Path(path)
    with atomic_path(target) as temporary:
        figure.savefig(temporary, format="png", dpi=dpi)
    return target


def _write_all(
    built: Callable[[], dict[str, Figure]],
    directory: str | os.PathLike[str],
    prefix: str,
    dpi: int,
    progress: bool | None,
) -> list[Path]:
    from frenet.progress import progress_bar

    folder = Path(directory)
    if not folder.is_dir():
        raise UsageError(f"{folder}: plot directory does not exist")
    figures_by_kind = built()
    written = []
    with progress_bar("Plots", total=len(figures_by_kind), enabled=progress) as advance:
        for kind, figure in figures_by_kind.items():
            written.append(save_figure(figure, folder / f"{prefix}{kind}.png", dpi=dpi))
            advance(1)
    return written


def write_plots(
    results: Results,
    directory: str | os.PathLike[str],
    *,
    track: TrackModel | None = None,
    x: XAxis = "auto",
    dpi: int = DPI,
    progress: bool | None = None,
    built: Mapping[str, Figure] | None = None,
) -> list[Path]:
    """Write the figures of :func:`figures` as ``{kind}.png`` files in ``directory``.

    Args:
        results: Output of :func:`frenet.analyze`.
        directory: An existing folder.
        track: The track, or None.
        x: ``"distance"``, ``"time"`` or ``"auto"``.
        dpi: PNG resolution (figures are 10 in wide: 1200 px at 120 dpi).
        progress: Show a progress bar (None: only when stdout is a terminal).
        built: Figures already made by :func:`figures` for these results, to write
            instead of building them again.

    Returns:
        The files written, in :data:`KINDS` order.

    Raises:
        UsageError: If the directory does not exist.
    """
    return _write_all(
        lambda: dict(built) if built is not None else figures(results, track=track, x=x),
        directory,
        "",
        dpi,
        progress,
    )


def write_compare_plots(
    a: Results,
    b: Results,
    directory: str | os.PathLike[str],
    *,
    labels: tuple[str, str] = ("A", "B"),
    track: TrackModel | None = None,
    x: XAxis = "auto",
    dpi: int = DPI,
    progress: bool | None = None,
) -> list[Path]:
    """Write the overlays of :func:`compare_figures` as ``compare_{kind}.png`` files.

    Args:
        a: The first run's results.
        b: The second run's results.
        directory: An existing folder.
        labels: Legend names of the runs.
        track: The track both ran on, or None.
        x: ``"distance"``, ``"time"`` or ``"auto"``.
        dpi: PNG resolution.
        progress: Show a progress bar (None: only when stdout is a terminal).

    Returns:
        The files written, in :data:`COMPARE_KINDS` order.

    Raises:
        UsageError: If the directory does not exist or the runs cannot be paired.
    """
    return _write_all(
        lambda: compare_figures(a, b, labels=labels, track=track, x=x),
        directory,
        "compare_",
        dpi,
        progress,
    )
