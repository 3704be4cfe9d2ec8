"""Track files: YAML and JSON round trips, schema errors naming the field, presets."""

from __future__ import annotations

import copy
import json
import re
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import yaml

from frenet.errors import DataError, UsageError
from frenet.track import (
    PRESETS,
    MeasuredTrack,
    Section,
    Track,
    get_track,
    load_track,
    save_track,
    track_from_dict,
    track_from_json,
    track_to_json,
)


@pytest.fixture
def designed() -> Track:
    return Track(
        [
            Section("tangent", 25.0, grade=0.004),
            Section("spiral", 40.0, "right", degree_of_curve_deg=4.0, superelevation_m=0.05),
            Section("curve", 70.0, "right", degree_of_curve_deg=4.0, superelevation_m=0.05),
            Section("spiral", 40.0, grade=-0.002),
            Section("tangent", 20.0),
        ],
        gauge_m=1.5,
        pivot="centreline",
        start_position_m=(100.0, -20.0, 5.0),
        start_heading_rad=0.7,
        name="yard",
    )


def _same_geometry(a: Any, b: Any) -> None:
    s = np.linspace(0.0, a.length, 777)
    first, second = a.evaluate(s), b.evaluate(s)
    for name in ("position", "tangent", "lateral", "up", "curvature_1pm", "bank_rad"):
        np.testing.assert_array_equal(getattr(first, name), getattr(second, name), err_msg=name)


@pytest.mark.parametrize("suffix", [".yaml", ".yml", ".json"])
def test_designed_track_round_trip(tmp_path: Path, designed: Track, suffix: str) -> None:
    path = tmp_path / f"yard{suffix}"
    save_track(designed, path)
    loaded = load_track(path)
    assert isinstance(loaded, Track)
    assert loaded.to_dict() == designed.to_dict()
    assert loaded.sections == designed.sections
    assert (loaded.name, loaded.pivot, loaded.gauge_m) == ("yard", "centreline", 1.5)
    _same_geometry(loaded, designed)
    assert [p.name for p in tmp_path.iterdir()] == [path.name]  # no temporary file left


def test_saved_files_are_plain_yaml_and_json(tmp_path: Path, seed: Track) -> None:
    save_track(seed, tmp_path / "seed.yaml")
    save_track(seed, tmp_path / "seed.json")
    from_yaml = yaml.safe_load((tmp_path / "seed.yaml").read_text())
    from_json = json.loads((tmp_path / "seed.json").read_text())
    assert from_yaml == from_json == seed.to_dict()
    assert from_json["format"] == "frenet-track"
    assert from_json["version"] == 1
    assert from_json["sections"][2] == {
        "type": "curve",
        "length_m": 90.0,
        "direction": "left",
        "radius_m": 582.0,
        "superelevation_m": 0.0762,
    }


def test_json_text_round_trip_for_recordings(seed: Track) -> None:
    text = track_to_json(seed)
    assert "\n" not in text
    again = track_from_json(text.encode())
    assert again.to_dict() == seed.to_dict()
    _same_geometry(again, seed)
    with pytest.raises(DataError, match=r"^track: not valid JSON"):
        track_from_json("{")


def test_measured_track_round_trip(tmp_path: Path, seed: Track) -> None:
    s = np.linspace(0.0, 300.0, 151)
    state = seed.evaluate(s)
    measured = MeasuredTrack(
        state.position, s, state.superelevation_m, smoothing_wavelength_m=8.0, name="survey"
    )
    for suffix in (".yaml", ".json"):
        path = tmp_path / f"survey{suffix}"
        save_track(measured, path)
        loaded = load_track(path)
        assert isinstance(loaded, MeasuredTrack)
        assert loaded.to_dict() == measured.to_dict()
        assert loaded.smoothing_wavelength_m == 8.0
        _same_geometry(loaded, measured)


