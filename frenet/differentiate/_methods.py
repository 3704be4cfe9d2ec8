"""The public methods (spline, savgol, finite, recorded, auto) and :data:`METHOD_TABLE`.

Each parses its options, makes or takes the smoothing choice (:mod:`._noise`) and runs
it through :func:`_apply_choice`; ``recorded`` differentiates recorded series with
:func:`_derive_series`, and ``auto`` decides with :func:`_auto_choice`.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from types import MappingProxyType
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from frenet.differentiate._common import (
    MIN_SAMPLES,
    Derivatives,
    Differentiator,
    FloatArray,
    MethodInfo,
    _centred,
    _check_inputs,
    _integer,
    _positive,
    _result,
    _step,
)
from frenet.differentiate._finite import _finite_values
from frenet.differentiate._noise import (
    _best_savgol,
    _best_spline,
    _Choice,
    _finite_choice,
    _noise_after,
    _plugin_spectrum,
    _Spectrum,
    estimate_noise,
)
from frenet.differentiate._savgol import _run_savgol
from frenet.differentiate._spline import (
    _SPLINE_MIN_SAMPLES,
    _SPLINE_PENALTY,
    _Knots,
    _spline_values,
)
from frenet.errors import DataError, UsageError

_SAVGOL_ORDERS = (3, 5, 7)
_TARGET_ORDER = 2  # the plug-in minimises the acceleration error
_CLEAN_RATIO = 1e-4  # auto: finite when its predicted error is this small against the signal
_V_UNITS = ("m/s", "m/s^2")  # (series, first derivative) units for recorded velocity
_A_UNITS = ("m/s^2", "m/s^3")


def _options(method: str, given: Mapping[str, Any]) -> dict[str, Any]:
    """Merge ``given`` options over the method's defaults; UsageError on unknown names."""
    defaults = METHOD_TABLE[method].defaults
    unknown = sorted(set(given) - set(defaults))
    if unknown:
        valid = ", ".join(sorted(defaults)) or "none"
        raise UsageError(
            f"unknown option {unknown[0]!r} for method {method!r}; valid options: {valid}"
        )
    return {**defaults, **given}


def _noise_std(method: str, t: FloatArray, x: FloatArray, given: Any) -> tuple[float, bool]:
    """Return the noise std (m) to use and whether it was estimated."""
    sigma = _positive(method, "noise_std_m", given, allow_zero=True)
    if sigma is None:
        return estimate_noise(t, x), True
    return sigma, False


def _uncentred(values: FloatArray, origin: FloatArray | None) -> FloatArray:
    """Add the mean that :func:`_centred` took off back to the positions values[0] (N, k)."""
    if origin is not None:
        values[0] += origin
    return values


def _savgol_parameters(choice: _Choice, step: float) -> dict[str, Any]:
    return {
        "polyorder": choice.polyorder,
        "window": 2 * choice.half + 1,
        "window_s": (2 * choice.half + 1) * step,
    }


def _spline_parameters(choice: _Choice, knots: _Knots, step: float) -> dict[str, Any]:
    return {
        "degree": 5,
        "cutoff_hz": choice.cutoff / (2 * np.pi),
        "lambda": 1.0 / (step * choice.cutoff ** (2 * _SPLINE_PENALTY)),
        "penalised_derivative": _SPLINE_PENALTY,
        "knot_spacing_s": knots.spacing,
        "knot_intervals": knots.intervals,
    }


def _apply_choice(
    t: FloatArray, x: FloatArray, choice: _Choice, resampled: FloatArray | None, sigma: float
) -> tuple[FloatArray, dict[str, Any]]:
    """Run a chosen method on x (N, k); return derivatives 0..3 and the parameters.

    The parameters include the interior noise std of the second and third derivatives
    implied by position noise σ (``velocity_noise_mps``, ``acceleration_noise_mps2`` and
    ``jerk_noise_mps3``, per axis).
    """
    step = _step(t)
    noise = {
        "velocity_noise_mps": _noise_after(choice, step, sigma, 1),
        "acceleration_noise_mps2": _noise_after(choice, step, sigma, 2),
        "jerk_noise_mps3": _noise_after(choice, step, sigma, 3),
    }
    if choice.method == "finite":
        values = _finite_values(t, x, choice.points)
        return values, {"points": choice.points, "resampled": False, **noise}
    if choice.method == "savgol":
        values, was_resampled = _run_savgol(t, x, choice.half, choice.polyorder, resampled)
        return values, {**_savgol_parameters(choice, step), "resampled": was_resampled, **noise}
    values, knots = _spline_values(t, x, choice.cutoff)
    return values, {**_spline_parameters(choice, knots, step), **noise}


