"""Cycle counts of the motor board's control step and its building blocks on the ATmega2560.

Builds bench/avr/kernels.cpp against the firmware's own core archive (build/avr/librover.a from
``make firmware``, same flags and LTO), runs it in simavr (cycle-exact, no peripherals) and prints,
per kernel, the cycles per call and the time at 16 MHz; the control-step kernels also as a share of
the 5 ms budget of issue 4. The primitive float operations are the baseline the rest is read
against: on the AVR a float multiply is a library call of ~150 cycles, a comparison ~70, a
division or a square root ~500, sinf + cosf ~3700 (hence the integer and table tricks in core).

    python bench/bench_avr.py [--no-build] [--json]

Exits 1 when the deterministic control step (EKF, potential field near a wall, cascade, status)
takes more than the 5 ms budget; the harness report (``megarover firmware report``) is the
measurement in context (interrupts, real sensor traffic).
"""

from __future__ import annotations

import argparse
import json
import re
import shlex
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
F_CPU = 16_000_000
BUDGET_US = 5000.0


def firmware_flags() -> tuple[list[str], list[str]]:
    """The firmware build's own compile and link flags (``make -C firmware/avr print-flags``)."""
    out = subprocess.run(["make", "-s", "-C", str(ROOT / "firmware" / "avr"), "print-flags"], check=True,
                         capture_output=True, text=True).stdout
    flags = dict(line.split(" ", 1) for line in out.splitlines() if " " in line)
    return shlex.split(flags["CXXFLAGS"]), shlex.split(flags["LDFLAGS"])


def build_and_run(no_build: bool) -> dict[str, int]:
    for tool in ("avr-g++", "avr-gcc", "simavr"):
        if shutil.which(tool) is None:
            sys.exit(f"bench_avr: {tool} is missing (Debian gcc-avr, avr-libc, simavr)")
    if not no_build:
        subprocess.run(["make", "-s", "-C", str(ROOT / "firmware" / "avr")], check=True)
    lib = ROOT / "build" / "avr" / "librover.a"
    if not lib.is_file():
        sys.exit(f"bench_avr: {lib} is missing: run make firmware")
    cxxflags, ldflags = firmware_flags()
    with tempfile.TemporaryDirectory(prefix="megarover-bench-avr-") as tmp:
        obj, elf = Path(tmp) / "kernels.o", Path(tmp) / "kernels.elf"
        source = ROOT / "bench" / "avr" / "kernels.cpp"
        subprocess.run(["avr-g++", *cxxflags, "-c", str(source), "-o", str(obj)], check=True)
        subprocess.run(["avr-gcc", *ldflags, "-o", str(elf), str(obj), str(lib), "-lm"], check=True)
        # The kernel program ends with cli + sleep, which ends simavr's run; UART0 goes to stderr.
        proc = subprocess.run(["simavr", "-m", "atmega2560", "-f", str(F_CPU), str(elf)], capture_output=True,
                              text=True, timeout=600)
    text = re.sub(r"\x1b\[[0-9;]*m", "", proc.stderr).replace("..", "\n")
    counts = {}
    for line in text.splitlines():
        m = re.fullmatch(r"\s*([A-Za-z0-9_+]+) (\d+)\.?\s*", line)  # simavr shows the newline as "."
        if m:
            counts[m.group(1)] = int(m.group(2))
    if "control_step_worst" not in counts:
        sys.exit("bench_avr: the kernel program printed no results:\n" + text[-2000:])
    return counts


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--no-build", action="store_true", help="use the existing build/avr/librover.a")
    ap.add_argument("--json", action="store_true", help="print one JSON object")
    args = ap.parse_args()
    counts = build_and_run(args.no_build)
    overhead = counts.get("empty", 0)
    rows = []
    for name, cycles in counts.items():
        step = name.startswith(("control_", "idle_"))  # whole ticks, measured on their own
        net = cycles if step or name == "empty" else cycles - overhead
        us = net * 1e6 / F_CPU
        rows.append({"kernel": name, "cycles": net, "us": round(us, 2),
                     "budget_share": round(us / BUDGET_US, 3) if step else None})
    if args.json:
        print(json.dumps(rows, indent=1))
    else:
        print(f"{'kernel':22s} {'cycles':>9s} {'us @16MHz':>10s}  share of the 5 ms step budget")
        for r in rows:
            share = f"{100 * r['budget_share']:5.1f} %" if r["budget_share"] is not None else ""
            print(f"{r['kernel']:22s} {r['cycles']:9d} {r['us']:10.1f}  {share}")
        print("(primitive operations net of the loop's own 'empty' cost; the kernels' inputs are volatile)")
    worst_us = counts["control_step_worst"] * 1e6 / F_CPU
    return 0 if worst_us <= BUDGET_US else 1


if __name__ == "__main__":
    sys.exit(main())
