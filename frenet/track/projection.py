"""Projection of points onto a track centreline: chainage and lateral/vertical offsets.

For each point p the foot point is the chainage s where ``(p − c(s))·T(s) = 0`` (the
closest centreline point, seed 6.3); the offsets are ``(p − c(s))·L`` (lateral, positive
to the left in the banked track plane) and ``(p − c(s))·U`` (vertical, along the track
normal). Method, vectorised over the points:

1. Nearest knot of a centreline table (knots every ≤ 2 m and at every joint, closer where
   the track is tight, at most a million of them) by a KD-tree.
2. Newton iterations on the second-order Taylor model of c(s) at that knot.
3. Newton steps on the exact geometry (:meth:`TrackModel.evaluate`) until the step is
   below 1e-7 m (at most 4; points that have converged drop out).

The table is built once per track and kept while the track lives. Forward motion maps to
increasing s, and s is continuous across joints. The foot point is unique as long as a
point is closer to the centreline than the radius of curvature and the track does not
pass near itself (a loop or a crossing within the offset limit).

Points beyond the track ends (the foot point would lie before s = 0 or after the end)
are not extrapolated: their chainage is NaN, their offsets are measured in the end
cross-section plane, and one :class:`~frenet.errors.DataWarning` says how many samples and
how many metres lie beyond each end. A point farther than ``max_offset_m`` (default
2.5 m, measured as hypot(lateral, vertical)) from the centreline is refused with a
:class:`~frenet.errors.DataError` naming the first such sample and its distance; so is a
point too far for the KD-tree's squared distances (beyond about 1e154 m).
"""

from __future__ import annotations

import math
import warnings
import weakref
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from frenet.errors import DataError, DataWarning, shorten
from frenet.geometry import rowdot
from frenet.track.base import (
    FloatArray,
    IntArray,
    Projection,
    TrackModel,
    chunked,
    section_index,
)

__all__ = ["DEFAULT_MAX_OFFSET_M", "Projection", "project"]

#: Default largest accepted distance in m of a point from the centreline.
DEFAULT_MAX_OFFSET_M = 2.5

_KNOT_SPACING_M = 2.0
_KNOT_TURN_RAD = 0.05  # largest heading change between knots
_MIN_KNOT_SPACING_M = 0.1
_MODEL_ITERATIONS = 2
_EXACT_ITERATIONS = 4
_CONVERGED_M = 1e-4  # offsets then err by ≲ step·|offset|·|dL/ds| < 1e-6 m
_END_TOLERANCE_M = 1e-6
#: Most knots in a table (about 100 MB with the KD-tree), and most points surveyed for the
#: curvature: a longer track gets wider spacings.
_MAX_KNOTS = 1_000_000


@dataclass(frozen=True, eq=False)
class _Table:
    """Centreline knots with position and first two derivatives, plus a KD-tree on them."""

    s: FloatArray
    position: FloatArray
    d1: FloatArray
    d2: FloatArray
    tree: Any
    step_limit_m: float  # largest model Newton step: twice the knot spacing


_TABLES: weakref.WeakKeyDictionary[Any, _Table] = weakref.WeakKeyDictionary()


def _table(track: TrackModel) -> _Table:
    """Return the (cached) knot table of ``track``."""
    table = _TABLES.get(track)
    if table is not None:
        return table
    from scipy.spatial import cKDTree

    length = track.length
    survey = np.linspace(0.0, length, _count(length, 1.0) + 1)
    with np.errstate(divide="ignore", invalid="ignore"):  # told below, in one line
        kappa = max(
            float(np.max(np.abs(track.evaluate(survey[rows]).curvature_1pm)))
            for rows in chunked(len(survey))
        )
    if not math.isfinite(kappa):
        raise DataError(
            f"track {shorten(track.name)}: the centreline's plan direction vanishes somewhere "
            "(its curvature is not finite); points cannot be projected onto it"
        )
    spacing = (
        _KNOT_SPACING_M
        if kappa == 0
        else float(np.clip(_KNOT_TURN_RAD / kappa, _MIN_KNOT_SPACING_M, _KNOT_SPACING_M))
    )
    uniform = np.linspace(0.0, length, _count(length, spacing) + 1)
    knots = np.unique(np.concatenate([uniform, track.section_starts_m]))
    position, d1, d2 = (np.empty((len(knots), 3)) for _ in range(3))
    for rows in chunked(len(knots)):
        state = track.evaluate(knots[rows])
        position[rows], d1[rows], d2[rows] = (
            state.position,
            state.dposition_ds,
            state.d2position_ds2,
        )
    table = _Table(
        knots,
        position,
        d1,
        d2,
        cKDTree(position),
        2.0 * float(np.max(np.diff(knots), initial=spacing)),
    )
    _TABLES[track] = table
    return table


