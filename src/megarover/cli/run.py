"""``megarover run``: one closed-loop SITL run of a scenario file.

Writes DIR/summary.json, DIR/trajectory.csv, DIR/events.csv, DIR/sdlog/LOG00001.CSV (the sensor
board's SD log) and DIR/report.html, all at once (a temporary folder renamed at the end). Exit code
0 when the run completed, whatever its outcome; 2 on bad input, with one line naming the file, the
key and the reason.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path
from typing import TextIO

from megarover.cli import UsageError

PROG = "megarover run"
#: Simulated duration from which a terminal shows a progress bar [s].
LONG_RUN_S = 30.0


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("run", help="closed-loop SITL run of a scenario (summary, trajectory, SD log, report)",
                       description="Run a scenario with the boards' own code in closed loop with the "
                                   "simulated rover, and write summary.json, trajectory.csv, events.csv, "
                                   "sdlog/LOG00001.CSV and report.html into the output folder.")
    p.add_argument("scenario", metavar="SCENARIO.yaml", nargs="?",
                   help="scenario file, or the name of a bundled scenario (see --list)")
    add_common_options(p)
    p.add_argument("--list", action="store_true", help="list the bundled scenarios and exit")
    p.set_defaults(run=run)


def add_common_options(p: argparse.ArgumentParser, default_out: str | None = None) -> None:
    where = default_out or "out/<scenario name>"
    p.add_argument("--out", metavar="DIR", default=default_out, help=f"output folder (default {where})")
    p.add_argument("--seed", type=int, metavar="N", help="random seed (default: the scenario's seed)")
    p.add_argument("--progress", action="store_true",
                   help="show a progress bar on stderr even when it is not a terminal")
    p.add_argument("--quiet", action="store_true", help="print only where the results are")


class ProgressBar:
    """A one-line progress bar on a stream, for runs longer than a few seconds."""

    def __init__(self, stream: TextIO, label: str, width: int = 30) -> None:
        self.stream, self.label, self.width = stream, label, width
        self.start = time.perf_counter()
        self.shown = False

    def __call__(self, t_s: float, duration_s: float) -> None:
        frac = 0.0 if duration_s <= 0 else min(1.0, max(0.0, t_s / duration_s))
        filled = round(frac * self.width)
        elapsed = time.perf_counter() - self.start
        bar = "#" * filled + "-" * (self.width - filled)
        self.stream.write(f"\r{self.label} [{bar}] {100 * frac:5.1f}%  {t_s:7.1f}/{duration_s:g} s sim  "
                          f"{elapsed:5.1f} s")
        self.stream.flush()
        self.shown = True

    def close(self) -> None:
        if self.shown:
            self.stream.write("\n")
            self.stream.flush()


def resolve_scenario_path(text: str) -> Path:
    """A path as given, or a bundled scenario when no such file exists and the name matches one."""
    from megarover.scenario import bundled_scenarios

    path = Path(text)
    if path.exists():
        return path
    bundled = bundled_scenarios()
    name = path.stem if path.suffix in (".yaml", ".yml") and path.parent == Path(".") else text
    return bundled.get(name, path)


def execute(scenario_path: Path, out: str | None, seed: int | None, progress: bool, quiet: bool,
            prog: str = PROG) -> tuple[int, Path | None]:
    """Load, run and save; returns (exit code, output folder)."""
    from megarover.scenario import ScenarioError, load_scenario
    from megarover.sitl import Simulation

    try:
        scenario = load_scenario(scenario_path)
    except ScenarioError as exc:
        raise UsageError(f"{prog}: error: {exc}") from None
    if seed is not None and not 0 <= seed < 2**63:
        raise UsageError(f"{prog}: error: --seed = {seed} is outside [0, 2**63)")
    out_dir = Path(out) if out else Path("out") / scenario.name
    if out_dir.exists() and not out_dir.is_dir():
        raise UsageError(f"{prog}: error: --out {out_dir} exists and is not a folder")
    try:
        sim = Simulation(scenario, seed=seed)
    except (ValueError, TypeError) as exc:
        raise UsageError(f"{prog}: error: {scenario_path}: {' '.join(str(exc).split())}") from None
    # Runs shorter than this take well under a second: a bar would only flicker.
    show = progress or (sys.stderr.isatty() and scenario.duration_s >= LONG_RUN_S)
    bar = ProgressBar(sys.stderr, scenario.name) if show else None
    try:
        result = sim.run(progress=bar)
    except ValueError as exc:  # the simulator's own validation of the configuration
        raise UsageError(f"{prog}: error: {scenario_path}: {' '.join(str(exc).split())}") from None
    finally:
        if bar is not None:
            bar.close()
    try:
        result.save(out_dir)
    except FileExistsError as exc:
        raise UsageError(f"{prog}: error: --out {exc}") from None
    s = result.summary
    if not quiet:
        print(f"{scenario.name}: {s['outcome']} after {s['time_s']:.2f} s "
              f"(simulated {s['sim_time_s']:.1f} s at {s['real_time_factor'] or 0:.0f}x real time)")
        details = [f"collisions {s['collisions']}", f"failsafe events {s['failsafe_events']}",
                   f"rejected frames {s['rejected_frames']}"]
        if s["final_distance_m"] is not None:
            details.insert(0, f"final distance {s['final_distance_m']:.3f} m")
        if s["line_progress"] is not None:
            details.insert(0, f"line progress {100 * s['line_progress']:.0f} %, "
                              f"cross-track rms {100 * (s['line_cross_track_rms_m'] or 0):.1f} cm")
        if s["localisation_error_final_m"] is not None:
            details.append(f"localisation error {s['localisation_error_final_m']:.3f} m")
        print("  " + ", ".join(details))
        if "expectations_met" in s:
            met = "met" if s["expectations_met"] else "NOT met: " + "; ".join(s["expectation_failures"])
            print(f"  expectations {met}")
    print(f"results in {out_dir}/ (report: {out_dir / 'report.html'})")
    return 0, out_dir


def run(args: argparse.Namespace) -> int:
    if args.list:
        from megarover.scenario import bundled_scenarios, load_scenario

        for name, path in bundled_scenarios().items():
            sc = load_scenario(path)
            first = sc.description.splitlines()[0] if sc.description else ""
            print(f"{name:34s} {sc.mode:6s} {sc.duration_s:6g} s  {first}")
        return 0
    if args.scenario is None:
        raise UsageError(f"{PROG}: error: the following arguments are required: SCENARIO.yaml")
    code, _ = execute(resolve_scenario_path(args.scenario), args.out, args.seed, args.progress, args.quiet)
    return code
