"""``megarover run`` / ``demo`` / ``schema``: outputs, exit codes, one-line errors, no half-written folder,
determinism by seed."""

from __future__ import annotations

import csv
import json
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from megarover.cli import main
from megarover.scenario import SUMMARY_KEYS, bundled_scenario

sitl = pytest.importorskip("megarover._core").__dict__.get("sitl")
needs_sim = pytest.mark.skipif(sitl is None, reason="megarover._core was built without the simulator")

SHORT = """
name: short
mode: target
duration_s: 3
target: {x_m: 1.0, y_m: 0.0}
world:
  obstacles:
    - {box: {center_m: [3.0, 0.0], size_m: [0.3, 0.3]}}
"""


@pytest.fixture()
def short(tmp_path) -> Path:
    path = tmp_path / "short.yaml"
    path.write_text(SHORT)
    return path


def _leftovers(folder: Path) -> list[str]:
    return sorted(p.name for p in folder.iterdir() if p.name.startswith("."))


@needs_sim
def test_run_writes_every_output(short, tmp_path, capsys):
    out = tmp_path / "run"
    assert main(["run", str(short), "--out", str(out)]) == 0
    printed = capsys.readouterr().out
    assert f"results in {out}/" in printed and "report.html" in printed
    assert sorted(p.name for p in out.iterdir()) == [
        "events.csv",
        "report.html",
        "sdlog",
        "summary.json",
        "trajectory.csv",
    ]
    summary = json.loads((out / "summary.json").read_text())
    assert tuple(summary)[: len(SUMMARY_KEYS)] == SUMMARY_KEYS
    assert summary["scenario"] == "short" and summary["mode"] == "target"
    assert summary["outcome"] in ("reached", "timeout", "stopped")
    assert summary["line_progress"] is None and summary["line_cross_track_rms_m"] is None
    assert isinstance(summary["failsafe_events"], int) and isinstance(summary["rejected_frames"], int)
    assert summary["sim_time_s"] > 0 and summary["real_time_factor"] > 1

    with open(out / "trajectory.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    assert {"t_s", "x_m", "y_m", "yaw_rad", "est_x_m", "est_y_m", "est_yaw_rad"} <= set(rows[0])
    assert float(rows[-1]["t_s"]) == pytest.approx(summary["sim_time_s"], abs=0.03)
    assert float(rows[0]["x_m"]) == 0.0

    from megarover import _core

    logs = list((out / "sdlog").iterdir())
    assert [p.name for p in logs] == ["LOG00001.CSV"]
    lines = logs[0].read_text().splitlines(keepends=True)
    assert _core.log.is_header(lines[0])
    assert len(lines) > 10
    for line in lines[1:]:
        status, record, _ = _core.log.parse_row(line)
        assert record is not None, (status, line)
    html = (out / "report.html").read_text()
    assert '<svg id="map"' in html and "short" in html
    assert _leftovers(tmp_path) == []


@needs_sim
def test_bad_scenario_is_one_line_exit_2_and_writes_nothing(tmp_path, capsys):
    bad = tmp_path / "bad.yaml"
    bad.write_text(SHORT.replace("size_m: [0.3, 0.3]", "size_m: [0.3, -0.3]"))
    out = tmp_path / "out"
    assert main(["run", str(bad), "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "Traceback" not in err
    assert f"{bad}: world.obstacles[0].box.size_m[1]: " in err
    assert not out.exists() and _leftovers(tmp_path) == []


def test_missing_file_and_bad_options_exit_2(tmp_path, capsys):
    assert main(["run", str(tmp_path / "nope.yaml")]) == 2
    assert "nope.yaml: no such file" in capsys.readouterr().err
    assert main(["run", "x.yaml", "--seed", "abc"]) == 2
    assert "invalid int value" in capsys.readouterr().err
    assert main(["run"]) == 2
    assert "required: SCENARIO.yaml" in capsys.readouterr().err


@needs_sim
def test_out_that_is_not_a_run_folder_is_refused(short, tmp_path, capsys):
    out = tmp_path / "mine"
    out.mkdir()
    (out / "thesis.tex").write_text("precious")
    assert main(["run", str(short), "--out", str(out)]) == 2
    assert "not a megarover run folder" in capsys.readouterr().err
    assert (out / "thesis.tex").read_text() == "precious" and _leftovers(tmp_path) == []


@needs_sim
def test_a_previous_run_folder_is_replaced_whole(short, tmp_path):
    out = tmp_path / "run"
    assert main(["run", str(short), "--out", str(out), "--quiet"]) == 0
    (out / "stale.txt").write_text("old")
    assert main(["run", str(short), "--out", str(out), "--quiet", "--seed", "5"]) == 0
    assert not (out / "stale.txt").exists()
    assert json.loads((out / "summary.json").read_text())["seed"] == 5
    assert _leftovers(tmp_path) == []


@needs_sim
def test_same_seed_same_bytes_other_seed_other_run(short, tmp_path):
    outs = []
    for name, seed in (("a", 3), ("b", 3), ("c", 4)):
        out = tmp_path / name
        assert main(["run", str(short), "--out", str(out), "--seed", str(seed), "--quiet"]) == 0
        outs.append(out)
    a, b, c = ((o / "trajectory.csv").read_bytes() for o in outs)
    assert a == b
    assert (outs[0] / "sdlog" / "LOG00001.CSV").read_bytes() == (
        outs[1] / "sdlog" / "LOG00001.CSV"
    ).read_bytes()
    assert a != c


@needs_sim
def test_progress_bar_on_request(short, tmp_path, capsys):
    assert main(["run", str(short), "--out", str(tmp_path / "p"), "--progress", "--quiet"]) == 0
    err = capsys.readouterr().err
    assert "short [" in err and "100.0%" in err


@needs_sim
def test_bundled_scenario_by_name_and_list(tmp_path, capsys):
    assert main(["run", "--list"]) == 0
    listed = capsys.readouterr().out
    assert "default" in listed and "u-trap" in listed
    assert main(["run", "dr-straight-2s", "--out", str(tmp_path / "dr"), "--quiet"]) == 0
    assert json.loads((tmp_path / "dr" / "summary.json").read_text())["scenario"] == "dr-straight-2s"


@needs_sim
def test_demo_runs_the_default_scenario_and_says_where_the_report_is(tmp_path):
    # As a user types it, from a fresh working directory: out/demo by default.
    proc = subprocess.run(
        [sys.executable, "-m", "megarover", "demo"],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        timeout=300,
        check=False,
    )
    assert proc.returncode == 0, proc.stderr
    report = tmp_path / "out" / "demo" / "report.html"
    assert report.is_file()
    assert report.resolve().as_uri() in proc.stdout
    summary = json.loads((tmp_path / "out" / "demo" / "summary.json").read_text())
    assert summary["scenario"] == "default" and summary["collisions"] == 0
    assert bundled_scenario("default").is_file()


def test_schema_command_prints_the_json_schema(capsys):
    assert main(["schema", "--compact"]) == 0
    out = capsys.readouterr().out
    assert out.count("\n") == 1
    schema = json.loads(out)
    assert schema["title"] == "megarover scenario" and "faults" in schema["properties"]


CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")


@needs_sim
@pytest.mark.skipif(
    CHROMIUM is None, reason="chromium is not installed (Debian: apt-get install -y chromium)"
)
def test_report_of_a_real_run_renders_in_headless_chromium(tmp_path):
    out = tmp_path / "run"
    assert main(["run", "fault-link-blackout", "--out", str(out), "--quiet"]) == 0
    report = out / "report.html"
    proc = subprocess.run(
        [
            CHROMIUM,
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-background-networking",
            "--no-first-run",
            "--enable-logging=stderr",
            "--v=0",
            "--dump-dom",
            report.as_uri(),
        ],
        capture_output=True,
        text=True,
        timeout=60,
        check=False,
    )
    assert proc.returncode == 0, proc.stderr[-2000:]
    assert '<svg id="map"' in proc.stdout and 'id="truth-path"' in proc.stdout
    assert "failsafe_entered" in proc.stdout  # the blackouts are in the events list
    assert [line for line in proc.stderr.splitlines() if "CONSOLE" in line] == []
