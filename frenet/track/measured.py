"""Measured track: a surveyed centreline (s, x, y, z and optional cant), smoothed by splines.

Each coordinate, and the cant, is fitted against s by a cubic smoothing spline
(:func:`scipy.interpolate.make_smoothing_spline`), which minimises
``Σ (y_i − f(s_i))² + λ ∫ f''² ds``. The spline gives the position and its first two
derivatives anywhere on the track, so a measured track offers the same interface as a
designed one (:class:`frenet.track.base.TrackModel`); its curvature is continuous.

Smoothing: ``smoothing_wavelength_m=None`` (default) chooses λ per coordinate by
generalised cross-validation. A wavelength ``λ_c`` instead sets ``λ = (λ_c/2π)⁴ / Δs``
(Δs the median sample spacing), the smoothing spline's half-power wavelength:
undulations of that wavelength keep half their amplitude, longer ones pass, shorter
ones are removed.

The chainage is the file's s column shifted to start at 0 (cumulative 3-D chord length
when there is no s column). The cant is the signed superelevation in m: positive when the
right rail is higher (a left-hand curve), as in :mod:`frenet.track.sections`, measured
over the cant reference (rail-head centre distance, default gauge + 0.065 m) with the cant
rule of :mod:`frenet.track.base`. The
centreline heights are used as measured (no pivot is applied). The whole centreline is
one section labelled ``"0:measured"``.

CSV layout: a header row naming the columns (case-insensitive): ``s`` or ``s_m``
(optional), ``x``/``x_m``, ``y``/``y_m``, ``z``/``z_m``, and optionally ``cant``,
``cant_m`` or ``superelevation_m``; other columns are ignored, lines starting with ``#``
and blank lines are skipped.
"""

from __future__ import annotations

import csv
import math
import os
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from frenet.errors import DataError, shorten
from frenet.track.base import (
    DEFAULT_GAUGE_M,
    MAX_COORDINATE_M,
    MAX_GAUGE_M,
    MAX_TRACK_LENGTH_M,
    CantRule,
    FloatArray,
    Projection,
    TrackState,
    bank_angle,
    cant_problem,
    canted_frame,
    check_chainage,
    default_cant_reference_m,
)
from frenet.track.document import (
    COMMON_FIELDS,
    check_fields,
    field_name,
    finite_number,
    read_header,
)
from frenet.track.projection import DEFAULT_MAX_OFFSET_M, project

__all__ = ["MeasuredTrack", "read_centreline_csv"]

_MIN_SAMPLES = 5
_COLUMN_NAMES: dict[str, tuple[str, ...]] = {
    "s": ("s", "s_m"),
    "x": ("x", "x_m"),
    "y": ("y", "y_m"),
    "z": ("z", "z_m"),
    "cant": ("cant", "cant_m", "superelevation_m"),
}
_LABELS = ("0:measured",)
#: Header cells a message quotes.
_HEADER_SHOWN = 8
#: Fields of a measured-track document and of its ``centreline``.
_FIELDS = (*COMMON_FIELDS, "smoothing_wavelength_m", "centreline")
_CENTRELINE_FIELDS = ("s_m", "x_m", "y_m", "z_m", "cant_m")


def _smoothing_spline(s: FloatArray, values: FloatArray, lam: float | None, where: str) -> Any:
    """Return the cubic smoothing spline of ``values`` (N,) over ``s`` (N,) in m.

    Raises:
        DataError: Starting with ``where``, if scipy cannot fit it, or its arithmetic
            overflows or divides by zero (samples packed too close for float64).
    """
    from scipy.interpolate import make_smoothing_spline

    try:
        with np.errstate(divide="raise", over="raise", invalid="raise"):
            return make_smoothing_spline(s, values, lam=lam)
    except (ValueError, FloatingPointError) as error:  # also numpy's LinAlgError
        raise DataError(
            f"{where}: cannot fit the smoothing spline ({shorten(str(error))})"
        ) from None


