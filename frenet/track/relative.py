"""Track-relative quantities of a body: track coordinates, angle of attack, track-plane forces.

:func:`track_relative` projects a body's positions onto the track
(:func:`frenet.track.project`) and compares its motion with the track frame (T, L, U) at
the foot point (PHYSICS.md "Track geometry" and "Angle of attack"; seed 6.2-6.4, 6.10).
:func:`track_forces` evaluates the track-plane balance that practice uses (seed 6.2,
Boocock's cant deficiency). Columns, each (N,):

==============================  ==========================================================
``s_track_m``                   chainage of the foot point, m (NaN beyond the track ends)
``lateral_offset_m``            offset along L (positive left, in the banked track plane), m
``vertical_offset_m``           offset along U (track normal), m
``section``                     section label, e.g. ``"2:curve"`` (indices from 0); ``""``
                                beyond the track ends
``track_curvature_1pm``         signed horizontal track curvature κ_t, 1/m (+ turning left)
``track_bank_rad``              track bank angle φ_t, rad (+ for a left curve): asin(h/b)
                                over the cant reference b, atan(h/b) under the tangent rule
``superelevation_m``            signed superelevation h, m (+: right rail raised)
``r_s1``                        t·T, cosine between the trajectory and track tangents
``forward_speed_mps``           V = ṡ r_s1, speed along the track tangent, m/s (6.4, 6.7)
``angle_of_attack_rad``         yaw of the body (wheelset) against T in the track plane,
                                from its orientation: the angle of the body x axis's line
                                to T, atan((x_b·L)/(x_b·T)) in (−π/2, π/2], rad; + when
                                x_b points left of T; NaN without orientations
``velocity_angle_rad``          angle of the velocity to T in the track plane (the drift
                                angle), atan2(t·L, t·T), rad; + when the velocity points
                                left of T
``yaw_relative_rad``            (with orientations) body x axis to T in the track plane,
                                atan2(x_b·L, x_b·T) in (−π, π], rad; + left
``track_centrifugal_force_N``   m V² κ_t, N (signed like κ_t; magnitude m V²/R_t)
``track_gravity_N``             m g sin φ_t, N (signed like φ_t)
``track_balance_speed_mps``     √(g R_t tan φ_t), m/s, where R_t tan φ_t > 0, else NaN
``cant_deficiency_rad``         sign(κ_t) (atan(V² κ_t / g) − φ_t), rad: zero at the balance
                                speed, ≈ Boocock's V²/(gR) − θ_0; positive above the balance
                                speed (deficiency) and negative below (excess) on either hand
``unbalanced_lateral_accel_mps2``  V² κ_t cos φ_t − g sin φ_t, m/s², along L
==============================  ==========================================================

The angle of attack is the wheelset's yaw against the track tangent, as railway practice
uses it (Nadal's limit with angle of attack, wear indices, EN 14363): in steady curving a
wheelset's centre follows the track (its velocity angle is ≈ 0) while the wheelset itself
stays yawed. Seed eq. 6.10 writes it as the angle of the wheel velocity to the rail, which
is the velocity angle here; the two differ by the drift of the centre. The centreline
tangent at the foot point stands for the rail tangents (parallel to it there). The angle
of attack folds the yaw into (−π/2, π/2]: an axle has no front, so a body running
backwards has the same angle of attack as one running forwards. Force columns are NaN
without a mass; with a NaN chainage (beyond the ends) every column is NaN.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
from numpy.typing import ArrayLike, NDArray

from frenet.errors import DataError
from frenet.forces import STANDARD_GRAVITY_MPS2
from frenet.geometry import DEFAULT_STATIONARY_SPEED_MPS, rowdot
from frenet.track.base import FloatArray, TrackModel, chunked
from frenet.track.projection import DEFAULT_MAX_OFFSET_M, project

__all__ = ["TRACK_FORCE_COLUMNS", "TRACK_RELATIVE_COLUMNS", "track_forces", "track_relative"]

#: Columns of :func:`track_relative`, in order (``yaw_relative_rad`` only with orientations).
TRACK_RELATIVE_COLUMNS = (
    "s_track_m",
    "lateral_offset_m",
    "vertical_offset_m",
    "section",
    "track_curvature_1pm",
    "track_bank_rad",
    "superelevation_m",
    "r_s1",
    "forward_speed_mps",
    "angle_of_attack_rad",
    "velocity_angle_rad",
    "yaw_relative_rad",
)
#: Columns of :func:`track_forces`, in order.
TRACK_FORCE_COLUMNS = (
    "track_centrifugal_force_N",
    "track_gravity_N",
    "track_balance_speed_mps",
    "cant_deficiency_rad",
    "unbalanced_lateral_accel_mps2",
)


def _rows(name: str, value: ArrayLike, count: int | None, width: int) -> FloatArray:
    array = np.asarray(value, dtype=np.float64)
    if array.ndim != 2 or array.shape[1] != width or (count is not None and len(array) != count):
        rows = "N" if count is None else str(count)
        raise DataError(f"{name} must have shape ({rows}, {width}), got {array.shape}")
    return array


def _body_x_axis(quaternion: FloatArray) -> FloatArray:
    """World direction of the body x axis for scalar-last unit quaternions (N, 4) -> (N, 3)."""
    x, y, z, w = (quaternion[:, i] for i in range(4))
    norm_sq = x * x + y * y + z * z + w * w
    axis = np.empty((len(quaternion), 3))
    axis[:, 0] = 1.0 - 2.0 * (y * y + z * z) / norm_sq
    axis[:, 1] = 2.0 * (x * y + w * z) / norm_sq
    axis[:, 2] = 2.0 * (x * z - w * y) / norm_sq
    return axis


def track_relative(
    track: TrackModel,
    position: ArrayLike,
    velocity: ArrayLike,
    *,
    tangent: ArrayLike | None = None,
    orientation: ArrayLike | None = None,
    max_offset_m: float = DEFAULT_MAX_OFFSET_M,
) -> dict[str, NDArray[np.generic]]:
    """Return the track-relative columns of one body (table in the module docstring).

    Args:
        track: The track the body runs on.
        position: Positions in m, (N, 3).
        velocity: Velocities in m/s, (N, 3).
        tangent: Unit trajectory tangent t, (N, 3), NaN where undefined; None to take
            ``velocity/|velocity|`` (NaN below 1e-3 m/s).
        orientation: Body orientations as quaternions (x, y, z, w), (N, 4), or None
            (then ``angle_of_attack_rad`` is NaN and there is no ``yaw_relative_rad``
            column).
        max_offset_m: Largest accepted distance from the centreline in m.

    Raises:
        DataError: If an array has the wrong shape or a position lies farther than
            ``max_offset_m`` from the centreline.

    Warns:
        DataWarning: If some positions lie beyond the track ends.
    """
    points = _rows("position", position, None, 3)
    count = len(points)
    velocities = _rows("velocity", velocity, count, 3)
    speed = np.linalg.norm(velocities, axis=1)
    if tangent is None:
        moving = speed >= DEFAULT_STATIONARY_SPEED_MPS
        unit = np.full((count, 3), np.nan)
        unit[moving] = velocities[moving] / speed[moving, None]
    else:
        unit = _rows("tangent", tangent, count, 3)
    body_x = (
        None if orientation is None else _body_x_axis(_rows("orientation", orientation, count, 4))
    )

    projection = project(track, points, max_offset_m=max_offset_m)
    columns: dict[str, NDArray[np.generic]] = {
        "s_track_m": projection.s_track_m,
        "lateral_offset_m": projection.lateral_offset_m,
        "vertical_offset_m": projection.vertical_offset_m,
    }
    labels = np.asarray(("", *track.section_labels))
    columns["section"] = labels[projection.section + 1]
    names = [
        "track_curvature_1pm",
        "track_bank_rad",
        "superelevation_m",
        "r_s1",
        "angle_of_attack_rad",
        "velocity_angle_rad",
    ]
    if body_x is not None:
        names.append("yaw_relative_rad")
    values = {name: np.full(count, np.nan) for name in names}
    inside = np.flatnonzero(projection.inside)
    for block in chunked(len(inside)):
        rows = inside[block]
        state = track.evaluate(projection.s_track_m[rows])
        values["track_curvature_1pm"][rows] = state.curvature_1pm
        values["track_bank_rad"][rows] = state.bank_rad
        values["superelevation_m"][rows] = state.superelevation_m
        along = rowdot(unit[rows], state.tangent)
        values["r_s1"][rows] = along
        values["velocity_angle_rad"][rows] = np.arctan2(rowdot(unit[rows], state.lateral), along)
        if body_x is not None:
            x_lateral = rowdot(body_x[rows], state.lateral)
            x_along = rowdot(body_x[rows], state.tangent)
            values["yaw_relative_rad"][rows] = np.arctan2(x_lateral, x_along)
            # The line of x_b against T: fold the yaw into (−π/2, π/2].
            backwards = np.where(x_along < 0.0, -1.0, 1.0)
            values["angle_of_attack_rad"][rows] = np.arctan2(
                backwards * x_lateral, backwards * x_along
            )
    columns.update(values)
    columns["forward_speed_mps"] = speed * values["r_s1"]
    return {name: columns[name] for name in TRACK_RELATIVE_COLUMNS if name in columns}


def track_forces(
    track_columns: Mapping[str, ArrayLike],
    mass_kg: float | None,
    *,
    gravity_mps2: float = STANDARD_GRAVITY_MPS2,
) -> dict[str, FloatArray]:
    """Return the track-plane force balance columns (table in the module docstring).

    Args:
        track_columns: Output of :func:`track_relative` (``forward_speed_mps``,
            ``track_curvature_1pm`` and ``track_bank_rad`` are used).
        mass_kg: Body mass in kg, or None (force columns are then NaN).
        gravity_mps2: Magnitude of gravity in m/s².

    Raises:
        DataError: If a needed column is missing or the mass is not positive.
    """
    try:
        speed, curvature, bank = (
            np.asarray(track_columns[name], dtype=np.float64)
            for name in ("forward_speed_mps", "track_curvature_1pm", "track_bank_rad")
        )
    except KeyError as error:
        raise DataError(
            f"track columns lack {error.args[0]!r}; pass the output of track_relative"
        ) from None
    if mass_kg is not None and not (np.isfinite(mass_kg) and mass_kg > 0):
        raise DataError(f"mass must be a positive number of kg, got {mass_kg!r}")
    mass = np.nan if mass_kg is None else float(mass_kg)
    centripetal = speed * speed * curvature
    tan_bank = np.tan(bank)
    balanced = curvature * tan_bank > 0  # False where NaN: no warning
    balance_speed = np.full(len(speed), np.nan)
    balance_speed[balanced] = np.sqrt(gravity_mps2 * tan_bank[balanced] / curvature[balanced])
    return {
        "track_centrifugal_force_N": mass * centripetal,
        "track_gravity_N": mass * gravity_mps2 * np.sin(bank),
        "track_balance_speed_mps": balance_speed,
        "cant_deficiency_rad": np.sign(curvature) * (np.arctan(centripetal / gravity_mps2) - bank),
        "unbalanced_lateral_accel_mps2": centripetal * np.cos(bank) - gravity_mps2 * np.sin(bank),
    }
