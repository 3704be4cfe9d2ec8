"""Rerun bridge bulk logging: .rrd files read back with the SDK's reader, and gRPC streams."""

from __future__ import annotations

import dataclasses
import math
import socket
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import rerun as rr
from analytic_curves import circle
from inspection_data import seed_results
from rerun.chunk import RrdReader
from rrd_chunks import (
    column,
    read_blueprint,
    read_chunks,
    reference_envelope,
    rows,
    scalars,
    views,
)

from frenet import __version__
from frenet.analysis import Results, analyze
from frenet.display import PLANE_FLAGS, TANGENT_FLAGS, untrusted
from frenet.errors import UsageError
from frenet.rerun_bridge import (
    DISTANCE_TIMELINE,
    TIME_TIMELINE,
    LiveLogger,
    RerunOptions,
    save_rrd,
    stream_results,
)
from frenet.trajectory import Recording, Trajectory

PER_BODY_PLOTS = {
    "offset_lateral_mm",
    "offset_vertical_mm",
    "angle_of_attack_deg",
    "bank_deg",
    "centrifugal_N",
    "gravity_N",
    "curvature_1pm",
    "radius_m",
    "balance_speed_mps",
    "heading_deg",
}


def vectors(frame: Any, prefix: str, unit: str = "") -> np.ndarray:
    return frame[[f"{prefix}_{axis}{unit}" for axis in "xyz"]].to_numpy()


def with_columns(results: Results, **columns: dict[str, Any]) -> Results:
    """The results with columns replaced or added, per body."""
    frames = {name: frame.assign(**columns.get(name, {})) for name, frame in results.frames.items()}
    return Results(
        frames=frames,
        summary=results.summary,
        metadata=results.metadata,
        bodies=results.bodies,
        tables=results.tables,
        track=results.track,
    )


def test_saved_recording_has_layout_rows_and_values(
    tmp_path: Path, results: Any, track: Any
) -> None:
    path = tmp_path / "run.rrd"
    summary = save_rrd(results, path, track=track, progress=False)
    reader = RrdReader(path)
    assert len(reader.recordings()) == 1
    assert len(reader.blueprints()) == 1
    assert not list(tmp_path.glob(".*.tmp"))

    chunks = read_chunks(path)
    logged = {key.removeprefix("static:") for key in chunks}
    assert set(summary.entity_paths) <= logged
    front = results.frames["wheelset_front"]
    count = len(front)
    for suffix in ("position", "frenet_frame", "forces"):
        assert rows(chunks[f"/world/bodies/wheelset_front/{suffix}"]) == count
    for name in (
        "curvature_1pm/frenet",
        "curvature_1pm/track",
        "bank_deg/phi",
        "bank_deg/track_bank",
        "centrifugal_N/track",
        "gravity_N/track_plane",
        "balance_speed_mps/track",
        "angle_of_attack_deg/velocity_angle",
        "offset_lateral_mm/lateral",
        "offset_vertical_mm/vertical",
        "heading_deg/psi",
        "flange_force_N/left",
    ):
        assert rows(chunks[f"/series/wheelset_front/{name}"]) == count, name

    # Values: φ in degrees, centrifugal magnitudes, offsets in mm, in separate plots.
    phi = chunks["/series/wheelset_front/bank_deg/phi"]
    np.testing.assert_allclose(scalars(phi), np.degrees(front["phi_rad"]), rtol=1e-12)
    track_force = scalars(chunks["/series/wheelset_front/centrifugal_N/track"])
    np.testing.assert_allclose(track_force, np.abs(front["track_centrifugal_force_N"]), rtol=1e-12)
    lateral = scalars(chunks["/series/wheelset_front/offset_lateral_mm/lateral"])
    np.testing.assert_allclose(lateral, 1e3 * front["lateral_offset_m"], rtol=1e-12)
    vertical = scalars(chunks["/series/wheelset_front/offset_vertical_mm/vertical"])
    np.testing.assert_allclose(vertical, 1e3 * front["vertical_offset_m"], rtol=1e-12)

    # Timelines: the duration in ns and the chainage in whole metres.
    times = column(phi, TIME_TIMELINE)
    assert [t.value for t in times[:3]] == [round(x * 1e9) for x in front["time_s"][:3]]
    distance = np.array(column(phi, DISTANCE_TIMELINE))
    np.testing.assert_array_equal(distance, np.round(front["s_track_m"]).astype(np.int64))
    # The 3D entities of the rear body are indexed by the front body's distance at the same
    # instant, so that on the distance timeline the bodies keep their places.
    rear = results.frames["wheelset_rear"]
    scene = np.array(column(chunks["/world/bodies/wheelset_rear/position"], DISTANCE_TIMELINE))
    np.testing.assert_array_equal(scene, np.round(front["s_track_m"]).astype(np.int64))
    own = np.array(column(chunks["/series/wheelset_rear/bank_deg/phi"], DISTANCE_TIMELINE))
    np.testing.assert_array_equal(own, np.round(rear["s_track_m"]).astype(np.int64))

    # Series legend names are static.
    names = column(chunks["static:/series/wheelset_front/bank_deg/phi"], "SeriesLines:names")
    assert names == [["φ"]]


