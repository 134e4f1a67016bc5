"""Grasp-synthesis throughput per method and hand: candidates/s, FC-valid grasps/s, stage times.

    python benchmarks/synth.py [--methods optimization_only,dexgraspnet,bodex,dexonomy]
                               [--hands xhand] [--objects ycb-013_apple,ycb-025_mug,...]
                               [--n 16] [--threads 1] [--json]

Every (method, hand) pair runs in its own process over the same objects, `--n` candidates per
object in one batch, with the generator's spec parameters unchanged (so dexgraspnet runs its
quick 500 of DexGraspNet's 6000 steps, bodex its published 500 L-BFGS iterations). Per pair it
prints: candidates/s = candidates / (seed + refine time); FC-valid = Q1 > 0 from
`sdx.metrics.evaluate_grasps` (exact Ferrari–Canny Q1, μ 0.5, contacts within 5 mm), counted
per second of seed + refine time and of seed + refine + metrics time; mean penetration (mm),
Contact % and the QP residual; the seed / refine / metrics split (s); and the peak resident
memory of that process (`resource.getrusage`, MiB). Torch runs single-threaded by default so
that numbers from a shared, loaded machine stay comparable; the load average is printed.
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import subprocess
import sys
import time

DEFAULT_OBJECTS = "ycb-013_apple,ycb-025_mug,ycb-006_mustard_bottle,gen-phone-00"
DEFAULT_METHODS = "optimization_only,dexgraspnet,bodex,dexonomy"


def run_pair(
    method: str, hand_name: str, objects: list[str], n: int, seed: int, threads: int
) -> dict:
    """Synthesize and evaluate `n` candidates per object; the numbers for one (method, hand)."""
    import numpy as np
    import torch

    from sdx.generation import synthesize
    from sdx.hands import load_hand
    from sdx.metrics.evaluate import evaluate_grasps
    from sdx.objects import find_object
    from sdx.registry import get_plugin

    torch.set_num_threads(threads)
    hand = load_hand(hand_name)
    spec = get_plugin("sdx.generators", method)
    totals = {"seed": 0.0, "refine": 0.0, "metrics": 0.0}
    fc, pen, contact, qp, candidates = [], [], [], [], 0
    for object_id in objects:
        obj = find_object(object_id).load()
        batch = synthesize(hand, obj, spec, n, seed)
        start = time.perf_counter()
        records = evaluate_grasps(hand, obj, batch.grasp_joints, batch.grasp_wrist)
        totals["metrics"] += time.perf_counter() - start
        totals["seed"] += batch.meta["time_seed_s"]
        totals["refine"] += batch.meta["time_refine_s"]
        fc.append(records["fc_success"].astype(bool))
        pen.append(records["penetration_mm"])
        contact.append(records["fingertip_contacts"] >= 3)
        qp.append(records.get("qp_residual_max", np.full(len(batch), np.nan)))
        candidates += len(batch)
    fc, pen, contact, qp = (np.concatenate(x) for x in (fc, pen, contact, qp))
    generation = totals["seed"] + totals["refine"]
    return {
        "method": method,
        "hand": hand_name,
        "objects": len(objects),
        "batch": n,
        "candidates": candidates,
        "candidates_per_s": candidates / generation,
        "fc_valid": int(fc.sum()),
        "fc_valid_per_s": fc.sum() / generation,
        "fc_valid_per_s_with_metrics": fc.sum() / (generation + totals["metrics"]),
        "fc_rate": float(fc.mean()),
        "penetration_mean_mm": float(pen.mean()),
        "contact_rate": float(contact.mean()),
        "qp_residual_mean": float(np.nanmean(qp)) if np.isfinite(qp).any() else float("nan"),
        "time_seed_s": totals["seed"],
        "time_refine_s": totals["refine"],
        "time_metrics_s": totals["metrics"],
        "peak_rss_mib": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024,
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "--methods", default=DEFAULT_METHODS, help=f"comma-separated (default {DEFAULT_METHODS})"
    )
    parser.add_argument(
        "--hands", default="xhand", help="comma-separated hand names (default xhand)"
    )
    parser.add_argument(
        "--objects", default=DEFAULT_OBJECTS, help="comma-separated object ids of the built-in sets"
    )
    parser.add_argument(
        "--n", type=int, default=16, help="candidates per object, one batch (default 16)"
    )
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--threads", type=int, default=1, help="torch threads (default 1)")
    parser.add_argument("--json", action="store_true", help="print the rows as JSON")
    parser.add_argument("--worker", nargs=2, metavar=("METHOD", "HAND"), help=argparse.SUPPRESS)
    args = parser.parse_args()
    objects = args.objects.split(",")
    if args.worker:
        print(json.dumps(run_pair(*args.worker, objects, args.n, args.seed, args.threads)))
        return

    rows = []
    for hand in args.hands.split(","):
        for method in args.methods.split(","):
            command = [
                sys.executable,
                __file__,
                "--worker",
                method,
                hand,
                "--objects",
                args.objects,
                "--n",
                str(args.n),
                "--seed",
                str(args.seed),
                "--threads",
                str(args.threads),
            ]
            done = subprocess.run(command, capture_output=True, text=True)
            if done.returncode != 0:
                print(f"{method} on {hand} failed:\n{done.stderr[-2000:]}", file=sys.stderr)
                continue
            rows.append(json.loads(done.stdout.strip().splitlines()[-1]))
    if args.json:
        print(json.dumps(rows, indent=2))
        return
    from sdx.cli._table import format_table

    print(
        f"Synthesis throughput: {len(objects)} objects ({args.objects}), batch {args.n} per object, "
        f"{args.threads} torch thread(s), load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores"
    )
    print(
        format_table(
            [
                "method",
                "hand",
                "cand.",
                "cand./s",
                "FC-valid",
                "FC/s (gen)",
                "FC/s (+metrics)",
                "FC %",
                "pen. mm",
                "contact %",
                "QP res.",
                "seed s",
                "refine s",
                "metrics s",
                "peak MiB",
            ],
            [
                [
                    r["method"],
                    r["hand"],
                    r["candidates"],
                    f"{r['candidates_per_s']:.2f}",
                    r["fc_valid"],
                    f"{r['fc_valid_per_s']:.2f}",
                    f"{r['fc_valid_per_s_with_metrics']:.2f}",
                    f"{100 * r['fc_rate']:.1f}",
                    f"{r['penetration_mean_mm']:.2f}",
                    f"{100 * r['contact_rate']:.1f}",
                    f"{r['qp_residual_mean']:.3f}",
                    f"{r['time_seed_s']:.1f}",
                    f"{r['time_refine_s']:.1f}",
                    f"{r['time_metrics_s']:.1f}",
                    f"{r['peak_rss_mib']:.0f}",
                ]
                for r in rows
            ],
        )
    )
    print(
        "FC-valid: Q1 > 0 (sdx.metrics.evaluate_grasps, mu 0.5, 8-edge cones, contacts within 5 mm); "
        "FC/s (gen) counts seed + refine time, (+metrics) adds the evaluation. "
        "Contact %: >= 3 fingertip links within 2 mm. QP res.: mean of the worst residual over +-x +-y +-z."
    )


if __name__ == "__main__":
    main()
