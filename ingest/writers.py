"""Write a Recording as MCAP or as a ROS bag (for tests, sample data and the simulator).

* :func:`write_mcap`: MCAP with ROS 2 CDR messages (``nav_msgs/msg/Odometry`` or
  ``geometry_msgs/msg/PoseStamped``, and ``geometry_msgs/msg/AccelStamped`` where
  the acceleration is known), plus the frenet metadata record.
* :func:`write_mcap_foxglove`: MCAP with Foxglove ``PoseInFrame`` / ``Odometry``
  messages, protobuf or JSON encoded.
* :func:`write_ros2_bag`: a ROS 2 bag directory, MCAP or sqlite3 storage.
* :func:`write_ros1_bag`: a ROS 1 ``.bag`` file.
* CSV: :func:`ingest.csv.write_csv`.

Conventions of what is written, per body ``NAME``:

* topics ``/NAME/odom`` (Odometry), ``/NAME/pose`` (PoseStamped or PoseInFrame)
  and ``/NAME/accel`` (AccelStamped), unless ``topics`` names them;
* header ``frame_id`` the body's ``frame_id`` (default ``"world"``); Odometry
  ``child_frame_id`` ``NAME``;
* ``message="auto"`` writes Odometry when the body has a velocity, else a pose.
  The Odometry twist is the velocity rotated into the body frame,
  ``v_body = R(q)ᵀ v_world`` (identity when there is no orientation), which the
  readers rotate back;
* a pose without orientation gets the zero quaternion, which the readers read as
  "no orientation";
* stamps: header stamp and log time both ``start_ns + round(t · 1e9)`` ns.

Round trip: writing a Recording and reading it back gives bit-identical positions,
and bit-identical times wherever ``t`` is a whole number of nanoseconds divided
by 1e9 (as every reader produces). Body names and masses come back through the
frenet metadata (:mod:`ingest.metadata`).

MCAP files carry their CRCs: each chunk's, the data section's (in the data-end
record) and the summary's, so a reader can tell damage from a valid file.

Every writer writes to a temporary path next to the target and renames it into
place, so a failed write leaves no partial output.
"""

from __future__ import annotations

import json
import os
import shutil
import tempfile
from collections.abc import Iterator, Mapping
from contextlib import contextmanager
from pathlib import Path
from typing import Any, Literal

import numpy as np
from numpy.typing import NDArray

from frenet.errors import UsageError
from frenet.fileio import atomic_path
from frenet.trajectory import Recording, Trajectory
from ingest.cdr_fast import LAYOUTS, encode_bulk
from ingest.messages import rotate
from ingest.metadata import ATTACHMENT_NAME, BAG_TOPIC, RECORD_NAME, BodyInfo, FrenetMetadata
from ingest.metadata import to_record as metadata_record

__all__ = [
    "frenet_metadata_for",
    "write_mcap",
    "write_mcap_foxglove",
    "write_ros1_bag",
    "write_ros2_bag",
]

MessageChoice = Literal["auto", "odometry", "pose"]
MetadataPlace = Literal["record", "attachment", "both", "none"]
FloatArray = NDArray[np.float64]

_ROS2_TYPES = {
    "odometry": "nav_msgs/msg/Odometry",
    "pose": "geometry_msgs/msg/PoseStamped",
    "accel": "geometry_msgs/msg/AccelStamped",
}


# ---------------------------------------------------------------- shared helpers


@contextmanager
def _atomic_dir(path: Path) -> Iterator[Path]:
    """Yield a temporary directory path next to ``path``; move it onto ``path`` on success.

    Raises:
        UsageError: If the parent directory does not exist or ``path`` is a file.
    """
    if not path.parent.is_dir():
        raise UsageError(f"{path}: output directory {str(path.parent)!r} does not exist")
    if path.exists() and not path.is_dir():
        raise UsageError(f"{path}: is a file, not a bag directory")
    workdir = Path(tempfile.mkdtemp(prefix=f".{path.name}.", dir=path.parent))
    temporary = workdir / path.name
    try:
        yield temporary
        if path.is_dir():
            shutil.rmtree(path)
        os.replace(temporary, path)
    finally:
        shutil.rmtree(workdir, ignore_errors=True)


