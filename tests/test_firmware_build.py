"""The AVR build of both sketches (firmware/avr/Makefile) and its size budgets (check_sizes.sh).

Builds from scratch into a temporary directory, so it also proves that a fresh clone builds: no
warning may come from our code (the Arduino core is compiled with its own -w, as the IDE does).
"""

from __future__ import annotations

import re
import shutil
import subprocess
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
AVR = REPO / "firmware" / "avr"
BOARDS = ("sensor_board", "motor_board")
FLASH_LIMIT = 126976
RAM_LIMIT = 4096

pytestmark = pytest.mark.skipif(
    shutil.which("avr-gcc") is None or not Path("/usr/share/arduino/hardware/arduino/avr").is_dir(),
    reason="needs gcc-avr, avr-libc and arduino-core-avr (.ci/run installs them)")


@pytest.fixture(scope="module")
def build(tmp_path_factory) -> tuple[Path, str]:
    out = tmp_path_factory.mktemp("avr")
    made = subprocess.run(["make", "-C", str(AVR), "-j2", f"BUILD={out}", "all"],
                          capture_output=True, text=True)
    assert made.returncode == 0, made.stdout[-3000:] + made.stderr[-3000:]
    return out, made.stdout + made.stderr


@pytest.fixture(scope="module")
def sizes(build) -> dict[str, dict[str, int]]:
    out, _ = build
    run = subprocess.run(["bash", str(AVR / "check_sizes.sh"), str(out)], capture_output=True, text=True)
    result: dict[str, dict[str, int]] = {}
    for line in run.stdout.splitlines():
        m = re.match(r"(\w+)\s+flash\s+(\d+) B \(limit (\d+)\)\s+static RAM\s+(\d+) B \(limit (\d+);", line)
        if m:
            result[m.group(1)] = {"flash": int(m.group(2)), "flash_limit": int(m.group(3)),
                                  "ram": int(m.group(4)), "ram_limit": int(m.group(5))}
    over = any(v["flash"] > v["flash_limit"] or v["ram"] > v["ram_limit"] for v in result.values())
    assert run.returncode == (1 if over else 0), run.stdout + run.stderr
    return result


def test_both_sketches_build_without_warnings(build):
    out, log = build
    for board in BOARDS:
        assert (out / f"{board}.elf").stat().st_size > 0
        hex_lines = (out / f"{board}.hex").read_text().splitlines()
        assert hex_lines[0].startswith(":") and hex_lines[-1] == ":00000001FF"
    warnings = [line for line in log.splitlines() if "warning:" in line]
    assert warnings == []


def test_check_sizes_reports_flash_and_ram_of_each_board(sizes):
    assert set(sizes) == set(BOARDS)
    for board, s in sizes.items():
        assert s["flash_limit"] == FLASH_LIMIT and s["ram_limit"] == RAM_LIMIT
        assert 10000 < s["flash"] <= FLASH_LIMIT, board
        assert s["ram"] > 1000, board


def test_motor_board_static_ram_within_budget(sizes):
    assert sizes["motor_board"]["ram"] <= RAM_LIMIT


def test_sensor_board_static_ram_within_budget(sizes):
    assert sizes["sensor_board"]["ram"] <= RAM_LIMIT


def _symbols(elf: Path) -> set[str]:
    """Defined symbols (the unused interrupt vectors are weak aliases of __bad_interrupt: left out)."""
    out = subprocess.run(["avr-nm", str(elf)], capture_output=True, text=True, check=True).stdout
    rows = (line.split() for line in out.splitlines())
    return {parts[-1] for parts in rows if len(parts) == 3 and parts[1] != "W"}


def test_interrupts_markers_and_no_heap(build):
    out, _ = build
    expected = {
        # TWI, INT4/INT5 (encoders), PCINT2 (sonar echoes), USART1 RX (GPS), USART2 (UART link);
        # the Arduino core adds timer 0 (micros) and USART0 (Serial).
        "sensor_board": {"__vector_39", "__vector_5", "__vector_6", "__vector_11", "__vector_36",
                         "__vector_51", "__vector_52"},
        "motor_board": {"__vector_39", "__vector_51", "__vector_52"},
    }
    for board in BOARDS:
        elf = out / f"{board}.elf"
        syms = _symbols(elf)
        assert expected[board] <= syms, board
        assert "rover_early_init" in syms  # .init3: reset cause, watchdog off, stack paint
        assert not {"malloc", "free", "_Znwj", "_Znaj"} & syms, board
        # HardwareSerial1/2 and Wire are not linked: the HAL has its own UARTs and TWI driver.
        assert not {"Serial1", "Serial2", "Wire", "twi_init"} & syms, board
        asm = subprocess.run(["avr-objdump", "-d", str(elf)],
                             capture_output=True, text=True, check=True).stdout
        for mark in ("sbi\t0x1e, 0", "cbi\t0x1e, 0", "sbi\t0x1e, 1", "cbi\t0x1e, 1"):
            assert mark in asm, (board, mark)  # GPIOR0 loop / tick markers for the simavr harness
