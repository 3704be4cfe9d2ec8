"""Time derivatives of sampled positions: smoothed position, velocity, acceleration and jerk.

Every method shares one signature::

    method(t, position, *, velocity=None, acceleration=None, **options) -> Derivatives

``t`` is (N,) seconds, strictly increasing, not necessarily uniform; ``position`` is
(N, 3) metres. :func:`differentiate` is the front door, :data:`METHODS` maps names to
the functions and :data:`METHOD_TABLE` holds each method's options and defaults:

========  ==========================================================  ===========
method    options (default)                                           min samples
========  ==========================================================  ===========
spline    ``cutoff_hz`` (None: from the noise), ``noise_std_m``       8
          (None: :func:`estimate_noise`)
savgol    ``window_s`` or ``window`` (samples, odd) (None: from the   7
          noise), ``polyorder`` (None: 3, 5 or 7 chosen with the
          window), ``noise_std_m`` (None)
finite    ``points`` (7; 5, 7 or 9)                                   ``points``
recorded  ``missing`` ("auto": how missing derivatives are found;     7
          "auto", "spline", "savgol" or "finite")
auto      ``noise_std_m`` (None)                                      7
========  ==========================================================  ===========

``auto`` takes ``recorded`` when velocity and acceleration are both given, otherwise
``finite`` on clean data and ``spline`` on noisy data (see :func:`auto`).

Choosing the smoothing level (the "plug-in" shared by spline, savgol and auto):

1. The position noise σ (m) comes from :func:`estimate_noise`: normalised divided
   differences of orders 4 and 8 (non-uniform t allowed), median absolute value. O(N).
2. The spectrum of the second differences (Welch: Hann, linear detrend, segments of at
   most 65 536 samples; jittered times are first interpolated onto a uniform grid) is
   compared with the white-noise floor σ²(2 − 2cos ωh)²; bins above it by a χ² threshold
   (false-alarm rate 1e-5 over all bins) count as signal. The floor seen in the upper
   half band replaces σ there if it is higher, so a σ given 5 times too low is harmless.
3. For each candidate (spline cutoff; Savitzky–Golay polyorder and half-window; 7-point
   differences) the interior acceleration mean-square error is predicted as
   ``Σ_ω |R(ω) − (iω)²|² S(ω) + 3σ² G``, R being the candidate's exact frequency response,
   S the signal spectrum and G its noise gain; the minimiser is used. One smoothing level
   serves all three axes, so results do not depend on how the world frame is turned.

The acceleration error is the one that matters: curvature ``κ = |v × a| / |v|³`` is, to
first order, the normal acceleration error divided by the squared speed. FITPACK's
``s = N σ²`` rule was rejected: with σ 5 % low the curvature error grows 13-fold, 10 %
low 100-fold (hunting, 100 Hz, 1 mm; ``make_splrep`` then also takes seconds), and
robust noise estimates are not that precise; GCV is too slow on long series.

Accuracy (tests/frenet/test_differentiate.py states the bounds): for a wheelset hunting
at 15 m/s (Y = 5 mm, L = 16.45 m, curvature peaks 7.3e-4 1/m), auto's RMS curvature
error in the interior is about 3e-5 1/m (1 mm noise) and 1.7e-4 1/m (1 cm) at 100 Hz,
1.2e-5 and 5e-5 1/m at 1 kHz, within 6 % of the best scanned spline or Savitzky–Golay
setting. With 1 cm noise at 100 Hz the hunting curvature is recovered only to about a
quarter of its peak. Over the first and last second the RMS error is 2 to 20 times the
interior one, the excess lying within about 0.2 s of the ends. On clean data (simulator
output) the 7-point differences give velocity and acceleration to 1e-7 relative in the
interior and 5e-6 at the ends.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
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

_NOISE_ORDERS = (4, 8)  # divided-difference orders of estimate_noise
_MAD_TO_STD = 1.482602218505602  # 1 / Φ⁻¹(3/4)
_SEGMENT = 65536  # longest Welch segment of the plug-in spectrum
_FALSE_ALARM = 1e-5  # chance that pure noise shows one spurious signal bin
_SAVGOL_ORDERS = (3, 5, 7)
_SPLINE_KNOTS_PER_PERIOD = 8.0  # knot spacing = cutoff period / 8
_SPLINE_MIN_SAMPLES = 8
_SPLINE_PENALTY = 4  # penalised derivative: H(ω) = 1 / (1 + (ω/ω_c)^8)
_UNIFORM_RTOL = 1e-5  # |t - uniform grid| / step below this counts as uniform (no resampling)
_EXACT_RTOL = 1e-9  # finite uses fixed stencils only on grids this uniform
_TARGET_ORDER = 2  # the plug-in minimises the acceleration error
_CLEAN_RATIO = 1e-4  # auto: finite when its predicted error is this small against the signal
_V_UNITS = ("m/s", "m/s^2")  # (series, first derivative) units for recorded velocity
_A_UNITS = ("m/s^2", "m/s^3")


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
    """The signature every method shares (see the module docstring)."""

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


# ---------------------------------------------------------------------------------------
# Input checks


def _check_inputs(
    method: str,
    t: ArrayLike,
    position: ArrayLike,
    velocity: ArrayLike | None,
    acceleration: ArrayLike | None,
    min_samples: int,
) -> tuple[FloatArray, FloatArray, FloatArray | None, FloatArray | None]:
    """Return float64 copies of the inputs, checked (shapes, finiteness, increasing t).

    Raises:
        DataError: On a wrong shape, NaN or inf, non-increasing t or too few samples.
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
    """Return ``value`` as a finite float64 array (a copy), or raise DataError."""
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
    return array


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


