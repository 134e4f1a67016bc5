"""`sdx generators list`: every grasp-synthesis method found, as seeder × refiner."""

from __future__ import annotations

from sdx.cli._table import emit
from sdx.errors import UserError
from sdx.registry import find_plugins, load_record


def add_parser(subparsers) -> None:
    p = subparsers.add_parser(
        "generators",
        help="list grasp-synthesis methods",
        description="List grasp-synthesis methods (generator plugins).",
    )
    sub = p.add_subparsers(dest="generators_command", metavar="SUBCOMMAND", required=True)
    ls = sub.add_parser("list", help="every method with its seeder, refiner and source")
    ls.add_argument("--json", action="store_true", help="print JSON records")
    ls.set_defaults(func=run_list)


def run_list(args) -> int:
    records = []
    for name, found in find_plugins("sdx.generators").items():
        record = found[0]
        item = {
            "name": name,
            "seeder": "-",
            "refiner": "-",
            "artifact": "-",
            "source": f"{record.distribution} {record.version}",
            "status": "ok",
            "description": "",
        }
        try:
            if len(found) > 1:
                raise UserError("provided by " + " and ".join(r.distribution for r in found))
            spec = load_record(record)
            item.update(
                seeder=spec.seeder,
                refiner=spec.refiner,
                artifact=spec.artifact,
                description=spec.description,
            )
        except UserError as error:
            item["status"] = f"unavailable: {error}"
        records.append(item)
    headers = ["name", "seeder", "refiner", "artifact", "source", "status", "description"]
    emit(args, headers, [[r[h] for h in headers] for r in records], records)
    return 0
