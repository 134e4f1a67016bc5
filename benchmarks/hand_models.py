"""Two collision models of one hand, the same seeds: what the model costs a grasp.

    python benchmarks/hand_models.py [--hands allegro,allegro_vendor] [--reference allegro_vendor]
                                     [--method bodex] [--candidates 8] [--scale quick]
                                     [--objects sdx-25] [--limit N] [--threads 2] [--json]

sdx's built-in Allegro (`allegro`) is an sdx-authored primitive model; `allegro_vendor` is the
collision model the vendor's URDF (as mani-skill installs it) gives: 19 boxes and four mesh
fingertips. Both have the same kinematics, so a grasp of one is a grasp of the other. Each model
synthesises the same seeds on the same objects; per model this prints FC (exact Q1 > 0, μ 0.5,
on the model's own geometry), the deepest penetration measured on the model itself and on the
reference model (the vendor's geometry), and the floating-hand lift in SAPIEN played with the
reference model, rates with Wilson 95 % intervals. Same seed ⇒ same figures; load averages
before and after each model are printed.
"""

from __future__ import annotations

import argparse
import json
import os
import time


def same_kinematics(hand, reference, atol: float = 1e-5) -> None:
    """Refuse two models whose joints or link frames differ by more than `atol` (m; float32
    round-off is a few µm): their grasps would not carry over."""
    import torch

    if list(hand.joint_names) != list(reference.joint_names):
        raise SystemExit(f"{hand.name} and {reference.name} have different joints; pick one hand")
    generator = torch.Generator().manual_seed(0)
    z = hand.actuated_lower + torch.rand(8, hand.actuated_dof, generator=generator) * (
        hand.actuated_upper - hand.actuated_lower
    )
    q = hand.joints_from_actuated(z)
    ours, theirs = hand.forward_kinematics(q), reference.forward_kinematics(q)
    for link in set(hand.links) & set(reference.links):
        gap = (ours.link_poses[link] - theirs.link_poses[link]).abs().max()
        if gap > atol:
            raise SystemExit(
                f"link {link} of {hand.name} and {reference.name} differs by {gap:.1e}"
            )


def measure(hand, reference, objects, spec, candidates: int, seed: int, simulator) -> dict:
    import numpy as np

    from sdx.admission import keyframes_of
    from sdx.bench.tables import Rate
    from sdx.generation import synthesize_many
    from sdx.metrics.evaluate import evaluate_batch, evaluate_grasps
    from sdx.simulation import SimHand, SimObject

    load_before = os.getloadavg()[0]
    start = time.perf_counter()
    batches = synthesize_many(hand, objects, spec, candidates, seed)
    synthesis_s = time.perf_counter() - start
    fc, own, on_reference, lifted = [], [], [], []
    sim_hand = SimHand.from_hand(reference)
    start = time.perf_counter()
    for obj, batch in zip(objects, batches, strict=True):
        records = evaluate_batch(hand, obj, batch)
        fc += list(np.asarray(records["fc_success"], dtype=bool))
        own += list(records["penetration_mm"])
        other = evaluate_grasps(reference, obj, batch.grasp_joints, batch.grasp_wrist)
        on_reference += list(other["penetration_mm"])
        results = simulator.run(
            "lift", sim_hand, SimObject.from_grasp_object(obj), keyframes_of(batch)
        )
        lifted += [r.success for r in results]
    total = len(fc)

    def rate(values) -> dict:
        count = int(np.sum(values))
        low, high = Rate(count, total).wilson()
        return {"rate": count / total, "count": count, "interval": [low, high]}

    return {
        "candidates": total,
        "fc": rate(fc),
        "penetration_mm_own": float(np.mean(own)),
        "penetration_mm_reference": float(np.mean(on_reference)),
        "penetration_mm_reference_p90": float(np.quantile(on_reference, 0.9)),
        "lift_on_reference": rate(lifted),
        "lift_and_fc_on_reference": rate(np.array(lifted) & np.array(fc)),
        "synthesis_s": synthesis_s,
        "evaluation_s": time.perf_counter() - start,
        "load_before": load_before,
        "load_after": os.getloadavg()[0],
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--hands", default="allegro,allegro_vendor", help="models to compare")
    parser.add_argument("--reference", default="allegro_vendor", help="the model measured on")
    parser.add_argument("--method", default="bodex")
    parser.add_argument("--candidates", type=int, default=8, help="candidates per object (8)")
    parser.add_argument("--scale", default="quick", choices=("quick", "paper"))
    parser.add_argument("--objects", default="sdx-25", help="object set (sdx-25)")
    parser.add_argument("--limit", type=int, help="only the first N objects")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--threads", type=int, default=2, help="torch threads (default 2)")
    parser.add_argument("--json", action="store_true", help="print the figures as JSON")
    args = parser.parse_args()

    import torch

    from sdx.hands import load_hand
    from sdx.objects import load_object_set
    from sdx.registry import get_plugin
    from sdx.simulation import load_simulator
    from sdx.text import format_table

    torch.set_num_threads(args.threads)
    reference = load_hand(args.reference)
    hands = [load_hand(name) for name in args.hands.split(",")]
    for hand in hands:
        same_kinematics(hand, reference)
    objects = [entry.load() for entry in load_object_set(args.objects)][: args.limit]
    spec = get_plugin("sdx.generators", args.method).at_scale(args.scale)
    simulator = load_simulator("sapien")
    models = {
        hand.name: measure(hand, reference, objects, spec, args.candidates, args.seed, simulator)
        for hand in hands
    }
    report = {
        "method": args.method,
        "scale": args.scale,
        "reference": args.reference,
        "candidates_per_object": args.candidates,
        "objects": args.objects,
        "object_count": len(objects),
        "threads": args.threads,
        "torch": torch.__version__,
        "simulator": simulator.settings(),
        "models": models,
    }
    if args.json:
        print(json.dumps(report, indent=2))
        return
    print(
        f"{args.method} ({args.scale} budget), {args.candidates} candidates × {len(objects)} "
        f"objects ({args.objects}), reference model {args.reference}, {args.threads} threads"
    )

    def cell(r: dict) -> str:
        return f"{r['rate']:.1%} [{r['interval'][0]:.0%}-{r['interval'][1]:.0%}]"

    rows = [
        [
            name,
            m["candidates"],
            cell(m["fc"]),
            f"{m['penetration_mm_own']:.2f}",
            f"{m['penetration_mm_reference']:.2f} (p90 {m['penetration_mm_reference_p90']:.2f})",
            cell(m["lift_on_reference"]),
            cell(m["lift_and_fc_on_reference"]),
            f"{m['synthesis_s']:.0f} + {m['evaluation_s']:.0f}",
            f"{m['load_before']:.2f} / {m['load_after']:.2f}",
        ]
        for name, m in models.items()
    ]
    print(
        format_table(
            [
                "model",
                "candidates",
                "FC (own model)",
                "pen. mm, own",
                f"pen. mm on {args.reference}",
                f"lift on {args.reference}",
                "FC and lift",
                "s (synthesis + tests)",
                "load",
            ],
            rows,
        )
    )


if __name__ == "__main__":
    main()