def test_class_constructors_read_their_own_kind(designed: Track) -> None:
    measured = MeasuredTrack(np.column_stack([np.arange(6.0), np.zeros(6), np.zeros(6)]))
    again = Track.from_dict(designed.to_dict(), source="yard.json")
    assert again.to_dict() == designed.to_dict()
    assert MeasuredTrack.from_dict(measured.to_dict()).to_dict() == measured.to_dict()
    unnamed = {key: value for key, value in designed.to_dict().items() if key != "name"}
    assert Track.from_dict(unnamed, default_name="stem").name == "stem"
    with pytest.raises(DataError, match=r"^yard\.json: sections: required for a designed"):
        Track.from_dict(measured.to_dict(), source="yard.json")
    with pytest.raises(DataError, match=r"^yard\.json: centreline: required for a measured"):
        MeasuredTrack.from_dict(designed.to_dict(), source="yard.json")
    with pytest.raises(DataError, match=r"^track: format: must be 'frenet-track'"):
        Track.from_dict({"format": "other"})


def test_minimal_file_takes_defaults_and_the_file_stem(tmp_path: Path) -> None:
    path = tmp_path / "loop.yaml"
    path.write_text(
        "format: frenet-track\nversion: 1\nsections:\n"
        "  - {type: curve, length_m: 100, direction: left, degree_of_curve_deg: 3}\n"
    )
    track = load_track(path)
    assert isinstance(track, Track)
    assert (track.name, track.gauge_m, track.pivot) == ("loop", 1.435, "low-rail")
    assert track.sections[0].end_radius_m == pytest.approx(582.125, abs=1e-3)
    assert track.start_position_m == (0.0, 0.0, 0.0)


def _seed_document() -> dict[str, Any]:
    return PRESETS["seed-300m"]().to_dict()


def _set(document: dict[str, Any], path: tuple[Any, ...], value: Any) -> dict[str, Any]:
    changed = copy.deepcopy(document)
    target = changed
    for key in path[:-1]:
        target = target[key]
    if value is _DELETE:
        del target[path[-1]]
    else:
        target[path[-1]] = value
    return changed


_DELETE = object()

SCHEMA_ERRORS = [
    (("sections", 2, "radius_m"), -5.0, "sections[2].radius_m: must be > 0, got -5.0"),
    (("sections", 2, "radius_m"), _DELETE, "sections[2].radius_m: required for a curve"),
    (("sections", 2, "radius_m"), "wide", "sections[2].radius_m: must be a number, got 'wide'"),
    (
        ("sections", 2, "degree_of_curve_deg"),
        3.0,
        "sections[2].radius_m: give radius_m or degree_of_curve_deg",
    ),
    (("sections", 1, "type"), "spral", "sections[1].type: must be one of tangent, spiral, curve"),
    (("sections", 1, "type"), _DELETE, "sections[1].type: required"),
    (("sections", 0, "length_m"), 0, "sections[0].length_m: must be > 0"),
    (("sections", 0, "length_m"), _DELETE, "sections[0].length_m: required"),
    (("sections", 2, "direction"), "up", "sections[2].direction: must be 'left' or 'right'"),
    (("sections", 2, "direction"), _DELETE, "sections[2].direction: required"),
    (
        ("sections", 2, "superelevation_m"),
        1.6,
        "sections[2].superelevation_m: must be < gauge_m (1.435 m)",
    ),
    (("sections", 2, "superelevation_m"), -0.1, "sections[2].superelevation_m: must be >= 0"),
    (("sections", 3, "grade"), 2.5, "sections[3].grade: must be a rise over run"),
    (("sections", 3, "radius"), 10.0, "sections[3].radius: unknown field"),
    (("sections", 4), "tangent", "sections[4]: must be a mapping"),
    (("sections",), [], "sections: must hold at least one section"),
    (("sections",), {"type": "tangent"}, "sections: must be a list"),
    (("sections",), _DELETE, "sections: give either sections"),
    (("format",), "track", "format: must be 'frenet-track'"),
    (("version",), 2, "version: unsupported 2; this reader knows 1"),
    (("gauge_m",), -1.435, "gauge_m: must be > 0"),
    (("gauge_m",), "std", "gauge_m: must be a finite number"),
    (("pivot",), "middle", "pivot: must be one of low-rail, centreline"),
    (("start", "x_m"), "east", "start.x_m: must be a finite number"),
    (("start", "yaw"), 0.0, "start.yaw: unknown field"),
    (("speed",), 3.0, "speed: unknown field"),
    (("name",), "", "name: must be a non-empty string"),
    # Numbers too large for a float, and physical ranges per field.
    (("sections", 1, "length_m"), 10**400, "sections[1].length_m: must be a finite number, got 1"),
    (("sections", 0, "length_m"), 1e9, "sections[0].length_m: must be at most 1e+06 m"),
    (("sections", 2, "radius_m"), 10**400, "sections[2].radius_m: must be a finite number"),
    (("sections", 2, "radius_m"), 1.0, "sections[2].radius_m: must be from 5 to 1e+08 m"),
    (("gauge_m",), 10**400, "gauge_m: must be a finite number"),
    (("gauge_m",), 5.0, "gauge_m: must be at most 3 m, got 5.0"),
    (("cant_reference_m",), 10**400, "cant_reference_m: must be a number >= gauge_m"),
    (("cant_reference_m",), 3.0, "cant_reference_m: must be at most twice gauge_m (2.87 m)"),
    (("start", "x_m"), 1e308, "start.x_m: must be from -1e+08 to 1e+08, got 1e+308"),
    (("start", "heading_rad"), 10**400, "start.heading_rad: must be a finite number"),
    (
        ("sections",),
        [{"type": "tangent", "length_m": 1.0} for _ in range(5001)],
        "sections: must hold at most 5000 sections, got 5001",
    ),
    (
        ("sections",),
        [{"type": "tangent", "length_m": 6e5} for _ in range(2)],
        "sections: the track is 1.2e+06 m long, more than the limit of 1e+06 m (1000 km)",
    ),
]


