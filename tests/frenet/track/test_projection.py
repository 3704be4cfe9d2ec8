"""Projection onto the centreline: exact offsets, monotone chainage, clipping, refusal.

The seed track's centreline has slope changes (kinks in z, from the linear superelevation
ramps) at the joints; a point h above a sag kink has two foot points 0.3 mm apart, so
chainages there are checked to 1 mm and elsewhere to 1e-6 m.
"""

from __future__ import annotations

import warnings

import numpy as np
import pytest

from frenet.errors import DataError, DataWarning
from frenet.track import MeasuredTrack, Section, Track, project


def _body_path(track: Track, s: np.ndarray, lateral: np.ndarray, height: np.ndarray) -> np.ndarray:
    state = track.evaluate(s)
    return state.position + lateral[:, None] * state.lateral + height[:, None] * state.up


def test_body_at_fixed_height_projects_to_zero_lateral_offset(
    seed: Track, away_from_joints
) -> None:
    s = np.linspace(0.0, 300.0, 30001)
    height = np.full(len(s), 0.457)
    points = _body_path(seed, s, np.zeros(len(s)), height)
    result = project(seed, points)
    assert np.abs(result.lateral_offset_m).max() <= 1e-6
    np.testing.assert_allclose(result.vertical_offset_m, 0.457, atol=1e-6)
    assert np.abs(result.s_track_m - s).max() < 1e-3
    clear = away_from_joints(s)
    assert np.abs(result.s_track_m[clear] - s[clear]).max() < 1e-6
    assert result.inside.all()
    np.testing.assert_array_equal(result.section, seed.locate(result.s_track_m))


def test_random_offsets_are_recovered(seed: Track, away_from_joints) -> None:
    rng = np.random.default_rng(7)
    s = rng.uniform(0.0, 300.0, 20000)
    lateral = rng.uniform(-1.5, 1.5, len(s))
    height = rng.uniform(-0.5, 1.5, len(s))
    result = seed.project(_body_path(seed, s, lateral, height))
    clear = away_from_joints(s, 0.01)
    np.testing.assert_allclose(result.s_track_m[clear], s[clear], atol=1e-6)
    np.testing.assert_allclose(result.lateral_offset_m, lateral, atol=1e-6)
    np.testing.assert_allclose(result.vertical_offset_m, height, atol=1e-6)


def test_tight_curve_projection_is_exact() -> None:
    track = Track(
        [
            Section("tangent", 20.0),
            Section("spiral", 30.0, "right", radius_m=60.0, superelevation_m=0.15),
            Section("curve", 80.0, "right", radius_m=60.0, superelevation_m=0.15),
        ],
        pivot="centreline",
    )
    rng = np.random.default_rng(3)
    s = rng.uniform(0.0, track.length, 5000)
    lateral = rng.uniform(-2.0, 2.0, len(s))
    height = rng.uniform(-0.5, 1.0, len(s))
    result = track.project(_body_path(track, s, lateral, height))
    np.testing.assert_allclose(result.s_track_m, s, atol=1e-6)
    np.testing.assert_allclose(result.lateral_offset_m, lateral, atol=1e-6)
    np.testing.assert_allclose(result.vertical_offset_m, height, atol=1e-6)


def test_forward_motion_gives_monotone_continuous_chainage(seed: Track) -> None:
    # Hunting: 16.45 m wavelength, 8 mm amplitude, at wheelset centre height.
    s = np.arange(0.0, 300.0, 0.015)  # 15 m/s at 1 kHz
    lateral = 0.008 * np.sin(2 * np.pi * s / 16.45)
    result = project(seed, _body_path(seed, s, lateral, np.full(len(s), 0.457)))
    steps = np.diff(result.s_track_m)
    assert steps.min() > 0.0
    assert steps.max() < 0.015 * 1.001  # no jump at the joints
    assert list(np.unique(result.section)) == [0, 1, 2, 3, 4]


