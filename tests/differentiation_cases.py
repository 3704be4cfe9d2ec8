"""Analytic trajectories with exact derivatives, sample times and curvature.

Shared by the tests of frenet.differentiate (tests/frenet/differentiate/). Each
trajectory returns ``[r, ṙ, r̈, r⃛]`` at t, each (N, 3).
"""

from __future__ import annotations

import math

import numpy as np

FloatArray = np.ndarray
Truth = list[FloatArray]  # position, velocity, acceleration, jerk, each (N, 3)

SPEED = 15.0  # m/s, wheelset
HUNTING_AMPLITUDE = 5e-3  # m
HUNTING_WAVELENGTH = 16.45  # m
CURVE_RADIUS = 582.0  # m


def polynomial(t: FloatArray) -> Truth:
    coefficients = np.array(
        [
            [1.0, -2.0, 0.5],
            [3.0, 1.0, -1.0],
            [0.5, -0.25, 0.3],
            [-0.2, 0.1, 0.05],
            [0.02, -0.03, 0.01],
        ]
    )
    polys = [np.polynomial.Polynomial(coefficients[:, axis]) for axis in range(3)]
    return [np.stack([p.deriv(d)(t) for p in polys], axis=1) for d in range(4)]


def sinusoid(t: FloatArray) -> Truth:
    omega = 2 * np.pi * 0.8 * np.array([1.0, 1.0, 2.0])
    amplitude = np.array([0.3, 0.2, 0.1])
    phase = np.array([0.0, 1.0, 2.0])
    return [
        amplitude * omega**d * np.sin(omega * t[:, None] + phase + d * np.pi / 2) for d in range(4)
    ]


def helix(t: FloatArray) -> Truth:
    radius, rate, climb = 100.0, 0.15, 0.5
    angle = rate * t
    zero = np.zeros_like(t)
    return [
        np.c_[radius * np.cos(angle), radius * np.sin(angle), climb * t],
        np.c_[-radius * rate * np.sin(angle), radius * rate * np.cos(angle), zero + climb],
        np.c_[-radius * rate**2 * np.cos(angle), -radius * rate**2 * np.sin(angle), zero],
        np.c_[radius * rate**3 * np.sin(angle), -radius * rate**3 * np.cos(angle), zero],
    ]


def hunting(t: FloatArray) -> Truth:
    """Wheelset at 15 m/s on tangent track: y = Y sin(2π x / L)."""
    omega = 2 * np.pi * SPEED / HUNTING_WAVELENGTH
    zero = np.zeros_like(t)
    y = [HUNTING_AMPLITUDE * omega**d * np.sin(omega * t + d * np.pi / 2) for d in range(4)]
    return [
        np.c_[SPEED * t, y[0], zero],
        np.c_[zero + SPEED, y[1], zero],
        np.c_[zero, y[2], zero],
        np.c_[zero, y[3], zero],
    ]


def curve_hunting(t: FloatArray) -> Truth:
    """Hunting superposed on a left curve of radius 582 m, at 15 m/s."""
    turn = SPEED / CURVE_RADIUS
    omega = 2 * np.pi * SPEED / HUNTING_WAVELENGTH
    lateral = [HUNTING_AMPLITUDE * omega**d * np.sin(omega * t + d * np.pi / 2) for d in range(4)]
    distance = [CURVE_RADIUS - lateral[0]] + [-lateral[d] for d in range(1, 4)]
    rotation = np.exp(1j * turn * t)
    out = []
    for n in range(4):  # plane position w = -i (R - y) e^{iθ} + iR, by Leibniz
        w = (
            -1j
            * rotation
            * sum(math.comb(n, k) * distance[k] * (1j * turn) ** (n - k) for k in range(n + 1))
        )
        if n == 0:
            w = w + 1j * CURVE_RADIUS
        out.append(np.c_[w.real, w.imag, np.zeros_like(t)])
    return out


def curvature(velocity: FloatArray, acceleration: FloatArray) -> FloatArray:
    cross = np.linalg.norm(np.cross(velocity, acceleration), axis=1)
    return cross / np.linalg.norm(velocity, axis=1) ** 3


def sample_times(rate_hz: float, duration_s: float, jitter: bool, seed: int = 0) -> FloatArray:
    t = np.arange(round(rate_hz * duration_s) + 1) / rate_hz
    if jitter:  # ±20 % of a step, uniformly: still strictly increasing
        t = t + np.random.default_rng(seed).uniform(-0.2, 0.2, t.shape[0]) / rate_hz
    return t
