"""The ``frenet`` command as a whole: version, usage errors, exit statuses on signals."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest
from cli_run import frenet_cli, write_circle_csv


@pytest.mark.parametrize(
    "args",
    [
        ["--smoothing", "magic"],
        ["--mass", "heavy"],
        ["--mass", "-5"],
        ["--body", "rotor"],
        ["--up", "x"],
    ],
)
def test_usage_errors_exit_2(tmp_path: Path, args: list[str]) -> None:
    source = write_circle_csv(tmp_path / "circle.csv")
    result = frenet_cli("analyze", source, *args)
    assert result.returncode == 2, result.stderr
    assert "Traceback" not in result.stderr


def test_version_and_no_verb() -> None:
    assert frenet_cli("--version").stdout.startswith("frenet ")
    assert frenet_cli().returncode == 2


@pytest.mark.parametrize(("signal_number", "status"), [(15, 143), (2, 130)])
def test_a_signal_mid_run_leaves_no_output_and_no_temporary(
    tmp_path: Path, signal_number: int, status: int
) -> None:
    import signal as signals
    import time

    out = tmp_path / "slow.mcap"
    process = subprocess.Popen(
        [sys.executable, "-m", "frenet", "simulate", "three-piece", "--speed", "2", "-o", out],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    time.sleep(3.0)  # tables built, integrating: 150 s of simulated time take far longer
    assert process.poll() is None, "the run ended before the signal"
    process.send_signal(signals.Signals(signal_number))
    _, stderr = process.communicate(timeout=60)
    assert process.returncode == status, stderr
    assert "Traceback" not in stderr
    assert stderr.strip().splitlines()[-1].startswith("frenet: ")
    assert list(tmp_path.iterdir()) == []
