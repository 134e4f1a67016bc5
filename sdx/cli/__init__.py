"""The `sdx` command line.

Each subcommand lives in its own module under `sdx.cli` and exposes
`add_parser(subparsers)`, which registers the subcommand and sets `func` on its parser.
`func(args)` returns the process exit status.
"""

from __future__ import annotations

import argparse
import importlib
import sys

from sdx import __version__
from sdx.errors import UserError

# Modules under sdx.cli, one per top-level subcommand, in the order `sdx --help` lists them.
COMMAND_MODULES = (
    "plugins",
    "hands",
    "objects",
    "prior",
    "metrics",
    "simulators",
    "generators",
    "synth",
    "admit",
    "bench",
    "exchange",
)


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="sdx",
        description="Synthesize, ground and admit dexterous grasps for any robot hand.",
    )
    parser.add_argument("--version", action="version", version=f"sdx {__version__}")
    subparsers = parser.add_subparsers(dest="command", metavar="COMMAND")
    for name in COMMAND_MODULES:
        importlib.import_module(f"sdx.cli.{name}").add_parser(subparsers)
    return parser


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    if not getattr(args, "func", None):
        parser.print_help()
        return 2
    try:
        return int(args.func(args) or 0)
    except UserError as error:
        print(f"sdx: error: {error}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("sdx: interrupted; finished results are kept.", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
