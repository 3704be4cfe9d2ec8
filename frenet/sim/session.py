"""What a simulator run uses and shows: its parameter values, its summary, its live view.

Parameters come from the preset (:func:`frenet.sim.run.parameter_table`), then a parameter
file, then ``KEY=VALUE`` items, then the recording rate (:func:`run_values`), each within
its physical range; :func:`speed_option` and :func:`check_samples` bound the speed and the
size of the recording before anything is simulated;
:func:`write_params` writes the parameters such a run uses to a file to edit and pass back.
:func:`live_sample` turns a running model's state into body positions and series for a
live viewer; :func:`summary_lines` describes a finished run in a few lines.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from frenet.errors import UsageError, shorten
from frenet.trajectory import Recording

if TYPE_CHECKING:
    from frenet.sim.params import ParameterTable

__all__ = [
    "MAX_SAMPLES",
    "SPEED_RANGE_MPS",
    "check_samples",
    "live_sample",
    "planned_duration",
    "positive",
    "run_values",
    "speed_option",
    "summary_lines",
    "write_params",
]

#: Forward speeds a run may have, in m/s (walking pace to 540 km/h).
SPEED_RANGE_MPS: tuple[float, float] = (0.1, 150.0)

#: Most samples per body a run may record (duration × rate): 10 million rows.
MAX_SAMPLES = 10_000_000


def planned_duration(preset: str, track: Any, speed: float, values: dict[str, Any]) -> float:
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


def positive(value: float | None, option: str, unit: str) -> float | None:
    """Return ``value`` as a float, None when not given.

    Raises:
        UsageError: If it is not a positive finite number of ``unit``.
    """
    if value is None:
        return None
    if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
        raise UsageError(f"{option} must be a positive number of {unit}, got {value!r}")
    return float(value)


def speed_option(value: float | None) -> float | None:
    """Return ``--speed`` in m/s (None when not given).

    Raises:
        UsageError: If it is not a positive number within :data:`SPEED_RANGE_MPS`.
    """
    speed = positive(value, "--speed", "m/s")
    low, high = SPEED_RANGE_MPS
    if speed is not None and not low <= speed <= high:
        raise UsageError(
            f"--speed {shorten(value)} is outside the physical range ≥ {low:g} and ≤ {high:g} m/s"
        )
    return speed


def run_values(
    table: ParameterTable, sets: Sequence[str], params: Path | None, rate_hz: float | None
) -> dict[str, Any]:
    """The overrides of a run in SI: the parameter file, then ``sets``, then the rate.

    Every value is within its physical range (:meth:`~frenet.sim.params.Parameter.limits`),
    ``--rate`` too.

    Raises:
        DataError: For a bad parameter file.
        UsageError: For a bad ``--set`` item or rate.
    """
    from frenet.sim.params import parse_sets, read_params_file

    values: dict[str, Any] = {}
    if params is not None:
        values.update(read_params_file(params, table))
    values.update(parse_sets(table, sets))
    rate = positive(rate_hz, "--rate", "Hz")
    if rate is not None:
        rate_parameter = table.parameters["sample_rate_hz"]
        values["sample_rate_hz"] = rate_parameter.coerce(rate, "--rate", UsageError)
    return values


def check_samples(table: ParameterTable, values: dict[str, Any], duration_s: float) -> None:
    """Refuse a run that would record more than :data:`MAX_SAMPLES` samples per body.

    Args:
        table: The preset's parameters.
        values: The run's overrides in SI (:func:`run_values`).
        duration_s: The simulated time in s (:func:`planned_duration`).

    Raises:
        UsageError: If duration × recording rate exceeds :data:`MAX_SAMPLES`.
    """
    rate = float({**table.defaults(), **values}["sample_rate_hz"])
    samples = duration_s * rate
    if samples > MAX_SAMPLES:
        raise UsageError(
            f"the run would record {samples:.3g} samples per body ({duration_s:.3g} s at "
            f"{rate:g} Hz); at most {MAX_SAMPLES:.0e}: lower the rate (--rate, "
            "sample_rate_hz) or the duration (duration_s)"
        )


def write_params(
    preset: str,
    path: Path,
    *,
    sets: Sequence[str] = (),
    params: Path | None = None,
    rate_hz: float | None = None,
) -> Path:
    """Write the parameters a run would use (values, units, sources) to a YAML or JSON file.

    The values are those ``frenet simulate`` with the same ``sets``, ``params`` and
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
    return write_params_file(path, table, run_values(table, sets, params, rate_hz))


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
