"""`sdx prior data | train | sample | eval`: the human pre-grasp prior (see docs/human-prior.md)."""

from __future__ import annotations

import json
import sys
import time
from pathlib import Path

from sdx.cli._table import emit
from sdx.errors import UserError

DATA_HELP = (
    "training data: synthetic[:SET] (sdx's synthetic human pre-grasps on an object set, default "
    "sdx-312), grab:DIR (GRAB root; needs --mano), contactpose:DIR (ContactPose's contactpose_data), "
    "or a .npz written by `sdx prior data`"
)


def add_parser(subparsers) -> None:
    p = subparsers.add_parser(
        "prior",
        help="train, sample and evaluate the human pre-grasp prior",
        description="Train, sample and evaluate the human pre-grasp prior (a DDPM).",
    )
    sub = p.add_subparsers(dest="prior_command", metavar="SUBCOMMAND", required=True)

    data = sub.add_parser("data", help="write the synthetic training set to an .npz")
    data.add_argument("--objects", default="sdx-312", help="object set (default: sdx-312)")
    _synthetic_options(data)
    data.add_argument("--out", type=Path, required=True, help="the .npz to write")
    data.set_defaults(func=run_data)

    train = sub.add_parser("train", help="train a prior checkpoint on CPU")
    train.add_argument("--data", required=True, help=DATA_HELP)
    _synthetic_options(train)
    train.add_argument(
        "--mano", type=Path, help="MANO_RIGHT.pkl (or .npz with J_regressor), for grab: data"
    )
    train.add_argument("--steps", type=int, default=None, help="optimizer steps (default: 12000)")
    train.add_argument("--threads", type=int, default=2, help="torch CPU threads (default: 2)")
    train.add_argument("--save-data", type=Path, help="also write the training set to this .npz")
    train.add_argument(
        "--out",
        type=Path,
        required=True,
        help="checkpoint to write (its card goes beside it as .json)",
    )
    train.set_defaults(func=run_train)

    sample = sub.add_parser("sample", help="draw pre-contact human hands for every object of a set")
    sample.add_argument("--objects", required=True, help="object set name, e.g. sdx-25")
    sample.add_argument("--n", type=int, default=16, help="samples per object (default: 16)")
    sample.add_argument("--seed", type=int, default=0, help="seed (default: 0)")
    sample.add_argument("--limit", type=int, help="only the first K objects of the set")
    sample.add_argument(
        "--checkpoint", type=Path, help="prior checkpoint (default: the one shipped with sdx)"
    )
    sample.add_argument("--out", type=Path, required=True, help="the .npz to write")
    sample.set_defaults(func=run_sample)

    ev = sub.add_parser(
        "eval", help="penetration, approach agreement and diversity on seen and held-out classes"
    )
    ev.add_argument(
        "--checkpoint", type=Path, help="prior checkpoint (default: the one shipped with sdx)"
    )
    ev.add_argument(
        "--objects", default="sdx-25", help="object set to evaluate on (default: sdx-25)"
    )
    ev.add_argument(
        "--held-out",
        help="comma-separated held-out classes (default: those in the checkpoint card)",
    )
    ev.add_argument("--n", type=int, default=32, help="samples per object (default: 32)")
    ev.add_argument("--seed", type=int, default=0, help="seed (default: 0)")
    ev.add_argument("--limit", type=int, help="only the first K objects of the set")
    ev.add_argument(
        "--seen-stride",
        type=int,
        default=1,
        help="score every K-th object of the seen classes (held-out ones: all; default: 1)",
    )
    ev.add_argument("--out", type=Path, help="also write the full per-object result as JSON")
    ev.add_argument("--json", action="store_true", help="print JSON")
    ev.add_argument(
        "--write-card",
        action="store_true",
        help="add the summary to the checkpoint's JSON card (the .pt is not changed)",
    )
    ev.set_defaults(func=run_eval)


def _synthetic_options(p) -> None:
    from sdx.human.training_defaults import DEFAULT_HELD_OUT_CLASSES, DEFAULT_PER_OBJECT

    p.add_argument(
        "--per-object",
        type=int,
        default=DEFAULT_PER_OBJECT,
        help=f"synthetic pre-grasps per object (default: {DEFAULT_PER_OBJECT})",
    )
    p.add_argument("--seed", type=int, default=0, help="seed of data and training (default: 0)")
    p.add_argument(
        "--workers",
        type=int,
        default=2,
        help="processes that synthesise grasps (default: 2; the data do not depend on it)",
    )
    p.add_argument(
        "--exclude-classes",
        default=",".join(DEFAULT_HELD_OUT_CLASSES),
        help="comma-separated classes left out for evaluation (default: %(default)s; '' for none)",
    )


