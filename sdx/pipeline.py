"""The synth stage as a work loop over objects: seeds → refine → metrics → run store.

Objects are synthesized in fixed runs of consecutive objects, about `batch_candidates`
candidates per refinement batch (`synthesize_many`); each (method, object) result file is
written atomically, so a killed run resumed with the same options recomputes only the runs
with missing objects and gives exactly the results of an uninterrupted run (every object
draws from its own derived seed, and the runs do not depend on what is missing).
"""

from __future__ import annotations

import time
from dataclasses import asdict, dataclass, field
from typing import TextIO

import numpy as np

from sdx import __version__
from sdx.text import format_table


@dataclass(frozen=True)
class SynthJob:
    """One `sdx synth` run: a method on an object set for one hand; recorded in the run config."""

    hand: str
    """Hand plugin name or hand.yaml path."""
    method: str
    """Generator plugin name."""
    objects: str
    """Object set name or folder."""
    n: int
    """Candidates per object."""
    seed: int = 0
    limit: int | None = None
    """Only the first `limit` objects of the set."""
    admit: str | None = None
    """Simulator plugin of the admission gate run on each unit after its metrics (None: no gate)."""
    batch_candidates: int = 256
    """Candidates per synthesis batch: objects are refined ⌊batch_candidates / n⌋ (at least 1,
    at most 64) at a time."""


@dataclass
class SynthSummary:
    """One row per object of a `sdx synth` run, for the terminal."""

    rows: list[list] = field(default_factory=list)

    def table(self) -> str:
        return format_table(
            ["object", "candidates", "pen. mm (mean)", "FC", "admitted", "s/candidate", "status"],
            self.rows,
        )


def run_synth(
    job: SynthJob, out, resume: bool = False, progress: TextIO | None = None
) -> SynthSummary:
    """Run (or, with `resume`, continue) `job` into the run folder `out`: synthesis, metrics and
    the optional admission gate per object, each object's result written atomically."""
    import torch
    from tqdm import tqdm

    from sdx.generation import synthesize_many
    from sdx.hands import load_hand
    from sdx.metrics.evaluate import evaluate_batch
    from sdx.objects import load_object_set
    from sdx.objects.batch import ObjectBatch
    from sdx.registry import find_record, load_record
    from sdx.store import RunStore

    hand = load_hand(job.hand)
    record = find_record("sdx.generators", job.method)
    spec = load_record(record)
    objects = list(load_object_set(job.objects))[: job.limit]
    config = {
        "sdx": __version__,
        "stage": "synth",
        "job": asdict(job),
        "method": asdict(spec),
        "hand": {"name": hand.name, "dof": hand.dof, "joint_names": hand.joint_names},
    }
    provenance = {"hand": hand.provenance, "method": record.provenance}
    store = RunStore.open(out, config, provenance, resume=resume)

    simulator = arm = None
    if job.admit:
        from sdx.admission import admit_batch, write_funnel
        from sdx.arm import load_ur5e
        from sdx.simulation import load_simulator

        simulator, arm = load_simulator(job.admit), load_ur5e()
    summary = SynthSummary()
    bar = tqdm(
        total=len(objects),
        desc=f"{job.method} on {hand.name}",
        unit="object",
        file=progress,
        disable=progress is None,
    )
    step = ObjectBatch.objects_per_batch(job.batch_candidates, job.n)
    for first in range(0, len(objects), step):
        run = objects[first : first + step]
        if all(store.has_result(spec.name, e.id) for e in run):
            for entry in run:
                batch = store.read_result(spec.name, entry.id)
                summary.rows.append(_row(entry.id, batch, "resumed"))
            bar.update(len(run))
            continue
        loaded = [entry.load() for entry in run]
        start = time.perf_counter()
        batches = synthesize_many(hand, loaded, spec, job.n, job.seed)
        share = (time.perf_counter() - start) / len(run)
        for obj, batch in zip(loaded, batches, strict=True):
            if store.has_result(spec.name, obj.id):
                summary.rows.append(_row(obj.id, store.read_result(spec.name, obj.id), "resumed"))
                bar.update()
                continue
            begun = time.perf_counter()
            evaluate_batch(hand, obj, batch)
            if simulator is not None:
                admit_batch(hand, obj, batch, simulator, arm)
            batch.meta["time_total_s"] = share + time.perf_counter() - begun
            batch.meta["torch_threads"] = torch.get_num_threads()
            store.write_result(batch)
            summary.rows.append(_row(obj.id, batch, "done"))
            bar.update()
    bar.close()
    if simulator is not None:
        write_funnel(store)
    return summary


def _row(object_id: str, batch, status: str) -> list:
    records = batch.records
    pen = records.get("penetration_mm")
    fc = records.get("fc_success")
    seconds = batch.meta.get("time_total_s", float("nan")) / max(len(batch), 1)
    return [
        object_id,
        len(batch),
        "-" if pen is None else f"{np.mean(pen):.2f}",
        "-" if fc is None else f"{np.mean(fc):.1%}",
        "-" if "admitted" not in records else f"{np.mean(records['admitted']):.1%}",
        f"{seconds:.3f}",
        status,
    ]
