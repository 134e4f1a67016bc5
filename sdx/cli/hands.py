"""`sdx hands list | show | check | new`: the hands sdx knows, their details, conformance, scaffolding."""

from __future__ import annotations

from pathlib import Path

from sdx.cli._table import emit
from sdx.errors import UserError


def add_parser(subparsers) -> None:
    p = subparsers.add_parser(
        "hands",
        help="list, inspect, check and create hand plugins",
        description="List, inspect, check and create hand plugins.",
    )
    sub = p.add_subparsers(dest="hands_command", metavar="SUBCOMMAND", required=True)

    ls = sub.add_parser("list", help="every installed hand with its joint counts and source")
    ls.add_argument("--json", action="store_true", help="print JSON records")
    ls.set_defaults(func=run_list)

    show = sub.add_parser(
        "show", help="joints, limits, coupling, contacts and keypoints of one hand"
    )
    show.add_argument("hand", help="installed hand name or path to a hand.yaml")
    show.add_argument("--json", action="store_true", help="print JSON")
    show.set_defaults(func=run_show)

    check = sub.add_parser("check", help="the conformance check a hand plugin must pass")
    check.add_argument("hand", nargs="+", help="installed hand names or paths to hand.yaml files")
    check.add_argument("--json", action="store_true", help="print JSON records")
    check.set_defaults(func=run_check)

    new = sub.add_parser("new", help="write a ready-to-install hand plugin folder")
    new.add_argument("name", help="hand name, e.g. my_hand")
    new.add_argument(
        "--urdf",
        type=Path,
        help="the hand's URDF (primitive or mesh collisions); default: an example hand",
    )
    new.add_argument(
        "--package-root",
        type=Path,
        help="folder where the URDF's package:// mesh names are found (default: above the URDF)",
    )
    new.add_argument(
        "--out", type=Path, default=Path("."), help="folder to create the plugin in (default: .)"
    )
    new.set_defaults(func=run_new)


def run_list(args) -> int:
    from sdx.hands import load_hand_config
    from sdx.registry import find_plugins, load_record

    rows, records = [], []
    for name, found in find_plugins("sdx.hands").items():
        record = found[0]
        source = f"{record.distribution} {record.version}"
        try:
            if len(found) > 1:
                raise UserError("provided by " + " and ".join(r.distribution for r in found))
            # The validated config is enough to count joints (`sdx hands check` builds the
            # kinematic chain); it keeps the listing fast.
            config = load_hand_config(load_record(record).config)
            item = {
                "name": name,
                "dof": len(config.movable_joints),
                "actuated": len(config.movable_joints) - len(config.coupling),
                "fingers": len(config.fingers),
                "source": source,
                "status": "ok",
            }
        except UserError as error:
            item = {
                "name": name,
                "dof": "-",
                "actuated": "-",
                "fingers": "-",
                "source": source,
                "status": f"unavailable: {error}",
            }
        records.append(item)
        rows.append([item[k] for k in ("name", "dof", "actuated", "fingers", "source", "status")])
    emit(args, ["name", "DoF", "actuated", "fingers", "source", "status"], rows, records)
    return 0


def run_show(args) -> int:
    import json

    from sdx.hands import load_hand

    hand = load_hand(args.hand)
    cfg = hand.config
    joints = []
    for name, lo, hi in zip(
        hand.joint_names, hand.lower.tolist(), hand.upper.tolist(), strict=True
    ):
        rule = cfg.coupling.get(name)
        coupling = (
            "actuated"
            if rule is None
            else " + ".join(f"{k:g}·{src}" for src, k in rule.ratio.items())
            + (f" + {rule.offset:g}" if rule.offset else "")
        )
        joints.append(
            {"joint": name, "lower": round(lo, 4), "upper": round(hi, 4), "coupling": coupling}
        )
    contacts: dict[str, int] = {}
    for link in hand.contact_links:
        contacts[link] = contacts.get(link, 0) + 1
    info = {
        "name": hand.name,
        "side": cfg.side,
        "urdf": str(cfg.urdf_path),
        "palm_link": cfg.palm_link,
        "approach": cfg.approach.tolist(),
        "fingers_axis": cfg.fingers_axis.tolist(),
        "dof": hand.dof,
        "actuated_dof": hand.actuated_dof,
        "joints": joints,
        "fingers": {k: list(v) for k, v in cfg.fingers.items()},
        "fingertips": list(cfg.fingertips),
        "contacts": contacts,
        "keypoints": hand.keypoint_names,
        "presets": cfg.presets,
        "source": hand.provenance,
    }
    if args.json:
        print(json.dumps(info, indent=2))
        return 0
    print(f"{hand.name} ({cfg.side}) — {cfg.description or 'no description'}")
    print(
        f"  URDF {cfg.urdf_path}\n  palm link {cfg.palm_link}, approach {cfg.approach.tolist()}, "
        f"fingers along {cfg.fingers_axis.tolist()}"
    )
    print(
        f"  {hand.dof} joints, {hand.actuated_dof} actuated; source {hand.provenance['distribution']}\n"
    )
    emit(
        args,
        ["joint", "lower (rad)", "upper (rad)", "coupling"],
        [[j["joint"], j["lower"], j["upper"], j["coupling"]] for j in joints],
    )
    print()
    emit(args, ["finger", "links"], [[f, ", ".join(links)] for f, links in cfg.fingers.items()])
    print(
        f"\n{len(hand.contact_links)} contact candidates: "
        + ", ".join(f"{link} {n}" for link, n in contacts.items())
    )
    print(f"fingertips: {', '.join(cfg.fingertips)}")
    print(f"{len(hand.keypoint_names)} of 21 keypoints: {', '.join(hand.keypoint_names) or 'none'}")
    for preset, values in cfg.presets.items():
        shown = ", ".join(f"{j}={v:g}" for j, v in values.items()) or "all 0"
        print(f"preset {preset}: {shown}")
    return 0


def run_check(args) -> int:
    from sdx.hands.check import check_hand

    reports = [check_hand(h) for h in args.hand]
    if args.json:
        import json

        print(
            json.dumps(
                [
                    {
                        "hand": r.hand,
                        "source": r.source,
                        "passed": r.passed,
                        "checks": [c.__dict__ for c in r.results],
                    }
                    for r in reports
                ],
                indent=2,
            )
        )
    else:
        for report in reports:
            print(f"{report.hand} ({report.source}): {'PASS' if report.passed else 'FAIL'}")
            for c in report.results:
                print(f"  [{'ok' if c.passed else 'FAIL'}] {c.name}: {c.detail}")
    return 0 if all(r.passed for r in reports) else 1


def run_new(args) -> int:
    from sdx.hands.scaffold import create_hand_plugin

    root = create_hand_plugin(args.name, args.out, args.urdf, args.package_root)
    print(f"wrote {root}")
    print(
        f"next: edit {root}/sdx_hand_{args.name}/hand.yaml (lines marked '# check'), then\n"
        f"  sdx hands check {root}/sdx_hand_{args.name}/hand.yaml\n"
        f"  pip install -e {root}     # now `sdx hands list` shows {args.name}"
    )
    return 0
