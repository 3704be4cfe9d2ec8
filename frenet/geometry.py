"""Frenet geometry of a trajectory: tangent, signed normal, curvature, torsion, Frenet–Euler angles.

Input is the time derivatives of the position (velocity ṙ, acceleration r̈, jerk r⃛,
each (N, 3)) and, optionally, the noise they carry (:class:`SampleNoise`); output is a
:class:`FrenetFrame` of per-sample arrays. Formulas (PHYSICS.md, seed eqs. 2.13–2.20 and
3.1 with the corrected 3.4):

* speed ``ṡ = |ṙ|``, tangent ``t = ṙ/ṡ``, tangential acceleration ``s̈ = t·r̈``
* normal acceleration ``a_n = r̈ − s̈ t``, curvature ``κ = |a_n|/ṡ²``
* principal normal ``n = a_n/|a_n|``; **signed normal** ``n_s = σ n`` with
  ``σ = sign(t_x n_y − t_y n_x)`` so that it never flips at inflections, signed curvature
  ``κ_s = σ κ`` (positive turning left seen from above), binormal ``b = t × n_s``
* torsion ``τ = (ṙ × r̈)·r⃛ / |ṙ × r̈|²`` (independent of the sign convention)
* ``ψ = atan2(t_y, t_x)``, ``θ = atan2(t_z, hypot(t_x, t_y))``,
  ``φ = atan2(−n_z, t_x n_y − t_y n_x)`` evaluated on ``n_s``, hence ``φ ∈ [−π/2, π/2]``

What the data can support is decided per sample from the noise σ_v, σ_a, σ_j (1σ per
axis) of the derivatives (docs/physics.md, "What the noise allows"):

* **stationary** (``ṡ`` below ``max(stationary_speed_mps, 3 σ_v)``): t, n, b, angles and κ
  are NaN; flagged :attr:`SampleFlag.STATIONARY`.
* **resolved curvature**: the relative error of κ,
  ``ε_κ = √((δa_n/|a_n|)² + (2 σ_v/ṡ)²)`` with ``δa_n = √(σ_a² + (s̈ σ_v/ṡ)²)``, is at most
  ``curvature_tolerance`` and ``|a_n| ≥ curvature_floor_mps2``. Only there κ, n, φ and
  the torsion come from a_n.
* **zero curvature** (``|a_n|`` below ``max(curvature_floor_mps2, δa_n/curvature_tolerance)``
  and the largest curvature that this hides, that bound over ṡ², at most
  ``straight_curvature_1pm``): κ = 0 and the normal is taken from the limit, the
  normal-plane part of the jerk (the seed's de l'Hôpital remark), where that is resolved
  to the same tolerance; flagged :attr:`SampleFlag.ZERO_CURVATURE_LIMIT`.
* **unresolved curvature** (neither): κ, n, b and φ are NaN; flagged
  :attr:`SampleFlag.CURVATURE_UNRESOLVED`. ``|a_n|`` is kept where it is above its noise
  and 0 where it is below.
* **undefined φ** (no resolved normal): n, b and φ are NaN; flagged
  :attr:`SampleFlag.PHI_UNDEFINED`.
* **vertical motion plane** (``|t_x n_y − t_y n_x|`` within 3 times the normal's angular
  error): σ is taken as ``−sign(n_z)``, so that n_s points down, φ = +π/2 on a vertical
  plane and the result does not depend on the compass heading; flagged
  :attr:`SampleFlag.VERTICAL_PLANE`.

Degenerate samples never raise and never warn.
"""

from __future__ import annotations

import enum
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]

DEFAULT_STATIONARY_SPEED_MPS = 1e-3
DEFAULT_CURVATURE_FLOOR_MPS2 = 1e-6
DEFAULT_JERK_FLOOR_MPS3 = 1e-6
#: Largest relative error (1σ) of κ, and angular error of the normal in rad, for which
#: they count as known: 0.2, i.e. |a_n| at least 5 times its noise.
DEFAULT_CURVATURE_TOLERANCE = 0.2
#: A path whose curvature the noise could hide only up to this (1/m) counts as straight
#: (κ = 0): R = 10 km, beyond the largest radii of high-speed lines.
DEFAULT_STRAIGHT_CURVATURE_1PM = 1e-4
#: Noise multiples for a standstill and for a vertical motion plane.
NOISE_SIGMAS = 3.0


