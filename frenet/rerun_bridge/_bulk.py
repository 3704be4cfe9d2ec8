"""Bulk logging of analysis results: scene, track and time series, to a file or a viewer."""

from __future__ import annotations

import math
import os
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np
import pandas as pd
from numpy.typing import NDArray

from frenet.errors import DataError, UsageError
from frenet.rerun_bridge._layout import (
    CENTRIFUGAL_COLOUR,
    DISTANCE_TIMELINE,
    FRAME_COLOURS,
    GRAVITY_COLOUR,
    RAIL_COLOUR,
    SECTION_COLOURS,
    SERIES_PLOTS,
    TIME_TIMELINE,
    FloatArray,
    IntArray,
    RerunOptions,
    _body_colour,
    _column,
    _entity_part,
    envelope_indices,
    results_blueprint,
    stride_for,
)

if TYPE_CHECKING:
    from frenet.analysis import Results
    from frenet.track.base import TrackModel

APPLICATION_ID = "frenet"


@dataclass(frozen=True)
class BodyDecimation:
    """What was decimated for one body.

    Attributes:
        samples: Samples in the results.
        arrow_stride: Arrows are on every ``arrow_stride``-th sample.
        position_stride: The position point is on every ``position_stride``-th sample.
        strip_stride: The trajectory strip takes every ``strip_stride``-th sample.
        series_rows: Rows logged per series entity path (equal to ``samples`` when the
            series is complete; fewer when it was reduced to its envelope).
    """

    samples: int
    arrow_stride: int
    position_stride: int
    strip_stride: int
    series_rows: Mapping[str, int] = field(default_factory=dict)

    @property
    def series_enveloped(self) -> bool:
        """Whether any series was reduced to its min/max envelope."""
        return any(rows < self.samples for rows in self.series_rows.values())


@dataclass(frozen=True)
class RerunSummary:
    """What :func:`log_results` logged.

    Attributes:
        entity_paths: Every entity path logged, in order.
        decimation: Per body, what was decimated.
        options: The options used.
    """

    entity_paths: tuple[str, ...]
    decimation: Mapping[str, BodyDecimation]
    options: RerunOptions


# --- helpers -----------------------------------------------------------------------------


def _section_kind(label: str) -> str:
    kind = label.partition(":")[2] or label
    return kind if kind in SECTION_COLOURS else "other"


def _vectors(frame: pd.DataFrame, prefix: str, unit: str = "") -> FloatArray | None:
    """The columns ``{prefix}_x{unit}``, ``_y``, ``_z`` as (N, 3), or None if absent."""
    names = [f"{prefix}_{axis}{unit}" for axis in "xyz"]
    if not all(name in frame.columns for name in names):
        return None
    return np.column_stack([np.asarray(frame[name], dtype=np.float64) for name in names])


def _positions(frame: pd.DataFrame, body: str) -> FloatArray:
    if not all(name in frame.columns for name in ("x_m", "y_m", "z_m")):
        raise DataError(f"results of body {body!r} lack the position columns x_m, y_m, z_m")
    return np.column_stack(
        [np.asarray(frame[name], dtype=np.float64) for name in ("x_m", "y_m", "z_m")]
    )


def _start_offsets_s(results: Results) -> dict[str, float]:
    """Per body, its first sample's time in s after the earliest body's first sample."""
    bodies = getattr(results, "bodies", {}) or {}
    starts = {
        name: int(bodies[name].trajectory.start_ns)
        for name in results.frames
        if name in bodies and getattr(bodies[name], "trajectory", None) is not None
    }
    if len(starts) != len(results.frames):
        return dict.fromkeys(results.frames, 0.0)
    first = min(starts.values(), default=0)
    return {name: (start - first) * 1e-9 for name, start in starts.items()}


def _distance_mm(frame: pd.DataFrame) -> NDArray[np.int64]:
    """The distance timeline of a body in mm (see :mod:`frenet.rerun_bridge`)."""
    for name in ("s_track_m", "s_m"):
        if name not in frame.columns:
            continue
        values = np.asarray(frame[name], dtype=np.float64)
        finite = np.isfinite(values)
        if not finite.any():
            continue
        if not finite.all():
            rows = np.arange(len(values))
            values = np.interp(rows, rows[finite], values[finite])
        return np.round(values * 1e3).astype(np.int64)
    return np.zeros(len(frame), dtype=np.int64)


