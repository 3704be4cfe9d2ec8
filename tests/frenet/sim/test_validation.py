"""Validation of the simulator against the references of issue 5 (tests 1–5).

1. Klingel (seed 000; seed 003 eq. 7.1): kinematic wavelength 2π√(r0 e/γ).
2. Boocock 1969 (seed 001) eq. 3: a free wheelset curves on the pure rolling line.
3. Balance speed (seed 003 eq. 6.2; Boocock eqs. 4 and 23).
4. The seed's concept demonstration (seed 003 ch. 7) analysed with frenet.analyze.
5. Convergence of the integration.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.optimize import brentq

import frenet
from frenet.sim import simulate
from frenet.sim.contact import ContactTables, cone_tables
from frenet.sim.frame import frame_samples
from frenet.track import Section, Track
from frenet.trajectory import Recording

GRAVITY = 9.80665
#: Cant reference of the default track: the rail-head centres, 1.500 m for 1.435 m gauge.
CANT_REFERENCE = 1.5


def _wavelength(recording: Recording) -> tuple[float, float]:
    """Return the mean distance between upward zero crossings of y, and max |y| (m)."""
    channels = recording["wheelset"].metadata["channels"]
    y, s = channels["lateral_offset_m"], channels["s_m"]
    i = np.nonzero((y[:-1] < 0) & (y[1:] >= 0))[0]
    crossings = s[i] + (s[i + 1] - s[i]) * (-y[i]) / (y[i + 1] - y[i])
    assert len(crossings) >= 4
    return float(np.mean(np.diff(crossings))), float(np.abs(y).max())


def test_klingel_wavelength_of_a_pure_cone(straight_track: Track) -> None:
    """Pure cone γ = 0.05, knife-edge rails (no flange), 3 m/s, 0.1 mm initial offset."""
    tables = cone_tables(0.05)
    recording = simulate("cone", track=straight_track, speed=3.0, tables=tables,
                         lateral_offset_m=1e-4, duration_s=100.0 / 3.0)  # fmt: skip
    wavelength, amplitude = _wavelength(recording)
    # A second method for the conicity: EN 15302's, integrated from the tables' rolling
    # radii at the run's amplitude, is the cone's slope.
    assert tables.equivalent_conicity(amplitude) == pytest.approx(0.05, rel=1e-3)
    r0, e0 = tables.nominal_radius_m, tables.semi_spacing_m
    klingel = 2 * math.pi * math.sqrt(r0 * e0 / 0.05)
    # Measured 16.72 m against 16.45 m (+1.6 %): the model also lets the contact point
    # move with the roll, ẏ(1 + r0 γ/e), which Klingel's kinematics leave out.
    assert wavelength == pytest.approx(klingel, rel=0.03)
    assert amplitude < 2e-4


def test_klingel_wavelength_with_profile_tables(
    straight_track: Track, apta_tables: ContactTables
) -> None:
    """APTA 120-like on AREMA 140 lb-like, against the tables' own EN 15302 conicity."""
    recording = simulate("wheelset", track=straight_track, speed=3.0, lateral_offset_m=1e-3,
                         lateral_velocity_mps=0.0, duration_s=100.0 / 3.0)  # fmt: skip
    wavelength, amplitude = _wavelength(recording)
    gamma = apta_tables.equivalent_conicity(amplitude)
    r0, e0 = apta_tables.nominal_radius_m, apta_tables.semi_spacing_m
    klingel = 2 * math.pi * math.sqrt(r0 * e0 / gamma)
    assert wavelength == pytest.approx(klingel, rel=0.03)


def _curve(radius: float, cant: float, *, lead_in: bool) -> Track:
    curve = Section("curve", 200.0, "left", radius_m=radius, superelevation_m=cant)
    if not lead_in:
        return Track([curve], name="curve")
    spiral = Section("spiral", 40.0, "left", radius_m=radius, superelevation_m=cant)
    return Track([Section("tangent", 10.0), spiral, curve], name="curve-with-spiral")


