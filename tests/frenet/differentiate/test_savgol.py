"""Tests of the Savitzky–Golay method: scipy's filters, long windows, options."""

from __future__ import annotations

import numpy as np
import pytest
from differentiation_cases import hunting, sample_times
from scipy.signal import savgol_filter

from frenet.differentiate import differentiate


def test_savgol_matches_scipy_savgol_filter() -> None:
    t = sample_times(100.0, 4.0, jitter=False)
    x = np.random.default_rng(15).standard_normal((t.shape[0], 3))
    result = differentiate(t, x, method="savgol", window=21, polyorder=3)
    for derivative, estimate in enumerate(
        (result.position, result.velocity, result.acceleration, result.jerk)
    ):
        expected = savgol_filter(x, 21, 3, deriv=derivative, delta=0.01, axis=0, mode="interp")
        assert np.allclose(estimate, expected, rtol=0, atol=1e-9 * np.abs(expected).max())
    assert result.parameters["window"] == 21
    assert result.parameters["window_s"] == pytest.approx(0.21)
    assert result.parameters["resampled"] is False


def test_savgol_window_in_seconds_and_resampling_flag() -> None:
    t = sample_times(100.0, 10.0, jitter=True)
    result = differentiate(t, hunting(t)[0], method="savgol", window_s=0.5, polyorder=5)
    assert result.parameters["window"] == 51
    assert result.parameters["resampled"] is True


# (interior, ends) bounds on max|error| / max|exact| of position, velocity and acceleration,
# about five times the worst measured over five seeds
LONG_WINDOW_TOLERANCES = ((1e-13, 1e-12), (1e-12, 2e-11), (1e-12, 1e-10))


@pytest.mark.parametrize(("window", "polyorder"), [(301, 7), (1001, 7), (301, 9)])
def test_long_windows_reproduce_a_polynomial_of_their_order(window: int, polyorder: int) -> None:
    """A polynomial of degree polyorder comes through exactly, interior and ends alike.

    The ends are the first and last window // 2 samples, which take the polynomial fitted
    to the first (last) window. scipy's savgol_filter on the same data is off by 10 % to
    200 % in the interior (scipy 1.17.1; see frenet/differentiate/_savgol.py): not
    asserted, so that a fixed scipy does not fail this test.
    """
    t = np.arange(2 * window) / 100.0  # 100 Hz
    rng = np.random.default_rng(18)
    polys = [
        np.polynomial.Polynomial(rng.uniform(-1.0, 1.0, polyorder + 1), domain=[t[0], t[-1]])
        for _ in range(3)
    ]
    truth = [np.stack([p.deriv(d)(t) for p in polys], axis=1) for d in range(3)]
    result = differentiate(t, truth[0], method="savgol", window=window, polyorder=polyorder)
    half = window // 2
    ends = np.r_[0:half, t.shape[0] - half : t.shape[0]]
    estimates = (result.position, result.velocity, result.acceleration)
    for name, estimate, exact, (interior_bound, ends_bound) in zip(
        ("position", "velocity", "acceleration"),
        estimates,
        truth,
        LONG_WINDOW_TOLERANCES,
        strict=True,
    ):
        deviation = np.abs(estimate - exact) / np.abs(exact).max()
        assert deviation[half:-half].max() < interior_bound, name
        assert deviation[ends].max() < ends_bound, name
