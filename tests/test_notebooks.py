"""The notebooks: stored without outputs, say what they need, and run within their budget.

Each notebook is executed by nbclient in a kernel of this interpreter (a kernel spec written
into a temporary Jupyter path, so that no other installed "python3" kernel is picked up),
from the ``notebooks/`` folder, with ``FRENET_NOTEBOOK_OUT`` pointing at a temporary folder
for the files the notebooks write.
"""

from __future__ import annotations

import json
import re
import sys
import time
from importlib.metadata import metadata
from pathlib import Path

import nbformat
import pytest
from nbclient import NotebookClient

ROOT = Path(__file__).resolve().parents[1]
NOTEBOOKS = ROOT / "notebooks"
EXPECTED = (
    "01_concept_demonstration",
    "02_bogie_comparison",
    "03_your_own_log",
    "04_library_api",
)
#: The issue's budget per notebook on the CI machine (2 cores), s.
BUDGET_S = 90.0
KERNEL = "frenet-test-python"

#: Packages a notebook may import or use, and the extra that installs them.
EXTRA_OF = {
    "matplotlib": "plot",
    "frenet.plots": "plot",
    ".parquet": "parquet",
}
#: Extras that include others.
INCLUDES = {"all": {"plot", "parquet", "foxglove", "progress"}, "notebook": {"plot"}}


def notebook_paths() -> list[Path]:
    return [NOTEBOOKS / f"{stem}.ipynb" for stem in EXPECTED]


def read(path: Path) -> nbformat.NotebookNode:
    return nbformat.read(path, as_version=4)


def extras_in_pyproject() -> set[str]:
    """The extras of the installed frenet-toolkit (those of pyproject.toml)."""
    return set(metadata("frenet-toolkit").get_all("Provides-Extra") or [])


def test_the_notebooks_are_the_documented_ones() -> None:
    assert sorted(path.stem for path in NOTEBOOKS.glob("*.ipynb")) == sorted(EXPECTED)


@pytest.mark.parametrize("path", notebook_paths(), ids=lambda p: p.stem)
def test_stored_valid_and_without_outputs(path: Path) -> None:
    notebook = read(path)
    nbformat.validate(notebook)
    code = [cell for cell in notebook.cells if cell.cell_type == "code"]
    assert code, "a notebook without code"
    for index, cell in enumerate(notebook.cells):
        if cell.cell_type == "code":
            assert cell.outputs == [], f"cell {index} has outputs: clear them before committing"
            assert cell.execution_count is None, f"cell {index} has an execution count"
        assert "execution" not in cell.metadata, f"cell {index} keeps execution timings"
    assert set(notebook.metadata) <= {"kernelspec", "language_info"}, notebook.metadata.keys()


@pytest.mark.parametrize("path", notebook_paths(), ids=lambda p: p.stem)
def test_first_cell_names_the_extras_it_needs(path: Path) -> None:
    notebook = read(path)
    first = notebook.cells[0]
    assert first.cell_type == "markdown"
    assert "**Needs:**" in first.source
    named = set(re.findall(r"\.\[([a-z,]+)\]", first.source))
    extras = {extra for group in named for extra in group.split(",")}
    assert extras, "the first cell names no extra"
    assert extras <= extras_in_pyproject(), extras - extras_in_pyproject()
    source = "\n".join(cell.source for cell in notebook.cells if cell.cell_type == "code")
    needed = {extra for marker, extra in EXTRA_OF.items() if marker in source}
    covered = extras.union(*(INCLUDES.get(extra, set()) for extra in extras))
    assert needed <= covered, f"uses {needed - covered} without saying so in its first cell"


@pytest.fixture(scope="module")
def kernel_path(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A Jupyter data folder with a kernel spec that runs this interpreter."""
    folder = tmp_path_factory.mktemp("jupyter")
    spec = folder / "kernels" / KERNEL
    spec.mkdir(parents=True)
    argv = [sys.executable, "-m", "ipykernel_launcher", "-f", "{connection_file}"]
    (spec / "kernel.json").write_text(
        json.dumps({"argv": argv, "display_name": "frenet tests", "language": "python"}),
        encoding="utf-8",
    )
    return folder


@pytest.mark.parametrize("path", notebook_paths(), ids=lambda p: p.stem)
def test_runs_top_to_bottom_within_budget(
    path: Path, kernel_path: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setenv("JUPYTER_PATH", str(kernel_path))
    monkeypatch.setenv("FRENET_NOTEBOOK_OUT", str(tmp_path))
    monkeypatch.setenv("MPLBACKEND", "module://matplotlib_inline.backend_inline")
    notebook = read(path)
    client = NotebookClient(
        notebook,
        timeout=BUDGET_S,
        kernel_name=KERNEL,
        resources={"metadata": {"path": str(NOTEBOOKS)}},
    )
    start = time.perf_counter()
    client.execute()
    elapsed = time.perf_counter() - start
    print(f"{path.name}: {elapsed:.1f} s")
    assert elapsed < BUDGET_S
    outputs = [output for cell in notebook.cells for output in cell.get("outputs", [])]
    errors = [o for o in outputs if o.output_type == "error"]
    assert not errors
    stderr = [o.text for o in outputs if o.output_type == "stream" and o.name == "stderr"]
    assert not stderr, f"warnings or errors printed: {stderr}"
    images = [o for o in outputs if "image/png" in o.get("data", {})]
    assert images, "no figure was drawn"
    # The notebooks wrote only into the temporary folder, never into the repository.
    assert not list(NOTEBOOKS.glob("*.rrd"))
    assert not list(NOTEBOOKS.glob("*.parquet"))
