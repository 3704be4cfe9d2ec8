"""What the viewer, the figures and the report show: trusted samples, robust ranges, arrows.

Shared by :mod:`frenet.rerun_bridge`, :mod:`frenet.plots` and :mod:`frenet.report`, so that
the three agree on what is drawn:

* **Masking.** A quantity that needs the motion plane (φ, the motion-plane gravity
  component, the Frenet balance speed, n_s and b) is not shown at samples flagged
  stationary (bit 1), φ undefined (bit 2) or zero-curvature limit (bit 4); a quantity that
  needs only the tangent (ψ, θ, κ, R, m ṡ²/R) is not shown at stationary samples. A
  sample with any other flag bit (one this module does not know) is not trusted for
  either kind.
* **Robust ranges.** An axis opens on the 1st–99th percentile of what it draws plus a
  margin, so that a few spikes do not flatten the rest; ceilings (for the radius and the
  balance speed, which grow without bound on straight track) are applied to the values.
* **Outward centrifugal force.** The toolkit's vector m ṡ²κ_s n_s points to the centre of
  curvature (n_s points left, κ_s > 0 turning left); an engineer reads a centrifugal force
  as pointing outward, so arrows are drawn from the magnitude and the sign of κ_s:
  −sign(κ_s) |F_c| n_s, whatever sign convention the vector columns follow.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from typing import Any

import numpy as np
import pandas as pd
from numpy.typing import ArrayLike, NDArray

from frenet.geometry import SampleFlag

__all__ = [
    "KNOWN_FLAGS",
    "PLANE_FLAGS",
    "TANGENT_FLAGS",
    "flags_of",
    "mask_untrusted",
    "outward_centrifugal",
    "robust_range",
    "untrusted",
]

FloatArray = np.ndarray[Any, np.dtype[np.float64]]

#: The flag bits this module knows; any other bit makes a sample untrusted.
KNOWN_FLAGS = int(
    SampleFlag.STATIONARY | SampleFlag.PHI_UNDEFINED | SampleFlag.ZERO_CURVATURE_LIMIT
)
#: Bits that hide a motion-plane quantity (φ, m g cosθ sinφ, V_b, n_s, b).
PLANE_FLAGS = KNOWN_FLAGS
#: Bits that hide a tangent quantity (ψ, θ, κ, R, m ṡ²/R).
TANGENT_FLAGS = int(SampleFlag.STATIONARY)

#: Percentiles of the robust range and its margin (a share of the percentile span).
RANGE_PERCENTILES = (1.0, 99.0)
RANGE_MARGIN = 0.1
#: Samples drawn (evenly spaced) to estimate a robust range.
RANGE_SAMPLES = 20_000


def flags_of(frame: pd.DataFrame) -> NDArray[np.int64]:
    """The ``flags`` column of a results frame as int64, (N,); zeros if absent."""
    if "flags" not in frame.columns:
        return np.zeros(len(frame), dtype=np.int64)
    return np.asarray(frame["flags"], dtype=np.int64)


def untrusted(flags: ArrayLike, bits: int) -> NDArray[np.bool_]:
    """Samples not to show for a quantity hidden by ``bits``, (N,).

    Args:
        flags: The ``flags`` column, (N,) int.
        bits: The bits that hide the quantity (:data:`PLANE_FLAGS` or
            :data:`TANGENT_FLAGS`); bits outside :data:`KNOWN_FLAGS` always hide it.

    Returns:
        True where the sample is not to be shown.
    """
    values = np.asarray(flags, dtype=np.int64)
    hidden: NDArray[np.bool_] = (values & (bits | ~KNOWN_FLAGS)) != 0
    return hidden


def mask_untrusted(values: ArrayLike, flags: ArrayLike, bits: int) -> FloatArray:
    """Return a copy of ``values`` with NaN where :func:`untrusted`, (N,) or (N, k)."""
    masked = np.array(values, dtype=np.float64)
    masked[untrusted(flags, bits)] = np.nan
    return masked


def robust_range(
    arrays: Iterable[ArrayLike],
    *,
    percentiles: tuple[float, float] = RANGE_PERCENTILES,
    margin: float = RANGE_MARGIN,
    samples: int = RANGE_SAMPLES,
) -> tuple[float, float] | None:
    """Return an axis range that holds the bulk of the values: percentiles plus a margin.

    Each array is thinned to at most ``samples`` evenly spaced values (the percentiles of
    a long series do not need every sample); NaN and infinities are ignored.

    Args:
        arrays: The values drawn on the axis, each (N_i,).
        percentiles: Lower and upper percentile, in %.
        margin: Added on both sides, as a share of the percentile span.
        samples: Most values taken from each array.

    Returns:
        (low, high) with low < high, or None if there is no finite value. A constant
        series gets a span of ±5 % of its value (±1 if it is zero).
    """
    parts = []
    for values in arrays:
        array = np.asarray(values, dtype=np.float64).ravel()
        step = max(1, math.ceil(len(array) / samples))
        thinned = array[::step]
        parts.append(thinned[np.isfinite(thinned)])
    finite = np.concatenate(parts) if parts else np.empty(0)
    if finite.size == 0:
        return None
    low, high = (float(value) for value in np.percentile(finite, percentiles))
    span = high - low
    if span <= 1e-9 * max(abs(low), abs(high), 1e-300):  # constant up to rounding
        pad = 0.05 * abs(high) or 1.0
        return low - pad, high + pad
    return low - margin * span, high + margin * span


def outward_centrifugal(
    force_N: ArrayLike, curvature_signed_1pm: ArrayLike, normal: ArrayLike
) -> FloatArray:
    """The centrifugal force as an engineer draws it, pointing away from the curve's centre.

    ``−sign(κ_s) |F_c| n_s``: n_s points left and κ_s > 0 turning left, so
    ``m ṡ²κ_s n_s`` points to the centre of curvature and this is its negative, built from
    the magnitude so that it does not depend on the sign convention of the vector columns.

    Args:
        force_N: |F_c| = m ṡ²/R in N, (N,).
        curvature_signed_1pm: κ_s in 1/m, (N,).
        normal: The signed normal n_s, (N, 3).

    Returns:
        The outward force in N, (N, 3); zero where any input is not finite or κ_s = 0.
    """
    magnitude = np.abs(np.asarray(force_N, dtype=np.float64))
    sign = np.sign(np.asarray(curvature_signed_1pm, dtype=np.float64))
    vectors = -(sign * magnitude)[:, None] * np.asarray(normal, dtype=np.float64)
    vectors[~np.isfinite(vectors).all(axis=1)] = 0.0
    return vectors
