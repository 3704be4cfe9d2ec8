"""The ``frenet simulate`` verb: run a preset, show progress, stream it live, write it out.

:func:`run_simulate` does everything the command line asks for; the CLI parses its
options and calls it. Parameters come from the preset (:func:`frenet.sim.run.parameter_table`),
then a parameter file (``--params``), then ``--set KEY=VALUE`` items, then ``--rate``.
Outputs by suffix: ``.mcap`` (ROS 2 CDR Odometry and AccelStamped on ``/<body>/odom`` and
``/<body>/accel``, with the masses and the track as frenet metadata, so that
``frenet analyze OUT.mcap`` needs no options), ``.csv`` (one file, masses but no track),
``.bag`` (ROS 1), or a directory (a ROS 2 bag; an existing directory is replaced only if
it is a ROS 2 bag or empty). :func:`write_params` writes the parameters a run would use
(the preset's, with the same ``--params``, ``--set`` and ``--rate`` applied) to a file to
edit and pass back with ``--params``.

With ``spawn``/``connect`` (or ``live_rrd``) the run streams while it integrates: after
each accepted step a throttled :class:`frenet.rerun_bridge.LiveLogger` logs every body's
position and its lateral offset and yaw (and the flange gaps of the wheelsets).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from frenet.errors import UsageError
from frenet.trajectory import Recording

if TYPE_CHECKING:
    from frenet.sim.params import ParameterTable

__all__ = ["OUTPUT_SUFFIXES", "live_sample", "run_simulate", "summary_lines", "write_params"]

#: Output kinds by suffix; anything without a suffix (or an existing directory) is a ROS 2 bag.
OUTPUT_SUFFIXES = {".mcap": "mcap", ".csv": "csv", ".bag": "ros1"}


def _output_kind(path: Path) -> str:
    """Return ``"mcap"``, ``"csv"``, ``"ros1"`` or ``"ros2"`` for an output path.

    Raises:
        UsageError: If the suffix is unknown, the directory to write in does not exist,
            or a directory output would replace a directory that is not a ROS 2 bag.
    """
    suffix = path.suffix.lower()
    if path.is_dir() or not suffix:
        if path.is_dir() and any(path.iterdir()) and not (path / "metadata.yaml").is_file():
            raise UsageError(
                f"{path}: exists and is not a ROS 2 bag; refusing to replace it (name a new "
                "directory, or a .mcap, .csv or .bag file)"
            )
        kind = "ros2"
    elif suffix in OUTPUT_SUFFIXES:
        kind = OUTPUT_SUFFIXES[suffix]
    else:
        raise UsageError(
            f"{path}: unknown output kind {suffix!r}; write .mcap, .csv, .bag or a directory "
            "(ROS 2 bag)"
        )
    if not path.parent.is_dir():
        raise UsageError(f"{path}: output directory {str(path.parent)!r} does not exist")
    return kind


def _write(recording: Recording, path: Path, kind: str) -> None:
    if kind == "csv":
        from ingest.csv import write_csv

        write_csv(recording, path)
        return
    from ingest import writers

    if kind == "mcap":
        writers.write_mcap(recording, path)
    elif kind == "ros1":
        writers.write_ros1_bag(recording, path)
    else:
        writers.write_ros2_bag(recording, path)


def _planned_duration(preset: str, track: Any, speed: float, values: dict[str, Any]) -> float:
    """Simulated time in s the run will cover (for the progress bar)."""
    from frenet.sim.bogie_run import BOGIE_PRESETS, PARAMETER_TABLES

    if preset in BOGIE_PRESETS:
        chosen = {**PARAMETER_TABLES[preset].defaults(), **values}
        a = 0.5 * float(chosen["wheelbase_m"])
        start = a if chosen["start_m"] is None else float(chosen["start_m"])
        longest = (track.length - start - a) / speed
    else:
        longest = (track.length - float(values.get("start_m", 0.0))) / speed
    duration = values.get("duration_s")
    planned = longest if duration is None else min(float(duration), longest)
    return max(float(planned), 0.0)


def live_sample(
    model: Any, t: float, state: Any
) -> tuple[dict[str, Any], dict[str, dict[str, float]]]:
    """Return body positions (m, world) and series for a live view of a running model.

    Args:
        model: A :class:`~frenet.sim.wheelset.WheelsetModel` (body ``"wheelset"``) or a
            :class:`~frenet.sim.bogie.BogieModel`.
        t: Simulation time in s.
        state: The state vector.

    Returns:
        ``({body: position (3,)}, {body: {series: value}})``: positions of the body
        centres (wheelsets at their table height), their lateral offset and yaw, and the
        flange gaps of the wheelsets.
    """
    x = np.asarray(state, dtype=np.float64)
    wheelsets = getattr(model, "wheelsets", None)
    entries: list[tuple[str, float, float, float, float]] = []
    gaps: dict[str, tuple[float, float]] = {}
    if wheelsets is None:
        names, wheelsets, starts, bodies = ["wheelset"], [model], [model.start], []
    else:
        names = list(model.wheelset_names)
        starts = [ws.start for ws in wheelsets]
        bodies = list(zip(model.suspension.bodies, model.body_slices, strict=True))
    for i, (name, ws, start) in enumerate(zip(names, wheelsets, starts, strict=True)):
        y, psi = float(x[5 * i]), float(x[5 * i + 1])
        row = ws.tables.at(y)
        gaps[name] = (row["gap_f_left"], row["gap_f_right"])
        entries.append((name, start + ws.speed * t, y, row["height"], psi))
    for body, (index, count) in bodies:
        u = float(x[index + 2]) if count == 3 else 0.0
        s = model.start + model.speed * t + u
        y, psi = float(x[index]), float(x[index + 1])
        entries.append((body.name, s, body.lateral_base_m + y, body.height_m, psi))
    track = model.track
    chainage = np.clip([entry[1] for entry in entries], 0.0, track.length)
    frame = track.evaluate(chainage)
    positions: dict[str, Any] = {}
    series: dict[str, dict[str, float]] = {}
    for k, (name, _, lateral, height, psi) in enumerate(entries):
        positions[name] = frame.position[k] + lateral * frame.lateral[k] + height * frame.up[k]
        offset = lateral - (0.0 if k < len(names) else bodies[k - len(names)][0].lateral_base_m)
        series[name] = {"lateral_offset_m": offset, "yaw_rad": psi}
        if name in gaps:
            series[name]["flange_gap_left_m"], series[name]["flange_gap_right_m"] = gaps[name]
    return positions, series


def _positive(value: float | None, option: str, unit: str) -> float | None:
    if value is None:
        return None
    if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
        raise UsageError(f"{option} must be a positive number of {unit}, got {value!r}")
    return float(value)


def _run_values(
    table: ParameterTable, sets: Sequence[str], params: Path | None, rate_hz: float | None
) -> dict[str, Any]:
    """The overrides of a run in SI: the parameter file, then ``sets``, then the rate."""
    from frenet.sim.params import parse_sets, read_params_file

    values: dict[str, Any] = {}
    if params is not None:
        values.update(read_params_file(params, table))
    values.update(parse_sets(table, sets))
    rate = _positive(rate_hz, "--rate", "Hz")
    if rate is not None:
        values["sample_rate_hz"] = rate
    return values


def run_simulate(
    preset: str,
    *,
    track: str | None = None,
    speed: float | None = None,
    rate_hz: float | None = None,
    sets: Sequence[str] = (),
    params: Path | None = None,
    out: Path | None = None,
    spawn: bool = False,
    connect: str | None = None,
    progress: bool | None = None,
    live_rrd: Path | None = None,
) -> Recording:
    """Run ``frenet simulate PRESET ...`` and return the recording.

    Args:
        preset: A preset of :data:`frenet.sim.PRESETS` (``three-piece``, ``y25``,
            ``wheelset``...).
        track: Track preset name or track file (default ``seed-300m``).
        speed: Forward speed in m/s (default: the preset's, 17.4 for the bogies).
        rate_hz: Recording rate in Hz (default 200).
        sets: ``KEY=VALUE`` overrides (values in SI or ``"<number> <unit>"``).
        params: A YAML or JSON parameter file (applied before ``sets``).
        out: Output file or directory (module docstring); None writes nothing.
        spawn: Stream to a new Rerun viewer while simulating.
        connect: Stream to the Rerun viewer at this URL while simulating.
        progress: Show a progress bar (None: only on a terminal).
        live_rrd: Write the live stream to this ``.rrd`` file instead of a viewer.

    Returns:
        The simulated recording.

    Raises:
        UsageError: For an unknown preset, option, output kind or a bad ``--set`` item,
            a viewer that cannot be reached, or a run that fails.
        DataError: For a bad parameter file (one line naming the file and the key).
    """
    from frenet.progress import progress_bar
    from frenet.sim.run import DEFAULT_SPEEDS_MPS, parameter_table, simulate
    from frenet.track import resolve_track

    values = _run_values(parameter_table(preset), sets, params, rate_hz)
    speed_mps = _positive(speed, "--speed", "m/s")
    speed_mps = DEFAULT_SPEEDS_MPS[preset] if speed_mps is None else speed_mps
    track_model = resolve_track(track or "seed-300m")
    kind = None if out is None else _output_kind(Path(out))
    if sum((spawn, connect is not None, live_rrd is not None)) > 1:
        raise UsageError("give at most one of --spawn, --connect and a live .rrd file")
    live = None
    if spawn or connect is not None or live_rrd is not None:
        from frenet.rerun_bridge import LiveLogger

        live = LiveLogger.open(spawn=spawn, connect=connect, path=live_rrd, track=track_model)
    models: list[Any] = []

    def on_step(t: float, state: Any) -> None:
        if live is not None and models and live.due():
            positions, series = live_sample(models[0], t, state)
            live.log(t, positions, series)

    total = _planned_duration(preset, track_model, speed_mps, values)
    try:
        with progress_bar(f"simulating {preset}", total, enabled=progress) as advance:
            recording = simulate(
                preset,
                track_model,
                speed_mps,
                on_step=on_step if live is not None else None,
                progress=advance,
                model_hook=models.append,
                **values,
            )
    finally:
        if live is not None:
            live.close()
    if out is not None and kind is not None:
        _write(recording, Path(out), kind)
    return recording


def write_params(
    preset: str,
    path: Path,
    *,
    sets: Sequence[str] = (),
    params: Path | None = None,
    rate_hz: float | None = None,
) -> Path:
    """Write the parameters a run would use (values, units, sources) to a YAML or JSON file.

    The values are those :func:`run_simulate` with the same ``sets``, ``params`` and
    ``rate_hz`` runs with: the preset's defaults, then the file, then the ``sets``, then
    the rate; passing the file back as ``params`` gives the same run.

    Args:
        preset: Simulation preset name, e.g. ``"y25"``.
        path: Target file, ``.yaml``, ``.yml`` or ``.json``.
        sets: ``KEY=VALUE`` overrides (values in SI or ``"<number> <unit>"``).
        params: A YAML or JSON parameter file (applied before ``sets``).
        rate_hz: Recording rate in Hz (``sample_rate_hz``; default: as set).

    Returns:
        The path written.

    Raises:
        UsageError: For an unknown preset, a bad ``--set`` item or rate, a suffix other
            than .yaml/.yml/.json or a missing directory.
        DataError: For a bad parameter file (one line naming the file and the key).
    """
    from frenet.sim.params import write_params_file
    from frenet.sim.run import parameter_table

    table = parameter_table(preset)
    return write_params_file(path, table, _run_values(table, sets, params, rate_hz))


def summary_lines(recording: Recording) -> list[str]:
    """Return a short text summary of a simulated recording, one line per body."""
    lines = []
    for body in recording:
        channels = body.metadata.get("channels", {})
        text = f"{body.name}: {len(body)} samples over {body.duration:.2f} s, {body.mass:g} kg"
        if "flange_contact_left" in channels:
            rate = 1.0 / float(np.median(np.diff(body.t))) if len(body) > 1 else math.nan
            contact = [
                float(np.count_nonzero(channels[f"flange_contact_{side}"])) / rate
                for side in ("left", "right")
            ]
            force = max(
                float(np.max(channels["flange_force_left_N"])),
                float(np.max(channels["flange_force_right_N"])),
            )
            offset = float(np.max(np.abs(channels["lateral_offset_m"]))) * 1e3
            text += (
                f"; flange contact left {contact[0]:.2f} s, right {contact[1]:.2f} s, "
                f"peak flange force {force / 1e3:.1f} kN, peak |y| {offset:.1f} mm"
            )
        lines.append(text)
    return lines
