"""MCAP with Foxglove schemas (protobuf and JSON), ROS 1 encoding and geodetic fixes."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from frenet.errors import DataError, DataWarning
from frenet.trajectory import Recording, Trajectory
from ingest.mcap import read_mcap
from ingest.writers import write_mcap_foxglove

START_NS = 1_650_000_000_000_000_000


def recording(n: int = 200) -> Recording:
    ns = np.arange(n, dtype=np.int64) * 20_000_000
    t = ns / 1e9
    position = np.column_stack([15.0 * t, 0.005 * np.sin(5.73 * t), np.zeros(n)])
    velocity = np.column_stack([np.full(n, 15.0), 0.005 * 5.73 * np.cos(5.73 * t), np.zeros(n)])
    yaw = 0.002 * np.cos(5.73 * t)
    orientation = np.column_stack([np.zeros(n), np.zeros(n), np.sin(yaw / 2), np.cos(yaw / 2)])
    wheelset = Trajectory(
        "wheelset",
        t,
        position,
        velocity=velocity,
        orientation=orientation,
        mass=1568.0,
        frame_id="world",
        start_ns=START_NS,
    )
    marker = Trajectory("marker", t, position + 3.0, frame_id="world", start_ns=START_NS)
    return Recording.of(wheelset, marker)


@pytest.mark.parametrize("encoding", ["protobuf", "json"])
def test_foxglove_round_trip_is_bit_identical(tmp_path: Path, encoding: str) -> None:
    rec = recording()
    path = write_mcap_foxglove(rec, tmp_path / "f.mcap", encoding=encoding)  # type: ignore[arg-type]
    back = read_mcap(path)
    assert back.names == ["wheelset", "marker"]
    for name in back.names:
        np.testing.assert_array_equal(back[name].position, rec[name].position)
        np.testing.assert_array_equal(back[name].t, rec[name].t)
        assert back[name].start_ns == START_NS
        assert back[name].metadata["encoding"] == encoding
    wheelset = back["wheelset"]
    assert wheelset.metadata["message_type"] == "foxglove/Odometry"
    assert back["marker"].metadata["message_type"] == "foxglove/PoseInFrame"
    assert wheelset.mass == 1568.0
    assert wheelset.velocity is not None
    np.testing.assert_allclose(wheelset.velocity, rec["wheelset"].velocity, atol=1e-13)
    assert back["marker"].orientation is None


def fox_time(target: Any, ns: int) -> None:
    target.seconds = ns // 10**9
    target.nanos = ns % 10**9


def test_foxglove_frame_transforms_and_poses_in_frame(mcap_files: Any) -> None:
    from foxglove_schemas_protobuf.FrameTransform_pb2 import FrameTransform
    from foxglove_schemas_protobuf.FrameTransforms_pb2 import FrameTransforms
    from foxglove_schemas_protobuf.PosesInFrame_pb2 import PosesInFrame

    messages: list[tuple[str, Any, int]] = []
    for i in range(8):
        ns = START_NS + i * 50_000_000
        many = FrameTransforms()
        for parent, child, x in (("world", "base", float(i)), ("base", "arm", 10.0 + i)):
            item = many.transforms.add()
            fox_time(item.timestamp, ns)
            item.parent_frame_id, item.child_frame_id = parent, child
            item.translation.x = x
            item.rotation.w = 1.0
        messages.append(("/tfs", many, ns))
        one = FrameTransform(parent_frame_id="world", child_frame_id="cam")
        fox_time(one.timestamp, ns)
        one.translation.y = 2.0 * i
        one.rotation.w = 1.0
        messages.append(("/cam_tf", one, ns))
        poses = PosesInFrame(frame_id="world")
        fox_time(poses.timestamp, ns)
        for k in range(3):
            pose = poses.poses.add()
            pose.position.z = 100.0 * k + i
            pose.orientation.w = 1.0
        messages.append(("/poses", poses, ns))
    path = mcap_files.protobuf("fox.mcap", messages)

    every = read_mcap(path)
    assert sorted(every.names) == ["arm", "base", "cam_tf", "poses:0", "poses:1", "poses:2"]
    np.testing.assert_array_equal(every["arm"].position[:, 0], 10.0 + np.arange(8))
    np.testing.assert_array_equal(every["cam_tf"].position[:, 1], 2.0 * np.arange(8))
    np.testing.assert_array_equal(every["poses:2"].position[:, 2], 200.0 + np.arange(8))
    assert every["arm"].frame_id == "base"

    picked = read_mcap(path, topics=["/tfs:world->base", "/poses:1"])
    assert picked.names == ["base", "poses:1"]
    np.testing.assert_array_equal(picked["poses:1"].position[:, 2], 100.0 + np.arange(8))
    with pytest.raises(DataError) as excinfo:
        read_mcap(path, topics=["/poses:5"])
    assert str(excinfo.value) == (
        f"{path}, topic /poses: /poses has no pose at index 5; messages hold up to 3 poses"
    )


def enu_reference(
    lat: np.ndarray, lon: np.ndarray, alt: np.ndarray, origin: tuple[float, float, float]
) -> np.ndarray:
    """WGS-84 geodetic -> ECEF -> local ENU, written out independently of pymap3d."""
    a, f = 6378137.0, 1 / 298.257223563
    e2 = f * (2 - f)

    def ecef(phi: np.ndarray, lam: np.ndarray, h: np.ndarray) -> np.ndarray:
        n = a / np.sqrt(1 - e2 * np.sin(phi) ** 2)
        return np.column_stack(
            [
                (n + h) * np.cos(phi) * np.cos(lam),
                (n + h) * np.cos(phi) * np.sin(lam),
                (n * (1 - e2) + h) * np.sin(phi),
            ]
        )

    phi0, lam0 = np.radians(origin[0]), np.radians(origin[1])
    d = ecef(np.radians(lat), np.radians(lon), alt) - ecef(
        np.array([phi0]), np.array([lam0]), np.array([origin[2]])
    )
    east = -np.sin(lam0) * d[:, 0] + np.cos(lam0) * d[:, 1]
    north = (
        -np.sin(phi0) * np.cos(lam0) * d[:, 0]
        - np.sin(phi0) * np.sin(lam0) * d[:, 1]
        + np.cos(phi0) * d[:, 2]
    )
    up = (
        np.cos(phi0) * np.cos(lam0) * d[:, 0]
        + np.cos(phi0) * np.sin(lam0) * d[:, 1]
        + np.sin(phi0) * d[:, 2]
    )
    return np.column_stack([east, north, up])


def test_location_fix_becomes_local_enu(mcap_files: Any) -> None:
    from foxglove_schemas_protobuf.LocationFix_pb2 import LocationFix

    n = 30
    lat = 45.0 + np.arange(n) * 1e-5  # about 1.1 m north per step
    lon = 9.0 + np.arange(n) * 2e-5
    alt = 120.0 + 0.1 * np.arange(n)
    messages: list[tuple[str, Any, int]] = []
    for i in range(n):
        fix = LocationFix(frame_id="gps", latitude=lat[i], longitude=lon[i], altitude=alt[i])
        fox_time(fix.timestamp, START_NS + i * 100_000_000)
        messages.append(("/fix", fix, START_NS + i * 100_000_000))
    path = mcap_files.protobuf("fix.mcap", messages)
    body = read_mcap(path)["fix"]
    np.testing.assert_allclose(
        body.position, enu_reference(lat, lon, alt, (lat[0], lon[0], alt[0])), atol=1e-6
    )
    assert body.frame_id == "enu"
    assert body.metadata["enu_origin"] == {
        "latitude_deg": 45.0,
        "longitude_deg": 9.0,
        "altitude_m": 120.0,
    }
    origin = (44.99, 9.0, 100.0)
    shifted = read_mcap(path, enu_origin=origin)["fix"]
    np.testing.assert_allclose(shifted.position, enu_reference(lat, lon, alt, origin), atol=1e-6)


def ros1_types() -> Any:
    from rosbags.typesys import Stores, get_typestore

    return get_typestore(Stores.ROS1_NOETIC)


def ros1_header(t: Any, ns: int, frame: str) -> Any:
    return t["std_msgs/msg/Header"](
        seq=0,
        stamp=t["builtin_interfaces/msg/Time"](sec=ns // 10**9, nanosec=ns % 10**9),
        frame_id=frame,
    )


@pytest.mark.parametrize("fast", [True, False])
def test_ros1_encoded_mcap_pose_and_navsat(mcap_files: Any, fast: bool) -> None:
    t = ros1_types().types
    n = 12
    lat = -33.0 + np.arange(n) * 3e-6
    messages = []
    for i in range(n):
        ns = START_NS + i * 10_000_000
        pose = t["geometry_msgs/msg/PoseStamped"](
            header=ros1_header(t, ns, "odom"),
            pose=t["geometry_msgs/msg/Pose"](
                position=t["geometry_msgs/msg/Point"](x=float(i), y=2.0, z=3.0),
                orientation=t["geometry_msgs/msg/Quaternion"](x=0.0, y=0.0, z=0.0, w=1.0),
            ),
        )
        messages.append(("/pose", "geometry_msgs/msg/PoseStamped", pose, ns))
        status = -1 if i == 4 else 0  # one sample without a fix
        fix = t["sensor_msgs/msg/NavSatFix"](
            header=ros1_header(t, ns, "gps"),
            status=t["sensor_msgs/msg/NavSatStatus"](status=status, service=1),
            latitude=lat[i],
            longitude=151.0,
            altitude=5.0,
            position_covariance=np.zeros(9),
            position_covariance_type=0,
        )
        messages.append(("/fix", "sensor_msgs/msg/NavSatFix", fix, ns))
    path = mcap_files.ros1("r1.mcap", messages)
    with pytest.warns(DataWarning, match="1 of 12 fixes have no fix or NaN coordinates"):
        recording = read_mcap(path, fast=fast)
    pose = recording["pose"]
    assert pose.metadata["encoding"] == "ros1"
    np.testing.assert_array_equal(pose.position[:, 0], np.arange(n, dtype=float))
    np.testing.assert_array_equal(pose.t, np.arange(n) * 10_000_000 / 1e9)
    fix = recording["fix"]
    assert len(fix) == n - 1
    keep = np.arange(n) != 4
    expected = enu_reference(
        lat[keep], np.full(n - 1, 151.0), np.full(n - 1, 5.0), (lat[0], 151.0, 5.0)
    )
    np.testing.assert_allclose(fix.position, expected, atol=1e-6)


def test_json_without_schema_and_bad_json(mcap_files: Any) -> None:
    schema = ("foxglove.PoseInFrame", "jsonschema", b"{}")
    messages = []
    for i in range(3):
        body = {
            "timestamp": {"sec": 1, "nsec": i},
            "frame_id": "w",
            "pose": {
                "position": {"x": i, "y": 0, "z": 0},
                "orientation": {"x": 0, "y": 0, "z": 0, "w": 1},
            },
        }
        messages.append(("/p", "json", schema, json.dumps(body).encode(), i))
    messages.append(("/p", "json", schema, b"{not json", 9))
    path = mcap_files.raw("j.mcap", messages)
    with pytest.raises(DataError) as excinfo:
        read_mcap(path)
    message = str(excinfo.value)
    assert message.startswith(f"{path}, topic /p: message 3 cannot be decoded (")
    assert "\n" not in message
