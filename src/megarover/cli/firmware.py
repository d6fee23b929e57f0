"""``megarover firmware report``: both boards' real firmware in the AVR emulator.

Builds the two ``.elf`` files (``make -C firmware/avr``) and the libsimavr harness
(``make -C firmware/avr/harness``) when needed, runs each board for a few simulated seconds with its
peripherals emulated (``firmware/avr/harness/README.md``), and prints per board the figures of
issue 4: flash and static RAM against their budgets, the stack's minimum headroom, the worst
``loop()`` time, the sensor board's frame period and the motor board's worst control step, each
against its target, plus the harness's own checks against the host build of the core.

The motor board runs in two worlds, among two posts and in front of a U pocket (where the guidance
is busiest and escapes), each twice: in real time (frames every 20 ms, as the sensor board sends
them: the timing figures; the worst control step is the worse of the two worlds) and in lockstep
(each frame only once the board has handled the previous one, so that its status frames and shield
pins can be compared exactly with a host ``MotorBoard``).
It runs with the EKF and outdoor GPS (``observer ekf``, ``env outdoor`` on its console), the
heaviest configuration. The sensor board logs to an emulated SD card holding a FAT16 image made with
``mkfs.vfat``; the image is checked with ``fsck.vfat -n`` and listed with ``mdir`` afterwards
(without dosfstools the card is left out, which the firmware must cope with).

Exit code: 0 every target met and every check passed, 1 otherwise (the report is still printed),
2 when the tools are missing or a build fails.
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path
from typing import Any

from megarover.cli import UsageError

PROG = "megarover firmware"

# Issue 4 budgets and targets (16 MHz).
FLASH_LIMIT = 126976  # 50 % of the ATmega2560's 253952 B of application flash
RAM_LIMIT = 4096  # 50 % of its 8 KB SRAM for .data + .bss + .noinit
FRAME_PERIOD_MS = 20.0
FRAME_PERIOD_TOL_MS = 0.5
LOOP_WORST_US = 5000.0
CONTROL_STEP_WORST_US = 5000.0
# The harness's own margin: the painted stack must never come closer than this to .bss.
STACK_FREE_MIN = 256

MOTOR_COMMANDS = ("observer ekf", "env outdoor")
# The motor board's second run: a U pocket across the path (circles x, y, r in m), 1.5 m ahead.
# The guidance's costliest steps are there: inside the pocket, with both walls in the memory,
# and escaping from it; the harness's default world (two posts) never makes it escape.
MOTOR_POCKET = ";".join(f"{x},{y},0.1" for x, y in (
    [(1.5, -0.5 + 0.2 * k) for k in range(6)] + [(1.3, 0.6), (1.1, 0.6), (0.9, 0.6), (1.3, -0.6), (1.1, -0.6),
                                                  (0.9, -0.6)]))
BOARDS = ("sensor_board", "motor_board")


def repo_root() -> Path:
    """The source tree (MEGAROVER_REPO, else the checkout this package is installed from)."""
    env = os.environ.get("MEGAROVER_REPO")
    root = Path(env) if env else Path(__file__).resolve().parents[3]
    if not (root / "firmware" / "avr" / "harness" / "Makefile").is_file():
        raise UsageError(f"{PROG}: error: {root} is not a megarover source tree (set MEGAROVER_REPO)")
    return root


def missing_tools() -> list[str]:
    """Tools the report needs that are not installed (Debian packages in brackets)."""
    missing = []
    for tool, pkg in (("avr-gcc", "gcc-avr"), ("avr-size", "binutils-avr"), ("make", "make"), ("g++", "g++")):
        if shutil.which(tool) is None:
            missing.append(f"{tool} ({pkg})")
    if not Path("/usr/include/simavr/sim_avr.h").is_file():
        missing.append("simavr headers (libsimavr-dev)")
    if not Path("/usr/share/arduino/hardware/arduino/avr/cores/arduino/Arduino.h").is_file():
        missing.append("Arduino core (arduino-core-avr)")
    return missing


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("firmware", help="the boards' firmware in the AVR emulator (simavr)",
                       description="Run both boards' real .elf files in simavr with their peripherals "
                                   "emulated and report sizes, timing, stack and the harness checks.")
    fsub = p.add_subparsers(dest="firmware_command", metavar="ACTION", parser_class=type(p))
    r = fsub.add_parser("report", help="build if needed, run both boards, print the figures",
                        description="Build if needed, run both boards in the harness and print, per board, "
                                    "flash/RAM against the budgets, stack headroom, worst loop time, the "
                                    "sensor board's frame period and the motor board's worst control step.")
    r.add_argument("--json", action="store_true", help="print one JSON object")
    r.add_argument("--seconds", type=float, default=5.0, metavar="S",
                   help="simulated seconds per run (default 5)")
    r.add_argument("--board", choices=("sensor", "motor", "both"), default="both", help="which board(s)")
    r.add_argument("--no-build", action="store_true", help="use the existing build (do not call make)")
    r.add_argument("--keep", metavar="DIR", help="keep the harness reports and SD images in DIR")
    p.set_defaults(run=run, firmware_parser=p)


def _make(args: list[str]) -> None:
    proc = subprocess.run(["make", "-s", *args], capture_output=True, text=True)
    if proc.returncode != 0:
        tail = (proc.stdout + proc.stderr).strip().splitlines()[-25:]
        print("\n".join(tail), file=sys.stderr)
        raise BuildError(f"{PROG}: error: make {' '.join(args)} failed")


class BuildError(Exception):
    """A build step failed (exit code 2)."""


def build(root: Path) -> None:
    jobs = os.environ.get("JOBS", "2")
    _make(["-C", str(root / "firmware" / "avr"), "-j", jobs, "all"])
    _make(["-C", str(root / "firmware" / "avr" / "harness"), "-j", jobs])


def sizes(elf: Path) -> dict[str, int]:
    """Flash (.text + .data) and static RAM (.data + .bss + .noinit), as check_sizes.sh counts them."""
    out = subprocess.run(["avr-size", "-A", str(elf)], capture_output=True, text=True, check=True).stdout
    sec: dict[str, int] = {}
    for line in out.splitlines():
        parts = line.split()
        if len(parts) >= 2 and parts[0].startswith(".") and parts[1].isdigit():
            sec[parts[0]] = int(parts[1])
    data = sec.get(".data", 0)
    return {"flash_bytes": sec.get(".text", 0) + data,
            "ram_bytes": data + sec.get(".bss", 0) + sec.get(".noinit", 0)}


def harness_cmd(root: Path, board: str, elf: Path, seconds: float) -> list[str]:
    hal = root / "firmware" / "hal_avr"
    cmd = [str(root / "build" / "avr-harness" / "megarover-avr-harness"), "--board", board, "--elf", str(elf),
           "--seconds", f"{seconds:g}", "--json"]
    for header in (hal / "board_pins.h", hal / "rover_config.h"):
        if header.is_file():
            cmd += ["--pins-header", str(header)]
    return cmd


def run_harness(cmd: list[str]) -> dict[str, Any]:
    proc = subprocess.run(cmd, capture_output=True, text=True)
    if proc.returncode not in (0, 1):
        detail = proc.stderr.strip()[-400:]
        raise BuildError(f"{PROG}: error: the harness failed (exit {proc.returncode}): {detail}")
    try:
        return json.loads(proc.stdout)
    except json.JSONDecodeError as exc:
        raise BuildError(f"{PROG}: error: the harness printed no report ({exc})") from None


def make_sd_image(path: Path) -> bool:
    """A blank 32 MB FAT16 card; False when dosfstools is missing."""
    mkfs = shutil.which("mkfs.vfat") or shutil.which("mkfs.fat")
    if mkfs is None:
        return False
    with open(path, "wb") as f:
        f.truncate(32 * 1024 * 1024)
    return subprocess.run([mkfs, "-F", "16", "-n", "ROVER", str(path)], capture_output=True).returncode == 0


def inspect_sd_image(path: Path) -> dict[str, Any]:
    """fsck verdict and the log files on the card after the run."""
    info: dict[str, Any] = {"image": str(path)}
    fsck = shutil.which("fsck.vfat") or shutil.which("fsck.fat")
    if fsck:
        proc = subprocess.run([fsck, "-n", str(path)], capture_output=True, text=True)
        info["fsck_ok"] = proc.returncode == 0
        info["fsck"] = (proc.stdout + proc.stderr).strip().splitlines()[-1:] or [""]
    if shutil.which("mdir"):
        proc = subprocess.run(["mdir", "-b", "-i", str(path), "::"], capture_output=True, text=True)
        files = [line.strip().split("/")[-1] for line in proc.stdout.splitlines() if line.strip()]
        info["log_files"] = files
        rows = 0
        for name in files:
            out = subprocess.run(["mtype", "-i", str(path), f"::/{name}"], capture_output=True,
                                 text=True).stdout
            rows += max(0, len([r for r in out.splitlines() if r.strip()]) - 1)
        info["log_rows"] = rows
    return info


def _check(ok: bool, value: Any, target: str) -> dict[str, Any]:
    return {"ok": bool(ok), "value": value, "target": target}


def _worst(rep: dict[str, Any], marker: str) -> float:
    return float(rep.get("timing", {}).get(marker, {}).get("worst_us", float("nan")))


# Checks of a real-time run that compare with the host MotorBoard: exact only in lockstep (in
# real time the board takes each frame up to a loop later than the host, and in the pocket a
# stagnation timer can then fire a frame apart and the two escapes differ from there on).
HOST_COMPARISONS = ("status_vs_host_motorboard", "shield_pins_vs_host_motorboard")
LOCKSTEP_CHECKS = (*HOST_COMPARISONS, "status_frames", "no_failsafe")


def board_summary(name: str, size: dict[str, int], rep: dict[str, Any],
                  lockstep: dict[str, Any] | None = None, pocket: dict[str, Any] | None = None,
                  pocket_lockstep: dict[str, Any] | None = None) -> dict[str, Any]:
    timing = rep.get("timing", {})
    loop_worst = _worst(rep, "loop")
    step_worst = _worst(rep, "step")
    if pocket is not None:
        # The worst of both real-time runs: the default world and the pocket.
        loop_worst = max(loop_worst, _worst(pocket, "loop"))
        step_worst = max(step_worst, _worst(pocket, "step"))
        if _worst(pocket, "step") >= _worst(rep, "step"):
            timing = pocket.get("timing", {})
    stack_free = int(rep.get("stack", {}).get("stack_free_min_bytes", -1))
    out: dict[str, Any] = {
        "flash_bytes": size["flash_bytes"], "flash_limit": FLASH_LIMIT,
        "ram_bytes": size["ram_bytes"], "ram_limit": RAM_LIMIT,
        "stack_free_min_bytes": stack_free,
        "loop_worst_us": round(loop_worst, 1),
    }
    targets = {
        "flash": _check(size["flash_bytes"] <= FLASH_LIMIT, size["flash_bytes"], f"<= {FLASH_LIMIT}"),
        "ram": _check(size["ram_bytes"] <= RAM_LIMIT, size["ram_bytes"], f"<= {RAM_LIMIT}"),
        "stack_free_min_bytes": _check(stack_free >= STACK_FREE_MIN, stack_free, f">= {STACK_FREE_MIN}"),
    }
    if name == "sensor_board":
        period = float(rep.get("frame_period_ms", float("nan")))
        out["frame_period_ms"] = round(period, 3)
        out["frame_gap_max_ms"] = round(float(rep.get("frame_gap_max_ms", float("nan"))), 2)
        targets["frame_period_ms"] = _check(abs(period - FRAME_PERIOD_MS) <= FRAME_PERIOD_TOL_MS, period,
                                            f"{FRAME_PERIOD_MS:g} +- {FRAME_PERIOD_TOL_MS:g}")
        targets["loop_worst_us"] = _check(loop_worst <= LOOP_WORST_US, loop_worst, f"<= {LOOP_WORST_US:g}")
        out["tick_worst_us"] = round(step_worst, 1)
    else:
        out["control_step_worst_us"] = round(step_worst, 1)
        if pocket is not None:
            out["control_step_worst_by_world_us"] = {"posts": round(_worst(rep, "step"), 1),
                                                      "pocket": round(_worst(pocket, "step"), 1)}
        # The mean over every tick mostly measures the idle ones between frames; the ticks over
        # 1 ms are the control steps and the few longest pieces of deferred observer work (a GPS
        # or compass update): their mean is close to the mean control step.
        step = timing.get("step", {})
        long_ticks = step.get("pulses_over_1ms", {})
        out["long_tick_mean_us"] = round(float(long_ticks.get("mean_us", float("nan"))), 1)
        out["tick_mean_us"] = round(float(step.get("mean_us", float("nan"))), 1)
        targets["control_step_worst_us"] = _check(step_worst <= CONTROL_STEP_WORST_US, step_worst,
                                                  f"<= {CONTROL_STEP_WORST_US:g}")
    out["boot_ms"] = rep.get("boot_ms")
    out["targets"] = targets
    checks = list(rep.get("checks", []))
    if lockstep is not None:
        checks += [dict(c, name=f"lockstep_{c['name']}") for c in lockstep.get("checks", [])
                   if c["name"] in LOCKSTEP_CHECKS]
    if pocket is not None:
        checks += [dict(c, name=f"pocket_{c['name']}") for c in pocket.get("checks", [])
                   if c["name"] not in HOST_COMPARISONS]
    if pocket_lockstep is not None:
        checks += [dict(c, name=f"pocket_lockstep_{c['name']}") for c in pocket_lockstep.get("checks", [])
                   if c["name"] in LOCKSTEP_CHECKS]
    out["checks"] = checks
    out["checks_failed"] = sum(1 for c in checks if not c["ok"])
    out["profile_worst_step"] = timing.get("step", {}).get("inclusive_worst", [])[:8]
    out["profile_worst_loop"] = timing.get("loop", {}).get("inclusive_worst", [])[:8]
    out["board_status"] = rep.get("board_status", {}).get("line", "")
    out["ok"] = out["checks_failed"] == 0 and all(t["ok"] for t in targets.values())
    return out


def report(args: argparse.Namespace) -> dict[str, Any]:
    root = repo_root()
    missing = missing_tools()
    if missing:
        raise BuildError(f"{PROG}: error: missing {', '.join(missing)}")
    if args.seconds <= 1.0 or args.seconds > 120:
        raise UsageError(f"{PROG}: error: --seconds must be in (1, 120], got {args.seconds:g}")
    if not args.no_build:
        build(root)
    elf_dir = root / "build" / "avr"
    result: dict[str, Any] = {"seconds": args.seconds, "f_cpu_hz": 16000000}
    keep = Path(args.keep) if args.keep else None
    if keep:
        keep.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory(prefix="megarover-fw-") as tmp:
        work = keep or Path(tmp)
        wanted = BOARDS if args.board == "both" else (f"{args.board}_board",)
        for name in wanted:
            elf = elf_dir / f"{name}.elf"
            if not elf.is_file():
                raise BuildError(f"{PROG}: error: {elf} does not exist (run make firmware)")
            size = sizes(elf)
            cmd = harness_cmd(root, name.split("_")[0], elf, args.seconds)
            lock = None
            if name == "sensor_board":
                img = work / "sd_card.img"
                sd_info = None
                after = work / "sd_card_after.img"
                if make_sd_image(img):
                    cmd += ["--sd", "sdhc", "--sd-image", str(img), "--sd-out", str(after)]
                rep = run_harness(cmd)
                if after.is_file():
                    sd_info = inspect_sd_image(after)
                    if not keep:
                        sd_info.pop("image", None)  # a temporary file, gone after the run
                summary = board_summary(name, size, rep)
                if sd_info is not None:
                    summary["sd_card"] = sd_info
                    ok = sd_info.get("fsck_ok", True) and sd_info.get("log_rows", 1) > 0
                    summary["checks"].append({"name": "sd_image_after_run", "ok": ok,
                                              "detail": json.dumps(sd_info)})
                    summary["checks_failed"] += 0 if ok else 1
                    summary["ok"] = summary["ok"] and ok
            else:
                for c in MOTOR_COMMANDS:
                    cmd += ["--command", c]
                rep = run_harness(cmd)
                lock = run_harness([*cmd, "--lockstep"])
                pocket = run_harness([*cmd, "--obstacles", MOTOR_POCKET])
                pocket_lock = run_harness([*cmd, "--obstacles", MOTOR_POCKET, "--lockstep"])
                summary = board_summary(name, size, rep, lock, pocket, pocket_lock)
                summary["commands"] = list(MOTOR_COMMANDS)
            if keep:
                (work / f"{name}.json").write_text(json.dumps(rep, indent=1))
                if lock is not None:
                    (work / f"{name}_lockstep.json").write_text(json.dumps(lock, indent=1))
                    (work / f"{name}_pocket.json").write_text(json.dumps(pocket, indent=1))
                    (work / f"{name}_pocket_lockstep.json").write_text(json.dumps(pocket_lock, indent=1))
            result[name] = summary
    result["ok"] = all(result[b]["ok"] for b in BOARDS if b in result)
    return result


def _fmt(v: Any) -> str:
    return f"{v:g}" if isinstance(v, float) else str(v)


def print_text(result: dict[str, Any]) -> None:
    for name in BOARDS:
        if name not in result:
            continue
        s = result[name]
        print(f"{name}: {'OK' if s['ok'] else 'NOT OK'}")
        keys = ["flash_bytes", "flash_limit", "ram_bytes", "ram_limit", "stack_free_min_bytes",
                "loop_worst_us"]
        keys += ["frame_period_ms"] if name == "sensor_board" else ["control_step_worst_us"]
        for k in keys:
            print(f"  {k:24s} {_fmt(s[k])}")
        for t_name, t in s["targets"].items():
            if not t["ok"]:
                print(f"  target missed: {t_name} = {_fmt(t['value'])} (target {t['target']})")
        for c in s["checks"]:
            if not c["ok"]:
                print(f"  check failed: {c['name']}: {c['detail']}")
        key = "profile_worst_loop" if name == "sensor_board" else "profile_worst_step"
        what = "loop()" if name == "sensor_board" else "control step"
        if not s["ok"] and s.get(key):
            # Skip the frames every sample is in (main, loop): the first ones that say something.
            hot = [p.strip() for p in s[key] if not p.strip().endswith((" main", " loop"))]
            print(f"  worst {what} spent its time in: " + "; ".join(hot[:6]))


def run(args: argparse.Namespace) -> int:
    if getattr(args, "firmware_command", None) != "report":
        args.firmware_parser.print_help()
        return 2
    try:
        result = report(args)
    except BuildError as exc:
        print(str(exc), file=sys.stderr)
        return 2
    if args.json:
        print(json.dumps(result, indent=1))
    else:
        print_text(result)
    return 0 if result["ok"] else 1
