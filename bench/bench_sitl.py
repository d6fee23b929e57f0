"""Benchmark of a full closed-loop SITL run (issue 5 "Performance").

Runs the same 60 s target-mode scenario with obstacles (both boards' firmware, every synthetic
sensor, the link, the plant at 1 ms) with `full` and with `table` friction, best of N, and prints
the real-time factor (simulated seconds per wall second) of each. The target is far enough that
the robot drives, avoids and escapes for the whole minute (no idle time after reaching it).
Exits 1 when a target of issue 5 is missed:
  full  friction: real-time factor >= 200,
  table friction: real-time factor >= 1000.
The factor is judged on the CPU time of the thread that ran the simulation, which is the wall time
on an idle core; the wall-clock factor is printed beside it (on a machine shared with other jobs it
also counts the time the scheduler gave to them). --wall judges on the wall clock instead.

    python bench/bench_sitl.py [--duration 60] [--repeats 3] [--seed 1] [--wall]
"""

from __future__ import annotations

import argparse
import math
import sys

import numpy as np

from megarover import _core

T = _core.sitl
TARGETS = {"full": 200.0, "table": 1000.0}


def scenario(friction: str, duration_s: float, seed: int) -> T.SimConfig:
    c = T.SimConfig()
    c.duration_s = duration_s
    c.seed = seed
    c.friction = getattr(_core.sim.FrictionModel, friction)
    c.board.target_x_m = 40.0  # out of reach in a minute: the robot drives the whole run
    c.board.target_y_m = 0.5
    c.stop_after_reached_s = duration_s
    w = c.world
    # A 5 m wide corridor with cardboard boxes and posts staggered along it.
    w.walls = [T.Wall(x0=-1.0, y0=2.5, x1=45.0, y1=2.5), T.Wall(x0=-1.0, y0=-2.5, x1=45.0, y1=-2.5)]
    for k, x in enumerate((3.0, 8.0, 13.0, 18.0, 23.0, 28.0, 33.0)):
        w.boxes.append(T.Box(cx=x, cy=0.3 if k % 2 else -0.3, sx=0.4, sy=0.6, yaw_rad=0.2 * (k % 3 - 1)))
    for x, y in ((5.5, 1.2), (10.5, -1.0), (15.5, 0.9), (20.5, -1.2), (25.5, 1.0), (30.5, -0.8)):
        w.circles.append(T.Circle(cx=x, cy=y, r=0.15))
    return c


def best_run(friction: str, duration_s: float, repeats: int,
             seed: int) -> tuple[float, float, dict]:
    """Best wall time and best CPU time over the repeats, and the result of the last run."""
    best_wall = best_cpu = math.inf
    result: dict = {}
    for _ in range(repeats):
        result = T.run(scenario(friction, duration_s, seed))
        best_wall = min(best_wall, result["wall_time_s"])
        best_cpu = min(best_cpu, result["cpu_time_s"])
    return best_wall, best_cpu, result


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--duration", type=float, default=60.0, help="simulated seconds per run")
    ap.add_argument("--repeats", type=int, default=3, help="runs per friction model (best is kept)")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--wall", action="store_true", help="judge the targets on wall-clock time")
    args = ap.parse_args()

    print(f"SITL closed loop, {args.duration:g} s target mode with obstacles, "
          f"best of {args.repeats}, one core")
    ok = True
    for friction, target in TARGETS.items():
        wall, cpu, r = best_run(friction, args.duration, args.repeats, args.seed)
        sim_s = r["end_time_s"]
        rtf_cpu, rtf_wall = sim_s / cpu, sim_s / wall
        rtf = rtf_wall if args.wall else rtf_cpu
        path = float(np.sum(np.hypot(np.diff(r["x_m"]), np.diff(r["y_m"]))))
        verdict = "ok" if rtf >= target else "MISSED"
        ok = ok and rtf >= target
        print(f"  {friction:5s}: real-time factor {rtf_cpu:6.0f}x CPU ({cpu * 1e3:6.1f} ms), "
              f"{rtf_wall:6.0f}x wall ({wall * 1e3:6.1f} ms)   target >= {target:.0f}x: {verdict}")
        print(f"         run: {sim_s:g} s, end {r['end_reason']}, path {path:.1f} m, "
              f"final x {r['x_m'][-1]:.1f} m, escapes {r['escapes']}, collisions {r['collisions']}, "
              f"control steps {r['control_steps']}")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