class SampleFlag(enum.IntFlag):
    """Bits of the ``flags`` result column.

    Attributes:
        STATIONARY: Speed below the stationary threshold; tangent and angles undefined (1).
        PHI_UNDEFINED: No resolved motion plane, so the normal, b and φ are NaN (2).
        ZERO_CURVATURE_LIMIT: κ = 0 within the noise; the normal comes from the jerk
            (de l'Hôpital limit) (4).
        CURVATURE_UNRESOLVED: The noise leaves κ unknown (too slow, or |a_n| too close
            to its noise): κ is NaN (8).
        VERTICAL_PLANE: The horizontal part of the normal is within its noise; the sign of
            n_s is taken from n_z (n_s points down, φ = +π/2 on a vertical plane) (16).
    """

    NONE = 0
    STATIONARY = 1
    PHI_UNDEFINED = 2
    ZERO_CURVATURE_LIMIT = 4
    CURVATURE_UNRESOLVED = 8
    VERTICAL_PLANE = 16


@dataclass(frozen=True, eq=False)
class SampleNoise:
    """Noise (1σ per axis) of the derivatives, a number or one value per sample (N,).

    An infinite value says that no noise figure bounds the error there (a smoother
    extrapolating at a record's end): κ and the normal are then unresolved.

    Attributes:
        velocity_mps: Velocity noise σ_v in m/s.
        acceleration_mps2: Acceleration noise σ_a in m/s².
        jerk_mps3: Jerk noise σ_j in m/s³.
    """

    velocity_mps: float | FloatArray = 0.0
    acceleration_mps2: float | FloatArray = 0.0
    jerk_mps3: float | FloatArray = 0.0


@dataclass(frozen=True, eq=False)
class FrenetFrame:
    """Per-sample Frenet quantities of one trajectory; arrays have N rows.

    Attributes:
        speed: ṡ in m/s, (N,).
        accel_tangential: s̈ in m/s², (N,).
        accel_normal: |a_n| in m/s², (N,).
        curvature: κ ≥ 0 in 1/m, (N,).
        curvature_signed: κ_s in 1/m, (N,); positive turning left.
        torsion: τ in 1/m, (N,).
        tangent: t, (N, 3).
        normal: signed normal n_s, (N, 3).
        binormal: b = t × n_s, (N, 3).
        psi: curvature angle ψ in rad, (N,), in (−π, π].
        theta: vertical development angle θ in rad, (N,), in [−π/2, π/2].
        phi: Frenet bank angle φ in rad, (N,), in [−π/2, π/2].
        flags: :class:`SampleFlag` bits, (N,) int.
        normal_error: Angular error (1σ) of the normal in rad, (N,); NaN where the
            normal is.
    """

    speed: FloatArray
    accel_tangential: FloatArray
    accel_normal: FloatArray
    curvature: FloatArray
    curvature_signed: FloatArray
    torsion: FloatArray
    tangent: FloatArray
    normal: FloatArray
    binormal: FloatArray
    psi: FloatArray
    theta: FloatArray
    phi: FloatArray
    flags: NDArray[np.int64]
    normal_error: FloatArray

    @property
    def radius(self) -> FloatArray:
        """Radius of curvature 1/κ in m, (N,); inf on straight samples, NaN when stationary."""
        with np.errstate(divide="ignore"):
            return np.asarray(1.0 / self.curvature, dtype=np.float64)

    @property
    def radius_signed(self) -> FloatArray:
        """Signed radius 1/κ_s in m, (N,); positive turning left, ±inf on straight samples."""
        with np.errstate(divide="ignore"):
            return np.asarray(1.0 / self.curvature_signed, dtype=np.float64)