def _auto_choice(
    spec: _Spectrum, order: int, units: tuple[str, str] = ("m", "m/s^2")
) -> tuple[_Choice, str, dict[str, float]]:
    """Pick finite or the spline by predicted error; return it, the reason and the table.

    Finite is taken when the noise is zero, when its predicted error is within 10 % of
    the spline's, or when it is below ``_CLEAN_RATIO`` (1e-4) of the RMS signal
    derivative itself: clean data, where both errors are negligible and the prediction
    is blurred by the resampling of jittered times. Savitzky–Golay is not a candidate: with
    the same plug-in it is never more than a few percent better than the spline in the
    interior, it is several times worse near the ends and it costs more. ``units`` names
    the units of the noise and of the predicted error, for the reason text.
    """
    noise_unit, error_unit = units
    finite_choice = _finite_choice(spec, 7, order)
    spline_choice = _best_spline(spec, order)
    predicted = {"finite": finite_choice.rms, "spline": spline_choice.rms}
    signal_rms = math.sqrt(float(np.sum(spec.omega ** (2 * order) * spec.power)) / spec.n_axes)
    if (
        spec.sigma == 0.0
        or finite_choice.mse <= 1.1 * spline_choice.mse
        or finite_choice.rms <= _CLEAN_RATIO * signal_rms
    ):
        reason = (
            f"clean data (noise {spec.sigma:.3g} {noise_unit}): 7-point differences predicted "
            f"{finite_choice.rms:.3g} {error_unit} vs {spline_choice.rms:.3g} for the spline "
            f"(signal {signal_rms:.3g})"
        )
        return finite_choice, reason, predicted
    reason = (
        f"noise {spec.sigma:.3g} {noise_unit}: spline predicted {spline_choice.rms:.3g} "
        f"{error_unit} vs {finite_choice.rms:.3g} for 7-point differences"
    )
    return spline_choice, reason, predicted


def _derive_series(
    t: FloatArray, series: FloatArray, how: str, units: tuple[str, str]
) -> tuple[FloatArray, dict[str, Any]]:
    """Derivatives 0..3 of a recorded series by `how` ("auto", "spline", "savgol", "finite").

    The smoothing level minimises the predicted error of the first derivative.
    """
    order = 1
    if how == "finite":
        return _finite_values(t, series, 7), {"method": "finite", "points": 7, "reason": "given"}
    sigma = estimate_noise(t, series)
    spec, resampled = _plugin_spectrum(t, series, sigma)
    if how == "auto":
        choice, reason, _ = _auto_choice(spec, order, units)
    elif how == "savgol":
        choice, reason = _best_savgol(spec, order, _SAVGOL_ORDERS), "plug-in window"
    else:
        choice, reason = _best_spline(spec, order), "plug-in cutoff"
    values, parameters = _apply_choice(t, series, choice, resampled, sigma)
    for key in ("velocity_noise_mps", "acceleration_noise_mps2", "jerk_noise_mps3"):
        # named for position series only
        parameters.pop(key)
    return values, {
        "method": choice.method,
        "noise_std": sigma,
        "noise_unit": units[0],
        "reason": reason,
        **parameters,
    }