def test_blueprint_views_cameras_ranges_and_tabs(tmp_path: Path, results: Any, track: Any) -> None:
    path = tmp_path / "run.rrd"
    summary = save_rrd(results, path, track=track, progress=False)
    blueprint = read_blueprint(path)
    found = views(blueprint)
    by_class: dict[str, list[dict[str, Any]]] = {}
    for view in found:
        by_class.setdefault(view["class"], []).append(view)

    # Two 3D views: a camera following the first body at a few metres, and a top-down one.
    scenes = {view["name"]: view for view in by_class["3D"]}
    assert set(scenes) == {"Following wheelset_front", "Whole track from above"}
    follow = scenes["Following wheelset_front"]["eye"]
    assert follow["tracking_entity"] == ["/world/bodies/wheelset_front/position"]
    start = results.frames["wheelset_front"][["x_m", "y_m", "z_m"]].to_numpy()[0]
    eye, target = np.array(follow["position"][0]), np.array(follow["look_target"][0])
    np.testing.assert_allclose(target, start, atol=1e-5)
    assert 3.0 < np.linalg.norm(eye - target) < 15.0
    overview = scenes["Whole track from above"]["eye"]
    above = np.array(overview["position"][0]) - np.array(overview["look_target"][0])
    assert above[:2] == pytest.approx([0.0, 0.0], abs=1e-6)
    assert above[2] > 0.5 * float(track.length) / 3.0  # high enough to see the whole track
    # The notes document is in the layout.
    assert [view["origin"] for view in by_class["TextDocument"]] == ["/info"]

    series = [view for view in by_class["TimeSeries"] if view["origin"] != "/series"]
    for body in ("wheelset_front", "wheelset_rear"):
        plots = {
            view["origin"].rsplit("/", 1)[1]
            for view in series
            if view["origin"].startswith(f"/series/{body}/")
        }
        assert plots == PER_BODY_PLOTS, body
    # Each view opens on the widest robust range of its series.
    bank = next(view for view in series if view["origin"] == "/series/wheelset_front/bank_deg")
    ranges = [summary.ranges[f"/series/wheelset_front/bank_deg/{name}"] for name in ("phi",)]
    ranges.append(summary.ranges["/series/wheelset_front/bank_deg/track_bank"])
    assert bank["range"] == pytest.approx(
        [min(low for low, _ in ranges), max(high for _, high in ranges)]
    )
    assert bank["name"] == "Bank angle (deg)"
    radius = next(view for view in series if view["origin"].endswith("/wheelset_front/radius_m"))
    assert radius["name"] == "Radius (m, ≤ 5000)"

    # The wheelsets compared and the wheel contact plots: the bodies' series, named and
    # coloured per body (per wheel) by overrides; legends where they hide least.
    compared = {
        view["name"]: view for view in by_class["TimeSeries"] if view["origin"] == "/series"
    }
    assert all(
        view["legend"] in {"LeftTop", "RightTop", "LeftBottom", "RightBottom"}
        for view in found
        if view["class"] == "TimeSeries"
    )
    assert set(compared) == {
        "Lateral offset y_t (mm)",
        "Angle of attack or velocity angle (deg)",
        "Frenet bank φ (deg)",
        "Centrifugal m ṡ²/R (N)",
        "Flange force Y_f (N)",
    }
    offsets = compared["Lateral offset y_t (mm)"]
    assert offsets["contents"] == [
        "/series/wheelset_front/offset_lateral_mm/lateral",
        "/series/wheelset_rear/offset_lateral_mm/lateral",
    ]
    names = {entity: values["SeriesLines:names"] for entity, values in offsets["overrides"].items()}
    assert names == {
        "/series/wheelset_front/offset_lateral_mm/lateral": ["wheelset_front"],
        "/series/wheelset_rear/offset_lateral_mm/lateral": ["wheelset_rear"],
    }
    flange = compared["Flange force Y_f (N)"]
    assert sorted(values["SeriesLines:names"][0] for values in flange["overrides"].values()) == [
        "wheelset_front left",
        "wheelset_front right",
        "wheelset_rear left",
        "wheelset_rear right",
    ]

    # The time panel opens on the distance timeline; the side panels are collapsed.
    assert blueprint["/time_panel"]["TimePanelBlueprint:timeline"] == [DISTANCE_TIMELINE]
    tabs = [
        fields
        for fields in blueprint.values()
        if fields.get("ContainerBlueprint:container_kind") == [2]  # tabs
    ]
    assert len(tabs) == 1


