"""Tests of frenet.differentiate.estimate_noise: white noise found, motion and spikes ignored."""

from __future__ import annotations

import numpy as np
import pytest
from differentiation_cases import curve_hunting, sample_times

from frenet.differentiate import estimate_noise
from frenet.errors import DataError


@pytest.mark.parametrize("jitter", [False, True], ids=["uniform", "jittered"])
@pytest.mark.parametrize(("rate_hz", "noise_m"), [(100.0, 1e-3), (100.0, 1e-2), (1000.0, 1e-3)])
def test_estimate_noise_recovers_sigma(rate_hz: float, noise_m: float, jitter: bool) -> None:
    t = sample_times(rate_hz, 20.0, jitter, seed=11)
    truth = curve_hunting(t)
    noisy = truth[0] + noise_m * np.random.default_rng(12).standard_normal(truth[0].shape)
    assert estimate_noise(t, noisy) == pytest.approx(noise_m, rel=0.1)


def test_estimate_noise_of_clean_motion_is_tiny_and_robust_to_spikes() -> None:
    t = sample_times(100.0, 20.0, jitter=False)
    truth = curve_hunting(t)
    assert estimate_noise(t, truth[0]) < 1e-9
    rng = np.random.default_rng(13)
    noisy = truth[0] + 1e-3 * rng.standard_normal(truth[0].shape)
    spiky = noisy.copy()
    spiky[rng.choice(t.shape[0], 20, replace=False), 1] += 1.0  # 1 % outliers of 1 m
    assert estimate_noise(t, spiky) == pytest.approx(1e-3, rel=0.2)
    assert estimate_noise(t, noisy[:, 1]) == pytest.approx(1e-3, rel=0.1)  # (N,) works too


def test_estimate_noise_rejects_bad_input() -> None:
    t = sample_times(100.0, 1.0, jitter=False)
    with pytest.raises(DataError, match="strictly increasing"):
        estimate_noise(t[::-1], np.zeros((t.shape[0], 3)))
    with pytest.raises(DataError, match=r"position \(N, 3\); got \(101,\) and \(102, 3\)"):
        estimate_noise(t, np.zeros((t.shape[0] + 1, 3)))


def test_estimate_noise_refuses_values_beyond_1e15() -> None:
    t = sample_times(100.0, 1.0, jitter=False)
    values = np.zeros((t.shape[0], 3))
    values[5, 2] = 1e308
    with pytest.raises(DataError, match=r"position holds 1e\+308 m at sample 5"):
        estimate_noise(t, values)
    with pytest.raises(DataError, match=r"t holds 1e\+308 s at sample 0"):
        estimate_noise(np.full(t.shape, 1e308), values[:, 0])


def test_estimate_noise_of_far_offset_positions_is_taken_about_their_mean() -> None:
    t = sample_times(100.0, 20.0, jitter=True, seed=11)
    noisy = curve_hunting(t)[0] + 1e-3 * np.random.default_rng(12).standard_normal((len(t), 3))
    offset = noisy + np.array([1e9, -1e9, 0.0])  # float64 resolves 1.2e-7 m there
    assert estimate_noise(t, offset) == pytest.approx(estimate_noise(t, noisy), rel=0.02)
