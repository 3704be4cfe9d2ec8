"""Optional packages: declared, named by one helper, and checked before any long work.

Each optional feature is run with its package hidden (``sys.modules[name] = None`` makes
``import name`` fail as if it were not installed), in a fresh interpreter.
"""

from __future__ import annotations

import ast
import re
import subprocess
import sys
from importlib.metadata import packages_distributions
from pathlib import Path

import pytest
import tomllib

from frenet.errors import UsageError
from frenet.optional import OPTIONAL, missing, require

ROOT = Path(__file__).resolve().parents[2]
SAMPLE_MCAP = ROOT / "sample_data" / "wheelset_ros2.mcap"

HIDE_AND_RUN = """
import sys
for name in sys.argv[1].split(","):
    sys.modules[name] = None
from frenet.cli import main
raise SystemExit(main(sys.argv[2:]))
"""


def run_hidden(hidden: str, *args: str | Path) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-c", HIDE_AND_RUN, hidden, *map(str, args)],
        capture_output=True,
        text=True,
        timeout=300,
        check=False,
    )


def declared_requirements() -> set[str]:
    project = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))["project"]
    names = list(project["dependencies"])
    for group in project["optional-dependencies"].values():
        names.extend(group)
    return {re.split(r"[<>=!~\[; ]", name, maxsplit=1)[0].lower() for name in names}


def third_party_imports() -> dict[str, str]:
    """Top-level module -> first file importing it, over frenet/ and ingest/."""
    local = {"frenet", "ingest"}
    stdlib = set(sys.stdlib_module_names)
    found: dict[str, str] = {}
    for path in sorted([*ROOT.glob("frenet/**/*.py"), *ROOT.glob("ingest/**/*.py")]):
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, ast.Import):
                modules = [alias.name for alias in node.names]
            elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
                modules = [node.module]
            else:
                continue
            for module in modules:
                top = module.split(".")[0]
                if top not in local and top not in stdlib:
                    found.setdefault(top, str(path.relative_to(ROOT)))
    return found


def test_every_imported_package_is_declared() -> None:
    distributions = packages_distributions()
    declared = declared_requirements()
    undeclared = {}
    for module, where in third_party_imports().items():
        names = {name.lower() for name in distributions.get(module, [])}
        if not names & declared:
            undeclared[module] = (where, sorted(names))
    assert not undeclared, f"imported but not declared in pyproject.toml: {undeclared}"


def test_the_cards_packages_are_installed_by_default() -> None:
    project = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))["project"]
    core = {
        re.split(r"[<>=!~\[; ]", name, maxsplit=1)[0].lower() for name in project["dependencies"]
    }
    card = {"numpy", "scipy", "pandas", "mcap", "mcap-ros2-support", "rosbags", "rerun-sdk"}
    real_files = {"zstandard", "lz4", "pyyaml", "pymap3d"}
    assert card | real_files <= core, (card | real_files) - core


def test_every_optional_feature_names_an_existing_extra() -> None:
    project = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))["project"]
    extras = set(project["optional-dependencies"])
    assert {need.extra for need in OPTIONAL.values()} <= extras


def test_require_names_the_extra(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setitem(sys.modules, "matplotlib", None)
    assert missing("plot") == ["matplotlib"]
    with pytest.raises(UsageError, match=r"--plots out: .*matplotlib.*frenet-toolkit\[plot\]"):
        require("plot", where="--plots out")


@pytest.mark.parametrize(
    ("hidden", "args", "extra"),
    [
        ("matplotlib", ["analyze", "missing.mcap", "--plots", "figures"], "plot"),
        ("matplotlib", ["analyze", "missing.mcap", "--report", "report.html"], "plot"),
        ("pyarrow", ["analyze", "missing.mcap", "--out", "out.parquet"], "parquet"),
        ("matplotlib", ["compare", "a.mcap", "b.mcap", "--plots", "figures"], "plot"),
        ("pyarrow", ["track", "seed-300m", "--out", "track.parquet"], "parquet"),
    ],
)
def test_missing_optional_package_is_one_line_before_the_input_is_read(
    tmp_path: Path, hidden: str, args: list[str], extra: str
) -> None:
    # The input does not exist: a check made after reading it would say so (exit 1).
    args = [str(tmp_path / a) if a.endswith((".mcap", ".html", ".parquet")) else a for a in args]
    args = [str(tmp_path / a) if a == "figures" else a for a in args]
    result = run_hidden(hidden, *args)
    assert result.returncode == 2, result.stderr
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1, result.stderr
    assert f"frenet-toolkit[{extra}]" in lines[0]
    assert "Traceback" not in result.stderr
    assert not any(tmp_path.iterdir()), "nothing is written when a package is missing"


def test_analyze_runs_without_any_optional_package() -> None:
    hidden = ",".join(module for need in OPTIONAL.values() for module in need.modules)
    result = run_hidden(hidden + ",rich", "analyze", SAMPLE_MCAP)
    assert result.returncode == 0, result.stderr
    assert "wheelset  [1568 kg]" in result.stdout


def test_foxglove_protobuf_writer_without_its_package(tmp_path: Path) -> None:
    script = """
import sys
sys.modules["foxglove_schemas_protobuf"] = None
import numpy as np
from frenet.trajectory import Recording, Trajectory
from ingest.writers import write_mcap_foxglove
t = np.linspace(0, 1, 11)
body = Trajectory(name="b", t=t, position=np.c_[t, 0 * t, 0 * t])
write_mcap_foxglove(Recording(bodies={"b": body}), sys.argv[1])
"""
    result = subprocess.run(
        [sys.executable, "-c", script, str(tmp_path / "fox.mcap")],
        capture_output=True,
        text=True,
        timeout=120,
        check=False,
    )
    assert result.returncode != 0
    assert "UsageError" in result.stderr
    assert "frenet-toolkit[foxglove]" in result.stderr
    assert not (tmp_path / "fox.mcap").exists()
