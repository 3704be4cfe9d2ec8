"""The printed summary of ``frenet analyze``: robust figures first, extremes placed."""

from __future__ import annotations

import io

import numpy as np
from analytic_curves import circle

import frenet
from frenet.cli._summary import print_summary


def test_printed_summary_places_extremes_and_notes_isolated_ones() -> None:
    curve = circle(radius=100.0, speed=10.0, duration=60.0, rate_hz=10.0)
    position = curve.position.copy()
    position[300] += np.array([0.0, 0.3, 0.0])  # one pose glitch
    results = frenet.analyze_arrays(curve.t, position, mass=1500.0, smoothing="finite")
    out = io.StringIO()
    print_summary(results, out)
    text = out.getvalue()
    lines = text.splitlines()
    order = [next(i for i, line in enumerate(lines) if line.startswith(f"  {key}")) for key in (
        "centrifugal  ", "max centrifugal", "φ  ", "φ range"
    )]  # fmt: skip
    assert order == sorted(order)
    assert "  centrifugal          median 1500.0 N" in text
    assert " at 30.000 s, " in text
    assert "m along the path" in text
    assert "note: minimum radius, max centrifugal" in text
    assert "isolated samples" in text
