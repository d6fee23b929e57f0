"""``megarover schema``: the JSON schema of scenario files (for editors and validators)."""

from __future__ import annotations

import argparse
import json


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("schema", help="print the JSON schema of scenario files",
                       description="Print the JSON schema (draft 2020-12) that scenario files are validated "
                                   "against; docs/user-guide.md explains each key.")
    p.add_argument("--compact", action="store_true", help="one line instead of indented JSON")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from megarover.scenario import scenario_json_schema

    schema = scenario_json_schema()
    print(json.dumps(schema, separators=(",", ":")) if args.compact else json.dumps(schema, indent=2))
    return 0