@dataclass(frozen=True, eq=False)
class _Timelines:
    """Both timelines of one body: time in ns and distance in mm, (N,) each."""

    time_ns: NDArray[np.int64]
    distance_mm: NDArray[np.int64]

    def columns(self, rows: IntArray | slice | None = None) -> list[Any]:
        import rerun as rr

        index = slice(None) if rows is None else rows
        return [
            rr.TimeColumn(TIME_TIMELINE, duration=self.time_ns[index].astype("timedelta64[ns]")),
            rr.TimeColumn(DISTANCE_TIMELINE, sequence=self.distance_mm[index]),
        ]


def _timelines(frame: pd.DataFrame, offset_s: float) -> _Timelines:
    seconds = np.asarray(frame["time_s"], dtype=np.float64) + offset_s
    return _Timelines(np.round(seconds * 1e9).astype(np.int64), _distance_mm(frame))


def _nan_to_zero(vectors: FloatArray) -> FloatArray:
    return np.where(np.isfinite(vectors), vectors, 0.0)


# --- track -------------------------------------------------------------------------------


def _log_track(recording: Any, track: TrackModel, options: RerunOptions) -> list[str]:
    """Log the centreline per section and both rails as static line strips."""
    import rerun as rr

    length = float(track.length)
    step = max(options.track_step_m, length / 20_000)
    starts = np.asarray(track.section_starts_m, dtype=np.float64)
    ends = np.append(starts[1:], length)
    strips, colours, labels, chainages = [], [], [], []
    for start, end, label in zip(starts, ends, track.section_labels, strict=True):
        count = max(2, math.ceil((end - start) / step) + 1)
        s = np.linspace(start, end, count)
        chainages.append(s)
        strips.append(track.evaluate(s).position)
        colours.append(SECTION_COLOURS[_section_kind(label)])
        labels.append(label)
    recording.log(
        "world/track/centreline",
        rr.LineStrips3D(strips, colors=colours, labels=labels, radii=0.05),
        static=True,
    )
    state = track.evaluate(np.unique(np.concatenate(chainages)))
    half_gauge = 0.5 * float(track.gauge_m)
    offset = half_gauge * state.lateral
    rails = [state.position + offset, state.position - offset]
    recording.log(
        "world/track/rails",
        rr.LineStrips3D(
            rails, colors=[RAIL_COLOUR, RAIL_COLOUR], labels=["left rail", "right rail"], radii=0.03
        ),
        static=True,
    )
    return ["/world/track/centreline", "/world/track/rails"]


# --- bulk logging ------------------------------------------------------------------------


def _log_scene(
    recording: Any,
    body: str,
    index: int,
    frame: pd.DataFrame,
    timelines: _Timelines,
    options: RerunOptions,
) -> tuple[list[str], dict[str, int]]:
    """Log a body's trajectory, position, Frenet frame and force arrows."""
    import rerun as rr

    root = f"world/bodies/{_entity_part(body)}"
    count = len(frame)
    position = _positions(frame, body)
    colour = _body_colour(index)
    paths: list[str] = []
    strides: dict[str, int] = {}

    strides["strip"] = stride_for(count, options.max_strip_points)
    strip = position[:: strides["strip"]]
    strip = strip[np.isfinite(strip).all(axis=1)]
    recording.log(
        f"{root}/trajectory",
        rr.LineStrips3D([strip], colors=[colour], labels=[body], radii=0.02),
        static=True,
    )
    paths.append(f"/{root}/trajectory")

    strides["position"] = stride_for(count, options.max_position_rows)
    rows = np.arange(0, count, strides["position"])
    recording.log(
        f"{root}/position", rr.Points3D.from_fields(colors=[colour], radii=0.15), static=True
    )
    recording.send_columns(
        f"{root}/position",
        indexes=timelines.columns(rows),
        columns=rr.Points3D.columns(positions=position[rows]),
    )
    paths.append(f"/{root}/position")

    strides["arrow"] = stride_for(count, options.max_arrow_samples)
    rows = np.arange(0, count, strides["arrow"])
    origins = position[rows]
    frame_vectors = [_vectors(frame, name) for name in ("tangent", "normal", "binormal")]
    if all(vectors is not None for vectors in frame_vectors):
        stacked = np.stack(
            [_nan_to_zero(vectors[rows]) for vectors in frame_vectors if vectors is not None],
            axis=1,
        )
        recording.log(
            f"{root}/frenet_frame",
            rr.Arrows3D.from_fields(colors=list(FRAME_COLOURS), labels=["t", "n_s", "b"]),
            static=True,
        )
        recording.send_columns(
            f"{root}/frenet_frame",
            indexes=timelines.columns(rows),
            columns=rr.Arrows3D.columns(
                vectors=(options.frame_arrow_m * stacked).reshape(-1, 3),
                origins=np.repeat(origins, 3, axis=0),
            ).partition(np.full(len(rows), 3)),
        )
        paths.append(f"/{root}/frenet_frame")
    centrifugal = _vectors(frame, "centrifugal", "_N")
    normal = frame_vectors[1]
    gravity = _column("gravity_motion_plane_N")(frame)
    if (
        centrifugal is not None
        and normal is not None
        and gravity is not None
        and np.isfinite(centrifugal).any()
    ):
        forces = np.stack(
            [_nan_to_zero(centrifugal[rows]), _nan_to_zero(gravity[rows, None] * normal[rows])],
            axis=1,
        )
        recording.log(
            f"{root}/forces",
            rr.Arrows3D.from_fields(
                colors=[CENTRIFUGAL_COLOUR, GRAVITY_COLOUR],
                labels=["centrifugal", "gravity (motion plane)"],
            ),
            static=True,
        )
        recording.send_columns(
            f"{root}/forces",
            indexes=timelines.columns(rows),
            columns=rr.Arrows3D.columns(
                vectors=(1e-3 * options.force_arrow_m_per_kilonewton * forces).reshape(-1, 3),
                origins=np.repeat(origins, 2, axis=0),
            ).partition(np.full(len(rows), 2)),
        )
        paths.append(f"/{root}/forces")
    return paths, strides


