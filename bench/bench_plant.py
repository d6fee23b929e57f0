"""Benchmark of the vehicle model against the seed's own simulation, in the same run.

Prints wall seconds per simulated second for megarover's `none`, `full` and `table` friction
models and for the seed's simulation (../shared/reference/seed_sim.py, with and without its
shear-friction path), the ratios, and the accuracy of `table` against `full` on the MODEL.md
section 9 manoeuvres. Exits 1 when a target of issue 2 is missed:
  full  >= 600x faster than the seed's friction path,
  table >= 10x faster than the seed's friction-free path,
  table wheel speeds within 0.5 % of full.

    python bench/bench_plant.py [--seconds 10] [--repeats 3] [--seed-steps 100]
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from pathlib import Path

import numpy as np

import megarover

REPO = Path(__file__).resolve().parents[1]
SHARED = Path(os.environ.get("MEGAROVER_SHARED", REPO.parent / "shared"))
# BASELINE.md figures, used only when the seed oracle cannot be run here.
BASELINE_SEED_FRICTION_S_PER_S = 12.7
BASELINE_SEED_NO_FRICTION_S_PER_S = 0.022

MANOEUVRES = {  # name: (pwm_left, pwm_right, dir_left, dir_right)
    "80/80 straight": (80, 80, 1, 1),
    "80/150 turn": (80, 150, 1, 1),
    "150/80 turn": (150, 80, 1, 1),
    "150 pivot": (150, 150, -1, 1),
    "80/150 reverse": (80, 150, -1, -1),
}


def time_ours(friction: str, seconds: float, repeats: int) -> float:
    best = float("inf")
    for _ in range(repeats):
        t0 = time.perf_counter()
        megarover.simulate_open_loop(80, 150, seconds, 1e-3, friction=friction)
        best = min(best, time.perf_counter() - t0)
    return best / seconds


def time_seed(friction: bool, steps: int | None, repeats: int) -> float | None:
    ref = SHARED / "reference"
    if not (ref / "seed_sim.py").is_file():
        return None
    sys.path.insert(0, str(ref))
    try:
        import seed_sim  # type: ignore[import-not-found]
    except ImportError as exc:  # scipy missing
        print(f"  (seed oracle not importable: {exc})")
        return None
    finally:
        sys.path.remove(str(ref))
    seed_sim.FRICTION = friction
    best = float("inf")
    for _ in range(repeats):
        _t, _rec, _v, wall = seed_sim.run(80, 150, 0, 3, 0.001, max_steps=steps)
        n = steps if steps is not None else 3000
        best = min(best, wall / (n * 0.001))
    seed_sim.FRICTION = False
    return best


def table_accuracy() -> list[tuple[str, float]]:
    rows = []
    for name, (ul, ur, dl, dr) in MANOEUVRES.items():
        full = megarover.simulate_open_loop(ul, ur, 3.0, friction="full", dir_left=dl, dir_right=dr)
        table = megarover.simulate_open_loop(ul, ur, 3.0, friction="table", dir_left=dl, dir_right=dr)
        worst = 0.0
        for a, b in ((table.v_left_m_s, full.v_left_m_s), (table.v_right_m_s, full.v_right_m_s)):
            mask = np.abs(b) > 0.05  # relative error where the tread moves (after the first ms)
            worst = max(worst, float(np.max(np.abs(a[mask] - b[mask]) / np.abs(b[mask]))))
        rows.append((name, worst))
    return rows


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--seconds", type=float, default=10.0, help="simulated seconds per timing of ours")
    ap.add_argument("--repeats", type=int, default=3, help="best of N")
    ap.add_argument("--seed-steps", type=int, default=100, help="steps timed on the seed's friction path")
    a = ap.parse_args()

    print(f"megarover {megarover.__version__}: vehicle model benchmark "
          f"(80/150, dt 1 ms, best of {a.repeats})")
    ours = {f: time_ours(f, a.seconds, a.repeats) for f in ("none", "full", "table")}
    seed_fric = time_seed(True, a.seed_steps, 1)
    seed_free = time_seed(False, None, a.repeats)
    measured = seed_fric is not None and seed_free is not None
    if not measured:
        print(f"  seed oracle unavailable at {SHARED / 'reference'}: using the BASELINE.md figures")
        seed_fric, seed_free = BASELINE_SEED_FRICTION_S_PER_S, BASELINE_SEED_NO_FRICTION_S_PER_S

    print(f"\n{'path':<34}{'wall s / sim s':>16}{'vs seed friction':>18}{'vs seed no-friction':>21}")
    rows = [("seed, shear friction (dblquad)", seed_fric), ("seed, friction off (as listed)", seed_free)]
    rows += [(f"megarover {f}", s) for f, s in ours.items()]
    for name, s in rows:
        print(f"{name:<34}{s:>16.3g}{seed_fric / s:>17.0f}x{seed_free / s:>20.1f}x")

    # A table is built once per contact-parameter set and shared; time one build.
    t0 = time.perf_counter()
    megarover.Plant(megarover.make_params(alpha=1.9 + 1e-7 * os.getpid() % 1e-3), friction="table")
    print(f"\ntable build (once per contact-parameter set): {1e3 * (time.perf_counter() - t0):.1f} ms")

    print("\ntable vs full, worst relative wheel-speed difference over 3 s:")
    acc = table_accuracy()
    for name, err in acc:
        print(f"  {name:<18} {100 * err:.2e} %")

    checks = [
        (f"full >= 600x faster than the seed's friction path ({seed_fric / ours['full']:.0f}x)",
         seed_fric / ours["full"] >= 600),
        (f"table >= 10x faster than the seed's friction-free path ({seed_free / ours['table']:.1f}x)",
         seed_free / ours["table"] >= 10),
        (f"table within 0.5 % of full (worst {100 * max(e for _, e in acc):.2e} %)",
         all(e <= 0.005 for _, e in acc)),
    ]
    print()
    for text, ok in checks:
        print(f"  {'PASS' if ok else 'FAIL'}  {text}")
    if not measured:
        print("  (ratios against BASELINE.md figures, not a side-by-side run)")
    return 0 if all(ok for _, ok in checks) else 1


if __name__ == "__main__":
    sys.exit(main())