def test_scene_geometry_and_arrow_scales(tmp_path: Path, results: Any, track: Any) -> None:
    options = RerunOptions(frame_arrow_m=3.0, force_arrow_m_per_kilonewton=2.0)
    path = tmp_path / "scene.rrd"
    save_rrd(results, path, track=track, options=options, progress=False)
    chunks = read_chunks(path)

    centreline = column(chunks["static:/world/track/centreline"], "LineStrips3D:strips")[0]
    assert len(centreline) == len(track.section_labels) == 5
    labels = column(chunks["static:/world/track/centreline"], "LineStrips3D:labels")[0]
    assert labels == list(track.section_labels)
    np.testing.assert_allclose(centreline[0][0], track.evaluate(0.0).position[0], atol=1e-6)
    left, right = column(chunks["static:/world/track/rails"], "LineStrips3D:strips")[0]
    gaps = np.linalg.norm(np.array(left) - np.array(right), axis=1)
    np.testing.assert_allclose(gaps, track.gauge_m, atol=1e-4)  # Rerun keeps float32
    # Labels that would overprint (rails, bodies, arrows) are not drawn; the notes say.
    for entity in ("track/rails", "bodies/wheelset_front/frenet_frame"):
        assert column(chunks[f"static:/world/{entity}"], f"{_archetype(entity)}:show_labels") == [
            [False]
        ]

    front = results.frames["wheelset_front"]
    arrows = column(chunks["/world/bodies/wheelset_front/frenet_frame"], "Arrows3D:vectors")
    row = 200
    tangent = vectors(front, "tangent")[row]
    np.testing.assert_allclose(arrows[row][0], 3.0 * tangent, rtol=1e-6, atol=1e-6)
    lengths = np.linalg.norm(np.array(arrows[row]), axis=1)
    np.testing.assert_allclose(lengths, 3.0, rtol=1e-6)

    # Forces: the outward centrifugal force, the motion-plane gravity along n_s and their sum.
    forces = column(chunks["/world/bodies/wheelset_front/forces"], "Arrows3D:vectors")
    normal = vectors(front, "normal")[row]
    magnitude = front["centrifugal_force_N"].to_numpy()[row]
    sign = np.sign(front["curvature_signed_1pm"].to_numpy()[row])
    outward = -sign * magnitude * normal
    gravity = front["gravity_motion_plane_N"].to_numpy()[row] * normal
    np.testing.assert_allclose(forces[row][0], 2e-3 * outward, rtol=1e-5, atol=1e-6)
    np.testing.assert_allclose(forces[row][1], 2e-3 * gravity, rtol=1e-5, atol=1e-6)
    np.testing.assert_allclose(forces[row][2], 2e-3 * (outward + gravity), rtol=1e-5, atol=1e-6)
    # They start above the body, clear of the frame's n_s.
    origins = column(chunks["/world/bodies/wheelset_front/forces"], "Arrows3D:origins")
    position = front[["x_m", "y_m", "z_m"]].to_numpy()[row]
    np.testing.assert_allclose(origins[row][0], position + np.array([0.0, 0.0, 0.5]), atol=1e-4)
    np.testing.assert_allclose(origins[row][2], position + np.array([0.0, 0.0, 0.8]), atol=1e-4)