def _noise(method: str, t: FloatArray, x: FloatArray, given: Any) -> tuple[float, bool]:
    """Return the noise std (m) to use and whether it was estimated."""
    sigma = _positive(method, "noise_std_m", given, allow_zero=True)
    if sigma is None:
        return estimate_noise(t, x), True
    return sigma, False


# ---------------------------------------------------------------------------------------
# Noise estimate


def estimate_noise(t: ArrayLike, position: ArrayLike) -> float:
    """Estimate the standard deviation of white position noise, robustly and in O(N).

    Divided differences of order k over k + 1 consecutive samples annihilate
    polynomials of degree below k (for any spacing); each is divided by the root sum of
    squares of its weights, so that pure noise of std σ gives values of std σ. The median
    absolute value over all axes, times 1.4826, estimates σ; isolated spikes or joints do
    not move it. This is done for k = 4 and k = 8 and the smaller value is returned: both
    agree on white noise, while smooth motion leaks in as about ``(ωh)^k A / √C(2k, k)``
    (amplitude A, angular frequency ω), which the higher order suppresses on oversampled
    motion and the lower order on undersampled motion.

    Args:
        t: Time in seconds, shape (N,), strictly increasing (non-uniform allowed).
        position: Positions in m (or any signal), shape (N, 3) or (N,).

    Returns:
        Noise standard deviation in the unit of ``position`` (0.0 for fewer than six
        samples, where noise cannot be told from motion).

    Raises:
        DataError: On wrong shapes, NaN or inf, or non-increasing t.
    """
    times = _float_array("estimate_noise", "t", t)
    values = _float_array("estimate_noise", "position", position)
    if values.ndim == 1:
        values = values[:, None]
    if times.ndim != 1 or values.ndim != 2 or values.shape[0] != times.shape[0]:
        raise DataError(
            f"estimate_noise: t must be (N,) and position (N, 3); got {times.shape} and "
            f"{np.shape(position)}"
        )
    if (np.diff(times) <= 0).any():
        raise DataError("estimate_noise: t must be strictly increasing")
    n = times.shape[0]
    orders = [k for k in _NOISE_ORDERS if n >= k + 2]
    if not orders:
        return 0.0
    uniform = _is_uniform(times, _EXACT_RTOL)
    return min(_difference_noise(times, values, k, uniform) for k in orders)


def _difference_noise(times: FloatArray, values: FloatArray, k: int, uniform: bool) -> float:
    """Noise std from normalised k-th divided differences (see estimate_noise).

    Long series use every s-th window only (about 2**18 windows at most): the median of
    that many values is within 0.3 % of the full one, and the time stays bounded.
    """
    count = times.shape[0] - k
    stride = max(1, count >> 18)
    windows = len(range(0, count, stride))

    def part(array: FloatArray, j: int) -> FloatArray:
        return array[j : j + count : stride]

    residual = np.zeros((windows, values.shape[1]))
    if uniform:
        norm = math.sqrt(math.comb(2 * k, k))
        for j in range(k + 1):
            residual += (math.comb(k, j) * (-1.0) ** (k - j) / norm) * part(values, j)
    else:
        tau = (times - times[0]) / _step(times)
        block = 1 << 15  # cache-sized blocks of windows
        for begin in range(0, windows, block):
            starts = np.arange(begin, min(begin + block, windows)) * stride
            nodes = [tau[starts + j] for j in range(k + 1)]
            weights = np.ones((k + 1, starts.shape[0]))
            for j in range(k + 1):
                for other in range(k + 1):
                    if other != j:
                        weights[j] *= nodes[j] - nodes[other]
            np.reciprocal(weights, out=weights)
            weights /= np.sqrt(np.sum(weights**2, axis=0))
            rows = residual[begin : begin + starts.shape[0]]
            for j in range(k + 1):
                rows += weights[j, :, None] * values[starts + j]
    np.abs(residual, out=residual)
    return float(_MAD_TO_STD * np.median(residual))


# ---------------------------------------------------------------------------------------
# Plug-in: signal spectrum and predicted errors


