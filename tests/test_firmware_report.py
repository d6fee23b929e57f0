"""``megarover firmware report``: both boards' real .elf files in simavr must meet issue 4's targets.

One report (built if needed, a few simulated seconds per board) is shared by the tests: sizes
against the budgets, the stack headroom, the sensor board's 20 ms frame period and 5 ms worst loop,
the motor board's 5 ms worst control step with the EKF and the potential field (among two posts and
in a U pocket that makes it escape), and the harness's checks of what the boards produced against
the host build of the core. The harness's own
self-test firmware (firmware/avr/harness/testfw) checks the emulation itself.
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from megarover.cli import firmware, main

REPO = Path(__file__).resolve().parents[1]

pytestmark = pytest.mark.skipif(
    bool(firmware.missing_tools()),
    reason="AVR toolchain or simavr missing: " + ", ".join(firmware.missing_tools())
    + " (Debian gcc-avr avr-libc binutils-avr arduino-core-avr libsimavr-dev; .ci/run installs them)")

SECONDS = 4.0


@pytest.fixture(scope="module")
def report():
    proc = subprocess.run([sys.executable, "-m", "megarover", "firmware", "report", "--json",
                           "--seconds", str(SECONDS)], capture_output=True, text=True, cwd=REPO)
    assert proc.returncode in (0, 1), proc.stderr
    return json.loads(proc.stdout)


@pytest.mark.parametrize("board", firmware.BOARDS)
def test_report_has_the_issue_fields(report, board):
    s = report[board]
    for key in ("flash_bytes", "flash_limit", "ram_bytes", "ram_limit", "stack_free_min_bytes",
                "loop_worst_us"):
        assert key in s
    assert ("frame_period_ms" if board == "sensor_board" else "control_step_worst_us") in s
    assert s["flash_limit"] == 126976 and s["ram_limit"] == 4096


@pytest.mark.parametrize("board", firmware.BOARDS)
def test_size_budgets(report, board):
    s = report[board]
    assert s["flash_bytes"] <= s["flash_limit"], f"{board}: flash {s['flash_bytes']} B"
    assert s["ram_bytes"] <= s["ram_limit"], f"{board}: static RAM {s['ram_bytes']} B"


@pytest.mark.parametrize("board", firmware.BOARDS)
def test_stack_headroom(report, board):
    s = report[board]
    assert s["stack_free_min_bytes"] >= firmware.STACK_FREE_MIN, s["board_status"]


def test_sensor_board_frame_period_and_loop(report):
    s = report["sensor_board"]
    assert abs(s["frame_period_ms"] - 20.0) <= 0.5
    assert s["loop_worst_us"] <= 5000.0, \
        "worst loop() spent its time in: " + "; ".join(s["profile_worst_loop"])


def test_motor_board_control_step(report):
    s = report["motor_board"]
    assert s["commands"] == ["observer ekf", "env outdoor"]
    # Both worlds ran: the worst is the worse of the two (the pocket makes the guidance escape).
    worlds = s["control_step_worst_by_world_us"]
    assert set(worlds) == {"posts", "pocket"}
    assert s["control_step_worst_us"] == max(worlds.values())
    # The long ticks (control steps, mostly) average between 1 ms and the worst one; the mean over
    # every tick is far lower (the idle ticks between frames).
    assert 1000.0 < s["long_tick_mean_us"] <= s["control_step_worst_us"]
    assert s["tick_mean_us"] < s["long_tick_mean_us"]
    assert s["control_step_worst_us"] <= 5000.0, \
        "worst control step spent its time in: " + "; ".join(s["profile_worst_step"])


def test_motor_board_escapes_the_pocket_like_the_host_core(report):
    # The pocket runs exercise the escape on the AVR; in lockstep every status and pin state
    # matches the host MotorBoard's.
    checks = {c["name"]: c for c in report["motor_board"]["checks"]}
    for name in ("pocket_lockstep_status_vs_host_motorboard",
                 "pocket_lockstep_shield_pins_vs_host_motorboard", "pocket_drives"):
        assert checks[name]["ok"], checks[name]["detail"]


@pytest.mark.parametrize("board", firmware.BOARDS)
def test_harness_checks(report, board):
    failed = [f"{c['name']}: {c['detail']}" for c in report[board]["checks"] if not c["ok"]]
    assert not failed, "\n".join(failed)


def test_motor_board_matches_host_core_in_lockstep(report):
    checks = {c["name"]: c for c in report["motor_board"]["checks"]}
    for name in ("lockstep_status_vs_host_motorboard", "lockstep_shield_pins_vs_host_motorboard"):
        assert checks[name]["ok"], checks[name]["detail"]


def test_cli_usage_errors(capsys):
    assert main(["firmware"]) == 2
    assert main(["firmware", "report", "--seconds", "0.5", "--no-build"]) == 2
    assert "--seconds must be in" in capsys.readouterr().err


def test_harness_selftest():
    """The emulation itself, on the harness's own plain-Arduino test firmware."""
    harness = REPO / "firmware" / "avr" / "harness"
    proc = subprocess.run(["make", "-s", "-C", str(harness), "selftest"], capture_output=True, text=True)
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-2000:]