def _archetype(entity: str) -> str:
    return "Arrows3D" if entity.endswith("frame") else "LineStrips3D"


@pytest.mark.parametrize("turn", ["left", "right"])
def test_centrifugal_arrow_points_away_from_the_centre(tmp_path: Path, turn: str) -> None:
    radius, speed, mass = 200.0, 20.0, 1000.0
    curve = circle(radius, speed, turn=turn, duration=6.0)
    body = Trajectory(name="car", t=curve.t, position=curve.position, mass=mass)
    results = analyze(Recording.of(body), smoothing="finite")
    frame = results.frames["car"]
    # Whatever the vector columns hold, the arrow is built from the magnitude and κ_s.
    results = with_columns(results, car={f"centrifugal_{axis}_N": np.nan for axis in "xyz"})
    path = tmp_path / f"{turn}.rrd"
    save_rrd(results, path, progress=False)
    chunks = read_chunks(path)
    forces = np.array(column(chunks["/world/bodies/car/forces"], "Arrows3D:vectors"))
    centre = np.array([0.0, radius if turn == "left" else -radius, 0.0])
    inner = slice(20, -20)  # away from the ends of the finite differences
    outward = forces[inner, 0]
    towards_centre = centre - curve.position[inner]
    towards_centre /= np.linalg.norm(towards_centre, axis=1)[:, None]
    cosine = np.einsum("ij,ij->i", outward, towards_centre) / np.linalg.norm(outward, axis=1)
    np.testing.assert_allclose(cosine, -1.0, atol=1e-6)  # straight away from the centre
    length = 1e-3 * RerunOptions().force_arrow_m_per_kilonewton * mass * speed**2 / radius
    np.testing.assert_allclose(np.linalg.norm(outward, axis=1), length, rtol=1e-3)
    # A flat curve has no motion-plane gravity: the sum is the centrifugal force.
    np.testing.assert_allclose(forces[inner, 1], 0.0, atol=1e-6)
    np.testing.assert_allclose(forces[inner, 2], outward, atol=1e-6)
    assert ((frame["curvature_signed_1pm"].to_numpy()[inner] > 0) == (turn == "left")).all()


