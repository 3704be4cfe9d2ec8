"""Rerun bridge layout: the series envelope and the options' checks."""

from __future__ import annotations

import numpy as np
import pytest

from frenet.errors import UsageError
from frenet.rerun_bridge import RerunOptions, envelope_indices


def test_envelope_keeps_extremes_and_bounds_rows() -> None:
    values = np.sin(np.linspace(0, 40 * np.pi, 100_001))
    values[12_345] = 7.0  # a spike
    values[50_000:50_010] = np.nan
    picked = envelope_indices(values, 1000)
    assert len(picked) <= 1000
    assert np.all(np.diff(picked) > 0)
    assert 12_345 in picked
    assert values[picked].max() == 7.0
    assert np.nanmin(values[picked]) == pytest.approx(-1.0, abs=1e-6)
    np.testing.assert_array_equal(envelope_indices(values[:500], 1000), np.arange(500))
    np.testing.assert_array_equal(envelope_indices(values, None), np.arange(len(values)))
    assert len(envelope_indices(np.full(1000, np.nan), 10)) == 5  # first sample of each bucket


def test_options_are_checked() -> None:
    with pytest.raises(UsageError, match="max_series_rows"):
        RerunOptions(max_series_rows=1)
    with pytest.raises(UsageError, match="frame_arrow_m"):
        RerunOptions(frame_arrow_m=0.0)
