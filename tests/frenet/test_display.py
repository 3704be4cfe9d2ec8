"""What the viewer, the figures and the report show: masking, robust ranges, outward arrows."""

from __future__ import annotations

import numpy as np
import pytest

from frenet.display import (
    KNOWN_FLAGS,
    PLANE_FLAGS,
    TANGENT_FLAGS,
    mask_untrusted,
    outward_centrifugal,
    robust_range,
    untrusted,
)


@pytest.mark.parametrize(("turn", "curvature"), [("left", 1 / 500), ("right", -1 / 500)])
def test_outward_centrifugal_points_away_from_the_centre(turn: str, curvature: float) -> None:
    # Heading +x; n_s points left (+y) on both curves; the centre is left on a left curve.
    normal = np.array([[0.0, 1.0, 0.0]])
    force = outward_centrifugal([800.0], [curvature], normal)
    centre_side = 1.0 if turn == "left" else -1.0
    np.testing.assert_allclose(force, [[0.0, -800.0 * centre_side, 0.0]])
    # The toolkit's vector m ṡ²κ_s n_s points to the centre: the arrow is its negative.
    toolkit = 800.0 * np.sign(curvature) * normal
    np.testing.assert_allclose(force, -toolkit)
    # A sign-flipped magnitude column gives the same arrow.
    np.testing.assert_allclose(outward_centrifugal([-800.0], [curvature], normal), force)


def test_outward_centrifugal_is_zero_where_undefined() -> None:
    normal = np.array([[0.0, 1.0, 0.0], [np.nan, np.nan, np.nan], [0.0, 1.0, 0.0]])
    force = outward_centrifugal([100.0, 100.0, np.nan], [0.0, 0.01, 0.01], normal)
    np.testing.assert_array_equal(force, np.zeros((3, 3)))


def test_untrusted_samples_and_unknown_bits() -> None:
    flags = np.array([0, 1, 2, 4, 8, 64 | 2])
    assert KNOWN_FLAGS == 7
    np.testing.assert_array_equal(untrusted(flags, PLANE_FLAGS), [0, 1, 1, 1, 1, 1])
    np.testing.assert_array_equal(untrusted(flags, TANGENT_FLAGS), [0, 1, 0, 0, 1, 1])
    masked = mask_untrusted(np.arange(6.0), flags, TANGENT_FLAGS)
    np.testing.assert_array_equal(np.isnan(masked), [0, 1, 0, 0, 1, 1])
    vectors = mask_untrusted(np.ones((6, 3)), flags, PLANE_FLAGS)
    assert np.isnan(vectors[1:]).all()
    assert np.isfinite(vectors[0]).all()


def test_robust_range_leaves_spikes_out() -> None:
    values = np.sin(np.linspace(0.0, 20.0 * np.pi, 100_001))
    values[::997] = 90.0  # 0.1 % spikes
    values[5] = np.nan
    low, high = robust_range([values])
    assert -1.3 < low < -1.0
    assert 1.0 < high < 1.3
    # Several arrays share one range; margins are a share of the percentile span.
    low, high = robust_range([np.zeros(100), np.full(100, 10.0)], percentiles=(0, 100))
    assert (low, high) == pytest.approx((-1.0, 11.0))
    assert robust_range([np.full(10, 457.0)]) == pytest.approx((457.0 - 22.85, 457.0 + 22.85))
    assert robust_range([np.zeros(3)]) == (-1.0, 1.0)
    assert robust_range([np.full(4, np.nan)]) is None
    assert robust_range([]) is None
