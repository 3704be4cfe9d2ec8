"""Every input the fuzzer found to break the contract, run again: now it must fail cleanly.

``tests/data/hostile/cases.json`` lists each file (or ROS 2 bag directory) under
``tests/data/hostile/<format>/``, the command that reads it and what that command did
when the file was found. Each run must end with exit 0, or exit 1 or 2 and one short,
printable ``frenet: error:`` line, within 30 s and 1 GiB, leaving the file as it was.
"""

from __future__ import annotations

import shutil
from collections.abc import Callable, Iterator
from pathlib import Path

import pytest
from fuzz import campaign
from fuzz.runner import Runner

ENTRIES = campaign.load_manifest()


@pytest.fixture(scope="module")
def runner() -> Iterator[Runner]:
    with Runner(seconds=30.0, memory_mb=1024, warm=campaign.warm_commands()) as worker:
        yield worker


def _copy(source: Path) -> Callable[[Path], Path]:
    def lay_out(folder: Path) -> Path:
        target = folder / source.name
        if source.is_dir():
            shutil.copytree(source, target)
        else:
            shutil.copyfile(source, target)
        return target

    return lay_out


@pytest.mark.parametrize("entry", ENTRIES, ids=[str(entry["file"]) for entry in ENTRIES])
def test_hostile_file_fails_cleanly(
    entry: dict[str, str | list[str]], runner: Runner, tmp_path: Path
) -> None:
    source = campaign.HOSTILE / str(entry["file"])
    klass, flags, execution = campaign.check(runner, list(entry["argv"]), _copy(source), tmp_path)
    said = f"{execution.exception}: {execution.message}" if execution.exception else ""
    assert klass in ("ok", "clean"), (
        f"{entry['file']}: {klass} {said} at {execution.project_frame()} "
        f"(found: {entry['found']})\n{execution.stderr[-2000:]}"
    )
    assert not flags, f"{entry['file']}: {', '.join(flags)}\n{execution.stderr[:1000]!r}"


def test_every_hostile_file_is_listed() -> None:
    on_disk = {
        path.relative_to(campaign.HOSTILE).as_posix()
        for folder in campaign.HOSTILE.iterdir()
        if folder.is_dir()
        for path in folder.iterdir()
        if not path.name.startswith(".")
    }
    assert on_disk == {str(entry["file"]) for entry in ENTRIES}