def _stamps(body: Trajectory) -> NDArray[np.int64]:
    """Absolute stamps in ns of a body's samples."""
    offsets: NDArray[np.int64] = np.round(body.t * 1e9).astype(np.int64)
    return np.asarray(offsets + body.start_ns, dtype=np.int64)


def _choice(body: Trajectory, message: MessageChoice) -> str:
    if message not in ("auto", "odometry", "pose"):
        raise UsageError(f"unknown message choice {message!r}; use 'auto', 'odometry' or 'pose'")
    if message == "auto":
        return "odometry" if body.velocity is not None else "pose"
    return message


def _topic(name: str, kind: str, topics: Mapping[str, str] | None) -> str:
    if kind != "accel" and topics and name in topics:
        return topics[name]
    suffix = {"odometry": "odom", "pose": "pose", "accel": "accel"}[kind]
    return f"/{name}/{suffix}"


def _orientation(body: Trajectory, *, identity: bool) -> FloatArray:
    if body.orientation is not None:
        return np.asarray(body.orientation)
    quaternions = np.zeros((len(body), 4))
    if identity:
        quaternions[:, 3] = 1.0
    return quaternions


def _body_velocity(body: Trajectory, orientation: FloatArray) -> FloatArray:
    """The world velocity rotated into the body frame, v_body = R(q)ᵀ v_world."""
    if body.velocity is None:
        return np.zeros((len(body), 3))
    if body.orientation is None:
        return np.asarray(body.velocity)
    return rotate(orientation, np.asarray(body.velocity), inverse=True)


def _doubles(body: Trajectory, kind: str) -> FloatArray:
    """The float64 run of each message of ``kind`` for ``body``, (N, layout.doubles)."""
    count = len(body)
    position = np.asarray(body.position)
    if kind == "pose":
        return np.hstack([position, _orientation(body, identity=False)])
    if kind == "odometry":
        orientation = _orientation(body, identity=True)
        return np.hstack(
            [
                position,
                orientation,
                np.zeros((count, 36)),
                _body_velocity(body, orientation),
                np.zeros((count, 3)),
                np.zeros((count, 36)),
            ]
        )
    assert body.acceleration is not None
    return np.hstack([np.asarray(body.acceleration), np.zeros((count, 3))])


def _track_dict(recording: Recording, track: Any) -> Mapping[str, Any] | None:
    value = track if track is not None else recording.track
    if value is None:
        value = recording.metadata.get("track")
    if value is None:
        return None
    if hasattr(value, "to_dict"):
        return dict(value.to_dict())
    if isinstance(value, Mapping):
        return dict(value)
    raise UsageError(f"track must be a Track or a dict, got {type(value).__name__}")


def frenet_metadata_for(
    recording: Recording, topics: Mapping[str, str], track: Any = None
) -> FrenetMetadata:
    """Return the frenet metadata document for a recording written on ``topics``.

    Args:
        recording: The recording (masses from its bodies, track from ``track``,
            ``recording.track`` or ``recording.metadata["track"]``).
        topics: Body name -> topic it is written on.
        track: A ``frenet.track.Track`` or its dict, overriding the recording's.
    """
    return FrenetMetadata(
        bodies={
            name: BodyInfo(topic=topics[name], mass_kg=body.mass)
            for name, body in recording.bodies.items()
        },
        track=_track_dict(recording, track),
    )


def _plan(
    recording: Recording,
    message: MessageChoice,
    topics: Mapping[str, str] | None,
    accel: bool,
) -> list[tuple[str, str, str, Trajectory]]:
    """(body name, kind, topic, body) of every stream to write."""
    streams = []
    for name, body in recording.bodies.items():
        kind = _choice(body, message)
        streams.append((name, kind, _topic(name, kind, topics), body))
        if accel and body.acceleration is not None:
            streams.append((name, "accel", _topic(name, "accel", topics), body))
    seen: set[str] = set()
    for _, _, topic, _ in streams:
        if topic in seen:
            raise UsageError(f"two streams would be written on topic {topic}")
        seen.add(topic)
    return streams


def _time_order(stamp_lists: list[NDArray[np.int64]]) -> tuple[NDArray[np.intp], NDArray[np.intp]]:
    """(stream index, row index) of every message, in log-time order (stable)."""
    streams = np.concatenate([np.full(len(s), i, dtype=np.intp) for i, s in enumerate(stamp_lists)])
    rows = np.concatenate([np.arange(len(s), dtype=np.intp) for s in stamp_lists])
    order = np.argsort(np.concatenate(stamp_lists), kind="stable")
    return streams[order], rows[order]