def rowdot(a: FloatArray, b: FloatArray) -> FloatArray:
    """Row-wise dot product of two (N, 3) arrays, shape (N,).

    Args:
        a: Vectors, shape (N, 3).
        b: Vectors, shape (N, 3).

    Returns:
        ``a[i] · b[i]`` for each row, shape (N,).
    """
    return np.asarray(np.einsum("ij,ij->i", a, b), dtype=np.float64)


def _cross(a: FloatArray, b: FloatArray) -> FloatArray:
    """Row-wise cross product of two (N, 3) arrays, shape (N, 3)."""
    out = np.empty_like(a)
    out[:, 0] = a[:, 1] * b[:, 2] - a[:, 2] * b[:, 1]
    out[:, 1] = a[:, 2] * b[:, 0] - a[:, 0] * b[:, 2]
    out[:, 2] = a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]
    return out


def frenet_frame(
    velocity: FloatArray,
    acceleration: FloatArray,
    jerk: FloatArray,
    *,
    stationary_speed_mps: float = DEFAULT_STATIONARY_SPEED_MPS,
    curvature_floor_mps2: float = DEFAULT_CURVATURE_FLOOR_MPS2,
    jerk_floor_mps3: float = DEFAULT_JERK_FLOOR_MPS3,
    noise: SampleNoise | None = None,
    curvature_tolerance: float = DEFAULT_CURVATURE_TOLERANCE,
    straight_curvature_1pm: float = DEFAULT_STRAIGHT_CURVATURE_1PM,
) -> FrenetFrame:
    """Compute the Frenet frame, curvature, torsion and Frenet–Euler angles.

    Args:
        velocity: ṙ in m/s, shape (N, 3).
        acceleration: r̈ in m/s², shape (N, 3).
        jerk: r⃛ in m/s³, shape (N, 3); used for torsion and the zero-curvature limit.
        stationary_speed_mps: Speeds below this (or below 3 σ_v) are stationary samples.
        curvature_floor_mps2: Smallest |a_n| that can resolve a curvature (the floor of
            round-off for exact data), m/s².
        jerk_floor_mps3: Smallest normal-plane jerk that can give the normal where κ = 0.
        noise: Noise of the derivatives, per sample or one value; None for exact data.
        curvature_tolerance: Largest relative error of κ (and angular error of n, rad)
            for which they count as known.
        straight_curvature_1pm: Below-noise samples count as straight (κ = 0) only where
            the noise hides no curvature above this, 1/m; elsewhere κ is unresolved.

    Returns:
        The per-sample Frenet quantities.
    """
    v = np.asarray(velocity, dtype=np.float64)
    a = np.asarray(acceleration, dtype=np.float64)
    j = np.asarray(jerk, dtype=np.float64)
    n_samples = v.shape[0]
    noise = noise or SampleNoise()
    sigma_v, sigma_a, sigma_j = (
        np.broadcast_to(np.asarray(value, dtype=np.float64), (n_samples,))
        for value in (noise.velocity_mps, noise.acceleration_mps2, noise.jerk_mps3)
    )
    tolerance = float(curvature_tolerance)

    speed = np.sqrt(rowdot(v, v))
    moving = speed >= np.maximum(stationary_speed_mps, NOISE_SIGMAS * sigma_v)
    still = ~moving

    # Tangent with zeros where undefined, for the products below.
    t_safe = np.zeros_like(v)
    np.divide(v, speed[:, None], out=t_safe, where=moving[:, None])
    with np.errstate(divide="ignore", invalid="ignore"):
        # Direction error of t (rad); it also leaks s̈ into a_n.
        tangent_error = np.where(moving, sigma_v / speed, np.inf)

    accel_tangential = rowdot(t_safe, a)
    normal = a - accel_tangential[:, None] * t_safe  # a_n, normalised below
    length = np.sqrt(rowdot(normal, normal))  # |a_n|, or the jerk's where κ = 0
    with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
        noise_an = np.hypot(sigma_a, accel_tangential * tangent_error)
        bound_an = np.maximum(curvature_floor_mps2, noise_an / tolerance)
        relative = np.hypot(noise_an / length, 2.0 * tangent_error)
        curved = moving & (length >= bound_an) & (relative <= tolerance)
        below = moving & (length < bound_an) & np.isfinite(bound_an)
        straight = below & (bound_an / speed**2 <= straight_curvature_1pm)
        error = np.hypot(np.maximum(noise_an, curvature_floor_mps2) / length, tangent_error)
        curvature = np.where(curved, length / speed**2, np.where(straight, 0.0, np.nan))
    del noise_an, bound_an, relative
    unresolved = moving & ~curved & ~straight
    accel_normal = np.where(below, 0.0, length)
    np.copyto(accel_normal, np.nan, where=still | (unresolved & ~below))
    np.copyto(accel_tangential, np.nan, where=still)
    flags = (
        still * (SampleFlag.STATIONARY | SampleFlag.PHI_UNDEFINED)
        | unresolved * (SampleFlag.CURVATURE_UNRESOLVED | SampleFlag.PHI_UNDEFINED)
        | straight * SampleFlag.ZERO_CURVATURE_LIMIT
    ).astype(np.int64)

    # Where κ = 0 the normal comes from the normal-plane jerk (the de l'Hôpital limit).
    defined = curved
    if straight.any():
        along = rowdot(t_safe, j)
        jerk_normal = j - along[:, None] * t_safe
        jerk_length = np.sqrt(rowdot(jerk_normal, jerk_normal))
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            noise_jn = np.hypot(sigma_j, along * tangent_error)
            jerk_error = np.hypot(
                np.maximum(noise_jn, jerk_floor_mps3) / jerk_length, tangent_error
            )
            usable = straight & (
                (jerk_length >= np.maximum(jerk_floor_mps3, noise_jn / tolerance))
                & (jerk_error <= tolerance)
            )
        np.copyto(normal, jerk_normal, where=straight[:, None])
        np.copyto(length, jerk_length, where=straight)
        np.copyto(error, jerk_error, where=usable)
        defined = curved | usable
        flags |= (straight & ~usable) * SampleFlag.PHI_UNDEFINED
        del along, jerk_normal, jerk_length, noise_jn, jerk_error, usable
    np.divide(normal, length[:, None], out=normal, where=defined[:, None])
    np.copyto(normal, np.nan, where=~defined[:, None])
    np.copyto(error, np.nan, where=~defined)

    # Signed normal: σ = sign(t_x n_y − t_y n_x), or −sign(n_z) where the plane is vertical.
    lateral = t_safe[:, 0] * normal[:, 1] - t_safe[:, 1] * normal[:, 0]
    with np.errstate(invalid="ignore"):
        vertical = defined & (np.abs(lateral) <= NOISE_SIGMAS * error)
        sigma = np.where(
            vertical,
            np.where(normal[:, 2] > 0.0, -1.0, 1.0),
            np.where(lateral < 0.0, -1.0, 1.0),
        )
    flags |= vertical * SampleFlag.VERTICAL_PLANE
    normal *= sigma[:, None]
    curvature_signed = np.where(curved, curvature * sigma, curvature)
    binormal = _cross(t_safe, normal)

    cross_va = _cross(v, a)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        torsion = np.where(curved, rowdot(cross_va, j) / rowdot(cross_va, cross_va), np.nan)
    del cross_va

    tangent = t_safe
    np.copyto(tangent, np.nan, where=still[:, None])
    psi = np.arctan2(tangent[:, 1], tangent[:, 0])
    theta = np.arctan2(tangent[:, 2], np.hypot(tangent[:, 0], tangent[:, 1]))
    phi = np.arctan2(-normal[:, 2], np.abs(lateral))

    return FrenetFrame(
        speed=speed,
        accel_tangential=accel_tangential,
        accel_normal=accel_normal,
        curvature=curvature,
        curvature_signed=curvature_signed,
        torsion=torsion,
        tangent=tangent,
        normal=normal,
        binormal=binormal,
        psi=psi,
        theta=theta,
        phi=phi,
        flags=flags,
        normal_error=error,
    )
