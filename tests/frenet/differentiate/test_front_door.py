"""Tests of the front door frenet.differentiate.differentiate: results, method table, errors."""

from __future__ import annotations

import json

import numpy as np
import pytest
from differentiation_cases import hunting, sample_times

from frenet.differentiate import METHOD_TABLE, METHODS, MIN_SAMPLES, differentiate
from frenet.errors import DataError, UsageError


@pytest.mark.parametrize("method", list(METHODS))
def test_results_are_read_only_json_ready_and_inputs_untouched(method: str) -> None:
    t = sample_times(100.0, 5.0, jitter=True)
    truth = hunting(t)
    position = truth[0] + 1e-3 * np.random.default_rng(16).standard_normal(truth[0].shape)
    copies = [position.copy(), truth[1].copy(), truth[2].copy()]
    result = differentiate(t, position, method=method, velocity=truth[1], acceleration=truth[2])
    json.dumps(dict(result.parameters))
    for array in (result.t, result.position, result.velocity, result.acceleration, result.jerk):
        assert array.shape == ((t.shape[0], 3) if array.ndim == 2 else t.shape)
        assert not array.flags.writeable
    for before, after in zip(copies, (position, truth[1], truth[2]), strict=True):
        assert np.array_equal(before, after)
    assert result.method == ("recorded" if method in ("auto", "recorded") else method)


def test_method_table_documents_every_method() -> None:
    assert set(METHOD_TABLE) == {"spline", "savgol", "finite", "recorded", "auto"}
    assert set(METHODS) == set(METHOD_TABLE)
    for info in METHOD_TABLE.values():
        assert info.min_samples >= MIN_SAMPLES
        assert info.summary


# ---------------------------------------------------------------------------------------
# Errors


def test_unknown_method_and_option_are_usage_errors() -> None:
    t = sample_times(100.0, 1.0, jitter=False)
    x = hunting(t)[0]
    with pytest.raises(UsageError, match="unknown differentiation method 'gcv'"):
        differentiate(t, x, method="gcv")
    with pytest.raises(UsageError, match="unknown option 'windw' for method 'savgol'"):
        differentiate(t, x, method="savgol", windw=5)
    with pytest.raises(UsageError, match="unknown option 'points' for method 'auto'"):
        differentiate(t, x, points=7)
    with pytest.raises(UsageError, match="polyorder"):
        differentiate(t, x, method="savgol", polyorder=4)
    with pytest.raises(UsageError, match="window"):
        differentiate(t, x, method="savgol", window=20)
    with pytest.raises(UsageError, match="not both"):
        differentiate(t, x, method="savgol", window=21, window_s=0.2)
    with pytest.raises(UsageError, match="points"):
        differentiate(t, x, method="finite", points=6)
    with pytest.raises(UsageError, match="cutoff_hz"):
        differentiate(t, x, method="spline", cutoff_hz=-1.0)
    with pytest.raises(UsageError, match="missing"):
        differentiate(t, x, method="recorded", velocity=x, missing="gcv")


@pytest.mark.parametrize(
    ("method", "needed"), [("auto", 7), ("finite", 7), ("savgol", 7), ("spline", 8)]
)
def test_too_few_samples_gives_the_counts(method: str, needed: int) -> None:
    t = sample_times(100.0, 0.04, jitter=False)  # 5 samples
    with pytest.raises(DataError, match=f"at least {needed} samples, got 5"):
        differentiate(t, hunting(t)[0], method=method)


def test_window_longer_than_series_gives_the_counts() -> None:
    t = sample_times(100.0, 0.5, jitter=False)  # 51 samples
    with pytest.raises(DataError, match="101 samples needs at least 101 samples, got 51"):
        differentiate(t, hunting(t)[0], method="savgol", window=101)


def test_bad_shapes_and_times_are_data_errors() -> None:
    t = sample_times(100.0, 1.0, jitter=False)
    x = hunting(t)[0]
    with pytest.raises(DataError, match=r"position must have shape \(N, 3\)"):
        differentiate(t, x[:, :2])
    with pytest.raises(DataError, match="position must have shape"):
        differentiate(t, x[:-1])
    with pytest.raises(DataError, match=r"t must have shape \(N,\)"):
        differentiate(t[:, None], x)
    with pytest.raises(DataError, match="velocity must have shape"):
        differentiate(t, x, method="recorded", velocity=x[:-1])
    bad_t = t.copy()
    bad_t[10] = bad_t[9]
    with pytest.raises(DataError, match="strictly increasing; sample 10"):
        differentiate(bad_t, x)
    bad_x = x.copy()
    bad_x[4, 1] = np.nan
    with pytest.raises(DataError, match="NaN or inf"):
        differentiate(t, bad_x, method="spline")
