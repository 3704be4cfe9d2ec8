"""A self-contained HTML report of an analysis: summary, per-section tables and figures.

The page has no external resource: styles are inline and figures are embedded as base64
PNG ``data:`` URLs, so it opens in a browser with no network. Angles, stored in radians,
are shown in degrees (columns ``*_rad`` become ``*_deg``); other numbers keep their SI
units, named in the column headers.

The per-section tables are :func:`frenet.summaries.section_table` (the statistics of
:func:`frenet.summaries.section_summary`), shown for a track-relative analysis.
"""

from __future__ import annotations

import base64
import html
import io
import json
import math
import os
from collections.abc import Mapping
from datetime import datetime, timezone
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import pandas as pd

from frenet import __version__
from frenet.fileio import jsonable

if TYPE_CHECKING:
    from matplotlib.figure import Figure

    from frenet.analysis import Results
    from frenet.track.base import TrackModel

__all__ = ["figure_png", "render_report", "write_report"]


def figure_png(figure: Figure, *, dpi: int = 100) -> bytes:
    """Return a figure rendered as PNG bytes.

    Args:
        figure: The matplotlib figure.
        dpi: Resolution in dots per inch.
    """
    buffer = io.BytesIO()
    figure.savefig(buffer, format="png", dpi=dpi)
    return buffer.getvalue()


def _display(table: pd.DataFrame) -> pd.DataFrame:
    """Angles in degrees: ``*_rad`` columns become ``*_deg``."""
    columns: dict[str, Any] = {}
    for column in table.columns:
        name = str(column)
        if name.endswith("_rad") and pd.api.types.is_numeric_dtype(table[column]):
            columns[name[:-4] + "_deg"] = np.degrees(table[column].to_numpy(dtype=float))
        else:
            columns[name] = table[column].to_numpy()
    shown: pd.DataFrame = pd.DataFrame(columns)
    return shown


def _cell(value: Any) -> str:
    if isinstance(value, (bool, np.bool_)):
        return "yes" if value else "no"
    if isinstance(value, (int, np.integer)):
        return str(int(value))
    if isinstance(value, (float, np.floating)):
        number = float(value)
        if math.isnan(number):
            return "—"
        if math.isinf(number):
            return "∞" if number > 0 else "−∞"
        return f"{number:.5g}"
    return html.escape(str(value))


def _table_html(table: pd.DataFrame, caption: str) -> str:
    head = "".join(f"<th>{html.escape(str(column))}</th>" for column in table.columns)
    rows = []
    for record in table.itertuples(index=False):
        cells = "".join(f"<td>{_cell(value)}</td>" for value in record)
        rows.append(f"<tr>{cells}</tr>")
    return (
        f"<table><caption>{html.escape(caption)}</caption><thead><tr>{head}</tr></thead>"
        f"<tbody>{''.join(rows)}</tbody></table>"
    )


_STYLE = """
body { font-family: system-ui, sans-serif; margin: 2em; color: #222; max-width: 1300px; }
h1 { font-size: 1.6em; } h2 { font-size: 1.25em; margin-top: 1.8em; }
table { border-collapse: collapse; margin: 0.8em 0; font-size: 0.82em; }
caption { text-align: left; font-weight: 600; padding: 0.3em 0; }
th, td { border: 1px solid #ccc; padding: 0.2em 0.5em; text-align: right; }
th { background: #f0f0f0; } td:first-child, th:first-child { text-align: left; }
figure { margin: 1em 0; } figcaption { font-size: 0.9em; color: #555; }
img { max-width: 100%; height: auto; border: 1px solid #ddd; }
pre { background: #f7f7f7; padding: 0.8em; overflow-x: auto; font-size: 0.8em; }
.scroll { overflow-x: auto; }
"""


