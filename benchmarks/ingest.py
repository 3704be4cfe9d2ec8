"""Ingest benchmark: how fast do PoseStamped and Odometry topics become arrays?

Writes a file of N messages per message type and format and reports messages
per second. Formats (``--formats``):

* ``mcap``: MCAP, ROS 2 CDR, zstd chunks of 1 MiB (mcap's writer);
* ``ros1``, ``ros1-lz4``: ROS 1 bag, chunks of 1 MiB uncompressed or lz4
  (rosbags' writer);
* ``sqlite``: ROS 2 bag directory with sqlite3 storage (rosbags' writer).

Methods:

* ``fast``: the bulk path, topic -> columns (MCAP: ingest.mcap's chunk layer;
  ROS 1: ingest.bag_bulk's chunk and index layer; sqlite: one query per topic),
  with vectorised CDR / ROS 1 parsing; for bags, opening the bag included
* ``fast+traj``: the full reader (``read_mcap``, ``read_bag``: time
  regularisation, Trajectory)
* ``rosbags``: rosbags raw iteration plus ``deserialize`` per message
* ``mcap-ros2``: mcap's reader with the mcap-ros2 decoder (MCAP only)
* ``mcap-raw``: mcap ``iter_messages`` without decoding (MCAP only)
* ``rosbags-raw``: rosbags raw iteration without decoding (the floor)

and the peak Python heap of the fast path (tracemalloc) against the topic's
payload. Each method runs ``--repeat`` times (default 1); the best time counts and
the spread (slowest / fastest wall time) says how noisy the runs were. The CPU
time of this process is printed beside the wall time: on a machine shared with
other work it is the steadier of the two.

Usage::

    python benchmarks/ingest.py --quick              # 20 k messages, a few seconds
    python -m benchmarks.ingest --quick              # the same
    python benchmarks/ingest.py 200000 1000000       # the issue's sizes
    python benchmarks/ingest.py 200000 --types pose --skip mcap-ros2
    python benchmarks/ingest.py 200000 --formats ros1 ros1-lz4 sqlite --repeat 3
"""

from __future__ import annotations

import argparse
import gc
import shutil
import sys
import tempfile
import time
import tracemalloc
from collections.abc import Callable
from functools import partial
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

# Run as a script, this file's folder comes first on sys.path and its name would
# hide the ingest package.
_HERE = Path(__file__).resolve().parent
sys.path[:] = [p for p in sys.path if Path(p or ".").resolve() != _HERE]

from ingest.cdr_fast import LAYOUTS, encode_bulk  # noqa: E402
from ingest.mcap import McapFile, read_mcap, topic_columns  # noqa: E402
from ingest.rosbag import BagSource, read_bag  # noqa: E402

TYPES = {
    "pose": ("geometry_msgs/msg/PoseStamped", "geometry_msgs/PoseStamped", "/pose", None),
    "odom": ("nav_msgs/msg/Odometry", "nav_msgs/Odometry", "/odom", "base_link"),
}
METHODS = ["fast", "fast+traj", "rosbags", "mcap-ros2", "mcap-raw", "rosbags-raw"]
FORMATS = ["mcap", "ros1", "ros1-lz4", "sqlite"]
BAG_METHODS = ["fast", "fast+traj", "rosbags", "rosbags-raw"]


def _messages(kind: str, count: int, *, ros1: bool = False) -> tuple[NDArray[np.int64], Any]:
    """The log times (ns) and serialised rows of ``count`` messages of ``kind``."""
    _, name, _, child = TYPES[kind]
    layout = LAYOUTS[name]
    stamps = 1_700_000_000_000_000_000 + np.arange(count, dtype=np.int64) * 5_000_000
    doubles = np.random.default_rng(0).normal(size=(count, layout.doubles))
    if kind == "odom":
        doubles[:, 7:43] = 0.0  # covariances unset, as most publishers leave them
        doubles[:, 49:] = 0.0
    return stamps, encode_bulk(layout, stamps, "map", doubles, child_frame_id=child, ros1=ros1)


