"""Analytic test trajectories with exact time derivatives (shared by the tests)."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray
from scipy.special import fresnel

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class Curve:
    """Samples of r(t) and its exact derivatives; ``u`` and ``s`` are curve parameters."""

    t: FloatArray
    position: FloatArray
    velocity: FloatArray
    acceleration: FloatArray
    jerk: FloatArray
    u: FloatArray = field(default_factory=lambda: np.zeros(0))
    s: FloatArray = field(default_factory=lambda: np.zeros(0))

    def rotated_about_z(self, angle: float) -> Curve:
        c, s = np.cos(angle), np.sin(angle)
        rot = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
        return Curve(
            self.t,
            self.position @ rot.T,
            self.velocity @ rot.T,
            self.acceleration @ rot.T,
            self.jerk @ rot.T,
            self.u,
            self.s,
        )

    def translated(self, offset: tuple[float, float, float]) -> Curve:
        return Curve(
            self.t,
            self.position + np.asarray(offset),
            self.velocity,
            self.acceleration,
            self.jerk,
            self.u,
            self.s,
        )


def _stack(*columns: FloatArray | float, n: int) -> FloatArray:
    return np.column_stack([np.broadcast_to(c, (n,)) for c in columns]).astype(np.float64)


def straight_line(
    direction: tuple[float, float, float],
    speed: float,
    duration: float = 2.0,
    rate_hz: float = 100.0,
) -> Curve:
    t = np.arange(0.0, duration, 1.0 / rate_hz)
    unit = np.asarray(direction, dtype=np.float64) / np.linalg.norm(direction)
    zeros = np.zeros((t.size, 3))
    return Curve(t, np.outer(t, unit * speed), np.tile(unit * speed, (t.size, 1)), zeros, zeros)


def circle(
    radius: float, speed: float, turn: str = "left", duration: float = 10.0, rate_hz: float = 100.0
) -> Curve:
    t = np.arange(0.0, duration, 1.0 / rate_hz)
    w = speed / radius
    side = 1.0 if turn == "left" else -1.0
    n = t.size
    c, s = np.cos(w * t), np.sin(w * t)
    return Curve(
        t,
        _stack(radius * s, side * radius * (1 - c), 0.0, n=n),
        _stack(radius * w * c, side * radius * w * s, 0.0, n=n),
        _stack(-radius * w**2 * s, side * radius * w**2 * c, 0.0, n=n),
        _stack(-radius * w**3 * c, -side * radius * w**3 * s, 0.0, n=n),
    )


def helix(a: float, c: float, rate: float, duration: float = 5.0, rate_hz: float = 200.0) -> Curve:
    """r = (a cos ωt, a sin ωt, c ωt)."""
    t = np.arange(0.0, duration, 1.0 / rate_hz)
    w = rate
    n = t.size
    co, si = np.cos(w * t), np.sin(w * t)
    return Curve(
        t,
        _stack(a * co, a * si, c * w * t, n=n),
        _stack(-a * w * si, a * w * co, c * w, n=n),
        _stack(-a * w**2 * co, -a * w**2 * si, 0.0, n=n),
        _stack(a * w**3 * si, -a * w**3 * co, 0.0, n=n),
    )


def tilted_circle(
    radius: float, beta: float, speed: float, duration: float = 20.0, rate_hz: float = 100.0
) -> Curve:
    """A circle in a plane tilted by β, centre below the vehicle where the velocity is level.

    r(u) = R (sin u e1 − cos u e2) with e1 = x and e2 = (0, cos β, −sin β); u = ω t and u = 0
    is the sample with horizontal velocity.
    """
    t = np.arange(-duration / 2, duration / 2, 1.0 / rate_hz)
    t = t - t[np.argmin(np.abs(t))]
    w = speed / radius
    u = w * t
    e1 = np.array([1.0, 0.0, 0.0])
    e2 = np.array([0.0, np.cos(beta), -np.sin(beta)])
    s, c = np.sin(u)[:, None], np.cos(u)[:, None]
    return Curve(
        t,
        radius * (s * e1 - c * e2),
        radius * w * (c * e1 + s * e2),
        radius * w**2 * (-s * e1 + c * e2),
        radius * w**3 * (-c * e1 - s * e2),
        u=u,
    )


def clothoid(rate: float, speed: float, length: float, rate_hz: float = 100.0) -> Curve:
    """Horizontal clothoid from s = 0 with curvature κ = rate·s, run at constant speed."""
    t = np.arange(0.0, length / speed, 1.0 / rate_hz)
    s = speed * t
    scale = np.sqrt(np.pi / rate)
    fs, fc = fresnel(s / scale)
    psi = 0.5 * rate * s**2
    kappa = rate * s
    n = t.size
    cp, sp = np.cos(psi), np.sin(psi)
    return Curve(
        t,
        _stack(scale * fc, scale * fs, 0.0, n=n),
        _stack(speed * cp, speed * sp, 0.0, n=n),
        _stack(-(speed**2) * kappa * sp, speed**2 * kappa * cp, 0.0, n=n),
        _stack(
            speed**3 * (-rate * sp - kappa**2 * cp),
            speed**3 * (rate * cp - kappa**2 * sp),
            0.0,
            n=n,
        ),
        s=s,
    )


def hunting(
    speed: float, amplitude: float, wavelength: float, duration: float, rate_hz: float = 1000.0
) -> Curve:
    """r = (V t, Y sin ωt, 0) with ω = 2πV/L: a hunting wheelset on straight track."""
    t = np.arange(0.0, duration, 1.0 / rate_hz)
    w = 2 * np.pi * speed / wavelength
    n = t.size
    s, c = np.sin(w * t), np.cos(w * t)
    y = amplitude
    return Curve(
        t,
        _stack(speed * t, y * s, 0.0, n=n),
        _stack(speed, y * w * c, 0.0, n=n),
        _stack(0.0, -y * w**2 * s, 0.0, n=n),
        _stack(0.0, -y * w**3 * c, 0.0, n=n),
    )


def wavy_curve(
    speed: float,
    lateral: float,
    vertical: float,
    wavelength: float,
    phase: float,
    duration: float = 4.0,
    rate_hz: float = 100.0,
) -> Curve:
    """A generic smooth 3D curve: forward motion with lateral and vertical waves."""
    t = np.arange(0.0, duration, 1.0 / rate_hz)
    w = 2 * np.pi * speed / wavelength
    n = t.size
    s1, c1 = np.sin(w * t + phase), np.cos(w * t + phase)
    s2, c2 = np.sin(0.7 * w * t), np.cos(0.7 * w * t)
    k = 0.7 * w
    return Curve(
        t,
        _stack(speed * t, lateral * s1, vertical * c2, n=n),
        _stack(speed, lateral * w * c1, -vertical * k * s2, n=n),
        _stack(0.0, -lateral * w**2 * s1, -vertical * k**2 * c2, n=n),
        _stack(0.0, -lateral * w**3 * c1, vertical * k**3 * s2, n=n),
    )


def vertical_curve(
    radius: float,
    speed: float,
    heading: float,
    sag: bool = True,
    duration: float = 10.0,
    rate_hz: float = 100.0,
) -> Curve:
    """A vertical curve in the vertical plane of compass heading ``heading`` (rad).

    r(u) = R sin u e_h ± R (1 − cos u) z with e_h = (cos h, sin h, 0) and u = ω t centred
    on t = 0, the lowest (sag, +) or highest (crest, −) point; its normal is vertical.
    """
    t = np.arange(-duration / 2, duration / 2, 1.0 / rate_hz)
    t = t - t[np.argmin(np.abs(t))]
    w = speed / radius
    u = w * t
    e_h = np.array([np.cos(heading), np.sin(heading), 0.0])
    e_z = np.array([0.0, 0.0, 1.0 if sag else -1.0])
    s, c = np.sin(u)[:, None], np.cos(u)[:, None]
    return Curve(
        t,
        radius * (s * e_h + (1 - c) * e_z),
        radius * w * (c * e_h + s * e_z),
        radius * w**2 * (-s * e_h + c * e_z),
        radius * w**3 * (-c * e_h - s * e_z),
        u=u,
    )
