"""Layout of a recording: options, timelines, colours, the time series views and decimation.

Shared by :mod:`frenet.rerun_bridge._bulk` and :mod:`frenet.rerun_bridge._live`; the entity
layout itself is described in :mod:`frenet.rerun_bridge`.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import pandas as pd
from numpy.typing import ArrayLike, NDArray

from frenet.errors import UsageError

FloatArray = np.ndarray[Any, np.dtype[np.float64]]
IntArray = NDArray[np.intp]

TIME_TIMELINE = "time"
DISTANCE_TIMELINE = "distance_mm"

#: Colours (RGB) of track sections by kind; other kinds use ``"other"``.
SECTION_COLOURS: dict[str, tuple[int, int, int]] = {
    "tangent": (150, 150, 150),
    "spiral": (240, 150, 30),
    "curve": (220, 40, 40),
    "other": (60, 140, 220),
}
RAIL_COLOUR = (90, 90, 110)
#: Body colours, cycled in body order.
BODY_COLOURS: tuple[tuple[int, int, int], ...] = (
    (31, 119, 180),
    (44, 160, 44),
    (148, 103, 189),
    (140, 86, 75),
    (227, 119, 194),
    (23, 190, 207),
    (188, 189, 34),
    (127, 127, 127),
)
FRAME_COLOURS = ((230, 30, 30), (30, 180, 30), (40, 80, 230))
CENTRIFUGAL_COLOUR = (255, 140, 0)
GRAVITY_COLOUR = (160, 60, 200)


@dataclass(frozen=True)
class RerunOptions:
    """Scales and decimation caps of a recording.

    Attributes:
        frame_arrow_m: Length in m of the t, n_s and b arrows.
        force_arrow_m_per_kilonewton: Force arrow length in m per kN of force.
        max_arrow_samples: Most arrow rows (samples carrying arrows) per body.
        max_position_rows: Most rows of the current-position point per body.
        max_strip_points: Most vertices of a body's trajectory line strip.
        max_series_rows: Most rows of one time series; longer series are reduced to
            their per-bucket minimum and maximum. None logs every sample.
        track_step_m: Spacing in m of the centreline and rail vertices (at most 20 000
            vertices are drawn, so long tracks get a coarser spacing).
    """

    frame_arrow_m: float = 2.0
    force_arrow_m_per_kilonewton: float = 1.0
    max_arrow_samples: int = 2_000
    max_position_rows: int = 100_000
    max_strip_points: int = 100_000
    max_series_rows: int | None = 100_000
    track_step_m: float = 0.5

    def __post_init__(self) -> None:
        for name in ("max_arrow_samples", "max_position_rows", "max_strip_points"):
            if getattr(self, name) < 1:
                raise UsageError(f"RerunOptions.{name} must be at least 1")
        if self.max_series_rows is not None and self.max_series_rows < 2:
            raise UsageError("RerunOptions.max_series_rows must be at least 2 (or None)")
        for name in ("frame_arrow_m", "force_arrow_m_per_kilonewton", "track_step_m"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0):
                raise UsageError(f"RerunOptions.{name} must be a positive number, got {value!r}")


# --- time series definitions ------------------------------------------------------------

Source = Callable[[pd.DataFrame], "FloatArray | None"]


def _column(name: str, scale: float = 1.0) -> Source:
    def source(frame: pd.DataFrame) -> FloatArray | None:
        if name not in frame.columns:
            return None
        values: FloatArray = scale * np.asarray(frame[name], dtype=np.float64)
        return values

    return source


def _first(*sources: Source) -> Source:
    def source(frame: pd.DataFrame) -> FloatArray | None:
        for candidate in sources:
            values = candidate(frame)
            if values is not None and np.isfinite(values).any():
                return values
        return None

    return source


def _magnitude(name: str) -> Source:
    def source(frame: pd.DataFrame) -> FloatArray | None:
        values = _column(name)(frame)
        return None if values is None else np.abs(values)

    return source


def _finite_radius(name: str) -> Source:
    """1/|κ| from a curvature column, or a radius column; NaN where infinite."""

    def source(frame: pd.DataFrame) -> FloatArray | None:
        values = _column(name)(frame)
        if values is None:
            return None
        if name.endswith("_1pm"):
            magnitude = np.abs(values)
            radius = np.full(len(values), np.nan)
            curved = magnitude > 0
            radius[curved] = 1.0 / magnitude[curved]
            values = radius
        return np.where(np.isfinite(values), values, np.nan)

    return source


def _unwrapped_degrees(name: str) -> Source:
    def source(frame: pd.DataFrame) -> FloatArray | None:
        values = _column(name)(frame)
        if values is None:
            return None
        finite = np.isfinite(values)
        values = values.copy()
        values[finite] = np.unwrap(values[finite])
        degrees: FloatArray = np.degrees(values)
        return degrees

    return source


@dataclass(frozen=True)
class SeriesSpec:
    """One time series: entity name, legend label, colour and where its values come from.

    Attributes:
        name: Last entity path part.
        label: Legend label.
        colour: RGB colour.
        source: Function of a results frame giving the values (N,), or None if absent.
    """

    name: str
    label: str
    colour: tuple[int, int, int]
    source: Source


@dataclass(frozen=True)
class SeriesPlot:
    """One time series view: an entity path part, a title and its series.

    Attributes:
        name: Entity path part under ``/series/{body}``, with the unit in it.
        title: View title.
        series: The series drawn together.
    """

    name: str
    title: str
    series: tuple[SeriesSpec, ...]


_DEG = math.degrees(1.0)
_BLUE, _RED, _GREEN, _ORANGE, _GREY = (
    (31, 119, 180),
    (214, 39, 40),
    (44, 160, 44),
    (255, 127, 14),
    (110, 110, 110),
)

#: The time series views of a body; series whose columns are absent or all NaN are skipped.
SERIES_PLOTS: tuple[SeriesPlot, ...] = (
    SeriesPlot(
        "curvature_1pm",
        "Curvature (1/m)",
        (
            SeriesSpec("frenet", "κ_s (motion, signed)", _BLUE, _column("curvature_signed_1pm")),
            SeriesSpec("track", "κ_t (track)", _RED, _column("track_curvature_1pm")),
        ),
    ),
    SeriesPlot(
        "radius_m",
        "Radius of curvature (m)",
        (
            SeriesSpec("frenet", "R (motion)", _BLUE, _finite_radius("radius_m")),
            SeriesSpec("track", "R_t (track)", _RED, _finite_radius("track_curvature_1pm")),
        ),
    ),
    SeriesPlot(
        "angles_deg",
        "Frenet angles and track bank (deg)",
        (
            SeriesSpec("psi", "ψ (unwrapped)", _GREY, _unwrapped_degrees("psi_rad")),
            SeriesSpec("theta", "θ", _GREEN, _column("theta_rad", _DEG)),
            SeriesSpec("phi", "φ (Frenet bank)", _BLUE, _column("phi_rad", _DEG)),
            SeriesSpec("track_bank", "φ_t (track bank)", _RED, _column("track_bank_rad", _DEG)),
        ),
    ),
    SeriesPlot(
        "centrifugal_N",
        "Centrifugal force (N)",
        (
            SeriesSpec("frenet", "m ṡ²/R (motion)", _BLUE, _column("centrifugal_force_N")),
            SeriesSpec("track", "m V²/R_t (track)", _RED, _magnitude("track_centrifugal_force_N")),
        ),
    ),
    SeriesPlot(
        "gravity_N",
        "Gravity component (N)",
        (
            SeriesSpec(
                "motion_plane",
                "m g cosθ sinφ (motion plane)",
                _BLUE,
                _column("gravity_motion_plane_N"),
            ),
            SeriesSpec("track_plane", "m g sinφ_t (track plane)", _RED, _column("track_gravity_N")),
        ),
    ),
    SeriesPlot(
        "balance_speed_mps",
        "Balance speeds (m/s)",
        (
            SeriesSpec(
                "frenet",
                "V_b (Frenet)",
                _BLUE,
                _first(_column("balance_speed_frenet_mps"), _column("balance_speed_path_mps")),
            ),
            SeriesSpec(
                "track", "√(g R_t tanφ_t) (track)", _RED, _column("track_balance_speed_mps")
            ),
            SeriesSpec(
                "speed",
                "speed",
                _GREY,
                _first(_column("forward_speed_mps"), _column("speed_mps")),
            ),
        ),
    ),
    SeriesPlot(
        "angle_of_attack_deg",
        "Angle of attack (deg)",
        (
            SeriesSpec(
                "angle_of_attack", "angle of attack", _BLUE, _column("angle_of_attack_rad", _DEG)
            ),
            SeriesSpec("yaw_relative", "yaw to track", _ORANGE, _column("yaw_relative_rad", _DEG)),
        ),
    ),
    SeriesPlot(
        "offset_mm",
        "Offset from the centreline (mm)",
        (
            SeriesSpec("lateral", "lateral y_t", _BLUE, _column("lateral_offset_m", 1e3)),
            SeriesSpec("vertical", "vertical z_t", _GREEN, _column("vertical_offset_m", 1e3)),
        ),
    ),
    SeriesPlot(
        "flange_force_N",
        "Flange contact force (N)",
        (
            SeriesSpec("left", "left wheel", _BLUE, _column("flange_force_left_N")),
            SeriesSpec("right", "right wheel", _RED, _column("flange_force_right_N")),
        ),
    ),
)


# --- decimation --------------------------------------------------------------------------


def stride_for(count: int, cap: int) -> int:
    """Return the smallest stride k such that every k-th of ``count`` samples is ≤ ``cap``.

    Args:
        count: Number of samples.
        cap: Largest number of samples to keep (> 0).

    Returns:
        The stride k ≥ 1.
    """
    return max(1, math.ceil(count / cap))


def envelope_indices(values: ArrayLike, max_rows: int | None) -> IntArray:
    """Return the sample indices that keep a series' envelope within ``max_rows`` rows.

    The series is cut into buckets of consecutive samples; each bucket keeps the samples
    of its minimum and its maximum (NaN ignored; an all-NaN bucket keeps its first
    sample). Series of at most ``max_rows`` samples keep every sample.

    Args:
        values: The series, (N,).
        max_rows: Most indices to return (≥ 2), or None for all.

    Returns:
        Increasing indices into ``values``, (M,) with M ≤ max_rows.
    """
    series = np.asarray(values, dtype=np.float64)
    count = len(series)
    if max_rows is None or count <= max_rows:
        return np.arange(count)
    bucket = math.ceil(count / (max_rows // 2))
    buckets = math.ceil(count / bucket)
    # Pad with the last value: it cannot move a bucket's extremes to another value.
    padded = np.full(buckets * bucket, series[-1])
    padded[:count] = series
    table = padded.reshape(buckets, bucket)
    if np.isfinite(series).all():
        lowest, highest = table.argmin(axis=1), table.argmax(axis=1)
    else:
        finite = np.isfinite(table)
        lowest = np.where(finite, table, np.inf).argmin(axis=1)
        highest = np.where(finite, table, -np.inf).argmax(axis=1)
    starts = np.arange(buckets) * bucket
    keep = np.zeros(buckets * bucket, dtype=bool)
    keep[np.minimum(starts + lowest, count - 1)] = True
    keep[np.minimum(starts + highest, count - 1)] = True
    return np.flatnonzero(keep[:count])


# --- entity names and blueprint ---------------------------------------------------------


def _entity_part(name: str) -> str:
    import rerun as rr

    return str(rr.escape_entity_path_part(name))


def _body_colour(index: int) -> tuple[int, int, int]:
    return BODY_COLOURS[index % len(BODY_COLOURS)]


def results_blueprint(series_paths: Sequence[str], bodies: Sequence[str]) -> Any:
    """Return the blueprint: the 3D scene beside the time series, one tab per body.

    Args:
        series_paths: Logged series entity paths, ``/series/{body}/{plot}/{series}``.
        bodies: Body names, in tab order.

    Returns:
        A ``rerun.blueprint.Blueprint``.
    """
    import rerun.blueprint as rrb

    tabs = []
    for body in bodies:
        prefix = f"/series/{_entity_part(body)}/"
        plots = [
            plot
            for plot in SERIES_PLOTS
            if any(path.startswith(f"{prefix}{plot.name}/") for path in series_paths)
        ]
        views = [
            rrb.TimeSeriesView(origin=f"{prefix}{plot.name}", name=plot.title) for plot in plots
        ]
        if views:
            tabs.append(rrb.Grid(*views, name=body))
    scene = rrb.Spatial3DView(origin="/world", name="3D scene")
    layout = rrb.Horizontal(scene, rrb.Tabs(*tabs), column_shares=[1, 1]) if tabs else scene
    return rrb.Blueprint(layout, collapse_panels=False)
