"""``megarover model``: open-loop response of the vehicle model to constant PWM commands."""

from __future__ import annotations

import argparse
import json
import math

from megarover.cli import UsageError
from megarover.plant import FRICTION_MODELS, simulate_open_loop


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("model", help="open-loop vehicle response to constant PWM commands",
                       description="Run the skid-steer vehicle model (MODEL.md) with constant PWM per "
                                   "side and print the final state.")
    p.add_argument("--left", type=float, required=True, metavar="PWM", help="left PWM command, 0..255")
    p.add_argument("--right", type=float, required=True, metavar="PWM", help="right PWM command, 0..255")
    p.add_argument("--duration", type=float, default=3.0, metavar="S", help="simulated seconds (default 3)")
    p.add_argument("--dt", type=float, default=1e-3, metavar="S",
                   help="physics step in seconds (default 0.001)")
    p.add_argument("--friction", default="full", metavar="MODEL",
                   help=f"friction model: {', '.join(FRICTION_MODELS)} (default full)")
    p.add_argument("--reverse-left", action="store_true", help="drive the left side backwards")
    p.add_argument("--reverse-right", action="store_true", help="drive the right side backwards")
    p.add_argument("--coast", action="store_true", help="release the H-bridges at 0 V instead of braking")
    p.add_argument("--plot", metavar="FILE", help="write a figure (PNG, SVG or PDF by suffix)")
    p.add_argument("--json", action="store_true", help="print one JSON object with the final state")
    p.set_defaults(run=run)


# API argument names -> the options a user typed, for error messages.
_OPTION_NAMES = {"pwm_left": "--left", "pwm_right": "--right", "duration_s": "--duration", "dt_s": "--dt",
                 "friction": "--friction"}


def run(args: argparse.Namespace) -> int:
    try:
        result = simulate_open_loop(args.left, args.right, args.duration, args.dt, friction=args.friction,
                                    dir_left=-1 if args.reverse_left else 1,
                                    dir_right=-1 if args.reverse_right else 1, release=args.coast)
    except ValueError as exc:
        message = str(exc)
        for api_name, option in _OPTION_NAMES.items():
            if message.startswith(api_name + " "):
                message = option + message[len(api_name):]
                break
        raise UsageError(f"megarover model: error: {message}") from None
    final = result.final()
    if args.plot:
        from megarover.plots import plot_open_loop

        written = plot_open_loop(result, args.plot)
        if not args.json:
            print(f"plot written to {written}")
    if args.json:
        print(json.dumps(final))
        return 0
    t95 = final["t95_s"]
    print(f"megarover model: PWM left {args.left:g} right {args.right:g}, {args.duration:g} s, "
          f"friction {args.friction}")
    left, right = 100 * final["v_left_m_s"], 100 * final["v_right_m_s"]
    print(f"  tread speeds   left {left:8.2f} cm/s   right {right:8.2f} cm/s")
    rise = "-" if t95 is None else f"{t95:.3f} s"
    print(f"  body speed     {100 * final['speed_m_s']:8.2f} cm/s   t95 {rise}")
    rate = final["yaw_rate_rad_s"]
    radius = final["speed_m_s"] / rate if abs(rate) > 1e-9 else math.inf
    print(f"  yaw rate       {rate:8.3f} rad/s ({math.degrees(rate):.1f} deg/s), turn radius {radius:.3f} m")
    print(f"  final pose     x {final['x_m']:.3f} m  y {final['y_m']:.3f} m  "
          f"yaw {math.degrees(final['yaw_total_rad']):.1f} deg (continuous)")
    return 0
