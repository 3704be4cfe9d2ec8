"""An on-disk cache of numpy arrays for results that are slow to compute (contact tables).

Entries live in the user's cache directory: ``$FRENET_CACHE`` if set, else
``$XDG_CACHE_HOME/frenet`` (an absolute ``XDG_CACHE_HOME``), else ``~/.cache/frenet``.
Each entry is one ``.npz`` file named by its key:

* written atomically (a temporary file in the same folder, then :func:`os.replace`), so
  concurrent writers of one key leave one complete entry and readers never see a part;
* read with ``allow_pickle=False``: a hostile file cannot run code, it can only fail to
  load. Callers check what they read (format, key, shapes) and rebuild on any doubt.

The cache is an optimisation only: a folder that cannot be created or written is skipped.
"""

from __future__ import annotations

import contextlib
import os
import tempfile
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

__all__ = ["cache_dir", "load_entry", "store_entry"]


def cache_dir() -> Path:
    """Return the cache directory (module docstring); it may not exist yet."""
    override = os.environ.get("FRENET_CACHE")
    if override:
        return Path(override).expanduser()
    xdg = os.environ.get("XDG_CACHE_HOME")
    if xdg and Path(xdg).is_absolute():
        return Path(xdg) / "frenet"
    return Path.home() / ".cache" / "frenet"


def _entry_path(kind: str, key: str) -> Path:
    return cache_dir() / kind / f"{key}.npz"


def load_entry(kind: str, key: str) -> dict[str, NDArray[np.generic]] | None:
    """Return the arrays of entry ``key`` in folder ``kind``, or None if absent or unreadable.

    Args:
        kind: Sub-folder of the cache directory, e.g. ``"contact-tables"``.
        key: File name stem (a hex digest).
    """
    try:
        with np.load(_entry_path(kind, key), allow_pickle=False) as archive:
            return {name: archive[name] for name in archive.files}
    except Exception:  # absent, truncated, foreign or hostile: not trusted
        return None


def store_entry(kind: str, key: str, arrays: dict[str, NDArray[np.generic]]) -> bool:
    """Write entry ``key`` atomically; return False if the cache cannot be written.

    Args:
        kind: Sub-folder of the cache directory.
        key: File name stem (a hex digest).
        arrays: Name to array; no object arrays (they would need pickle).
    """
    if any(array.dtype.hasobject for array in arrays.values()):
        return False
    path = _entry_path(kind, key)
    temporary: str | None = None
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        descriptor, temporary = tempfile.mkstemp(dir=path.parent, prefix=f".{key}.", suffix=".tmp")
        with os.fdopen(descriptor, "wb") as handle:
            payload: dict[str, Any] = arrays  # savez's keywords are array names
            np.savez(handle, **payload)
            handle.flush()
            os.fsync(handle.fileno())
        os.replace(temporary, path)
    except (OSError, ValueError):
        if temporary is not None:
            with contextlib.suppress(OSError):
                os.unlink(temporary)
        return False
    return True
