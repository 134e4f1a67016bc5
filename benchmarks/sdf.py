"""SDF speed and accuracy, and object preparation time.

Prints, for one object and a batch of 100k points: grid SDF queries/s (forward, and forward +
backward through autograd), next to Warp's exact CPU mesh query and trimesh's; the grid's
accuracy within 2 cm of the surface against Warp's exact distances (winding-number sign) for a
handful of objects; memory and preparation time per object; and the preparation time of a whole
set (sdx-312 by default; `--cold` prepares into a fresh cache so the time is a real build).

    python benchmarks/sdf.py                 # full: speed, accuracy, sdx-312 preparation
    python benchmarks/sdf.py --set sdx-25    # prepare only sdx-25
    python benchmarks/sdf.py --no-set        # speed and accuracy only
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import tempfile
import time

import numpy as np
import torch
import trimesh

from sdx.objects import load_object_set
from sdx.objects.exact import ExactMeshDistance

SPEED_OBJECT = "ycb-003_cracker_box"
ACCURACY_OBJECTS = (
    "ycb-013_apple",
    "ycb-003_cracker_box",
    "ycb-025_mug",
    "ycb-030_fork",
    "ycb-065-a_cups",
    "ycb-029_plate",
    "gen-camera-01",
    "gen-teapot-00",
    "gen-mug-02",
    "gen-flute-00",
)
BATCH = 100_000
BAND = 0.02  # m


def band_points(mesh: trimesh.Trimesh, count: int, seed: int) -> np.ndarray:
    """Surface samples pushed along random directions by up to 2 cm (inside and outside)."""
    rng = np.random.default_rng(seed)
    surface, _ = trimesh.sample.sample_surface(mesh, count, seed=seed)
    direction = rng.normal(size=surface.shape)
    direction /= np.linalg.norm(direction, axis=1, keepdims=True)
    return surface + direction * rng.uniform(0.0, BAND, size=(count, 1))


def rate(function, repeats: int) -> float:
    """Median queries/s of `function()` over `repeats` timed runs, after one warm-up run."""
    function()
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        function()
        times.append(time.perf_counter() - start)
    return BATCH / statistics.median(times)


def speed(objects) -> None:
    obj = objects[SPEED_OBJECT].load()
    points = torch.tensor(band_points(obj.mesh, BATCH, seed=0), dtype=torch.float32)
    threads = torch.get_num_threads()
    forward = rate(lambda: obj.sdf(points), 10)

    def forward_backward():
        query = points.clone().requires_grad_(True)
        distance, _ = obj.sdf(query)
        distance.sum().backward()

    both = rate(forward_backward, 10)
    torch.set_num_threads(1)
    single = rate(lambda: obj.sdf(points), 5)
    torch.set_num_threads(threads)
    exact = ExactMeshDistance(obj.mesh)
    array = points.numpy().astype(np.float64)
    warp = rate(lambda: exact.query(array), 3)
    few = array[:2000]
    start = time.perf_counter()
    trimesh.proximity.closest_point(obj.mesh, few)
    trimesh_rate = len(few) / (time.perf_counter() - start)
    print(
        f"\nSDF speed: {SPEED_OBJECT}, batch {BATCH} points within 2 cm of the surface, "
        f"{threads} torch threads, {os.cpu_count()} CPUs"
    )
    print(f"  {'method':44s} {'queries/s':>12s}")
    for name, value in (
        (f"grid SDF, forward ({threads} threads)", forward),
        (f"grid SDF, forward + backward ({threads} threads)", both),
        ("grid SDF, forward (1 thread)", single),
        ("Warp exact mesh query, CPU (1 thread)", warp),
        ("trimesh closest point (2000 points)", trimesh_rate),
    ):
        print(f"  {name:44s} {value:12,.0f}")
    print(f"  grid / Warp: {forward / warp:.1f}x   Warp / trimesh: {warp / trimesh_rate:.0f}x")


def accuracy(objects) -> None:
    print(
        "\nSDF accuracy within 2 cm of the surface, 100k points per object, against Warp's "
        "exact distance (winding-number sign):"
    )
    header = (
        f"  {'object':24s} {'max mm':>7s} {'mean mm':>8s} {'p99.9 mm':>9s} "
        f"{'sign err':>8s} {'bricks':>14s} {'MB':>6s} {'prep s':>7s}"
    )
    print(header)
    worst = 0.0
    for object_id in ACCURACY_OBJECTS:
        obj = objects[object_id].load()
        points = band_points(obj.mesh, BATCH, seed=1)
        truth, _, _ = ExactMeshDistance(obj.mesh).query_robust(points)
        keep = np.abs(truth) <= BAND
        distance, _ = obj.sdf(torch.tensor(points[keep], dtype=torch.float32))
        error = np.abs(distance.numpy() - truth[keep]) * 1000
        clear = np.abs(truth[keep]) > 0.0005
        sign_errors = int(((distance.numpy() > 0) != (truth[keep] > 0))[clear].sum())
        worst = max(worst, float(error.max()))
        bricks = "+".join(str(n) for n in obj.sdf_grid.brick_counts)
        print(
            f"  {object_id:24s} {error.max():7.3f} {error.mean():8.4f} "
            f"{np.quantile(error, 0.999):9.3f} {sign_errors:8d} {bricks:>14s} "
            f"{obj.sdf_grid.nbytes / 1e6:6.1f} {obj.prepare_seconds:7.2f}"
        )
    print(f"  worst max error: {worst:.3f} mm (target <= 0.5 mm)")


def preparation(set_name: str, workers: int, cold: bool) -> None:
    objects = load_object_set(set_name)
    start = time.perf_counter()
    records = objects.prepare_all(workers=workers)
    wall = time.perf_counter() - start
    good = [r for r in records if r["ok"]]
    built = sum(r["built_seconds"] for r in good)
    sizes = [r["sdf_bytes"] / 1e6 for r in good]
    print(
        f"\nPreparation of {set_name} ({len(good)} of {len(records)} objects, {workers} "
        f"workers, {'fresh cache' if cold else 'user cache'}):"
    )
    print(
        f"  this run: {wall:.1f} s wall; building every entry took {built:.0f} s "
        f"(mean {built / max(len(good), 1):.2f} s, max "
        f"{max((r['built_seconds'] for r in good), default=0):.1f} s per object)"
    )
    print(f"  SDF memory per object: mean {np.mean(sizes):.1f} MB, max {np.max(sizes):.1f} MB")
    if objects.skipped:
        print(objects.skip_summary())


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--set", default="sdx-312", help="set whose preparation is timed")
    parser.add_argument("--no-set", action="store_true", help="skip the set preparation")
    parser.add_argument("--cold", action="store_true", help="prepare into a fresh cache")
    parser.add_argument("--workers", type=int, default=os.cpu_count() or 1)
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as scratch:
        if args.cold:
            os.environ["SDX_CACHE"] = scratch
        objects = load_object_set("sdx-312")
        speed(objects)
        accuracy(objects)
        if not args.no_set:
            preparation(args.set, args.workers, args.cold)
    return 0


if __name__ == "__main__":
    sys.exit(main())