@pytest.mark.parametrize(("path", "value", "message"), SCHEMA_ERRORS)
@pytest.mark.parametrize("suffix", [".yaml", ".json"])
def test_schema_errors_name_the_file_and_field(
    tmp_path: Path, path: tuple[Any, ...], value: Any, message: str, suffix: str
) -> None:
    document = _set(_seed_document(), path, value)
    file = tmp_path / f"track{suffix}"
    file.write_text(yaml.safe_dump(document) if suffix == ".yaml" else json.dumps(document))
    with pytest.raises(DataError) as caught:
        load_track(file)
    assert str(caught.value).startswith(f"{file}: {message}")
    assert "\n" not in str(caught.value)


MEASURED_ERRORS = [
    (("centreline", "x_m"), _DELETE, "centreline.x_m: required"),
    (("centreline", "y_m"), [0.0, 1.0], "centreline.y_m: has 2 values, x_m has 6"),
    (("centreline", "z_m", 3), "high", "centreline.z_m[3]: must be a finite number"),
    (("centreline", "heading"), [0.0], "centreline.heading: unknown field"),
    (
        ("centreline", "s_m", 2),
        0.5,
        "centreline: track 'm': s must be strictly increasing; sample 2",
    ),
    (
        ("smoothing_wavelength_m",),
        -1.0,
        "centreline: track 'm': smoothing_wavelength_m: must be > 0",
    ),
    (("pivot",), "low-rail", "pivot: unknown field"),
    (("centreline", "x_m", 1), 10**400, "centreline.x_m[1]: must be a finite number, got 1"),
    (
        ("centreline", "x_m", 0),
        1e308,
        "centreline.x_m[0]: must be from -1e+08 to 1e+08, got 1e+308",
    ),
    (
        ("centreline", "s_m", 5),
        2e6,
        "centreline: track 'm': s: the centreline is 2e+06 m long, more than the limit",
    ),
    (
        ("smoothing_wavelength_m",),
        1e7,
        "centreline: track 'm': smoothing_wavelength_m: must be at most 1e+06 m",
    ),
]


@pytest.mark.parametrize(("path", "value", "message"), MEASURED_ERRORS)
def test_measured_schema_errors_name_the_field(
    path: tuple[Any, ...], value: Any, message: str
) -> None:
    document = {
        "format": "frenet-track",
        "version": 1,
        "name": "m",
        "centreline": {
            "s_m": [0.0, 1.0, 2.0, 3.0, 4.0, 5.0],
            "x_m": [0.0, 1.0, 2.0, 3.0, 4.0, 5.0],
            "y_m": [0.0] * 6,
            "z_m": [0.0] * 6,
        },
    }
    with pytest.raises(DataError, match="^" + re.escape(f"survey.json: {message}")):
        track_from_dict(_set(document, path, value), source="survey.json")


