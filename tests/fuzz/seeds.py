"""The inputs the fuzzer starts from: the bundled samples and the project's writers' output.

:func:`build_corpus` writes a small recording (two bodies, 2 s at 50 Hz, on a 170 m track
with a spiral and a curve) with every writer and option that changes the file's layout
(MCAP compression, chunking, metadata place, no summary; ROS 1 plain and compressed
chunks; ROS 2 sqlite3 and MCAP storage), and adds the bundled samples, track files of
each kind and simulator parameter files. Each :class:`Seed` says which file to mutate
(inside a bag directory, one member) and which commands read it.
"""

from __future__ import annotations

import shutil
from collections.abc import Callable, Iterable
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from frenet.sim.session import write_params
from frenet.track import MeasuredTrack, Section, Track, get_track, save_track
from frenet.trajectory import Recording, Trajectory
from ingest.csv import write_csv
from ingest.writers import write_mcap, write_mcap_foxglove, write_ros1_bag, write_ros2_bag

REPO = Path(__file__).resolve().parents[2]
SAMPLES = REPO / "sample_data"

#: Commands (argv templates) per kind of input; ``{input}`` is the mutant, ``{csv}`` the
#: small recording of :func:`recording` as CSV and ``{track}`` its track, both written next
#: to the input, and ``{samples}`` the folder of the bundled samples.
RECORDING_COMMANDS = (
    ("analyze", "{input}", "-q"),
    ("inspect", "{input}"),
    ("inspect", "{input}", "--json"),
)
TRACK_COMMANDS = (
    ("track", "{input}", "-q"),
    ("track", "{input}"),
    ("analyze", "{csv}", "-q", "--track", "{input}"),
)


@dataclass(frozen=True)
class Seed:
    """One input to mutate.

    Attributes:
        format: Row of the outcome table (``"mcap"``, ``"ros1"``, ``"ros2-sqlite"``,
            ``"ros2-mcap"``, ``"ros2-yaml"``, ``"csv"``, ``"track"``, ``"params"``).
        name: Short name, e.g. ``"writer-lz4"`` or ``"sample"``.
        path: The file, or the bag directory.
        member: Inside a bag directory, the file that is mutated; None for a file.
        kind: Key of :data:`fuzz.mutate.OPERATORS` for the mutated file.
        commands: Argv templates that read the input.
    """

    format: str
    name: str
    path: Path
    member: str | None
    kind: str
    commands: tuple[tuple[str, ...], ...]

    @property
    def target(self) -> Path:
        """The file the mutations change."""
        return self.path / self.member if self.member else self.path


def _track() -> Track:
    return Track(
        [
            Section("tangent", 30.0),
            Section("spiral", 40.0, "left", radius_m=300.0, superelevation_m=0.1),
            Section("curve", 100.0, "left", radius_m=300.0, superelevation_m=0.1),
        ],
        name="fuzz-170m",
    )


def recording() -> Recording:
    """Two bodies at 15 m/s on the seed track.

    One has velocity, acceleration and orientation (written as Odometry), one positions
    only (PoseStamped); 101 samples each, 2 s.
    """
    track = _track()
    t = np.arange(101) / 50.0
    state = track.evaluate(15.0 * t + 5.0)
    sway = 0.004 * np.sin(2 * np.pi * 0.9 * t)
    car = state.position + 0.5 * state.up + sway[:, None] * state.lateral
    velocity = np.gradient(car, t, axis=0)
    yaw = state.heading_rad
    orientation = np.column_stack([0 * yaw, 0 * yaw, np.sin(yaw / 2), np.cos(yaw / 2)])
    bodies = [
        Trajectory(
            "car",
            t,
            car,
            velocity=velocity,
            acceleration=np.gradient(velocity, t, axis=0),
            orientation=orientation,
            mass=20_000.0,
            frame_id="world",
            start_ns=1_700_000_000_000_000_000,
        ),
        Trajectory(
            "bogie",
            t,
            state.position + 0.45 * state.up,
            mass=1568.0,
            frame_id="world",
            start_ns=1_700_000_000_000_000_000,
        ),
    ]
    return Recording.of(*bodies, track=track)


def write_motion_track(path: Path) -> Path:
    """Write the track of :func:`recording` as a track file; return it."""
    save_track(_track(), path)
    return path


def write_motion_csv(path: Path) -> Path:
    """Write :func:`recording` as CSV (positions and masses: one set of columns); return it."""
    rec = recording()
    car = replace(rec.bodies["car"], velocity=None, acceleration=None, orientation=None)
    write_csv(Recording.of(car, rec.bodies["bogie"]), path)
    return path


def _recompress_ros1(source: Path, target: Path, compression: str) -> Path:
    """Write the ROS 1 bag ``source`` again with ``"lz4"`` or ``"bz2"`` chunks."""
    from rosbags.rosbag1 import Reader, Writer

    writer = Writer(target)
    writer.set_compression(Writer.CompressionFormat[compression.upper()])
    with Reader(source) as reader, writer:
        connections = {
            connection.id: writer.add_connection(
                connection.topic,
                connection.msgtype,
                msgdef=connection.msgdef.data,
                md5sum=connection.digest,
            )
            for connection in reader.connections
        }
        for connection, stamp, data in reader.messages():
            writer.write(connections[connection.id], stamp, data)
    return target


def _centreline_csv(path: Path) -> Path:
    state = _track().evaluate(np.arange(0.0, 170.0, 5.0))
    rows = ["s_m,x_m,y_m,z_m,cant_m"]
    rows += [
        f"{float(s)!r},{float(x)!r},{float(y)!r},{float(z)!r},{float(h)!r}"
        for s, (x, y, z), h in zip(state.s_m, state.position, state.superelevation_m, strict=True)
    ]
    path.write_text("\n".join(rows) + "\n")
    return path