def spline(
    t: ArrayLike,
    position: ArrayLike,
    *,
    velocity: ArrayLike | None = None,
    acceleration: ArrayLike | None = None,
    **options: Any,
) -> Derivatives:
    """Quintic smoothing spline with its smoothing level set from the noise.

    Minimises ``Σ |r_i − f(t_i)|² + λ ∫ |f⁗|² dt`` per axis (the snap is penalised) over
    quintic splines on uniform knots a cutoff period / 8 apart: an O(N) banded solve, and
    non-uniform t is used as it is. In the interior this is the low-pass
    ``H(ω) = 1 / (1 + (ω/ω_c)⁸)`` with ``λ = 1 / (h ω_c⁸)``, h the mean sample spacing.
    The cutoff ω_c minimises the predicted acceleration error (:mod:`frenet.differentiate`);
    a noise level off by a factor of two costs at most about 1.5 in curvature error.

    Ends: the penalty's natural boundary conditions make snap vanish at the first and last
    sample; position, velocity, acceleration and jerk are free there (unlike a natural
    cubic spline, which forces acceleration to zero). Errors grow within about 0.2 s of
    each end (noisy hunting: the RMS over the last second is 2 to 20 times the interior
    one; clean data: acceleration within 1e-2 relative at the very ends).

    Args:
        t: Time in s, shape (N,), strictly increasing.
        position: Positions in m, shape (N, 3).
        velocity: Recorded velocity in m/s, shape (N, 3), or None.
        acceleration: Recorded acceleration in m/s², shape (N, 3), or None.
        **options: The options below.

    Returns:
        Position, velocity, acceleration and jerk, each (N, 3), and the choices made.

    Options:
        cutoff_hz: Cutoff frequency in Hz (None: chosen from the noise), between 1e-12
            and 1e6 cycles per mean step.
        noise_std_m: Position-noise std in m (None: :func:`estimate_noise`).

    Recorded ``velocity`` and ``acceleration`` are not used.

    Raises:
        UsageError: If ``cutoff_hz`` is outside its range.
    """
    opts = _options("spline", options)
    times, x, _, _ = _check_inputs(
        "spline", t, position, velocity, acceleration, METHOD_TABLE["spline"].min_samples
    )
    cutoff_hz = _positive("spline", "cutoff_hz", opts["cutoff_hz"])
    if cutoff_hz is not None:
        low, high = 1e-12 / _step(times), 1e6 / _step(times)
        if not low <= cutoff_hz <= high:
            raise UsageError(
                f"spline: cutoff_hz must lie between 1e-12 and 1e6 cycles per mean step, "
                f"{low:.3g} to {high:.3g} Hz for this record, got {cutoff_hz!r}"
            )
    x, origin = _centred(x)
    sigma, estimated = _noise_std("spline", times, x, opts["noise_std_m"])
    reason = "given"
    if cutoff_hz is None:
        spec, _ = _plugin_spectrum(times, x, sigma)
        choice = _best_spline(spec, _TARGET_ORDER)
        reason = f"plug-in: predicted acceleration RMS error {choice.rms:.3g} m/s^2"
    else:
        choice = _Choice("spline", float("nan"), cutoff=2 * np.pi * cutoff_hz)
    values, parameters = _apply_choice(times, x, choice, None, sigma)
    parameters.update(
        noise_std_m=sigma,
        noise_estimated=estimated,
        cutoff_reason=reason,
        resampled=False,
    )
    return _result(times, _uncentred(values, origin), "spline", parameters, sigma)


