"""The reader registry: which reader opens which input.

Each :class:`ReaderEntry` names a reader, the inputs it claims (file suffixes,
``"dir"`` for directories, source schemes such as ``"sim:"``) and a lazy loader
that imports the reader's module only when an input of its kind is opened.
Several readers may claim one suffix; their content probes then pick one, and a
reader without a probe is the fallback for that suffix.

A new format is one call::

    def _load_tum() -> ReaderFunction:
        from ingest.tum import read_tum

        return read_tum

    register_reader("tum", _load_tum, suffixes=(".tum",))
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Protocol

from frenet.errors import DataError, UsageError
from frenet.trajectory import Recording
from ingest.sim import PREFIX as SIM_PREFIX

__all__ = [
    "DIRECTORY",
    "READERS",
    "ReaderEntry",
    "ReaderFunction",
    "entry_for",
    "load",
    "reader_for",
    "register_reader",
]

#: The suffix key of directories (ROS 2 bag directories, for example).
DIRECTORY = "dir"


class ReaderFunction(Protocol):
    """A function that reads one input (a file, directory or source text) into a Recording.

    Readers take their options as keywords and reject unknown ones with a UsageError.
    """

    def __call__(self, path: Path | str, **options: Any) -> Recording:
        """Read ``path``.

        Raises:
            DataError: If the input is malformed; the message names the file and place.
            UsageError: If an option is unknown or invalid.
        """
        ...


@dataclass(frozen=True)
class ReaderEntry:
    """One reader of the registry.

    Attributes:
        name: Short name (``"mcap"``); unique in the registry.
        load: Imports the reader's module and returns the reader; called only when
            an input of this kind is opened.
        suffixes: Lower-case file suffixes claimed (``".mcap"``), ``"dir"`` for
            directories.
        schemes: Prefixes of source texts claimed (``"sim:"``); such sources are
            passed to the reader as text, not as a path.
        probe: Content check for a path with a claimed suffix, for suffixes that
            several readers claim; it must return False (not raise) for a file of
            another format. None: no check, the reader is the suffix's fallback.
    """

    name: str
    load: Callable[[], ReaderFunction]
    suffixes: tuple[str, ...] = ()
    schemes: tuple[str, ...] = ()
    probe: Callable[[Path], bool] | None = None

    def __post_init__(self) -> None:
        if not self.name:
            raise UsageError("a reader needs a name")
        if not (self.suffixes or self.schemes):
            raise UsageError(f"reader {self.name!r}: claims no suffix and no scheme")
        for suffix in self.suffixes:
            if suffix != DIRECTORY and not (
                suffix.startswith(".") and len(suffix) > 1 and suffix == suffix.lower()
            ):
                raise UsageError(
                    f"reader {self.name!r}: suffix {suffix!r} is not a lower-case suffix "
                    f"such as '.csv' or {DIRECTORY!r}"
                )
        for scheme in self.schemes:
            if len(scheme) < 2 or not scheme.endswith(":"):
                raise UsageError(
                    f"reader {self.name!r}: scheme {scheme!r} does not end with ':' (e.g. 'sim:')"
                )

    def claims_source(self, source: str | Path) -> bool:
        """Whether ``source`` is a text starting with one of this reader's schemes."""
        return isinstance(source, str) and source.startswith(self.schemes)


def _load_csv() -> ReaderFunction:
    from ingest.csv import read_csv

    # read_csv takes a Path only.
    return lambda path, **options: read_csv(Path(path), **options)


def _load_mcap() -> ReaderFunction:
    from ingest.mcap import read_mcap

    return read_mcap


def _load_bag() -> ReaderFunction:
    from ingest.rosbag import read_bag

    return read_bag


def _load_sim() -> ReaderFunction:
    from ingest.sim import read_sim

    # read_sim names its first parameter source.
    return lambda path, **options: read_sim(path, **options)


def _lazy(module: str, function: str) -> Callable[[], Any]:
    """A loader that imports ``module`` and returns its ``function`` when first called."""

    def load() -> Any:
        from importlib import import_module

        return getattr(import_module(module), function)

    return load


def _lazy_probe(module: str, function: str) -> Callable[[Path], bool]:
    """A content probe that imports its module only when a file is probed."""
    load = _lazy(module, function)
    return lambda path: bool(load()(path))


#: The registered readers by name, in registration order (the order probes run in).
READERS: dict[str, ReaderEntry] = {
    entry.name: entry
    for entry in (
        ReaderEntry("csv", _load_csv, suffixes=(".csv", ".txt")),
        ReaderEntry("mcap", _load_mcap, suffixes=(".mcap",)),
        ReaderEntry("rosbag", _load_bag, suffixes=(".bag", ".db3", DIRECTORY)),
        ReaderEntry("sim", _load_sim, schemes=(SIM_PREFIX,)),
        ReaderEntry("tum", _lazy("ingest.tum", "read_tum"), suffixes=(".tum",)),
        ReaderEntry(
            "tum-text",
            _lazy("ingest.tum", "read_tum"),
            suffixes=(".txt",),
            probe=_lazy_probe("ingest.tum", "looks_like_tum"),
        ),
        ReaderEntry(
            "kitti",
            _lazy("ingest.kitti", "read_kitti"),
            suffixes=(".txt",),
            probe=_lazy_probe("ingest.kitti", "looks_like_kitti"),
        ),
        ReaderEntry(
            "euroc",
            _lazy("ingest.euroc", "read_euroc"),
            suffixes=(".csv",),
            probe=_lazy_probe("ingest.euroc", "looks_like_euroc"),
        ),
        ReaderEntry("gpx", _lazy("ingest.gnss", "read_gpx"), suffixes=(".gpx",)),
        ReaderEntry("nmea", _lazy("ingest.gnss", "read_nmea"), suffixes=(".nmea",)),
        ReaderEntry(
            "nmea-text",
            _lazy("ingest.gnss", "read_nmea"),
            suffixes=(".txt", ".log"),
            probe=_lazy_probe("ingest.gnss", "looks_like_nmea"),
        ),
    )
}


