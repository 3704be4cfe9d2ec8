"""Rerun bridge bulk logging: .rrd files read back with the SDK's reader, and gRPC streams."""

from __future__ import annotations

import math
import socket
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import rerun as rr
from inspection_data import seed_results
from rerun.chunk import RrdReader
from rrd_chunks import column, read_chunks, rows, scalars

from frenet.errors import UsageError
from frenet.rerun_bridge import (
    DISTANCE_TIMELINE,
    TIME_TIMELINE,
    LiveLogger,
    RerunOptions,
    save_rrd,
    stream_results,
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
        "angles_deg/phi",
        "angles_deg/track_bank",
        "centrifugal_N/track",
        "gravity_N/track_plane",
        "balance_speed_mps/track",
        "angle_of_attack_deg/angle_of_attack",
        "offset_mm/lateral",
        "flange_force_N/left",
    ):
        assert rows(chunks[f"/series/wheelset_front/{name}"]) == count, name

    # Values: φ in degrees, centrifugal magnitudes, lateral offset in mm.
    phi = chunks["/series/wheelset_front/angles_deg/phi"]
    np.testing.assert_allclose(scalars(phi), np.degrees(front["phi_rad"]), rtol=1e-12)
    track_force = scalars(chunks["/series/wheelset_front/centrifugal_N/track"])
    np.testing.assert_allclose(track_force, np.abs(front["track_centrifugal_force_N"]), rtol=1e-12)
    lateral = scalars(chunks["/series/wheelset_front/offset_mm/lateral"])
    np.testing.assert_allclose(lateral, 1e3 * front["lateral_offset_m"], rtol=1e-12)

    # Timelines: the duration in ns and the chainage in mm.
    times = column(phi, TIME_TIMELINE)
    assert [t.value for t in times[:3]] == [round(x * 1e9) for x in front["time_s"][:3]]
    distance = np.array(column(phi, DISTANCE_TIMELINE))
    np.testing.assert_array_equal(distance, np.round(front["s_track_m"] * 1e3).astype(np.int64))

    # Blueprint: the 3D scene and one time series view per plot and body.
    views = {}
    for chunk in reader.stream(store=reader.blueprints()[0]):
        batch = chunk.to_record_batch()
        if "ViewBlueprint:space_origin" in batch.schema.names:
            origin = batch.column("ViewBlueprint:space_origin").to_pylist()[0][0]
            views[origin] = batch.column("ViewBlueprint:class_identifier").to_pylist()[0][0]
    assert views.pop("/world") == "3D"
    plots = {path.rsplit("/", 1)[0] for path in summary.entity_paths if path.startswith("/series")}
    assert set(views) == plots
    assert set(views.values()) == {"TimeSeries"}
    assert "/series/wheelset_rear/flange_force_N" in views

    # Series legend names are static.
    names = column(chunks["static:/series/wheelset_front/angles_deg/phi"], "SeriesLines:names")
    assert names == [["φ (Frenet bank)"]]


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

    front = results.frames["wheelset_front"]
    arrows = column(chunks["/world/bodies/wheelset_front/frenet_frame"], "Arrows3D:vectors")
    row = 200
    tangent = front[["tangent_x", "tangent_y", "tangent_z"]].to_numpy()[row]
    np.testing.assert_allclose(arrows[row][0], 3.0 * tangent, rtol=1e-6, atol=1e-6)
    lengths = np.linalg.norm(np.array(arrows[row]), axis=1)
    np.testing.assert_allclose(lengths, 3.0, rtol=1e-6)

    forces = column(chunks["/world/bodies/wheelset_front/forces"], "Arrows3D:vectors")
    centrifugal = front[["centrifugal_x_N", "centrifugal_y_N", "centrifugal_z_N"]].to_numpy()[row]
    np.testing.assert_allclose(forces[row][0], 2e-3 * centrifugal, rtol=1e-6, atol=1e-9)
    normal = front[["normal_x", "normal_y", "normal_z"]].to_numpy()[row]
    gravity = front["gravity_motion_plane_N"].to_numpy()[row]
    np.testing.assert_allclose(forces[row][1], 2e-3 * gravity * normal, rtol=1e-6, atol=1e-9)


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
    phi = chunks["/series/wheelset_front/angles_deg/phi"]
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
    assert "/series/solo/angles_deg/phi" in logged
    assert not any(
        p.startswith(("/series/solo/centrifugal_N", "/series/solo/offset_mm")) for p in logged
    )
    assert "/series/solo/angles_deg/track_bank" not in summary.entity_paths
    # Without a track the distance timeline is the arc length s_m.
    phi = chunks["/series/solo/angles_deg/phi"]
    distance = np.array(column(phi, DISTANCE_TIMELINE))
    np.testing.assert_array_equal(distance, np.round(results.frames["solo"]["s_m"] * 1e3))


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
        assert "/series/wheelset_front/angles_deg/phi" in summary.entity_paths
        with LiveLogger.open(connect=url) as live:
            assert live.log(0.0, {"wheelset": (0.0, 0.0, 0.0)}, force=True)
    finally:
        server.disconnect()
    with pytest.raises(UsageError, match="Rerun viewer at not-a-url"):
        stream_results(results, connect="not-a-url", progress=False)
    with pytest.raises(UsageError, match="either"):
        stream_results(results, progress=False)
