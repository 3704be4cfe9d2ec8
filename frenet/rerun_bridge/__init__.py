"""Rerun recordings and live streams of analysis results (rerun-sdk ≥ 0.41, imported here only).

Bulk results go through :func:`log_results` (whole columns with ``send_columns``), saved by
:func:`save_rrd` or streamed to a running viewer by :func:`stream_results`. A simulator
streams while it integrates through :class:`LiveLogger`, whose per-sample ``log`` calls are
throttled by a :class:`Throttle` (a rate cap and a share of the wall time) and sent in
batches.

The code lives in private modules: ``_layout`` (options, timelines, colours, the time series
views, decimation and the blueprint), ``_bulk`` (:func:`log_results` and its sinks) and
``_live`` (:class:`Throttle`, :class:`LiveLogger`); ``_live`` and ``_bulk`` build on
``_layout``, ``_live`` also on ``_bulk`` for the track and the sinks.

Entity layout (``{body}`` is the escaped body name):

=====================================  =====================================================
``/world``                             3D scene, right-handed, z up, metres
``/world/track/centreline``            centreline, one line strip per section, coloured by
                                       kind (tangent grey, spiral orange, curve red)
``/world/track/rails``                 left and right rail, ``c ± (G/2) L``
``/world/bodies/{body}/trajectory``    the body's path (static line strip)
``/world/bodies/{body}/position``      current position, a point over time
``/world/bodies/{body}/frenet_frame``  t (red), n_s (green), b (blue) on the current sample,
                                       each :attr:`RerunOptions.frame_arrow_m` long
``/world/bodies/{body}/forces``        the centrifugal force drawn outward,
                                       −sign(κ_s) m ṡ²/R n_s (orange), the motion-plane
                                       gravity component m g cosθ sinφ n_s (violet) and
                                       their sum (white), from 0.5 m (sum 0.8 m) above the
                                       body, :attr:`RerunOptions.force_arrow_m_per_kilonewton`
                                       long per kN: at balance orange and violet are equal
                                       and opposite
``/series/{body}/{plot}/{series}``     time series, one entity per series (see
                                       :data:`SERIES_PLOTS`); angles in degrees, offsets in
                                       mm; ``bank_deg/flagged`` marks the samples whose φ
                                       is not shown
``/info``                              Markdown notes: views, colours, scales, ranges,
                                       hidden samples, decimation, the toolkit version
=====================================  =====================================================

Timelines: ``time`` (a duration, seconds since the earliest body's first sample, from the
trajectories' ``start_ns`` when the results carry them) and ``distance_m`` (a sequence in
whole metres: the track chainage ``s_track_m`` where the results have it, filled across
gaps by interpolation, otherwise the arc length ``s_m``). Series are indexed by their own
body's distance; the 3D entities by the first body's distance at the same instant, so that
on ``distance_m`` the bodies keep their places in the scene.

Blueprint (:func:`results_blueprint`): a camera following the first body at a few metres
(``EyeControls3D`` tracking its position), the whole track from above and the notes on the
left; on the right the wheelsets and the other bodies compared (:data:`COMPARE_PLOTS`, one
colour per body), a wheel contact tab when the per-wheel channels exist (a simulated
wheelset's, read from its trajectory's metadata), and one tab per body; each legend in the
corner where it hides the fewest samples. The time panel
opens on ``distance_m``. Each plot opens on a robust range
(:func:`frenet.display.robust_range`: the 1st–99th percentile plus 10 %, the widest over
its series); radii and balance speeds are drawn at most at
:attr:`RerunOptions.radius_ceiling_m` and :attr:`RerunOptions.balance_speed_ceiling_mps`.
Motion-plane quantities are not shown (gaps) at samples the ``flags`` column does not let
through (:mod:`frenet.display`), tangent quantities at stationary ones. Lateral offsets whose
median exceeds 100 mm (side frames) are drawn about their rounded median, said in the legend.

Rerun keeps 3D positions and vectors as float32 (about 0.02 mm at 300 m from the origin)
and scalars as float64.

Decimation (said in ``/info`` and in the recording property ``frenet``): arrows are logged
on every k-th sample so that a body has at most :attr:`RerunOptions.max_arrow_samples`
rows; positions and the trajectory strip likewise take every k-th sample up to their caps;
a time series longer than :attr:`RerunOptions.max_series_rows` keeps, per bucket of
consecutive samples, the samples holding the bucket's minimum and maximum (an envelope
that keeps peaks and spikes). Runs within the caps are logged sample by sample.
"""

from __future__ import annotations

from frenet.rerun_bridge._bulk import (
    BodyDecimation,
    RerunSummary,
    log_results,
    save_rrd,
    stream_results,
)
from frenet.rerun_bridge._layout import (
    COMPARE_PLOTS,
    SERIES_PLOTS,
    Cameras,
    ComparePlot,
    RerunOptions,
    SeriesPlot,
    SeriesSpec,
    envelope_indices,
    results_blueprint,
    stride_for,
)
from frenet.rerun_bridge._layout import (
    DISTANCE_TIMELINE as DISTANCE_TIMELINE,
)
from frenet.rerun_bridge._layout import (
    TIME_TIMELINE as TIME_TIMELINE,
)
from frenet.rerun_bridge._live import LiveLogger, Throttle

__all__ = [
    "COMPARE_PLOTS",
    "SERIES_PLOTS",
    "BodyDecimation",
    "Cameras",
    "ComparePlot",
    "LiveLogger",
    "RerunOptions",
    "RerunSummary",
    "SeriesPlot",
    "SeriesSpec",
    "Throttle",
    "envelope_indices",
    "log_results",
    "results_blueprint",
    "save_rrd",
    "stream_results",
    "stride_for",
]