@dataclass(frozen=True)
class _Spectrum:
    """Signal part of the position spectrum on a uniform grid (see module docstring)."""

    step: float  # s
    sigma: float  # m
    n_axes: int
    n_samples: int
    seg_len: int
    bins: IntArray  # detected rfft bins of a seg_len-point transform
    omega: FloatArray  # rad/s of those bins
    power: FloatArray  # position-signal power per bin, m², summed over axes

    def bias2(self, response: NDArray[np.complex128], order: int) -> float:
        """Predicted squared bias of a derivative estimate with frequency response R."""
        target = (1j * self.omega) ** order
        return float(np.sum(np.abs(response - target) ** 2 * self.power))

    def kernel_response(self, kernel: FloatArray) -> NDArray[np.complex128]:
        """Response ``Σ_j c_j exp(iωjh)`` at the signal bins of a centred (2m+1) kernel."""
        half = (kernel.shape[0] - 1) // 2
        if self.bins.shape[0] * kernel.shape[0] <= self.seg_len or kernel.shape[0] > self.seg_len:
            phase = np.outer(self.omega * self.step, np.arange(-half, half + 1))
            return np.asarray(np.cos(phase) @ kernel + 1j * (np.sin(phase) @ kernel))
        wrapped = np.zeros(self.seg_len)
        wrapped[: half + 1] = kernel[half::-1]
        if half:
            wrapped[self.seg_len - half :] = kernel[half + 1 :][::-1]
        from scipy import fft

        return np.asarray(fft.rfft(wrapped)[self.bins])


