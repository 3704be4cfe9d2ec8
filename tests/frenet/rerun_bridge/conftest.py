"""Shared Rerun bridge fixtures: seed-track results of two wheelsets and the seed track."""

from __future__ import annotations

from typing import Any

import pytest
from inspection_data import seed_results

from frenet.track import get_track

BODIES = ("wheelset_front", "wheelset_rear")


@pytest.fixture(scope="module")
def results() -> Any:
    return seed_results(BODIES, flange=True)


@pytest.fixture(scope="module")
def track() -> Any:
    return get_track("seed-300m")