def render_report(
    results: Results,
    *,
    track: TrackModel | None = None,
    title: str = "Frenet analysis",
    figures: Mapping[str, Figure] | None = None,
    include_figures: bool = True,
    dpi: int = 100,
    progress: bool | None = None,
) -> str:
    """Return the report as one HTML document (see the module docstring).

    Args:
        results: Output of :func:`frenet.analyze`.
        track: The track, used for the figures' section boundaries and named in the page.
        title: Page title.
        figures: Figures to embed (default: :func:`frenet.plots.figures` of the results).
        include_figures: Embed figures at all (False: tables only, no matplotlib needed).
        dpi: Resolution of the embedded PNGs.
        progress: Show a progress bar while figures render (None: only when stdout is a
            terminal).

    Returns:
        The HTML text.
    """
    from frenet.progress import progress_bar
    from frenet.summaries import section_table

    parts = [
        "<!DOCTYPE html>",
        '<html lang="en"><head><meta charset="utf-8">',
        f"<title>{html.escape(title)}</title><style>{_STYLE}</style></head><body>",
        f"<h1>{html.escape(title)}</h1>",
        f"<p>frenet-toolkit {html.escape(__version__)}, "
        f"{datetime.now(timezone.utc).strftime('%Y-%m-%d %H:%M UTC')}; bodies: "
        f"{html.escape(', '.join(results.frames))}"
        + (f"; track: {html.escape(str(track.name))}" if track is not None else "")
        + ". Angles in degrees; other quantities in SI units as named.</p>",
        "<h2>Summary</h2>",
        f'<div class="scroll">{_table_html(_display(results.summary), "Per-body summary")}</div>',
    ]
    sections = section_table(results.frames)
    if not sections.empty:
        parts.append("<h2>Per-section tables</h2>")
        for body, table in sections.groupby("body", sort=False):
            shown = _display(table.drop(columns="body"))
            parts.append(f'<div class="scroll">{_table_html(shown, f"{body}: per section")}</div>')
    if include_figures:
        if figures is None:
            from frenet.plots import figures as build_figures

            figures = build_figures(results, track=track)
        if figures:
            parts.append("<h2>Figures</h2>")
        with progress_bar("Report figures", total=len(figures), enabled=progress) as advance:
            for kind, figure in figures.items():
                encoded = base64.b64encode(figure_png(figure, dpi=dpi)).decode("ascii")
                caption = html.escape(kind.replace("_", " "))
                parts.append(
                    f'<figure id="{html.escape(kind)}"><img alt="{caption}" '
                    f'src="data:image/png;base64,{encoded}"><figcaption>{caption}</figcaption>'
                    "</figure>"
                )
                advance(1)
    metadata = json.dumps(
        jsonable(dict(results.metadata), fallback=str), indent=2, ensure_ascii=False
    )
    parts += [
        "<h2>Choices made</h2>",
        f"<pre>{html.escape(metadata)}</pre>",
        "</body></html>",
    ]
    return "\n".join(parts) + "\n"


def write_report(
    results: Results,
    path: str | os.PathLike[str],
    *,
    track: TrackModel | None = None,
    title: str = "Frenet analysis",
    include_figures: bool = True,
    dpi: int = 100,
    progress: bool | None = None,
    figures: Mapping[str, Figure] | None = None,
) -> Path:
    """Write :func:`render_report` to ``path`` atomically (UTF-8).

    Args:
        results: Output of :func:`frenet.analyze`.
        path: The ``.html`` file to write.
        track: The track, or None.
        title: Page title.
        include_figures: Embed the figures.
        figures: Figures already made by :func:`frenet.plots.figures`, to embed instead of
            building them again.
        dpi: Resolution of the embedded PNGs.
        progress: Show a progress bar (None: only when stdout is a terminal).

    Returns:
        The path written.

    Raises:
        UsageError: If the output directory does not exist.
    """
    from frenet.fileio import atomic_path

    text = render_report(
        results,
        track=track,
        title=title,
        figures=figures,
        include_figures=include_figures,
        dpi=dpi,
        progress=progress,
    )
    target = Path(path)
    with atomic_path(target) as temporary:
        temporary.write_text(text, encoding="utf-8")
    return target
