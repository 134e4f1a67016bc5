"""`sdx simulators list`: the simulator plugins installed, their protocols and whether they can run."""

from __future__ import annotations

from sdx.cli._table import emit
from sdx.errors import UserError


def add_parser(subparsers) -> None:
    p = subparsers.add_parser(
        "simulators",
        help="list simulator plugins",
        description="List the installed simulator plugins (entry points in sdx.simulators).",
    )
    sub = p.add_subparsers(dest="simulators_command", metavar="SUBCOMMAND", required=True)
    ls = sub.add_parser("list", help="every installed simulator with its protocols and status")
    ls.add_argument("--json", action="store_true", help="print JSON records")
    ls.set_defaults(func=run_list)


def run_list(args) -> int:
    from sdx.registry import find_plugins, load_record
    from sdx.simulation.protocol import PIP_NAMES, missing_requirements
    from sdx.specs import _resolve

    rows, records = [], []
    for name, found in find_plugins("sdx.simulators").items():
        record = found[0]
        item = {
            "name": name,
            "protocols": "-",
            "description": "",
            "source": f"{record.distribution} {record.version}",
        }
        try:
            if len(found) > 1:
                raise UserError("provided by " + " and ".join(r.distribution for r in found))
            spec = load_record(record)
            item["description"] = spec.description
            missing = missing_requirements(spec)
            if missing:
                raise UserError(
                    f"needs {', '.join(missing)} (pip install {' '.join(PIP_NAMES.get(m, m) for m in missing)})"
                )
            # The factory is the simulator class; its `protocols` says what `run` accepts.
            protocols = getattr(_resolve(spec.factory), "protocols", ())
            item["protocols"] = ", ".join(protocols) or "-"
            item["status"] = "ok"
        except UserError as error:
            item["status"] = f"unavailable: {error}"
        records.append(item)
        rows.append([item[k] for k in ("name", "protocols", "source", "status", "description")])
    emit(args, ["name", "protocols", "source", "status", "description"], rows, records)
    return 0