def _classes(text: str | None) -> tuple[str, ...]:
    return tuple(c.strip() for c in (text or "").split(",") if c.strip())


def _progress(done: int, message: str) -> None:
    print(f"  [{done + 1}] {message}", file=sys.stderr)


def _load_objects(set_name: str, limit: int | None = None) -> list:
    from sdx.objects import load_object_set

    entries = list(load_object_set(set_name))
    if limit is not None:
        entries = entries[: max(limit, 0)]
    return [entry.load() for entry in entries]


def _synthetic_data(set_name: str, args):
    from sdx.human.training import synthetic_set

    return synthetic_set(
        set_name,
        args.per_object,
        seed=args.seed,
        exclude_classes=_classes(args.exclude_classes),
        progress=_progress,
        meta={"object_set": set_name},
        workers=args.workers,
    )


def run_data(args) -> int:
    data = _synthetic_data(args.objects, args)
    data.save(args.out)
    print(
        f"wrote {len(data)} synthetic pre-grasps of {len(data.clouds)} objects to {args.out} (sha256 {data.digest()[:12]})"
    )
    return 0


def _resolve_data(args):
    from sdx.human import datasets
    from sdx.human.training import PregraspSet, recorded_set

    spec = args.data
    kind, _, rest = spec.partition(":")
    if kind == "synthetic":
        return _synthetic_data(rest or "sdx-312", args), spec
    if kind == "grab":
        if args.mano is None:
            raise UserError(
                "--data grab:DIR needs --mano PATH (MANO_RIGHT.pkl from mano.is.tue.mpg.de) for the hand joints."
            )
        return recorded_set(datasets.load_grab(rest, args.mano), "grab", seed=args.seed), spec
    if kind == "contactpose":
        return recorded_set(datasets.load_contactpose(rest), "contactpose", seed=args.seed), spec
    if spec.endswith(".npz"):
        return PregraspSet.load(spec), spec
    raise UserError(
        f"--data {spec!r} is not one of synthetic[:SET], grab:DIR, contactpose:DIR or FILE.npz."
    )


def _held_out_of(data, args) -> list[str]:
    """Classes left out of a synthetic set: as recorded in the set, else as asked for now."""
    if data.source != "synthetic":
        return []
    recorded = data.meta.get("excluded_classes")
    return list(recorded) if recorded is not None else list(_classes(args.exclude_classes))


def _data_command(data) -> str | None:
    """The `sdx prior data` command that writes this synthetic set again (None for recorded data)."""
    meta = data.meta
    if data.source != "synthetic" or "object_set" not in meta:
        return None
    excluded = ",".join(meta["excluded_classes"]) or "''"
    return (
        f"sdx prior data --objects {meta['object_set']} --per-object {meta['per_object']} "
        f"--seed {meta['seed']} --exclude-classes {excluded} --out data.npz"
    )


def run_train(args) -> int:
    import dataclasses
    import platform

    import torch

    from sdx import __version__
    from sdx.human.prior import PriorConfig, TrainConfig
    from sdx.human.training import train_prior

    started = time.perf_counter()
    data, spec = _resolve_data(args)
    data_seconds = time.perf_counter() - started
    if args.save_data:
        data.save(args.save_data)
    train = TrainConfig(
        seed=args.seed, threads=args.threads, **({"steps": args.steps} if args.steps else {})
    )
    config = PriorConfig()
    command = (
        "sdx prior " + " ".join(sys.argv[2:])
        if len(sys.argv) > 2 and sys.argv[1] == "prior"
        else None
    )
    card = {
        "sdx_version": __version__,
        "torch_version": torch.__version__,
        "python": platform.python_version(),
        "command": command,
        "data": {
            "spec": spec,
            "source": data.source,
            "samples": len(data),
            "objects": len(data.clouds),
            "classes": sorted(set(data.classes.values())),
            "sha256": data.digest(),
            "meta": data.meta,
            "held_out_classes": _held_out_of(data, args),
        },
        "data_command": _data_command(data),
        "prior_config": dataclasses.asdict(config),
        "train_config": dataclasses.asdict(train),
    }
    print(
        f"training on {len(data)} {data.source} pre-grasps of {len(data.clouds)} objects "
        f"(data took {data_seconds:.0f} s)",
        file=sys.stderr,
    )
    model, report = train_prior(
        data,
        config,
        train,
        card=card,
        progress=lambda step, loss: print(f"  step {step}: L_diff {loss:.4f}", file=sys.stderr),
    )
    model.card["training"] = {
        "seconds": round(report.seconds, 1),
        "data_seconds": round(data_seconds, 1),
        "final_loss": round(report.final_loss, 5),
        "steps": report.steps,
        "cpu_threads": train.threads,
    }
    path = model.save(args.out)
    print(
        f"wrote {path} ({path.stat().st_size / 1e6:.2f} MB) after {report.seconds:.0f} s of training; "
        f"final L_diff {report.final_loss:.4f}"
    )
    return 0


