"""Validation and operations of Trajectory and Recording."""

from __future__ import annotations

import numpy as np
import pytest

from frenet.errors import DataError, UsageError
from frenet.trajectory import Recording, Trajectory


def make(name: str = "wheelset", n: int = 5, **fields) -> Trajectory:  # type: ignore[no-untyped-def]
    t = np.arange(n, dtype=float) * 0.1
    return Trajectory(name=name, t=t, position=np.column_stack([t, 0 * t, 0 * t]), **fields)


def test_arrays_are_copied_and_read_only() -> None:
    position = np.zeros((3, 3))
    body = Trajectory(name="b", t=[0.0, 1.0, 2.0], position=position)
    position[0, 0] = 5.0
    assert body.position[0, 0] == 0.0
    with pytest.raises(ValueError, match="read-only"):
        body.position[0, 0] = 1.0
    assert body.t.dtype == np.float64


@pytest.mark.parametrize(
    ("fields", "message"),
    [
        ({"position": np.zeros((5, 2))}, r"position must have shape \(5, 3\), got \(5, 2\)"),
        ({"velocity": np.zeros((4, 3))}, r"velocity must have shape \(5, 3\), got \(4, 3\)"),
        ({"orientation": np.zeros((5, 3))}, r"orientation must have shape \(5, 4\)"),
        ({"orientation": np.zeros((5, 4))}, "zero quaternion at sample 0"),
        ({"mass": -3.0}, "mass must be a positive number"),
        ({"acceleration": np.full((5, 3), np.nan)}, "acceleration holds NaN or inf"),
    ],
)
def test_bad_fields_name_the_field_and_shape(fields, message) -> None:  # type: ignore[no-untyped-def]
    t = np.arange(5) * 0.1
    base = {"name": "wheelset", "t": t, "position": np.zeros((5, 3))}
    with pytest.raises(DataError, match=message) as info:
        Trajectory(**(base | fields))
    assert "'wheelset'" in str(info.value)


def test_time_must_increase_strictly() -> None:
    with pytest.raises(DataError, match=r"strictly increasing; sample 2 has t = 0.1 s"):
        Trajectory(name="b", t=[0.0, 0.1, 0.1], position=np.zeros((3, 3)))


def test_orientation_is_normalised() -> None:
    body = make(orientation=np.tile([0.0, 0.0, 0.0, 2.0], (5, 1)))
    np.testing.assert_allclose(body.orientation, np.tile([0.0, 0.0, 0.0, 1.0], (5, 1)))


@pytest.mark.parametrize(
    ("up", "vector", "expected"),
    [("y", [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]), ("-y", [0.0, -1.0, 0.0], [0.0, 0.0, 1.0])],
)
def test_up_axis_rotation_sends_up_to_z(up, vector, expected) -> None:  # type: ignore[no-untyped-def]
    body = Trajectory(
        name="cam",
        t=[0.0, 1.0],
        position=[vector, vector],
        velocity=[vector, vector],
        orientation=[[0.0, 0.0, 0.0, 1.0]] * 2,
    )
    turned = body.with_up_axis(up)
    np.testing.assert_allclose(turned.position[0], expected, atol=1e-15)
    np.testing.assert_allclose(turned.velocity[0], expected, atol=1e-15)
    # Right-handed: the rotation has determinant +1 and keeps x.
    moved = Trajectory(name="c", t=[0.0, 1.0], position=[[1.0, 0, 0], [1.0, 0, 0]])
    np.testing.assert_allclose(moved.with_up_axis(up).position[0], [1.0, 0.0, 0.0])
    from scipy.spatial.transform import Rotation

    # The body's own up axis (its input-frame `up`) ends up along world z.
    rotated = Rotation.from_quat(turned.orientation[0]).apply(vector)
    np.testing.assert_allclose(rotated, expected, atol=1e-12)
    with pytest.raises(UsageError, match="unknown up axis"):
        body.with_up_axis("x")  # type: ignore[arg-type]


def test_recording_keys_select_and_masses() -> None:
    rec = Recording.of(make("front"), make("rear"), source="x.csv")
    assert rec.names == ["front", "rear"]
    assert rec.metadata["source"] == "x.csv"
    assert rec.select(["rear"]).names == ["rear"]
    heavier = rec.with_masses({"rear": 1500.0})
    assert heavier["rear"].mass == 1500.0
    assert heavier["front"].mass is None
    assert rec["rear"].mass is None  # the original is unchanged
    with pytest.raises(UsageError, match="no body named 'middle'; bodies are front, rear"):
        rec.select(["middle"])


def test_recording_rejects_duplicates_and_empty() -> None:
    with pytest.raises(DataError, match="two trajectories named 'a'"):
        Recording.of(make("a"), make("a"))
    with pytest.raises(DataError, match="no trajectories"):
        Recording(bodies={})
    with pytest.raises(DataError, match="differs from its name"):
        Recording(bodies={"x": make("a")})


def test_repr_is_short_for_long_recordings() -> None:
    t = np.arange(200_000) * 1e-3
    body = Trajectory(name="wheelset", t=t, position=np.c_[t, 0 * t, 0 * t], mass=1568.0)
    recording = Recording.of(body, source="log.mcap")
    assert repr(body) == "Trajectory('wheelset': 200000 samples, 199.999 s, 1568 kg)"
    assert repr(recording) == "Recording(1 body: wheelset; source 'log.mcap')"