def savgol(
    t: ArrayLike,
    position: ArrayLike,
    *,
    velocity: ArrayLike | None = None,
    acceleration: ArrayLike | None = None,
    **options: Any,
) -> Derivatives:
    """Savitzky–Golay: local least-squares polynomial fits over a sliding window.

    Derivatives 0..3 of the polynomial fitted to the 2m+1 samples centred on each sample
    (the same filters as ``scipy.signal.savgol_filter(..., deriv=0..3)``, computed with an
    abscissa scaled to [-1, 1] so long windows stay accurate, and applied by FFT
    convolution). Window and polyorder (3, 5 or 7) minimise the predicted acceleration
    error (:mod:`frenet.differentiate`) unless given.

    Non-uniform t: positions are interpolated (local cubic) onto a uniform grid of the
    same number of samples over the same span, filtered, and the derivatives interpolated
    back to the given times (``parameters["resampled"]``).

    Ends: the first and last m samples take the derivatives of the polynomial fitted to
    the first (last) full window (``mode="interp"``), so errors grow towards the ends,
    most for high polyorders.

    Args:
        t: Time in s, shape (N,), strictly increasing.
        position: Positions in m, shape (N, 3).
        velocity: Recorded velocity in m/s, shape (N, 3), or None.
        acceleration: Recorded acceleration in m/s², shape (N, 3), or None.
        **options: The options below.

    Returns:
        Position, velocity, acceleration and jerk, each (N, 3), and the choices made.

    Options:
        window_s: Window length in seconds (rounded to an odd number of samples).
        window: Window length in samples (odd); give at most one of the two.
        polyorder: 3, 5, 7 or 9 (None: chosen with the window among 3, 5 and 7).
        noise_std_m: Position-noise std in m (None: :func:`estimate_noise`).

    Recorded ``velocity`` and ``acceleration`` are not used.

    Raises:
        DataError: If the window is longer than the series.
    """
    opts = _options("savgol", options)
    times, x, _, _ = _check_inputs(
        "savgol", t, position, velocity, acceleration, METHOD_TABLE["savgol"].min_samples
    )
    polyorder = _integer("savgol", "polyorder", opts["polyorder"], (3, 5, 7, 9))
    window_s = _positive("savgol", "window_s", opts["window_s"])
    window = opts["window"]
    if window is not None and (
        isinstance(window, bool)
        or not isinstance(window, (int, np.integer))
        or window < 5
        or window % 2 == 0
    ):
        raise UsageError(f"savgol: window must be an odd number of samples >= 5, got {window!r}")
    if window_s is not None and window is not None:
        raise UsageError("savgol: give window_s or window, not both")
    step = _step(times)
    half: int | None = None
    if window is not None:
        half = (window - 1) // 2
    elif window_s is not None:
        half = max(2, round((window_s / step - 1) / 2))
    n = times.shape[0]
    if half is not None:
        if 2 * half + 1 > n:
            raise DataError(
                f"differentiate (savgol): a window of {2 * half + 1} samples needs at least "
                f"{2 * half + 1} samples, got {n}"
            )
        if polyorder is not None and 2 * half + 1 <= polyorder + 1:
            raise UsageError(
                f"savgol: window ({2 * half + 1} samples) must exceed polyorder + 1 "
                f"= {polyorder + 1}"
            )
    x, origin = _centred(x)
    sigma, estimated = _noise_std("savgol", times, x, opts["noise_std_m"])
    orders: tuple[int, ...] = (polyorder,) if polyorder is not None else _SAVGOL_ORDERS
    resampled = None
    if half is not None and polyorder is not None:
        choice = _Choice("savgol", float("nan"), half=half, polyorder=polyorder)
        reason = "given"
    else:
        spec, resampled = _plugin_spectrum(times, x, sigma)
        if half is not None:
            orders = tuple(p for p in orders if 2 * half + 1 > p + 1) or (3,)
        choice = _best_savgol(spec, _TARGET_ORDER, orders, half)
        reason = f"plug-in: predicted acceleration RMS error {choice.rms:.3g} m/s^2"
    values, parameters = _apply_choice(times, x, choice, resampled, sigma)
    parameters.update(noise_std_m=sigma, noise_estimated=estimated, window_reason=reason)
    return _result(times, _uncentred(values, origin), "savgol", parameters, sigma)


