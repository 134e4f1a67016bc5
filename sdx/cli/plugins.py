"""`sdx plugins`: every plugin found through entry points, and why any of them is unavailable."""

from __future__ import annotations

from sdx.cli._table import emit
from sdx.errors import UserError
from sdx.registry import GROUP_NOUNS, find_plugins, load_record


def add_parser(subparsers) -> None:
    p = subparsers.add_parser(
        "plugins",
        help="list hand, simulator and generator plugins",
        description="List every plugin found through the sdx entry-point groups.",
    )
    p.add_argument("--json", action="store_true", help="print JSON records")
    p.set_defaults(func=run)


def plugin_rows(group: str) -> list[dict]:
    rows = []
    for name, records in find_plugins(group).items():
        for record in records:
            status = "ok"
            if len(records) > 1:
                status = "unavailable: provided by " + " and ".join(r.distribution for r in records)
            else:
                try:
                    load_record(record)
                except UserError as error:
                    status = f"unavailable: {error}"
            rows.append(
                {
                    "kind": GROUP_NOUNS[group],
                    "name": name,
                    "distribution": record.distribution,
                    "version": record.version,
                    "status": status,
                }
            )
    return rows


def run(args) -> int:
    records = [row for group in GROUP_NOUNS for row in plugin_rows(group)]
    headers = ["kind", "name", "distribution", "version", "status"]
    emit(args, headers, [[r[h] for h in headers] for r in records], records)
    return 0
