"""What every track model provides: :class:`TrackModel`, :class:`TrackState`, :class:`Projection`.

Designed tracks (:class:`frenet.track.Track`) and measured centrelines
(:class:`frenet.track.MeasuredTrack`) share this interface, so projection and the
track-relative quantities work on either.

Canted track frame along the centreline (PHYSICS.md "Track geometry", seed 6.2-6.3):

* ``T``: unit tangent of the centreline, towards increasing s.
* ``L``: lateral unit vector, to the left, in the track plane: the horizontal left
  normal ``N_h = ẑ × T / |ẑ × T|`` tilted by the bank angle,
  ``L = cos φ_t N_h − sin φ_t U_0`` with ``U_0 = T × N_h`` (the un-banked up).
* ``U = T × L = cos φ_t U_0 + sin φ_t N_h``: normal to the track plane, upwards.

The bank angle φ_t comes from the signed superelevation (cant) h (positive when the right
rail is raised, as in a left-hand curve) over the cant reference b, the distance between
the rail-head centres over which h is measured (EN 13803, AREMA: ≈ 1.500 m for standard
gauge): with the cant rule ``"sine"`` (default) ``sin φ_t = h / b``, the cross-section
turned rigidly about the low rail; with ``"tangent"`` ``tan φ_t = h / b``, the seed's
eq. 6.2 with b = G (the ``seed-300m`` preset). φ_t has the sign of the motion's Frenet
bank angle φ: for a left curve the left side is lower, L points slightly down and
φ_t > 0.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Literal, Protocol

import numpy as np
from numpy.typing import ArrayLike, NDArray

from frenet.errors import DataError, shorten

__all__ = [
    "CANT_RULES",
    "CHUNK_ROWS",
    "DEFAULT_GAUGE_M",
    "MAX_COORDINATE_M",
    "MAX_GAUGE_M",
    "MAX_SECTIONS",
    "MAX_TRACK_LENGTH_M",
    "RAIL_HEAD_ALLOWANCE_M",
    "CantRule",
    "FloatArray",
    "IntArray",
    "Projection",
    "TrackModel",
    "TrackState",
    "bank_angle",
    "cant_problem",
    "canted_frame",
    "check_chainage",
    "chunked",
    "default_cant_reference_m",
    "number_or_nan",
    "section_index",
    "section_label",
]

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.intp]

#: Standard gauge in m.
DEFAULT_GAUGE_M = 1.435
#: The rail-head centres lie this much (m) farther apart than the gauge faces: half a
#: head width (≈ 65–72 mm) on each side, rounded so that standard gauge gives the 1.500 m
#: of EN 13803 and AREMA. Pass a track's own ``cant_reference_m`` for other rails.
RAIL_HEAD_ALLOWANCE_M = 0.065

#: Widest accepted gauge in m (the broadest ever built is 2.14 m).
MAX_GAUGE_M = 3.0
#: Longest accepted track in m (1000 km): bounds the tables built along it.
MAX_TRACK_LENGTH_M = 1e6
#: Most sections a designed track may have.
MAX_SECTIONS = 5000
#: Largest accepted |coordinate| of a track position, and |s| of a measured one, in m
#: (projected or geocentric coordinates stay below 1e7 m).
MAX_COORDINATE_M = 1e8

CantRule = Literal["sine", "tangent"]
#: How the bank angle follows from the cant h and the reference b: ``sin φ_t = h/b``
#: (rigid cross-section, the standards' definition) or ``tan φ_t = h/b`` (seed eq. 6.2).
CANT_RULES: tuple[CantRule, ...] = ("sine", "tangent")

#: Rows evaluated at a time in bulk operations (keeps temporaries in the CPU cache).
CHUNK_ROWS = 1 << 15

#: Relative tolerance on s beyond the track ends that is still accepted (rounding).
_S_TOLERANCE = 1e-9


@dataclass(frozen=True, eq=False)
class TrackState:
    """Track geometry at N chainages; every array has N rows.

    Attributes:
        s_m: Chainage in m, (N,).
        position: Centreline position in m, (N, 3).
        tangent: Unit tangent T, (N, 3).
        lateral: Unit lateral vector L (to the left, in the banked track plane), (N, 3).
        up: Unit track normal U = T × L, (N, 3).
        curvature_1pm: Signed horizontal curvature in 1/m, (N,); positive turning left.
        heading_rad: Heading of the tangent in the horizontal plane in rad, (N,).
        superelevation_m: Signed superelevation h in m, (N,); positive: right rail raised.
        bank_rad: Track bank angle φ_t in rad, (N,): asin(h/b), or atan(h/b) under the
            tangent cant rule (b the cant reference).
        section: Section index, (N,) int.
        section_labels: Label of every section of the track, such as ``"2:curve"``.
        dposition_ds: dc/ds, (N, 3), dimensionless (not unit length where the track climbs).
        d2position_ds2: d²c/ds² in 1/m, (N, 3).
    """

    s_m: FloatArray
    position: FloatArray
    tangent: FloatArray
    lateral: FloatArray
    up: FloatArray
    curvature_1pm: FloatArray
    heading_rad: FloatArray
    superelevation_m: FloatArray
    bank_rad: FloatArray
    section: IntArray
    section_labels: tuple[str, ...]
    dposition_ds: FloatArray
    d2position_ds2: FloatArray

    @property
    def label(self) -> NDArray[np.str_]:
        """Section label of every row, such as ``"2:curve"``, (N,) str."""
        return np.asarray(self.section_labels)[self.section]


@dataclass(frozen=True, eq=False)
class Projection:
    """Track coordinates of N points (:func:`frenet.track.project`).

    Attributes:
        s_track_m: Chainage of the foot point in m, (N,); NaN beyond the track ends.
        lateral_offset_m: Offset along L in m, (N,) (positive to the left).
        vertical_offset_m: Offset along U in m, (N,) (positive up from the track plane).
        section: Section index, (N,) int; -1 beyond the track ends.
        inside: True where the foot point lies on the track, (N,) bool.
    """

    s_track_m: FloatArray
    lateral_offset_m: FloatArray
    vertical_offset_m: FloatArray
    section: IntArray
    inside: NDArray[np.bool_]


class TrackModel(Protocol):
    """Interface shared by designed and measured tracks.

    Chainage s runs from 0 to :attr:`length` along the centreline (plan chainage for
    designed tracks, the file's s column for measured ones).
    """

    @property
    def name(self) -> str:
        """Track name."""
        ...

    @property
    def length(self) -> float:
        """Length in m (largest chainage)."""
        ...

    @property
    def gauge_m(self) -> float:
        """Gauge G in m."""
        ...

    @property
    def cant_reference_m(self) -> float:
        """Cant reference b in m: the rail-head centre distance over which h is measured."""
        ...

    @property
    def cant_rule(self) -> CantRule:
        """``"sine"`` (sin φ_t = h/b) or ``"tangent"`` (tan φ_t = h/b)."""
        ...

    @property
    def section_starts_m(self) -> FloatArray:
        """Start chainage of each section in m, (K,), increasing, first 0."""
        ...

    @property
    def section_labels(self) -> tuple[str, ...]:
        """Unique label of each section, e.g. ``"2:curve"`` (K entries)."""
        ...

    def evaluate(self, s: ArrayLike) -> TrackState:
        """Return the track geometry at chainages ``s`` in m, (N,)."""
        ...

    def project(self, points: ArrayLike, *, max_offset_m: float = ...) -> Projection:
        """Project points (N, 3) onto the centreline.

        Args:
            points: Points in m, (N, 3).
            max_offset_m: Largest accepted distance from the centreline in m.

        Returns:
            Chainage and lateral and vertical offsets in m, section and inside flag,
            each (N,).
        """
        ...

    def to_dict(self) -> dict[str, Any]:
        """Return the track-file mapping of this track."""
        ...


def chunked(count: int) -> list[slice]:
    """Return slices of at most :data:`CHUNK_ROWS` rows covering ``range(count)``."""
    return [slice(start, min(start + CHUNK_ROWS, count)) for start in range(0, count, CHUNK_ROWS)]


def check_chainage(s: ArrayLike, length: float, name: str) -> FloatArray:
    """Return ``s`` as a 1-D float array within ``[0, length]``.

    Values beyond the ends by a rounding margin are clamped onto them.

    Args:
        s: Chainage in m, a scalar or (N,).
        length: Track length in m.
        name: Track name for the error message.

    Returns:
        Chainages in m, (N,) (N = 1 for a scalar).

    Raises:
        DataError: If s is not finite or lies outside the track.
    """
    values = np.atleast_1d(np.asarray(s, dtype=np.float64))
    where = f"track {shorten(name)}"
    if values.ndim != 1:
        raise DataError(f"{where}: s must be a scalar or a 1-D array, got shape {values.shape}")
    bad = ~np.isfinite(values)
    if bad.any():
        raise DataError(f"{where}: s holds NaN or inf (first at index {int(np.argmax(bad))})")
    margin = _S_TOLERANCE * max(length, 1.0)
    outside = (values < -margin) | (values > length + margin)
    if outside.any():
        index = int(np.argmax(outside))
        raise DataError(
            f"{where}: s = {values[index]:.6g} m (index {index}) is outside "
            f"the track, 0 to {length:.6g} m"
        )
    return np.clip(values, 0.0, length)


def section_index(section_starts_m: FloatArray, s: FloatArray) -> IntArray:
    """Return the index of the section holding each chainage, (N,) int.

    A joint belongs to the section that starts there; the track end to the last section.

    Args:
        section_starts_m: Start chainage of each section, (K,), increasing, first 0.
        s: Chainages within the track, (N,).
    """
    index = np.searchsorted(section_starts_m, s, side="right") - 1
    return np.clip(index, 0, len(section_starts_m) - 1).astype(np.intp)


def default_cant_reference_m(gauge_m: float) -> float:
    """Return the default cant reference for a gauge: G + :data:`RAIL_HEAD_ALLOWANCE_M`, m.

    Args:
        gauge_m: Gauge G in m.
    """
    return round(float(gauge_m) + RAIL_HEAD_ALLOWANCE_M, 9)


def number_or_nan(value: Any) -> float:
    """Return a number (not a boolean) as a float; NaN for anything else or an overflow.

    Args:
        value: Any value, e.g. a field of a document.
    """
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        return math.nan
    try:
        return float(value)
    except OverflowError:  # an integer beyond the float range
        return math.nan


def cant_problem(gauge_m: float, cant_reference_m: Any, cant_rule: Any) -> tuple[str, str] | None:
    """Return ``(field, message)`` for an invalid cant reference or rule, or None.

    Args:
        gauge_m: Gauge G in m (already checked).
        cant_reference_m: Rail-head centre distance b in m; from the gauge to twice it.
        cant_rule: One of :data:`CANT_RULES`.
    """
    reference = number_or_nan(cant_reference_m)
    if not (math.isfinite(reference) and reference >= gauge_m):
        return "cant_reference_m", (
            f"must be a number >= gauge_m ({gauge_m:g} m: the rail-head centres lie outside "
            f"the gauge faces), got {shorten(cant_reference_m)}"
        )
    if reference > 2.0 * gauge_m:
        return "cant_reference_m", (
            f"must be at most twice gauge_m ({2.0 * gauge_m:g} m), got {shorten(cant_reference_m)}"
        )
    if cant_rule not in CANT_RULES:
        return "cant_rule", f"must be one of {', '.join(CANT_RULES)}, got {shorten(cant_rule)}"
    return None


def bank_angle(superelevation_m: FloatArray, cant_reference_m: float, cant_rule: str) -> FloatArray:
    """Return the track bank angle φ_t in rad from the cant, (N,) (module docstring).

    Args:
        superelevation_m: Signed cant h in m, (N,); |h| below the cant reference.
        cant_reference_m: Cant reference b in m.
        cant_rule: ``"sine"`` (sin φ_t = h/b) or ``"tangent"`` (tan φ_t = h/b).
    """
    ratio = np.asarray(superelevation_m, dtype=np.float64) / cant_reference_m
    return np.arcsin(ratio) if cant_rule == "sine" else np.arctan(ratio)


def canted_frame(
    dposition_ds: FloatArray, bank_rad: FloatArray
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Return the canted track frame ``(T, L, U)``, each (N, 3), see the module docstring.

    Args:
        dposition_ds: Centreline derivative dc/ds, (N, 3); its plan part must not vanish.
        bank_rad: Track bank angle φ_t in rad, (N,).
    """
    dx, dy, dz = dposition_ds[:, 0], dposition_ds[:, 1], dposition_ds[:, 2]
    plan = np.hypot(dx, dy)
    norm = np.hypot(plan, dz)
    # Horizontal left normal N_h = (-t_y, t_x, 0)/plan and un-banked up U_0 = T × N_h.
    left_x, left_y = -dy / plan, dx / plan
    plan_share, climb = plan / norm, dz / norm
    up0_x, up0_y = -climb * left_y, climb * left_x
    cos_bank, sin_bank = np.cos(bank_rad), np.sin(bank_rad)
    tangent = np.empty_like(dposition_ds)
    tangent[:, 0], tangent[:, 1], tangent[:, 2] = dx / norm, dy / norm, climb
    lateral = np.empty_like(dposition_ds)
    lateral[:, 0] = cos_bank * left_x - sin_bank * up0_x
    lateral[:, 1] = cos_bank * left_y - sin_bank * up0_y
    lateral[:, 2] = -sin_bank * plan_share
    up = np.empty_like(dposition_ds)
    up[:, 0] = cos_bank * up0_x + sin_bank * left_x
    up[:, 1] = cos_bank * up0_y + sin_bank * left_y
    up[:, 2] = cos_bank * plan_share
    return tangent, lateral, up


def section_label(index: int, kind: str) -> str:
    """Return the label of section ``index`` (from 0) of the given kind, e.g. ``"2:curve"``.

    Args:
        index: Section index, from 0.
        kind: Section kind, e.g. ``"curve"``.
    """
    return f"{index}:{kind}"
