"""Benchmark of the built-in simulator: the free wheelset and the seed's two bogies.

Runs, each end to end through ``frenet.sim.simulate`` (integration, model outputs, exact
kinematics and the Recording) with the contact tables built once beforehand (timed
separately) and cached, as in a session:

* ``wheelset``: the seed's concept demonstration, 300 m of seed-300m at 15 m/s (20 s),
  0.3 m/s initial lateral velocity (target ≥ 50× real time);
* ``three-piece`` and ``y25``: the seed's bogies at 17.4 m/s on seed-300m until the
  front wheelset reaches the end (17.1 s of motion; target ≥ 20× real time).

Reported per run: the best and median wall time of the repeats, right-hand-side calls
and the real-time factor (simulated time / wall time). ``--live`` also times each
bogie while streaming to a Rerun ``.rrd`` file through :class:`frenet.rerun_bridge.
LiveLogger` (throttled: 30 Hz, 10 % of the wall time) from the integrator's per-step hook,
and reports the slow-down against the plain run (target < 20 %) and the logger's own
measured share of the wall time.

Run: ``python benchmarks/simulate.py [--repeats 5] [--live] [--only three-piece]``
"""

from __future__ import annotations

import argparse
import statistics
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

# Run as a script, this folder comes first on sys.path and benchmarks/rerun.py would shadow
# the rerun package that the live logger imports: drop the folder.
_HERE = Path(__file__).resolve().parent
sys.path[:] = [entry for entry in sys.path if Path(entry or ".").resolve() != _HERE]

from frenet.sim import contact_tables, simulate  # noqa: E402
from frenet.sim.bogie import BogieModel  # noqa: E402
from frenet.sim.wheelset import WheelsetModel  # noqa: E402

RUNS: dict[str, dict[str, Any]] = {
    "wheelset": {"speed": 15.0, "target": 50.0},
    "three-piece": {"speed": 17.4, "target": 20.0},
    "y25": {"speed": 17.4, "target": 20.0},
}


class _Counter:
    """Counts right-hand-side calls of both model classes while active."""

    def __init__(self) -> None:
        self.calls = 0
        self._originals = (WheelsetModel.rhs, BogieModel.rhs)

    def __enter__(self) -> _Counter:
        wheelset_rhs, bogie_rhs = self._originals

        def counted_wheelset(model: WheelsetModel, t: float, x: Any) -> Any:
            self.calls += 1
            return wheelset_rhs(model, t, x)

        def counted_bogie(model: BogieModel, t: float, x: Any) -> Any:
            self.calls += 1
            return bogie_rhs(model, t, x)

        WheelsetModel.rhs = counted_wheelset  # type: ignore[method-assign]
        BogieModel.rhs = counted_bogie  # type: ignore[method-assign]
        return self

    def __exit__(self, *exc_info: object) -> None:
        WheelsetModel.rhs, BogieModel.rhs = self._originals  # type: ignore[method-assign]


def _timed(preset: str, repeats: int, **options: Any) -> tuple[list[float], int, float]:
    walls = []
    calls = 0
    duration = 0.0
    for _ in range(repeats):
        with _Counter() as counter:
            start = time.perf_counter()
            recording = simulate(preset, speed=RUNS[preset]["speed"], **options)
            walls.append(time.perf_counter() - start)
        calls = counter.calls
        duration = next(iter(recording)).duration
    return walls, calls, duration


def _live_run(preset: str, path: Path) -> tuple[float, float]:
    """Wall time of a run streamed to ``path`` and the logger's own measured time."""
    from frenet.rerun_bridge import LiveLogger
    from frenet.sim.session import live_sample

    models: list[Any] = []
    start = time.perf_counter()
    with LiveLogger.open(path=path) as live:

        def on_step(t: float, state: Any) -> None:
            if models and live.due():
                positions, series = live_sample(models[0], t, state)
                live.log(t, positions, series)

        simulate(
            preset,
            speed=RUNS[preset]["speed"],
            on_step=on_step,
            model_hook=models.append,
        )
        spent = live.throttle.spent_s
    return time.perf_counter() - start, spent


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--live", action="store_true", help="also time live streaming")
    parser.add_argument("--only", choices=list(RUNS), action="append", help="run only these")
    args = parser.parse_args()
    presets = args.only or list(RUNS)

    for pair in ("apta120-arema140", "p1-uic54"):
        start = time.perf_counter()
        contact_tables(pair, gauge_m=1.435, rail_inclination=None).summary()
        print(f"contact tables {pair} (built once, cached): {time.perf_counter() - start:.2f} s")
    for preset in presets:
        simulate(preset, duration_s=0.5)  # imports and cached grids out of the timed runs
        walls, calls, duration = _timed(preset, args.repeats)
        best, median = min(walls), statistics.median(walls)
        target = RUNS[preset]["target"]
        print(
            f"{preset}: {duration:.1f} s simulated, {calls} rhs calls; wall best {best:.3f} s, "
            f"median {median:.3f} s over {args.repeats}; real-time factor best "
            f"{duration / best:.0f}x, median {duration / median:.0f}x (target {target:.0f}x)"
        )
        if args.live and preset != "wheelset":
            # Interleave plain and streamed runs so that load changes hit both alike.
            with tempfile.TemporaryDirectory() as folder:
                plain, streamed, shares = [], [], []
                for k in range(args.repeats):
                    plain += _timed(preset, 1)[0]
                    wall, spent = _live_run(preset, Path(folder) / f"live{k}.rrd")
                    streamed.append(wall)
                    shares.append(spent / wall)
                size = (Path(folder) / "live0.rrd").stat().st_size
            ratio = statistics.median(streamed) / statistics.median(plain)
            print(
                f"  live to .rrd: wall median {statistics.median(streamed):.3f} s against "
                f"{statistics.median(plain):.3f} s plain (interleaved), slow-down "
                f"{100 * (ratio - 1):+.1f} % (target < 20 %); the logger's own share "
                f"{100 * statistics.median(shares):.1f} % of the wall time; {size / 1e3:.0f} kB"
            )


if __name__ == "__main__":
    main()
