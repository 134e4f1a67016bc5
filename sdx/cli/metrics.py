"""`sdx metrics`: every grasp metric of a saved grasp batch, at its grasp keyframe."""

from __future__ import annotations

import json
from pathlib import Path

from sdx.errors import UserError


def add_parser(subparsers) -> None:
    p = subparsers.add_parser(
        "metrics",
        help="evaluate a saved grasp batch: penetration, contacts, force closure, energies",
        description="Evaluate every metric of a saved grasp batch (.npz written by sdx) at its grasp "
        "keyframe and print the batch summary (definitions: docs/metrics.md).",
    )
    p.add_argument("batch", type=Path, help="grasp batch file (.npz)")
    p.add_argument(
        "--hand",
        default=None,
        help="hand plugin name or hand.yaml path (default: the batch's hand)",
    )
    p.add_argument(
        "--objects",
        default=None,
        help="object set name or folder holding the batch's object (default: the built-in sets)",
    )
    p.add_argument(
        "--friction", type=float, default=None, help="friction coefficient of Q_FC (default: 0.5)"
    )
    p.add_argument("--no-qp", action="store_true", help="skip the QP residual (the slowest metric)")
    p.add_argument("--per-candidate", action="store_true", help="also print one row per candidate")
    p.add_argument(
        "--save", action="store_true", help="write the metrics into the batch file's records"
    )
    p.add_argument(
        "--json", action="store_true", help="print JSON (summary and per-candidate records)"
    )
    p.set_defaults(func=run)


def run(args) -> int:
    from dataclasses import replace

    from sdx.cli._table import format_table
    from sdx.grasp import GraspBatch
    from sdx.hands import load_hand
    from sdx.metrics.evaluate import TABLE_CAPTION, EvaluationConfig, evaluate_batch, summarize
    from sdx.objects import find_object

    if not args.batch.is_file():
        raise UserError(
            f"{args.batch} does not exist; pass the path of a grasp batch .npz written by sdx."
        )
    if args.friction is not None and args.friction < 0:
        raise UserError(f"--friction must be >= 0, got {args.friction}.")
    batch = GraspBatch.load(args.batch)
    hand = load_hand(args.hand or batch.hand)
    if tuple(hand.joint_names) != tuple(batch.joint_names):
        raise UserError(
            f"{args.batch} was made for joints {list(batch.joint_names)} but hand {hand.name!r} has "
            f"{hand.joint_names}; pass the batch's hand with --hand."
        )
    obj = find_object(batch.object_id, args.objects).load()  # a UserError names a missing object
    config = EvaluationConfig(qp_residual=not args.no_qp)
    if args.friction is not None:
        config = replace(config, friction=args.friction)
    records = evaluate_batch(hand, obj, batch, config)
    summary = summarize(records, batch.meta.get("metrics"))
    if args.save:
        batch.save(args.batch)
    if args.json:
        candidates = {k: v.tolist() for k, v in records.items()}
        print(
            json.dumps(
                {
                    "batch": str(args.batch),
                    "hand": hand.name,
                    "object": batch.object_id,
                    "method": batch.method,
                    "summary": summary,
                    "candidates": candidates,
                },
                indent=2,
            )
        )
        return 0
    print(
        f"{args.batch}: {len(batch)} candidates, hand {hand.name}, object {batch.object_id}, "
        f"method {batch.method}"
    )
    rows = [
        [name, f"{value:.4g}" if isinstance(value, float) else value]
        for name, value in summary.items()
    ]
    print(format_table(["metric", "value"], rows))
    print(TABLE_CAPTION)
    if args.per_candidate:
        columns = [
            "penetration_mm",
            "self_penetration_mm",
            "fingertip_contacts",
            "force_closure_q1",
            "fc_reason",
            "qp_residual_max",
            "dexgraspnet_e_fc",
        ]
        columns = [c for c in columns if c in records]
        table = [[i] + [_cell(records[c][i]) for c in columns] for i in range(len(batch))]
        print(format_table(["#"] + columns, table))
    return 0


def _cell(value) -> str:
    if isinstance(value, float) or hasattr(value, "dtype") and value.dtype.kind == "f":
        return f"{float(value):.4g}"
    return str(value)
