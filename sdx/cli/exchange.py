"""`sdx export` and `sdx import`: grasps in other tools' file layouts (sdx.exchange).

sdx export RUNDIR --format multidex OUT          admitted grasps in the MultiDex layout
sdx import multidex DIR --hand H --out RUN       MultiDex samples, for sdx's evaluation
sdx import dexgraspbench DIR --hand H --out RUN  DexGraspBench / BODex / Dexonomy grasp files
"""

from __future__ import annotations

from pathlib import Path


def add_parser(subparsers) -> None:
    ex = subparsers.add_parser(
        "export",
        help="write a run's grasps in the MultiDex or DexGraspBench layout",
        description="Write a run's grasps in another tool's layout. multidex: the MultiDex "
        "(GenDexGrasp) layout with split files. dexgraspbench: one .npy dict per grasp with the "
        "objects' meshes and convex parts, as DexGraspBench (BODex's evaluator) reads them "
        "(docs/simulation.md).",
    )
    ex.add_argument("run", type=Path, help="a folder written by `sdx synth` or `sdx bench`")
    ex.add_argument("--format", default="multidex", choices=("multidex", "dexgraspbench"))
    ex.add_argument("out", type=Path, help="output folder")
    ex.add_argument(
        "--select",
        default="admitted",
        choices=("admitted", "fc", "all"),
        help="which grasps: admitted (default), FC-valid, or all",
    )
    ex.add_argument("--objects", help="the object set the run used (default: the built-in sets)")
    ex.set_defaults(func=run_export)

    im = subparsers.add_parser(
        "import",
        help="read grasps in the MultiDex or DexGraspBench layout into a run folder",
        description="Read grasps of one hand in another tool's layout into an sdx run folder, so "
        "sdx measures them as it measures its own. multidex: MultiDex (GenDexGrasp) samples; "
        "evaluate them with `sdx metrics` or `sdx admit`. dexgraspbench: the grasp files of "
        "DexGraspBench, BODex and Dexonomy (one .npy dict per grasp), one result per object and "
        "scale with sdx's metrics and, with --test, the DexGraspBench protocol (the layout and its "
        "frames: docs/simulation.md).",
    )
    im.add_argument("format", choices=("multidex", "dexgraspbench"))
    im.add_argument("folder", type=Path, help="the folder of the grasps (searched recursively)")
    im.add_argument("--hand", required=True, help="sdx hand the grasps are for")
    im.add_argument("--out", type=Path, required=True, help="run folder to create")
    im.add_argument(
        "--objects", help="multidex: object set or mesh folder that holds the MultiDex objects"
    )
    im.add_argument(
        "--root",
        type=Path,
        help="dexgraspbench: the folder the files' obj_path is relative to (default: the nearest "
        "folder above FOLDER that holds it, e.g. DexGraspBench's repository root)",
    )
    im.add_argument(
        "--method",
        default="imported",
        help="dexgraspbench: the grasps' row name (default: imported)",
    )
    im.add_argument(
        "--test",
        nargs="?",
        const="mujoco",
        default=None,
        metavar="SIM",
        help="dexgraspbench: also run the DexGraspBench protocol on simulator SIM (mujoco when "
        "SIM is left out), recorded as bench_success",
    )
    im.add_argument(
        "--resume",
        action="store_true",
        help="dexgraspbench: continue a run folder with the same options",
    )
    im.set_defaults(func=run_import)


def run_export(args) -> int:
    if args.format == "dexgraspbench":
        from sdx.exchange.dexgraspbench import export_grasps as export

        wrote = "graspdata/<hand>/<method>/<object>/ and objects/"
    else:
        from sdx.exchange.multidex import export_multidex as export

        wrote = "train_objects.json, test_objects.json"
    counts = export(args.run, args.out, args.select, args.objects)
    for hand, count in sorted(counts.items()):
        print(f"{hand}: {count} grasps")
    print(f"wrote {args.out} ({wrote})")
    return 0


def run_import(args) -> int:
    if args.format == "dexgraspbench":
        return _import_dexgraspbench(args)
    from sdx.exchange.multidex import import_multidex

    written = import_multidex(args.folder, args.hand, args.out, args.objects)
    print(
        f"imported {len(written)} objects into {args.out}; evaluate with `sdx metrics` or `sdx admit {args.out}`"
    )
    return 0


def _import_dexgraspbench(args) -> int:
    import sys

    import numpy as np
    from tqdm import tqdm

    from sdx import __version__
    from sdx.bench.stages import disturbance_test
    from sdx.exchange.dexgraspbench import find_grasp_files, import_grasps
    from sdx.hands import load_hand
    from sdx.metrics.evaluate import evaluate_batch
    from sdx.store import RunStore
    from sdx.text import format_table

    hand = load_hand(args.hand)
    files = find_grasp_files(args.folder)
    config = {
        "sdx": __version__,
        "stage": "import",
        "format": "dexgraspbench",
        "folder": str(args.folder.resolve()),
        "root": None if args.root is None else str(args.root.resolve()),
        "hand": {"name": hand.name, "dof": hand.dof, "joint_names": hand.joint_names},
        "method": args.method,
        "test": args.test,
        "files": len(files),
    }
    store = RunStore.open(args.out, config, {"hand": hand.provenance}, resume=args.resume)
    rows = []
    imported = import_grasps(files, hand, args.root, args.method)
    for entry, obj, batch in tqdm(imported, desc="import", unit="object", file=sys.stderr):
        status = "resumed"
        if store.has_result(args.method, entry.id):
            batch = store.read_result(args.method, entry.id)
        else:
            evaluate_batch(hand, obj, batch)
            if args.test is not None:
                disturbance_test(hand, obj, batch, args.test, "dexgraspbench", "bench_success")
            store.write_result(batch)
            status = "done"
        success = batch.records.get("bench_success")
        rows.append(
            [
                entry.id,
                len(batch),
                f"{np.mean(batch.records['penetration_mm']):.2f}",
                f"{np.mean(batch.records['fc_success']):.1%}",
                "-" if success is None else f"{np.mean(success):.1%}",
                status,
            ]
        )
    headers = ["object", "grasps", "pen. mm (mean)", "FC", "Bench success", "status"]
    print(format_table(headers, rows))
    print(f"{sum(r[1] for r in rows)} grasps from {len(files)} files in {store.root}")
    return 0
