"""The three-piece and Y25 bogies on seed-300m at 17.4 m/s, against the seed's account.

Seed 003 ch. 9 (PHYSICS.md "Seed findings"): flange contact in the curve for both bogies
although they run at the balance speed (three-piece: front wheelset only in the second
spiral, rear wheelset's left wheel over much of the first spiral and the whole curve;
Y25: only the front wheelset, right wheel); angle of attack roughly linear on the spirals,
near constant in the curve, with spikes at the section joints, 0–1.5° (largest 1.4°);
the three-piece's centrifugal-force index spikes to about 7700 N at the end of the second
spiral while the Y25's follows the track-based trend; the three-piece front wheelset and
the Y25 rear wheelset show the most Frenet bank angle oscillation.

Angle of attack (docs/physics.md, eq. 6.10): ``angle_of_attack_rad`` is the wheelset's yaw
against the track tangent from its orientation, as railway practice uses it and as the seed
plots it, constant and non-zero in the curve; ``velocity_angle_rad`` is the centre's
velocity against the tangent, small because the centre follows the track once the
wheelset has settled.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from frenet.analysis import Results
from frenet.sim.bogie_run import BODY_CHANNELS, WHEELSET_SUSPENSION_CHANNELS
from frenet.sim.recording import CHANNELS
from frenet.trajectory import Recording

GRAVITY = 9.80665
WHEELSETS = ("wheelset_front", "wheelset_rear")
SEED_ANGLE_OF_ATTACK_MAX_DEG = 1.5
SEED_INDEX_SPIKE_N = 7700.0


def _sections(recording: Recording, results: Results, name: str) -> dict[str, dict[str, float]]:
    """Per-section numbers of one wheelset (degrees for angles, s and m for contact);
    ``python benchmarks/sim_validation.py`` prints these and more as tables."""
    frame = results.frames[name]
    channels = recording[name].metadata["channels"]
    section = frame["section"].to_numpy()
    chainage = frame["s_track_m"].to_numpy()
    dt = float(np.median(np.diff(recording[name].t)))
    yaw = np.degrees(frame["angle_of_attack_rad"].to_numpy())
    drift = np.degrees(frame["velocity_angle_rad"].to_numpy())
    phi = np.degrees(np.abs(frame["phi_rad"].to_numpy()))
    numbers = {}
    for label in recording.track.section_labels:
        m = section == label
        row: dict[str, float] = {
            "yaw_mean": float(yaw[m].mean()),
            "yaw_max": float(np.abs(yaw[m]).max()),
            "yaw_std": float(yaw[m].std()),
            "yaw_r": float(np.corrcoef(chainage[m], yaw[m])[0, 1]) if yaw[m].std() > 0 else 0.0,
            "drift_max": float(np.abs(drift[m]).max()),
            "phi_nan": float(np.isnan(phi[m]).mean()),
            "phi_p95": float(np.nanpercentile(phi[m], 95))
            if np.isfinite(phi[m]).any()
            else math.nan,
        }
        for side in ("left", "right"):
            contact = channels[f"flange_contact_{side}"][m]
            row[f"flange_{side}_s"] = float(contact.sum()) * dt
            row[f"flange_{side}_fraction"] = float(contact.mean())
            row[f"flange_{side}_from"] = (
                float(chainage[m][contact].min()) if contact.any() else math.nan
            )
            row[f"flange_{side}_to"] = (
                float(chainage[m][contact].max()) if contact.any() else math.nan
            )
        numbers[label] = row
    return numbers


def _index(results: Results) -> dict[str, float | str]:
    """Peak of the centrifugal-force index (vector sum over the bodies), the section of
    the front wheelset then, and the peak of the track-based sum."""
    bogie = results.tables["bogie"]
    index = bogie["centrifugal_sum_N"].to_numpy()
    peak = int(np.nanargmax(index))
    time_s = float(bogie["time_s"].to_numpy()[peak])
    front = results.frames["wheelset_front"]
    row = int(np.argmin(np.abs(front["time_s"].to_numpy() - time_s)))
    return {
        "peak_N": float(index[peak]),
        "section": str(front["section"].to_numpy()[row]),
        "track_peak_N": float(np.nanmax(bogie["track_centrifugal_sum_N"].to_numpy())),
    }


def _numbers(recording: Recording, results: Results) -> dict[str, object]:
    sections = {name: _sections(recording, results, name) for name in WHEELSETS}
    return {"sections": sections, "index": _index(results)}


def _contact_within_the_curving_part(
    recording: Recording, front: dict[str, dict[str, float]]
) -> None:
    """The leading wheelset's flange contact needs curvature: it starts on the first
    spiral and ends on the second (bounds: the track's section starts)."""
    track = recording.track
    starts = dict(zip(track.section_labels, track.section_starts_m, strict=True))
    assert starts["1:spiral"] < front["1:spiral"]["flange_right_from"] < starts["2:curve"]
    assert starts["3:spiral"] < front["3:spiral"]["flange_right_to"] < starts["4:tangent"]
    assert front["0:tangent"]["flange_right_s"] == front["4:tangent"]["flange_right_s"] == 0.0


# Regression guard on where the leading wheelset reaches its outer flange. There is no
# closed form (it is set by the profiles' contact geometry, the wheelbase and the spiral);
# the recorded chainages are converged to < 0.1 m in the integration (rtol 1e-4 to 1e-6,
# Radau or BDF, 200 or 1000 Hz) and move < 0.3 m with the wheel/rail friction 0.4–0.5,
# the bearing or Lenoir stiffness −20 % and the speed 16–19 m/s. A move beyond 1 m
# therefore means the track, the contact tables or the bogie's geometry changed.
ONSET_TOLERANCE_M = 1.0


def _check_common(numbers: dict[str, object]) -> None:
    """What both bogies share with the seed's account."""
    sections = numbers["sections"]
    assert isinstance(sections, dict)
    front, rear = sections["wheelset_front"], sections["wheelset_rear"]
    for table in (front, rear):
        for row in table.values():
            # Within the seed's 0–1.5° range, both definitions.
            assert row["yaw_max"] < SEED_ANGLE_OF_ATTACK_MAX_DEG
            assert row["drift_max"] < SEED_ANGLE_OF_ATTACK_MAX_DEG
            # Never on the inner (left) rail's flange.
            assert row["flange_left_s"] == 0.0
    # Flange contact in the curve although at the balance speed: the front wheelset
    # runs on its outer (right) flange through the whole curve; the rear one never.
    assert front["2:curve"]["flange_right_fraction"] == 1.0
    for row in rear.values():
        assert row["flange_right_s"] == 0.0
    # Angle of attack: near linear on the spirals, near constant in the curve.
    assert front["1:spiral"]["yaw_r"] < -0.95
    assert front["3:spiral"]["yaw_r"] > 0.95
    curve = front["2:curve"]
    assert curve["yaw_mean"] < -0.1  # turned outwards, towards the outer rail
    assert curve["yaw_std"] < 0.05 * abs(curve["yaw_mean"])
    # Frenet bank angle: defined and small while the bogie curves.
    for label in ("1:spiral", "2:curve", "3:spiral"):
        for table in (front, rear):
            assert table[label]["phi_nan"] == 0.0
            assert table[label]["phi_p95"] < 1.5
    # No disturbance on a perfect tangent: the bogie runs straight, φ is undefined.
    assert front["0:tangent"]["phi_nan"] > 0.5
    index = numbers["index"]
    assert isinstance(index, dict)
    assert index["section"] in ("1:spiral", "2:curve")
    assert 0.9 < index["peak_N"] / index["track_peak_N"] < 1.3
    assert index["peak_N"] < SEED_INDEX_SPIKE_N


def test_three_piece_against_the_seed(
    three_piece_recording: Recording, three_piece_results: Results
) -> None:
    """Three-piece bogie, preset defaults (car body left out, as in the seed).

    Agrees with the seed: flange contact in the curve at the balance speed; angle of
    attack linear on the spirals (|r| > 0.95 against the chainage), constant in the
    curve (σ below 5 % of the mean), all within 0–1.5° (ours: 0.26° at most).

    Differs, and why:

    * Which wheels touch. Ours: the front wheelset's outer (right) flange from 40 % into
      the first spiral to near the end of the second (54–235 m), the rear wheelset
      none. Seed: front right only in the second spiral, rear left over the first spiral
      and the curve, i.e. the whole bogie set towards the inner rail. At the balance
      speed our bodies have no net track-plane force, and the stiff bearings keep the
      wheelsets nearly parallel, so the curving is that of a rigid bogie: the leading
      wheelset yaws outwards by ≈ a/R and runs onto the outer rail, the trailing one
      stays near the centre. The seed's springs carry a 4e4 N preload each (a loaded
      car's share, while the car body itself is left out) and its ANCF track has
      curvature jumps at the joints; we use neither (see frenet.sim.three_piece).
    * No 7700 N spike of the centrifugal-force index at the end of the second spiral:
      ours peaks within 30 % of the track-based Σ m V²/R (about 2.4 kN). The seed's
      spike sits on a joint of its ANCF track, where the curvature of the track model,
      and with it that of the motion, jumps; our clothoids are curvature-continuous.
    * Tangent track: with no initial disturbance on a perfect track the bogie runs
      straight and centred up to the first spiral, so φ is undefined there (the seed's
      MBS model starts with a settling transient that shows as oscillation).
    * Leading wheelset angle of attack: ours (0.24°) is larger than the Y25's (0.17°),
      the seed finds it smaller. The bearings (1.75e7 N/m at ±1 m: 3.5e7 N m/rad against
      a wheelset's yaw in the side frames) keep our wheelsets parallel whatever the
      warp, so the bogie curves like a rigid one, trailing wheelset radial and leading
      one at ≈ wheelbase/R = 0.255°; the Y25's primary springs let its wheelsets steer.
      The seed does not say what lets its three-piece steer (its cylindrical joints
      and preloads are not described far enough to tell).
    """
    numbers = _numbers(three_piece_recording, three_piece_results)
    _check_common(numbers)
    sections = numbers["sections"]
    assert isinstance(sections, dict)
    front = sections["wheelset_front"]
    _contact_within_the_curving_part(three_piece_recording, front)
    assert front["1:spiral"]["flange_right_from"] == pytest.approx(53.7, abs=ONSET_TOLERANCE_M)
    assert front["3:spiral"]["flange_right_to"] == pytest.approx(234.9, abs=ONSET_TOLERANCE_M)
    # A rigid bogie: the trailing wheelset runs radial, the leading one yaws by the
    # wheelbase over the radius.
    rear = sections["wheelset_rear"]
    assert abs(rear["2:curve"]["yaw_mean"]) < 0.01
    rigid = math.degrees(2.591 / 582.1)
    assert abs(front["2:curve"]["yaw_mean"]) == pytest.approx(rigid, rel=0.1)


def test_y25_against_the_seed(y25_recording: Recording, y25_results: Results) -> None:
    """Y25 bogie, preset defaults (car body left out, as in the seed).

    Agrees with the seed: only the front wheelset touches a flange, its right (outer)
    one, in the curve and on the spirals (ours: 44–232 m); angle of attack linear on the
    spirals and constant in the curve, within 0–1.5° (ours: 0.18° at most); the
    centrifugal-force index follows the track-based trend (within 30 %, peak about
    2.7 kN as the bogie enters the curve).

    The leading wheelset yaws less than a rigid bogie's (0.17° against wheelbase/R =
    0.255°): the primary springs (2 × 1e6 N/m per axle box, plus the Lenoir contact
    in series with the link, 0.83e6 N/m) let it steer; the trailing one runs radial.

    Differs: no spikes at the section joints, because the clothoid track is
    curvature-continuous where the seed's ANCF track is not; φ undefined on the first
    tangent, where our bogie, undisturbed on a perfect track, runs straight.
    """
    numbers = _numbers(y25_recording, y25_results)
    _check_common(numbers)
    sections = numbers["sections"]
    assert isinstance(sections, dict)
    front, rear = sections["wheelset_front"], sections["wheelset_rear"]
    _contact_within_the_curving_part(y25_recording, front)
    assert front["1:spiral"]["flange_right_from"] == pytest.approx(44.0, abs=ONSET_TOLERANCE_M)
    assert front["3:spiral"]["flange_right_to"] == pytest.approx(232.4, abs=ONSET_TOLERANCE_M)
    assert abs(rear["2:curve"]["yaw_mean"]) < 0.01
    rigid = math.degrees(2.591 / 582.1)
    assert 0.5 * rigid < abs(front["2:curve"]["yaw_mean"]) < 0.8 * rigid


def test_bogies_compared(
    three_piece_results: Results, y25_results: Results, y25_recording: Recording
) -> None:
    """Seed 9.1: the rear wheelset of the Y25 has the smaller angle of attack (ours: yes,
    by a factor > 2 in the curve); 9.3: the Y25 index follows the trend, the three-piece's
    is the more oscillatory (ours: the three-piece's index varies more in the curve)."""

    def rear_curve_yaw(results: Results) -> float:
        frame = results.frames["wheelset_rear"]
        inside = frame["section"].to_numpy() == "2:curve"
        return float(np.abs(frame["angle_of_attack_rad"].to_numpy()[inside]).max())

    assert rear_curve_yaw(y25_results) < 0.5 * rear_curve_yaw(three_piece_results)

    def index_spread(results: Results) -> float:
        bogie = results.tables["bogie"]
        front = results.frames["wheelset_front"]
        curve = front["time_s"].to_numpy()[front["section"].to_numpy() == "2:curve"]
        times = bogie["time_s"].to_numpy()
        inside = (times > curve.min() + 1.0) & (times < curve.max() - 1.0)
        return float(np.std(bogie["centrifugal_sum_N"].to_numpy()[inside]))

    assert index_spread(three_piece_results) > index_spread(y25_results)


@pytest.mark.parametrize(
    ("fixture", "bodies"),
    [
        ("three_piece_recording", ("side_frame_left", "side_frame_right", "bolster")),
        ("y25_recording", ("frame",)),
    ],
)
def test_recording_bodies_masses_and_channels(
    fixture: str, bodies: tuple[str, ...], request: pytest.FixtureRequest
) -> None:
    recording: Recording = request.getfixturevalue(fixture)
    assert recording.names == [*WHEELSETS, *bodies]
    meta = recording.metadata
    assert meta["format"] == "sim"
    assert meta["source"] == f"sim:{meta['preset']}?speed=17.4&track=seed-300m"
    assert recording.track.name == "seed-300m"
    parameters = meta["parameters"]
    assert set(meta["parameter_sources"]) >= set(parameters)
    for name in WHEELSETS:
        body = recording[name]
        channels = body.metadata["channels"]
        assert set(channels) == set(CHANNELS) | set(WHEELSET_SUSPENSION_CHANNELS)
        assert body.mass == parameters["wheelset_mass_kg"]
    for name in bodies:
        body = recording[name]
        assert set(body.metadata["channels"]) >= set(BODY_CHANNELS)
        assert set(body.metadata["channel_descriptions"]) == set(body.metadata["channels"])
    # The run lasts until the front wheelset reaches the end of the track; the rear one
    # starts at 0, so the bogie covers the track length less its wheelbase.
    length, rate = recording.track.length, meta["options"]["sample_rate_hz"]
    duration = (length - parameters["wheelbase_m"]) / meta["speed_mps"]
    samples = math.floor(duration * rate + 1e-9) + 1
    front_chainage = recording["wheelset_front"].metadata["channels"]["s_m"]
    assert length - meta["speed_mps"] / rate < front_chainage[-1] <= length
    for body in recording:
        assert len(body) == samples
        assert body.t[-1] == pytest.approx((samples - 1) / rate, abs=1e-12)
        assert body.velocity is not None
        assert body.acceleration is not None
        assert np.linalg.norm(body.orientation, axis=1) == pytest.approx(1.0)
        for key, values in body.metadata["channels"].items():
            assert values.shape == (len(body),), key
            assert not values.flags.writeable
            assert np.isfinite(values.astype(float)).all(), key


def test_wheel_loads_carry_the_bogie(
    three_piece_recording: Recording, y25_recording: Recording
) -> None:
    """On the first tangent each wheelset's wheels carry it and its share of the rest:
    three-piece: (2 side frames + bolster + 4 wedges)/2 = 739 kg on the bearings; Y25:
    (frame + 4 spring holders)/2 = 1260 kg on the axle boxes, which add 100 kg to the
    wheelset. The vertical force of the treads, Σ (N cos δ ± F_t sin δ) with F_t the
    lateral creep force in the contact plane, equals that weight within 0.1 %."""
    cases = ((three_piece_recording, 1500.0, 739.0), (y25_recording, 1325.0, 1260.0))
    for recording, unsprung, suspended in cases:
        channels = recording["wheelset_rear"].metadata["channels"]
        first = channels["s_m"] < 20.0
        vertical = sum(
            channels[f"normal_force_{side}_N"] * np.cos(channels[f"contact_angle_{side}_rad"])
            + sign
            * channels[f"creep_force_lateral_{side}_N"]
            * np.sin(channels[f"contact_angle_{side}_rad"])
            for side, sign in (("left", 1.0), ("right", -1.0))
        )
        assert np.median(vertical[first]) == pytest.approx(
            (unsprung + suspended) * GRAVITY, rel=1e-3
        )
        load = channels["suspension_vertical_load_N"][first]
        assert np.median(load) == pytest.approx(suspended * GRAVITY, rel=1e-9)


def test_three_piece_warps_and_its_wedges_slip(three_piece_recording: Recording) -> None:
    """The lozenge of seed 002, resisted by the wedges: on the spirals the side frames
    yaw against the bolster by up to ≈ 0.4° while the wedges slip (Dahl state |w| → 1);
    in the curve the wedges stick (|w| < 0.9) and the warp changes by less than a
    tenth as much, elastically; friction has no restoring force, so the bogie leaves
    the curve still warped. The friction force never exceeds μN."""
    for side in ("left", "right"):
        channels = three_piece_recording[f"side_frame_{side}"].metadata["channels"]
        s, warp = channels["s_m"], channels["warp_rad"]
        spiral = (s > 30.0) & (s < 90.0)
        curve = (s > 100.0) & (s < 170.0)
        exit_tangent = s > 250.0
        assert 2e-3 < np.abs(warp[spiral]).max() < 1e-2
        assert np.ptp(warp[curve]) < 0.1 * np.ptp(warp[spiral])
        assert np.abs(warp[exit_tangent]).min() > 1e-3
        for wedge in ("front", "rear"):
            state = np.abs(channels[f"wedge_friction_state_{wedge}"])
            assert state[spiral].max() > 0.85
            assert state[curve].max() < 0.9
            friction = np.abs(channels[f"wedge_friction_force_{wedge}_N"])
            normal = channels[f"wedge_normal_force_{wedge}_N"]
            assert (friction <= 0.5 * normal * (1 + 1e-9)).all()
