"""Tests of frenet.differentiate against analytic trajectories with stated tolerances.

Clean cases: relative errors ``max|estimate - exact| / max|exact|`` of velocity,
acceleration and jerk, in the interior and in the first and last 5 % of the samples
(the "ends"), for uniform and jittered sampling. Noisy cases: RMS curvature error
(κ = |v × a| / |v|³, computed here from the derivatives) in the interior and in the
first and last second.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import pytest
from differentiation_cases import (
    HUNTING_AMPLITUDE,
    HUNTING_WAVELENGTH,
    FloatArray,
    Truth,
    curvature,
    curve_hunting,
    helix,
    hunting,
    polynomial,
    sample_times,
    sinusoid,
)

from frenet.differentiate import Derivatives, differentiate

# ---------------------------------------------------------------------------------------
# Clean cases: per-method relative error bounds


@dataclass(frozen=True)
class Case:
    trajectory: Callable[[FloatArray], Truth]
    rate_hz: float
    duration_s: float


CASES = {
    "polynomial": Case(polynomial, 100.0, 2.0),
    "sinusoid": Case(sinusoid, 100.0, 5.0),
    "helix": Case(helix, 100.0, 10.0),
    "hunting": Case(hunting, 100.0, 10.0),
}

# (velocity interior, velocity ends, acceleration interior, acceleration ends, jerk interior,
#  jerk ends): bounds on max|error| / max|exact|, for uniform and jittered sampling alike.
CLEAN_TOLERANCES: dict[tuple[str, str], tuple[float, float, float, float, float, float]] = {
    ("finite", "polynomial"): (1e-12, 5e-12, 5e-10, 2e-09, 2e-07, 5e-07),
    ("savgol", "polynomial"): (2e-08, 1e-07, 5e-06, 5e-05, 1e-03, 2e-02),
    ("spline", "polynomial"): (1e-11, 2e-07, 1e-08, 2e-04, 5e-06, 5e-02),
    ("finite", "sinusoid"): (5e-08, 5e-07, 1e-06, 5e-05, 5e-05, 1e-03),
    ("savgol", "sinusoid"): (1e-04, 1e-03, 2e-03, 5e-02, 5e-02, 5e-01),
    ("spline", "sinusoid"): (1e-08, 5e-04, 1e-06, 5e-02, 5e-05, 5e-01),
    ("finite", "helix"): (5e-12, 1e-11, 1e-08, 2e-08, 1e-05, 5e-05),
    ("savgol", "helix"): (5e-10, 1e-09, 5e-07, 2e-06, 1e-03, 5e-03),
    ("spline", "helix"): (2e-11, 5e-09, 2e-08, 1e-05, 1e-04, 1e-02),
    ("finite", "hunting"): (5e-12, 5e-11, 2e-07, 5e-06, 5e-06, 2e-04),
    ("savgol", "hunting"): (5e-08, 5e-08, 5e-04, 2e-03, 2e-02, 5e-02),
    ("spline", "hunting"): (2e-11, 2e-07, 5e-07, 1e-02, 2e-05, 2e-01),
}
"""About five times the errors measured (uniform or jittered, whichever is worse). On
clean data auto must pick finite, so it shares finite's bounds. The spline's natural
boundary conditions (snap → 0) cost it accuracy in the last few samples; savgol loses
accuracy on jittered clean data to the cubic resampling."""


def relative_errors(result: Derivatives, truth: Truth) -> list[float]:
    n = result.t.shape[0]
    edge = max(3, n // 20)
    interior = slice(edge, n - edge)
    ends = np.r_[0:edge, n - edge : n]
    errors = []
    for estimate, exact in (
        (result.velocity, truth[1]),
        (result.acceleration, truth[2]),
        (result.jerk, truth[3]),
    ):
        scale = np.abs(exact).max()
        deviation = np.abs(estimate - exact)
        errors += [deviation[interior].max() / scale, deviation[ends].max() / scale]
    return errors


@pytest.mark.parametrize("jitter", [False, True], ids=["uniform", "jittered"])
@pytest.mark.parametrize("case", list(CASES))
@pytest.mark.parametrize("method", ["finite", "savgol", "spline", "auto"])
def test_clean_cases_within_tolerances(method: str, case: str, jitter: bool) -> None:
    spec = CASES[case]
    t = sample_times(spec.rate_hz, spec.duration_s, jitter)
    truth = spec.trajectory(t)
    result = differentiate(t, truth[0], method=method)
    expected_method = "finite" if method == "auto" else method
    assert result.method == expected_method
    bounds = CLEAN_TOLERANCES[(expected_method, case)]
    errors = relative_errors(result, truth)
    labels = ["v int", "v ends", "a int", "a ends", "j int", "j ends"]
    checks = zip(labels, errors, bounds, strict=True)
    report = {label: f"{e:.1e} > {b:.0e}" for label, e, b in checks if e > b}
    assert not report, f"{method} on {case} (jitter={jitter}): {report}"


# ---------------------------------------------------------------------------------------
# Noisy cases: curvature error bounds and auto against the best-tuned methods


@dataclass(frozen=True)
class NoisyCase:
    trajectory: Callable[[FloatArray], Truth]
    rate_hz: float
    duration_s: float
    noise_m: float
    jitter: bool
    seed: int
    bounds: dict[str, tuple[float, float]]  # method → (interior, ends) RMS κ error, 1/m


HUNTING_PEAK_CURVATURE = HUNTING_AMPLITUDE * (2 * np.pi / HUNTING_WAVELENGTH) ** 2  # 7.3e-4 1/m

NOISY_CASES = {
    "hunting-100Hz-1mm": NoisyCase(
        hunting, 100.0, 60.0, 1e-3, False, 1, {"spline": (4e-5, 4e-4), "savgol": (6e-5, 8e-4)}
    ),
    "hunting-100Hz-1cm": NoisyCase(
        hunting, 100.0, 60.0, 1e-2, False, 2, {"spline": (2.2e-4, 8e-4), "savgol": (2.5e-4, 3e-3)}
    ),
    "hunting-1kHz-1mm": NoisyCase(
        hunting, 1000.0, 12.0, 1e-3, False, 3, {"spline": (1.6e-5, 4e-4), "savgol": (2.6e-5, 3e-4)}
    ),
    "hunting-1kHz-1cm": NoisyCase(
        hunting, 1000.0, 12.0, 1e-2, False, 4, {"spline": (7e-5, 8e-4), "savgol": (1e-4, 1.5e-3)}
    ),
    "curve-100Hz-1mm-jittered": NoisyCase(
        curve_hunting, 100.0, 60.0, 1e-3, True, 5, {"spline": (4e-5, 4e-4), "savgol": (6e-5, 8e-4)}
    ),
    "curve-1kHz-1cm-jittered": NoisyCase(
        curve_hunting,
        1000.0,
        12.0,
        1e-2,
        True,
        6,
        {"spline": (1e-4, 8e-4), "savgol": (1.5e-4, 3e-3)},
    ),
}
"""Bounds on the RMS curvature error (1/m), interior and last second at either end, about
1.3x (interior) and 2x (ends) what was measured, to cover other seeds. Auto picks the
spline on all of them and shares its bounds. Against the hunting peak of 7.3e-4 1/m the
interior error is about 4 % (1 mm) and 22 % (1 cm) at 100 Hz, 1.6 % and 7 % at 1 kHz:
with 1 cm noise at 100 Hz the hunting curvature is only roughly recovered."""


def noisy_data(case: NoisyCase) -> tuple[FloatArray, FloatArray, Truth]:
    t = sample_times(case.rate_hz, case.duration_s, case.jitter, seed=case.seed)
    truth = case.trajectory(t)
    noise = case.noise_m * np.random.default_rng(case.seed).standard_normal(truth[0].shape)
    return t, truth[0] + noise, truth


def curvature_errors(result: Derivatives, truth: Truth) -> tuple[float, float]:
    """RMS curvature error (1/m) in the interior and within 1 s of either end."""
    error = curvature(result.velocity, result.acceleration) - curvature(truth[1], truth[2])
    t = result.t
    ends = (t < t[0] + 1.0) | (t > t[-1] - 1.0)
    return float(np.sqrt(np.mean(error[~ends] ** 2))), float(np.sqrt(np.mean(error[ends] ** 2)))


def oracle_errors(t: FloatArray, x: FloatArray, truth: Truth, cutoff_hz: float) -> float:
    """Best interior curvature error of savgol and spline with their parameters scanned."""
    savgol_best = min(
        curvature_errors(
            differentiate(t, x, method="savgol", window_s=window, polyorder=order), truth
        )[0]
        for order in (5, 7)
        for window in np.geomspace(0.8, 2.5, 6)
    )
    spline_best = min(
        curvature_errors(differentiate(t, x, method="spline", cutoff_hz=cutoff), truth)[0]
        for cutoff in cutoff_hz * np.geomspace(0.7, 1.4, 7)
    )
    return min(savgol_best, spline_best)


@pytest.mark.parametrize("name", list(NOISY_CASES))
def test_noisy_curvature_bounds_and_auto_near_best(name: str) -> None:
    case = NOISY_CASES[name]
    t, x, truth = noisy_data(case)
    errors = {}
    for method in ("auto", "spline", "savgol", "finite"):
        result = differentiate(t, x, method=method)
        errors[method] = curvature_errors(result, truth)
        if method == "auto":
            assert result.method == "spline"
            assert result.parameters["auto_reason"].startswith("noise")
            cutoff_hz = result.parameters["cutoff_hz"]
            assert result.noise_std_m == pytest.approx(case.noise_m, rel=0.1)
    for method in ("spline", "savgol"):
        interior, ends = errors[method]
        bound_interior, bound_ends = case.bounds[method]
        assert interior < bound_interior, (method, interior)
        assert ends < bound_ends, (method, ends)
    assert errors["auto"][0] < case.bounds["spline"][0]
    # unsmoothed differences are useless here: at least a hundred times worse
    assert errors["finite"][0] > 100 * errors["auto"][0]
    best = oracle_errors(t, x, truth, cutoff_hz)
    assert errors["auto"][0] <= 1.5 * best, (errors["auto"][0], best)


@pytest.mark.parametrize("factor", [0.2, 2.0])
def test_smoothing_choice_survives_a_wrong_noise_level(factor: float) -> None:
    case = NOISY_CASES["hunting-1kHz-1cm"]
    t, x, truth = noisy_data(case)
    for method in ("spline", "savgol"):
        reference = curvature_errors(differentiate(t, x, method=method), truth)[0]
        result = differentiate(t, x, method=method, noise_std_m=factor * case.noise_m)
        assert result.parameters["noise_estimated"] is False
        assert curvature_errors(result, truth)[0] < 2.0 * reference, method