def test_clipping_masking_and_robust_ranges(tmp_path: Path, results: Any) -> None:
    front = results.frames["wheelset_front"]
    count = len(front)
    flags = np.zeros(count, dtype=np.int64)
    flags[100:110] = 2  # φ undefined
    flags[200:205] = 4  # zero-curvature limit
    flags[300:303] = 64  # a bit this toolkit does not know yet: not trusted
    phi = front["phi_rad"].to_numpy().copy()
    phi[100:110] = np.radians(90.0)  # the spikes such samples carry
    phi[400] = np.radians(-90.0)  # an unflagged spike
    radius = front["radius_m"].to_numpy().copy()
    radius[500:520] = 4.6e5
    changed = with_columns(
        results, wheelset_front={"flags": flags, "phi_rad": phi, "radius_m": radius}
    )
    path = tmp_path / "masked.rrd"
    summary = save_rrd(changed, path, progress=False)
    chunks = read_chunks(path)

    shown = scalars(chunks["/series/wheelset_front/bank_deg/phi"])
    hidden = flags != 0
    assert np.isnan(shown[hidden]).all()  # gaps, not spikes
    np.testing.assert_allclose(shown[~hidden], np.degrees(phi[~hidden]), rtol=1e-12)
    gravity = scalars(chunks["/series/wheelset_front/gravity_N/motion_plane"])
    assert np.isnan(gravity[hidden]).all()
    # θ needs only the tangent: hidden at the unknown bit, shown where φ is undefined.
    theta = scalars(chunks["/series/wheelset_front/heading_deg/theta"])
    assert np.isnan(theta[300:303]).all()
    assert np.isfinite(theta[100:110]).all()
    # Flagged samples are marked in the bank angle plot.
    marks = chunks["/series/wheelset_front/bank_deg/flagged"]
    assert (
        rows(marks)
        == np.count_nonzero(hidden)
        == summary.decimation["wheelset_front"].hidden_samples
    )
    np.testing.assert_array_equal(
        np.array(column(marks, DISTANCE_TIMELINE)),
        np.round(front["s_track_m"].to_numpy()[hidden]).astype(np.int64),
    )
    # n_s, b and the force arrows are zero where the motion plane is not trusted.
    frame_arrows = np.array(
        column(chunks["/world/bodies/wheelset_front/frenet_frame"], "Arrows3D:vectors")
    )
    assert not frame_arrows[hidden][:, 1:].any()
    assert np.linalg.norm(frame_arrows[~hidden][:, 0], axis=1) == pytest.approx(1.0)
    forces = np.array(column(chunks["/world/bodies/wheelset_front/forces"], "Arrows3D:vectors"))
    assert not forces[hidden].any()

    # Radii are drawn at most at the ceiling.
    drawn = scalars(chunks["/series/wheelset_front/radius_m/frenet"])
    ceiling = RerunOptions().radius_ceiling_m
    assert np.nanmax(drawn) == ceiling
    kept = np.isfinite(radius) & (flags != 64)  # R needs the tangent only
    np.testing.assert_allclose(drawn[kept], np.minimum(radius[kept], ceiling))
    assert np.isnan(drawn[300:303]).all()
    # The range a view opens on leaves the lone spike out.
    low, high = summary.ranges["/series/wheelset_front/bank_deg/phi"]
    trusted = np.degrees(phi[~hidden])
    assert low < np.percentile(trusted, 1.0)
    assert high > np.percentile(trusted, 99.0)
    assert low > -90.0

    info = column(chunks["static:/info"], "TextDocument:text")[0][0]
    assert f"frenet-toolkit {__version__}" in info
    assert f"at most {ceiling:g} m" in info
    assert "equal and opposite" in info


