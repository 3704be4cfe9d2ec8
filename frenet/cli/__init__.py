"""The ``frenet`` command line (also ``python -m frenet``).

One module per verb (``analyze`` and ``compare``, ``simulate``, ``inspect``, ``track``),
each adding its sub-parser; this module builds the parser and maps the toolkit's errors
to exit statuses.

Exit status: 0 on success, 2 on a usage error, 1 on bad data (one line on stderr that
names the file, row, column or topic at fault; no traceback), 130 when interrupted.
"""

from __future__ import annotations

import argparse
import os
import sys
import warnings
from collections.abc import Sequence
from typing import TextIO

from frenet import __version__
from frenet.cli._analyze import add_analyze, add_compare
from frenet.cli._common import (
    EXIT_DATA,
    EXIT_OK,
    EXIT_USAGE,
    SMOOTHING_METHODS,
    UP_AXES,
    join_dashed_values,
)
from frenet.cli._inspect import add_inspect
from frenet.cli._simulate import add_simulate
from frenet.cli._track import add_track
from frenet.errors import FrenetError, UsageError

__all__ = ["EXIT_DATA", "EXIT_OK", "EXIT_USAGE", "SMOOTHING_METHODS", "build_parser", "main"]

EXIT_INTERRUPTED = 130


def build_parser() -> argparse.ArgumentParser:
    """Return the argument parser of the ``frenet`` command."""
    parser = argparse.ArgumentParser(
        prog="frenet",
        description="Frenet analysis of recorded motion trajectories.",
    )
    parser.add_argument("--version", action="version", version=f"frenet {__version__}")
    verbs = parser.add_subparsers(dest="verb", required=True, metavar="VERB")
    add_analyze(verbs)
    add_compare(verbs)
    add_simulate(verbs)
    add_inspect(verbs)
    add_track(verbs)
    return parser


def _show_warning(
    message: Warning | str,
    category: type[Warning],
    filename: str,
    lineno: int,
    file: TextIO | None = None,
    line: str | None = None,
) -> None:
    print(f"frenet: warning: {message}", file=sys.stderr)


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line and return the exit status.

    Args:
        argv: Arguments without the program name; ``sys.argv[1:]`` when None.
    """
    parser = build_parser()
    given = sys.argv[1:] if argv is None else argv
    args = parser.parse_args(join_dashed_values(given, {"--up": UP_AXES}))
    with warnings.catch_warnings():
        warnings.simplefilter("default")
        warnings.showwarning = _show_warning
        try:
            status: int = args.run(args)
        except UsageError as exc:
            print(f"frenet: error: {exc}", file=sys.stderr)
            return EXIT_USAGE
        except FrenetError as exc:  # DataError and the rest: bad data
            print(f"frenet: error: {exc}", file=sys.stderr)
            return EXIT_DATA
        except KeyboardInterrupt:
            print("frenet: interrupted", file=sys.stderr)
            return EXIT_INTERRUPTED
        except BrokenPipeError:  # output piped into a reader that stopped (| head)
            os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
            return EXIT_OK
        except OSError as exc:
            print(f"frenet: error: {exc.filename or ''}: {exc.strerror or exc}", file=sys.stderr)
            return EXIT_DATA
    return status
