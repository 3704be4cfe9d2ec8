"""The ``frenet track`` verb."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
from cli_run import assert_one_line_error, frenet_cli


def test_track_verb_prints_sections_and_exports_table(tmp_path: Path) -> None:
    out = tmp_path / "track.csv"
    result = frenet_cli("track", "seed-300m", "--out", out, "--step", "0.5")
    assert result.returncode == 0, result.stderr
    assert "seed-300m: 300.000 m, gauge 1.435 m" in result.stdout
    assert "2:curve         90.000   180.000        +582.0      76.2" in result.stdout
    table = pd.read_csv(out)
    expected = ["s_m", "x_m", "y_m", "z_m", "curvature_1pm", "superelevation_m", "bank_rad"]
    assert set(expected) <= set(table.columns)
    assert len(table) == 601
    curve = table[table["section"] == "2:curve"]
    np.testing.assert_allclose(curve["curvature_1pm"], 1 / 582.0, rtol=1e-12)
    np.testing.assert_allclose(curve["bank_rad"], np.arctan(0.0762 / 1.435), rtol=1e-12)


def test_track_verb_unknown_track_is_usage_error() -> None:
    assert_one_line_error(frenet_cli("track", "nowhere-9km"), 2, "nowhere-9km")


def test_track_step_is_bounded_before_any_table_is_built(tmp_path: Path) -> None:
    tiny = frenet_cli("track", "seed-300m", "--step", "1e-9", "--out", tmp_path / "t.csv")
    assert_one_line_error(tiny, 2, "--step must be a number of metres of at least 0.001")
    assert not (tmp_path / "t.csv").exists()
    nan = frenet_cli("track", "seed-300m", "--step", "nan")
    assert_one_line_error(nan, 2, "--step")
