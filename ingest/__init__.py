"""Ingestors: load recorded motion from files into a :class:`frenet.trajectory.Recording`.

One front door, :func:`load`, picks a reader from a registry (:mod:`ingest.registry`)
keyed by file suffix (``"dir"`` for directories such as ROS 2 bags), by content
where several readers share a suffix, and by scheme for source texts such as
``"sim:wheelset"``. Readers live in their own modules and are imported only when
an input of their kind is opened, so ``import ingest`` stays light and heavy
optional packages load only when they are needed. :func:`register_reader` adds a
format.
"""

from __future__ import annotations

from ingest.registry import (
    READERS,
    ReaderEntry,
    ReaderFunction,
    entry_for,
    load,
    reader_for,
    register_reader,
)

__all__ = [
    "READERS",
    "ReaderEntry",
    "ReaderFunction",
    "entry_for",
    "load",
    "reader_for",
    "register_reader",
]