def _log_series(
    recording: Any,
    body: str,
    frame: pd.DataFrame,
    timelines: _Timelines,
    options: RerunOptions,
) -> dict[str, int]:
    """Log the time series of a body; return rows per entity path."""
    import rerun as rr

    logged: dict[str, int] = {}
    for plot in SERIES_PLOTS:
        for spec in plot.series:
            values = spec.source(frame)
            if values is None or not np.isfinite(values).any():
                continue
            path = f"series/{_entity_part(body)}/{plot.name}/{spec.name}"
            rows = envelope_indices(values, options.max_series_rows)
            recording.log(path, rr.SeriesLines(names=spec.label, colors=[spec.colour]), static=True)
            recording.send_columns(
                path,
                indexes=timelines.columns(rows),
                columns=rr.Scalars.columns(scalars=values[rows]),
            )
            logged[f"/{path}"] = len(rows)
    return logged


def _info_text(summary: RerunSummary, has_track: bool) -> str:
    options = summary.options
    lines = [
        "# frenet analysis",
        "",
        "Timelines: `time` (s since the earliest body's first sample) and `distance_mm` "
        + ("(track chainage s_track in mm)." if has_track else "(arc length s in mm)."),
        "",
        f"Frenet frame arrows t (red), n_s (green), b (blue): {options.frame_arrow_m:g} m long.",
        "Force arrows (centrifugal orange, motion-plane gravity purple): "
        f"{options.force_arrow_m_per_kilonewton:g} m per kN.",
        "",
        "## Decimation",
        "",
        "| body | samples | arrows every | position every | trajectory every | series |",
        "| --- | --- | --- | --- | --- | --- |",
    ]
    for body, decimation in summary.decimation.items():
        series = (
            f"min/max envelope, ≤ {options.max_series_rows} rows each"
            if decimation.series_enveloped
            else "every sample"
        )
        lines.append(
            f"| {body} | {decimation.samples} | {decimation.arrow_stride} | "
            f"{decimation.position_stride} | {decimation.strip_stride} | {series} |"
        )
    return "\n".join(lines) + "\n"