def register_reader(
    name: str,
    load: Callable[[], ReaderFunction],
    *,
    suffixes: Sequence[str] = (),
    schemes: Sequence[str] = (),
    probe: Callable[[Path], bool] | None = None,
    replace: bool = False,
) -> ReaderEntry:
    """Add a reader to :data:`READERS`.

    Args:
        name: Short unique name of the reader.
        load: Imports the reader's module and returns the reader function.
        suffixes: File suffixes it reads (``".tum"``; case-insensitive) and
            ``"dir"`` for directories.
        schemes: Source prefixes it reads (``"sim:"``).
        probe: Content check, for a suffix other readers claim too (see
            :class:`ReaderEntry`).
        replace: Replace a reader of the same name (keeping its place) instead of
            failing.

    Returns:
        The new entry.

    Raises:
        UsageError: If the name is taken (and ``replace`` is False), a scheme is
            another reader's, or a suffix or scheme is malformed.
    """
    entry = ReaderEntry(
        name,
        load,
        suffixes=tuple(s if s == DIRECTORY else s.lower() for s in suffixes),
        schemes=tuple(schemes),
        probe=probe,
    )
    if name in READERS and not replace:
        raise UsageError(f"a reader named {name!r} is registered already")
    for other in READERS.values():
        taken = set(other.schemes) & set(entry.schemes)
        if other.name != name and taken:
            raise UsageError(
                f"reader {name!r}: scheme {sorted(taken)[0]!r} belongs to reader {other.name!r}"
            )
    READERS[name] = entry
    return entry


def _known() -> str:
    """The claimed suffixes, then the schemes, for error messages."""
    suffixes = sorted({s for entry in READERS.values() for s in entry.suffixes})
    schemes = sorted({s for entry in READERS.values() for s in entry.schemes})
    return ", ".join([*suffixes, *schemes])


def entry_for(source: str | Path) -> ReaderEntry:
    """Return the registry entry that reads ``source``.

    A text starting with a registered scheme goes to that scheme's reader. Otherwise
    ``source`` is a path, keyed by its lower-case suffix (``"dir"`` for a
    directory): among the readers claiming that key, the first whose probe accepts
    the path, else the first without a probe.

    Args:
        source: A file or directory, or a source text such as ``"sim:wheelset"``.

    Raises:
        DataError: If the path does not exist, or its content fits none of the
            readers of its suffix.
        UsageError: If no reader handles this kind of input.
    """
    for entry in READERS.values():
        if entry.claims_source(source):
            return entry
    path = Path(source)
    if not path.exists():
        raise DataError(f"{path}: no such file or directory")
    key = DIRECTORY if path.is_dir() else path.suffix.lower()
    candidates = [entry for entry in READERS.values() if key in entry.suffixes]
    if not candidates:
        raise UsageError(f"{path}: no reader for {key!r} inputs (known: {_known()})")
    for entry in candidates:
        if entry.probe is not None and entry.probe(path):
            return entry
    for entry in candidates:
        if entry.probe is None:
            return entry
    names = ", ".join(entry.name for entry in candidates)
    raise DataError(f"{path}: the content fits none of the readers for {key!r} inputs ({names})")


def reader_for(source: str | Path) -> ReaderFunction:
    """Return the reader function for ``source`` (see :func:`entry_for`), imported.

    Raises:
        DataError: If the path does not exist or fits none of its suffix's readers.
        UsageError: If no reader handles this kind of input.
    """
    return entry_for(source).load()


def load(source: str | Path, **options: Any) -> Recording:
    """Load a recording from a file, a directory or a source text.

    Args:
        source: The input (CSV, MCAP, ROS bag...), or a simulator source such as
            ``"sim:wheelset?speed=15"`` (see :mod:`ingest.sim`).
        **options: Reader options, for example ``topics=[...]`` or ``time_unit="ms"``;
            see each reader's documentation.

    Returns:
        The recording, with ``metadata["source"]`` set to the input. A track carried
        in the file (``metadata["track"]``, see :mod:`ingest.metadata`) becomes
        ``Recording.track``.

    Raises:
        DataError: If the input is malformed.
        UsageError: If no reader handles the input or an option is unknown.
    """
    entry = entry_for(source)
    target = source if entry.claims_source(source) else Path(source)
    recording = entry.load()(target, **options)
    carried = recording.metadata.get("track")
    if recording.track is None and carried is not None:
        from frenet.track import track_from_dict

        recording = recording.replace(track=track_from_dict(carried, source=f"{target}: track"))
    return recording