def _count(length: float, spacing: float) -> int:
    """Return the number of intervals of at most ``spacing`` m over ``length`` m, 1 to a million.

    Args:
        length: Track length in m.
        spacing: Largest interval in m.
    """
    return int(np.clip(np.ceil(length / spacing), 1, _MAX_KNOTS))


def _metres(distance: float) -> str:
    """Return a distance in m for a message: two decimals, or three digits when huge."""
    return f"{distance:.2f}" if distance < 1e6 else f"{distance:.3g}"


def _newton_slope(residual: FloatArray, d1: FloatArray, d2: FloatArray) -> FloatArray:
    """Return d/ds of ``(p − c)·c'``, i.e. ``(p − c)·c'' − |c'|²``, kept below ``−|c'|²/2``.

    The bound only acts for points farther from the centreline than half its radius of
    curvature (which the offset limit refuses anyway); it keeps their steps finite.
    """
    speed_sq = rowdot(d1, d1)
    return np.minimum(rowdot(residual, d2) - speed_sq, -0.5 * speed_sq)


def _model_chainage(table: _Table, points: FloatArray, knot: IntArray) -> FloatArray:
    """Return foot-point chainages from the Taylor model at the knots (may be off the ends)."""
    c0, c1, c2 = table.position[knot], table.d1[knot], table.d2[knot]
    limit = table.step_limit_m
    delta = np.zeros(len(points))
    for _ in range(_MODEL_ITERATIONS):
        residual = points - c0 - c1 * delta[:, None] - 0.5 * c2 * (delta * delta)[:, None]
        tangent = c1 + c2 * delta[:, None]
        slope = _newton_slope(residual, tangent, c2)
        delta = delta - np.clip(rowdot(residual, tangent) / slope, -limit, limit)
    return np.asarray(table.s[knot] + delta, dtype=np.float64)


