"""Benchmark of the core pipeline: differentiation, Frenet geometry and forces.

The truth is a wheelset-like path: a 582 m left curve with a hunting lateral offset
Y sin(ωt) (Y = 5 mm, wavelength 16.45 m) at 15 m/s, sampled at 1 kHz, with exact
derivatives. Noisy copies (1 mm and 1 cm, seeded) go through each differentiation method.

Reported per method and noise level: wall time of differentiation + geometry + forces,
peak traced memory, and the RMS and median curvature errors against the truth (interior
samples, 1 % trimmed at each end). "best-tuned" is the best of a sweep of Savitzky–Golay
windows and spline cutoffs, the yardstick for ``auto``.

The last table sets the whole ``frenet.analyze_arrays`` call (auto smoothing, tables and
summary included) on the 1 mm case beside :func:`numpy_baseline`, the same mathematics in
plain numpy, run alternately in this process: median wall time, median peak traced
memory (a separate traced run, so the timing is untraced) and the RMS curvature error.

Run: ``python benchmarks/core.py [--samples 1000000] [--methods auto,savgol,finite]
[--baseline-only] [--repeats 3]``
"""

from __future__ import annotations

import argparse
import math
import statistics
import time
import tracemalloc
from typing import Any

import numpy as np
from hunting_curve import hunting_in_curve

import frenet
from frenet.differentiate import differentiate
from frenet.forces import frenet_forces
from frenet.geometry import frenet_frame

SPEED, RADIUS, AMPLITUDE, WAVELENGTH, RATE_HZ, MASS = 15.0, 582.0, 0.005, 16.45, 1000.0, 1568.0


def truth(samples: int) -> dict[str, np.ndarray]:
    """Exact position and derivatives of the hunting-in-a-curve path, shape (N, 3) each."""
    return hunting_in_curve(
        samples,
        rate_hz=RATE_HZ,
        speed=SPEED,
        radius=RADIUS,
        amplitude=AMPLITUDE,
        wavelength=WAVELENGTH,
    )


def run_once(t: np.ndarray, position: np.ndarray, method: str, **options: Any) -> dict[str, Any]:
    tracemalloc.start()
    start = time.perf_counter()
    der = differentiate(t, position, method=method, **options)
    geo = frenet_frame(der.velocity, der.acceleration, der.jerk)
    frenet_forces(geo, MASS)
    elapsed = time.perf_counter() - start
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    return {"seconds": elapsed, "peak_mb": peak / 2**20, "curvature": geo.curvature, "der": der}