RADIUS = 1000.0
BALANCE_SPEED = 5.0
# Zero cant deficiency at 5 m/s: tan φ_t = V²/(g R), with sin φ_t = h/b (the default rule).
CANT = CANT_REFERENCE * math.sin(math.atan(BALANCE_SPEED**2 / (GRAVITY * RADIUS)))


def test_boocock_pure_rolling_line() -> None:
    """Cone γ = 0.2, R = 1000 m at zero cant deficiency: y0 = r0 l0/(γR) towards the outer
    rail, and the same from the tables' geometry: the shift at which the rolling radii are
    in the ratio of the contact points' path radii."""
    track = _curve(RADIUS, CANT, lead_in=True)
    tables = cone_tables(0.2)
    recording = simulate(
        "cone", track=track, speed=BALANCE_SPEED, tables=tables, lateral_offset_m=0.0
    )
    channels = recording["wheelset"].metadata["channels"]
    in_curve = channels["s_m"] > 100.0
    steady = channels["lateral_offset_m"][in_curve].mean()
    r0, e0 = tables.nominal_radius_m, tables.semi_spacing_m
    boocock = -r0 * e0 / (0.2 * RADIUS)  # negative: to the right, the outer rail

    def rolling_mismatch(y: float) -> float:
        # Left curve: a contact point at d to the left of the centreline runs on R − d.
        row = tables.at(y)
        inner, outer = RADIUS - (y + row["rho_l_left"]), RADIUS - (y + row["rho_l_right"])
        return float(row["r_left"] / inner - row["r_right"] / outer)

    pure_rolling = brentq(rolling_mismatch, -0.01, 0.01, xtol=1e-12)
    assert pure_rolling == pytest.approx(boocock, rel=1e-6)
    assert steady == pytest.approx(boocock, rel=0.05)


def _constant_curve_run(speed: float) -> dict[str, float]:
    y0 = -0.457 * 0.75 / (0.2 * RADIUS)
    track = _curve(RADIUS, CANT, lead_in=False)
    recording = simulate("cone", track=track, speed=speed, tables=cone_tables(0.2),
                         lateral_offset_m=y0, duration_s=150.0 / speed)  # fmt: skip
    channels = recording["wheelset"].metadata["channels"]
    keep = channels["s_m"] > 20.0
    creep = sum(
        channels[f"creep_force_lateral_{side}_N"] * np.cos(channels[f"contact_angle_{side}_rad"])
        for side in ("left", "right")
    )
    # Unbalanced force along the track's own lateral axis L: m (a − g)·L with the
    # centreline's acceleration V² c'' and gravity −g ẑ (positive: outward force needed).
    frame = frame_samples(track, channels["s_m"][keep])
    needed = (
        speed**2 * np.einsum("ij,ij->i", frame.c2, frame.lateral) + GRAVITY * frame.lateral[:, 2]
    )
    return {
        "y": float(channels["lateral_offset_m"][keep].mean()),
        "yaw": float(channels["yaw_rad"][keep].mean()),
        "creep": float(np.mean(creep[keep])),
        "unbalanced": 1568.0 * float(np.mean(needed)),
    }


