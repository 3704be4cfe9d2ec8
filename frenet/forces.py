"""Forces from the motion trajectory: centrifugal inertia force and the Frenet force balance.

Formulas (PHYSICS.md; seed eqs. 2.20, 3.5, 6.1, 6.8, 6.9), with the signed normal n_s
and signed curvature κ_s of :mod:`frenet.geometry`:

* centrifugal inertia force ``F_c = −m (r̈ − s̈ t) = −m ṡ² κ_s n_s``, pointing away from the
  centre of curvature (outward, as railway engineers read "centrifugal"), magnitude
  ``m ṡ²/R``; the seed's eq. 2.20 writes the same magnitude along n, towards the centre
* gravity in the motion (osculating) plane ``F_gn = m g·n_s = −m g n_s,z = m g cosθ sinφ``
* Frenet unbalanced acceleration ``a_u = ṡ² κ_s − g cosθ sinφ`` along n_s
* along-path Frenet balance speed ``√(R_s g cosθ sinφ)``, ``R_s = 1/κ_s``, defined only where
  κ is resolved, ``R_s sinφ > 0``, the tilt of the motion plane is resolved (``|n_z|`` at
  least 3 times the normal's angular error) and the value is at most
  ``balance_speed_ceiling_mps`` (NaN elsewhere)

Without a mass the force arrays are NaN; accelerations and speeds do not need one.
At stationary samples and where |a_n| is below its noise the centrifugal force is zero;
where the geometry leaves κ unresolved above the noise it is NaN; where the motion plane
is undefined the motion-plane gravity component is NaN.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from frenet.geometry import NOISE_SIGMAS, FrenetFrame, SampleFlag

FloatArray = NDArray[np.float64]

STANDARD_GRAVITY_MPS2 = 9.80665
#: Frenet balance speeds above this (m/s) are not reported: 160 m/s is above the fastest
#: any vehicle has run on rails (574.8 km/h = 159.7 m/s, 2007), so no vehicle is balanced
#: there; such values come from nearly straight paths.
BALANCE_SPEED_CEILING_MPS = 160.0


@dataclass(frozen=True, eq=False)
class FrenetForces:
    """Per-sample forces and balance quantities of one body; arrays have N rows.

    Attributes:
        centrifugal: F_c = −m ṡ²κ_s n_s in N, (N, 3), outward from the centre of
            curvature; NaN without a mass.
        centrifugal_magnitude: |F_ic| = m ṡ²κ in N, (N,); NaN without a mass.
        gravity_motion_plane: F_gn = m g cosθ sinφ in N, (N,); NaN without a mass.
        unbalanced_accel: a_u = ṡ²κ_s − g cosθ sinφ in m/s², (N,).
        balance_speed_path: √(R_s g cosθ sinφ) in m/s, (N,); NaN where undefined.
    """

    centrifugal: FloatArray
    centrifugal_magnitude: FloatArray
    gravity_motion_plane: FloatArray
    unbalanced_accel: FloatArray
    balance_speed_path: FloatArray


def frenet_forces(
    frame: FrenetFrame,
    mass_kg: float | None,
    *,
    gravity_mps2: float = STANDARD_GRAVITY_MPS2,
    vertical_floor_mps2: float = 0.0,
    balance_speed_ceiling_mps: float = BALANCE_SPEED_CEILING_MPS,
) -> FrenetForces:
    """Compute the centrifugal force and the motion-plane gravity balance.

    Args:
        frame: The Frenet quantities of the trajectory.
        mass_kg: Body mass in kg, or None (force arrays are then NaN).
        gravity_mps2: Magnitude of gravity in m/s² (acting along −z).
        vertical_floor_mps2: The balance speed is left undefined (NaN) where the
            vertical part of the normal acceleration, |a_n n_z|, is below this: there the
            sign of sinφ is noise.
        balance_speed_ceiling_mps: Frenet balance speeds above this are NaN, m/s.

    Returns:
        The per-sample forces and balance quantities.
    """
    stationary = (frame.flags & SampleFlag.STATIONARY) != 0
    # ṡ²κ_s where κ is known; |a_n| (0 below its noise, NaN above it) where it is not.
    known = np.isfinite(frame.curvature_signed)
    centripetal = np.where(
        stationary,
        0.0,
        np.where(known, frame.speed**2 * frame.curvature_signed, frame.accel_normal),
    )
    centrifugal = np.nan_to_num(frame.normal)  # becomes −a_n (outward), then the force
    centrifugal *= -centripetal[:, None]
    # g·n_s with g = (0, 0, −g): equals g cosθ sinφ.
    gravity_accel = -gravity_mps2 * frame.normal[:, 2]
    unbalanced = centripetal - gravity_accel

    with np.errstate(divide="ignore", invalid="ignore"):
        product = frame.radius_signed * gravity_accel
    with np.errstate(invalid="ignore"):
        tilt = np.abs(frame.normal[:, 2])
        banked = (np.abs(frame.accel_normal) * tilt > vertical_floor_mps2) & (
            tilt >= NOISE_SIGMAS * frame.normal_error
        )
        defined = (
            np.isfinite(product)
            & (product > 0.0)
            & banked
            & (product <= balance_speed_ceiling_mps**2)
        )
    balance = np.full(frame.speed.shape, np.nan)
    balance[defined] = np.sqrt(product[defined])

    scale = np.nan if mass_kg is None else float(mass_kg)
    return FrenetForces(
        centrifugal=np.multiply(scale, centrifugal, out=centrifugal),
        centrifugal_magnitude=scale * np.abs(centripetal),
        gravity_motion_plane=scale * gravity_accel,
        unbalanced_accel=unbalanced,
        balance_speed_path=balance,
    )
