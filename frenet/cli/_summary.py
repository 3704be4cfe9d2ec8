"""The summary ``frenet analyze`` prints: per body, per track section, and hunting."""

from __future__ import annotations

import math
from typing import Any, TextIO

__all__ = ["print_hunting", "print_sections", "print_summary"]


def print_summary(results: Any, out: TextIO) -> None:
    """Print a readable per-body summary of :class:`frenet.analysis.Results`.

    Robust figures (medians, percentiles, RMS) come first, each extreme after them with
    the time and place it occurs; a closing note names every extreme that rests on a few
    isolated samples (``*_isolated`` in the summary).
    """
    for row in results.summary.to_dict(orient="records"):
        mass = row["mass_kg"]
        mass_text = "no mass given: forces not computed" if math.isnan(mass) else f"{mass:g} kg"
        choice = results.metadata["differentiation"][row["body"]]
        detail = ", ".join(
            f"{key} {_short(value)}"
            for key, value in choice["parameters"].items()
            if key in ("window_s", "polyorder", "cutoff_hz", "points")
        )
        smoothing = row["smoothing"] + (f" ({detail})" if detail else "")
        lines = [
            f"{row['body']}  [{mass_text}]",
            f"  samples              {row['samples']}",
            f"  duration             {row['duration_s']:.3f} s",
            f"  distance             {row['distance_m']:.3f} m",
            f"  speed                median {_fixed(row['speed_median_mps'], 'm/s', 3)}, "
            f"{row['speed_min_mps']:.3f} … {row['speed_max_mps']:.3f} m/s",
            f"  radius               median {_fixed(row['radius_median_m'], 'm', 1)}, "
            f"5 % below {_fixed(row['radius_p05_m'], 'm', 1)}",
            f"  minimum radius       {_fixed(row['radius_min_m'], 'm', 1)}{_at(row, 'radius_min')}",
            f"  centrifugal          median {_fixed(row['centrifugal_force_median_N'], 'N', 1)}, "
            f"95 % below {_fixed(row['centrifugal_force_p95_N'], 'N', 1)}, "
            f"rms {_fixed(row['centrifugal_force_rms_N'], 'N', 1)}",
            f"  max centrifugal      {_fixed(row['centrifugal_force_max_N'], 'N', 1)}"
            f"{_at(row, 'centrifugal_force_max')}",
            f"  φ                    median {_degrees(row['phi_median_rad'])}, 5–95 % "
            f"{_degrees(row['phi_p05_rad'])} … {_degrees(row['phi_p95_rad'])}",
            f"  φ range              {_degrees(row['phi_min_rad'])} … "
            f"{_degrees(row['phi_max_rad'])}",
            f"  gravity in the motion plane  |F_gn| median "
            f"{_fixed(row['gravity_motion_plane_median_N'], 'N', 1)}, 95 % below "
            f"{_fixed(row['gravity_motion_plane_p95_N'], 'N', 1)}",
            f"  max gravity in the motion plane  "
            f"{_fixed(row['gravity_motion_plane_max_N'], 'N', 1)}"
            f"{_at(row, 'gravity_motion_plane_max')}",
            f"  smoothing            {smoothing}, noise ≈ {row['noise_std_m'] * 1e3:.3g} mm",
        ]
        flagged = [
            f"{row[key]} {label}"
            for key, label in (
                ("stationary_samples", "stationary"),
                ("phi_undefined_samples", "φ undefined"),
                ("zero_curvature_samples", "zero-curvature limit"),
                ("curvature_unresolved_samples", "κ unresolved"),
                ("vertical_plane_samples", "vertical motion plane"),
            )
            if row[key]
        ]
        if flagged:
            lines.append(f"  flagged samples      {', '.join(flagged)}")
        isolated = [
            label
            for key, label in (
                ("radius_min", "minimum radius"),
                ("centrifugal_force_max", "max centrifugal"),
                ("gravity_motion_plane_max", "max gravity in the motion plane"),
            )
            if row[f"{key}_isolated"]
        ]
        if isolated:
            lines.append(
                f"  note: {', '.join(isolated)} rest{'s' if len(isolated) == 1 else ''} on "
                "a few isolated samples (under 1 % reach half of it): read the median "
                "and percentiles"
            )
        print("\n".join(lines), file=out)


