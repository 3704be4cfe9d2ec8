r"""The European Y25 freight bogie (seed ch. 5.2, 8.2): model and parameters.

Bodies (see :mod:`frenet.sim.bogie` for the frame, the kinematics and Dahl's friction law):

* ``wheelset_front`` (d = +a) and ``wheelset_rear`` (d = −a), each with part 1's contact
  and creep model and P1-like wheels on UIC54-like rails. The four axle boxes (50 kg)
  sit on the axles through bearings of 1.75e7 N/m, an order of magnitude stiffer than the
  primary springs in series with them: the model lets the axle boxes move with their
  wheelset (their mass adds to its lateral and yaw inertia; the recorded wheelset mass
  is the seed's 1225 kg) and leaves out the bearings' compliance.
* ``frame``: one rigid frame (seed: "a single rigid structure"), free laterally and in
  yaw, carried along at ṡ = V.

Primary suspension, per axle box at (d, ±b) (seed 8.2): ``springs_per_axle_box`` coil
springs (one under the frame, one under the spring holder), lateral and longitudinal
1e6 N/m each as in the three-piece bogie. The spring holder (5 kg, carried by the frame
in this model) sits on its spring on the inner side of the axle box (towards the bogie
centre, seed 5.2) and hangs from the frame by the Lenoir link, inclined at θ = 60° to the
horizontal (k = 2e7 N/m along it). The holder spring's force F_s pushes the holder up,
so the link carries ``F_s / sin θ``: its vertical part F_s and its horizontal part
``N0 = F_s cot θ``, which presses the holder on the axle box's vertical face. That
contact is compliant along T: the link's horizontal stiffness ``k_link cos² θ`` in series
with the contact stiffness k = 1e6 N/m (seed 8.5) gives
``N = N0 ± (k_n Δx + c Δẋ)``, + for the front axle boxes (whose holders are behind
them), − for the rear ones, Δx the frame's longitudinal displacement relative to the
axle box. Friction μ = 0.5 on the face (seed 8.2, 8.5), Dahl's law with pre-sliding
stiffness k, resists the lateral sliding of the axle box against the holder. The
Lenoir link's main purpose, vertical friction damping, does not act here: vertical
motion is kinematic.

Loads: the frame (with the holders and an optional car body load) rests on the 4 n
primary springs of equal stiffness, each carrying ``F_s = (m_f + 4 m_h + m_car)(−g·U +
V² U·c'')/(4 n)``; each axle box carries a quarter of that load. Without a car body (the
seed's choice, 8.6, and the default) F_s ≈ 3.1 kN and N0 ≈ 1.8 kN. The seed's spring
preload (4e4 N) would carry ≈ 30 t per bogie, a loaded car body that the seed leaves
out: it is not used; ``car_body_mass_kg`` (vertical load on the frame only) gives the
loaded case. The seed also leaves out the axle guards that limit the axle boxes'
longitudinal stroke (8.6), and so does this model.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

from frenet.sim.bogie import BodySpec, Loads, Suspension, View, dahl_rate
from frenet.sim.three_piece import chosen_source, seed_source
from frenet.sim.wheelset import DEFAULT_RAIL_LATERAL_STIFFNESS_NPM, TRACK_TERMS

__all__ = ["Y25Parameters", "Y25Suspension"]

_G_U = TRACK_TERMS.index("g_U")
_U_C2 = TRACK_TERMS.index("U_c2")
_SIDES = (("left", 1.0), ("right", -1.0))
_AXLES = (("front", 1.0), ("rear", -1.0))


@dataclass(frozen=True)
class Y25Parameters:
    """Parameters of the Y25 bogie (SI; the source of each in its field metadata)."""

    wheelbase_m: float = field(default=2.591, metadata=seed_source("8.2"))
    axle_box_spacing_m: float = field(
        default=2.0,
        metadata=chosen_source("axle boxes at the ends of the seed's 2.06 m axle (8.4)"),
    )
    wheelset_mass_kg: float = field(default=1225.0, metadata=seed_source("8.2 table II"))
    wheelset_roll_inertia_kgm2: float = field(default=750.0, metadata=seed_source("8.2 table II"))
    wheelset_spin_inertia_kgm2: float = field(default=140.0, metadata=seed_source("8.2 table II"))
    wheelset_yaw_inertia_kgm2: float = field(default=750.0, metadata=seed_source("8.2 table II"))
    axle_box_mass_kg: float = field(default=50.0, metadata=seed_source("8.2 table II"))
    spring_holder_mass_kg: float = field(default=5.0, metadata=seed_source("8.2 table II"))
    frame_mass_kg: float = field(default=2500.0, metadata=seed_source("8.2 table II"))
    frame_yaw_inertia_kgm2: float = field(default=2500.0, metadata=seed_source("8.2 table II"))
    frame_height_m: float = field(default=0.457, metadata=seed_source("8.2"))
    car_body_mass_kg: float = field(
        default=0.0,
        metadata={"source": "seed 8.6: the car body is left out", "strict": False},
    )
    springs_per_axle_box: int = field(
        default=2,
        metadata=seed_source(
            "8.2: one spring under the frame, one under the spring holder", kind="integer"
        ),
    )
    spring_lateral_stiffness_n_per_m: float = field(
        default=1e6, metadata=seed_source("8.2: as the three-piece bogie's (8.1)", strict=False)
    )
    spring_longitudinal_stiffness_n_per_m: float = field(
        default=1e6, metadata=seed_source("8.2: as the three-piece bogie's (8.1)", strict=False)
    )
    lenoir_link_stiffness_n_per_m: float = field(default=2e7, metadata=seed_source("8.2"))
    lenoir_link_angle_rad: float = field(
        default=math.radians(60.0),
        metadata=seed_source("8.2: 60° to the horizontal", maximum=math.pi / 2),
    )
    lenoir_friction: float = field(default=0.5, metadata=seed_source("8.5", strict=False))
    contact_stiffness_n_per_m: float = field(
        default=1e6,
        metadata=seed_source(
            "8.5: compliant contact k; also the pre-sliding stiffness of friction"
        ),
    )
    contact_damping_ns_per_m: float = field(
        default=1e3, metadata=seed_source("8.5: compliant contact c_n", strict=False)
    )
    friction_velocity_mps: float = field(
        default=1e-5,
        metadata=chosen_source(
            "smoothing velocity ε of |v| in Dahl's law (numerical; results move < 0.05 % "
            "down to 1e-7)"
        ),
    )
    wheel_rail_friction: float = field(default=0.5, metadata=seed_source("8.4"))
    rail_lateral_stiffness_n_per_m: float = field(
        default=DEFAULT_RAIL_LATERAL_STIFFNESS_NPM,
        metadata={"source": "Cooperrider 1972 (flange contact stiffness, as in part 1's wheelset)"},
    )


class Y25Suspension(Suspension):
    """Frame, primary springs and Lenoir-link friction (module docstring).

    Args:
        p: The parameters.
    """

    def __init__(self, p: Y25Parameters) -> None:
        self.p = p
        self.a = 0.5 * p.wheelbase_m
        self.b = 0.5 * p.axle_box_spacing_m
        self.bodies = (
            BodySpec("frame", p.frame_mass_kg, p.frame_yaw_inertia_kgm2, 0.0, p.frame_height_m),
        )
        self.boxes = tuple(f"{axle}_{side}" for axle, _ in _AXLES for side, _ in _SIDES)
        self.friction_names = tuple(f"lenoir_{box}" for box in self.boxes)
        self.frame_load_kg = p.frame_mass_kg + 4.0 * p.spring_holder_mass_kg + p.car_body_mass_kg
        self.box_load_kg = 0.25 * self.frame_load_kg
        self.springs_total = 4 * p.springs_per_axle_box
        theta = p.lenoir_link_angle_rad
        self.cot = 1.0 / math.tan(theta)
        horizontal = p.lenoir_link_stiffness_n_per_m * math.cos(theta) ** 2
        self.normal_stiffness = 1.0 / (1.0 / p.contact_stiffness_n_per_m + 1.0 / horizontal)
        self.channel_descriptions = {
            "frame": {
                f"{quantity}_{box}{unit}": f"{text}, {box.replace('_', ' ')} axle box"
                for box in self.boxes
                for quantity, unit, text in (
                    ("lenoir_normal_force", "_N", "holder's normal force on the axle box face"),
                    ("lenoir_friction_force", "_N", "lateral friction force on the axle box"),
                    ("lenoir_sliding_velocity", "_mps", "lateral sliding velocity of the frame"),
                    ("lenoir_friction_state", "", "Dahl state w = F/(μN): |w| → 1 while sliding"),
                    ("primary_force_lateral", "_N", "lateral force of the springs on the axle box"),
                    (
                        "primary_force_longitudinal",
                        "_N",
                        "longitudinal force of the springs on the axle box",
                    ),
                )
            }
        }

    def loads(self, ops: Any, view: View, detail: bool) -> Loads:
        """Return the loads of primary springs and Lenoir links (module docstring).

        Args:
            ops: Maths for the state type: ``FLOAT_OPS`` (floats, the integrator's
                right-hand side) or ``ARRAY_OPS`` (arrays (N,), evaluation).
            view: States and track geometry of every body, floats or arrays (N,).
            detail: Whether to fill :attr:`Loads.channels` with the extra channels.

        Returns:
            Forces in N and moments in N m on the wheelsets and bodies, friction rates
            in 1/s.
        """
        p, a, b, V = self.p, self.a, self.b, view.speed
        zero = 0.0 * view.wheelsets[0][0]
        ws = [[zero, zero, zero, zero, zero] for _ in range(2)]
        frame = [zero, zero, zero]
        channels: dict[str, dict[str, Any]] = {"frame": {}}
        c = view.centre
        spring_force = self.frame_load_kg * (V * V * c[_U_C2] - c[_G_U]) / self.springs_total
        n0 = spring_force * self.cot
        yf, pf, _, ydf, pdf, _ = view.bodies[0]
        n = p.springs_per_axle_box
        kx, ky = n * p.spring_longitudinal_stiffness_n_per_m, n * p.spring_lateral_stiffness_n_per_m
        kn, cn, mu = self.normal_stiffness, p.contact_damping_ns_per_m, p.lenoir_friction
        rates = []
        for i, ((axle, xi), d) in enumerate(zip(_AXLES, (a, -a), strict=True)):
            y, psi, yd, psid = view.wheelsets[i]
            e, h, xo, ed, hd, xd = view.geometry[i]
            terms = view.wheelset_terms[i]
            ws[i][2] = 2.0 * self.box_load_kg * (terms[_G_U] - V * V * terms[_U_C2])
            for j, (side, sign) in enumerate(_SIDES):
                dx = -xo - sign * b * (pf - psi - h)
                dy = yf + d * pf - e - y
                dxd = -xd - sign * b * (pdf - psid - hd)
                dyd = ydf + d * pdf - ed - yd
                w = view.friction[2 * i + j]
                normal = ops.positive(n0 + xi * (kn * dx + cn * dxd))
                limit = ops.floor_at(mu * normal, 1e-6)
                friction = mu * normal * w
                rates.append(
                    dahl_rate(
                        ops, w, dyd, limit, p.contact_stiffness_n_per_m, p.friction_velocity_mps
                    )
                )
                force_x = kx * dx + xi * normal
                force_y = ky * dy + friction
                ws[i][0] = ws[i][0] + force_x
                ws[i][1] = ws[i][1] + force_y
                ws[i][4] = ws[i][4] - sign * b * force_x
                frame[0] = frame[0] - force_x
                frame[1] = frame[1] - force_y
                frame[2] = frame[2] - d * force_y + sign * b * force_x
                if detail:
                    box = f"{axle}_{side}"
                    named = channels["frame"]
                    named[f"lenoir_normal_force_{box}_N"] = normal
                    named[f"lenoir_friction_force_{box}_N"] = friction
                    named[f"lenoir_sliding_velocity_{box}_mps"] = dyd
                    named[f"lenoir_friction_state_{box}"] = w
                    named[f"primary_force_lateral_{box}_N"] = ky * dy
                    named[f"primary_force_longitudinal_{box}_N"] = kx * dx
        return Loads(
            wheelsets=[(w[0], w[1], w[2], w[3], w[4]) for w in ws],
            bodies=[(frame[0], frame[1], frame[2])],
            friction_rates=rates,
            channels=channels,
        )
