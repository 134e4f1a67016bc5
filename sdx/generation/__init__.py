"""Grasp generation: a method is a seeder × refiner composition named by a generator plugin.

    >>> from sdx.generation import synthesize
    >>> batch = synthesize(hand, obj, get_plugin("sdx.generators", "bodex"), n=240, seed=0)
    >>> batches = synthesize_many(hand, [mug, drill], spec, n=8, seed=0)   # one refinement batch

A seeder is `(hand, obj, n, generator, config) -> Seeds`, a refiner
`(hand, obj, seeds, generator, config) -> Refined`, or, marked `batches_objects`, the same for
several objects at once; `sdx.generation.components` finds them by name and checks their typed
configs. The shared parts every method may use are here: seeders (`seeds`, `human_seeds` with
`retarget`), energy terms (`terms`), step rules (`optim`) and the SynManDex grounding
(`ground`); each peer method's own algorithm lives in its generator plugin.
"""

from __future__ import annotations

import hashlib
import time

import torch

from sdx.errors import UserError
from sdx.generation.components import resolve_component, takes_object_batches
from sdx.generation.refined import Refined
from sdx.generation.seeds import Seeds
from sdx.grasp import GraspBatch
from sdx.objects.batch import ObjectBatch
from sdx.objects.support import support_record

__all__ = ["Refined", "Seeds", "derive_seed", "synthesize", "synthesize_many"]


def derive_seed(seed: int, *parts: str) -> int:
    """A 63-bit seed for one work unit, stable across machines and Python versions."""
    digest = hashlib.sha256(":".join([str(seed), *parts]).encode()).digest()
    return int.from_bytes(digest[:8], "little") >> 1


def synthesize(hand, obj, spec, n: int, seed: int = 0) -> GraspBatch:
    """Run method `spec` (a GeneratorSpec) for `n` candidates on one object; same seed, same output."""
    return synthesize_many(hand, [obj], spec, n, seed)[0]


def synthesize_many(hand, objects, spec, n: int, seed: int = 0) -> list[GraspBatch]:
    """Run method `spec` for `n` candidates on each of `objects`, one `GraspBatch` per object.

    Each object draws from its own generator, derived from (seed, method, hand, object), for
    its seeds and for its share of the refinement, so its candidates do not depend on the
    other objects. A seeder or refiner marked `batches_objects` handles every object's
    candidates in one batch (a refiner gets an `ObjectBatch`), the speed of large batches at a
    few candidates per object; the others run object by object. Batch meta records the
    grouping (`refine_batch`); seeding and refinement times are shared out per candidate.
    """
    if n <= 0:
        raise UserError(f"--n must be a positive number of candidates, got {n}.")
    for obj in objects:
        if len(obj.surface_points) == 0:
            raise UserError(
                f"object {obj.id} has no surface samples; check its mesh with `sdx objects check`."
            )
    seeder = resolve_component("seeder", spec.seeder)
    refiner = resolve_component("refiner", spec.refiner)
    generators = [
        torch.Generator().manual_seed(derive_seed(seed, spec.name, hand.name, obj.id))
        for obj in objects
    ]
    if takes_object_batches(seeder):
        start = time.perf_counter()
        seeds = seeder(hand, objects, n, generators, spec.seeder_config)
        seed_times = [(time.perf_counter() - start) / len(objects)] * len(objects)
    else:
        seeds, seed_times = [], []
        for obj, generator in zip(objects, generators, strict=True):
            start = time.perf_counter()
            seeds.append(seeder(hand, obj, n, generator, spec.seeder_config))
            seed_times.append(time.perf_counter() - start)
    refined, refine_times, grouping = [], [], []
    if takes_object_batches(refiner):
        group = ObjectBatch(objects, [len(s) for s in seeds])
        start = time.perf_counter()
        together = refiner(hand, group, Seeds.concat(seeds), generators, spec.refiner_config)
        share = (time.perf_counter() - start) / len(group)
        for g in range(len(objects)):
            refined.append(together.rows(group.rows(g)))
            refine_times.append(share * group.counts[g])
        ids = [str(o.id) for o in objects]
        grouping = [
            {"objects": ids, "position": g, "candidates": len(group)} for g in range(len(objects))
        ]
    else:
        for obj, generator, part in zip(objects, generators, seeds, strict=True):
            start = time.perf_counter()
            refined.append(refiner(hand, obj, part, generator, spec.refiner_config))
            refine_times.append(time.perf_counter() - start)
            grouping.append({"objects": [str(obj.id)], "position": 0, "candidates": len(part)})
    return [
        _grasp_batch(hand, obj, spec, n, seed, *parts)
        for obj, *parts in zip(
            objects, seeds, refined, seed_times, refine_times, grouping, strict=True
        )
    ]


def _grasp_batch(
    hand, obj, spec, n, seed, seeds: Seeds, refined: Refined, seed_s, refine_s, grouping
) -> GraspBatch:
    batch = GraspBatch(
        hand=hand.name,
        object_id=obj.id,
        method=spec.name,
        joint_names=tuple(hand.joint_names),
        grasp_wrist=refined.wrist,
        grasp_joints=hand.joints_from_actuated(refined.actuated),
        pregrasp_wrist=refined.pregrasp_wrist,
        pregrasp_joints=refined.pregrasp_joints,
        squeeze_joints=refined.squeeze_joints,
        human_keypoints=seeds.human_keypoints,
        meta={
            "seed": seed,
            "n": n,
            **spec.record(),
            "time_seed_s": seed_s,
            "time_refine_s": refine_s,
            "refine_batch": grouping,
            "seeds_rejected": seeds.rejected,
            "support": support_record(obj),
        },
    )
    for name, values in refined.records.items():
        batch.set_record(name, values)
    return batch
