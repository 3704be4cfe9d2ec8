"""A running model's live view: bodies placed on the track."""

from __future__ import annotations

import numpy as np
import pytest

from frenet.sim import simulate
from frenet.sim.session import live_sample


def test_live_sample_places_the_bodies_on_the_track() -> None:
    models: list = []
    simulate("three-piece", duration_s=0.1, model_hook=models.append)
    model = models[0]
    state = np.asarray(model.initial_state(0.002, 0.0))
    positions, series = live_sample(model, 1.0, state)
    assert list(positions) == [
        "wheelset_front", "wheelset_rear", "side_frame_left", "side_frame_right", "bolster",
    ]  # fmt: skip
    # On the first tangent (along x from the origin): chainage and lateral offset.
    centre = model.start + model.speed * 1.0
    assert positions["bolster"] == pytest.approx([centre, 0.002, 0.457], abs=1e-9)
    assert positions["side_frame_left"][1] == pytest.approx(1.002, abs=1e-9)
    assert positions["wheelset_front"][0] == pytest.approx(centre + 1.2955, abs=1e-9)
    assert series["side_frame_right"]["lateral_offset_m"] == pytest.approx(0.002)
    assert (
        series["wheelset_front"]["flange_gap_right_m"]
        > series["wheelset_front"]["flange_gap_left_m"]
    )