def test_trajectory_beyond_both_ends_is_clipped_with_a_warning(seed: Track) -> None:
    start, end = seed.evaluate([0.0, 300.0]).position
    tangent = seed.evaluate([0.0, 300.0]).tangent
    before = start + np.linspace(-3.0, -0.5, 6)[:, None] * tangent[0]
    on_track = _body_path(seed, np.linspace(0.0, 300.0, 100), np.full(100, 0.2), np.full(100, 0.3))
    after = end + np.linspace(0.5, 2.0, 4)[:, None] * tangent[1] + [0.0, 0.0, 0.3]
    points = np.concatenate([before, on_track, after])
    with pytest.warns(
        DataWarning,
        match=(
            r"track 'seed-300m': 6 samples before its start \(up to 3\.00 m\) and "
            r"4 samples after its end \(up to 2\.00 m\) are outside the track; "
            r"their track coordinates are NaN"
        ),
    ):
        result = project(seed, points)
    assert np.isnan(result.s_track_m[:6]).all()
    assert np.isnan(result.s_track_m[-4:]).all()
    assert not result.inside[:6].any()
    assert not result.inside[-4:].any()
    assert (result.section[:6] == -1).all()
    np.testing.assert_allclose(result.s_track_m[6:-4], np.linspace(0.0, 300.0, 100), atol=1e-6)
    np.testing.assert_allclose(
        result.lateral_offset_m, np.r_[np.zeros(6), np.full(100, 0.2), np.zeros(4)], atol=1e-9
    )
    np.testing.assert_allclose(result.vertical_offset_m[-4:], 0.3, atol=1e-9)


def test_point_far_from_the_track_is_refused(seed: Track) -> None:
    s = np.linspace(0.0, 300.0, 200)
    lateral = np.zeros(len(s))
    lateral[120] = 5.0
    points = _body_path(seed, s, lateral, np.zeros(len(s)))
    with pytest.raises(
        DataError, match=r"^sample 120 is 5\.00 m from the track centreline \(limit 2\.5 m\)$"
    ):
        project(seed, points)
    lateral[150] = -3.0
    with pytest.raises(DataError, match=r"sample 120 is 5\.00 m .*; 1 more samples exceed it"):
        project(seed, _body_path(seed, s, lateral, np.zeros(len(s))))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        wide = project(seed, points, max_offset_m=6.0)
    assert wide.lateral_offset_m[120] == pytest.approx(5.0, abs=1e-6)


def test_far_point_beyond_an_end_is_refused_too(seed: Track) -> None:
    start = seed.evaluate([0.0])
    point = start.position - 2.0 * start.tangent + 4.0 * start.lateral
    with pytest.raises(DataError, match=r"sample 0 is 4\.00 m from the track centreline"):
        project(seed, point)


def test_bad_points_are_refused(seed: Track) -> None:
    with pytest.raises(DataError, match=r"shape \(N, 3\), got \(4,\)"):
        project(seed, np.zeros(4))
    points = np.zeros((3, 3))
    points[2, 1] = np.nan
    with pytest.raises(DataError, match="sample 2 holds NaN"):
        project(seed, points)


def test_points_too_far_for_the_tree_are_refused(seed: Track) -> None:
    # Beyond ~1e154 m the KD-tree's squared distance overflows (no nearest knot).
    points = np.zeros((4, 3))
    points[:, 0] = [10.0, 20.0, 30.0, 1e160]
    with pytest.raises(
        DataError, match=r"^sample 3 is about 1e\+160 m from the track centreline \(limit 2\.5 m\)$"
    ):
        project(seed, points)
    points[3] = [-1e300, 1e300, 1e300]
    with pytest.raises(DataError, match=r"^sample 3 is about 1\.73e\+300 m from the track"):
        project(seed, points)
    points[3] = [0.0, 1e100, 0.0]
    with pytest.raises(DataError, match=r"^sample 3 is 1e\+100 m from the track centreline"):
        project(seed, points)


def test_knot_table_is_bounded(seed: Track, monkeypatch: pytest.MonkeyPatch) -> None:
    from frenet.track import projection

    s = np.linspace(0.0, 300.0, 301)
    points = _body_path(seed, s, np.full(len(s), 0.3), np.full(len(s), 0.2))
    monkeypatch.setattr(projection, "_MAX_KNOTS", 40)
    coarse = Track(seed.sections, cant_reference_m=1.435, cant_rule="tangent")  # a new table
    result = project(coarse, points)
    assert len(projection._table(coarse).s) <= 40 + 1 + len(seed.section_starts_m)
    np.testing.assert_allclose(result.lateral_offset_m, 0.3, atol=1e-6)
    np.testing.assert_allclose(result.s_track_m, s, atol=1e-3)


def test_centreline_without_plan_direction_is_refused() -> None:
    shaft = MeasuredTrack(
        np.column_stack([np.zeros(6), np.zeros(6), np.arange(6.0)]), np.arange(6.0), name="shaft"
    )
    with pytest.raises(DataError, match=r"^track 'shaft': the centreline's plan direction"):
        project(shaft, np.zeros((1, 3)))