def _load_prior(path: Path | None):
    from sdx.human.prior import PriorModel, load_default_prior

    return load_default_prior() if path is None else PriorModel.load(path)


def run_sample(args) -> int:
    import numpy as np

    if args.n < 1:
        raise UserError(f"--n {args.n} must be at least 1.")
    prior = _load_prior(args.checkpoint)
    objects = _load_objects(args.objects, args.limit)
    ids, wrists, angles, keypoints, approaches = [], [], [], [], []
    for obj in objects:
        drawn = prior.sample(obj, args.n, seed=args.seed)
        ids += [obj.id] * len(drawn)
        wrists.append(drawn.wrist.numpy())
        angles.append(drawn.angles.numpy())
        keypoints.append(drawn.keypoints.numpy())
        approaches.append(drawn.approach.numpy())
    args.out.parent.mkdir(parents=True, exist_ok=True)
    np.savez_compressed(
        args.out,
        object_ids=np.array(ids),
        wrist=np.concatenate(wrists),
        angles=np.concatenate(angles),
        keypoints=np.concatenate(keypoints),
        approach=np.concatenate(approaches),
        source=np.array(prior.source),
        seed=np.array(args.seed),
        object_set=np.array(args.objects),
        checkpoint=np.array(str(args.checkpoint or "default")),
    )
    print(
        f"wrote {len(ids)} pre-contact hands ({args.n} per object, {len(objects)} objects, "
        f"source: {prior.source}) to {args.out}"
    )
    return 0


def run_eval(args) -> int:
    from sdx.human.evaluation import evaluate_prior

    prior = _load_prior(args.checkpoint)
    held_out = (
        _classes(args.held_out)
        if args.held_out is not None
        else tuple(prior.card.get("data", {}).get("held_out_classes", []))
    )
    from sdx.objects import load_object_set

    entries = list(load_object_set(args.objects))[: args.limit]
    seen = [e for e in entries if e.cls not in held_out]
    chosen = {e.id for e in seen[:: max(1, args.seen_stride)]} | {
        e.id for e in entries if e.cls in held_out
    }
    objects = [e.load() for e in entries if e.id in chosen]
    result = evaluate_prior(prior, objects, held_out, n=args.n, seed=args.seed)
    result["object_set"] = args.objects
    result["seen_stride"] = args.seen_stride
    result["checkpoint"] = str(args.checkpoint or "default")
    result["source"] = prior.source
    if args.out:
        args.out.parent.mkdir(parents=True, exist_ok=True)
        args.out.write_text(json.dumps(result, indent=2) + "\n")
    if args.write_card:
        from sdx.human.prior import DEFAULT_CHECKPOINT

        card_path = (args.checkpoint or DEFAULT_CHECKPOINT).with_suffix(".json")
        card = json.loads(card_path.read_text()) if card_path.is_file() else {}
        card["evaluation"] = {
            "command": "sdx prior " + " ".join(sys.argv[2:])
            if sys.argv[1:2] == ["prior"]
            else None,
            **{k: v for k, v in result.items() if k != "objects"},
        }
        card_path.write_text(json.dumps(card, indent=2, sort_keys=True) + "\n")
    metrics = [
        ("keypoint_penetration_share", "{:.1%}"),
        ("tissue_penetration_share", "{:.1%}"),
        ("below_table_share", "{:.1%}"),
        ("approach_error_deg_mean", "{:.1f}"),
        ("approach_within_30deg", "{:.1%}"),
        ("approach_coverage_deg_mean", "{:.1f}"),
        ("palm_gap_mm_mean", "{:.1f}"),
        ("joint_std_rad", "{:.3f}"),
        ("translation_std_mm", "{:.1f}"),
        ("pca5_explained", "{:.3f}"),
        ("plausible_share", "{:.1%}"),
        ("random_approach_error_deg_mean", "{:.1f}"),
    ]
    rows, records = [], []
    for split, block in result["summary"].items():
        for who in ("prior", "reference"):
            values = block[who]
            record = {"split": split, "hands": who, "objects": block["objects"], **values}
            records.append(record)
            rows.append(
                [split, who, block["objects"]]
                + [fmt.format(values[m]) if m in values else "-" for m, fmt in metrics]
            )
    headers = [
        "split",
        "hands",
        "objects",
        "kp pen",
        "tissue pen",
        "below table",
        "appr err°",
        "≤30°",
        "cover°",
        "palm gap mm",
        "joint std",
        "transl std mm",
        "PCA5",
        "plausible",
        "random appr°",
    ]
    emit(args, headers, rows, records)
    return 0
