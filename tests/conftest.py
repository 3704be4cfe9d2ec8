"""Session-wide test settings: the simulator's table cache lives in a temporary folder.

The contact-table cache (:mod:`frenet.sim.cache`) would otherwise be read and written in
the user's home; setting ``FRENET_CACHE`` in the environment also reaches the ``frenet``
subprocesses the command-line tests start.
"""

from __future__ import annotations

import os
from collections.abc import Iterator

import pytest


@pytest.fixture(scope="session", autouse=True)
def private_table_cache(tmp_path_factory: pytest.TempPathFactory) -> Iterator[None]:
    previous = os.environ.get("FRENET_CACHE")
    os.environ["FRENET_CACHE"] = str(tmp_path_factory.mktemp("frenet-cache"))
    yield
    if previous is None:
        os.environ.pop("FRENET_CACHE", None)
    else:
        os.environ["FRENET_CACHE"] = previous
