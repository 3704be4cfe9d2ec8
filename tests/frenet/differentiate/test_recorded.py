"""Tests of the recorded method, and of auto with recorded velocity or acceleration."""

from __future__ import annotations

import numpy as np
import pytest
from differentiation_cases import helix, hunting, sample_times, sinusoid

from frenet.differentiate import differentiate
from frenet.errors import DataError


def test_recorded_uses_given_arrays_exactly_and_derives_jerk() -> None:
    t = sample_times(100.0, 10.0, jitter=False)
    truth = hunting(t)
    velocity = truth[1] + 1e-9  # distinguishable from anything derived
    acceleration = truth[2].copy()
    result = differentiate(
        t, truth[0], method="recorded", velocity=velocity, acceleration=acceleration
    )
    assert result.method == "recorded"
    assert np.array_equal(result.position, truth[0])
    assert np.array_equal(result.velocity, velocity)
    assert np.array_equal(result.acceleration, acceleration)
    assert np.allclose(result.jerk, truth[3], rtol=0, atol=1e-6 * np.abs(truth[3]).max())
    assert result.parameters["recorded"] == ["velocity", "acceleration"]
    assert result.parameters["jerk_from_acceleration"]["method"] == "finite"  # clean input


def test_recorded_velocity_only_differentiates_velocity() -> None:
    t = sample_times(100.0, 10.0, jitter=True)
    truth = sinusoid(t)
    result = differentiate(t, truth[0] + 0.5, method="recorded", velocity=truth[1])
    assert np.array_equal(result.velocity, truth[1])
    assert np.array_equal(result.position, truth[0] + 0.5)  # never differentiated
    scale = np.abs(truth[2]).max()
    assert np.abs(result.acceleration - truth[2]).max() < 1e-5 * scale
    assert np.abs(result.jerk - truth[3]).max() < 1e-3 * np.abs(truth[3]).max()
    assert "derived_from_velocity" in result.parameters


def test_recorded_acceleration_only_takes_velocity_from_positions() -> None:
    t = sample_times(100.0, 10.0, jitter=False)
    truth = helix(t)
    result = differentiate(t, truth[0], method="recorded", acceleration=truth[2], missing="finite")
    assert np.array_equal(result.acceleration, truth[2])
    assert np.abs(result.velocity - truth[1]).max() < 1e-9
    assert np.abs(result.jerk - truth[3]).max() < 1e-6
    assert result.parameters["velocity_from_position"]["method"] == "finite"


def test_recorded_smooths_noisy_recorded_acceleration_for_jerk() -> None:
    t = sample_times(100.0, 60.0, jitter=False)
    truth = hunting(t)
    noisy = truth[2] + 0.01 * np.random.default_rng(14).standard_normal(truth[2].shape)
    smoothed = differentiate(t, truth[0], velocity=truth[1], acceleration=noisy)
    raw = differentiate(
        t, truth[0], method="recorded", velocity=truth[1], acceleration=noisy, missing="finite"
    )
    interior = slice(100, -100)
    error = np.sqrt(np.mean((smoothed.jerk - truth[3])[interior] ** 2))
    raw_error = np.sqrt(np.mean((raw.jerk - truth[3])[interior] ** 2))
    assert smoothed.method == "recorded"
    assert smoothed.parameters["auto_reason"] == "velocity and acceleration recorded"
    assert smoothed.parameters["jerk_from_acceleration"]["method"] == "spline"
    assert error < 0.2 * np.abs(truth[3]).max()  # jerk amplitude 1.0 m/s³
    assert error < raw_error / 20


def test_recorded_needs_velocity_or_acceleration() -> None:
    t = sample_times(100.0, 1.0, jitter=False)
    with pytest.raises(DataError, match="velocity or acceleration"):
        differentiate(t, hunting(t)[0], method="recorded")


def test_auto_ignores_a_lone_recorded_velocity_and_says_so() -> None:
    t = sample_times(100.0, 10.0, jitter=False)
    truth = hunting(t)
    result = differentiate(t, truth[0], velocity=truth[1] + 1.0)
    assert result.method == "finite"
    assert "recorded velocity not used" in result.parameters["auto_reason"]
    assert np.abs(result.velocity - truth[1]).max() < 1e-9
