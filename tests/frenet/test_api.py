"""The library front door: ``frenet.analyze`` on a path, a recording or a trajectory."""

from __future__ import annotations

import pydoc
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

import frenet
from frenet.errors import UsageError

ROOT = Path(__file__).resolve().parents[2]
SAMPLE_MCAP = ROOT / "sample_data" / "wheelset_ros2.mcap"


def circle_csv(path: Path, radius: float = 50.0, speed: float = 5.0) -> Path:
    t = np.arange(600) * 0.01
    angle = speed / radius * t
    pd.DataFrame(
        {
            "time_s": t,
            "x_m": radius * np.sin(angle),
            "y_m": radius * (1 - np.cos(angle)),
            "z_m": 0.0,
        }
    ).to_csv(path, index=False, float_format="%.17g")
    return path


def test_analyze_a_csv_path(tmp_path: Path) -> None:
    for source in (circle_csv(tmp_path / "circle.csv"), str(tmp_path / "circle.csv")):
        results = frenet.analyze(source, mass=1000.0, smoothing="finite")
        frame = next(iter(results.frames.values()))
        # Interior samples of an exact circle: κ = 1/R to 1e-6 relative.
        assert np.allclose(frame["curvature_1pm"].to_numpy()[10:-10], 1 / 50.0, rtol=1e-6)


def test_analyze_an_mcap_path_with_reader_options() -> None:
    results = frenet.analyze(SAMPLE_MCAP, read_options={"time": "log"})
    assert list(results.frames) == ["wheelset"]
    assert results.summary["mass_kg"].iloc[0] == pytest.approx(1568.0)


def test_analyze_refuses_other_types_in_one_line() -> None:
    with pytest.raises(UsageError, match=r"Recording, a Trajectory or a file path, got list"):
        frenet.analyze([1, 2, 3])  # type: ignore[arg-type]


def test_analyze_is_listed_by_dir_and_help() -> None:
    assert {"analyze", "analyze_arrays", "Results"} <= set(dir(frenet))
    text = pydoc.render_doc(frenet)
    assert "analyze(" in text
    assert "analyze_arrays(" in text
