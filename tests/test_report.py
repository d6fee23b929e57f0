"""report.html: self-contained (no script, no external URL), shows the map, renders in headless
Chromium without console errors. Built from synthetic arrays, so it needs no simulator run."""

from __future__ import annotations

import math
import re
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

from megarover.report import ReportData, render_report, report_data
from megarover.scenario import bundled_scenario, load_scenario
from megarover.sitl import Event, RunResult, summarize

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")


def synthetic_result(duration_s: float = 12.0, dt: float = 0.02) -> RunResult:
    """A made-up run of the default scenario: round the boxes on the right, a failsafe at 3-3.2 s."""
    scenario = load_scenario(bundled_scenario("default"))
    t = np.arange(0.0, duration_s + 1e-9, dt)
    x = 4.0 * t / duration_s
    y = -0.6 * np.sin(np.pi * np.clip(x / 4.0, 0, 1)) ** 2
    yaw = np.arctan2(np.gradient(y), np.gradient(x))
    v = np.full_like(t, 4.0 / duration_s)
    failsafe = ((t >= 3.0) & (t < 3.2)).astype(np.uint8)
    arrays = {
        "t_s": t,
        "x_m": x,
        "y_m": y,
        "yaw_rad": yaw,
        "est_x_m": x + 0.02 * t / duration_s,
        "est_y_m": y - 0.01 * np.sin(t),
        "est_yaw_rad": yaw + 0.02,
        "v_left_m_s": v * 1.02,
        "v_right_m_s": v * 0.98,
        "pwm_left": np.full(len(t), 120, np.uint8),
        "pwm_right": np.full(len(t), 110, np.uint8),
        "dir_left": np.where(failsafe, 3, 1).astype(np.uint8),
        "dir_right": np.where(failsafe, 3, 1).astype(np.uint8),
        "failsafe": failsafe,
        "line_bits": np.zeros(len(t), np.uint8),
        "guidance_state": np.zeros(len(t), np.uint8),
        "clearance_m": np.hypot(x - 2.0, y) - 0.4,
        "tape_distance_m": np.full(len(t), np.inf),
        "tape_progress": np.zeros(len(t)),
        "target_distance_m": np.hypot(x - 4.0, y),
        "gyro_rate_rad_s": np.gradient(yaw) / dt,
        "fused_yaw_rad": yaw - 0.01,
    }
    events = [
        Event(3.1, "failsafe_entered", "no valid frame for 100 ms"),
        Event(3.2, "failsafe_left", ""),
        Event(4.0, "escape_started", "side right"),
        Event(duration_s, "truth_reached", ""),
    ]
    info = {
        "reached": True,
        "reached_time_s": duration_s,
        "collided": False,
        "collision_time_s": -1.0,
        "line_result": "",
        "end_time_s": duration_s,
        "end_reason": "reached",
        "target_x_m": 4.0,
        "target_y_m": 0.0,
        "wall_time_s": 0.05,
        "real_time_factor": duration_s / 0.05,
    }
    counters = {"collisions": 0, "failsafe_events": 1, "frames_rejected": 3, "frames_sent": 1200}
    result = RunResult(
        scenario=scenario,
        seed=1,
        arrays=arrays,
        events=events,
        log_lines=[],
        counters=counters,
        link={},
        info=info,
    )
    result.summary = summarize(result)
    return result


@pytest.fixture(scope="module")
def page(tmp_path_factory) -> Path:
    result = synthetic_result()
    html = render_report(report_data(result))
    path = tmp_path_factory.mktemp("report") / "report.html"
    path.write_text(html, encoding="utf-8")
    return path


def test_summary_of_the_synthetic_run():
    s = synthetic_result().summary
    assert s["outcome"] == "reached" and s["reached_target"] is True and s["collisions"] == 0
    assert s["final_distance_m"] == pytest.approx(0.0, abs=1e-9)
    assert s["line_progress"] is None and s["line_cross_track_rms_m"] is None  # not a line run
    assert s["path_length_m"] > 4.0
    assert s["min_clearance_m"] == pytest.approx(float(np.min(synthetic_result().arrays["clearance_m"])))
    assert s["expectations_met"] is True


