"""Shared, session-wide simulator fixtures: tables are built once and runs reused."""

from __future__ import annotations

import pytest

import frenet
from frenet.analysis import Results
from frenet.sim import contact_tables, simulate
from frenet.sim.contact import ContactTables
from frenet.track import Section, Track
from frenet.trajectory import Recording


@pytest.fixture(scope="session")
def apta_tables() -> ContactTables:
    return contact_tables("apta120-arema140")


@pytest.fixture(scope="session")
def p1_tables() -> ContactTables:
    return contact_tables("p1-uic54")


@pytest.fixture(scope="session")
def concept_recording(apta_tables: ContactTables) -> Recording:
    """Seed ch. 7: the free wheelset at 15 m/s on seed-300m, 0.3 m/s initial lateral velocity."""
    return simulate("wheelset", track="seed-300m", speed=15.0)


@pytest.fixture(scope="session")
def straight_track() -> Track:
    return Track([Section("tangent", 400.0)], name="straight-400m")


@pytest.fixture(scope="session")
def three_piece_recording() -> Recording:
    """Seed ch. 8.1: the three-piece bogie at 17.4 m/s on seed-300m (preset defaults)."""
    return simulate("three-piece")


@pytest.fixture(scope="session")
def y25_recording() -> Recording:
    """Seed ch. 8.2: the Y25 bogie at 17.4 m/s on seed-300m (preset defaults)."""
    return simulate("y25")


@pytest.fixture(scope="session")
def three_piece_results(three_piece_recording: Recording) -> Results:
    return frenet.analyze(three_piece_recording)


@pytest.fixture(scope="session")
def y25_results(y25_recording: Recording) -> Results:
    return frenet.analyze(y25_recording)
