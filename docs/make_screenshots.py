"""Take the pictures of ``docs/viewer-and-report.md``: the Rerun viewer, the report, figures.

The three-piece bogie and the Y25 run on seed-300m at the seed's 17.4 m/s (the toolkit's
simulator); their analyses are written as Rerun recordings and an HTML report in a
temporary folder, and pictured into ``docs/images/``:

* ``viewer_layout.png``, ``viewer_body.png``, ``viewer_contact.png``: the native viewer of
  rerun-sdk, headless (``rerun.Viewer.spawn``), 1600 × 1000, the time cursor at 130 m in the
  curve, on the tabs "Bodies compared", ``wheelset_front`` and "Wheel contact";
* ``report.png``: the top of the report in headless Chromium;
* ``figure_bank_angle.png``, ``compare_centrifugal_force.png``: two of the figures.

Needs the ``plot`` extra, rerun-sdk, a Vulkan driver (on a machine without a GPU, Mesa's
lavapipe; the script then runs itself under ``xvfb-run``) and Chromium.

Run: ``python docs/make_screenshots.py [OUTPUT_DIR]``.
"""

from __future__ import annotations

import os
import shutil
import socket
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

import frenet
from frenet.plots import compare_figures, figures, save_figure
from frenet.report import write_report
from frenet.rerun_bridge import log_results, results_blueprint
from frenet.sim import simulate

OUTPUT = Path(__file__).resolve().parent / "images"
WINDOW = (1600, 1000)
#: Where the viewer pictures put the time cursor: in the curve, distance in m.
CURSOR_M = 130
#: Viewer pictures: file name and the tab open (None: the first).
VIEWER_PICTURES = (
    ("viewer_layout.png", None),
    ("viewer_body.png", "wheelset_front"),
    ("viewer_contact.png", "Wheel contact"),
)
LOAD_S, SETTLE_S = 4.0, 2.0


def _compact(path: Path) -> None:
    """Rewrite a screenshot with a 256-colour palette (a third of the size, same look)."""
    from PIL import Image

    with Image.open(path) as image:
        reduced = image.convert("RGB").quantize(colors=256)
    reduced.save(path, optimize=True)


def _free_port() -> int:
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        return int(probe.getsockname()[1])


def _recording(results: Any, path: Path, tab: str | None) -> None:
    """Write ``results`` as an ``.rrd`` whose last blueprint opens on ``tab``."""
    import rerun as rr

    recording = rr.RecordingStream("frenet")
    recording.save(path)
    summary = log_results(results, recording, track=results.track, progress=False)
    if tab is not None:
        series = [p for decimation in summary.decimation.values() for p in decimation.series_rows]
        blueprint = results_blueprint(
            series,
            list(results.frames),
            ranges=summary.ranges,
            cameras=summary.cameras,
            options=summary.options,
            active_tab=tab,
        )
        recording.send_blueprint(blueprint, make_active=True)
    recording.flush()
    recording.disconnect()


def viewer_pictures(results: Any, output: Path, folder: Path) -> list[Path]:
    """Open each recording in a headless viewer, set the cursor and save the picture."""
    import rerun as rr

    written = []
    for name, tab in VIEWER_PICTURES:
        path = folder / f"{Path(name).stem}.rrd"
        _recording(results, path, tab)
        viewer = rr.Viewer.spawn(
            headless=True,
            port=_free_port(),
            hide_welcome_screen=True,
            extra_args=["--renderer", "vulkan", "--window-size", f"{WINDOW[0]}x{WINDOW[1]}"],
        )
        try:
            viewer.open(str(path))
            time.sleep(LOAD_S)
            viewer.set_time("distance_m", sequence=CURSOR_M, play_state="paused")
            time.sleep(SETTLE_S)
            viewer.save_screenshot(str(output / name))
        finally:
            viewer.quit()
        _compact(output / name)
        written.append(output / name)
    return written


def report_picture(results: Any, output: Path, folder: Path) -> Path:
    """The top of the report, in headless Chromium."""
    browser = next(
        (shutil.which(name) for name in ("chromium", "chromium-browser", "google-chrome")), None
    )
    if browser is None:
        raise SystemExit("make_screenshots: Chromium is needed for the report's picture")
    page = write_report(
        results,
        folder / "report.html",
        track=results.track,
        title="Frenet analysis of the three-piece bogie on seed-300m",
    )
    target = output / "report.png"
    subprocess.run(
        [
            browser,
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--hide-scrollbars",
            f"--user-data-dir={folder / 'chromium'}",
            f"--screenshot={target}",
            "--window-size=1100,1250",
            page.resolve().as_uri(),
        ],
        check=True,
        capture_output=True,
        timeout=120,
    )
    _compact(target)
    return target


def main(argv: list[str]) -> int:
    """Simulate, analyse, record and take the pictures."""
    if not os.environ.get("DISPLAY") and shutil.which("xvfb-run") and "--under-xvfb" not in argv:
        screen = f"{WINDOW[0]}x{WINDOW[1]}x24"
        command = ["xvfb-run", "-a", "-s", f"-screen 0 {screen}", sys.executable, __file__]
        return subprocess.call([*command, *argv, "--under-xvfb"])
    arguments = [argument for argument in argv if argument != "--under-xvfb"]
    output = Path(arguments[0]) if arguments else OUTPUT
    output.mkdir(parents=True, exist_ok=True)
    three_piece = frenet.analyze(simulate("three-piece", track="seed-300m"))
    y25 = frenet.analyze(simulate("y25", track="seed-300m"))
    with tempfile.TemporaryDirectory() as name:
        folder = Path(name)
        written = viewer_pictures(three_piece, output, folder)
        written.append(report_picture(three_piece, output, folder))
    bank = figures(three_piece, track=three_piece.track, bodies=["wheelset_front", "bolster"])
    written.append(save_figure(bank["frenet_bank_angle"], output / "figure_bank_angle.png", dpi=80))
    compared = compare_figures(three_piece, y25, labels=("three-piece", "Y25"), track=y25.track)
    written.append(
        save_figure(compared["centrifugal_force"], output / "compare_centrifugal_force.png", dpi=80)
    )
    for path in written:
        print(path)
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