def log_results(
    results: Results,
    recording: Any,
    *,
    track: TrackModel | None = None,
    options: RerunOptions | None = None,
    progress: bool | None = None,
) -> RerunSummary:
    """Log analysis results to a Rerun recording stream, whole columns at a time.

    Args:
        results: Output of :func:`frenet.analyze`; columns that are absent (track-relative,
            forces without mass, flange forces) are skipped.
        recording: A ``rerun.RecordingStream`` (with its sink already set).
        track: The track to draw (centreline per section and rails), or None.
        options: Scales and decimation caps.
        progress: Show a progress bar (None: only when stdout is a terminal).

    Returns:
        What was logged and decimated.

    Raises:
        DataError: If a body's results lack the time or position columns.
    """
    import rerun as rr

    from frenet.progress import progress_bar

    options = options or RerunOptions()
    offsets = _start_offsets_s(results)
    recording.log("world", rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
    paths: list[str] = []
    if track is not None:
        paths += _log_track(recording, track, options)
    decimation: dict[str, BodyDecimation] = {}
    series_paths: list[str] = []
    with progress_bar("Rerun", total=len(results.frames), enabled=progress) as advance:
        for index, (body, frame) in enumerate(results.frames.items()):
            if "time_s" not in frame.columns:
                raise DataError(f"results of body {body!r} lack the time_s column")
            timelines = _timelines(frame, offsets[body])
            scene_paths, strides = _log_scene(recording, body, index, frame, timelines, options)
            rows = _log_series(recording, body, frame, timelines, options)
            paths += scene_paths + list(rows)
            series_paths += list(rows)
            decimation[body] = BodyDecimation(
                samples=len(frame),
                arrow_stride=strides["arrow"],
                position_stride=strides["position"],
                strip_stride=strides["strip"],
                series_rows=rows,
            )
            advance(1)
    summary = RerunSummary(tuple([*paths, "/info"]), decimation, options)
    recording.log(
        "info",
        rr.TextDocument(_info_text(summary, track is not None), media_type=rr.MediaType.MARKDOWN),
        static=True,
    )
    recording.send_property(
        "frenet",
        rr.AnyValues(
            bodies=list(decimation),
            samples=[d.samples for d in decimation.values()],
            arrow_stride=[d.arrow_stride for d in decimation.values()],
            position_stride=[d.position_stride for d in decimation.values()],
            strip_stride=[d.strip_stride for d in decimation.values()],
            series_enveloped=[d.series_enveloped for d in decimation.values()],
            frame_arrow_m=options.frame_arrow_m,
            force_arrow_m_per_kilonewton=options.force_arrow_m_per_kilonewton,
        ),
    )
    recording.send_blueprint(results_blueprint(series_paths, list(results.frames)))
    return summary


def _new_recording(application_id: str) -> Any:
    import rerun as rr

    return rr.RecordingStream(application_id)


def save_rrd(
    results: Results,
    path: str | os.PathLike[str],
    *,
    track: TrackModel | None = None,
    options: RerunOptions | None = None,
    application_id: str = APPLICATION_ID,
    progress: bool | None = None,
) -> RerunSummary:
    """Write results as a Rerun recording (``.rrd``) atomically, with its blueprint.

    Args:
        results: Output of :func:`frenet.analyze`.
        path: The ``.rrd`` file to write.
        track: The track to draw, or None.
        options: Scales and decimation caps.
        application_id: Rerun application id (the viewer groups recordings by it).
        progress: Show a progress bar (None: only when stdout is a terminal).

    Returns:
        What was logged and decimated.

    Raises:
        UsageError: If the output directory does not exist.
    """
    from frenet.fileio import atomic_path

    with atomic_path(path) as temporary:
        recording = _new_recording(application_id)
        recording.save(temporary)
        try:
            summary = log_results(
                results, recording, track=track, options=options, progress=progress
            )
            recording.flush()
        finally:
            recording.disconnect()
    return summary


def _connect(recording: Any, *, spawn: bool, connect: str | None, blueprint: Any = None) -> None:
    """Point a recording at a spawned viewer or at a viewer's URL."""
    if spawn == (connect is not None):
        raise UsageError("give either spawn=True or connect=URL")
    try:
        if spawn:
            recording.spawn(default_blueprint=blueprint)
        else:
            recording.connect_grpc(connect, default_blueprint=blueprint)
    except (RuntimeError, OSError, ValueError) as error:
        where = "start the Rerun viewer" if spawn else f"connect to the Rerun viewer at {connect}"
        raise UsageError(f"cannot {where}: {error}") from None


def stream_results(
    results: Results,
    *,
    spawn: bool = False,
    connect: str | None = None,
    track: TrackModel | None = None,
    options: RerunOptions | None = None,
    application_id: str = APPLICATION_ID,
    progress: bool | None = None,
) -> RerunSummary:
    """Send results to a Rerun viewer: a new one (``spawn``) or one at a URL (``connect``).

    Args:
        results: Output of :func:`frenet.analyze`.
        spawn: Start a viewer process and stream to it.
        connect: URL of a running viewer, e.g. ``rerun+http://127.0.0.1:9876/proxy``.
        track: The track to draw, or None.
        options: Scales and decimation caps.
        application_id: Rerun application id.
        progress: Show a progress bar (None: only when stdout is a terminal).

    Returns:
        What was logged and decimated.

    Raises:
        UsageError: If both or neither of ``spawn`` and ``connect`` are given, the viewer
            cannot be started, or the URL is invalid or unreachable.
    """
    recording = _new_recording(application_id)
    _connect(recording, spawn=spawn, connect=connect)
    try:
        summary = log_results(results, recording, track=track, options=options, progress=progress)
        recording.flush()
    except RuntimeError as error:
        viewer = "the spawned Rerun viewer" if spawn else f"the Rerun viewer at {connect}"
        raise UsageError(f"cannot stream to {viewer}: {error}") from None
    finally:
        recording.disconnect()
    return summary