def _frame(body: Trajectory, frame_id: str | None) -> str:
    return frame_id or body.frame_id or "world"


def _messages(
    body: Trajectory, name: str, kind: str, frame_id: str | None, *, ros1: bool = False
) -> NDArray[np.uint8]:
    """Serialised messages of one stream, (N, size) uint8."""
    type_name = {
        "odometry": "nav_msgs/Odometry",
        "pose": "geometry_msgs/PoseStamped",
        "accel": "geometry_msgs/AccelStamped",
    }[kind]
    return encode_bulk(
        LAYOUTS[type_name],
        _stamps(body),
        _frame(body, frame_id),
        _doubles(body, kind),
        child_frame_id=name if kind == "odometry" else None,
        ros1=ros1,
    )


# ---------------------------------------------------------------- MCAP, ROS 2 CDR


def _compression(name: str) -> Any:
    from mcap.writer import CompressionType

    choices = {
        "zstd": CompressionType.ZSTD,
        "lz4": CompressionType.LZ4,
        "none": CompressionType.NONE,
    }
    if name not in choices:
        raise UsageError(f"unknown compression {name!r}; use one of {', '.join(choices)}")
    return choices[name]


def _write_metadata(writer: Any, metadata: FrenetMetadata, place: MetadataPlace) -> None:
    if place not in ("record", "attachment", "both", "none"):
        raise UsageError(f"unknown metadata place {place!r}")
    if place in ("record", "both"):
        writer.add_metadata(RECORD_NAME, metadata_record(metadata))
    if place in ("attachment", "both"):
        writer.add_attachment(
            create_time=0,
            log_time=0,
            name=ATTACHMENT_NAME,
            media_type="application/json",
            data=metadata.to_json().encode(),
        )


def write_mcap(
    recording: Recording,
    path: Path | str,
    *,
    message: MessageChoice = "auto",
    topics: Mapping[str, str] | None = None,
    frame_id: str | None = None,
    accel: bool = True,
    track: Any = None,
    metadata_in: MetadataPlace = "record",
    compression: str = "zstd",
    chunk_size: int = 1024 * 1024,
    summary: bool = True,
) -> Path:
    """Write a recording as MCAP with ROS 2 CDR messages.

    Args:
        recording: The recording.
        path: The ``.mcap`` file to write (replaced if it exists).
        message: ``"auto"``, ``"odometry"`` or ``"pose"`` (see the module docstring).
        topics: Body name -> topic of its pose/odometry messages.
        frame_id: Header frame id for every body (default each body's, or ``"world"``).
        accel: Also write AccelStamped for bodies with a recorded acceleration.
        track: Track (or its dict) for the metadata; default the recording's.
        metadata_in: Where the frenet metadata goes: ``"record"``, ``"attachment"``,
            ``"both"`` or ``"none"``.
        compression: ``"zstd"``, ``"lz4"`` or ``"none"``.
        chunk_size: Chunk size in bytes.
        summary: Write the summary section (False mimics a streamed file).

    Returns:
        The path written.

    Raises:
        UsageError: For an unknown option value or two streams on one topic.
    """
    from mcap.writer import IndexType, Writer
    from rosbags.typesys import Stores, get_typestore

    path = Path(path)
    streams = _plan(recording, message, topics, accel)
    store = get_typestore(Stores.ROS2_HUMBLE)
    blobs = [_messages(body, name, kind, frame_id) for name, kind, _, body in streams]
    stamp_lists = [_stamps(body) for _, _, _, body in streams]
    with atomic_path(path) as temporary, temporary.open("wb") as handle:
        options: dict[str, Any] = {}
        if not summary:
            options = {
                "index_types": IndexType.NONE,
                "repeat_channels": False,
                "repeat_schemas": False,
                "use_statistics": False,
                "use_summary_offsets": False,
            }
        writer = Writer(
            handle,
            chunk_size=chunk_size,
            compression=_compression(compression),
            enable_data_crcs=True,
            **options,
        )
        writer.start(profile="ros2", library="frenet-toolkit")
        schema_ids: dict[str, int] = {}
        channel_ids = []
        for _, kind, topic, _ in streams:
            type_name = _ROS2_TYPES[kind]
            if type_name not in schema_ids:
                text, _ = store.generate_msgdef(type_name, ros_version=2)
                schema_ids[type_name] = writer.register_schema(
                    name=type_name, encoding="ros2msg", data=text.encode()
                )
            channel_ids.append(
                writer.register_channel(
                    topic=topic, message_encoding="cdr", schema_id=schema_ids[type_name]
                )
            )
        for stream, row in zip(*_time_order(stamp_lists), strict=True):
            stamp = int(stamp_lists[stream][row])
            writer.add_message(
                channel_id=channel_ids[stream],
                log_time=stamp,
                publish_time=stamp,
                sequence=int(row),
                data=blobs[stream][row].tobytes(),
            )
        written = {name: topic for name, kind, topic, _ in streams if kind != "accel"}
        _write_metadata(
            writer,
            frenet_metadata_for(recording, written, track),
            metadata_in if summary or metadata_in != "none" else "none",
        )
        writer.finish()  # type: ignore[no-untyped-call]
    return path