def test_page_is_self_contained(page):
    html = page.read_text(encoding="utf-8")
    assert html.startswith("<!DOCTYPE html>")
    assert "<script" not in html.lower()
    assert not re.search(r"""(src|href)\s*=\s*["']?\s*(https?:)?//""", html, re.I)
    assert not re.search(r"url\(\s*['\"]?(https?:)?//", html, re.I)
    # The only URL is the SVG namespace, which browsers never fetch.
    assert set(re.findall(r"https?://[^\s\"'<>]+", html)) <= {"http://www.w3.org/2000/svg"}


def test_page_shows_map_charts_summary_and_events(page):
    html = page.read_text(encoding="utf-8")
    assert '<svg id="map"' in html and 'id="truth-path"' in html
    assert html.count("<polygon") >= 2 + 2  # two boxes + start and final footprints
    for title in (
        "tread speeds",
        "heading",
        "heading error",
        "PWM commands",
        "link health",
        "distance to the target",
    ):
        assert title in html, title
    assert 'id="summary"' in html and "localisation_error_rms_m" in html
    assert 'id="events"' in html and "failsafe_entered" in html and "escape_started" in html
    assert "failsafe (motors braked)" in html  # shaded failsafe band


def test_long_series_are_reduced_but_keep_their_extremes():
    from megarover.report import MAX_POINTS, _reduce

    x = np.arange(100_000, dtype=float)
    y = np.sin(x / 1000.0)
    y[54321] = 7.0
    xr, yr = _reduce(x, y)
    assert len(xr) <= MAX_POINTS + 10 and yr.max() == 7.0 and np.all(np.diff(xr) > 0)


def test_line_run_report_has_the_cross_track_chart():
    data = ReportData(
        name="line",
        mode="line",
        summary={"outcome": "completed"},
        arrays=synthetic_result().arrays,
        tapes=[[(0, 0), (4, 0)]],
    )
    html = render_report(data)
    assert "distance to the tape centreline" in html and 'class="tape"' in html


def _chromium(args: list[str], timeout: float = 60.0) -> subprocess.CompletedProcess:
    return subprocess.run(
        [
            CHROMIUM,
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-background-networking",
            "--no-first-run",
            "--disable-extensions",
            "--enable-logging=stderr",
            "--v=0",
            *args,
        ],
        capture_output=True,
        text=True,
        timeout=timeout,
        check=False,
    )


def _console_lines(stderr: str) -> list[str]:
    return [line for line in stderr.splitlines() if "CONSOLE" in line]


@pytest.mark.skipif(
    CHROMIUM is None, reason="chromium is not installed (Debian: apt-get install -y chromium)"
)
def test_console_check_catches_an_error(tmp_path):
    # The check below must be able to fail: a page that logs an error is seen as such.
    bad = tmp_path / "bad.html"
    bad.write_text("<!DOCTYPE html><html><body><script>console.error('boom')</script></body></html>")
    proc = _chromium(["--dump-dom", bad.as_uri()])
    assert any("boom" in line for line in _console_lines(proc.stderr)), proc.stderr[-2000:]


@pytest.mark.skipif(
    CHROMIUM is None, reason="chromium is not installed (Debian: apt-get install -y chromium)"
)
def test_renders_in_headless_chromium_without_console_errors_and_shows_the_map(page, tmp_path):
    proc = _chromium(["--dump-dom", page.as_uri()])
    assert proc.returncode == 0, proc.stderr[-2000:]
    assert '<svg id="map"' in proc.stdout and "truth-path" in proc.stdout
    assert _console_lines(proc.stderr) == []

    shot = tmp_path / "shot.png"
    proc = _chromium([f"--screenshot={shot}", "--window-size=1000,1400", "--hide-scrollbars", page.as_uri()])
    assert shot.is_file(), proc.stderr[-2000:]
    import matplotlib.image

    img = matplotlib.image.imread(str(shot))[..., :3]
    # The truth path (#0072B2), the box fill (#b9a27a) and the estimate (#E69F00) are painted.
    for rgb in ((0x00, 0x72, 0xB2), (0xB9, 0xA2, 0x7A), (0xE6, 0x9F, 0x00)):
        target = np.array(rgb) / 255.0
        close = np.all(np.abs(img - target) < 0.06, axis=-1)
        assert close.sum() > 30, f"colour {rgb} not on the screenshot"
    assert math.isfinite(float(img.mean()))