def _check_samples(values: FloatArray, label: str, where: str, *, bounded: bool = True) -> None:
    """Refuse non-finite samples, and with ``bounded`` values beyond ±:data:`MAX_COORDINATE_M`.

    Args:
        values: One row per sample, (N,) or (N, 3), in m.
        label: Name of the array in the message.
        where: Start of the message, e.g. ``"track 'survey'"``.
        bounded: Whether to check the coordinate bound.

    Raises:
        DataError: Naming the first bad sample.
    """
    rows = values.reshape(len(values), -1)
    bad = ~np.isfinite(rows).all(axis=1)
    if bad.any():
        raise DataError(
            f"{where}: {label} holds NaN or inf (first at sample {int(np.argmax(bad))})"
        )
    if not bounded:
        return
    huge = (np.abs(rows) > MAX_COORDINATE_M).any(axis=1)
    if huge.any():
        raise DataError(
            f"{where}: {label} holds a value beyond ±{MAX_COORDINATE_M:g} m "
            f"(first at sample {int(np.argmax(huge))})"
        )


class MeasuredTrack:
    """A measured centreline with optional cant, smoothed by cubic splines.

    Args:
        position_m: Centreline positions in m, (N, 3), N ≥ 5, in running order.
        s_m: Chainage of each sample in m, (N,), strictly increasing; None for the
            cumulative chord length.
        cant_m: Signed superelevation in m, (N,) (positive: right rail raised), or None
            for none.
        gauge_m: Gauge in m.
        smoothing_wavelength_m: Half-power wavelength of the smoothing in m, or None for
            generalised cross-validation (see the module docstring).
        name: Track name, used in messages.
        cant_reference_m: Cant reference b in m (rail-head centre distance); None for
            gauge + 0.065.
        cant_rule: ``"sine"`` (sin φ_t = h/b, default) or ``"tangent"`` (tan φ_t = h/b).

    Raises:
        DataError: If the arrays have the wrong shape, hold NaN, s does not increase or
            the smoothing wavelength is not positive.
    """

    def __init__(
        self,
        position_m: ArrayLike,
        s_m: ArrayLike | None = None,
        cant_m: ArrayLike | None = None,
        *,
        gauge_m: float = DEFAULT_GAUGE_M,
        smoothing_wavelength_m: float | None = None,
        name: str = "measured",
        cant_reference_m: float | None = None,
        cant_rule: CantRule = "sine",
    ) -> None:
        where = f"track {shorten(name)}"
        position = np.array(position_m, dtype=np.float64)
        if position.ndim != 2 or position.shape[1] != 3 or len(position) < _MIN_SAMPLES:
            raise DataError(
                f"{where}: centreline must have shape (N, 3) with N >= {_MIN_SAMPLES}, "
                f"got {position.shape}"
            )
        count = len(position)
        _check_samples(position, "position", where)
        if s_m is None:
            s = np.concatenate(
                [[0.0], np.cumsum(np.linalg.norm(np.diff(position, axis=0), axis=1))]
            )
        else:
            s = np.array(s_m, dtype=np.float64)
        cant = None if cant_m is None else np.array(cant_m, dtype=np.float64)
        for label, values in (("s", s), ("cant", cant)):
            if values is None:
                continue
            if values.shape != (count,):
                raise DataError(f"{where}: {label} must have shape ({count},), got {values.shape}")
            _check_samples(values, label, where, bounded=label == "s" and s_m is not None)
        steps = np.diff(s)
        if (steps <= 0).any():
            row = int(np.argmax(steps <= 0)) + 1
            raise DataError(
                f"{where}: s must be strictly increasing; sample {row} has "
                f"s = {float(s[row])!r} m after {float(s[row - 1])!r} m"
            )
        if s[-1] - s[0] > MAX_TRACK_LENGTH_M:
            raise DataError(
                f"{where}: s: the centreline is {s[-1] - s[0]:.6g} m long, more than the limit "
                f"of {MAX_TRACK_LENGTH_M:g} m ({MAX_TRACK_LENGTH_M / 1000:g} km)"
            )
        if not (math.isfinite(gauge_m) and gauge_m > 0):
            raise DataError(f"{where}: gauge_m: must be > 0, got {gauge_m!r}")
        if gauge_m > MAX_GAUGE_M:
            raise DataError(f"{where}: gauge_m: must be at most {MAX_GAUGE_M:g} m, got {gauge_m!r}")
        reference = (
            default_cant_reference_m(gauge_m) if cant_reference_m is None else cant_reference_m
        )
        problem = cant_problem(gauge_m, reference, cant_rule)
        if problem is not None:
            raise DataError(f"{where}: {problem[0]}: {problem[1]}")
        if cant is not None and (np.abs(cant) >= reference).any():
            raise DataError(
                f"{where}: cant: must be smaller than cant_reference_m ({reference:g} m)"
            )
        if smoothing_wavelength_m is not None and not (
            math.isfinite(smoothing_wavelength_m) and smoothing_wavelength_m > 0
        ):
            raise DataError(
                f"{where}: smoothing_wavelength_m: must be > 0 (or None), "
                f"got {smoothing_wavelength_m!r}"
            )
        if smoothing_wavelength_m is not None and smoothing_wavelength_m > MAX_TRACK_LENGTH_M:
            raise DataError(
                f"{where}: smoothing_wavelength_m: must be at most {MAX_TRACK_LENGTH_M:g} m, "
                f"got {smoothing_wavelength_m!r}"
            )
        self._name = str(name)
        self._gauge_m = float(gauge_m)
        self._cant_reference_m = float(reference)
        self._cant_rule: CantRule = cant_rule
        self._smoothing = smoothing_wavelength_m
        self._samples_s = s.copy()
        self._samples_position = position
        self._samples_cant = cant
        for array in (self._samples_s, self._samples_position, self._samples_cant):
            if array is not None:
                array.setflags(write=False)
        chainage = s - s[0]
        lam = None
        if smoothing_wavelength_m is not None:
            lam = (smoothing_wavelength_m / (2 * np.pi)) ** 4 / float(np.median(np.diff(chainage)))
            if not math.isfinite(lam):
                raise DataError(
                    f"{where}: smoothing_wavelength_m: {smoothing_wavelength_m!r} m is too long "
                    "for the sample spacing"
                )
        from scipy.interpolate import BSpline

        fits = [
            _smoothing_spline(chainage, position[:, axis], lam, f"{where}: {axis_name}")
            for axis, axis_name in enumerate("xyz")
        ]
        self._position = BSpline(fits[0].t, np.column_stack([fit.c for fit in fits]), fits[0].k)
        self._d1 = self._position.derivative(1)
        self._d2 = self._position.derivative(2)
        self._cant = (
            None if cant is None else _smoothing_spline(chainage, cant, lam, f"{where}: cant")
        )
        self._length = float(chainage[-1])
        self._starts = np.zeros(1)
        self._starts.setflags(write=False)

    @classmethod
    def from_csv(
        cls,
        path: str | os.PathLike[str],
        *,
        gauge_m: float = DEFAULT_GAUGE_M,
        smoothing_wavelength_m: float | None = None,
        name: str | None = None,
    ) -> MeasuredTrack:
        """Read a centreline CSV (layout in the module docstring).

        Args:
            path: The CSV file.
            gauge_m: Gauge in m.
            smoothing_wavelength_m: Half-power smoothing wavelength in m, or None (GCV).
            name: Track name; the file stem by default.

        Raises:
            DataError: If the file cannot be read or a column or value is bad; the message
                names the file, line and column.
        """
        columns = read_centreline_csv(path)
        position = np.column_stack([columns["x"], columns["y"], columns["z"]])
        try:
            return cls(
                position,
                columns.get("s"),
                columns.get("cant"),
                gauge_m=gauge_m,
                smoothing_wavelength_m=smoothing_wavelength_m,
                name=Path(path).stem if name is None else name,
            )
        except DataError as error:
            raise DataError(f"{os.fspath(path)}: {error}") from None

    # -- public interface ---------------------------------------------------------------

    @property
    def name(self) -> str:
        """Track name."""
        return self._name

    @property
    def length(self) -> float:
        """Length in m (largest chainage)."""
        return self._length

    @property
    def gauge_m(self) -> float:
        """Gauge in m."""
        return self._gauge_m

    @property
    def cant_reference_m(self) -> float:
        """Cant reference b in m (rail-head centre distance)."""
        return self._cant_reference_m

    @property
    def cant_rule(self) -> CantRule:
        """``"sine"`` (sin φ_t = h/b) or ``"tangent"`` (tan φ_t = h/b)."""
        return self._cant_rule

    @property
    def smoothing_wavelength_m(self) -> float | None:
        """Half-power smoothing wavelength in m, or None for cross-validation."""
        return self._smoothing

    @property
    def section_starts_m(self) -> FloatArray:
        """Start chainage of the single section, ``[0.0]``."""
        return self._starts

    @property
    def section_labels(self) -> tuple[str, ...]:
        """``("0:measured",)``."""
        return _LABELS

    def evaluate(self, s: ArrayLike) -> TrackState:
        """Return the smoothed track geometry at chainages ``s`` in m (scalar or (N,)).

        Raises:
            DataError: If a chainage is not finite or lies outside the track.
        """
        values = check_chainage(s, self._length, self._name)
        d1 = np.asarray(self._d1(values), dtype=np.float64)
        d2 = np.asarray(self._d2(values), dtype=np.float64)
        plan_speed_sq = d1[:, 0] ** 2 + d1[:, 1] ** 2
        curvature = (d1[:, 0] * d2[:, 1] - d1[:, 1] * d2[:, 0]) / plan_speed_sq**1.5
        cant = (
            np.zeros(len(values))
            if self._cant is None
            else np.asarray(self._cant(values), dtype=np.float64)
        )
        bank = bank_angle(cant, self._cant_reference_m, self._cant_rule)
        tangent, lateral, up = canted_frame(d1, bank)
        return TrackState(
            s_m=values,
            position=np.asarray(self._position(values), dtype=np.float64),
            tangent=tangent,
            lateral=lateral,
            up=up,
            curvature_1pm=curvature,
            heading_rad=np.arctan2(d1[:, 1], d1[:, 0]),
            superelevation_m=cant,
            bank_rad=bank,
            section=np.zeros(len(values), dtype=np.intp),
            section_labels=_LABELS,
            dposition_ds=d1,
            d2position_ds2=d2,
        )

    def project(
        self, points: ArrayLike, *, max_offset_m: float = DEFAULT_MAX_OFFSET_M
    ) -> Projection:
        """Project points (N, 3) onto the centreline; see :func:`frenet.track.project`.

        Args:
            points: Points in m, (N, 3).
            max_offset_m: Largest accepted distance from the centreline in m.

        Returns:
            Chainage and lateral and vertical offsets in m, section and inside flag,
            each (N,).
        """
        return project(self, points, max_offset_m=max_offset_m)

    def to_dict(self) -> dict[str, Any]:
        """Return the track-file mapping: the raw samples and the smoothing setting."""
        centreline: dict[str, list[float]] = {
            "s_m": self._samples_s.tolist(),
            "x_m": self._samples_position[:, 0].tolist(),
            "y_m": self._samples_position[:, 1].tolist(),
            "z_m": self._samples_position[:, 2].tolist(),
        }
        if self._samples_cant is not None:
            centreline["cant_m"] = self._samples_cant.tolist()
        return {
            "format": "frenet-track",
            "version": 1,
            "name": self._name,
            "gauge_m": self._gauge_m,
            "cant_reference_m": self._cant_reference_m,
            "cant_rule": self._cant_rule,
            "smoothing_wavelength_m": self._smoothing,
            "centreline": centreline,
        }

    @classmethod
    def from_dict(
        cls, data: Any, *, source: str = "track", default_name: str = "track"
    ) -> MeasuredTrack:
        """Build a measured track from a track-file mapping (schema in :mod:`frenet.track.files`).

        Args:
            data: The decoded track document.
            source: Name that starts error messages, e.g. the file name.
            default_name: Track name when the document has none.

        Raises:
            DataError: ``"<source>: <field path>: <problem>"`` for the first bad field.
        """
        header = read_header(data, source, default_name)
        if not header.measured:
            raise DataError(f"{source}: centreline: required for a measured track")
        check_fields(data, _FIELDS, f"{source}: ")
        centreline = data["centreline"]
        if not isinstance(centreline, Mapping):
            raise DataError(
                f"{source}: centreline: must be a mapping, got {type(centreline).__name__}"
            )
        check_fields(centreline, _CENTRELINE_FIELDS, f"{source}: centreline.")
        columns: dict[str, list[float]] = {}
        for key in ("x_m", "y_m", "z_m", "s_m", "cant_m"):
            if key not in centreline:
                if key in ("x_m", "y_m", "z_m"):
                    raise DataError(f"{source}: centreline.{key}: required")
                continue
            values = centreline[key]
            if not isinstance(values, list):
                raise DataError(f"{source}: centreline.{key}: must be a list of numbers")
            bound = math.inf if key == "cant_m" else MAX_COORDINATE_M
            columns[key] = [
                finite_number(value, f"{source}: centreline.{key}[{i}]", low=-bound, high=bound)
                for i, value in enumerate(values)
            ]
            if len(columns[key]) != len(columns.get("x_m", columns[key])):
                raise DataError(
                    f"{source}: centreline.{key}: has {len(columns[key])} values, "
                    f"x_m has {len(columns['x_m'])}"
                )
        smoothing = data.get("smoothing_wavelength_m")
        if smoothing is not None:
            smoothing = finite_number(smoothing, f"{source}: smoothing_wavelength_m")
        try:
            return cls(
                list(zip(columns["x_m"], columns["y_m"], columns["z_m"], strict=True)),
                columns.get("s_m"),
                columns.get("cant_m"),
                gauge_m=header.gauge_m,
                smoothing_wavelength_m=smoothing,
                name=header.name,
                cant_reference_m=header.cant_reference_m,
                cant_rule=header.cant_rule,
            )
        except DataError as error:
            raise DataError(f"{source}: centreline: {error}") from None

    def __repr__(self) -> str:
        return f"MeasuredTrack({self._name!r}, {len(self._samples_s)} samples, {self._length:g} m)"


