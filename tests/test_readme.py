"""The newcomer's path: the README's quickstart works, and every sample analyses.

The README's first two ``bash`` blocks are the quickstart: the main job (install and analyse
the bundled sample) and the test command, which ``.ci/run`` runs itself. The first is run
here as written, in a fresh virtual environment in a copy of the project in a temporary
folder, with pip configured as on the machine (its index and any local mirrors).
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
README = ROOT / "README.md"
SAMPLES = ROOT / "sample_data"

_FENCE = re.compile(r"^```(\w*)\n(.*?)^```", re.S | re.M)
_LINK = re.compile(r"\]\(([^)\s]+)\)")
#: What `frenet analyze` prints for every body: the summary's first rows.
SUMMARY_ROWS = ("samples", "duration", "distance", "speed", "max centrifugal", "φ range")


def fenced(language: str | None = None) -> list[tuple[str, str]]:
    text = README.read_text(encoding="utf-8")
    return [(lang, body) for lang, body in _FENCE.findall(text) if language in (None, lang)]


def quickstart() -> tuple[str, str]:
    first, second = (body.strip() for _, body in fenced("bash")[:2])
    return first, second


def assert_summary(output: str, body: str, mass: str) -> None:
    assert f"{body}  [{mass} kg]" in output, output
    for row in SUMMARY_ROWS:
        assert re.search(rf"^  {re.escape(row)}\s", output, re.M), f"no {row!r} row:\n{output}"


def test_quickstart_has_the_two_commands() -> None:
    main, tests = quickstart()
    assert "pip install -e ." in main
    assert "frenet analyze sample_data/" in main
    assert "pytest" in tests
    ci = (ROOT / ".ci" / "run").read_text(encoding="utf-8")
    assert tests in ci.splitlines(), ".ci/run must run the README's test command exactly"


def test_quickstart_main_command_in_a_fresh_environment(tmp_path: Path) -> None:
    main, _ = quickstart()
    project = tmp_path / "frenet-toolkit"
    project.mkdir()
    for name in ("pyproject.toml", "README.md"):
        shutil.copy2(ROOT / name, project / name)
    for name in ("frenet", "ingest", "sample_data"):
        shutil.copytree(ROOT / name, project / name, ignore=shutil.ignore_patterns("__pycache__"))
    environment = {
        key: value for key, value in os.environ.items() if not key.startswith("VIRTUAL_ENV")
    }
    environment["PATH"] = os.pathsep.join(
        p for p in environment.get("PATH", "").split(os.pathsep) if not p.startswith(sys.prefix)
    )
    environment["PIP_NO_INPUT"] = "1"
    start = time.perf_counter()
    result = subprocess.run(
        ["bash", "-c", main],
        cwd=project,
        env=environment,
        capture_output=True,
        text=True,
        timeout=900,
        check=False,
    )
    elapsed = time.perf_counter() - start
    print(f"README quickstart in a fresh environment: {elapsed:.0f} s")
    assert result.returncode == 0, result.stderr[-4000:]
    assert (project / ".venv" / "bin" / "frenet").is_file()
    assert_summary(result.stdout, "wheelset", "1568")


def sample_inputs() -> list[Path]:
    """Every recording in sample_data/: files and ROS 2 bag folders (not scripts or tracks)."""
    inputs = [
        path
        for path in sorted(SAMPLES.iterdir())
        if path.suffix in (".csv", ".mcap", ".bag") or (path / "metadata.yaml").is_file()
    ]
    assert len(inputs) >= 5
    return inputs


@pytest.mark.parametrize("path", sample_inputs(), ids=lambda p: p.name)
def test_every_sample_analyses_and_prints_the_summary(path: Path) -> None:
    result = subprocess.run(
        [sys.executable, "-m", "frenet", "analyze", str(path.relative_to(ROOT)), "--mass", "1568"],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=120,
        check=False,
    )
    assert result.returncode == 0, result.stderr
    assert_summary(result.stdout, "wheelset", "1568")


def test_readme_shows_the_actual_output_of_analyze_on_the_sample_mcap() -> None:
    blocks = [body for _, body in fenced() if body.startswith("$ frenet analyze ")]
    pasted = [body for body in blocks if "sample_data/wheelset_ros2.mcap" in body.splitlines()[0]]
    assert pasted, "README.md lacks the pasted output of `frenet analyze` on the sample MCAP"
    command, _, shown = pasted[0].partition("\n")
    arguments = command.removeprefix("$ frenet ").split()
    result = subprocess.run(
        [sys.executable, "-m", "frenet", *arguments],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=120,
        check=True,
    )
    actual = [line.rstrip() for line in result.stdout.strip("\n").splitlines()]
    assert [line.rstrip() for line in shown.strip("\n").splitlines()] == actual


def test_readme_links_and_picture_exist() -> None:
    text = README.read_text(encoding="utf-8")
    targets = [t for t in _LINK.findall(text) if not re.match(r"[a-z]+:", t)]
    for target in targets:
        assert (ROOT / target.partition("#")[0]).exists(), f"README.md: broken link {target}"
    pictures = re.findall(r"!\[[^\]]*\]\(([^)\s]+\.png)\)", text)
    assert pictures, "README.md shows no picture"
    assert "docs/columns/README.md" in targets, "README.md does not link the column table"