def _at(row: dict[str, Any], stem: str) -> str:
    """`` at <time> s, chainage <s> m`` (or along the path) for an extreme; "" if none."""
    time_s, chainage = row[f"{stem}_time_s"], row[f"{stem}_s_track_m"]
    if math.isnan(time_s):
        return ""
    place = (
        f"{row[f'{stem}_s_m']:.1f} m along the path"
        if math.isnan(chainage)
        else f"chainage {chainage:.1f} m"
    )
    return f" at {time_s:.3f} s, {place}"


def print_sections(results: Any, out: TextIO) -> None:
    """Print the per-section comparison of Frenet and track quantities (with a track).

    φ is given as its median (a hunting path's φ swings to ±90° at its inflections), the
    forces as means (the track-based force is a mean quantity too).

    Bodies the flange table leaves out (those not riding on the centreline, such as the
    side frames of a bogie) show ``n/a`` in its columns.
    """
    sections = results.tables.get("sections")
    if sections is None or sections.empty:
        return
    flange = results.tables["flange"].set_index(["body", "section"])
    wide = sections.pivot_table(index=["body", "section"], columns="quantity", values="mean")
    median = sections.pivot_table(index=["body", "section"], columns="quantity", values="median")
    print(
        f"\n  {'section':<11} {'φ median':>8} {'φ_t':>7} {'F_c mean':>9} {'m V²/R_t':>9} "
        f"{'|y| max':>8} {'flange':>7}\n  {'':<11} {'deg':>8} {'deg':>7} {'N':>9} {'N':>9} "
        f"{'mm':>8} {'s':>7}",
        file=out,
    )
    for body in dict.fromkeys(sections["body"]):
        print(f"  {body}", file=out)
        for key in (k for k in wide.index if k[0] == body):
            row = wide.loc[key]
            offset_mm, flange_s = (
                (
                    float(flange.loc[key, "lateral_offset_max_abs_m"]) * 1e3,
                    float(flange.loc[key, "flange_time_s"]),
                )
                if key in flange.index
                else (math.nan, math.nan)
            )
            print(
                f"  {key[1]:<11} {math.degrees(median.loc[key].get('phi_rad', math.nan)):8.3f} "
                f"{math.degrees(row.get('track_bank_rad', math.nan)):7.3f} "
                f"{row.get('centrifugal_force_N', math.nan):9.1f} "
                f"{abs(row.get('track_centrifugal_force_N', math.nan)):9.1f} "
                f"{_cell(offset_mm, 8, 2)} {_cell(flange_s, 7, 2)}",
                file=out,
            )


def print_hunting(results: Any, out: TextIO) -> None:
    """Print the hunting found on tangent sections (with a track)."""
    table = results.tables.get("hunting")
    if table is None or table.empty:
        return
    print("\n  hunting on tangents", file=out)
    for row in table.to_dict(orient="records"):
        if math.isnan(row["wavelength_m"]):
            print(f"  {row['body']} {row['section']}: none above the noise", file=out)
            continue
        klingel = (
            ""
            if math.isnan(row["klingel_wavelength_m"])
            else f" (Klingel {row['klingel_wavelength_m']:.2f} m)"
        )
        print(
            f"  {row['body']} {row['section']}: wavelength {row['wavelength_m']:.2f} m{klingel}, "
            f"{row['frequency_Hz']:.2f} Hz, amplitude {row['amplitude_m'] * 1e3:.2f} mm, "
            f"peak F_c {_fixed(row['centrifugal_peak_N'], 'N', 0)} against m ω² Y "
            f"{_fixed(row['centrifugal_estimate_N'], 'N', 0)}",
            file=out,
        )


def _short(value: Any) -> str:
    return f"{value:.4g}" if isinstance(value, float) else str(value)


def _fixed(value: float, unit: str, digits: int) -> str:
    return "n/a" if math.isnan(value) else f"{value:.{digits}f} {unit}"


def _cell(value: float, width: int, digits: int) -> str:
    return f"{'n/a':>{width}}" if math.isnan(value) else f"{value:{width}.{digits}f}"


def _degrees(value: float) -> str:
    return "n/a" if math.isnan(value) else f"{math.degrees(value):.3f}°"
