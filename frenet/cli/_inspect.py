"""The ``inspect`` verb: what an MCAP file or ROS bag holds."""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import Any

from frenet.cli._common import EXIT_OK

__all__ = ["add_inspect"]


def _run_inspect(args: argparse.Namespace) -> int:
    from ingest.inspect import format_inspection, inspect_path

    report = inspect_path(args.input)
    if args.json:
        print(json.dumps(report.as_dict(), indent=2, default=str))
    else:
        print(format_inspection(report))
    return EXIT_OK


def add_inspect(verbs: Any) -> None:
    """Add the ``inspect`` verb to the sub-parsers ``verbs``."""
    inspect = verbs.add_parser(
        "inspect",
        help="list the topics of an MCAP file or ROS bag",
        description="For each topic: message type, encoding, count, time span, rate and whether "
        "it can be read as a trajectory; also the metadata and attachments.",
        epilog="examples:\n  frenet inspect sample_data/wheelset_ros2.mcap\n"
        "  frenet inspect sample_data/wheelset_ros2_bag --json",
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    inspect.add_argument("input", type=Path, metavar="INPUT", help="MCAP file or ROS bag")
    inspect.add_argument("--json", action="store_true", help="print JSON instead of a table")
    inspect.set_defaults(run=_run_inspect)
