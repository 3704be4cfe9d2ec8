"""Benchmark of the Rerun bridge: bulk logging of a long three-body run to an ``.rrd`` file.

Three wheelsets one wheelbase apart hunt (Y = 3 mm, wavelength 16.45 m) through a 582 m left
curve at 17.4 m/s, sampled at 1 kHz; the Frenet columns come from the toolkit's geometry
and forces on exact derivatives, the track columns (chainage, offsets, bank, track forces,
angle of attack, velocity angle) and the per-wheel contact channels (flange force, tread
normal force, Y/Q) from closed forms, so every series of the recording, and every tab of its
layout, is present. Building the results is not timed; ``save_rrd`` (logging, ranges,
blueprint, flush, fsync and atomic move) is.

Beside it, in the same process and alternating with it, the minimal ``send_columns`` of the
same rows: the temporal columns ``save_rrd`` wrote (read back from its file, untimed), sent
as they are to a new ``.rrd`` file with one ``send_columns`` per entity path, then flushed;
no statics, blueprint, fsync or move. The fsync of that file is timed on its own and said.

Reported: the medians (and spread) of ``--rounds`` alternating runs of each, in wall and
process CPU time, and their ratios; file size, rows per entity kind, and what was
decimated. ``--full`` also times a recording with every sample of every series (no
envelope) for comparison.

``--live`` measures the live logger's cost in a synthetic integration loop (a 3-body,
18-state RK4 step of a damped oscillator chain per iteration, about 50 µs): the loop's wall
time bare, with :class:`frenet.rerun_bridge.LiveLogger` throttled (30 Hz, 10 % budget) to an
``.rrd`` file and to a gRPC server on the loopback (standing in for a viewer), and
unthrottled (every step logged) for contrast.

Run: ``python benchmarks/rerun.py [--samples 1000000] [--rounds 5] [--full] [--live]``
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
from hunting_curve import hunting_in_curve

from frenet.analysis import BodyAnalysis
from frenet.differentiate import Derivatives
from frenet.forces import frenet_forces
from frenet.geometry import frenet_frame
from frenet.rerun_bridge import LiveLogger, RerunOptions, Throttle, save_rrd
from frenet.trajectory import Trajectory

SPEED, RADIUS, AMPLITUDE, WAVELENGTH, RATE_HZ, MASS = 17.4, 582.0, 0.003, 16.45, 1000.0, 1568.0
WHEELBASE, GAUGE, CANT, GRAVITY = 2.591, 1.435, 0.0762, 9.80665

# Run as a script, this file's folder comes first on sys.path and its name would shadow the
# rerun package that frenet.rerun_bridge imports: drop the folder.
_HERE = Path(__file__).resolve().parent
sys.path[:] = [entry for entry in sys.path if Path(entry or ".").resolve() != _HERE]


@dataclass(frozen=True, eq=False)
class BenchResults:
    """The fields of ``frenet.analysis.Results`` that the bridge reads."""

    frames: dict[str, pd.DataFrame]
    summary: pd.DataFrame
    metadata: dict[str, Any]
    bodies: dict[str, Any]


def body_frame(samples: int, lag_m: float, phase: float) -> pd.DataFrame:
    """Columns of one wheelset hunting in the curve, ``lag_m`` behind the leader."""
    path = hunting_in_curve(
        samples,
        rate_hz=RATE_HZ,
        speed=SPEED,
        radius=RADIUS,
        amplitude=AMPLITUDE,
        wavelength=WAVELENGTH,
        lag_m=lag_m,
        phase=phase,
    )
    t, y = path["t"], [path["y"], path["y_dot"]]
    geo = frenet_frame(path["velocity"], path["acceleration"], path["jerk"])
    frc = frenet_forces(geo, MASS)
    body = Trajectory(name="wheelset", t=t, position=path["position"], mass=MASS)
    exact = Derivatives(
        t=t,
        position=path["position"],
        velocity=path["velocity"],
        acceleration=path["acceleration"],
        jerk=path["jerk"],
        method="exact",
        parameters={},
        noise_std_m=0.0,
    )
    bank = np.full(samples, np.arctan(CANT / GAUGE))
    flange_left = np.maximum(0.0, 4e6 * (y[0] - 0.002))
    flange_right = np.maximum(0.0, 4e6 * (-y[0] - 0.002))
    load_left = np.full(samples, 0.5 * MASS * GRAVITY) + 2e6 * y[0]
    load_right = np.full(samples, 0.5 * MASS * GRAVITY) - 2e6 * y[0]
    frenet_columns = BodyAnalysis(body, exact, geo, frc).to_frame()
    track_columns = {
        "s_track_m": SPEED * t - lag_m,
        "lateral_offset_m": y[0],
        "vertical_offset_m": np.zeros(samples),
        "section": np.full(samples, "2:curve"),
        "track_curvature_1pm": np.full(samples, 1 / RADIUS),
        "track_bank_rad": bank,
        "forward_speed_mps": np.full(samples, SPEED),
        "angle_of_attack_rad": np.arctan2(y[1], SPEED),
        "velocity_angle_rad": np.arctan2(y[1], SPEED),
        "track_centrifugal_force_N": np.full(samples, MASS * SPEED**2 / RADIUS),
        "track_gravity_N": MASS * GRAVITY * np.sin(bank),
        "track_balance_speed_mps": np.sqrt(GRAVITY * RADIUS * np.tan(bank)),
        "balance_speed_frenet_mps": frc.balance_speed_path,
        "flange_force_left_N": flange_left,
        "flange_force_right_N": flange_right,
        "normal_force_left_N": load_left,
        "normal_force_right_N": load_right,
        "derailment_quotient_left": flange_left / load_left,
        "derailment_quotient_right": flange_right / load_right,
    }
    return frenet_columns.assign(**track_columns)


def build(samples: int) -> BenchResults:
    names = ("wheelset_1", "wheelset_2", "wheelset_3")
    frames = {
        name: body_frame(samples, WHEELBASE * index, 0.9 * index)
        for index, name in enumerate(names)
    }
    return BenchResults(frames, pd.DataFrame({"body": names}), {}, {})


@dataclass(frozen=True, eq=False)
class EntityColumns:
    """The temporal rows of one entity path as read back: its timelines and components.

    Attributes:
        path: Entity path.
        time_ns: The ``time`` timeline, (R,) timedelta64[ns].
        distance_m: The ``distance_m`` timeline, (R,) int64.
        kind: ``"scalars"``, ``"points"`` or ``"arrows"``.
        data: Scalars (R,); positions (R, 3); or vectors and origins (3R, 3) each.
    """

    path: str
    time_ns: np.ndarray
    distance_m: np.ndarray
    kind: str
    data: tuple[np.ndarray, ...]


def read_columns(path: Path) -> list[EntityColumns]:
    """The temporal columns of a recording, one entry per entity path, in file order."""
    import pyarrow as pa
    from rerun.chunk import RrdReader

    batches: dict[str, list[pa.RecordBatch]] = {}
    for chunk in RrdReader(path).stream():
        if not chunk.is_static:
            batches.setdefault(chunk.entity_path, []).append(chunk.to_record_batch())
    found = []
    for entity, parts in batches.items():
        table = pa.Table.from_batches(parts).combine_chunks()

        def values(name: str, width: int, table: pa.Table = table) -> np.ndarray:
            flat = pa.concat_arrays(table.column(name).chunks).flatten()
            if width > 1:
                flat = flat.flatten()
            array = np.asarray(flat.to_numpy(zero_copy_only=False))
            return array.reshape(-1, width) if width > 1 else array

        names = set(table.column_names)
        if "Scalars:scalars" in names:
            kind, data = "scalars", (values("Scalars:scalars", 1),)
        elif "Points3D:positions" in names:
            kind, data = "points", (values("Points3D:positions", 3),)
        else:
            vectors, origins = values("Arrows3D:vectors", 3), values("Arrows3D:origins", 3)
            kind, data = "arrows", (vectors, origins)
        found.append(
            EntityColumns(
                entity,
                table.column("time").to_numpy(),
                table.column("distance_m").to_numpy(),
                kind,
                data,
            )
        )
    return found


def send_minimal(columns: list[EntityColumns], path: Path) -> tuple[float, float]:
    """Send ``columns`` to a new ``.rrd`` file with one ``send_columns`` each.

    Returns:
        Wall time and process CPU time (all threads) in s.
    """
    import rerun as rr

    start, cpu = time.perf_counter(), time.process_time()
    recording = rr.RecordingStream("frenet-benchmark")
    recording.save(path)
    for entity in columns:
        indexes = [
            rr.TimeColumn("time", duration=entity.time_ns),
            rr.TimeColumn("distance_m", sequence=entity.distance_m),
        ]
        if entity.kind == "scalars":
            data: Any = rr.Scalars.columns(scalars=entity.data[0])
        elif entity.kind == "points":
            data = rr.Points3D.columns(positions=entity.data[0])
        else:
            data = rr.Arrows3D.columns(vectors=entity.data[0], origins=entity.data[1])
            data = data.partition(np.full(len(entity.time_ns), 3))
        recording.send_columns(entity.path, indexes=indexes, columns=data)
    recording.flush()
    recording.disconnect()
    return time.perf_counter() - start, time.process_time() - cpu


def fsync_s(path: Path) -> float:
    """Time the fsync of a written file, in s."""
    start = time.perf_counter()
    descriptor = os.open(path, os.O_RDONLY)
    try:
        os.fsync(descriptor)
    finally:
        os.close(descriptor)
    return time.perf_counter() - start


def _spread(values: list[float]) -> str:
    return f"{statistics.median(values):.3f} s (min {min(values):.3f}, max {max(values):.3f})"


def compare(results: BenchResults, directory: Path, rounds: int) -> None:
    """Alternate ``save_rrd`` and the minimal ``send_columns`` of the same rows; print medians.

    Wall times, and process CPU times (every thread, the SDK's encoder included), which a
    busy machine disturbs less.
    """
    options = RerunOptions()
    reference = directory / "reference.rrd"
    save_rrd(results, reference, options=options, progress=False)
    columns = read_columns(reference)
    reference.unlink()
    times: dict[str, list[float]] = {"save": [], "minimal": [], "fsync": []}
    cpu: dict[str, list[float]] = {"save": [], "minimal": []}
    for round_ in range(rounds):
        path = directory / f"save_{round_}.rrd"
        start, started = time.perf_counter(), time.process_time()
        save_rrd(results, path, options=options, progress=False)
        times["save"].append(time.perf_counter() - start)
        cpu["save"].append(time.process_time() - started)
        path.unlink()
        path = directory / f"minimal_{round_}.rrd"
        wall, spent = send_minimal(columns, path)
        times["minimal"].append(wall)
        cpu["minimal"].append(spent)
        times["fsync"].append(fsync_s(path))
        path.unlink()
    median = {name: statistics.median(values) for name, values in times.items()}
    rows = sum(len(entity.time_ns) for entity in columns)
    print(f"save_rrd, {rounds} rounds alternating with the minimal send_columns of the same rows:")
    print(f"  save_rrd:             {_spread(times['save'])}, CPU {_spread(cpu['save'])}")
    print(
        f"  minimal send_columns: {_spread(times['minimal'])}, CPU {_spread(cpu['minimal'])} "
        f"({len(columns)} entities, {rows} rows)"
    )
    print(f"  fsync of its file:    {_spread(times['fsync'])} (save_rrd fsyncs before its move)")
    print(
        f"  ratio of medians: {median['save'] / median['minimal']:.2f} "
        f"(CPU {statistics.median(cpu['save']) / statistics.median(cpu['minimal']):.2f}; "
        f"{median['save'] / (median['minimal'] + median['fsync']):.2f} against the minimal "
        "with its fsync)"
    )


def run(results: BenchResults, options: RerunOptions, directory: Path, label: str) -> None:
    path = directory / f"{label}.rrd"
    start = time.perf_counter()
    summary = save_rrd(results, path, options=options, progress=False)
    elapsed = time.perf_counter() - start
    size = path.stat().st_size
    first = next(iter(summary.decimation.values()))
    rows = sorted(set(first.series_rows.values()))
    print(
        f"{label:>8}: {elapsed:6.2f} s, {size / 1e6:7.1f} MB; per body {first.samples} samples, "
        f"{len(first.series_rows)} series of {rows[0]}-{rows[-1]} rows "
        f"({'min/max envelope' if first.series_enveloped else 'every sample'}), "
        f"arrows every {first.arrow_stride} samples "
        f"({-(-first.samples // first.arrow_stride)} rows), position every "
        f"{first.position_stride}, trajectory strip every {first.strip_stride}"
    )


def _step(state: np.ndarray, dt: float) -> np.ndarray:
    """One RK4 step of three coupled damped oscillators in 3D (state (6, 3): x and v)."""

    def rate(y: np.ndarray) -> np.ndarray:
        x, v = y[:3], y[3:]
        coupling = np.roll(x, 1, axis=0) + np.roll(x, -1, axis=0) - 2 * x
        return np.concatenate((v, -40.0 * x + 15.0 * coupling - 0.3 * v))

    k1 = rate(state)
    k2 = rate(state + 0.5 * dt * k1)
    k3 = rate(state + 0.5 * dt * k2)
    k4 = rate(state + dt * k3)
    return state + dt / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)


def _loop(steps: int, live: LiveLogger | None) -> tuple[float, int]:
    """Run the synthetic integration; return wall time and the number of samples logged."""
    state = np.zeros((6, 3))
    state[0] = (0.01, 0.02, 0.0)
    names = ("wheelset_1", "wheelset_2", "wheelset_3")
    dt, logged = 1e-3, 0
    start = time.perf_counter()
    for step in range(steps):
        state = _step(state, dt)
        if live is not None and live.due():
            t = step * dt
            positions = {name: state[i] + (SPEED * t, 0.0, 0.0) for i, name in enumerate(names)}
            series = {
                name: {"flange_force_left_N": 1e5 * state[i, 1]} for i, name in enumerate(names)
            }
            logged += live.log(t, positions, series)
    return time.perf_counter() - start, logged


def live_overhead(steps: int, directory: Path, repeats: int) -> None:
    """Time the loop bare and with each logger, interleaved, keeping each case's best run."""
    import rerun as rr

    server = rr.RecordingStream("frenet-benchmark-viewer")
    url = server.serve_grpc()
    cases: list[tuple[str, Any]] = [
        ("bare", None),
        ("file, throttled", lambda: LiveLogger.open(path=directory / "live.rrd")),
        ("gRPC, throttled", lambda: LiveLogger.open(connect=url)),
        (
            "gRPC, every step",
            lambda: LiveLogger.open(
                connect=url, throttle=Throttle(max_rate_hz=1e9, max_overhead=0.999)
            ),
        ),
    ]
    best: dict[str, tuple[float, int, float]] = {}
    try:
        for _ in range(repeats):
            for label, opener in cases:
                live = None if opener is None else opener()
                elapsed, logged = _loop(steps, live)
                spent = 0.0 if live is None else live.throttle.spent_s
                if live is not None:
                    live.close()
                if label not in best or elapsed < best[label][0]:
                    best[label] = (elapsed, logged, spent)
    finally:
        server.disconnect()
    bare = best["bare"][0]
    print(
        f"live loop: {steps} steps, best of {repeats}; bare {bare:.2f} s "
        f"({bare / steps * 1e6:.0f} µs per step)"
    )
    for label, (elapsed, logged, spent) in best.items():
        if label == "bare":
            continue
        print(
            f"  {label:>16}: {elapsed:.2f} s, slowdown {100 * (elapsed / bare - 1):+.1f} %, "
            f"{logged} samples logged ({logged / elapsed:.0f} per s), logging calls took "
            f"{spent:.3f} s ({1e3 * spent / max(logged, 1):.2f} ms per sample)"
        )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--samples", type=int, default=1_000_000, help="samples per body")
    parser.add_argument("--full", action="store_true", help="also log every series sample")
    parser.add_argument("--live", action="store_true", help="measure the live logger's cost")
    parser.add_argument("--steps", type=int, default=40_000, help="live loop steps")
    parser.add_argument("--repeats", type=int, default=5, help="live runs per case (best kept)")
    parser.add_argument(
        "--rounds", type=int, default=5, help="alternating runs of save_rrd and its baseline"
    )
    args = parser.parse_args()
    if args.live:
        with tempfile.TemporaryDirectory() as folder:
            live_overhead(args.steps, Path(folder), args.repeats)
    start = time.perf_counter()
    results = build(args.samples)
    print(f"built 3 bodies x {args.samples} samples in {time.perf_counter() - start:.1f} s")
    with tempfile.TemporaryDirectory() as folder:
        compare(results, Path(folder), args.rounds)
        run(results, RerunOptions(), Path(folder), "default")
        if args.full:
            run(results, RerunOptions(max_series_rows=None), Path(folder), "full")


if __name__ == "__main__":
    main()