def write_file(path: Path, kind: str, count: int) -> int:
    """Write ``count`` messages of ``kind`` to an MCAP file; return the payload size in bytes."""
    from mcap.writer import Writer
    from rosbags.typesys import Stores, get_typestore

    ros_name, _, topic, _ = TYPES[kind]
    stamps, rows = _messages(kind, count)
    text, _ = get_typestore(Stores.ROS2_HUMBLE).generate_msgdef(ros_name, ros_version=2)
    with path.open("wb") as handle:
        writer = Writer(handle)
        writer.start(profile="ros2", library="frenet-benchmark")
        schema = writer.register_schema(name=ros_name, encoding="ros2msg", data=text.encode())
        channel = writer.register_channel(topic=topic, message_encoding="cdr", schema_id=schema)
        for stamp, row in zip(stamps.tolist(), rows, strict=True):
            writer.add_message(
                channel_id=channel, log_time=stamp, publish_time=stamp, data=row.tobytes()
            )
        writer.finish()
    return int(rows.size)


def write_bag(path: Path, fmt: str, kind: str, count: int) -> int:
    """Write ``count`` messages of ``kind`` to a bag with rosbags' writers; return the payload.

    Args:
        path: A ``.bag`` file (``ros1``, ``ros1-lz4``) or a bag directory (``sqlite``).
        fmt: ``ros1``, ``ros1-lz4`` or ``sqlite``.
        kind: A key of :data:`TYPES`.
        count: Number of messages.
    """
    from rosbags.typesys import Stores, get_typestore

    ros_name, _, topic, _ = TYPES[kind]
    ros1 = fmt != "sqlite"
    stamps, rows = _messages(kind, count, ros1=ros1)
    writer: Any
    if ros1:
        from rosbags.rosbag1 import Writer as Ros1Writer

        store = get_typestore(Stores.ROS1_NOETIC)
        writer = Ros1Writer(path)
        if fmt == "ros1-lz4":
            writer.set_compression(Ros1Writer.CompressionFormat.LZ4)
    else:
        from rosbags.rosbag2 import Writer as Ros2Writer

        store = get_typestore(Stores.ROS2_HUMBLE)
        writer = Ros2Writer(path, version=9)
    with writer:
        connection = writer.add_connection(topic, ros_name, typestore=store)
        for stamp, row in zip(stamps.tolist(), rows, strict=True):
            writer.write(connection, stamp, row.tobytes())
    return int(rows.size)


def run_fast(path: Path, topic: str) -> int:
    with McapFile.open(path) as source:
        return len(topic_columns(source, topic))


def run_read(path: Path, topic: str) -> int:
    return len(read_mcap(path, topics=[topic]).bodies[topic.strip("/")])


def run_bag_fast(path: Path, topic: str) -> int:
    with BagSource(path) as source:
        return len(source.columns(topic))


def run_bag_read(path: Path, topic: str) -> int:
    return len(read_bag(path, topics=[topic]).bodies[topic.strip("/")])


def run_rosbags(path: Path, topic: str, *, decode: bool = True) -> int:
    from rosbags.highlevel import AnyReader

    count = 0
    with AnyReader([path]) as reader:
        connections = [c for c in reader.connections if c.topic == topic]
        for connection, _, raw in reader.messages(connections=connections):
            if decode:
                reader.deserialize(raw, connection.msgtype)
            count += 1
    return count


def run_mcap_ros2(path: Path, topic: str) -> int:
    from mcap.reader import make_reader
    from mcap_ros2.decoder import DecoderFactory

    count = 0
    with path.open("rb") as handle:
        reader = make_reader(handle, decoder_factories=[DecoderFactory()])
        for _ in reader.iter_decoded_messages(topics=[topic]):
            count += 1
    return count


def run_mcap_raw(path: Path, topic: str) -> int:
    from mcap.reader import make_reader

    count = 0
    with path.open("rb") as handle:
        for _ in make_reader(handle).iter_messages(topics=[topic]):
            count += 1
    return count


RUNNERS: dict[str, Callable[[Path, str], int]] = {
    "fast": run_fast,
    "fast+traj": run_read,
    "rosbags": run_rosbags,
    "mcap-ros2": run_mcap_ros2,
    "mcap-raw": run_mcap_raw,
    "rosbags-raw": lambda path, topic: run_rosbags(path, topic, decode=False),
}
BAG_RUNNERS: dict[str, Callable[[Path, str], int]] = {
    **RUNNERS,
    "fast": run_bag_fast,
    "fast+traj": run_bag_read,
}


