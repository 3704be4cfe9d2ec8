"""Helpers for the command-line tests: run ``frenet`` as a subprocess, write small inputs."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd


def frenet_cli(*args: str | Path) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "frenet", *map(str, args)],
        capture_output=True,
        text=True,
        timeout=120,
        check=False,
    )


def write_circle_csv(path: Path, *, rows: int = 400, body: str | None = None) -> Path:
    t = np.arange(rows) * 0.01
    radius, speed = 100.0, 10.0
    angle = speed / radius * t
    table = pd.DataFrame(
        {
            "time_s": t,
            "x_m": radius * np.sin(angle),
            "y_m": radius * (1 - np.cos(angle)),
            "z_m": 0.0,
        }
    )
    if body:
        table.insert(0, "body", body)
    table.to_csv(path, index=False, float_format="%.17g")
    return path


def assert_one_line_error(
    result: subprocess.CompletedProcess[str], status: int, *parts: str
) -> None:
    assert result.returncode == status, result.stderr
    assert "Traceback" not in result.stderr
    lines = [line for line in result.stderr.splitlines() if line.startswith("frenet: error")]
    assert len(lines) == 1, result.stderr
    for part in parts:
        assert part in lines[0], lines[0]


#: The bundled sample recordings.
SAMPLES = Path(__file__).resolve().parents[1] / "sample_data"