def finite(
    t: ArrayLike,
    position: ArrayLike,
    *,
    velocity: ArrayLike | None = None,
    acceleration: ArrayLike | None = None,
    **options: Any,
) -> Derivatives:
    """High-order finite differences, for clean (simulator) output: no smoothing.

    Each derivative is the exact derivative of the polynomial through ``points`` samples
    (Fornberg weights, so non-uniform t is exact): with 7 points, velocity and
    acceleration are 6th order and jerk 4th order in the interior. The position is
    returned as given.

    Ends: the first and last ``points // 2`` samples use one-sided stencils of the same
    size (acceleration 5th order, jerk 4th order there).

    Args:
        t: Time in s, shape (N,), strictly increasing.
        position: Positions in m, shape (N, 3).
        velocity: Recorded velocity in m/s, shape (N, 3), or None.
        acceleration: Recorded acceleration in m/s², shape (N, 3), or None.
        **options: The options below.

    Returns:
        Position, velocity, acceleration and jerk, each (N, 3), and the choices made.

    Options:
        points: Stencil size, 5, 7 or 9.

    Recorded ``velocity`` and ``acceleration`` are not used.
    """
    opts = _options("finite", options)
    points = _integer("finite", "points", opts["points"], (5, 7, 9))
    assert points is not None  # the default is 7
    times, x, _, _ = _check_inputs("finite", t, position, velocity, acceleration, points)
    centred, origin = _centred(x)
    values = _finite_values(times, centred, points)
    if origin is not None:
        values[0] = x
    return _result(times, values, "finite", {"points": points, "resampled": False}, 0.0)


def recorded(
    t: ArrayLike,
    position: ArrayLike,
    *,
    velocity: ArrayLike | None = None,
    acceleration: ArrayLike | None = None,
    **options: Any,
) -> Derivatives:
    """Use the recorded velocity and acceleration; differentiate only what is missing.

    * velocity and acceleration recorded: both used exactly; jerk = d/dt acceleration.
    * velocity only: acceleration and jerk are its first and second derivatives.
    * acceleration only: velocity from the positions, jerk from the acceleration.

    The position is returned as given. Missing derivatives are found with the ``missing``
    method applied to the recorded series (its own noise and plug-in choice, tuned for the
    first derivative), whose end behaviour applies. ``noise_std_m`` reports the
    position-noise estimate for information; the recorded arrays are used as they are.

    Args:
        t: Time in s, shape (N,), strictly increasing.
        position: Positions in m, shape (N, 3).
        velocity: Recorded velocity in m/s, shape (N, 3), or None.
        acceleration: Recorded acceleration in m/s², shape (N, 3), or None.
        **options: The options below.

    Returns:
        Position, velocity, acceleration and jerk, each (N, 3), and the choices made.

    Options:
        missing: "auto" (default), "spline", "savgol" or "finite".

    Raises:
        DataError: If neither velocity nor acceleration is given.
    """
    opts = _options("recorded", options)
    how = opts["missing"]
    if how not in ("auto", "spline", "savgol", "finite"):
        raise UsageError(
            f"recorded: missing must be 'auto', 'spline', 'savgol' or 'finite', got {how!r}"
        )
    times, x, v, a = _check_inputs(
        "recorded", t, position, velocity, acceleration, METHOD_TABLE["recorded"].min_samples
    )
    if v is None and a is None:
        raise DataError(
            "differentiate (recorded): needs a recorded velocity or acceleration; neither given"
        )
    given = [name for name, value in (("velocity", v), ("acceleration", a)) if value is not None]
    parameters: dict[str, Any] = {"recorded": given}
    if v is not None and a is not None:
        values, parameters["jerk_from_acceleration"] = _derive_series(times, a, how, _A_UNITS)
        velocity_out, acceleration_out, jerk = v, a, values[1]
    elif v is not None:
        values, parameters["derived_from_velocity"] = _derive_series(times, v, how, _V_UNITS)
        velocity_out, acceleration_out, jerk = v, values[1], values[2]
    else:
        assert a is not None
        from_position, parameters["velocity_from_position"] = _derive_series(
            times, _centred(x)[0], how, ("m", "m/s")
        )
        values, parameters["jerk_from_acceleration"] = _derive_series(times, a, how, _A_UNITS)
        velocity_out, acceleration_out, jerk = from_position[1], a, values[1]
    result = np.stack([x, velocity_out, acceleration_out, jerk])
    return _result(times, result, "recorded", parameters, estimate_noise(times, x))