def test_series_and_scene_rows_match_a_straightforward_reference(
    tmp_path: Path, results: Any
) -> None:
    """Rows, values and timelines read back equal those computed sample by sample."""
    rng = np.random.default_rng(3)
    changes: dict[str, dict[str, Any]] = {}
    for index, (body, frame) in enumerate(results.frames.items()):
        count = len(frame)
        flags = np.zeros(count, dtype=np.int64)
        flags[rng.choice(count, 40, replace=False)] = rng.choice([1, 2, 4, 64], 40)
        turning = frame["psi_rad"].to_numpy() + np.linspace(0.0, 40.0, count)
        psi = np.angle(np.exp(1j * turning))  # wrapped: jumps to unwrap
        psi[rng.choice(count, 20, replace=False)] = np.nan
        phi = frame["phi_rad"].to_numpy().copy()
        phi[100:160] = np.nan  # whole buckets without a finite value
        phi[[5, 6]] = [np.inf, -np.inf]
        curvature = frame["track_curvature_1pm"].to_numpy().copy()
        curvature[:30] = 0.0
        radius = frame["radius_m"].to_numpy().copy()
        radius[200:210] = np.inf
        radius[300] = 9e9
        changes[body] = {
            "flags": flags,
            "psi_rad": psi,
            "phi_rad": phi,
            "track_curvature_1pm": curvature,
            "radius_m": radius,
            # The rear body off the front body's samples: its scene index is interpolated.
            "time_s": frame["time_s"].to_numpy() + 0.013 * index,
            # The front body rides 0.8 m to the left: drawn about its median.
            "lateral_offset_m": frame["lateral_offset_m"].to_numpy() + (0.8 if index == 0 else 0),
        }
    changed = with_columns(results, **changes)
    options = RerunOptions(max_series_rows=60, max_position_rows=300)
    path = tmp_path / "reference.rrd"
    save_rrd(changed, path, options=options, progress=False)
    chunks = read_chunks(path)

    front = changed.frames["wheelset_front"]
    for body, frame in changed.frames.items():
        flags = frame["flags"].to_numpy()
        plane, tangent = untrusted(flags, PLANE_FLAGS), untrusted(flags, TANGENT_FLAGS)
        psi = frame["psi_rad"].to_numpy()
        unwrapped = psi.copy()
        unwrapped[np.isfinite(psi)] = np.unwrap(psi[np.isfinite(psi)])
        with np.errstate(divide="ignore"):
            track_radius = 1.0 / np.abs(frame["track_curvature_1pm"].to_numpy())
        radius = frame["radius_m"].to_numpy()
        lateral = 1e3 * frame["lateral_offset_m"].to_numpy()
        median = np.median(lateral[np.isfinite(lateral)])
        nominal = float(round(median)) if abs(median) > 100.0 else 0.0
        expected = {
            "bank_deg/phi": np.where(plane, np.nan, np.degrees(frame["phi_rad"].to_numpy())),
            "heading_deg/psi": np.where(tangent, np.nan, np.degrees(unwrapped)),
            "curvature_1pm/frenet": np.where(
                tangent, np.nan, frame["curvature_signed_1pm"].to_numpy()
            ),
            "radius_m/frenet": np.minimum(
                np.where(tangent | ~np.isfinite(radius), np.nan, radius),
                options.radius_ceiling_m,
            ),
            "radius_m/track": np.minimum(
                np.where(np.isfinite(track_radius), track_radius, np.nan),
                options.radius_ceiling_m,
            ),
            "offset_lateral_mm/lateral": lateral - nominal,
            "centrifugal_N/track": np.abs(frame["track_centrifugal_force_N"].to_numpy()),
            "balance_speed_mps/speed": np.minimum(
                frame["forward_speed_mps"].to_numpy(), options.balance_speed_ceiling_mps
            ),
        }
        seconds = frame["time_s"].to_numpy()
        time_ns = np.round(seconds * 1e9).astype(np.int64)
        distance = np.round(frame["s_track_m"].to_numpy()).astype(np.int64)
        for name, values in expected.items():
            logged = chunks[f"/series/{body}/{name}"]
            picked = reference_envelope(values, options.max_series_rows)
            np.testing.assert_array_equal(scalars(logged), values[picked], err_msg=name)
            times = [t.value for t in column(logged, TIME_TIMELINE)]
            np.testing.assert_array_equal(times, time_ns[picked], err_msg=name)
            np.testing.assert_array_equal(column(logged, DISTANCE_TIMELINE), distance[picked])
        # The position on the front body's distance at the same instant, stored as float32.
        position = chunks[f"/world/bodies/{body}/position"]
        picked = np.arange(0, len(frame), math.ceil(len(frame) / options.max_position_rows))
        scene = np.interp(seconds, front["time_s"].to_numpy(), front["s_track_m"].to_numpy())
        np.testing.assert_array_equal(
            column(position, DISTANCE_TIMELINE), np.round(scene).astype(np.int64)[picked]
        )
        stored = np.array([value[0] for value in column(position, "Points3D:positions")])
        np.testing.assert_array_equal(
            stored, frame[["x_m", "y_m", "z_m"]].to_numpy()[picked].astype(np.float32)
        )