def _refine(
    track: TrackModel, points: FloatArray, s: FloatArray
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Newton steps on the exact geometry from chainages s within the track.

    Returns the chainage and the lateral and vertical offsets, each (M,). The offsets use
    the frame before the last step, corrected to first order in the step.
    """
    length = track.length
    s = s.copy()
    lateral = np.empty(len(points))
    vertical = np.empty(len(points))
    active = np.arange(len(points))
    for _ in range(_EXACT_ITERATIONS):
        state = track.evaluate(s[active])
        residual = points[active] - state.position
        slope = _newton_slope(residual, state.dposition_ds, state.d2position_ds2)
        new_s = np.clip(s[active] - rowdot(residual, state.dposition_ds) / slope, 0.0, length)
        step = new_s - s[active]
        residual -= state.dposition_ds * step[:, None]
        lateral[active] = rowdot(residual, state.lateral)
        vertical[active] = rowdot(residual, state.up)
        s[active] = new_s
        active = active[np.abs(step) > _CONVERGED_M]
        if not len(active):
            break
    return s, lateral, vertical


def _end_offsets(
    track: TrackModel, points: FloatArray, at_s: float
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Return (along T, lateral, vertical) offsets of points from the centreline point at_s."""
    state = track.evaluate(np.full(len(points), at_s))
    residual = points - state.position
    return (
        rowdot(residual, state.tangent),
        rowdot(residual, state.lateral),
        rowdot(residual, state.up),
    )


def project(
    track: TrackModel, points: ArrayLike, *, max_offset_m: float = DEFAULT_MAX_OFFSET_M
) -> Projection:
    """Project points onto the track centreline (see the module docstring).

    Args:
        track: A designed or measured track.
        points: Positions in m, (N, 3), world frame of the track.
        max_offset_m: Largest accepted distance from the centreline in m.

    Returns:
        The track coordinates of every point.

    Raises:
        DataError: If the points are not (N, 3) finite numbers, or one lies farther than
            ``max_offset_m`` from the centreline ("sample 120 is 5.00 m from the track
            centreline (limit 2.5 m)"), or the track's curvature is not finite somewhere.

    Warns:
        DataWarning: If some points lie beyond the track ends (they get NaN chainage).
    """
    array = np.asarray(points, dtype=np.float64)
    if array.ndim != 2 or array.shape[1] != 3:
        raise DataError(f"points to project must have shape (N, 3), got {array.shape}")
    bad = ~np.isfinite(array).all(axis=1)
    if bad.any():
        raise DataError(f"sample {int(np.argmax(bad))} holds NaN or inf; it cannot be projected")
    table = _table(track)
    count = len(array)
    knot_distance, knot = table.tree.query(array, workers=-1)
    lost = ~np.isfinite(knot_distance)  # the squared distance overflowed
    if lost.any():
        index = int(np.argmax(lost))
        # Far beyond the track's extent: the distance to any knot is the distance to it.
        residual = array[index] - table.position[0]
        far_m = float(np.hypot(np.hypot(residual[0], residual[1]), residual[2]))
        raise DataError(
            f"sample {index} is about {_metres(far_m)} m from the track centreline "
            f"(limit {max_offset_m:g} m)"
        )
    model_s = np.empty(count)
    for rows in chunked(count):
        model_s[rows] = _model_chainage(table, array[rows], knot[rows])
    side = np.zeros(count, dtype=np.int8)  # -1 before the start, +1 after the end
    side[model_s < -_END_TOLERANCE_M] = -1
    side[model_s > track.length + _END_TOLERANCE_M] = 1
    s = np.full(count, np.nan)
    lateral = np.empty(count)
    vertical = np.empty(count)
    beyond = np.zeros(count)  # metres beyond that end
    inside = np.flatnonzero(side == 0)
    inside_points = array if len(inside) == count else array[inside]
    inside_s = np.empty(len(inside))
    inside_lateral = np.empty(len(inside))
    inside_vertical = np.empty(len(inside))
    for rows in chunked(len(inside)):
        inside_s[rows], inside_lateral[rows], inside_vertical[rows] = _refine(
            track, inside_points[rows], np.clip(model_s[inside[rows]], 0.0, track.length)
        )
    s[inside], lateral[inside], vertical[inside] = inside_s, inside_lateral, inside_vertical
    for end, at_s in ((-1, 0.0), (1, track.length)):
        outside = np.flatnonzero(side == end)
        if len(outside):
            along, lateral[outside], vertical[outside] = _end_offsets(track, array[outside], at_s)
            beyond[outside] = np.maximum(end * along, 0.0)
    distance = np.hypot(lateral, vertical)
    far = distance > max_offset_m
    if far.any():
        index = int(np.argmax(far))
        extra = int(far.sum()) - 1
        more = f"; {extra} more samples exceed it" if extra else ""
        raise DataError(
            f"sample {index} is {_metres(distance[index])} m from the track centreline "
            f"(limit {max_offset_m:g} m){more}"
        )
    inside_all = side == 0
    if not inside_all.all():
        _warn_beyond(track, side, beyond)
    section = np.full(count, -1, dtype=np.intp)
    section[inside_all] = section_index(track.section_starts_m, s[inside_all])
    return Projection(s, lateral, vertical, section, inside_all)


def _warn_beyond(track: TrackModel, side: NDArray[np.int8], beyond: FloatArray) -> None:
    """Warn how many samples, and how many metres, lie before the start and after the end."""
    parts = []
    for end, where in ((-1, "before its start"), (1, "after its end")):
        mask = side == end
        if mask.any():
            parts.append(
                f"{int(mask.sum())} samples {where} (up to {_metres(np.max(beyond[mask]))} m)"
            )
    warnings.warn(
        f"track {shorten(track.name)}: {' and '.join(parts)} are outside the track; "
        "their track coordinates are NaN",
        DataWarning,
        stacklevel=3,
    )
