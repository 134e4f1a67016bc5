"""`sdx synth`: run one method on an object set for one hand, into a resumable run folder."""

from __future__ import annotations

import sys
from pathlib import Path

from sdx.errors import UserError


def add_parser(subparsers) -> None:
    p = subparsers.add_parser(
        "synth",
        help="synthesize grasps with one method on an object set",
        description="Synthesize, ground and evaluate grasps for one hand and one method; "
        "one result file per object in RUNDIR/results/METHOD/.",
    )
    p.add_argument("--hand", required=True, help="hand plugin name or path to a hand.yaml")
    p.add_argument("--method", required=True, help="generator name (see `sdx generators list`)")
    p.add_argument(
        "--objects", default="sdx-25", help="object set name or folder (default: sdx-25)"
    )
    p.add_argument("--n", type=int, default=240, help="candidates per object (default: 240)")
    p.add_argument("--seed", type=int, default=0, help="random seed (default: 0)")
    p.add_argument("--out", type=Path, required=True, help="run folder")
    p.add_argument(
        "--resume", action="store_true", help="continue a run folder written with the same options"
    )
    p.add_argument("--limit", type=int, default=None, help="only the first N objects of the set")
    p.add_argument(
        "--admit",
        nargs="?",
        const="sapien",
        default=None,
        metavar="SIM",
        help="after each object's metrics, run the admission gate (collision, FC, arm IK, simulated "
        "lift) with simulator SIM (sapien when SIM is left out); see `sdx admit`",
    )
    p.add_argument(
        "--batch",
        type=int,
        default=256,
        metavar="N",
        help="candidates per refinement batch: objects are refined N // --n at a time (default "
        "256); it changes results only through a method's own batch statistics (DexGraspNet)",
    )
    p.add_argument(
        "--threads",
        type=int,
        default=1,
        help="torch threads (default 1)",
    )
    p.set_defaults(func=run)


def run(args) -> int:
    import torch

    from sdx.pipeline import SynthJob, run_synth

    if args.n <= 0:
        raise UserError(f"--n must be a positive number of candidates, got {args.n}.")
    if args.limit is not None and args.limit <= 0:
        raise UserError(f"--limit must be positive, got {args.limit}.")
    if args.threads <= 0:
        raise UserError(f"--threads must be positive, got {args.threads}.")
    if args.batch <= 0:
        raise UserError(f"--batch must be a positive number of candidates, got {args.batch}.")
    torch.set_num_threads(args.threads)
    job = SynthJob(
        hand=args.hand,
        method=args.method,
        objects=args.objects,
        n=args.n,
        seed=args.seed,
        limit=args.limit,
        admit=args.admit,
        batch_candidates=args.batch,
    )
    summary = run_synth(job, args.out, resume=args.resume, progress=sys.stderr)
    print(summary.table())
    return 0