def test_side_frame_offsets_are_drawn_about_their_median(tmp_path: Path, results: Any) -> None:
    front = results.frames["wheelset_front"]
    offset = front["lateral_offset_m"].to_numpy() + 1.0003  # a side frame 1 m left
    changed = with_columns(results, wheelset_front={"lateral_offset_m": offset})
    path = tmp_path / "frames.rrd"
    save_rrd(changed, path, progress=False)
    chunks = read_chunks(path)
    drawn = scalars(chunks["/series/wheelset_front/offset_lateral_mm/lateral"])
    np.testing.assert_allclose(drawn, 1e3 * offset - 1000.0, atol=1e-9)
    names = column(
        chunks["static:/series/wheelset_front/offset_lateral_mm/lateral"], "SeriesLines:names"
    )
    assert names == [["y_t − 1000 mm"]]
    rear = scalars(chunks["/series/wheelset_rear/offset_lateral_mm/lateral"])
    np.testing.assert_allclose(rear, 1e3 * results.frames["wheelset_rear"]["lateral_offset_m"])


def test_decimation_is_applied_and_said(tmp_path: Path, results: Any) -> None:
    options = RerunOptions(
        max_arrow_samples=50, max_position_rows=100, max_strip_points=60, max_series_rows=40
    )
    path = tmp_path / "decimated.rrd"
    summary = save_rrd(results, path, options=options, progress=False)
    count = len(results.frames["wheelset_front"])
    decimation = summary.decimation["wheelset_front"]
    assert decimation.arrow_stride == math.ceil(count / 50)
    assert decimation.series_enveloped
    chunks = read_chunks(path)
    arrows = rows(chunks["/world/bodies/wheelset_front/frenet_frame"])
    assert arrows == len(range(0, count, decimation.arrow_stride)) <= 50
    assert rows(chunks["/world/bodies/wheelset_front/position"]) <= 100
    strip = column(chunks["static:/world/bodies/wheelset_front/trajectory"], "LineStrips3D:strips")
    assert len(strip[0][0]) <= 60
    phi = chunks["/series/wheelset_front/bank_deg/phi"]
    assert rows(phi) <= 40
    # The envelope keeps the extremes of the series.
    degrees = np.degrees(results.frames["wheelset_front"]["phi_rad"].to_numpy())
    assert np.nanmax(scalars(phi)) == pytest.approx(np.nanmax(degrees))
    assert np.nanmin(scalars(phi)) == pytest.approx(np.nanmin(degrees))
    # Said in the recording: the info document and the "frenet" property.
    info = column(chunks["static:/info"], "TextDocument:text")[0][0]
    assert "arrows every" in info
    assert f"| wheelset_front | {count} | {decimation.arrow_stride} |" in info
    properties = column(chunks["static:/__properties/frenet"], "arrow_stride")
    assert properties[0] == [decimation.arrow_stride] * 2


