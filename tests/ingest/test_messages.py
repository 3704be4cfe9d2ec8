"""Message conversion: type names, selectors, rotation, ENU, columns and assembly."""

from __future__ import annotations

import json
from types import SimpleNamespace
from typing import Any

import numpy as np
import pytest

from frenet.errors import DataError, DataWarning, UsageError
from ingest.cdr_fast import Columns
from ingest.messages import (
    TopicInfo,
    assemble_recording,
    attach_acceleration,
    build_trajectory,
    extract_columns,
    geodetic_to_enu,
    normalize_type,
    parse_selector,
    rotate,
    select_time,
)


@pytest.mark.parametrize(
    ("raw", "normal"),
    [
        ("geometry_msgs/msg/PoseStamped", "geometry_msgs/PoseStamped"),
        ("geometry_msgs/PoseStamped", "geometry_msgs/PoseStamped"),
        ("foxglove.PoseInFrame", "foxglove/PoseInFrame"),
        ("foxglove_msgs/msg/FrameTransform", "foxglove/FrameTransform"),
        ("foxglove_msgs/LocationFix", "foxglove/LocationFix"),
        ("nav_msgs::msg::Odometry", "nav_msgs/Odometry"),
        ("Thing", "Thing"),
    ],
)
def test_normalize_type(raw: str, normal: str) -> None:
    assert normalize_type(raw) == normal


def test_parse_selector() -> None:
    assert parse_selector("/pose") == ("/pose", None)
    assert parse_selector("/tf:odom->base_link") == ("/tf", ("odom", "base_link"))
    assert parse_selector("/poses:3") == ("/poses", 3)
    for bad in ("/tf:odom", "/tf:->base", "/poses:-1", "/x:"):
        with pytest.raises(UsageError, match="bad topic selector"):
            parse_selector(bad)


def test_rotate_matches_scipy_both_ways() -> None:
    from scipy.spatial.transform import Rotation

    rng = np.random.default_rng(4)
    q = rng.normal(size=(50, 4)) * 3.0  # not normalised on purpose
    v = rng.normal(size=(50, 3))
    reference = Rotation.from_quat(q)
    np.testing.assert_allclose(rotate(q, v), reference.apply(v), atol=1e-12)
    np.testing.assert_allclose(rotate(q, v, inverse=True), reference.inv().apply(v), atol=1e-12)


def test_geodetic_to_enu_known_distances() -> None:
    # On the equator at sea level, 1e-3 degree of longitude is a * 1e-3 * pi / 180 east;
    # straight up 100 m is 100 m up.
    origin = (0.0, 0.0, 0.0)
    geodetic = np.array([[0.0, 1e-3, 0.0], [0.0, 0.0, 100.0]])
    enu = geodetic_to_enu(geodetic, origin)
    east = 6378137.0 * np.radians(1e-3)
    # The surface falls away below the local horizontal by about east² / (2 a).
    np.testing.assert_allclose(enu[0], [east, 0.0, -(east**2) / (2 * 6378137.0)], atol=1e-6)
    np.testing.assert_allclose(enu[1], [0.0, 0.0, 100.0], atol=1e-9)


def ns(**fields: Any) -> SimpleNamespace:
    return SimpleNamespace(**fields)


