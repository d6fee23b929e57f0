"""``megarover demo``: the bundled default scenario (the seed report's final test: a target 4 m
ahead with two cardboard boxes between) run into ./out/demo, and where its report is."""

from __future__ import annotations

import argparse

from megarover.cli.run import add_common_options, execute


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("demo", help="run the bundled default scenario and write its report",
                       description="Run the bundled default scenario (target 4 m ahead, two cardboard boxes "
                                   "between, indoor dead reckoning) and write its results and report.html.")
    add_common_options(p, default_out="out/demo")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from megarover.scenario import bundled_scenario

    code, out_dir = execute(bundled_scenario("default"), args.out, args.seed, args.progress, args.quiet,
                            prog="megarover demo")
    if out_dir is not None:
        print(f"open {(out_dir / 'report.html').resolve().as_uri()} in a browser to see the run")
    return code