def test_without_track_or_mass_logs_what_exists(tmp_path: Path) -> None:
    results = seed_results(("solo",), track=False, mass=None, duration_s=4.0)
    path = tmp_path / "plain.rrd"
    summary = save_rrd(results, path, progress=False)
    chunks = read_chunks(path)
    logged = {key.removeprefix("static:") for key in chunks}
    assert "/world/track/centreline" not in logged
    assert "/world/bodies/solo/forces" not in logged  # no mass: no force arrows
    assert "/series/solo/bank_deg/phi" in logged
    assert not any(
        p.startswith(("/series/solo/centrifugal_N", "/series/solo/offset_lateral_mm"))
        for p in logged
    )
    assert "/series/solo/bank_deg/track_bank" not in summary.entity_paths
    # Without a track the distance timeline is the arc length s_m.
    phi = chunks["/series/solo/bank_deg/phi"]
    distance = np.array(column(phi, DISTANCE_TIMELINE))
    np.testing.assert_array_equal(distance, np.round(results.frames["solo"]["s_m"]))
    # One body: no comparison tab.
    assert all(view["origin"] != "/series" for view in views(read_blueprint(path)))


def test_save_into_missing_directory_is_a_usage_error(tmp_path: Path, results: Any) -> None:
    with pytest.raises(UsageError, match="does not exist"):
        save_rrd(results, tmp_path / "missing" / "run.rrd", progress=False)


def free_port() -> int:
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        return int(probe.getsockname()[1])


def test_stream_and_live_to_a_local_grpc_server(results: Any) -> None:
    # A gRPC server on the loopback stands in for a running viewer.
    server = rr.RecordingStream("frenet-test-viewer")
    url = server.serve_grpc(grpc_port=free_port())
    try:
        summary = stream_results(results, connect=url, progress=False)
        assert "/series/wheelset_front/bank_deg/phi" in summary.entity_paths
        with LiveLogger.open(connect=url) as live:
            assert live.log(0.0, {"wheelset": (0.0, 0.0, 0.0)}, force=True)
    finally:
        server.disconnect()
    with pytest.raises(UsageError, match="Rerun viewer at not-a-url"):
        stream_results(results, connect="not-a-url", progress=False)
    with pytest.raises(UsageError, match="either"):
        stream_results(results, progress=False)


def test_contact_channels_of_a_simulated_wheelset_are_plotted(tmp_path: Path) -> None:
    plain = seed_results(("wheelset_front", "bolster"), duration_s=4.0)
    count = len(plain.frames["wheelset_front"])
    flange = np.linspace(0.0, 8500.0, count)
    channels = {
        "flange_force_right_N": flange,
        "normal_force_right_N": np.full(count, 60e3),
        "derailment_quotient_right": flange / 60e3,
        "flange_force_left_N": np.zeros(count + 1),  # another length: left out
    }
    front = plain.bodies["wheelset_front"]
    trajectory = dataclasses.replace(front.trajectory, metadata={"channels": channels})
    bodies = {**plain.bodies, "wheelset_front": dataclasses.replace(front, trajectory=trajectory)}
    results = dataclasses.replace(plain, bodies=bodies)
    path = tmp_path / "contact.rrd"
    save_rrd(results, path, progress=False)
    chunks = read_chunks(path)
    np.testing.assert_allclose(
        scalars(chunks["/series/wheelset_front/flange_force_N/right"]), flange
    )
    quotient = scalars(chunks["/series/wheelset_front/y_over_q/right"])
    np.testing.assert_allclose(quotient, flange / 60e3)
    assert "/series/wheelset_front/flange_force_N/left" not in chunks
    assert not any(key.startswith("/series/bolster/flange_force_N") for key in chunks)
    # The contact plots are in the wheel contact tab, not in the body's tab.
    found = views(read_blueprint(path))
    contact = {view["name"] for view in found if view["origin"] == "/series"}
    assert {"Flange force Y_f (N)", "Wheel load Q, tread normal (N)", "Y/Q (1)"} <= contact
    assert not [view for view in found if view["origin"].endswith("/flange_force_N")]
