"""The HTML report, parsed with html.parser."""

from __future__ import annotations

import base64
import io
from html.parser import HTMLParser
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from inspection_data import seed_results
from rich.console import Console

from frenet.errors import UsageError
from frenet.progress import progress_bar, progress_enabled
from frenet.report import render_report, write_report
from frenet.track import get_track

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


class Page(HTMLParser):
    """Collects tags with their attributes, table cells and headings."""

    def __init__(self) -> None:
        super().__init__()
        self.tags: list[tuple[str, dict[str, str | None]]] = []
        self.tables: list[list[list[str]]] = []
        self.captions: list[str] = []
        self.headings: list[str] = []
        self._cell: list[str] | None = None
        self._text: list[str] | None = None

    def handle_starttag(self, tag: str, attrs: list[tuple[str, str | None]]) -> None:
        self.tags.append((tag, dict(attrs)))
        if tag == "table":
            self.tables.append([])
        elif tag == "tr":
            self.tables[-1].append([])
        elif tag in ("td", "th"):
            self._cell = []
        elif tag in ("caption", "h1", "h2"):
            self._text = []

    def handle_endtag(self, tag: str) -> None:
        if tag in ("td", "th") and self._cell is not None:
            self.tables[-1][-1].append("".join(self._cell))
            self._cell = None
        elif tag == "caption" and self._text is not None:
            self.captions.append("".join(self._text))
            self._text = None
        elif tag in ("h1", "h2") and self._text is not None:
            self.headings.append("".join(self._text))
            self._text = None

    def handle_data(self, data: str) -> None:
        if self._cell is not None:
            self._cell.append(data)
        if self._text is not None:
            self._text.append(data)


def parse(text: str) -> Page:
    page = Page()
    page.feed(text)
    page.close()
    return page


@pytest.fixture(scope="module")
def results() -> Any:
    return seed_results(("front", "rear"), flange=True, duration_s=16.0, rate_hz=40.0)


@pytest.fixture(scope="module")
def track() -> Any:
    return get_track("seed-300m")


def test_report_is_self_contained_with_tables_and_images(
    tmp_path: Path, results: Any, track: Any
) -> None:
    path = write_report(results, tmp_path / "report.html", track=track, dpi=50)
    text = path.read_text(encoding="utf-8")
    page = parse(text)

    # Nothing to fetch: no external URLs, scripts, stylesheets or frames.
    for tag, attrs in page.tags:
        for name in ("src", "href"):
            value = attrs.get(name) or ""
            assert not value.startswith(("http:", "https:", "//")), (tag, value)
        assert tag not in ("script", "link", "iframe")
    assert "http://" not in text
    assert "https://" not in text

    # Tables: the summary and one per-section table per body.
    assert page.captions == ["Per-body summary", "front: per section", "rear: per section"]
    summary = page.tables[0]
    header = summary[0]
    assert "phi_max_deg" in header
    assert "phi_max_rad" not in header
    row = dict(zip(header, summary[1], strict=True))
    assert row["body"] == "front"
    expected = np.degrees(results.summary.set_index("body").loc["front", "phi_max_rad"])
    assert float(row["phi_max_deg"]) == pytest.approx(expected, rel=1e-4)
    sections = page.tables[1]
    assert [r[0] for r in sections[1:]] == list(track.section_labels)
    assert "angle_of_attack_abs_max_deg" in sections[0]

    # Figures: embedded PNGs that decode.
    images = [attrs for tag, attrs in page.tags if tag == "img"]
    assert len(images) == 8
    for attrs in images:
        source = attrs["src"] or ""
        assert source.startswith("data:image/png;base64,")
        data = base64.b64decode(source.split(",", 1)[1], validate=True)
        assert data[:8] == PNG_SIGNATURE
    assert "Figures" in page.headings
    assert not list(tmp_path.glob(".*"))


def test_report_without_track_columns_or_figures() -> None:
    plain = seed_results(("solo",), track=False, mass=None, duration_s=3.0)
    page = parse(render_report(plain, include_figures=False, title="Plain <run>"))
    assert page.captions == ["Per-body summary"]
    assert "Per-section tables" not in page.headings
    assert page.headings[0] == "Plain <run>"  # escaped, shown as text
    assert not [tag for tag, _ in page.tags if tag == "img"]
    cells = [cell for row in page.tables[0][1:] for cell in row]
    assert "—" in cells  # NaN shown as a dash (no mass: no forces)


def test_report_into_missing_directory(tmp_path: Path, results: Any) -> None:
    with pytest.raises(UsageError, match="does not exist"):
        write_report(results, tmp_path / "missing" / "r.html", include_figures=False)


def test_progress_is_silent_off_a_terminal(capsys: pytest.CaptureFixture[str]) -> None:
    assert not progress_enabled(io.StringIO())
    advanced = []
    with progress_bar("work", total=3) as advance:  # stdout is captured: not a terminal
        for _ in range(3):
            advance(1)
            advanced.append(1)
    assert advanced == [1, 1, 1]
    assert capsys.readouterr().out == ""


def test_progress_draws_on_a_terminal() -> None:
    screen = io.StringIO()
    console = Console(file=screen, force_terminal=True, width=80)
    with progress_bar("Plots", total=2, enabled=True, console=console) as advance:
        advance(1)
        advance(1)
    assert "Plots" in screen.getvalue()
