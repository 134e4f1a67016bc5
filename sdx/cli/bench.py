"""`sdx bench`: the comparison tables (issue: `sdx bench`). Not built yet, and says so."""

from __future__ import annotations

from sdx.errors import UserError


def add_parser(subparsers) -> None:
    p = subparsers.add_parser("bench", help="reproduce the comparison tables for a hand (not built yet)",
                              description="Reproduce the seed paper's comparison tables for a hand.")
    p.add_argument("--hand", default="xhand")
    p.set_defaults(func=run)


def run(args) -> int:
    raise UserError("`sdx bench` is not built yet: the grasp generators and the run store it needs are still "
                    "being written; `sdx hands list`, `sdx hands check` and the scripts in benchmarks/ work now.")
