"""Data model: a body's motion (:class:`Trajectory`) and a set of them (:class:`Recording`).

Both are frozen dataclasses over read-only numpy arrays. They are validated when
they are built, and every operation returns a new object.

Conventions:
    * World frame right-handed, z up, SI units.
    * ``t`` is float64 seconds from the first sample; the absolute start is kept
      as integer nanoseconds in ``start_ns``.
    * Quaternions are scalar-last ``(x, y, z, w)``, the order of ROS messages and of
      ``scipy.spatial.transform.Rotation.from_quat``. They rotate body axes into
      the world frame.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Iterator, Mapping
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Any, Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from frenet.errors import DataError, UsageError

FloatArray = NDArray[np.float64]
UpAxis = Literal["z", "y", "-y"]

_UP_ROTATIONS: dict[str, FloatArray] = {
    # Rotations about x that carry the named input axis onto world +z.
    "z": np.eye(3),
    "y": np.array([[1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]]),
    "-y": np.array([[1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, -1.0, 0.0]]),
}


def _frozen_array(
    owner: str, field_name: str, value: ArrayLike, shape: tuple[int | None, ...]
) -> FloatArray:
    """Return ``value`` as a read-only float64 array, checking shape and finiteness.

    Args:
        owner: Description of the object being built, for messages.
        field_name: Name of the field, for messages.
        value: The array-like value.
        shape: Expected shape; ``None`` entries match any length.

    Raises:
        DataError: If the value is not numeric, has the wrong shape or holds NaN or inf.
    """
    try:
        array = np.array(value, dtype=np.float64, copy=True)
    except (TypeError, ValueError) as exc:
        raise DataError(f"{owner}: {field_name} is not numeric ({exc})") from None
    expected = tuple("N" if n is None else n for n in shape)
    if array.ndim != len(shape) or any(
        want is not None and got != want for got, want in zip(array.shape, shape, strict=False)
    ):
        raise DataError(f"{owner}: {field_name} must have shape {expected}, got {array.shape}")
    bad = ~np.isfinite(array)
    if bad.any():
        row = int(np.argwhere(bad)[0][0])
        raise DataError(f"{owner}: {field_name} holds NaN or inf (first at sample {row})")
    array.setflags(write=False)
    return array


@dataclass(frozen=True, eq=False, repr=False)
class Trajectory:
    """The recorded motion of one body (for example a wheelset's centre of mass).

    Attributes:
        name: Body name, unique within a :class:`Recording`.
        t: Time in seconds from the first sample, shape (N,), strictly increasing.
        position: Position in metres, shape (N, 3), world frame.
        velocity: Recorded velocity in m/s, shape (N, 3), or None.
        acceleration: Recorded acceleration in m/s², shape (N, 3), or None.
        orientation: Body orientation as unit quaternions (x, y, z, w), shape (N, 4), or None.
        mass: Body mass in kg, or None when unknown (force columns are then NaN).
        frame_id: Name of the world frame the positions are given in, or None.
        start_ns: Absolute time of ``t == 0`` in integer nanoseconds (e.g. Unix epoch).
        metadata: Free-form facts about the source (file, topic, units...).
    """

    name: str
    t: FloatArray
    position: FloatArray
    velocity: FloatArray | None = None
    acceleration: FloatArray | None = None
    orientation: FloatArray | None = None
    mass: float | None = None
    frame_id: str | None = None
    start_ns: int = 0
    metadata: Mapping[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        owner = f"trajectory {self.name!r}"
        if not isinstance(self.name, str) or not self.name:
            raise DataError(f"trajectory name must be a non-empty string, got {self.name!r}")
        t = _frozen_array(owner, "t", self.t, (None,))
        n = t.shape[0]
        if n < 1:
            raise DataError(f"{owner}: t is empty")
        steps = np.diff(t)
        if (steps <= 0).any():
            row = int(np.argmax(steps <= 0)) + 1
            raise DataError(
                f"{owner}: t must be strictly increasing; sample {row} has t = {float(t[row])!r} s "
                f"after {float(t[row - 1])!r} s"
            )
        object.__setattr__(self, "t", t)
        object.__setattr__(
            self, "position", _frozen_array(owner, "position", self.position, (n, 3))
        )
        for name, width in (("velocity", 3), ("acceleration", 3), ("orientation", 4)):
            value = getattr(self, name)
            if value is not None:
                object.__setattr__(self, name, _frozen_array(owner, name, value, (n, width)))
        if self.orientation is not None:
            norms = np.linalg.norm(self.orientation, axis=1)
            if (norms < 1e-9).any():
                row = int(np.argmax(norms < 1e-9))
                raise DataError(f"{owner}: orientation has a zero quaternion at sample {row}")
            unit = self.orientation / norms[:, None]
            unit.setflags(write=False)
            object.__setattr__(self, "orientation", unit)
        if self.mass is not None:
            mass = float(self.mass)
            if not np.isfinite(mass) or mass <= 0:
                raise DataError(f"{owner}: mass must be a positive number of kg, got {self.mass!r}")
            object.__setattr__(self, "mass", mass)
        if not isinstance(self.start_ns, (int, np.integer)):
            raise DataError(f"{owner}: start_ns must be an integer, got {self.start_ns!r}")
        object.__setattr__(self, "start_ns", int(self.start_ns))
        object.__setattr__(self, "metadata", MappingProxyType(dict(self.metadata)))

    def __len__(self) -> int:
        return int(self.t.shape[0])

    def __repr__(self) -> str:
        recorded = [
            name
            for name in ("velocity", "acceleration", "orientation")
            if getattr(self, name) is not None
        ]
        mass = "mass unknown" if self.mass is None else f"{self.mass:g} kg"
        parts = [f"{len(self)} samples", f"{self.duration:.3f} s", mass, *recorded]
        if self.frame_id:
            parts.append(f"frame {self.frame_id!r}")
        return f"Trajectory({self.name!r}: {', '.join(parts)})"

    @property
    def duration(self) -> float:
        """Time from the first to the last sample in seconds."""
        return float(self.t[-1] - self.t[0])

    def replace(self, **changes: Any) -> Trajectory:
        """Return a copy with the given fields replaced (validated again)."""
        return dataclasses.replace(self, **changes)

    def with_up_axis(self, up: UpAxis) -> Trajectory:
        """Return the trajectory rotated so that the input axis ``up`` becomes world +z.

        Args:
            up: Which input axis points up: ``"z"`` (no change), ``"y"`` or ``"-y"``
                (camera-style frames).

        Raises:
            UsageError: If ``up`` is not one of the supported axes.
        """
        if up not in _UP_ROTATIONS:
            raise UsageError(f"unknown up axis {up!r}; use one of {sorted(_UP_ROTATIONS)}")
        if up == "z":
            return self
        rotation = _UP_ROTATIONS[up]
        changes: dict[str, Any] = {"position": self.position @ rotation.T}
        for name in ("velocity", "acceleration"):
            value = getattr(self, name)
            if value is not None:
                changes[name] = value @ rotation.T
        if self.orientation is not None:
            changes["orientation"] = _rotate_quaternions(rotation, self.orientation)
        return self.replace(**changes)


def _rotate_quaternions(rotation: FloatArray, quaternions: FloatArray) -> FloatArray:
    """Left-multiply scalar-last quaternions (N, 4) by the rotation matrix (3, 3)."""
    from scipy.spatial.transform import Rotation

    composed = Rotation.from_matrix(rotation) * Rotation.from_quat(quaternions)
    return np.asarray(composed.as_quat(), dtype=np.float64)


@dataclass(frozen=True, eq=False, repr=False)
class Recording:
    """A set of named trajectories recorded together, with an optional track.

    Attributes:
        bodies: Trajectories keyed by their names, in recording order.
        track: The track the bodies ran on (a ``frenet.track.Track``), or None.
        metadata: Facts about the source: ``source`` (path), ``topics``, ``format``...
    """

    bodies: Mapping[str, Trajectory]
    track: Any = None
    metadata: Mapping[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        bodies = dict(self.bodies)
        if not bodies:
            raise DataError("recording holds no trajectories")
        for key, body in bodies.items():
            if not isinstance(body, Trajectory):
                raise DataError(
                    f"recording body {key!r} is a {type(body).__name__}, not a Trajectory"
                )
            if body.name != key:
                raise DataError(f"recording body key {key!r} differs from its name {body.name!r}")
        object.__setattr__(self, "bodies", MappingProxyType(bodies))
        object.__setattr__(self, "metadata", MappingProxyType(dict(self.metadata)))

    @classmethod
    def of(cls, *trajectories: Trajectory, track: Any = None, **metadata: Any) -> Recording:
        """Build a recording from trajectories, keyed by their names.

        Raises:
            DataError: If two trajectories share a name.
        """
        bodies: dict[str, Trajectory] = {}
        for body in trajectories:
            if body.name in bodies:
                raise DataError(f"recording has two trajectories named {body.name!r}")
            bodies[body.name] = body
        return cls(bodies=bodies, track=track, metadata=metadata)

    def __iter__(self) -> Iterator[Trajectory]:
        return iter(self.bodies.values())

    def __len__(self) -> int:
        return len(self.bodies)

    def __repr__(self) -> str:
        parts = [f"{len(self)} {'body' if len(self) == 1 else 'bodies'}: {', '.join(self.bodies)}"]
        if self.track is not None:
            parts.append(f"track {getattr(self.track, 'name', type(self.track).__name__)!r}")
        if "source" in self.metadata:
            parts.append(f"source {str(self.metadata['source'])!r}")
        return f"Recording({'; '.join(parts)})"

    def __getitem__(self, name: str) -> Trajectory:
        try:
            return self.bodies[name]
        except KeyError:
            raise UsageError(
                f"no body named {name!r}; bodies are {', '.join(self.bodies)}"
            ) from None

    @property
    def names(self) -> list[str]:
        """Body names in recording order."""
        return list(self.bodies)

    def replace(self, **changes: Any) -> Recording:
        """Return a copy with the given fields replaced (validated again)."""
        return dataclasses.replace(self, **changes)

    def select(self, names: list[str]) -> Recording:
        """Return a recording with only the named bodies, in the given order.

        Raises:
            UsageError: If a name is not a body of this recording.
        """
        return self.replace(bodies={name: self[name] for name in names})

    def map(self, function: Callable[[Trajectory], Trajectory]) -> Recording:
        """Return a recording whose bodies are ``function(body)`` for each body."""
        return self.replace(bodies={name: function(body) for name, body in self.bodies.items()})

    def with_masses(self, masses: Mapping[str, float]) -> Recording:
        """Return a recording with the given body masses in kg set (others kept).

        Raises:
            UsageError: If a name is not a body of this recording.
        """
        bodies = dict(self.bodies)
        for name, mass in masses.items():
            bodies[name] = self[name].replace(mass=mass)
        return self.replace(bodies=bodies)