@pytest.mark.parametrize(
    ("path", "value"),
    [
        (("sections", 1, "type"), "spiral" * 1000 + "\x00"),
        (("sections", 1, "type"), 10**400),
        (("sections", 2, "direction"), "\x1b[31m" * 200),
        (("sections", 3, "\x00" * 300), 1.0),
        (("pivot",), [f"low-rail-{index}" for index in range(1000)]),
        (("version",), "\x07" * 1000),
        (("name",), 12345678901234567890 * 10**200),
    ],
)
@pytest.mark.parametrize("suffix", [".yaml", ".json"])
def test_values_from_files_are_quoted_short_and_printable(
    tmp_path: Path, path: tuple[Any, ...], value: Any, suffix: str
) -> None:
    document = _set(_seed_document(), path, value)
    file = tmp_path / f"track{suffix}"
    file.write_text(yaml.safe_dump(document) if suffix == ".yaml" else json.dumps(document))
    with pytest.raises(DataError) as caught:
        load_track(file)
    message = str(caught.value)
    assert message.startswith(f"{file}: ")
    assert len(message) < len(str(file)) + 300
    assert message.isprintable()


def test_unreadable_files(tmp_path: Path) -> None:
    broken = tmp_path / "broken.yaml"
    broken.write_text("format: frenet-track\nsections: [\n")
    with pytest.raises(DataError, match=r"broken\.yaml: not valid YAML \(.* at line \d+\)"):
        load_track(broken)
    with pytest.raises(DataError, match=r"missing\.json: no such track file"):
        load_track(tmp_path / "missing.json")
    not_mapping = tmp_path / "list.json"
    not_mapping.write_text("[1, 2]")
    with pytest.raises(DataError, match=r"list\.json: a track file must hold a mapping, got list"):
        load_track(not_mapping)
    with pytest.raises(UsageError, match=r"unknown track file type '\.txt'"):
        load_track(tmp_path / "track.txt")
    with pytest.raises(UsageError, match=r"cannot write a track as '\.csv'"):
        save_track(get_track("seed-300m"), tmp_path / "track.csv")


def test_get_track_presets_and_files(tmp_path: Path, designed: Track) -> None:
    seed = get_track("seed-300m")
    assert isinstance(seed, Track)
    assert seed.name == "seed-300m"
    assert get_track("seed-300m") is not seed  # a new object each time
    path = tmp_path / "yard.json"
    save_track(designed, path)
    assert get_track(str(path)).to_dict() == designed.to_dict()
    with pytest.raises(UsageError, match=r"unknown track 'seed-301m': not a preset \(seed-300m\)"):
        get_track("seed-301m")


def test_cant_convention_travels_in_files_and_recordings(tmp_path: Path, seed: Track) -> None:
    # The seed's convention survives a file and the JSON carried in a recording; a file
    # without the fields gets the standards' default over 1.500 m.
    for track in (seed, track_from_json(track_to_json(seed))):
        assert (track.cant_reference_m, track.cant_rule) == (1.435, "tangent")
    document = seed.to_dict()
    assert document["cant_reference_m"] == 1.435
    assert document["cant_rule"] == "tangent"
    del document["cant_reference_m"], document["cant_rule"]
    default = track_from_dict(document)
    assert (default.cant_reference_m, default.cant_rule) == (1.5, "sine")
    assert default.evaluate([135.0]).bank_rad[0] == pytest.approx(np.arcsin(0.0762 / 1.5))
    measured = track_from_dict(
        {
            "format": "frenet-track",
            "version": 1,
            "cant_reference_m": 1.6,
            "centreline": {"x_m": [0.0, 1.0, 2.0, 3.0, 4.0], "y_m": [0.0] * 5, "z_m": [0.0] * 5,
                           "cant_m": [0.08] * 5},
        }
    )  # fmt: skip
    assert measured.cant_reference_m == 1.6
    assert measured.evaluate([2.0]).bank_rad[0] == pytest.approx(np.arcsin(0.08 / 1.6))
    bad = {**seed.to_dict(), "cant_rule": "cosine"}
    with pytest.raises(DataError, match=r"^track: cant_rule: must be one of sine, tangent"):
        track_from_dict(bad)


def test_unknown_suffix_is_quoted_short_and_printable(tmp_path: Path) -> None:
    with pytest.raises(UsageError) as caught:
        load_track(tmp_path / ("track." + "\x1b[2J" * 50))
    quoted = str(caught.value).partition("unknown track file type ")[2]
    assert quoted.startswith("'.\\x1b[2j")
    assert len(quoted) < 150
    assert quoted.isprintable()
