"""The contact tables' disk cache: keys, atomic entries, refusal of bad entries, speed."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from frenet.sim import simulate
from frenet.sim.cache import cache_dir, load_entry, store_entry
from frenet.sim.contact import COLUMN_ORDER, ContactTables, build_tables
from frenet.sim.profiles import apta120_wheel, arema140_rail

# Small tables (21 shifts) keep the builds short.
_OPTIONS = {"y_max_m": 0.001}

# One process: build (or load) the small tables, time it, report what it got.
_SCRIPT = """
import json, time
import scipy.integrate, scipy.interpolate, scipy.optimize  # imports out of the timing
from frenet.sim.contact import build_tables
from frenet.sim.profiles import apta120_wheel, arema140_rail
wheel, rail = apta120_wheel(), arema140_rail()
start = time.perf_counter()
tables = build_tables(wheel, rail, y_max_m=0.001)
summary = tables.summary()
seconds = time.perf_counter() - start
print(json.dumps({"seconds": seconds, "roll": tables.values["roll"].tolist(), "summary": summary}))
"""


@pytest.fixture
def cache(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    """A fresh cache directory (FRENET_CACHE) for one test."""
    folder = tmp_path / "cache"
    monkeypatch.setenv("FRENET_CACHE", str(folder))
    return folder


def _build(*, cache: bool = True) -> ContactTables:
    return build_tables(apta120_wheel(), arema140_rail(), cache=cache, **_OPTIONS)


def _entries(folder: Path) -> list[Path]:
    return sorted((folder / "contact-tables").iterdir())


def _same(first: ContactTables, second: ContactTables) -> None:
    assert np.array_equal(first.y_m, second.y_m)
    for name in COLUMN_ORDER:
        assert np.array_equal(first.values[name], second.values[name]), name
    assert first.summary() == second.summary()
    assert first.flangeway_clearance_m == second.flangeway_clearance_m
    ys = np.linspace(-0.001, 0.001, 57)
    for a, b in zip(first.evaluator()(ys), second.evaluator()(ys), strict=True):
        assert np.array_equal(a, b)


def _run(folder: Path) -> subprocess.Popen[str]:
    env = {**os.environ, "FRENET_CACHE": str(folder)}
    return subprocess.Popen(
        [sys.executable, "-c", _SCRIPT], env=env, stdout=subprocess.PIPE, text=True
    )


def _report(process: subprocess.Popen[str]) -> dict[str, object]:
    out, _ = process.communicate(timeout=300)
    assert process.returncode == 0
    report: dict[str, object] = json.loads(out)
    return report


def test_cache_directory_follows_frenet_cache_then_xdg_then_home(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setenv("FRENET_CACHE", str(tmp_path / "moved"))
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "xdg"))
    assert cache_dir() == tmp_path / "moved"
    monkeypatch.delenv("FRENET_CACHE")
    assert cache_dir() == tmp_path / "xdg" / "frenet"
    monkeypatch.setenv("XDG_CACHE_HOME", "relative/ignored")
    monkeypatch.setenv("HOME", str(tmp_path / "home"))
    assert cache_dir() == tmp_path / "home" / ".cache" / "frenet"


def test_tables_are_stored_under_frenet_cache_and_identical_when_loaded(cache: Path) -> None:
    built = _build()
    (entry,) = _entries(cache)
    assert entry.suffix == ".npz"
    assert len(entry.stem) == 64
    stamp = entry.stat().st_mtime_ns
    loaded = _build()
    assert entry.stat().st_mtime_ns == stamp  # read, not rewritten
    _same(built, loaded)
    _same(_build(cache=False), loaded)


def test_key_follows_profiles_and_options(cache: Path) -> None:
    _build()
    build_tables(apta120_wheel(), arema140_rail(), gauge_m=1.44, **_OPTIONS)
    build_tables(apta120_wheel(), arema140_rail(), rail_inclination=0.05, **_OPTIONS)
    assert len(_entries(cache)) == 3
    _build()
    assert len(_entries(cache)) == 3


def test_without_cache_nothing_is_written(cache: Path) -> None:
    _build(cache=False)
    assert not cache.exists()


def test_simulation_is_the_same_with_cached_tables(cache: Path) -> None:
    def full(*, cache: bool) -> ContactTables:
        return build_tables(apta120_wheel(), arema140_rail(), cache=cache)

    reference = simulate("wheelset", duration_s=0.5, tables=full(cache=False))
    full(cache=True)
    cached = simulate("wheelset", duration_s=0.5, tables=full(cache=True))
    first, second = reference["wheelset"], cached["wheelset"]
    assert np.array_equal(first.position, second.position)
    assert np.array_equal(first.orientation, second.orientation)
    for name, values in first.metadata["channels"].items():
        assert np.array_equal(values, second.metadata["channels"][name]), name
    assert reference.metadata["contact"] == cached.metadata["contact"]


@pytest.mark.parametrize("damage", ["garbage", "truncated", "empty"])
def test_a_corrupt_entry_is_rebuilt(cache: Path, damage: str) -> None:
    reference = _build()
    (entry,) = _entries(cache)
    data = entry.read_bytes()
    entry.write_bytes(
        {"garbage": b"not a zip" * 100, "truncated": data[: len(data) // 2]}.get(damage, b"")
    )
    _same(reference, _build())
    assert load_entry("contact-tables", entry.stem) is not None  # rewritten whole


def _foreign(entry: dict[str, np.ndarray], change: str) -> None:
    if change == "key":
        entry["key"] = np.array("0" * 64)
    elif change == "format":
        entry["format"] = np.array(999)
    elif change == "columns":
        entry["columns"] = entry["columns"][::-1]
    elif change == "grid":
        entry["y_m"] = entry["y_m"] * 1.5
    elif change == "shape":
        entry["values"] = entry["values"][:, :-1]
    elif change == "nan":
        entry["values"] = entry["values"].copy()
        entry["values"][3, 7] = np.nan
    elif change == "summary":
        entry["summary_names"] = np.array(["nominal_radius_m"])
        entry["summary_values"] = np.array([0.5])
    else:
        del entry["values"]


@pytest.mark.parametrize(
    "change", ["key", "format", "columns", "grid", "shape", "nan", "summary", "missing"]
)
def test_a_foreign_entry_is_not_trusted(cache: Path, change: str) -> None:
    reference = _build()
    (path,) = _entries(cache)
    entry = load_entry("contact-tables", path.stem)
    assert entry is not None
    _foreign(entry, change)
    assert store_entry("contact-tables", path.stem, entry)
    _same(reference, _build())
    rewritten = load_entry("contact-tables", path.stem)
    assert rewritten is not None
    assert np.array_equal(
        rewritten["values"], np.vstack([reference.values[n] for n in COLUMN_ORDER])
    )


_CALLS: list[str] = []


def _record(text: str) -> str:
    _CALLS.append(text)
    return text


class _Hostile:
    def __reduce__(self) -> tuple[object, tuple[str]]:
        return _record, ("ran",)


def test_a_pickled_entry_cannot_run_code(cache: Path) -> None:
    reference = _build()
    (path,) = _entries(cache)
    entry = load_entry("contact-tables", path.stem)
    assert entry is not None
    assert not store_entry("contact-tables", path.stem, {"values": np.array([_Hostile()])})
    with path.open("wb") as handle:
        np.savez(handle, **{**entry, "values": np.array([_Hostile()], dtype=object)})
    _same(reference, _build())
    assert _CALLS == []


def test_a_second_process_loads_instead_of_building(cache: Path) -> None:
    first = _report(_run(cache))
    (entry,) = _entries(cache)
    stamp = entry.stat().st_mtime_ns
    second = _report(_run(cache))
    assert entry.stat().st_mtime_ns == stamp
    assert second["roll"] == first["roll"]
    assert second["summary"] == first["summary"]
    # Building takes about 0.5 s on a quiet machine, loading about 10 ms.
    assert float(second["seconds"]) < 0.25 * float(first["seconds"])  # type: ignore[arg-type]


def test_concurrent_writers_leave_one_valid_entry(cache: Path) -> None:
    processes = [_run(cache), _run(cache)]
    reports = [_report(process) for process in processes]
    assert reports[0]["roll"] == reports[1]["roll"]
    (entry,) = _entries(cache)  # no temporary file left behind
    stamp = entry.stat().st_mtime_ns
    _same(_build(cache=False), _build())
    assert entry.stat().st_mtime_ns == stamp