def test_balance_speed() -> None:
    """At the balance speed the mean lateral creep force is ≈ 0 (bound: 0.1 % of the axle
    load). Off balance the free wheelset answers with yaw, not with lateral displacement
    (Boocock eq. 23): above balance it yaws inward so that the creep force pulls it inward
    against the outward unbalanced force, below balance the reverse; its lateral offset
    stays on the pure rolling line to within 1 µm."""
    slow, balanced, fast = (_constant_curve_run(f * BALANCE_SPEED) for f in (0.8, 1.0, 1.2))
    weight = 1568.0 * GRAVITY
    # The cant b sin(atan(V²/(g R))) balances 5 m/s in the track model's geometry
    # (bank asin(h/b), b the rail-head centre distance).
    assert abs(balanced["unbalanced"]) < 1e-9 * weight
    # Off balance: the closed form m (V² cos φ/R − g sin φ), φ the bank.
    bank = math.asin(CANT / CANT_REFERENCE)
    for run, factor in ((slow, 0.8), (fast, 1.2)):
        closed = 1568.0 * ((factor * BALANCE_SPEED) ** 2 * math.cos(bank) / RADIUS
                           - GRAVITY * math.sin(bank))  # fmt: skip
        assert run["unbalanced"] == pytest.approx(closed, rel=1e-6)
    # Measured −9.2 N: the gyroscopic roll moment and the spin-creep forces shift ≈ 47 N of
    # load to the outer wheel, whose normal force leans 0.2 rad inward; the creep force
    # balances that lateral part.
    assert abs(balanced["creep"]) < 1e-3 * weight
    assert abs(balanced["yaw"]) < 1e-6
    # Off balance the creep force takes most of the unbalanced force (the rest is carried
    # by the inclined normal forces): outward unbalance above, inward creep force.
    for run in (slow, fast):
        share = (run["creep"] - balanced["creep"]) / run["unbalanced"]
        assert 0.5 < share < 1.0
    assert fast["unbalanced"] > 0
    assert fast["creep"] > balanced["creep"]
    assert slow["unbalanced"] < 0
    assert slow["creep"] < balanced["creep"]
    # The yaw that makes this creep force: inward (left, ψ > 0) above balance.
    assert slow["yaw"] < -1e-6 < 1e-6 < fast["yaw"]
    for run in (slow, fast):
        assert run["y"] == pytest.approx(balanced["y"], abs=1e-6)


def test_concept_demonstration(concept_recording: Recording) -> None:
    """Seed ch. 7: m = 1568 kg, APTA 120 wheels, 15 m/s on seed-300m, 0.3 m/s kick.

    Seed account (PHYSICS.md): hunting on the tangents, Frenet φ within about ±1° on
    tangent track, centrifugal force oscillating about the track-based m V²/R_t = 606 N
    in the curve; the bogies of ch. 9 were in flange contact in the curve.
    (``python benchmarks/sim_validation.py`` prints the numbers section by section.)
    """
    results = frenet.analyze(concept_recording)
    frame = results.frames["wheelset"]
    channels = concept_recording["wheelset"].metadata["channels"]
    sections = frame["section"].to_numpy()

    def part(label: str, name: str) -> np.ndarray:
        return np.asarray(frame[name].to_numpy()[sections == label], dtype=np.float64)

    y = channels["lateral_offset_m"]
    for label in ("0:tangent", "4:tangent"):
        lateral = y[sections == label]
        assert np.count_nonzero(np.diff(np.sign(lateral - lateral.mean())) != 0) >= 4  # hunting
    assert np.ptp(y[sections == "0:tangent"]) > 0.01
    # φ on the first tangent within a few degrees (95 % of samples; the rest are the
    # inflections of the hunting path, where the horizontal curvature passes through 0).
    phi = np.degrees(np.abs(part("0:tangent", "phi_rad")))
    assert np.median(phi) < 1.0
    assert np.percentile(phi, 95) < 3.0
    # Curve: Frenet centrifugal force oscillates about the track-based 606 N.
    track_force = part("2:curve", "track_centrifugal_force_N")
    assert track_force == pytest.approx(1568.0 * 15.0**2 / 582.0, rel=1e-3)
    force = part("2:curve", "centrifugal_force_N")
    assert force.mean() == pytest.approx(606.2, rel=0.02)
    assert force.min() < 606.2 < force.max()
    assert force.std() > 10.0
    # The curve is negotiated with intermittent flange contact on the outer (right) rail.
    in_curve = sections == "2:curve"
    assert channels["flange_contact_right"][in_curve].any()
    assert not channels["flange_contact_left"][in_curve].any()
    assert y[in_curve].mean() < -0.01


def test_convergence(concept_recording: Recording) -> None:
    """Halving the tolerance, or another stiff method, moves the peak offset by < 1 %."""
    reference = np.abs(concept_recording["wheelset"].metadata["channels"]["lateral_offset_m"]).max()
    for options in ({"rtol": 5e-7}, {"method": "BDF"}):
        peak = np.abs(
            simulate(**options)["wheelset"].metadata["channels"]["lateral_offset_m"]
        ).max()
        assert peak == pytest.approx(reference, rel=0.01)