def _signal_spectrum(x: FloatArray, step: float, sigma: float) -> _Spectrum:
    """Estimate the position-signal spectrum of uniform samples x (N, k) with noise σ."""
    from scipy import fft, special

    d = np.diff(np.ascontiguousarray(x.T), n=2, axis=1)  # (k, n): rows are axes
    n_axes, n = d.shape
    seg_len = min(n, _SEGMENT)
    hop = seg_len if n >= 4 * seg_len else max(seg_len // 2, 1)
    starts = list(range(0, n - seg_len + 1, hop))
    if starts[-1] != n - seg_len:
        starts.append(n - seg_len)
    window = np.sin(np.pi * (np.arange(seg_len) + 0.5) / seg_len) ** 2
    ramp = np.arange(seg_len) - (seg_len - 1) / 2
    ramp_norm = float(ramp @ ramp) or 1.0
    power = np.zeros(seg_len // 2 + 1)
    for start in starts:
        segment = d[:, start : start + seg_len]
        segment = segment - segment.mean(axis=1, keepdims=True)
        segment = segment - np.outer(segment @ ramp / ramp_norm, ramp)
        spectrum = fft.rfft(segment * window, axis=1)
        power += np.sum(spectrum.real**2 + spectrum.imag**2, axis=0)
    power /= len(starts) * float(window @ window)
    omega = 2 * np.pi * np.arange(power.shape[0]) / seg_len  # rad/sample
    gain = (2 - 2 * np.cos(omega)) ** 2
    dof = 2.0 * len(starts) * n_axes
    # The white-noise floor seen in the upper half band guards the detection against a
    # noise level that is given (or estimated) too low: σ 30 % low would already let
    # hundreds of noise bins pass as signal.
    upper = omega > np.pi / 2
    floor_sigma = 0.0
    if upper.any():
        median_factor = special.gammaincinv(dof / 2, 0.5) / (dof / 2)
        floor_sigma = math.sqrt(
            float(np.median(power[upper] / gain[upper])) / median_factor / n_axes
        )
    noise = n_axes * max(sigma, floor_sigma) ** 2 * gain
    threshold = special.gammainccinv(dof / 2, _FALSE_ALARM / power.shape[0]) / (dof / 2)
    detected = (power > threshold * noise) & (gain > 0) & (power > 0)
    bin_weight = np.full(power.shape[0], 2.0)
    if seg_len % 2 == 0:
        bin_weight[-1] = 1.0
    bins = np.flatnonzero(detected)
    signal = (power[bins] - noise[bins]) * bin_weight[bins] / seg_len / gain[bins]
    return _Spectrum(
        step=step,
        sigma=sigma,
        n_axes=n_axes,
        n_samples=x.shape[0],
        seg_len=seg_len,
        bins=bins,
        omega=omega[bins] / step,
        power=signal,
    )


def _geometric_integers(low: int, high: int, ratio: float) -> list[int]:
    """Distinct integers from low to high (inclusive), spaced by about ``ratio``."""
    if high <= low:
        return [low]
    count = int(np.ceil(np.log(high / low) / np.log(ratio))) + 1
    return sorted({round(float(v)) for v in np.geomspace(low, high, count)})


@dataclass(frozen=True)
class _Choice:
    """A candidate smoothing choice with its predicted acceleration error."""

    method: str
    mse: float  # predicted interior acceleration mean-square error, (m/s²)², sum of axes
    half: int = 0  # savgol half-window (samples)
    polyorder: int = 0
    cutoff: float = 0.0  # spline cutoff, rad/s
    points: int = 0  # finite stencil

    @property
    def rms(self) -> float:
        """Predicted RMS acceleration error per axis in m/s²."""
        return math.sqrt(max(self.mse, 0.0) / 3.0)


def _savgol_mse(spec: _Spectrum, half: int, polyorder: int, order: int) -> float:
    kernel = _savgol_kernel(half, polyorder, spec.step, order)
    variance = spec.n_axes * spec.sigma**2 * float(kernel @ kernel)
    return spec.bias2(spec.kernel_response(kernel), order) + variance


def _best_savgol(
    spec: _Spectrum, order: int, polyorders: tuple[int, ...], half: int | None = None
) -> _Choice:
    """Best Savitzky–Golay (polyorder, half-window) by predicted error."""
    best: _Choice | None = None
    high = min((spec.n_samples - 1) // 2, max((spec.seg_len - 1) // 2, 1))
    for p in polyorders:
        low = max(2, (p + 2) // 2)
        if half is not None:
            candidates = [half]
        elif high < low:
            continue
        else:
            coarse = _geometric_integers(low, high, 1.4)
            errors = [_savgol_mse(spec, m, p, order) for m in coarse]
            centre = coarse[int(np.argmin(errors))]
            fine = _geometric_integers(
                max(low, int(centre / 1.4)), min(high, int(centre * 1.4) + 1), 1.04
            )
            candidates = sorted(set(fine) | {centre})
        for m in candidates:
            mse = _savgol_mse(spec, m, p, order)
            if best is None or mse < best.mse:
                best = _Choice("savgol", mse, half=m, polyorder=p)
    if best is None:  # the series is shorter than every candidate window
        p = polyorders[0]
        m = max(2, (p + 2) // 2)
        best = _Choice("savgol", _savgol_mse(spec, m, p, order), half=m, polyorder=p)
    return best


def _spline_mse(spec: _Spectrum, cutoff: float, order: int) -> float:
    gain = 1 / (1 + (spec.omega / cutoff) ** (2 * _SPLINE_PENALTY))
    response = ((1j * spec.omega) ** order * gain).astype(np.complex128)
    return spec.bias2(response, order) + spec.n_axes * spec.sigma**2 * _spline_noise_gain(
        cutoff, spec.step, order
    )


def _spline_noise_gain(cutoff: float, step: float, order: int) -> float:
    """Noise gain of the order-th derivative of the smoothing spline, (1/s^order)²."""
    from scipy import special

    # (h/π) ∫_0^{π/h} ω^{2q} H² dω with H = 1/(1 + (ω/ω_c)^2m), through the incomplete beta.
    exponent = 2 * _SPLINE_PENALTY
    a = (2 * order + 1) / exponent
    top = (np.pi / (step * cutoff)) ** exponent
    complete = math.gamma(a) * math.gamma(2 - a) / exponent
    fraction = float(special.betainc(a, 2 - a, top / (1 + top)))
    return step / np.pi * cutoff ** (2 * order + 1) * complete * fraction


def _best_spline(spec: _Spectrum, order: int) -> _Choice:
    """Best spline cutoff (rad/s) by predicted error."""
    duration = spec.step * (spec.n_samples - 1)
    low, high = 2 * np.pi / duration, np.pi / spec.step
    count = int(np.ceil(np.log(high / low) / np.log(1.05))) + 1
    cutoffs = np.geomspace(low, high, max(count, 2))
    errors = [_spline_mse(spec, float(c), order) for c in cutoffs]
    best = int(np.argmin(errors))
    return _Choice("spline", float(errors[best]), cutoff=float(cutoffs[best]))


def _finite_choice(spec: _Spectrum, points: int, order: int) -> _Choice:
    half = points // 2
    kernel = _fornberg(np.arange(-half, half + 1, dtype=np.float64)[:, None], 3)[order, :, 0]
    kernel = kernel / spec.step**order
    mse = spec.bias2(spec.kernel_response(kernel), order)
    variance = spec.n_axes * spec.sigma**2 * float(kernel @ kernel)
    return _Choice("finite", mse + variance, points=points)


# ---------------------------------------------------------------------------------------
# Uniform grids


def _step(t: FloatArray) -> float:
    """Mean sample spacing in s."""
    return (float(t[-1]) - float(t[0])) / (len(t) - 1)


def _is_uniform(t: FloatArray, rtol: float) -> bool:
    step = _step(t)
    grid = t[0] + step * np.arange(t.shape[0])
    return bool(np.max(np.abs(t - grid)) <= rtol * step)


def _uniform_grid(t: FloatArray) -> FloatArray:
    """The uniform grid with the same span and number of samples as t."""
    grid: FloatArray = t[0] + _step(t) * np.arange(t.shape[0])
    grid[-1] = t[-1]
    return grid


def _resample(t_from: FloatArray, values: FloatArray, t_to: FloatArray) -> FloatArray:
    """Local cubic (4-point Lagrange) interpolation of values (N, k) from t_from to t_to.

    Exact for cubics, O(N); the two middle points of each stencil bracket the new time.
    """
    n = t_from.shape[0]
    out = np.zeros((t_to.shape[0], values.shape[1]))
    chunk = 1 << 15  # cache-sized blocks
    for begin in range(0, t_to.shape[0], chunk):
        times = t_to[begin : begin + chunk]
        first = np.clip(np.searchsorted(t_from, times, side="right") - 2, 0, n - 4)
        nodes = [t_from[first + j] for j in range(4)]
        gaps = [times - node for node in nodes]
        block = out[begin : begin + chunk]
        for j in range(4):
            others = [m for m in range(4) if m != j]
            weight = gaps[others[0]] * gaps[others[1]] * gaps[others[2]]
            weight /= (
                (nodes[j] - nodes[others[0]])
                * (nodes[j] - nodes[others[1]])
                * (nodes[j] - nodes[others[2]])
            )
            block += weight[:, None] * values[first + j]
    return out


# ---------------------------------------------------------------------------------------
# Savitzky–Golay


def _savgol_kernels(half: int, polyorder: int, step: float) -> tuple[FloatArray, FloatArray]:
    """Centred SG kernels for derivatives 0..3, (4, 2m+1), and the fit matrix (p+1, 2m+1).

    The abscissa is scaled to [-1, 1], which keeps the normal equations well conditioned
    for long windows (scipy's savgol_coeffs uses raw sample offsets and loses accuracy
    for windows of hundreds of samples at polyorder ≥ 5).
    """
    u = np.arange(-half, half + 1) / half
    vander = u[:, None] ** np.arange(polyorder + 1)
    fit = np.linalg.solve(vander.T @ vander, vander.T)
    kernels = np.zeros((4, 2 * half + 1))
    for d in range(min(3, polyorder) + 1):
        kernels[d] = math.factorial(d) * fit[d] / (half * step) ** d
    return kernels, fit


def _savgol_kernel(half: int, polyorder: int, step: float, order: int) -> FloatArray:
    """Centred SG kernel (2m+1,) of one derivative order (cheaper than _savgol_kernels)."""
    u = np.arange(-half, half + 1) / half
    squares = (np.arange(1, half + 1) / half) ** 2
    moments = np.zeros(2 * polyorder + 1)  # Σ_j u_j^k; odd ones vanish
    term = np.ones(half)
    for k in range(0, 2 * polyorder + 1, 2):
        moments[k] = 2 * float(np.sum(term)) + (1.0 if k == 0 else 0.0)
        term *= squares
    powers = np.arange(polyorder + 1)
    gram = moments[powers[:, None] + powers[None, :]]
    row = np.linalg.solve(gram, np.eye(polyorder + 1)[order])
    values = np.asarray(np.polynomial.polynomial.polyval(u, row), dtype=np.float64)
    return math.factorial(order) * values / (half * step) ** order


def _savgol_uniform(x: FloatArray, step: float, half: int, polyorder: int) -> FloatArray:
    """SG derivatives 0..3 of uniform samples x (N, k): (4, N, k).

    Interior: the centred fit (FFT convolution). First and last ``half`` samples: the
    polynomial fitted to the first (last) full window, evaluated there.
    """
    from scipy import fft

    n = x.shape[0]
    width = 2 * half + 1
    kernels, fit = _savgol_kernels(half, polyorder, step)
    size = fft.next_fast_len(n + width - 1, real=True)
    spectrum = fft.rfft(np.ascontiguousarray(x.T), size, axis=1)
    out = np.empty((4, n, x.shape[1]))
    for d in range(4):
        response = fft.rfft(kernels[d][::-1], size)
        full = fft.irfft(spectrum * response, size, axis=1)
        out[d] = full[:, half : half + n].T
    u_end = (np.arange(half) - half) / half
    first_fit = fit @ x[:width]  # polynomial coefficients in u of the first window
    last_fit = fit @ x[::-1][:width]  # and of the last one, time reversed
    for d in range(4):
        powers = np.zeros((half, polyorder + 1))
        for k in range(d, polyorder + 1):
            powers[:, k] = math.factorial(k) / math.factorial(k - d) * u_end ** (k - d)
        powers /= (half * step) ** d
        out[d, :half] = powers @ first_fit
        out[d, n - half :] = ((-1) ** d * (powers @ last_fit))[::-1]
    return out


# ---------------------------------------------------------------------------------------
# Quintic smoothing spline


def _cardinal_pieces() -> FloatArray:
    """Polynomial coefficients (derivative 0..4, piece 0..5, power 0..5) of the B-spline.

    The quintic cardinal B-spline on unit knots; piece s is the basis on [s, s+1) as a
    polynomial of u = x - s.
    """
    pieces = np.zeros((5, 6, 6))
    for s in range(6):
        poly = np.polynomial.Polynomial([0.0])
        for k in range(s + 1):
            poly = poly + (-1) ** k * math.comb(6, k) * np.polynomial.Polynomial([s - k, 1.0]) ** 5
        poly = poly / 120.0
        for d in range(5):
            coef = poly.deriv(d).coef
            pieces[d, s, : coef.shape[0]] = coef
    return pieces


_PIECES = _cardinal_pieces()


@dataclass(frozen=True)
class _Knots:
    """Uniform knots of the smoothing spline: interval r is [origin + r s, origin + (r+1) s)."""

    origin: float  # s
    spacing: float  # s
    intervals: int
    per_interval: int  # samples per interval when t is uniform, else 0

    def coordinates(self, t: FloatArray) -> tuple[IntArray, FloatArray]:
        """Knot interval index and local coordinate u in [0, 1] of each time."""
        position = (t - self.origin) / self.spacing
        interval = np.clip(position.astype(np.intp), 0, self.intervals - 1)
        return interval, position - interval


def _spline_knots(t: FloatArray, cutoff: float) -> _Knots:
    """Knots a cutoff period / 8 apart (at least one sample spacing)."""
    n = t.shape[0]
    step = _step(t)
    target = max(2 * np.pi / cutoff / _SPLINE_KNOTS_PER_PERIOD, step)
    if _is_uniform(t, _UNIFORM_RTOL):
        per_interval = max(1, int(target / step))
        return _Knots(float(t[0]), per_interval * step, (n - 1) // per_interval + 1, per_interval)
    intervals = max(1, int(np.ceil((t[-1] - t[0]) / target)))
    return _Knots(float(t[0]), float(t[-1] - t[0]) / intervals, intervals, 0)


def _uniform_table(knots: _Knots, derivative: int) -> FloatArray:
    """Basis values (6, q) at the q samples of one interval on a uniform grid."""
    u = np.arange(knots.per_interval) / knots.per_interval
    return _PIECES[derivative, ::-1] @ _powers(u) / knots.spacing**derivative


def _normal_equations(t: FloatArray, y: FloatArray, knots: _Knots) -> tuple[FloatArray, FloatArray]:
    """Banded BᵀB as gram[d, j] = A[j, j + d] (6, K), and Bᵀy (K, k)."""
    size = knots.intervals + 5
    gram = np.zeros((6, size))
    rhs = np.zeros((size, y.shape[1]))
    if knots.per_interval:
        q, n = knots.per_interval, y.shape[0]
        table = _uniform_table(knots, 0)
        padded = np.zeros((knots.intervals * q, y.shape[1]))
        padded[:n] = y
        local = np.einsum("as,rsk->rak", table, padded.reshape(knots.intervals, q, -1))
        last = n - (knots.intervals - 1) * q  # samples in the last interval
        full = table @ table.T
        partial = table[:, :last] @ table[:, :last].T
        for a in range(6):
            rhs[a : a + knots.intervals] += local[:, a]
            for d in range(6 - a):
                gram[d, a : a + knots.intervals - 1] += full[a, a + d]
                gram[d, a + knots.intervals - 1] += partial[a, a + d]
        return gram, rhs
    chunk = 1 << 15
    for begin in range(0, t.shape[0], chunk):
        interval, u = knots.coordinates(t[begin : begin + chunk])
        values = _PIECES[0, ::-1] @ _powers(u)  # (6, n): basis r + a at each sample
        starts = np.flatnonzero(np.r_[True, interval[1:] != interval[:-1]])
        occupied = interval[starts]
        block = y[begin : begin + chunk]
        for a in range(6):
            for d in range(6 - a):
                gram[d, occupied + a] += np.add.reduceat(values[a] * values[a + d], starts)
            rhs[occupied + a] += np.add.reduceat(values[a, :, None] * block, starts, axis=0)
    return gram, rhs


def _spline_fit(t: FloatArray, y: FloatArray, cutoff: float) -> tuple[FloatArray, _Knots]:
    """Quintic penalised spline minimising Σ|y - f|² + λ∫|f⁗|² (λ = 1/(h ω_c⁸)).

    The knots are uniform and extended beyond the ends, so that every basis function is
    a shifted cardinal B-spline; the normal equations are banded (Cholesky, O(N)).

    Returns:
        B-spline coefficients (intervals + 5, k) and the knots; basis ``r + a`` is piece
        ``5 - a`` of the cardinal B-spline on knot interval r.
    """
    from scipy.linalg import solveh_banded

    knots = _spline_knots(t, cutoff)
    gram, rhs = _normal_equations(t, y, knots)
    m = _SPLINE_PENALTY
    rough = _PIECES[m, ::-1]  # m-th derivatives per unit knot spacing, (basis, power)
    penalty = np.array(
        [
            [_unit_integral(np.polynomial.polynomial.polymul(rough[a], rough[b])) for b in range(6)]
            for a in range(6)
        ]
    ) / knots.spacing ** (2 * m - 1)
    lam = 1.0 / (_step(t) * cutoff ** (2 * m))
    for a in range(6):
        for d in range(6 - a):
            gram[d, a : a + knots.intervals] += lam * penalty[a, a + d]
    size = gram.shape[1]
    banded = np.zeros((6, size))  # upper form: banded[5 - d, j + d] = A[j, j + d]
    for d in range(6):
        banded[5 - d, d:] = gram[d, : size - d]
    return solveh_banded(banded, rhs, check_finite=False), knots


def _unit_integral(coefficients: FloatArray) -> float:
    """∫_0^1 of a polynomial given by its power-series coefficients."""
    return float(np.sum(coefficients / np.arange(1, coefficients.shape[0] + 1)))


def _powers(u: FloatArray) -> FloatArray:
    """Rows u⁰ … u⁵, shape (6, N)."""
    powers = np.empty((6, u.shape[0]))
    powers[0] = 1.0
    for k in range(1, 6):
        np.multiply(powers[k - 1], u, out=powers[k])
    return powers


def _spline_values(t: FloatArray, y: FloatArray, cutoff: float) -> tuple[FloatArray, _Knots]:
    """Derivatives 0..3 of the smoothing spline at t, (4, N, k), and its knots."""
    coefficients, knots = _spline_fit(t, y, cutoff)
    intervals = knots.intervals
    windows = np.stack([coefficients[a : a + intervals] for a in range(6)], axis=1)  # (r, a, k)
    n, k = y.shape
    out = np.empty((4, n, k))
    if knots.per_interval:
        for d in range(4):
            table = _uniform_table(knots, d)
            values = np.einsum("as,rak->rsk", table, windows)
            out[d] = values.reshape(-1, k)[:n]
        return out, knots
    pieces = _PIECES[:4, ::-1] / knots.spacing ** np.arange(4)[:, None, None]  # (d, a, power)
    polys = np.einsum("dap,rak->drpk", pieces, windows)  # polynomial in u per interval
    chunk = 1 << 15
    for begin in range(0, n, chunk):
        interval, u = knots.coordinates(t[begin : begin + chunk])
        powers = _powers(u)
        for d in range(4):
            out[d, begin : begin + chunk] = np.einsum("pi,ipk->ik", powers, polys[d][interval])
    return out, knots


# ---------------------------------------------------------------------------------------
# Finite differences


def _fornberg(offsets: FloatArray, max_order: int) -> FloatArray:
    """Finite-difference weights (B. Fornberg 1988), vectorised over stencils.

    Args:
        offsets: Stencil abscissae relative to the evaluation point, shape (P, M): column
            m is the stencil of evaluation point m.
        max_order: Highest derivative.

    Returns:
        Weights, shape (max_order + 1, P, M): derivative d at point m is
        ``Σ_j w[d, j, m] f(x_m + offsets[j, m])``.
    """
    points, rows = offsets.shape
    weights = np.zeros((max_order + 1, points, rows))
    weights[0, 0] = 1.0
    c1 = np.ones(rows)
    c4 = offsets[0].copy()
    for i in range(1, points):
        mn = min(i, max_order)
        c2 = np.ones(rows)
        c5 = c4
        c4 = offsets[i].copy()
        for j in range(i):
            c3 = offsets[i] - offsets[j]
            c2 = c2 * c3
            if j == i - 1:
                ratio = c1 / c2
                for k in range(mn, 0, -1):
                    weights[k, i] = ratio * (k * weights[k - 1, i - 1] - c5 * weights[k, i - 1])
                weights[0, i] = -ratio * c5 * weights[0, i - 1]
            inverse = 1.0 / c3
            for k in range(mn, 0, -1):
                weights[k, j] = (c4 * weights[k, j] - k * weights[k - 1, j]) * inverse
            weights[0, j] = c4 * weights[0, j] * inverse
        c1 = c2
    return weights


def _finite_values(t: FloatArray, x: FloatArray, points: int) -> FloatArray:
    """Derivatives 0..3 by `points`-point stencils (central; one-sided at the ends)."""
    n = t.shape[0]
    half = points // 2
    out = np.empty((4, n, x.shape[1]))
    out[0] = x
    if _is_uniform(t, _EXACT_RTOL):
        from scipy.ndimage import correlate1d

        step = _step(t)
        grid = np.arange(points, dtype=np.float64)
        table = _fornberg(grid[:, None] - grid[None, :], 3)  # column i: evaluate at node i
        for d in range(1, 4):
            correlate1d(x, table[d, :, half] / step**d, axis=0, output=out[d], mode="nearest")
            for i in range(half):
                out[d, i] = table[d, :, i] @ x[:points] / step**d
                out[d, n - half + i] = table[d, :, half + 1 + i] @ x[n - points :] / step**d
        return out
    scale = _step(t)
    chunk = 1 << 16
    for begin in range(0, n, chunk):
        index = np.arange(begin, min(begin + chunk, n))
        first = np.clip(index - half, 0, n - points)
        offsets = np.stack([(t[first + j] - t[index]) / scale for j in range(points)])
        weights = _fornberg(offsets, 3)
        for j in range(points):
            sample = x[first + j]
            for d in range(1, 4):
                if j == 0:
                    out[d, index] = weights[d, j, :, None] * sample
                else:
                    out[d, index] += weights[d, j, :, None] * sample
    for d in range(1, 4):
        out[d] /= scale**d
    return out


# ---------------------------------------------------------------------------------------
# Method cores shared by the public methods, auto and recorded


def _plugin_spectrum(
    t: FloatArray, x: FloatArray, sigma: float
) -> tuple[_Spectrum, FloatArray | None]:
    """Spectrum on a uniform grid (resampling non-uniform t); also the resampled x or None."""
    if _is_uniform(t, _UNIFORM_RTOL):
        return _signal_spectrum(x, _step(t), sigma), None
    grid = _uniform_grid(t)
    resampled = _resample(t, x, grid)
    return _signal_spectrum(resampled, _step(t), sigma), resampled


def _run_savgol(
    t: FloatArray, x: FloatArray, half: int, polyorder: int, resampled: FloatArray | None
) -> tuple[FloatArray, bool]:
    """SG derivatives 0..3 at t: (4, N, k), and whether t was resampled."""
    if _is_uniform(t, _UNIFORM_RTOL):
        return _savgol_uniform(x, _step(t), half, polyorder), False
    grid = _uniform_grid(t)
    on_grid = resampled if resampled is not None else _resample(t, x, grid)
    values = _savgol_uniform(on_grid, _step(t), half, polyorder)
    n, k = x.shape
    stacked = values.transpose(1, 0, 2).reshape(n, 4 * k)
    back = _resample(grid, stacked, t).reshape(n, 4, k).transpose(1, 0, 2)
    return np.ascontiguousarray(back), True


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


def _noise_after(choice: _Choice, step: float, sigma: float, order: int) -> float:
    """Std of the white position noise σ after the chosen filter's order-th derivative."""
    if choice.method == "spline":
        return sigma * math.sqrt(_spline_noise_gain(choice.cutoff, step, order))
    if choice.method == "savgol":
        kernel = _savgol_kernel(choice.half, choice.polyorder, step, order)
    else:
        half = choice.points // 2
        offsets = np.arange(-half, half + 1, dtype=np.float64)[:, None]
        kernel = _fornberg(offsets, 3)[order, :, 0] / step**order
    return sigma * float(np.sqrt(kernel @ kernel))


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


# ---------------------------------------------------------------------------------------
# Public methods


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
    The cutoff ω_c minimises the predicted acceleration error (module docstring); a noise
    level off by a factor of two costs at most about 1.5 in curvature error.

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
        cutoff_hz: Cutoff frequency in Hz (None: chosen from the noise).
        noise_std_m: Position-noise std in m (None: :func:`estimate_noise`).

    Recorded ``velocity`` and ``acceleration`` are not used.
    """
    opts = _options("spline", options)
    times, x, _, _ = _check_inputs(
        "spline", t, position, velocity, acceleration, METHOD_TABLE["spline"].min_samples
    )
    cutoff_hz = _positive("spline", "cutoff_hz", opts["cutoff_hz"])
    sigma, estimated = _noise("spline", times, x, opts["noise_std_m"])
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
    return _result(times, values, "spline", parameters, sigma)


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
    error (module docstring) unless given.

    Non-uniform t: positions are interpolated (cubic spline) onto a uniform grid of the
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
    sigma, estimated = _noise("savgol", times, x, opts["noise_std_m"])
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
    return _result(times, values, "savgol", parameters, sigma)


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
    values = _finite_values(times, x, points)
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
            times, x, how, ("m", "m/s")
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
    noise is estimated and the plug-in (module docstring) predicts the acceleration error
    of 7-point differences and of the best spline cutoff; finite is used on clean data
    (predicted error within 10 % of the spline's, or below 1e-4 of the acceleration
    itself), otherwise the spline, which the tests find within 1.5 times (in practice
    6 %) of the best-tuned spline or Savitzky–Golay curvature error.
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
    sigma, estimated = _noise("auto", times, x, opts["noise_std_m"])
    spec, resampled = _plugin_spectrum(times, x, sigma)
    choice, reason, predicted = _auto_choice(spec, _TARGET_ORDER)
    if v is not None:
        reason += "; recorded velocity not used (acceleration missing)"
    if a is not None:
        reason += "; recorded acceleration not used (velocity missing)"
    values, parameters = _apply_choice(times, x, choice, resampled, sigma)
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


def differentiate(
    t: ArrayLike,
    position: ArrayLike,
    *,
    method: str = "auto",
    velocity: ArrayLike | None = None,
    acceleration: ArrayLike | None = None,
    **options: Any,
) -> Derivatives:
    """Smoothed position, velocity, acceleration and jerk of sampled positions.

    Args:
        t: Time in s, shape (N,), strictly increasing (non-uniform allowed).
        position: Positions in m, shape (N, 3).
        method: "auto" (default), "spline", "savgol", "finite" or "recorded".
        velocity: Recorded velocity in m/s, shape (N, 3), or None.
        acceleration: Recorded acceleration in m/s², shape (N, 3), or None.
        **options: Options of the method (:data:`METHOD_TABLE`).

    Returns:
        The derivatives, the method used and the choices made.

    Raises:
        UsageError: For an unknown method or option, or a bad option value.
        DataError: For too few samples (the message gives the counts), wrong shapes,
            NaN or inf, or non-increasing t.
    """
    function: Callable[..., Derivatives] | None = (
        METHODS.get(method) if isinstance(method, str) else None
    )
    if function is None:
        raise UsageError(
            f"unknown differentiation method {method!r}; use one of {', '.join(METHODS)}"
        )
    return function(t, position, velocity=velocity, acceleration=acceleration, **options)
