"""The ``megarover`` command line: one sub-command per module in this package.

Each sub-command module exposes ``add_parser(subparsers)`` and ``run(args) -> int``.
Bad input ends with one line on stderr and exit code 2, never a traceback.
"""

from __future__ import annotations

import argparse
import importlib
import sys
from collections.abc import Sequence

from megarover import __version__

# Sub-command name -> module in megarover.cli, in the order --help lists them.
COMMANDS: dict[str, str] = {
    "model": "megarover.cli.model",
    "gps": "megarover.cli.gps",
    "firmware": "megarover.cli.firmware",
    "run": "megarover.cli.run",
    "demo": "megarover.cli.demo",
    "schema": "megarover.cli.schema",
}


class UsageError(Exception):
    """Bad input from the user: printed as one line, exit code 2."""


class OneLineParser(argparse.ArgumentParser):
    """argparse, but a usage error is one line (the full usage stays in --help)."""

    def error(self, message: str) -> None:  # type: ignore[override]
        raise UsageError(f"{self.prog}: error: {message}")


def build_parser() -> argparse.ArgumentParser:
    parser = OneLineParser(
        prog="megarover",
        description="Software of the megarover skid-steer rover: vehicle model, robot logic, tools.",
    )
    parser.add_argument("--version", action="version", version=f"megarover {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=OneLineParser)
    for module_name in COMMANDS.values():
        try:
            module = importlib.import_module(module_name)
        except ModuleNotFoundError as exc:
            if exc.name != module_name:
                raise
            continue
        module.add_parser(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
        if args.command is None:
            parser.print_help()
            return 2
        return int(args.run(args))
    except UsageError as exc:
        print(str(exc), file=sys.stderr)
        return 2
    except ValueError as exc:
        # Validation errors from the API name the parameter and its allowed range.
        print(f"megarover: error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