def timed(function: Callable[[], int]) -> tuple[float, float, int]:
    """Run ``function``; return its wall time and CPU time (this process) in s, and its count."""
    gc.collect()
    start, cpu = time.perf_counter(), time.process_time()
    count = function()
    return time.perf_counter() - start, time.process_time() - cpu, count


def peak_heap(function: Callable[[], int]) -> int:
    gc.collect()
    tracemalloc.start()
    function()
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    return peak


def bench(
    path: Path, fmt: str, topic: str, size: int, payload: int, args: argparse.Namespace
) -> None:
    """Time every method on one file and print the rates, the ratio and the peak heaps."""
    bag = fmt != "mcap"
    runners = BAG_RUNNERS if bag else RUNNERS
    methods = BAG_METHODS if bag else METHODS
    on_disk = (
        sum(p.stat().st_size for p in path.rglob("*")) if path.is_dir() else path.stat().st_size
    )
    print(
        f"\n{fmt} {topic}: {size} messages, payload {payload / 1e6:.1f} MB, "
        f"on disk {on_disk / 1e6:.1f} MB"
    )
    runners["fast+traj"](path, topic)  # warm up: first imports and page cache
    rates: dict[str, float] = {}
    cpu_rates: dict[str, float] = {}
    for method in methods:
        if method in args.skip:
            continue
        times, cpus = [], []
        for _ in range(args.repeat):
            seconds, cpu, count = timed(partial(runners[method], path, topic))
            assert count == size, (method, count)
            times.append(seconds)
            cpus.append(cpu)
        rates[method] = size / min(times)
        cpu_rates[method] = size / min(cpus)
        spread = f"  spread {max(times) / min(times):.2f}" if len(times) > 1 else ""
        print(
            f"  {method:12s} {min(times):8.3f} s  {rates[method]:12,.0f} msg/s  "
            f"cpu {min(cpus):7.3f} s{spread}"
        )
    if "fast" in rates and "rosbags" in rates:
        print(
            f"  fast / rosbags deserialize: {rates['fast'] / rates['rosbags']:.1f}x "
            f"(cpu time: {cpu_rates['fast'] / cpu_rates['rosbags']:.1f}x)"
        )
    heap = peak_heap(partial(runners["fast"], path, topic))
    print(f"  fast path peak heap {heap / 1e6:.1f} MB = {heap / payload:.2f}x payload")
    heap = peak_heap(partial(runners["fast+traj"], path, topic))
    print(f"  full reader peak heap {heap / 1e6:.1f} MB = {heap / payload:.2f}x payload")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("sizes", nargs="*", type=int, help="messages per file")
    parser.add_argument("--quick", action="store_true", help="one small file (20 k messages)")
    parser.add_argument("--types", nargs="+", choices=sorted(TYPES), default=sorted(TYPES))
    parser.add_argument("--formats", nargs="+", choices=FORMATS, default=FORMATS)
    parser.add_argument("--skip", nargs="+", choices=METHODS, default=[])
    parser.add_argument("--repeat", type=int, default=1, help="runs per method (best counts)")
    args = parser.parse_args()
    sizes = args.sizes or ([20_000] if args.quick else [200_000])
    with tempfile.TemporaryDirectory() as folder:
        for fmt in args.formats:
            for kind in args.types:
                topic = TYPES[kind][2]
                for size in sizes:
                    if fmt == "mcap":
                        path = Path(folder) / f"{kind}_{size}.mcap"
                        payload = write_file(path, kind, size)
                    else:
                        suffix = "" if fmt == "sqlite" else ".bag"
                        path = Path(folder) / f"{kind}_{size}_{fmt}{suffix}"
                        payload = write_bag(path, fmt, kind, size)
                    bench(path, fmt, topic, size, payload, args)
                    if path.is_dir():
                        shutil.rmtree(path)
                    else:
                        path.unlink()


if __name__ == "__main__":
    main()