def ros_pose_stamped(stamp: int, x: float, frame: str = "map") -> SimpleNamespace:
    return ns(
        header=ns(stamp=ns(sec=stamp // 10**9, nanosec=stamp % 10**9), frame_id=frame),
        pose=ns(position=ns(x=x, y=0.0, z=0.0), orientation=ns(x=0.0, y=0.0, z=0.0, w=1.0)),
    )


def test_extract_columns_reads_attribute_messages() -> None:
    messages = [(i, ros_pose_stamped(10**9 + i, float(i))) for i in range(4)]
    columns = extract_columns("geometry_msgs/msg/PoseStamped", messages, where="w")
    np.testing.assert_array_equal(columns.stamp_ns, 10**9 + np.arange(4))
    np.testing.assert_array_equal(columns.values["position"][:, 0], np.arange(4.0))
    assert columns.frames == ("map",)
    assert columns.child is None


def test_extract_columns_json_namespaces_with_foxglove_time() -> None:
    text = json.dumps(
        {
            "timestamp": {"sec": 2, "nsec": 5},
            "frame_id": "w",
            "pose": {
                "position": {"x": 1, "y": 2, "z": 3},
                "orientation": {"x": 0, "y": 0, "z": 0, "w": 1},
            },
        }
    )
    message = json.loads(text, object_hook=lambda d: SimpleNamespace(**d))
    columns = extract_columns("foxglove.PoseInFrame", [(0, message)], where="w")
    assert columns.stamp_ns.tolist() == [2_000_000_005]
    np.testing.assert_array_equal(columns.values["position"], [[1.0, 2.0, 3.0]])


def test_extract_columns_names_the_bad_message() -> None:
    good = ros_pose_stamped(1, 0.0)
    bad = ns(header=good.header)
    with pytest.raises(DataError) as excinfo:
        extract_columns("geometry_msgs/msg/PoseStamped", [(0, good), (1, bad)], where="f, /p")
    assert str(excinfo.value) == (
        "f, /p: message 1 is not a valid geometry_msgs/msg/PoseStamped "
        "('types.SimpleNamespace' object has no attribute 'pose')"
    )


def columns(
    stamps: list[int],
    x: list[float],
    frame: str = "map",
    extra: dict[str, np.ndarray] | None = None,
    child: str | None = None,
) -> Columns:
    n = len(stamps)
    values = {"position": np.column_stack([x, np.zeros(n), np.zeros(n)])}
    values.update(extra or {})
    return Columns(
        stamp_ns=np.array(stamps, dtype=np.int64),
        log_ns=np.arange(n, dtype=np.int64) * 1000 + 5,
        message=np.arange(n, dtype=np.int64),
        frames=(frame,),
        frame=np.zeros(n, dtype=np.intp),
        children=(child,) if child else (),
        child=np.zeros(n, dtype=np.intp) if child else None,
        values=values,
    )


def test_all_zero_header_stamps_fall_back_to_log_time() -> None:
    cols = columns([0, 0, 0], [0.0, 1.0, 2.0])
    with pytest.warns(DataWarning, match="every header stamp is zero; using the log time"):
        stamps = select_time(cols, "header", "f, /p")
    np.testing.assert_array_equal(stamps, [5, 1005, 2005])


def test_orientation_zero_in_some_messages_fails() -> None:
    quaternions = np.array([[0.0, 0, 0, 1], [0.0, 0, 0, 0], [0.0, 0, 0, 1]])
    cols = columns([1, 2, 3], [0.0, 1.0, 2.0], extra={"orientation": quaternions})
    with pytest.raises(DataError) as excinfo:
        build_trajectory(
            "b",
            cols,
            type_name="geometry_msgs/PoseStamped",
            time="header",
            where="f, /p",
            metadata={},
        )
    assert str(excinfo.value) == (
        "f, /p: 1 orientation quaternions are zero (first in message 1) while others are set"
    )


def pose_trajectory(stamps: list[int], orientation: np.ndarray | None = None) -> Any:
    extra = {} if orientation is None else {"orientation": orientation}
    trajectory, ordered = build_trajectory(
        "b",
        columns(stamps, [float(s) for s in stamps], extra=extra, child="base"),
        type_name="geometry_msgs/PoseStamped",
        time="header",
        where="f, /p",
        metadata={"child_frame_id": "base"},
    )
    return trajectory, ordered


def test_acceleration_interpolated_between_stamps() -> None:
    trajectory, stamps = pose_trajectory([10, 20, 30])
    accel = columns([10, 30], [1.0, 3.0])
    accel.values["linear"] = accel.values.pop("position")
    with pytest.warns(DataWarning, match="1 of 3 samples of 'b' have no acceleration"):
        result = attach_acceleration(trajectory, stamps, accel, time="header", where="f, /a")
    np.testing.assert_allclose(result.acceleration[:, 0], [1.0, 2.0, 3.0])


def test_acceleration_in_body_frame_is_rotated() -> None:
    yaw = np.pi / 2
    q = np.tile([0.0, 0.0, np.sin(yaw / 2), np.cos(yaw / 2)], (2, 1))
    trajectory, stamps = pose_trajectory([10, 20], q)
    accel = columns([10, 20], [1.0, 1.0], frame="base")
    accel.values["linear"] = accel.values.pop("position")
    result = attach_acceleration(trajectory, stamps, accel, time="header", where="f, /a")
    np.testing.assert_allclose(result.acceleration, [[0.0, 1.0, 0.0]] * 2, atol=1e-15)


def test_acceleration_in_another_frame_or_short_span_fails() -> None:
    trajectory, stamps = pose_trajectory([10, 20, 30])
    accel = columns([10, 20, 30], [1.0, 1.0, 1.0], frame="imu")
    accel.values["linear"] = accel.values.pop("position")
    with pytest.raises(DataError) as excinfo:
        attach_acceleration(trajectory, stamps, accel, time="header", where="f, /a")
    assert str(excinfo.value) == (
        "f, /a: acceleration is in frame 'imu', but the paired trajectory 'b' is in 'map' "
        "with body frame 'base'"
    )
    short = columns([10, 25], [1.0, 1.0])
    short.values["linear"] = short.values.pop("position")
    with pytest.raises(DataError, match="does not span the paired trajectory 'b'"):
        attach_acceleration(trajectory, stamps, short, time="header", where="f, /a")


def catalog() -> dict[str, TopicInfo]:
    return {
        "/a/pose": TopicInfo("/a/pose", "geometry_msgs/msg/PoseStamped", "cdr", 3),
        "/b/pose": TopicInfo("/b/pose", "geometry_msgs/msg/PoseStamped", "cdr", 3),
        "/imu/accel": TopicInfo("/imu/accel", "geometry_msgs/msg/AccelStamped", "cdr", 3),
    }


def loader(topic: str) -> Columns:
    base = {"/a/pose": 0.0, "/b/pose": 10.0, "/imu/accel": 0.5}[topic]
    cols = columns([10, 20, 30], [base, base + 1, base + 2])
    if topic.endswith("accel"):
        cols.values["linear"] = cols.values.pop("position")
    return cols


def test_accel_pairing_rules() -> None:
    # Two bodies, no shared namespace: the accel topic found by default is ignored.
    with pytest.warns(DataWarning, match="acceleration pairs with no pose topic and is ignored"):
        recording = assemble_recording(catalog(), loader, where="f")
    assert all(body.acceleration is None for body in recording)
    # Asked for with a single body: pairs with it.
    single = assemble_recording(catalog(), loader, where="f", topics=["/b/pose", "/imu/accel"])
    assert single["b/pose"].acceleration is not None
    # Asked for with two bodies and no rule: an error listing the bodies.
    with pytest.raises(DataError) as excinfo:
        assemble_recording(
            catalog(), loader, where="f", topics=["/a/pose", "/b/pose", "/imu/accel"]
        )
    assert str(excinfo.value) == (
        "f, topic /imu/accel: acceleration pairs with no pose topic; bodies read: "
        "a/pose (/a/pose), b/pose (/b/pose)"
    )
    # An explicit pair.
    paired = assemble_recording(catalog(), loader, where="f", accel_pairs={"/imu/accel": "/a/pose"})
    np.testing.assert_array_equal(paired["a/pose"].acceleration[:, 0], [0.5, 1.5, 2.5])
    assert paired["b/pose"].acceleration is None


def test_assemble_rejects_unknown_time_source() -> None:
    with pytest.raises(UsageError, match="unknown time source 'gps'"):
        assemble_recording(catalog(), loader, where="f", time="gps")  # type: ignore[arg-type]


def test_zero_stamp_is_kept_as_simulation_time_start() -> None:
    cols = columns([0, 10, 20], [0.0, 1.0, 2.0])
    np.testing.assert_array_equal(select_time(cols, "header", "f, /p"), [0, 10, 20])


def test_rotate_gives_nan_for_zero_and_non_finite_quaternions() -> None:
    from scipy.spatial.transform import Rotation

    q = np.array([[0.0, 0.0, 1.0, 1.0], [0.0, 0.0, 0.0, 0.0], [np.nan, 0, 0, 1], [np.inf, 0, 0, 1]])
    v = np.tile([1.0, 2.0, 3.0], (4, 1))
    for inverse in (False, True):
        rotated = rotate(q, v, inverse=inverse)
        reference = Rotation.from_quat(q[:1])
        expected = (reference.inv() if inverse else reference).apply(v[:1])
        np.testing.assert_allclose(rotated[:1], expected, atol=1e-12)
        assert np.isnan(rotated[1:]).all()


def test_rotate_reads_read_only_arrays() -> None:
    yaw = np.pi / 2
    q = np.tile([0.0, 0.0, np.sin(yaw / 2), np.cos(yaw / 2)], (3, 1))
    v = np.tile([1.0, 0.0, 0.0], (3, 1))
    q.setflags(write=False)
    v.setflags(write=False)
    np.testing.assert_allclose(rotate(q, v), np.tile([0.0, 1.0, 0.0], (3, 1)), atol=1e-15)


def test_single_zero_header_stamp_is_kept() -> None:
    np.testing.assert_array_equal(select_time(columns([0], [0.0]), "header", "f, /p"), [0])


def test_short_bodies_are_skipped_beside_long_ones_unless_asked_for() -> None:
    pose = "geometry_msgs/msg/PoseStamped"
    catalog = {
        "/long": TopicInfo("/long", pose, "cdr", 10),
        "/short": TopicInfo("/short", pose, "cdr", 3),
    }

    def load(topic: str) -> Columns:
        n = 10 if topic == "/long" else 3
        return columns(list(range(10, 10 * n + 1, 10)), [float(i) for i in range(n)])

    with pytest.warns(DataWarning) as caught:
        recording = assemble_recording(catalog, load, where="f")
    assert recording.names == ["long"]
    assert [str(w.message) for w in caught] == [
        "f, topic /short: skipped, cannot make a trajectory: "
        "only 3 samples, fewer than the 7 a trajectory needs"
    ]
    asked = assemble_recording(catalog, load, where="f", topics=["/long", "/short"])
    assert asked.names == ["long", "short"]


def test_repeated_stamps_are_counted_once() -> None:
    pose = "geometry_msgs/msg/PoseStamped"
    catalog = {
        "/long": TopicInfo("/long", pose, "cdr", 10),
        "/repeats": TopicInfo("/repeats", pose, "cdr", 8),
    }

    def load(topic: str) -> Columns:
        if topic == "/long":
            return columns(list(range(10, 101, 10)), [float(i) for i in range(10)])
        return columns([10, 20] * 4, [0.0, 1.0] * 4)  # two samples, each sent four times

    with pytest.warns(DataWarning) as caught:
        recording = assemble_recording(catalog, load, where="f")
    assert recording.names == ["long"]
    assert str(caught[-1].message) == (
        "f, topic /repeats: skipped, cannot make a trajectory: "
        "only 2 samples after dropping repeated stamps, fewer than the 7 a trajectory needs"
    )
