"""Validation tables of the built-in simulator, section by section, against the seed.

Prints the numbers that the docstrings of ``tests/frenet/sim/test_validation.py`` and
``tests/frenet/sim/test_bogies.py`` quote (the tests assert on them; this script shows
them):

* ``concept``: the free wheelset of seed ch. 7 (15 m/s on seed-300m, 0.3 m/s initial
  lateral velocity): per section the lateral offset y (mean [min, max], mm), the share of
  samples in flange contact left/right and the largest flange force, the Frenet bank
  angle |φ| (median / 95th percentile / max, degrees), the Frenet centrifugal force
  (mean [min, max], N) and the track-based one;
* ``three-piece`` and ``y25``: the bogies of seed ch. 8 at 17.4 m/s on seed-300m, per
  wheelset and section: flange contact (time, chainage from–to, peak force), yaw to the
  track (mean, max, σ, correlation with the chainage), angle of attack from the velocity,
  |φ|; then the peak of the centrifugal-force index (vector sum over the bodies).

Run: ``python benchmarks/sim_validation.py [--only concept] [--only y25]``
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

# Run as a script, this folder comes first on sys.path and benchmarks/ingest.py would
# shadow the ingest package: drop the folder.
_HERE = Path(__file__).resolve().parent
sys.path[:] = [entry for entry in sys.path if Path(entry or ".").resolve() != _HERE]

import frenet  # noqa: E402
from frenet.analysis import Results  # noqa: E402
from frenet.sim import simulate  # noqa: E402
from frenet.trajectory import Recording  # noqa: E402

RUNS = ("concept", "three-piece", "y25")
WHEELSETS = ("wheelset_front", "wheelset_rear")


def _percentiles(values: np.ndarray) -> str:
    """Median / 95th percentile / max of |φ| in degrees (NaN where φ is undefined)."""
    if not np.isfinite(values).any():
        return "undefined"
    return (
        f"{np.nanmedian(values):5.2f}/{np.nanpercentile(values, 95):5.2f}/{np.nanmax(values):5.1f}°"
    )


def concept_lines(recording: Recording, results: Results) -> list[str]:
    """One line per section of the free wheelset's run (module docstring)."""
    frame = results.frames["wheelset"]
    channels = recording["wheelset"].metadata["channels"]
    sections = frame["section"].to_numpy()
    lines = ["concept demonstration (seed ch. 7), section by section:"]
    for label in recording.track.section_labels:
        m = sections == label
        phi = np.degrees(np.abs(frame["phi_rad"].to_numpy()[m]))
        force = frame["centrifugal_force_N"].to_numpy()[m]
        y = channels["lateral_offset_m"][m] * 1e3
        flange = max(
            channels["flange_force_left_N"][m].max(), channels["flange_force_right_N"][m].max()
        )
        track_force = frame["track_centrifugal_force_N"].to_numpy()[m].mean()
        lines.append(
            f"  {label:10s} y {y.mean():7.2f} [{y.min():6.2f}, {y.max():6.2f}] mm  "
            f"flange L/R {channels['flange_contact_left'][m].mean():4.2f}/"
            f"{channels['flange_contact_right'][m].mean():4.2f} max {flange:6.0f} N  "
            f"|φ| med/p95/max {_percentiles(phi)}  F_c mean {force.mean():6.1f} "
            f"[{force.min():6.1f}, {force.max():7.1f}] N  track {track_force:6.1f} N"
        )
    return lines


def _wheelset_lines(recording: Recording, results: Results, name: str) -> list[str]:
    frame = results.frames[name]
    channels = recording[name].metadata["channels"]
    section = frame["section"].to_numpy()
    chainage = frame["s_track_m"].to_numpy()
    dt = float(np.median(np.diff(recording[name].t)))
    yaw = np.degrees(frame["yaw_relative_rad"].to_numpy())
    aoa = np.degrees(frame["angle_of_attack_rad"].to_numpy())
    phi = np.degrees(np.abs(frame["phi_rad"].to_numpy()))
    lines = []
    for label in recording.track.section_labels:
        m = section == label
        contact = ""
        for side in ("left", "right"):
            touching = channels[f"flange_contact_{side}"][m]
            if touching.any():
                where = chainage[m][touching]
                peak = float(channels[f"flange_force_{side}_N"][m].max()) / 1e3
                contact += (
                    f" {side} {touching.sum() * dt:4.2f} s [{where.min():5.1f}, "
                    f"{where.max():5.1f}] m max {peak:4.1f} kN"
                )
        r = np.corrcoef(chainage[m], yaw[m])[0, 1] if yaw[m].std() > 0 else 0.0
        lines.append(
            f"  {name[9:]:5s} {label:9s} flange{contact or ' none':44s} | yaw to track "
            f"mean {yaw[m].mean():+.3f}° max {np.abs(yaw[m]).max():.3f}° σ "
            f"{yaw[m].std():.3f}° r(s) {r:+.2f} | AoA(v) mean {aoa[m].mean():+.3f}° max "
            f"{np.abs(aoa[m]).max():.3f}° | |φ| med/p95/max {_percentiles(phi[m])} "
            f"undefined {np.isnan(phi[m]).mean():.0%}"
        )
    return lines


def bogie_lines(preset: str, recording: Recording, results: Results) -> list[str]:
    """Per wheelset and section, then the centrifugal-force index (module docstring)."""
    lines = [f"{preset} on seed-300m at 17.4 m/s, per wheelset and section:"]
    for name in WHEELSETS:
        lines += _wheelset_lines(recording, results, name)
    bogie = results.tables["bogie"]
    index = bogie["centrifugal_sum_N"].to_numpy()
    track_index = bogie["track_centrifugal_sum_N"].to_numpy()
    peak = int(np.nanargmax(index))
    time_s = float(bogie["time_s"].to_numpy()[peak])
    front = results.frames["wheelset_front"]
    row = int(np.argmin(np.abs(front["time_s"].to_numpy() - time_s)))
    lines.append(
        f"  centrifugal-force index (vector sum of {len(recording)} bodies): peak "
        f"{index[peak]:.0f} N at t = {time_s:.2f} s (front wheelset at "
        f"{front['s_track_m'].to_numpy()[row]:.1f} m, {front['section'].to_numpy()[row]}); "
        f"track-based sum there {track_index[peak]:.0f} N, its peak "
        f"{np.nanmax(track_index):.0f} N"
    )
    return lines


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--only", choices=RUNS, action="append", help="print only these")
    args = parser.parse_args()
    for run in args.only or RUNS:
        if run == "concept":
            recording = simulate("wheelset", track="seed-300m", speed=15.0)
            lines = concept_lines(recording, frenet.analyze(recording))
        else:
            recording = simulate(run)
            lines = bogie_lines(run, recording, frenet.analyze(recording))
        print("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
