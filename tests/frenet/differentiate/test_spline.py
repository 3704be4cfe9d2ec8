"""Tests of the smoothing-spline method's options."""

from __future__ import annotations

import numpy as np
import pytest
from differentiation_cases import hunting, sample_times

from frenet.differentiate import differentiate
from frenet.errors import DataError, UsageError


def test_spline_uses_given_cutoff_and_times_as_they_are() -> None:
    t = sample_times(100.0, 10.0, jitter=True)
    result = differentiate(t, hunting(t)[0], method="spline", cutoff_hz=2.0, noise_std_m=0.0)
    assert result.parameters["cutoff_hz"] == pytest.approx(2.0)
    assert result.parameters["resampled"] is False
    assert result.parameters["noise_estimated"] is False
    assert result.noise_std_m == 0.0


def test_singular_spline_equations_are_a_data_error(monkeypatch: pytest.MonkeyPatch) -> None:
    # A gap of 1e9 s after 0.02 s steps made LAPACK's Cholesky fail (LinAlgError).
    import scipy.linalg

    def singular(*args: object, **kwargs: object) -> None:
        raise scipy.linalg.LinAlgError("4th leading minor not positive definite")

    monkeypatch.setattr(scipy.linalg, "solveh_banded", singular)
    t = sample_times(50.0, 4.0, jitter=False)
    x = hunting(t)[0]
    t[-1] = 1e9
    with pytest.raises(DataError, match=r"singular in float64 \(largest time step 1e\+09 s"):
        differentiate(t, x, method="spline")


@pytest.mark.parametrize("cutoff_hz", [1e-300, 1e-11, 1.01e8, 1e300])
def test_cutoff_outside_its_range_is_a_usage_error(cutoff_hz: float) -> None:
    t = sample_times(100.0, 2.0, jitter=False)  # range 1e-10 Hz to 1e8 Hz
    with pytest.raises(UsageError, match=r"cutoff_hz must lie between .* 1e-10 to 1e\+08 Hz"):
        differentiate(t, hunting(t)[0], method="spline", cutoff_hz=cutoff_hz)


def test_a_cutoff_period_far_beyond_the_record_is_a_data_error() -> None:
    # 1.25e10 grid points per knot interval: the basis table was that long (ValueError).
    t = sample_times(100.0, 2.0, jitter=False)
    with pytest.raises(DataError, match="singular in float64"):
        differentiate(t, hunting(t)[0], method="spline", cutoff_hz=1e-9)


def test_one_knot_interval_longer_than_the_record_is_fitted() -> None:
    # The analysis probes 64 end samples with the whole record's cutoff: 87 grid points
    # per interval here, so the table covers the 64 samples only.
    t = sample_times(50.0, 1.26, jitter=False)
    result = differentiate(t, hunting(t)[0], method="spline", cutoff_hz=0.0719)
    assert result.parameters["knot_intervals"] == 1
    assert np.all(np.isfinite(result.jerk))