# ---------------------------------------------------------------- MCAP, Foxglove


_JSON_SCHEMAS = {
    "foxglove.PoseInFrame": ["timestamp", "frame_id", "pose"],
    "foxglove.Odometry": [
        "timestamp",
        "frame_id",
        "body_frame_id",
        "pose",
        "linear_velocity",
        "angular_velocity",
    ],
}


def _json_schema(name: str) -> bytes:
    """A JSON Schema naming the fields of a Foxglove message (enough to identify it)."""
    time = {
        "type": "object",
        "properties": {"sec": {"type": "integer"}, "nsec": {"type": "integer"}},
    }
    vector = {"type": "object", "properties": {k: {"type": "number"} for k in "xyz"}}
    quaternion = {"type": "object", "properties": {k: {"type": "number"} for k in "xyzw"}}
    pose = {"type": "object", "properties": {"position": vector, "orientation": quaternion}}
    kinds = {
        "timestamp": time,
        "frame_id": {"type": "string"},
        "body_frame_id": {"type": "string"},
        "pose": pose,
        "linear_velocity": vector,
        "angular_velocity": vector,
    }
    document = {
        "title": name,
        "type": "object",
        "properties": {field: kinds[field] for field in _JSON_SCHEMAS[name]},
    }
    return json.dumps(document).encode()


