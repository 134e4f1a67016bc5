"""Do the simulators agree? The same candidates through several (simulator, protocol) tests.

    python benchmarks/agreement.py RUNDIR [--method M] [--objects SET] [--tests sapien:lift,...]
                                   [--limit N] [--sapien-iterations N] [--json]

For every result of a run folder (`sdx synth`, `sdx bench`'s per-hand store, or `sdx import`)
it plays each candidate's keyframes, floating hand, in each test: by default the lift in SAPIEN
and in MuJoCo (the same protocol in two engines), the DexGraspBench test in MuJoCo and
DexGraspNet's six-gravity test in SAPIEN. It prints each test's success rate, and for every pair
of tests the share of candidates with the same verdict and Cohen's κ (agreement beyond what the
two rates give by chance), and for the lift pair the most common reasons on each side where they
disagree. Only the lift pair measures one protocol twice; the other pairs compare different
protocols and carry no agreement target. Load averages before and after are printed.
"""

from __future__ import annotations

import argparse
import collections
import itertools
import json
import os
import time
from pathlib import Path

DEFAULT_TESTS = "sapien:lift,mujoco:lift,mujoco:dexgraspbench,sapien:dexgraspnet"


def load_object(batch, objects: str | None):
    """The batch's object: from its import record (`sdx import`), else by id in `objects`."""
    from sdx.objects import find_object
    from sdx.objects.catalog import mesh_file_entry

    meta = batch.meta
    if "object_source" in meta:
        entry = mesh_file_entry(
            meta["object_source"], batch.object_id, "imported", meta["obj_scale"]
        )
        return entry.load()
    return find_object(batch.object_id, objects).load()


def cohen_kappa(a, b) -> float:
    """Cohen's κ of two boolean verdict arrays (nan when both are constant and equal)."""
    import numpy as np

    a, b = np.asarray(a, bool), np.asarray(b, bool)
    observed = float((a == b).mean())
    chance = float(a.mean() * b.mean() + (1 - a.mean()) * (1 - b.mean()))
    return float("nan") if chance == 1 else (observed - chance) / (1 - chance)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("run", type=Path, help="a run folder with result files")
    parser.add_argument("--method", help="only this method's results")
    parser.add_argument("--objects", help="the object set the run used (default: built-in sets)")
    parser.add_argument(
        "--tests", default=DEFAULT_TESTS, help=f"simulator:protocol,... ({DEFAULT_TESTS})"
    )
    parser.add_argument("--limit", type=int, help="at most this many result files")
    parser.add_argument(
        "--sapien-iterations",
        type=int,
        help="PhysX position iterations of the SAPIEN tests (default: the plugin's)",
    )
    parser.add_argument("--json", action="store_true", help="print the figures as JSON")
    args = parser.parse_args()

    import numpy as np

    from sdx.admission import keyframes_of
    from sdx.exchange.runs import result_files
    from sdx.grasp import GraspBatch
    from sdx.hands import load_hand
    from sdx.simulation import SimHand, SimObject, load_simulator
    from sdx.text import format_table

    tests = [tuple(t.split(":")) for t in args.tests.split(",")]
    options = {"sapien": {}}
    if args.sapien_iterations is not None:
        options["sapien"]["solver_position_iterations"] = args.sapien_iterations
    simulators = {
        name: load_simulator(name, **options.get(name, {})) for name in {s for s, _ in tests}
    }
    files = [
        (hand, path)
        for hand, path in result_files(args.run)
        if args.method in (None, path.parent.name)
    ][: args.limit]
    verdicts = {t: [] for t in tests}
    reasons = {t: [] for t in tests}
    seconds = dict.fromkeys(tests, 0.0)
    hands: dict[str, object] = {}
    load_before = os.getloadavg()[0]
    for hand_name, path in files:
        batch = GraspBatch.load(path)
        hand = hands.setdefault(hand_name, load_hand(hand_name))
        sim_hand, sim_object = (
            SimHand.from_hand(hand),
            SimObject.from_grasp_object(load_object(batch, args.objects)),
        )
        keyframes = keyframes_of(batch)
        for test in tests:
            simulator, protocol = test
            start = time.perf_counter()
            results = simulators[simulator].run(protocol, sim_hand, sim_object, keyframes)
            seconds[test] += time.perf_counter() - start
            verdicts[test] += [r.success for r in results]
            reasons[test] += [" ".join(r.reason.split()[:4]) or "success" for r in results]
    count = len(next(iter(verdicts.values())))
    report = {
        "run": str(args.run),
        "simulator_options": options,
        "candidates": count,
        "tests": {
            f"{s}:{p}": {"success": float(np.mean(verdicts[(s, p)])), "seconds": seconds[(s, p)]}
            for s, p in tests
        },
        "pairs": [],
        "load_before": load_before,
        "load_after": os.getloadavg()[0],
    }
    for first, second in itertools.combinations(tests, 2):
        a, b = np.array(verdicts[first]), np.array(verdicts[second])
        pair = {
            "tests": [":".join(first), ":".join(second)],
            "agreement": float((a == b).mean()),
            "kappa": cohen_kappa(a, b),
            "only_first": int((a & ~b).sum()),
            "only_second": int((~a & b).sum()),
        }
        if first[1] == second[1]:  # one protocol in two engines: why they disagree
            pair["first_fails_because"] = collections.Counter(
                r for r, x, y in zip(reasons[first], a, b, strict=True) if y and not x
            ).most_common(3)
            pair["second_fails_because"] = collections.Counter(
                r for r, x, y in zip(reasons[second], a, b, strict=True) if x and not y
            ).most_common(3)
        report["pairs"].append(pair)
    if args.json:
        print(json.dumps(report, indent=2))
        return
    print(f"{count} candidates from {len(files)} result files of {args.run}")
    print(
        format_table(
            ["test", "success", "s per candidate"],
            [
                [name, f"{v['success']:.1%}", f"{v['seconds'] / max(count, 1):.3f}"]
                for name, v in report["tests"].items()
            ],
        )
    )
    print(
        format_table(
            ["pair", "agreement", "Cohen's κ", "only the first passes", "only the second passes"],
            [
                [
                    " vs ".join(p["tests"]),
                    f"{p['agreement']:.1%}",
                    f"{p['kappa']:.2f}",
                    p["only_first"],
                    p["only_second"],
                ]
                for p in report["pairs"]
            ],
        )
    )
    for p in report["pairs"]:
        if "first_fails_because" in p:
            print(f"{p['tests'][0]} fails where {p['tests'][1]} passes: {p['first_fails_because']}")
            print(
                f"{p['tests'][1]} fails where {p['tests'][0]} passes: {p['second_fails_because']}"
            )
    print(f"load {report['load_before']:.2f} before, {report['load_after']:.2f} after")


if __name__ == "__main__":
    main()
