"""GPX and NMEA logs: WGS-84 to local ENU, times and dates, checksums, errors, probes."""

from __future__ import annotations

import datetime as dt
import re
import warnings
from functools import reduce
from pathlib import Path

import numpy as np
import pymap3d
import pytest
from analytic_curves import circle

from frenet.analysis import analyze
from frenet.errors import DataError, DataWarning, UsageError
from ingest.gnss import looks_like_gpx, looks_like_nmea, read_gpx, read_nmea
from ingest.messages import geodetic_to_enu

ORIGIN = (48.137154, 11.576124, 519.0)  # latitude °, longitude °, ellipsoidal height m
RADIUS_M = 150.0
SPEED_MPS = 15.0
RATE_HZ = 10.0
GEOID_M = 47.25  # geoid separation written in GGA
START = dt.datetime(2024, 5, 1, 23, 59, 50, tzinfo=dt.timezone.utc)  # crosses midnight
START_NS = int(START.timestamp()) * 1_000_000_000
GPX_HEAD = (
    '<?xml version="1.0" encoding="UTF-8"?>\n'
    '<gpx version="1.1" creator="test" xmlns="http://www.topografix.com/GPX/1/1">\n'
)


def _exact(message: str) -> str:
    return f"^{re.escape(message)}$"


def _track(duration: float = 20.0) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A left circle 2 m above the origin; return t (N,), ENU (N, 3) and geodetic (N, 3)."""
    curve = circle(RADIUS_M, SPEED_MPS, duration=duration, rate_hz=RATE_HZ).translated(
        (0.0, 0.0, 2.0)
    )
    east, north, up = curve.position.T
    latitude, longitude, height = pymap3d.enu2geodetic(east, north, up, *ORIGIN, deg=True)
    return curve.t, curve.position, np.column_stack([latitude, longitude, height])


def _iso(t: float) -> str:
    stamp = START + dt.timedelta(milliseconds=round(t * 1000))
    return stamp.strftime("%Y-%m-%dT%H:%M:%S.%f")[:-3] + "Z"


def _gpx_points(geodetic: np.ndarray, t: np.ndarray, ele: bool = True) -> list[str]:
    return [
        f'<trkpt lat="{lat:.10f}" lon="{lon:.10f}">'
        + (f"<ele>{h:.4f}</ele>" if ele else "")
        + f"<time>{_iso(ti)}</time></trkpt>"
        for (lat, lon, h), ti in zip(geodetic, t, strict=True)
    ]


def _write_gpx(path: Path, *tracks: tuple[str | None, list[str]]) -> None:
    parts = [GPX_HEAD]
    for name, points in tracks:
        parts.append("<trk>" + (f"<name>{name}</name>" if name else "") + "<trkseg>\n")
        parts.extend(point + "\n" for point in points)
        parts.append("</trkseg></trk>\n")
    parts.append("</gpx>\n")
    path.write_text("".join(parts), encoding="utf-8")


# ---------------------------------------------------------------- GPX


def test_gpx_track_becomes_local_enu(tmp_path: Path) -> None:
    t, enu, geodetic = _track()
    path = tmp_path / "ride.gpx"
    _write_gpx(path, ("ride 1", _gpx_points(geodetic, t)))
    recording = read_gpx(path)
    assert recording.metadata["format"] == "gpx"
    body = recording["ride"]
    assert body.frame_id == "enu"
    assert body.start_ns == START_NS
    np.testing.assert_allclose(body.t, t, rtol=0, atol=1e-9)  # ms stamps, exact to the ns
    # The origin is the first point: ENU positions relative to it, to 1e-10° / 0.1 mm.
    first = geodetic[0]
    assert body.metadata["enu_origin"] == {
        "latitude_deg": pytest.approx(first[0], abs=1e-10),
        "longitude_deg": pytest.approx(first[1], abs=1e-10),
        "altitude_m": pytest.approx(first[2], abs=1e-4),
    }
    np.testing.assert_allclose(body.position, enu - enu[0], rtol=0, atol=2e-4)


def test_gpx_enu_origin_option_and_the_navsatfix_conversion(tmp_path: Path) -> None:
    t, enu, geodetic = _track()
    path = tmp_path / "ride.gpx"
    points = _gpx_points(geodetic, t)
    _write_gpx(path, (None, points))
    body = read_gpx(path, enu_origin=ORIGIN)["ride"]
    np.testing.assert_allclose(body.position, enu, rtol=0, atol=2e-4)
    written = np.array(
        [
            [
                *map(float, re.findall(r'"([-\d.]+)"', point)),
                float(point[point.index("<ele>") + 5 : point.index("</ele>")]),
            ]
            for point in points
        ]
    )
    np.testing.assert_array_equal(body.position, geodetic_to_enu(written, ORIGIN))


def test_gpx_analysis_finds_the_curvature(tmp_path: Path) -> None:
    t, _, geodetic = _track(duration=40.0)
    path = tmp_path / "ride.gpx"
    _write_gpx(path, (None, _gpx_points(geodetic, t)))
    frame = analyze(read_gpx(path)).frames["ride"]
    curvature = frame["curvature_1pm"].to_numpy()[20:-20]
    np.testing.assert_allclose(curvature, 1.0 / RADIUS_M, rtol=2e-3)


def test_gpx_tracks_are_bodies_with_one_origin(tmp_path: Path) -> None:
    t, enu, geodetic = _track()
    path = tmp_path / "day.gpx"
    points = _gpx_points(geodetic, t)
    _write_gpx(path, ("morning", points[:100]), (None, points[100:]), ("", points[:50]))
    recording = read_gpx(path)
    assert recording.names == ["morning", "day:2", "day:3"]
    np.testing.assert_allclose(recording["day:2"].position, enu[100:] - enu[0], atol=2e-4)
    assert recording["day:2"].metadata["track"] == 2
    only = read_gpx(path, body="day:2")
    assert only.names == ["day:2"]
    with pytest.raises(UsageError, match="no track 'evening'; tracks are morning, day:2, day:3"):
        read_gpx(path, body="evening")


def test_gpx_segments_are_joined(tmp_path: Path) -> None:
    t, enu, geodetic = _track()
    points = _gpx_points(geodetic, t)
    path = tmp_path / "seg.gpx"
    path.write_text(
        GPX_HEAD
        + "<trk><trkseg>\n"
        + "\n".join(points[:60])
        + "\n</trkseg><trkseg>\n"
        + "\n".join(points[60:])
        + "\n</trkseg></trk></gpx>\n",
        encoding="utf-8",
    )
    body = read_gpx(path)["seg"]
    np.testing.assert_allclose(body.t, t, rtol=0, atol=1e-9)
    np.testing.assert_allclose(body.position, enu - enu[0], rtol=0, atol=2e-4)


def test_gpx_without_elevation_uses_zero_with_a_warning(tmp_path: Path) -> None:
    t, _, geodetic = _track()
    path = tmp_path / "flat.gpx"
    _write_gpx(path, (None, _gpx_points(geodetic, t, ele=False)))
    with pytest.warns(DataWarning, match="no track point has an <ele>; altitude taken as 0 m"):
        body = read_gpx(path)["flat"]
    assert body.metadata["enu_origin"]["altitude_m"] == 0.0
    flat = geodetic * [1.0, 1.0, 0.0]
    expected = geodetic_to_enu(flat, (geodetic[0, 0], geodetic[0, 1], 0.0))
    np.testing.assert_allclose(body.position, expected, rtol=0, atol=2e-4)


@pytest.mark.parametrize(
    ("point", "pattern", "replacement", "message"),
    [
        (3, "<time>", "<time>x", "line 7: track point has no valid <time>"),
        (2, "<ele>.*</ele>", "", "line 6: track point has no <ele> but others have one"),
        (
            4,
            'lat="[^"]*"',
            'lat="north"',
            "line 8: Invalid value for <None>... north (could not convert string to float: "
            "'north')",
        ),
    ],
)
def test_gpx_bad_points_name_their_line(
    tmp_path: Path, point: int, pattern: str, replacement: str, message: str
) -> None:
    t, _, geodetic = _track(duration=1.0)
    points = _gpx_points(geodetic, t)
    points[point] = re.sub(pattern, replacement, points[point])
    path = tmp_path / "bad.gpx"
    _write_gpx(path, (None, points))
    with pytest.raises(DataError, match=_exact(f"{path}: {message}")):
        read_gpx(path)


def test_gpx_invalid_and_empty_files(tmp_path: Path) -> None:
    path = tmp_path / "bad.gpx"
    path.write_text(GPX_HEAD + "<trk><trkseg>\n", encoding="utf-8")
    with pytest.raises(
        DataError, match=rf"^{re.escape(str(path))}: not a valid GPX file \(.*line 4"
    ):
        read_gpx(path)
    path.write_text(GPX_HEAD + "<wpt lat='1' lon='2'/></gpx>\n", encoding="utf-8")
    with pytest.raises(DataError, match=_exact(f"{path}: no track points (<trk><trkseg><trkpt>)")):
        read_gpx(path)
    with pytest.raises(UsageError, match="read_gpx: unknown option 'topics'"):
        read_gpx(path, topics=["/fix"])
    with pytest.raises(UsageError, match="enu_origin must be"):
        read_gpx(path, enu_origin=(1.0, 2.0))


def test_gpx_probe(tmp_path: Path) -> None:
    t, _, geodetic = _track(duration=1.0)
    gpx = tmp_path / "a.gpx"
    _write_gpx(gpx, (None, _gpx_points(geodetic, t)))
    kml = tmp_path / "a.kml"
    kml.write_text('<?xml version="1.0"?>\n<kml></kml>\n', encoding="utf-8")
    assert looks_like_gpx(gpx)
    assert not looks_like_gpx(kml)
    assert not looks_like_gpx(tmp_path / "missing.gpx")


# ---------------------------------------------------------------- NMEA


def _sentence(body: str) -> str:
    checksum = reduce(lambda a, c: a ^ ord(c), body, 0)
    return f"${body}*{checksum:02X}"


def _dm(value: float, positive: str, negative: str, width: int) -> tuple[str, str]:
    """Degrees as NMEA ``(d)ddmm.mmmmmmm`` and hemisphere."""
    hemisphere = positive if value >= 0 else negative
    degrees, minutes = divmod(abs(value) * 60.0, 60.0)
    return f"{int(degrees):0{width}d}{minutes:010.7f}", hemisphere


def _nmea_lines(t: np.ndarray, geodetic: np.ndarray, *, rmc_every: int = 1) -> list[str]:
    """GGA at every epoch, RMC (with date) at every ``rmc_every``-th."""
    lines = []
    for i, ((lat, lon, h), ti) in enumerate(zip(geodetic, t, strict=True)):
        stamp = START + dt.timedelta(milliseconds=round(ti * 1000))
        clock = stamp.strftime("%H%M%S.") + f"{stamp.microsecond // 10_000:02d}"
        la, ns = _dm(lat, "N", "S", 2)
        lo, ew = _dm(lon, "E", "W", 3)
        msl = h - GEOID_M
        if i % rmc_every == 0:
            date = stamp.strftime("%d%m%y")
            lines.append(_sentence(f"GPRMC,{clock},A,{la},{ns},{lo},{ew},29.2,90.0,{date},,,D"))
        lines.append(
            _sentence(
                f"GPGGA,{clock},{la},{ns},{lo},{ew},4,12,0.8,{msl:.4f},M,{GEOID_M},M,1.0,0000"
            )
        )
        lines.append(_sentence("GPGSV,3,1,11,03,03,111,00,04,15,270,00,06,01,010,00,13,06,292,00"))
    return lines


def _write(path: Path, lines: list[str]) -> Path:
    path.write_text("\r\n".join(lines) + "\r\n", encoding="ascii")
    return path


def test_nmea_log_across_midnight_becomes_local_enu(tmp_path: Path) -> None:
    t, enu, geodetic = _track()
    # One RMC only: the GGA after midnight must take the next day.
    path = _write(tmp_path / "log.nmea", _nmea_lines(t, geodetic, rmc_every=1000))
    recording = read_nmea(path, enu_origin=ORIGIN)
    assert recording.metadata["format"] == "nmea"
    assert recording.metadata["samples_from"] == "GGA"
    assert recording.metadata["dated"] == "RMC"
    assert recording.metadata["checksum_errors"] == 0
    assert recording.metadata["ignored_sentences"] == {"GSV": len(t)}
    body = recording["log"]
    assert body.frame_id == "enu"
    assert body.start_ns == START_NS
    np.testing.assert_allclose(body.t, t, rtol=0, atol=1e-9)
    # 1e-7 arc minutes is 0.2 mm; the height goes through MSL + geoid separation.
    np.testing.assert_allclose(body.position, enu, rtol=0, atol=5e-4)


def test_nmea_dates_before_the_first_rmc_count_back(tmp_path: Path) -> None:
    t, _, geodetic = _track()
    lines = _nmea_lines(t, geodetic)
    # Drop every RMC before midnight (t = 10 s): the early GGA are dated backwards.
    kept = [line for i, line in enumerate(lines) if not ("RMC" in line and i < 3 * 100)]
    body = read_nmea(_write(tmp_path / "log.nmea", kept))["log"]
    assert body.start_ns == START_NS
    np.testing.assert_allclose(body.t, t, rtol=0, atol=1e-9)


def test_nmea_analysis_finds_the_curvature(tmp_path: Path) -> None:
    t, _, geodetic = _track(duration=40.0)
    path = _write(tmp_path / "log.nmea", _nmea_lines(t, geodetic))
    frame = analyze(read_nmea(path)).frames["log"]
    curvature = frame["curvature_1pm"].to_numpy()[20:-20]
    np.testing.assert_allclose(curvature, 1.0 / RADIUS_M, rtol=2e-3)


def test_nmea_checksum_errors_are_skipped_with_one_warning(tmp_path: Path) -> None:
    t, _, geodetic = _track(duration=2.0)
    lines = _nmea_lines(t, geodetic)
    lines[4] = lines[4][:-2] + "00"  # the second GGA
    lines[7] = lines[7][:-2] + "00"  # the third GGA
    path = _write(tmp_path / "log.nmea", lines)
    with pytest.warns(DataWarning) as caught:
        recording = read_nmea(path)
    messages = [str(w.message) for w in caught]
    assert messages == [
        f"{path}: 2 sentences with a wrong checksum were skipped (the first on line 5)"
    ]
    assert recording.metadata["checksum_errors"] == 2
    assert len(recording["log"]) == len(t) - 2


def test_nmea_gga_only_without_and_with_a_date(tmp_path: Path) -> None:
    t, _, geodetic = _track(duration=2.0)
    path = _write(tmp_path / "gga.nmea", [s for s in _nmea_lines(t, geodetic) if "GGA" in s])
    with pytest.warns(DataWarning, match="no RMC sentence gives the date; times counted from 1970"):
        undated = read_nmea(path)
    assert undated.metadata["dated"] is None
    assert undated["gga"].start_ns == (23 * 3600 + 59 * 60 + 50) * 1_000_000_000
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        dated = read_nmea(path, date="2024-05-01")
    assert dated.metadata["dated"] == "date option"
    assert dated["gga"].start_ns == START_NS
    assert read_nmea(path, date=dt.date(2024, 5, 1))["gga"].start_ns == START_NS
    with pytest.raises(UsageError, match="date must be YYYY-MM-DD"):
        read_nmea(path, date="1 May")


def test_nmea_rmc_only_gives_horizontal_positions(tmp_path: Path) -> None:
    t, _, geodetic = _track(duration=2.0)
    path = _write(tmp_path / "rmc.nmea", [s for s in _nmea_lines(t, geodetic) if "RMC" in s])
    with pytest.warns(DataWarning, match="no GGA sentences; positions from RMC"):
        recording = read_nmea(path)
    assert recording.metadata["samples_from"] == "RMC"
    body = recording["rmc"]
    assert body.start_ns == START_NS
    flat = geodetic * [1.0, 1.0, 0.0]
    expected = geodetic_to_enu(flat, (geodetic[0, 0], geodetic[0, 1], 0.0))
    np.testing.assert_allclose(body.position, expected, rtol=0, atol=5e-4)


def test_nmea_sentences_without_fix_are_dropped(tmp_path: Path) -> None:
    t, _, geodetic = _track(duration=2.0)
    lines = _nmea_lines(t, geodetic)
    lines.insert(0, _sentence("GPGGA,235949.90,,,,,0,00,99.9,,M,,M,,"))
    lines.insert(0, _sentence("GPRMC,235949.90,V,,,,,,,010524,,,N"))
    path = _write(tmp_path / "log.nmea", lines)
    with pytest.warns(DataWarning, match="1 of 21 GGA sentences have no fix and were dropped"):
        body = read_nmea(path)["log"]
    assert len(body) == len(t)


@pytest.mark.parametrize(
    ("line", "message"),
    [
        ("hello", "line 4: not an NMEA sentence: 'hello'"),
        (
            _sentence("GPGGA,2359x0.00,4808.2292,N,01134.5674,E,1,08,0.9,500.0,M,47.0,M,,"),
            "line 4: malformed GGA sentence (time '2359x0.00' is not hhmmss.sss)",
        ),
        (
            _sentence("GPGGA,235950.00,4808.2292,N,01134.5674,E,1,08,0.9,,M,47.0,M,,"),
            "line 4: malformed GGA sentence (a fix without altitude)",
        ),
        (
            _sentence("GPGGA,235950.00,4808.2292,X,01134.5674,E,1,08,0.9,500,M,47.0,M,,"),
            "line 4: malformed GGA sentence (hemisphere 'X'/'E' is not N/S and E/W)",
        ),
        (
            _sentence("GPRMC,235950.00,A,48x8.2292,N,01134.5674,E,0.0,0.0,320524,,,A"),
            "line 4: malformed RMC sentence (Geographic coordinate value '48x8.2292' is not "
            "valid DDDMM.MMM)",
        ),
    ],
)
def test_nmea_malformed_lines_are_named(tmp_path: Path, line: str, message: str) -> None:
    t, _, geodetic = _track(duration=0.1)
    lines = _nmea_lines(t, geodetic)
    path = _write(tmp_path / "bad.nmea", [*lines, line])
    with pytest.raises(DataError, match=_exact(f"{path}: {message}")):
        read_nmea(path)


def test_nmea_without_positions(tmp_path: Path) -> None:
    path = _write(tmp_path / "gsv.nmea", [_sentence("GPGSV,1,1,01,03,03,111,00")])
    with pytest.raises(DataError, match=_exact(f"{path}: no GGA or RMC sentence")):
        read_nmea(path)
    with pytest.raises(UsageError, match="read_nmea: unknown option 'time'"):
        read_nmea(path, time="log")


def test_nmea_probe(tmp_path: Path) -> None:
    t, _, geodetic = _track(duration=1.0)
    nmea = _write(tmp_path / "log.txt", _nmea_lines(t, geodetic))
    tum = tmp_path / "tum.txt"
    tum.write_text("1.0 0 0 0 0 0 0 1\n", encoding="utf-8")
    csv = tmp_path / "run.csv"
    csv.write_text("t,x,y,z\n0,1,2,3\n", encoding="utf-8")
    assert looks_like_nmea(nmea)
    for other in (tum, csv, tmp_path, tmp_path / "missing.nmea"):
        assert not looks_like_nmea(other), other
