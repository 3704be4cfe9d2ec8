"""Noise estimate and the plug-in error model that chooses each method's smoothing level.

:func:`estimate_noise` gives the position noise σ; :func:`_plugin_spectrum` the signal
spectrum; the ``_best_*`` and ``_*_mse`` functions predict the interior error of each
candidate from its exact frequency response and noise gain, and :func:`_noise_after`
the noise left in each derivative (the steps are in :mod:`frenet.differentiate`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from frenet.differentiate._common import (
    _EXACT_RTOL,
    _UNIFORM_RTOL,
    FloatArray,
    IntArray,
    _centred,
    _float_array,
    _is_uniform,
    _step,
)
from frenet.differentiate._finite import _fornberg
from frenet.differentiate._savgol import _resample, _savgol_kernel, _uniform_grid
from frenet.differentiate._spline import _SPLINE_PENALTY, _spline_noise_gain
from frenet.errors import DataError

_NOISE_ORDERS = (4, 8)  # divided-difference orders of estimate_noise
_MAD_TO_STD = 1.482602218505602  # 1 / Φ⁻¹(3/4)
_SEGMENT = 65536  # longest Welch segment of the plug-in spectrum
_FALSE_ALARM = 1e-5  # chance that pure noise shows one spurious signal bin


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
        DataError: On wrong shapes, NaN or inf, values beyond ±1e15, or non-increasing t.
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
    values, _ = _centred(values)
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


@dataclass(frozen=True)
class _Spectrum:
    """Signal part of the position spectrum on a uniform grid (see :mod:`frenet.differentiate`)."""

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


def _plugin_spectrum(
    t: FloatArray, x: FloatArray, sigma: float
) -> tuple[_Spectrum, FloatArray | None]:
    """Spectrum on a uniform grid (resampling non-uniform t); also the resampled x or None."""
    if _is_uniform(t, _UNIFORM_RTOL):
        return _signal_spectrum(x, _step(t), sigma), None
    grid = _uniform_grid(t)
    resampled = _resample(t, x, grid)
    return _signal_spectrum(resampled, _step(t), sigma), resampled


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