def auto(
    t: ArrayLike,
    position: ArrayLike,
    *,
    velocity: ArrayLike | None = None,
    acceleration: ArrayLike | None = None,
    **options: Any,
) -> Derivatives:
    """Pick the method: recorded if possible, else finite for clean data, else a smoother.

    With both velocity and acceleration recorded this is :func:`recorded`. Otherwise the
    noise is estimated and the plug-in (:mod:`frenet.differentiate`) predicts the
    acceleration error of 7-point differences and of the best spline cutoff; finite is
    used on clean data (predicted error within 10 % of the spline's, or below 1e-4 of the
    acceleration itself), otherwise the spline, which the tests find within 1.5 times
    (in practice 6 %) of the best-tuned spline or Savitzky–Golay curvature error.
    ``parameters["auto_reason"]`` says why and ``parameters["predicted_rms_mps2"]`` holds
    both predictions. End behaviour is that of the method chosen.

    The spline is used on long series too: it is O(N) (1e6 samples in well under a
    second), as good as or better than Savitzky–Golay in the interior and better at the
    ends in most cases.

    Args:
        t: Time in s, shape (N,), strictly increasing.
        position: Positions in m, shape (N, 3).
        velocity: Recorded velocity in m/s, shape (N, 3), or None.
        acceleration: Recorded acceleration in m/s², shape (N, 3), or None.
        **options: The options below.

    Returns:
        Position, velocity, acceleration and jerk, each (N, 3), and the choices made.

    Options:
        noise_std_m: Position-noise std in m (None: :func:`estimate_noise`).
    """
    opts = _options("auto", options)
    times, x, v, a = _check_inputs(
        "auto", t, position, velocity, acceleration, METHOD_TABLE["auto"].min_samples
    )
    if v is not None and a is not None:
        result = recorded(times, x, velocity=v, acceleration=a)
        parameters = {**result.parameters, "auto_reason": "velocity and acceleration recorded"}
        return _result(
            times,
            np.stack([result.position, result.velocity, result.acceleration, result.jerk]),
            "recorded",
            parameters,
            result.noise_std_m,
        )
    centred, origin = _centred(x)
    sigma, estimated = _noise_std("auto", times, centred, opts["noise_std_m"])
    spec, resampled = _plugin_spectrum(times, centred, sigma)
    choice, reason, predicted = _auto_choice(spec, _TARGET_ORDER)
    if v is not None:
        reason += "; recorded velocity not used (acceleration missing)"
    if a is not None:
        reason += "; recorded acceleration not used (velocity missing)"
    values, parameters = _apply_choice(times, centred, choice, resampled, sigma)
    if choice.method == "finite" and origin is not None:
        values[0] = x
    else:
        _uncentred(values, origin)
    parameters.update(
        noise_std_m=sigma,
        noise_estimated=estimated,
        auto_reason=reason,
        predicted_rms_mps2=predicted,
    )
    used_sigma = 0.0 if choice.method == "finite" else sigma
    return _result(times, values, choice.method, parameters, used_sigma)


METHOD_TABLE: Mapping[str, MethodInfo] = MappingProxyType(
    {
        "spline": MethodInfo(
            spline,
            MappingProxyType({"cutoff_hz": None, "noise_std_m": None}),
            _SPLINE_MIN_SAMPLES,
            "quintic smoothing spline, cutoff from the noise (plug-in)",
        ),
        "savgol": MethodInfo(
            savgol,
            MappingProxyType(
                {"window_s": None, "window": None, "polyorder": None, "noise_std_m": None}
            ),
            MIN_SAMPLES,
            "Savitzky-Golay, window and polyorder from the noise (plug-in)",
        ),
        "finite": MethodInfo(
            finite,
            MappingProxyType({"points": 7}),
            7,
            "7-point finite differences (Fornberg weights), for clean data",
        ),
        "recorded": MethodInfo(
            recorded,
            MappingProxyType({"missing": "auto"}),
            MIN_SAMPLES,
            "recorded velocity/acceleration, differentiating only what is missing",
        ),
        "auto": MethodInfo(
            auto,
            MappingProxyType({"noise_std_m": None}),
            MIN_SAMPLES,
            "recorded if both are given, else finite or the better smoother by the plug-in",
        ),
    }
)
"""Every method with its options, defaults and minimum sample count."""


METHODS: Mapping[str, Differentiator] = MappingProxyType(
    {name: info.function for name, info in METHOD_TABLE.items()}
)
"""Method name → differentiator."""