def read_centreline_csv(path: str | os.PathLike[str]) -> dict[str, FloatArray]:
    """Read the columns s (if present), x, y, z and cant (if present) of a centreline CSV.

    Returns:
        Arrays keyed ``"s"``, ``"x"``, ``"y"``, ``"z"``, ``"cant"`` (those present), (N,).

    Raises:
        DataError: If the file cannot be read, a required column is missing, a value is
            not a number or s does not increase (the message names the file, line and
            column).
    """
    where = os.fspath(path)
    try:
        with open(path, newline="", encoding="utf-8-sig") as handle:
            rows = [
                (number, row)
                for number, row in enumerate(csv.reader(handle), start=1)
                if row and any(cell.strip() for cell in row) and not row[0].lstrip().startswith("#")
            ]
    except (OSError, UnicodeDecodeError, csv.Error) as error:
        raise DataError(f"{where}: cannot read centreline CSV ({error})") from None
    if not rows:
        raise DataError(f"{where}: empty centreline CSV (needs a header row s, x, y, z[, cant])")
    header = [cell.strip().lower() for cell in rows[0][1]]
    found: dict[str, int] = {}
    for key, names in _COLUMN_NAMES.items():
        matches = [index for index, cell in enumerate(header) if cell in names]
        if len(matches) > 1:
            raise DataError(
                f"{where}: more than one {key} column "
                f"({', '.join(field_name(header[i]) for i in matches)})"
            )
        if matches:
            found[key] = matches[0]
        elif key in ("x", "y", "z"):
            shown = [field_name(cell) for cell in header[:_HEADER_SHOWN]]
            more = ", …" if len(header) > _HEADER_SHOWN else ""
            raise DataError(f"{where}: missing column {key!r} (header: {', '.join(shown)}{more})")
    columns: dict[str, list[float]] = {key: [] for key in found}
    for number, row in rows[1:]:
        for key, index in found.items():
            if index >= len(row):
                raise DataError(
                    f"{where}: line {number}: missing value for column {shorten(header[index])}"
                )
            cell = row[index].strip()
            try:
                columns[key].append(float(cell))
            except ValueError:
                raise DataError(
                    f"{where}: line {number}, column {shorten(header[index])}: {shorten(cell)} "
                    "is not a number"
                ) from None
    arrays = {key: np.asarray(values, dtype=np.float64) for key, values in columns.items()}
    if "s" in arrays:
        steps = np.diff(arrays["s"])
        if (steps <= 0).any():
            sample = int(np.argmax(steps <= 0)) + 1
            raise DataError(
                f"{where}: line {rows[sample + 1][0]}, column {shorten(header[found['s']])}: "
                f"s = {float(arrays['s'][sample])!r} m does not increase "
                f"(previous {float(arrays['s'][sample - 1])!r} m)"
            )
    return arrays
