"""Forces and the Frenet balance against closed forms (exact derivatives)."""

from __future__ import annotations

import numpy as np
import pytest
from analytic_curves import circle, helix, hunting, straight_line, tilted_circle

from frenet.forces import STANDARD_GRAVITY_MPS2 as G
from frenet.forces import frenet_forces
from frenet.geometry import frenet_frame

MASS = 1568.0


def forces_of(curve, mass=MASS):  # type: ignore[no-untyped-def]
    geo = frenet_frame(curve.velocity, curve.acceleration, curve.jerk)
    return geo, frenet_forces(geo, mass)


def test_hunting_centrifugal_force_matches_klingel_within_1_percent() -> None:
    speed, amplitude, wavelength = 15.0, 0.005, 16.45
    curve = hunting(speed=speed, amplitude=amplitude, wavelength=wavelength, duration=3.0)
    _, frc = forces_of(curve)
    omega = 2 * np.pi * speed / wavelength
    klingel = MASS * omega**2 * amplitude * np.abs(np.sin(omega * curve.t))
    peak = MASS * omega**2 * amplitude
    # Seed eq. 7.1: |F| = m ω² Y |sin(ωt + β)|, within 1 % of the peak everywhere.
    assert np.max(np.abs(frc.centrifugal_magnitude - klingel)) < 0.01 * peak
    assert frc.centrifugal_magnitude.max() == pytest.approx(peak, rel=0.01)


def test_centrifugal_vector_is_minus_mass_times_normal_acceleration() -> None:
    curve = tilted_circle(radius=80.0, beta=0.2, speed=12.0)
    geo, frc = forces_of(curve)
    a = curve.acceleration
    s_dd = np.einsum("ij,ij->i", geo.tangent, a)
    # Outward: the reverse of the seed's eq. 2.20 vector m (r̈ − s̈ t), same magnitude.
    np.testing.assert_allclose(
        frc.centrifugal, -MASS * (a - s_dd[:, None] * geo.tangent), atol=1e-8
    )
    np.testing.assert_allclose(frc.centrifugal_magnitude, MASS * 12.0**2 / 80.0, rtol=1e-9)


@pytest.mark.parametrize("turn", ["left", "right"])
def test_centrifugal_vector_points_away_from_the_centre(turn: str) -> None:
    radius = 100.0
    curve = circle(radius=radius, speed=10.0, turn=turn)
    _, frc = forces_of(curve)
    centre = np.array([0.0, radius if turn == "left" else -radius, 0.0])
    outward = (curve.position - centre) / radius
    np.testing.assert_allclose(frc.centrifugal, MASS * 1.0 * outward, atol=1e-8)


def test_gravity_in_motion_plane_is_m_g_cos_theta_sin_phi() -> None:
    curve = tilted_circle(radius=80.0, beta=0.3, speed=12.0)
    geo, frc = forces_of(curve)
    expected = MASS * G * np.cos(geo.theta) * np.sin(geo.phi)
    np.testing.assert_allclose(frc.gravity_motion_plane, expected, rtol=1e-9, atol=1e-9)
    level = np.argmin(np.abs(curve.u))
    assert frc.gravity_motion_plane[level] == pytest.approx(MASS * G * np.sin(0.3), rel=1e-9)


def test_helix_has_no_gravity_component_in_motion_plane() -> None:
    _, frc = forces_of(helix(a=5.0, c=1.0, rate=1.5))
    np.testing.assert_allclose(frc.gravity_motion_plane, 0.0, atol=1e-9)
    # sinφ = 0: NaN where exactly zero, else the limit √(R g sinφ) → 0 from round-off.
    assert (np.nan_to_num(frc.balance_speed_path) < 1e-6).all()


def test_balance_speed_on_a_tilted_circle() -> None:
    radius, beta, speed = 60.0, 0.25, 10.0
    curve = tilted_circle(radius=radius, beta=beta, speed=speed)
    geo, frc = forces_of(curve)
    level = np.argmin(np.abs(curve.u))
    expected = np.sqrt(radius * G * np.sin(beta))
    assert frc.balance_speed_path[level] == pytest.approx(expected, rel=1e-9)
    # a_u = ṡ²κ_s − g cosθ sinφ
    unbalanced = speed**2 / radius - G * np.cos(geo.theta) * np.sin(geo.phi)
    np.testing.assert_allclose(frc.unbalanced_accel, unbalanced, rtol=1e-9, atol=1e-12)


def test_right_turn_banked_correctly_balances_with_signed_quantities() -> None:
    # Mirror the tilted circle in y: a right turn, centre on the right and below.
    curve = tilted_circle(radius=60.0, beta=0.25, speed=10.0)
    mirror = np.diag([1.0, -1.0, 1.0])
    geo = frenet_frame(curve.velocity @ mirror, curve.acceleration @ mirror, curve.jerk @ mirror)
    frc = frenet_forces(geo, MASS)
    level = np.argmin(np.abs(curve.u))
    assert geo.curvature_signed[level] < 0
    assert geo.phi[level] == pytest.approx(-0.25, abs=1e-12)
    assert frc.balance_speed_path[level] == pytest.approx(np.sqrt(60.0 * G * np.sin(0.25)))


def test_forces_are_nan_without_mass_but_accelerations_are_not() -> None:
    _, frc = forces_of(circle(radius=100.0, speed=10.0), mass=None)
    assert np.isnan(frc.centrifugal_magnitude).all()
    assert np.isnan(frc.gravity_motion_plane).all()
    np.testing.assert_allclose(frc.unbalanced_accel, 1.0, rtol=1e-9)


def test_straight_line_has_zero_centrifugal_force() -> None:
    _, frc = forces_of(straight_line(direction=(1.0, 0.0, 0.0), speed=15.0))
    np.testing.assert_array_equal(frc.centrifugal_magnitude, 0.0)
    np.testing.assert_array_equal(frc.centrifugal, 0.0)
    assert np.isnan(frc.gravity_motion_plane).all()
