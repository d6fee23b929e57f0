"""firmware/hal_avr host tests: the portable parts of the AVR drivers, built for the host.

The TWI state machine and its timeouts, I2C bus recovery, the MPU6050 / HMC5883L / QMC5883L /
PCF8574-LCD drivers against simulated devices, the motor shield bit map, sonar echo timing, the
serial command line and the EEPROM settings are plain C++ (no Arduino.h); a GoogleTest program
(firmware/hal_avr/tests, built by its Makefile with the core's strict warnings) checks them.
"""

from __future__ import annotations

import re
import shutil
import subprocess
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
TESTS = REPO / "firmware" / "hal_avr" / "tests"

pytestmark = pytest.mark.skipif(
    shutil.which("g++") is None or not Path("/usr/include/gtest/gtest.h").exists(),
    reason="needs g++ and GoogleTest (Debian g++ libgtest-dev)")


def test_hal_portable_logic_passes():
    build = REPO / "build" / "hal-host-tests"
    made = subprocess.run(["make", "-s", "-j2", "-C", str(TESTS), f"BUILD={build}"],
                          capture_output=True, text=True)
    assert made.returncode == 0, made.stdout + made.stderr
    run = subprocess.run([str(build / "test_hal_avr"), "--gtest_brief=1"], capture_output=True, text=True)
    assert run.returncode == 0, run.stdout + run.stderr
    passed = re.search(r"\[  PASSED  \] (\d+) tests", run.stdout)
    assert passed is not None, run.stdout
    assert int(passed.group(1)) >= 50
