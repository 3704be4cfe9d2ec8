"""Pieces every differentiation method shares: the result, the method protocol, checks.

Input and option checks, the uniform-grid tests, and the assembly of a
:class:`Derivatives` from derivatives 0..3 and the choices made.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from types import MappingProxyType
from typing import Any, Protocol

import numpy as np
from numpy.typing import ArrayLike, NDArray

from frenet.errors import DataError, UsageError

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.intp]
MIN_SAMPLES = 7
"""Fewest samples any method accepts (the 7-point stencil of ``finite``)."""
MAX_MAGNITUDE = 1e15
"""Largest |value| accepted in t (s), position (m), velocity (m/s) and acceleration (m/s²)."""
MIN_STEP_S = 1e-9
"""Shortest time step accepted, s."""
MAX_SPAN_STEPS = 1e12
"""Longest span of t accepted, in units of its shortest step."""
CENTRE_ABOVE_M = 1e7
"""Positions with a larger |coordinate| (m) are differentiated about their mean."""
RESOLUTION_M = 1e-6
"""Coarsest float64 resolution (m) of the given positions accepted without a warning."""


_UNIFORM_RTOL = 1e-5  # |t - uniform grid| / step below this counts as uniform (no resampling)
_EXACT_RTOL = 1e-9  # finite uses fixed stencils only on grids this uniform


@dataclass(frozen=True, eq=False)
class Derivatives:
    """Smoothed position and its first three time derivatives, all (N, 3).

    Attributes:
        t: Time in seconds, shape (N,), as given.
        position: Smoothed position in m, shape (N, 3) (as given for ``finite`` and
            ``recorded``).
        velocity: Velocity in m/s, shape (N, 3).
        acceleration: Acceleration in m/s², shape (N, 3).
        jerk: Jerk in m/s³, shape (N, 3).
        method: The method actually used: "spline", "savgol", "finite" or "recorded".
        parameters: The choices made (window, polyorder, cutoff, noise estimate, whether
            the series was resampled, ``auto_reason``...). Values are JSON-serialisable;
            ``json.dumps(dict(parameters))``.
        noise_std_m: Position-noise standard deviation in m used for the choice (0.0 for
            clean data).
        velocity_noise_mps: Interior std per axis of the velocity noise that
            ``noise_std_m`` leaves after the chosen filter, m/s (0.0 for recorded or
            clean data); the analysis raises its stationary threshold with it.
        acceleration_noise_mps2: The same for the acceleration, m/s²; the analysis uses
            it for the zero-curvature floor.
        jerk_noise_mps3: The same for the jerk, m/s³.
    """

    t: FloatArray
    position: FloatArray
    velocity: FloatArray
    acceleration: FloatArray
    jerk: FloatArray
    method: str
    parameters: Mapping[str, Any]
    noise_std_m: float
    velocity_noise_mps: float = 0.0
    acceleration_noise_mps2: float = 0.0
    jerk_noise_mps3: float = 0.0

    def __post_init__(self) -> None:
        for name in ("t", "position", "velocity", "acceleration", "jerk"):
            array = np.asarray(getattr(self, name), dtype=np.float64).view()
            array.setflags(write=False)
            object.__setattr__(self, name, array)
        object.__setattr__(self, "parameters", MappingProxyType(dict(self.parameters)))
        object.__setattr__(self, "noise_std_m", float(self.noise_std_m))


class Differentiator(Protocol):
    """The signature every method shares (see :mod:`frenet.differentiate`)."""

    def __call__(
        self,
        t: ArrayLike,
        position: ArrayLike,
        *,
        velocity: ArrayLike | None = None,
        acceleration: ArrayLike | None = None,
        **options: Any,
    ) -> Derivatives:
        """Differentiate ``position`` (N, 3) m sampled at ``t`` (N,) s."""
        ...


@dataclass(frozen=True)
class MethodInfo:
    """One row of :data:`METHOD_TABLE`.

    Attributes:
        function: The differentiator.
        defaults: Its options and their default values.
        min_samples: Fewest samples it accepts with the default options.
        summary: One line on what it does.
    """

    function: Differentiator
    defaults: Mapping[str, Any]
    min_samples: int
    summary: str


_UNITS = {"t": "s", "position": "m", "velocity": "m/s", "acceleration": "m/s^2"}


def _check_inputs(
    method: str,
    t: ArrayLike,
    position: ArrayLike,
    velocity: ArrayLike | None,
    acceleration: ArrayLike | None,
    min_samples: int,
) -> tuple[FloatArray, FloatArray, FloatArray | None, FloatArray | None]:
    """Return float64 copies of the inputs, checked (shapes, range, increasing t).

    Raises:
        DataError: On a wrong shape, NaN or inf, a value beyond :data:`MAX_MAGNITUDE`,
            non-increasing t, a step below :data:`MIN_STEP_S` or a span over
            :data:`MAX_SPAN_STEPS` steps, or too few samples.
    """
    times = _float_array(method, "t", t)
    if times.ndim != 1:
        raise DataError(f"differentiate ({method}): t must have shape (N,), got {times.shape}")
    n = times.shape[0]
    if n < min_samples:
        raise DataError(f"differentiate ({method}): needs at least {min_samples} samples, got {n}")
    steps = np.diff(times)
    if (steps <= 0).any():
        row = int(np.argmax(steps <= 0)) + 1
        raise DataError(
            f"differentiate ({method}): t must be strictly increasing; sample {row} has "
            f"t = {float(times[row])!r} s after {float(times[row - 1])!r} s"
        )
    shortest = int(np.argmin(steps))
    step = float(steps[shortest])
    span = float(times[-1] - times[0])
    if step < MIN_STEP_S or span > MAX_SPAN_STEPS * step:
        longest = int(np.argmax(steps))
        raise DataError(
            f"differentiate ({method}): t spans {span:.3g} s with steps as short as "
            f"{step:.3g} s (sample {shortest + 1}); steps must be at least {MIN_STEP_S:g} s "
            f"and the span at most {MAX_SPAN_STEPS:g} of them (split the record at its "
            f"longest gap, {float(steps[longest]):.3g} s at sample {longest + 1})"
        )
    arrays: list[FloatArray | None] = []
    named = (("position", position), ("velocity", velocity), ("acceleration", acceleration))
    for name, value in named:
        if value is None:
            arrays.append(None)
            continue
        array = _float_array(method, name, value)
        if array.shape != (n, 3):
            raise DataError(
                f"differentiate ({method}): {name} must have shape (N, 3) = ({n}, 3), "
                f"got {array.shape}"
            )
        arrays.append(array)
    positions = arrays[0]
    assert positions is not None  # position is never None
    return times, positions, arrays[1], arrays[2]


def _float_array(method: str, name: str, value: ArrayLike) -> FloatArray:
    """Return ``value`` as a finite float64 array (a copy), or raise DataError.

    Values beyond ±:data:`MAX_MAGNITUDE` are refused too: their squares and spectra
    could overflow float64.
    """
    try:
        array = np.array(value, dtype=np.float64, copy=True)
    except (TypeError, ValueError) as exc:
        raise DataError(f"differentiate ({method}): {name} is not numeric ({exc})") from None
    bad = ~np.isfinite(array)
    if bad.any():
        row = int(np.argwhere(bad)[0][0])
        raise DataError(
            f"differentiate ({method}): {name} holds NaN or inf (first at sample {row})"
        )
    large = np.abs(array) > MAX_MAGNITUDE
    if large.any():
        where = tuple(int(i) for i in np.argwhere(large)[0])
        unit = _UNITS[name]
        raise DataError(
            f"differentiate ({method}): {name} holds {float(array[where]):.6g} {unit} at "
            f"sample {where[0]}, beyond the accepted ±{MAX_MAGNITUDE:g} {unit}"
        )
    return array


def _centred(x: FloatArray) -> tuple[FloatArray, FloatArray | None]:
    """Positions (N, k) m about their mean when a coordinate exceeds :data:`CENTRE_ABOVE_M`.

    Returns:
        The positions to differentiate and the mean (k,) m subtracted, or x itself and
        None (the positions of any geodetic frame, which are used as they are).
    """
    if x.size == 0 or float(np.max(np.abs(x))) <= CENTRE_ABOVE_M:
        return x, None
    origin = x.mean(axis=0)
    return x - origin, origin


def _resolution_warning(position: FloatArray) -> str | None:
    """A warning text when float64 resolves the positions (N, 3) m coarser than RESOLUTION_M."""
    if position.size == 0:
        return None
    largest = max(float(np.max(position)), -float(np.min(position)))
    spacing = float(np.spacing(largest))
    if spacing <= RESOLUTION_M:
        return None
    return (
        f"differentiate: positions reach {largest:.3g} m, where float64 resolves only "
        f"{spacing:.3g} m; derivatives and curvature lose precision (subtract an origin "
        f"from the positions before they are stored)"
    )


def _positive(method: str, name: str, value: Any, allow_zero: bool = False) -> float | None:
    """Check an optional positive number option; return it as float (or None)."""
    if value is None:
        return None
    try:
        number = float(value)
    except (TypeError, ValueError):
        raise UsageError(f"{method}: {name} must be a number, got {value!r}") from None
    if not np.isfinite(number) or number < 0 or (number == 0 and not allow_zero):
        raise UsageError(f"{method}: {name} must be a positive number, got {value!r}")
    return number


def _integer(method: str, name: str, value: Any, allowed: tuple[int, ...]) -> int | None:
    """Check an optional integer option against the allowed values."""
    if value is None:
        return None
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
        value_ok = False
    else:
        value_ok = int(value) in allowed
    if not value_ok:
        choices = ", ".join(str(a) for a in allowed)
        raise UsageError(f"{method}: {name} must be one of {choices}, got {value!r}")
    return int(value)


def _step(t: FloatArray) -> float:
    """Mean sample spacing in s."""
    return (float(t[-1]) - float(t[0])) / (len(t) - 1)


def _is_uniform(t: FloatArray, rtol: float) -> bool:
    step = _step(t)
    grid = t[0] + step * np.arange(t.shape[0])
    return bool(np.max(np.abs(t - grid)) <= rtol * step)


def _result(
    t: FloatArray,
    values: FloatArray,
    method: str,
    parameters: Mapping[str, Any],
    sigma: float,
) -> Derivatives:
    return Derivatives(
        t=t,
        position=values[0],
        velocity=values[1],
        acceleration=values[2],
        jerk=values[3],
        method=method,
        parameters=_json_ready(parameters),
        noise_std_m=sigma,
        velocity_noise_mps=float(parameters.get("velocity_noise_mps", 0.0)),
        acceleration_noise_mps2=float(parameters.get("acceleration_noise_mps2", 0.0)),
        jerk_noise_mps3=float(parameters.get("jerk_noise_mps3", 0.0)),
    )


def _json_ready(parameters: Mapping[str, Any]) -> dict[str, Any]:
    """Turn numpy scalars into Python ones so the mapping is JSON-serialisable."""
    out: dict[str, Any] = {}
    for key, value in parameters.items():
        if isinstance(value, Mapping):
            out[key] = _json_ready(value)
        elif isinstance(value, (bool, np.bool_)):
            out[key] = bool(value)
        elif isinstance(value, (int, np.integer)):
            out[key] = int(value)
        elif isinstance(value, (float, np.floating)):
            out[key] = float(value)
        else:
            out[key] = value
    return out
