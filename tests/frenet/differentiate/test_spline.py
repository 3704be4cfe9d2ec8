"""Tests of the smoothing-spline method's options."""

from __future__ import annotations

import pytest
from differentiation_cases import hunting, sample_times

from frenet.differentiate import differentiate


def test_spline_uses_given_cutoff_and_times_as_they_are() -> None:
    t = sample_times(100.0, 10.0, jitter=True)
    result = differentiate(t, hunting(t)[0], method="spline", cutoff_hz=2.0, noise_std_m=0.0)
    assert result.parameters["cutoff_hz"] == pytest.approx(2.0)
    assert result.parameters["resampled"] is False
    assert result.parameters["noise_estimated"] is False
    assert result.noise_std_m == 0.0