def curvature_errors(estimate: np.ndarray, exact: np.ndarray) -> tuple[float, float]:
    trim = max(1, estimate.size // 100)
    error = (estimate - exact)[trim:-trim]
    error = error[np.isfinite(error)]
    return float(np.sqrt(np.mean(error**2))), float(np.median(np.abs(error)))


def numpy_baseline(
    t: np.ndarray, position: np.ndarray, mass: float, window_s: float = 0.8, polyorder: int = 5
) -> dict[str, np.ndarray]:
    """Savitzky–Golay by FFT on a rescaled time axis, then the frame, κ, torsion and forces.

    Args:
        t: Uniform sample times in s, (N,).
        position: Positions in m, (N, 3).
        mass: Body mass in kg.
        window_s: Savitzky–Golay window in s.
        polyorder: Savitzky–Golay polynomial order (at least 3, for the jerk).

    Returns:
        ``curvature`` (1/m), ``torsion`` (1/m), ``phi`` (rad), each (N,), and the
        ``centrifugal`` force (N, 3) in N; the ends (half a window) are zero-padded.
    """
    step, count = float(t[1] - t[0]), len(t)
    half = round(window_s / step / 2)
    u = np.arange(-half, half + 1) / half  # the window's time axis scaled to [-1, 1]
    fit = np.linalg.pinv(u[:, None] ** np.arange(polyorder + 1))  # (p+1, 2m+1)
    size = 1 << (count + 2 * half - 1).bit_length()
    spectrum = np.fft.rfft(position, size, axis=0)
    v, a, j = (
        np.fft.irfft(spectrum * np.fft.rfft(math.factorial(d) * fit[d, ::-1], size)[:, None],
                     size, axis=0)[half : half + count] / (half * step) ** d
        for d in (1, 2, 3)
    )  # fmt: skip
    del spectrum
    speed = np.sqrt(np.einsum("ij,ij->i", v, v))
    tangent = v / speed[:, None]
    normal = a - np.einsum("ij,ij->i", tangent, a)[:, None] * tangent
    accel_normal = np.sqrt(np.einsum("ij,ij->i", normal, normal))
    normal /= accel_normal[:, None]
    lateral = tangent[:, 0] * normal[:, 1] - tangent[:, 1] * normal[:, 0]
    normal *= np.where(lateral < 0.0, -1.0, 1.0)[:, None]  # signed normal n_s
    cross_va = np.cross(v, a)
    return {
        "curvature": accel_normal / speed**2,
        "torsion": np.einsum("ij,ij->i", cross_va, j) / np.einsum("ij,ij->i", cross_va, cross_va),
        "phi": np.arctan2(-normal[:, 2], np.abs(lateral)),
        "centrifugal": -mass * accel_normal[:, None] * normal,
    }


def _measured(call: Any) -> tuple[float, float, Any]:
    """Wall time in s of an untraced call, then peak traced MB and result of a traced one."""
    start = time.perf_counter()
    call()
    elapsed = time.perf_counter() - start
    tracemalloc.start()
    result = call()
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    return elapsed, peak / 2**20, result


def compare_with_baseline(exact: dict[str, np.ndarray], kappa: np.ndarray, repeats: int) -> None:
    """Print ``analyze_arrays`` beside :func:`numpy_baseline` on the 1 mm case, and the ratios."""
    noisy = exact["position"] + np.random.default_rng(20212).normal(0.0, 1e-3, (*kappa.shape, 3))
    calls = {
        "frenet.analyze_arrays": lambda: (
            frenet.analyze_arrays(exact["t"], noisy, mass=MASS)
            .frames["body"]["curvature_1pm"]
            .to_numpy()
        ),
        "numpy baseline": lambda: numpy_baseline(exact["t"], noisy, MASS)["curvature"],
    }
    warm = {"t": exact["t"][:20_000], "position": noisy[:20_000]}
    frenet.analyze_arrays(warm["t"], warm["position"], mass=MASS)  # imports and caches
    numpy_baseline(warm["t"], warm["position"], MASS)
    runs: dict[str, list[tuple[float, float]]] = {name: [] for name in calls}
    errors: dict[str, float] = {}
    for _ in range(repeats):  # alternated, so that both see the same machine
        for name, call in calls.items():
            elapsed, peak_mb, curvature = _measured(call)
            runs[name].append((elapsed, peak_mb))
            errors[name] = curvature_errors(curvature, kappa)[0]
    print(f"1 mm, {kappa.size} samples, medians of {repeats} alternated runs")
    print(f"{'':>22} {'time s':>8} {'peak MB':>8} {'κ rms':>10}  runs (s)")
    figures = {}
    for name, values in runs.items():
        seconds = statistics.median(value[0] for value in values)
        peak = statistics.median(value[1] for value in values)
        figures[name] = (seconds, peak, errors[name])
        spread = ", ".join(f"{value[0]:.2f}" for value in values)
        print(f"{name:>22} {seconds:8.2f} {peak:8.0f} {errors[name]:10.3e}  {spread}")
    ours, base = figures["frenet.analyze_arrays"], figures["numpy baseline"]
    print(
        f"{'ratio':>22} {ours[0] / base[0]:8.2f} {ours[1] / base[1]:8.2f} {ours[2] / base[2]:10.2f}"
        "  (target: time and memory ≤ 1.5, κ error ≤ 1)"
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--samples", type=int, default=1_000_000)
    parser.add_argument("--methods", default="auto,savgol,spline,finite")
    parser.add_argument("--windows", default="0.2,0.4,0.8,1.2,1.6,2.4")
    parser.add_argument("--cutoffs", default="0.5,1,1.5,2,3,4")
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--baseline-only", action="store_true")
    args = parser.parse_args()

    exact = truth(args.samples)
    exact_geo = frenet_frame(exact["velocity"], exact["acceleration"], exact["jerk"])
    kappa = exact_geo.curvature
    print(
        f"{args.samples} samples at {RATE_HZ:g} Hz; curvature range "
        f"{kappa.min():.2e} … {kappa.max():.2e} 1/m"
    )
    if not args.baseline_only:
        sweep_methods(exact, kappa, args)
    compare_with_baseline(exact, kappa, args.repeats)


def sweep_methods(exact: dict[str, np.ndarray], kappa: np.ndarray, args: Any) -> None:
    """Print each differentiation method's time, memory and κ error at 1 mm and 1 cm."""
    rng = np.random.default_rng(20211)
    header = (
        f"{'noise':>6} {'method':>22} {'time s':>8} {'peak MB':>8} {'κ rms':>10} {'κ median':>10}"
    )
    for noise in (1e-3, 1e-2):
        noisy = exact["position"] + rng.normal(0.0, noise, exact["position"].shape)
        print(header)
        best = (np.inf, "")
        sweep = [("savgol", "window_s", float(w), "s") for w in args.windows.split(",")]
        sweep += [("spline", "cutoff_hz", float(c), "Hz") for c in args.cutoffs.split(",")]
        for method, option, value, unit in sweep:
            result = run_once(exact["t"], noisy, method, **{option: value})
            rms, med = curvature_errors(result["curvature"], kappa)
            label = f"{method} {value:g} {unit}"
            print(
                f"{noise * 1e3:>4g}mm {label:>22} {result['seconds']:8.2f} "
                f"{result['peak_mb']:8.0f} {rms:10.3e} {med:10.3e}"
            )
            best = min(best, (rms, label))
        rows = {}
        for method in args.methods.split(","):
            result = run_once(exact["t"], noisy, method)
            rms, med = curvature_errors(result["curvature"], kappa)
            rows[method] = rms
            label = f"{method} ({result['der'].method})"
            print(
                f"{noise * 1e3:>4g}mm {label:>22} {result['seconds']:8.2f} "
                f"{result['peak_mb']:8.0f} {rms:10.3e} {med:10.3e}"
            )
        if "auto" in rows:
            ratio = rows["auto"] / best[0]
            print(f"  auto / best-tuned ({best[1]}) curvature rms ratio: {ratio:.2f}")


if __name__ == "__main__":
    main()