def _fox_dict(
    body: Trajectory,
    name: str,
    kind: str,
    frame: str,
    row: int,
    stamp: int,
    orientation: FloatArray,
    velocity: FloatArray | None,
) -> dict[str, Any]:
    x, y, z = (float(v) for v in body.position[row])
    qx, qy, qz, qw = (float(v) for v in orientation[row])
    message: dict[str, Any] = {
        "timestamp": {"sec": stamp // 1_000_000_000, "nsec": stamp % 1_000_000_000},
        "frame_id": frame,
        "pose": {
            "position": {"x": x, "y": y, "z": z},
            "orientation": {"x": qx, "y": qy, "z": qz, "w": qw},
        },
    }
    if kind == "odometry":
        assert velocity is not None
        vx, vy, vz = (float(v) for v in velocity[row])
        message["body_frame_id"] = name
        message["linear_velocity"] = {"x": vx, "y": vy, "z": vz}
        message["angular_velocity"] = {"x": 0.0, "y": 0.0, "z": 0.0}
    return message


def _fox_protobuf(message: dict[str, Any], kind: str) -> Any:
    from foxglove_schemas_protobuf.Odometry_pb2 import Odometry
    from foxglove_schemas_protobuf.PoseInFrame_pb2 import PoseInFrame
    from google.protobuf import json_format  # type: ignore[import-untyped]

    stamp = message.pop("timestamp")
    target = Odometry() if kind == "odometry" else PoseInFrame()
    json_format.ParseDict(message, target)
    target.timestamp.seconds = stamp["sec"]
    target.timestamp.nanos = stamp["nsec"]
    return target


def write_mcap_foxglove(
    recording: Recording,
    path: Path | str,
    *,
    encoding: Literal["protobuf", "json"] = "protobuf",
    message: MessageChoice = "auto",
    topics: Mapping[str, str] | None = None,
    frame_id: str | None = None,
    track: Any = None,
    metadata_in: MetadataPlace = "record",
    compression: str = "zstd",
) -> Path:
    """Write a recording as MCAP with Foxglove ``PoseInFrame`` / ``Odometry`` messages.

    Args:
        recording: The recording.
        path: The ``.mcap`` file to write (replaced if it exists).
        encoding: ``"protobuf"`` (``foxglove-schemas-protobuf``) or ``"json"``.
        message: ``"auto"``, ``"odometry"`` or ``"pose"``.
        topics: Body name -> topic.
        frame_id: Frame id for every body (default each body's, or ``"world"``).
        track: Track (or its dict) for the metadata; default the recording's.
        metadata_in: Where the frenet metadata goes.
        compression: ``"zstd"``, ``"lz4"`` or ``"none"``.

    Returns:
        The path written.

    Raises:
        UsageError: For an unknown option value.
    """
    from mcap.writer import Writer

    if encoding not in ("protobuf", "json"):
        raise UsageError(f"unknown Foxglove encoding {encoding!r}; use 'protobuf' or 'json'")
    if encoding == "protobuf":
        from frenet.optional import require

        require("foxglove", where=str(path))
    path = Path(path)
    streams = _plan(recording, message, topics, accel=False)
    stamp_lists = [_stamps(body) for _, _, _, body in streams]
    orientations = [_orientation(body, identity=kind == "odometry") for _, kind, _, body in streams]
    velocities = [
        _body_velocity(body, q) if kind == "odometry" else None
        for (_, kind, _, body), q in zip(streams, orientations, strict=True)
    ]
    with atomic_path(path) as temporary, temporary.open("wb") as handle:
        writer = Writer(handle, compression=_compression(compression), enable_data_crcs=True)
        writer.start(profile="", library="frenet-toolkit")
        channel_ids = []
        for _, kind, topic, _ in streams:
            name = "foxglove.Odometry" if kind == "odometry" else "foxglove.PoseInFrame"
            if encoding == "json":
                schema_id = writer.register_schema(
                    name=name, encoding="jsonschema", data=_json_schema(name)
                )
            else:
                from mcap_protobuf.schema import build_file_descriptor_set

                sample = _fox_protobuf(
                    _fox_dict(streams[0][3], "", kind, "", 0, 0, orientations[0], velocities[0]),
                    kind,
                )
                schema_id = writer.register_schema(
                    name=name,
                    encoding="protobuf",
                    data=build_file_descriptor_set(type(sample)).SerializeToString(),
                )
            channel_ids.append(
                writer.register_channel(topic=topic, message_encoding=encoding, schema_id=schema_id)
            )
        for stream, row in zip(*_time_order(stamp_lists), strict=True):
            name, kind, _, body = streams[stream]
            stamp = int(stamp_lists[stream][row])
            content = _fox_dict(
                body,
                name,
                kind,
                _frame(body, frame_id),
                int(row),
                stamp,
                orientations[stream],
                velocities[stream],
            )
            data = (
                json.dumps(content).encode()
                if encoding == "json"
                else _fox_protobuf(content, kind).SerializeToString()
            )
            writer.add_message(
                channel_id=channel_ids[stream],
                log_time=stamp,
                publish_time=stamp,
                sequence=int(row),
                data=data,
            )
        written = {name: topic for name, _, topic, _ in streams}
        _write_metadata(writer, frenet_metadata_for(recording, written, track), metadata_in)
        writer.finish()  # type: ignore[no-untyped-call]
    return path


# ---------------------------------------------------------------- ROS bags


def write_ros2_bag(
    recording: Recording,
    path: Path | str,
    *,
    storage: Literal["sqlite3", "mcap"] = "sqlite3",
    message: MessageChoice = "auto",
    topics: Mapping[str, str] | None = None,
    frame_id: str | None = None,
    accel: bool = True,
    track: Any = None,
) -> Path:
    """Write a recording as a ROS 2 bag directory (rosbag2 version 9).

    The frenet metadata goes into ``custom_data["frenet"]`` of ``metadata.yaml``.

    Args:
        recording: The recording.
        path: The bag directory to create (replaced if it exists).
        storage: ``"sqlite3"`` or ``"mcap"``.
        message: ``"auto"``, ``"odometry"`` or ``"pose"``.
        topics: Body name -> topic.
        frame_id: Header frame id for every body.
        accel: Also write AccelStamped for bodies with a recorded acceleration.
        track: Track (or its dict) for the metadata; default the recording's.

    Returns:
        The bag directory.

    Raises:
        UsageError: For an unknown option value.
    """
    from rosbags.rosbag2 import StoragePlugin, Writer
    from rosbags.typesys import Stores, get_typestore

    plugins = {"sqlite3": StoragePlugin.SQLITE3, "mcap": StoragePlugin.MCAP}
    if storage not in plugins:
        raise UsageError(f"unknown rosbag2 storage {storage!r}; use 'sqlite3' or 'mcap'")
    path = Path(path)
    streams = _plan(recording, message, topics, accel)
    store = get_typestore(Stores.ROS2_HUMBLE)
    blobs = [_messages(body, name, kind, frame_id) for name, kind, _, body in streams]
    stamp_lists = [_stamps(body) for _, _, _, body in streams]
    written = {name: topic for name, kind, topic, _ in streams if kind != "accel"}
    with _atomic_dir(path) as temporary:
        writer = Writer(temporary, version=9, storage_plugin=plugins[storage])
        writer.set_custom_data("frenet", frenet_metadata_for(recording, written, track).to_json())
        with writer:
            connections = [
                writer.add_connection(topic, _ROS2_TYPES[kind], typestore=store)
                for _, kind, topic, _ in streams
            ]
            for stream, row in zip(*_time_order(stamp_lists), strict=True):
                writer.write(
                    connections[stream], int(stamp_lists[stream][row]), blobs[stream][row].tobytes()
                )
    return path


def write_ros1_bag(
    recording: Recording,
    path: Path | str,
    *,
    message: MessageChoice = "auto",
    topics: Mapping[str, str] | None = None,
    frame_id: str | None = None,
    accel: bool = True,
    track: Any = None,
) -> Path:
    """Write a recording as a ROS 1 bag (format 2.0, uncompressed).

    The frenet metadata is one ``std_msgs/String`` message on ``/frenet/metadata``.
    Stamps must not be before the Unix epoch (ROS 1 time is unsigned).

    Args:
        recording: The recording.
        path: The ``.bag`` file to write (replaced if it exists).
        message: ``"auto"``, ``"odometry"`` or ``"pose"``.
        topics: Body name -> topic.
        frame_id: Header frame id for every body.
        accel: Also write AccelStamped for bodies with a recorded acceleration.
        track: Track (or its dict) for the metadata; default the recording's.

    Returns:
        The path written.

    Raises:
        UsageError: For an unknown option value or a stamp before 1970.
    """
    from rosbags.rosbag1 import Writer
    from rosbags.typesys import Stores, get_typestore

    path = Path(path)
    streams = _plan(recording, message, topics, accel)
    stamp_lists = [_stamps(body) for _, _, _, body in streams]
    if any(len(s) and s.min() < 0 for s in stamp_lists):
        raise UsageError("ROS 1 bags cannot hold stamps before 1970 (start_ns < 0)")
    store = get_typestore(Stores.ROS1_NOETIC)
    blobs = [_messages(body, name, kind, frame_id, ros1=True) for name, kind, _, body in streams]
    written = {name: topic for name, kind, topic, _ in streams if kind != "accel"}
    document = frenet_metadata_for(recording, written, track).to_json()
    string_type = store.types["std_msgs/msg/String"]
    with atomic_path(path) as temporary, Writer(temporary) as writer:
        connections = [
            writer.add_connection(topic, _ROS2_TYPES[kind], typestore=store)
            for _, kind, topic, _ in streams
        ]
        meta = writer.add_connection(BAG_TOPIC, "std_msgs/msg/String", typestore=store)
        first = min((int(s[0]) for s in stamp_lists if len(s)), default=0)
        writer.write(
            meta,
            first,
            bytes(store.serialize_ros1(string_type(data=document), "std_msgs/msg/String")),
        )
        for stream, row in zip(*_time_order(stamp_lists), strict=True):
            writer.write(
                connections[stream], int(stamp_lists[stream][row]), blobs[stream][row].tobytes()
            )
    return path
