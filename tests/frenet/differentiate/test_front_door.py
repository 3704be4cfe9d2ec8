"""Tests of the front door frenet.differentiate.differentiate: results, method table, errors."""

from __future__ import annotations

import json
import re
import warnings

import numpy as np
import pytest
from differentiation_cases import hunting, sample_times

from frenet.differentiate import METHOD_TABLE, METHODS, MIN_SAMPLES, differentiate
from frenet.differentiate._common import _centred
from frenet.errors import DataError, DataWarning, UsageError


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


# ---------------------------------------------------------------------------------------
# Absurd numbers: refused before the arithmetic, or differentiated about the mean


@pytest.mark.parametrize("method", ["auto", "spline", "savgol", "finite"])
@pytest.mark.parametrize("value", [1e300, 1e308, 2.0**63 - 1, 1e16])
def test_positions_beyond_1e15_m_are_data_errors_naming_the_sample(
    method: str, value: float
) -> None:
    t = sample_times(100.0, 1.0, jitter=False)
    constant = np.full((t.shape[0], 3), value)  # a constant (1e300, 1e300) overflowed
    with pytest.raises(DataError, match=r"position holds \S+ m at sample 0, beyond .*1e\+15"):
        differentiate(t, constant, method=method)
    x = hunting(t)[0]
    x[8, 1] = -value
    with pytest.raises(DataError, match=r"position holds .* at sample 8"):
        differentiate(t, x, method=method)


def test_recorded_series_beyond_1e15_are_data_errors() -> None:
    t = sample_times(100.0, 1.0, jitter=False)
    truth = hunting(t)
    velocity = truth[1].copy()
    velocity[3, 0] = 1e308
    with pytest.raises(DataError, match="velocity holds 1e\\+308 m/s at sample 3"):
        differentiate(t, truth[0], method="recorded", velocity=velocity)


@pytest.mark.parametrize("method", ["auto", "spline", "savgol", "finite"])
@pytest.mark.parametrize("last", [9223372036854775808.0, 1e308])
def test_times_beyond_1e15_s_are_data_errors(method: str, last: float) -> None:
    t = sample_times(50.0, 4.0, jitter=False)
    x = hunting(t)[0]
    t[-1] = last  # a CSV time of 2^63 or 1e308, sorted to the end
    expected = re.escape(f"t holds {last:.6g} s at sample {t.shape[0] - 1}")
    with pytest.raises(DataError, match=expected):
        differentiate(t, x, method=method)


@pytest.mark.parametrize("method", ["auto", "spline", "savgol", "finite"])
def test_time_steps_out_of_range_are_data_errors(method: str) -> None:
    t = sample_times(50.0, 4.0, jitter=False)
    x = hunting(t)[0]
    gap = t.copy()
    gap[-1] = 1e12  # the span is 5e13 of the 0.02 s steps
    with pytest.raises(DataError, match=r"longest gap, 1e\+12 s at sample 200"):
        differentiate(gap, x, method=method)
    tiny = np.arange(t.shape[0]) * 1e-10
    with pytest.raises(DataError, match=r"steps as short as 1e-10 s .* at least 1e-09 s"):
        differentiate(tiny, x, method=method)


def _circle(offset_m: float) -> tuple[np.ndarray, np.ndarray]:
    """A 300 m circle at 20 m/s and 100 Hz for 60 s, offset by offset_m in x and y."""
    t = np.arange(6000) / 100.0
    angle = 20.0 * t / 300.0
    position = np.column_stack(
        [300.0 * np.cos(angle) + offset_m, 300.0 * np.sin(angle) + offset_m, np.ones_like(t)]
    )
    return t, position


def _radii(velocity: np.ndarray, acceleration: np.ndarray) -> np.ndarray:
    speed = np.linalg.norm(velocity, axis=1)
    radius = speed**3 / np.linalg.norm(np.cross(velocity, acceleration), axis=1)
    return np.asarray(radius[200:-200])


@pytest.mark.parametrize("method", ["auto", "spline", "savgol"])
def test_a_circle_offset_by_1e12_m_keeps_its_radius_and_warns(method: str) -> None:
    t, position = _circle(1e12)
    given = position.copy()
    with pytest.warns(DataWarning, match="subtract an origin") as caught:
        result = differentiate(t, position, method=method)
    assert len(caught) == 1
    radius = _radii(result.velocity, result.acceleration)
    assert radius.min() == pytest.approx(300.0, rel=1e-3)  # was 274 m before centring
    assert radius.max() == pytest.approx(300.0, rel=1e-3)
    assert np.array_equal(position, given)
    assert np.max(np.abs(result.position - position)) < 1e-3  # the mean is added back


def test_finite_returns_offset_positions_as_given() -> None:
    t, position = _circle(1e12)
    with pytest.warns(DataWarning):
        result = differentiate(t, position, method="finite")
    assert np.array_equal(result.position, position)


@pytest.mark.parametrize("offset_m", [0.0, 6.4e6, 1e7 - 100.0])
def test_positions_within_1e7_m_are_used_as_given(offset_m: float) -> None:
    t = sample_times(100.0, 5.0, jitter=True)
    position = hunting(t)[0] + 1e-3 * np.random.default_rng(3).standard_normal((len(t), 3))
    position[:, :2] += offset_m
    centred, origin = _centred(position)
    assert centred is position
    assert origin is None
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no resolution warning either
        result = differentiate(t, position)
    assert np.all(np.isfinite(result.acceleration))


def test_centring_takes_off_the_mean_of_large_positions() -> None:
    _, position = _circle(1e9)
    centred, origin = _centred(position)
    assert origin is not None
    assert np.allclose(origin, position.mean(axis=0))
    assert np.array_equal(centred, position - origin)