def _csv_commands(track: str) -> tuple[tuple[str, ...], ...]:
    """Read a CSV alone, and with the track it was recorded on."""
    return (("analyze", "{input}", "-q"), ("analyze", "{input}", "-q", "--track", str(track)))


def _params(preset: str, path: Path) -> Path:
    return write_params(preset, path, sets=["duration_s=0.3"])


def build_corpus(folder: Path, *, samples: bool = True) -> list[Seed]:
    """Write the writer seeds into ``folder`` and return every seed.

    Args:
        folder: An empty directory for the written files.
        samples: Also start from the bundled samples (larger, slower to read).

    Returns:
        The seeds, in a fixed order.
    """
    rec = recording()
    seeds: list[Seed] = []

    def add(
        fmt: str,
        name: str,
        path: Path,
        member: str | None,
        kind: str,
        commands: Iterable[tuple[str, ...]],
    ) -> None:
        seeds.append(Seed(fmt, name, path, member, kind, tuple(commands)))

    mcap_writers: list[tuple[str, Callable[[Path], Path]]] = [
        ("writer-zstd", lambda p: write_mcap(rec, p)),
        ("writer-lz4", lambda p: write_mcap(rec, p, compression="lz4", chunk_size=2048)),
        (
            "writer-plain",
            lambda p: write_mcap(rec, p, compression="none", chunk_size=8192, metadata_in="both"),
        ),
        ("writer-stream", lambda p: write_mcap(rec, p, summary=False, metadata_in="attachment")),
        (
            "writer-foxglove",
            lambda p: write_mcap_foxglove(rec, p, encoding="json", compression="none"),
        ),
    ]
    for name, write in mcap_writers:
        add("mcap", name, write(folder / f"{name}.mcap"), None, "mcap", RECORDING_COMMANDS)
    ros1 = write_ros1_bag(rec, folder / "writer.bag")
    add("ros1", "writer", ros1, None, "ros1", RECORDING_COMMANDS)
    for compression in ("lz4", "bz2"):
        path = _recompress_ros1(ros1, folder / f"writer-{compression}.bag", compression)
        add("ros1", f"writer-{compression}", path, None, "ros1", RECORDING_COMMANDS)
    for storage, suffix in (("sqlite3", "db3"), ("mcap", "mcap")):
        bag = write_ros2_bag(rec, folder / f"writer-{storage}", storage=storage)
        (member,) = (p.name for p in bag.iterdir() if p.suffix == f".{suffix}")
        fmt = "ros2-sqlite" if storage == "sqlite3" else "ros2-mcap"
        add(
            fmt,
            "writer",
            bag,
            member,
            "sqlite" if storage == "sqlite3" else "mcap",
            RECORDING_COMMANDS,
        )
        add("ros2-yaml", f"writer-{storage}", bag, "metadata.yaml", "yaml", RECORDING_COMMANDS)
    track = _track()
    save_track(track, folder / "track.yaml")
    csv = write_motion_csv(folder / "writer.csv")
    add("csv", "writer", csv, None, "csv", _csv_commands("{track}"))

    save_track(track, folder / "track.json")
    save_track(get_track("seed-300m"), folder / "seed-300m.yaml")
    state = track.evaluate(np.arange(0.0, 170.0, 10.0))
    measured = MeasuredTrack(state.position, name="measured")
    save_track(measured, folder / "measured.json")
    for name in ("track.yaml", "track.json", "seed-300m.yaml", "measured.json"):
        path = folder / name
        add("track", name, path, None, path.suffix[1:], TRACK_COMMANDS)
    add(
        "track",
        "centreline",
        _centreline_csv(folder / "centreline.csv"),
        None,
        "csv",
        TRACK_COMMANDS,
    )

    for preset, suffix in (("wheelset", "yaml"), ("wheelset", "json"), ("three-piece", "json")):
        path = _params(preset, folder / f"{preset}.{suffix}")
        command = ("simulate", preset, "-q", "--params", "{input}")
        add("params", f"{preset}-{suffix}", path, None, suffix, [command])

    if samples:
        add("mcap", "sample", SAMPLES / "wheelset_ros2.mcap", None, "mcap", RECORDING_COMMANDS)
        add("ros1", "sample", SAMPLES / "wheelset_ros1.bag", None, "ros1", RECORDING_COMMANDS)
        bag = SAMPLES / "wheelset_ros2_bag"
        add("ros2-sqlite", "sample", bag, "wheelset_ros2_bag.db3", "sqlite", RECORDING_COMMANDS)
        add("ros2-yaml", "sample", bag, "metadata.yaml", "yaml", RECORDING_COMMANDS)
        track_file = SAMPLES / "wheelset_ros_track.json"
        sample_track = "{samples}/wheelset_ros_track.json"
        for name, on in (("wheelset_ros.csv", sample_track), ("wheelset_hunting.csv", "seed-300m")):
            add("csv", f"sample-{name[9:12]}", SAMPLES / name, None, "csv", _csv_commands(on))
        add("track", "sample", track_file, None, "json", TRACK_COMMANDS)
    return seeds


def materialise(seed: Seed, mutant: bytes, case: Path, emptied: Iterable[str] = ()) -> Path:
    """Lay out a mutant in the empty directory ``case``; return the input path to pass.

    A bag directory is copied with its mutated member replaced and the ``emptied`` members
    cut to nothing; a file keeps its name.
    """
    target = case / seed.path.name
    if seed.member is None:
        target.write_bytes(mutant)
    else:
        shutil.copytree(seed.path, target)
        (target / seed.member).write_bytes(mutant)
        for name in emptied:
            (target / name).write_bytes(b"")
    return target
