"""What the table costs a method: FC with each object on its support plane and floating.

    python benchmarks/table_effect.py [--method bodex] [--hand xhand] [--candidates 8]
                                      [--scale paper] [--objects sdx-25] [--threads 2] [--json]

sdx synthesises on a table: every object rests in its most probable stable pose and the
seeders, refiners and metrics respect that plane (docs/design.md §2). BODex's published
settings (its `fc.yml` configs) synthesise on *floating* objects, so its published rates are
floating-object rates. This script runs the same method, hand, seeds and budget twice, once
with the support plane and once without it (the object unchanged, the plane removed, as for
BODex's floating setting), and prints per setting: FC (exact Q1 > 0, μ 0.5) with its Wilson 95 %
interval, why the others fail (`fc_reason`), and FC by the object's height above the table,
where a low object leaves the fingers room only inside the table's activation distance.
Same seed ⇒ same figures; load averages before and after are printed.
"""

from __future__ import annotations

import argparse
import collections
import json
import os
import time

HEIGHT_BINS_MM = ((0, 40), (40, 80), (80, float("inf")))
"""Height of the object above its table (mm), the bins FC is split into."""


class Floating:
    """An object with its support plane removed: the same mesh, SDF and samples, no table."""

    support_plane = None

    def __init__(self, obj):
        self._obj = obj

    def __getattr__(self, name):
        return getattr(self._obj, name)


def height_mm(obj) -> float:
    """The object's extent along its support plane's normal (mm)."""
    import numpy as np

    normal = np.asarray(obj.support_plane.normal, dtype=float)
    heights = np.asarray(obj.mesh.vertices) @ normal
    return 1000.0 * float(heights.max() - heights.min())


def measure(hand, objects, spec, candidates: int, seed: int) -> dict:
    """FC per object and overall for one setting (`objects` as given: on the table or floating)."""
    import numpy as np

    from sdx.bench.tables import Rate
    from sdx.generation import synthesize_many
    from sdx.metrics.evaluate import evaluate_batch

    load_before = os.getloadavg()[0]
    start = time.perf_counter()
    batches = synthesize_many(hand, objects, spec, candidates, seed)
    seconds = time.perf_counter() - start
    per_object, reasons = {}, collections.Counter()
    for obj, batch in zip(objects, batches, strict=True):
        evaluate_batch(hand, obj, batch)
        success = np.asarray(batch.records["fc_success"], dtype=bool)
        per_object[str(obj.id)] = float(success.mean())
        reasons.update(str(r) for r in batch.records["fc_reason"])
    total = candidates * len(objects)
    closed = reasons["closure"]
    low, high = Rate(closed, total).wilson()
    return {
        "fc": closed / total,
        "fc_interval": [low, high],
        "closed": closed,
        "candidates": total,
        "reasons": dict(reasons),
        "per_object": per_object,
        "synthesis_s": seconds,
        "load_before": load_before,
        "load_after": os.getloadavg()[0],
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--method", default="bodex")
    parser.add_argument("--hand", default="xhand")
    parser.add_argument("--candidates", type=int, default=8, help="candidates per object (8)")
    parser.add_argument("--scale", default="paper", choices=("quick", "paper"))
    parser.add_argument("--objects", default="sdx-25", help="object set (sdx-25)")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--threads", type=int, default=2, help="torch threads (default 2)")
    parser.add_argument("--json", action="store_true", help="print the figures as JSON")
    args = parser.parse_args()

    import torch

    from sdx.hands import load_hand
    from sdx.objects import load_object_set
    from sdx.registry import get_plugin
    from sdx.text import format_table

    torch.set_num_threads(args.threads)
    hand = load_hand(args.hand)
    objects = [entry.load() for entry in load_object_set(args.objects)]
    spec = get_plugin("sdx.generators", args.method).at_scale(args.scale)
    heights = {str(o.id): height_mm(o) for o in objects}
    settings = {
        "table": measure(hand, objects, spec, args.candidates, args.seed),
        "floating": measure(hand, [Floating(o) for o in objects], spec, args.candidates, args.seed),
    }
    for result in settings.values():
        result["by_height"] = {}
        for low, high in HEIGHT_BINS_MM:
            ids = [i for i, h in heights.items() if low <= h < high]
            rates = [result["per_object"][i] for i in ids]
            label = f"{low}-{high:g} mm" if high != float("inf") else f">= {low} mm"
            result["by_height"][label] = {
                "objects": len(ids),
                "fc": sum(rates) / len(rates) if rates else None,
            }
    report = {
        "method": args.method,
        "hand": args.hand,
        "scale": args.scale,
        "candidates_per_object": args.candidates,
        "objects": args.objects,
        "threads": args.threads,
        "torch": torch.__version__,
        "heights_mm": heights,
        "settings": settings,
    }
    if args.json:
        print(json.dumps(report, indent=2))
        return
    print(
        f"{args.method} on {args.hand}, {args.scale} budget, {args.candidates} candidates × "
        f"{len(objects)} objects ({args.objects}), {args.threads} threads, torch {torch.__version__}"
    )
    rows = []
    for name, result in settings.items():
        low, high = result["fc_interval"]
        reasons = ", ".join(f"{k} {v}" for k, v in sorted(result["reasons"].items()))
        bins = [
            "-" if b["fc"] is None else f"{b['fc']:.1%} ({b['objects']})"
            for b in result["by_height"].values()
        ]
        rows.append(
            [
                name,
                f"{result['fc']:.1%} [{low:.0%}-{high:.0%}]",
                *bins,
                reasons,
                f"{result['synthesis_s']:.0f}",
                f"{result['load_before']:.2f} / {result['load_after']:.2f}",
            ]
        )
    labels = list(next(iter(settings.values()))["by_height"])
    print(
        format_table(
            [
                "setting",
                "FC",
                *(f"FC, height {b}" for b in labels),
                "fc_reason",
                "synthesis s",
                "load",
            ],
            rows,
        )
    )


if __name__ == "__main__":
    main()
