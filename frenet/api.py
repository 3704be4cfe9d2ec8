"""The library's front door, ``frenet.analyze``: a recording, a trajectory or a file path.

This module sits above the readers (:mod:`ingest`) and the analysis core
(:mod:`frenet.analysis`), which never imports a reader: a path is loaded here with
:func:`ingest.load` and then analysed.
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from pathlib import Path
from typing import TYPE_CHECKING, Any

from frenet.errors import UsageError
from frenet.trajectory import Recording, Trajectory

if TYPE_CHECKING:
    from frenet.analysis import Results

__all__ = ["analyze"]


def analyze(
    data: Recording | Trajectory | str | os.PathLike[str],
    *,
    read_options: Mapping[str, Any] | None = None,
    **options: Any,
) -> Results:
    """Analyse a recording, one trajectory, or a file (CSV, MCAP, ROS bag, ``sim:…``).

    Args:
        data: A :class:`~frenet.trajectory.Recording`, a :class:`~frenet.trajectory.Trajectory`,
            or the path of a recording that :func:`ingest.load` reads.
        read_options: Reader options for a path, such as ``{"topics": ["/odom"]}``.
        **options: Keyword options of :func:`frenet.analysis.analyze` (``mass``,
            ``smoothing``, ``track``…).

    Returns:
        The :class:`~frenet.analysis.Results`.

    Raises:
        DataError: If the file or the data is malformed.
        UsageError: If ``data`` is of another type, or an option is unknown.
    """
    from frenet.analysis import analyze as analyze_recording

    if isinstance(data, (str, os.PathLike)):
        import ingest

        source = data if isinstance(data, str) else Path(data)
        data = ingest.load(source, **dict(read_options or {}))
    elif read_options:
        raise UsageError("read_options apply to a path only, not to a recording")
    if not isinstance(data, (Recording, Trajectory)):
        raise UsageError(
            f"analyze() takes a Recording, a Trajectory or a file path, got "
            f"{type(data).__name__}; for plain arrays use frenet.analyze_arrays(t, position)"
        )
    return analyze_recording(data, **options)
