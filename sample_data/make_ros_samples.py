"""Write the ROS sample recordings of a wheelset hunting on a curve.

The motion (synthetic, exact): a wheelset runs at V = 15 m/s on a 582 m left
curve with 76.2 mm superelevation (the seed's 3° curve), its mass centre
r0 = 0.457 m above the rail plane along the canted up vector U, hunting
laterally along the canted lateral vector L as y = Y sin(ωt + β) with
Y = 5 mm, ω = 2πV/L_w and the Klingel wavelength L_w = 16.45 m. The phase β
is drawn from a seeded generator. On a constant curve the track frame turns
about the vertical through the curve centre C at Ω = V/R, so

    r(t) = C + R_z(Ωt) w(t),   w(t) = c(0) − C + y(t) L(0) + r0 U(0),

and velocity and acceleration follow exactly (rotating-frame derivatives). The
wheelset yaw is the track heading plus the kinematic hunting yaw ẏ/V.

Files, 20 s at 100 Hz, frame ``world``, topics ``/wheelset/pose``
(``geometry_msgs/PoseStamped``) and ``/wheelset/accel``
(``geometry_msgs/AccelStamped``), with the mass (1568 kg) and the track in the
frenet metadata:

* ``wheelset_ros2.mcap``: MCAP, ROS 2 CDR;
* ``wheelset_ros1.bag``: ROS 1 bag;
* ``wheelset_ros2_bag/``: ROS 2 bag directory, sqlite3 storage;
* ``wheelset_ros.csv``: the same motion as CSV (positions, acceleration,
  orientation, mass), for comparing ``frenet analyze`` results;
* ``wheelset_ros_track.json``: the track, for ``--track`` with the CSV.

Run ``python sample_data/make_ros_samples.py [OUT_DIR]``; the output is deterministic.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

from frenet.track import Section, Track, save_track
from frenet.trajectory import Recording, Trajectory
from ingest.csv import write_csv
from ingest.writers import write_mcap, write_ros1_bag, write_ros2_bag

SPEED_MPS = 15.0
AMPLITUDE_M = 0.005
WAVELENGTH_M = 16.45
RADIUS_M = 582.0
SUPERELEVATION_M = 0.0762
ROLLING_RADIUS_M = 0.457
MASS_KG = 1568.0
RATE_HZ = 100
DURATION_S = 20
START_NS = 1_700_000_000_000_000_000
SEED = 3
MAX_BYTES = 1_000_000


def sample_track() -> Track:
    """The 400 m constant left curve the wheelset runs on, with the seed's cant convention.

    The seed's curve: its 76.2 mm superelevation was inferred with tan φ_t = h/1.435 m
    (eq. 6.2), so this track states that rule rather than the default over the rail-head
    centres.
    """
    return Track(
        [Section("curve", 400.0, "left", radius_m=RADIUS_M, superelevation_m=SUPERELEVATION_M)],
        name="curve-582m",
        cant_reference_m=1.435,
        cant_rule="tangent",
    )


def _rotate_z(angle: np.ndarray, vectors: np.ndarray) -> np.ndarray:
    cos, sin = np.cos(angle), np.sin(angle)
    x, y, z = vectors[:, 0], vectors[:, 1], vectors[:, 2]
    return np.column_stack([cos * x - sin * y, sin * x + cos * y, z])


def wheelset_motion(track: Track) -> Trajectory:
    """Return the wheelset trajectory: position, acceleration, orientation and mass."""
    beta = np.random.default_rng(SEED).uniform(0.0, 2 * np.pi)
    ns = np.arange(DURATION_S * RATE_HZ + 1, dtype=np.int64) * (1_000_000_000 // RATE_HZ)
    t = ns / 1e9
    omega = 2 * np.pi * SPEED_MPS / WAVELENGTH_M
    turn = SPEED_MPS / RADIUS_M  # Ω, rad/s
    y = AMPLITUDE_M * np.sin(omega * t + beta)
    y_dot = AMPLITUDE_M * omega * np.cos(omega * t + beta)
    y_ddot = -(omega**2) * y

    start = track.evaluate(0.0)
    c0, lateral, up = start.position[0], start.lateral[0], start.up[0]
    heading0 = float(start.heading_rad[0])
    centre = c0 + RADIUS_M * np.array([-np.sin(heading0), np.cos(heading0), 0.0])
    w = (c0 - centre) + y[:, None] * lateral + ROLLING_RADIUS_M * up
    w_dot = y_dot[:, None] * lateral
    w_ddot = y_ddot[:, None] * lateral
    z_axis = np.array([0.0, 0.0, 1.0])
    angle = turn * t
    position = centre + _rotate_z(angle, w)
    acceleration = _rotate_z(
        angle,
        w_ddot
        + 2 * turn * np.cross(z_axis, w_dot)
        + turn**2 * np.cross(z_axis, np.cross(z_axis, w)),
    )
    state = track.evaluate(SPEED_MPS * t)
    check = state.position + y[:, None] * state.lateral + ROLLING_RADIUS_M * state.up
    assert np.abs(check - position).max() < 1e-9, "rotating-frame motion left the track"
    yaw = heading0 + angle + y_dot / SPEED_MPS
    orientation = np.column_stack(
        [np.zeros_like(yaw), np.zeros_like(yaw), np.sin(yaw / 2), np.cos(yaw / 2)]
    )
    return Trajectory(
        name="wheelset",
        t=t,
        position=position,
        acceleration=acceleration,
        orientation=orientation,
        mass=MASS_KG,
        frame_id="world",
        start_ns=START_NS,
    )


def _size(path: Path) -> int:
    if path.is_dir():
        return sum(p.stat().st_size for p in path.iterdir())
    return path.stat().st_size


def write_samples(folder: Path) -> list[Path]:
    """Write every sample file into ``folder``; return their paths."""
    track = sample_track()
    recording = Recording.of(wheelset_motion(track))
    topics = {"wheelset": "/wheelset/pose"}
    written = [
        write_mcap(
            recording, folder / "wheelset_ros2.mcap", message="pose", topics=topics, track=track
        ),
        write_ros1_bag(
            recording, folder / "wheelset_ros1.bag", message="pose", topics=topics, track=track
        ),
        write_ros2_bag(
            recording,
            folder / "wheelset_ros2_bag",
            storage="sqlite3",
            message="pose",
            topics=topics,
            track=track,
        ),
    ]
    write_csv(recording, folder / "wheelset_ros.csv")
    save_track(track, folder / "wheelset_ros_track.json")
    written += [folder / "wheelset_ros.csv", folder / "wheelset_ros_track.json"]
    for path in written:
        assert _size(path) < MAX_BYTES, f"{path} is larger than 1 MB"
    return written


def main(argv: list[str]) -> None:
    folder = Path(argv[0]) if argv else Path(__file__).parent
    for path in write_samples(folder):
        print(f"wrote {path} ({_size(path) / 1e3:.0f} kB)")


if __name__ == "__main__":
    main(sys.argv[1:])
