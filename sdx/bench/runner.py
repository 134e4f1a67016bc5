"""`sdx bench`: plan the work units the requested tables need, run them resumably, build the tables.

A work unit is one (hand, method) and a run of consecutive objects: synthesize their candidates
in one batch (`synthesize_many`: about `batch_candidates` candidates, so an iteration is not
mostly dispatch), then for each object every stage a table needs — metrics (always),
human-likeness, the DexGraspBench disturbance test (MuJoCo), the admission gate (UR5e IK +
SAPIEN lift), the MultiDex disturbance test — and write its result once, atomically. Units run
in `workers` processes (one torch thread each); each object draws from its own derived seed and
the object runs are fixed by the config, so the tables do not depend on the number of workers
or on interruptions.

    RUNDIR/bench.json          the resolved bench config (a mismatched --resume is refused)
    RUNDIR/<hand>/             one run store per hand (config, provenance, environment, results)
    RUNDIR/tables/             <table>.md/.csv/.json/.tex
    RUNDIR/plots/              funnel.png, per_class.png, grasps_<method>.png
"""

from __future__ import annotations

import json
import multiprocessing
import os
import threading
import time
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import asdict, dataclass, replace
from pathlib import Path
from typing import Any, TextIO

from sdx import __version__
from sdx.bench.tables import STAGES, TableSpec, build_table, builtin_tables
from sdx.errors import UserError


@dataclass(frozen=True)
class Scale:
    objects: str
    """Object set."""
    limit: int | None
    """First N objects of the set (None: all)."""
    candidates: int
    """Candidates per object."""


SCALES = {
    # Every table within 15 minutes on two cores (README gives the measured time): all of
    # sdx-25, 8 candidates per object; each method's plugin shortens its own iteration budget
    # for this scale (`GeneratorSpec.scales["quick"]`).
    "quick": Scale(objects="sdx-25", limit=None, candidates=8),
    # The paper's protocol: sdx-312, 240 candidates, the methods' published settings.
    "paper": Scale(objects="sdx-312", limit=None, candidates=240),
}


BATCH_CANDIDATES = 256
"""Candidates a unit synthesizes in one batch, by default: as many whole objects as fit."""


@dataclass(frozen=True)
class Unit:
    hand: str
    method: str
    """Row name: a generator plugin or a table's variant of one."""
    object_ids: tuple[str, ...]
    """Consecutive objects of the set, synthesized in one batch."""
    stages: tuple[str, ...]


@dataclass
class BenchConfig:
    hand: str
    tables: tuple[str, ...]
    scale: str
    objects: str
    limit: int | None
    candidates: int
    methods: tuple[str, ...] | None
    sim: str
    bench_sim: str
    seed: int
    workers: int
    batch_candidates: int = BATCH_CANDIDATES
    """Candidates per synthesis batch: objects are grouped ⌊batch_candidates / candidates⌋ (at
    least 1, at most 64) at a time. It changes results only through a method's own batch statistics
    (DexGraspNet's RMSProp), so it is part of the resolved config."""

    @property
    def objects_per_batch(self) -> int:
        from sdx.objects.batch import ObjectBatch

        return ObjectBatch.objects_per_batch(self.batch_candidates, self.candidates)

    def resolved(self) -> dict[str, Any]:
        return {"sdx": __version__, **asdict(self), "scale_params": asdict(SCALES[self.scale])}


def method_specs(table: TableSpec, names: list[str]) -> tuple[dict[str, Any], dict[str, str]]:
    """GeneratorSpecs for a table's rows (variants applied), and why the others are missing."""
    from sdx.registry import find_plugins, load_record

    installed = find_plugins("sdx.generators")
    specs, missing = {}, {}
    for name in names:
        base = table.variants.get(name, {}).get("base", name)
        if base not in installed:
            missing[name] = "not implemented"
            continue
        spec = load_record(installed[base][0])
        changes = {k: v for k, v in table.variants.get(name, {}).items() if k != "base"}
        for part in ("seeder", "refiner"):  # a swapped component starts from its own defaults
            if part in changes and f"{part}_config" not in changes:
                changes[f"{part}_config"] = None
        specs[name] = replace(spec, name=name, **changes) if changes or base != name else spec
    return specs, missing


def plan(
    config: BenchConfig,
) -> tuple[list[Unit], dict[str, dict[str, Any]], dict[str, dict[str, str]]]:
    """The units the requested tables need, the specs of every row and the rows that cannot run."""
    from sdx.objects import load_object_set

    tables = builtin_tables()
    objects = [e.id for e in load_object_set(config.objects)][: config.limit]
    stages: dict[tuple[str, str], set[str]] = {}
    specs: dict[str, dict[str, Any]] = {}
    missing: dict[str, dict[str, str]] = {}
    for name in config.tables:
        table = tables[name]
        rows = list(table.rows)
        if config.methods and table.kind != "per_hand":
            rows = [r for r in rows if r in config.methods]
        hands = list(table.rows) if table.kind == "per_hand" else [table.hand or config.hand]
        methods = [table.method] if table.kind == "per_hand" else rows
        found, lacking = method_specs(table, methods)
        specs[name], missing[name] = found, lacking
        for hand in hands:
            for method in found:
                stages.setdefault((hand, method), set()).update(table.stages)
    step = config.objects_per_batch
    units = [
        Unit(hand, method, tuple(objects[i : i + step]), tuple(s for s in STAGES if s in needed))
        for (hand, method), needed in stages.items()
        for i in range(0, len(objects), step)
    ]
    return units, specs, missing


# ------------------------------------------------------------------------------------ work


def run_unit(
    unit: Unit, spec, config: BenchConfig, store_root: str, events=None
) -> tuple[Unit, float]:
    """Synthesize a unit's objects in one batch, do every stage per object and write each
    object's result (objects already stored are not redone); returns the unit and its wall
    time (s).

    events: a queue that gets each stage's name ("synthesis" first) as an object finishes it.
    """
    import torch

    from sdx.bench import stages
    from sdx.generation import synthesize_many
    from sdx.hands import load_hand
    from sdx.objects import find_object
    from sdx.store import RunStore

    torch.set_num_threads(1)
    start = time.perf_counter()
    store = RunStore(Path(store_root))
    hand = load_hand(unit.hand)
    objects = [find_object(o, config.objects).load() for o in unit.object_ids]
    batches = synthesize_many(
        hand, objects, spec.at_scale(config.scale), config.candidates, config.seed
    )
    synthesized = time.perf_counter()
    for obj, batch in zip(objects, batches, strict=True):
        if events is not None:
            events.put("synthesis")
        if store.has_result(unit.method, obj.id):
            continue
        begun = time.perf_counter()
        for stage in unit.stages:
            getattr(stages, stage)(hand, obj, batch, config)
            if events is not None:
                events.put(stage)
        # The object's share of the batch's synthesis, and its own stages.
        share = (synthesized - start) * len(batch) / sum(len(b) for b in batches)
        batch.meta["time_total_s"] = share + time.perf_counter() - begun
        batch.meta["torch_threads"] = torch.get_num_threads()
        store.write_result(batch)
    return unit, time.perf_counter() - start


def run_bench(
    config: BenchConfig, out: Path, resume: bool = False, progress: TextIO | None = None
) -> list:
    """Run (or resume) the bench into `out` and return the built tables."""
    from tqdm import tqdm

    from sdx.bench.plots import write_plots
    from sdx.hands import resolve_hand
    from sdx.registry import find_record
    from sdx.store import RunStore, write_json_atomic

    out = Path(out)
    bench_json = out / "bench.json"
    resolved = json.loads(json.dumps(config.resolved(), default=str))
    resolved.pop("workers")  # the number of workers does not change the results
    if bench_json.exists():
        existing = json.loads(bench_json.read_text())
        if not resume:
            raise UserError(
                f"{out} already holds a bench run; pass --resume to continue it or choose another --out."
            )
        if existing != resolved:
            key = next(
                k
                for k in sorted(set(existing) | set(resolved))
                if existing.get(k) != resolved.get(k)
            )
            raise UserError(
                f"{out} was written with a different bench config (`{key}`: {existing.get(key)!r} there, "
                f"{resolved.get(key)!r} now); resume with the same options or choose another --out."
            )
    elif out.exists() and any(out.iterdir()):
        raise UserError(f"{out} exists and is not an sdx bench folder; choose another --out.")
    units, specs, missing = plan(config)
    write_json_atomic(bench_json, resolved)

    stores: dict[str, RunStore] = {}
    for hand in sorted({u.hand for u in units}):
        _, hand_provenance = resolve_hand(hand)
        methods = sorted({u.method for u in units if u.hand == hand})
        provenance = {"hand": hand_provenance, "methods": {}}
        for m in methods:
            base = next(
                (t.variants[m]["base"] for t in builtin_tables().values() if m in t.variants), m
            )
            provenance["methods"][m] = find_record("sdx.generators", base).provenance
        stores[hand] = RunStore.open(
            out / hand,
            {"bench": resolved, "hand": hand, "methods": methods},
            provenance,
            resume=True,
        )
    spec_of = {m: s for table_specs in specs.values() for m, s in table_specs.items()}

    def pending(unit: Unit) -> int:
        return sum(not stores[unit.hand].has_result(unit.method, o) for o in unit.object_ids)

    left = {u: n for u in units if (n := pending(u))}
    todo = list(left)
    failed: dict[tuple[str, str], str] = {}
    total = sum(len(u.object_ids) for u in units)
    bar = tqdm(
        total=total,
        initial=total - sum(left.values()),
        desc="bench",
        unit="object",
        file=progress,
        disable=progress is None,
        dynamic_ncols=True,
    )
    stage_bars = _stage_bars(left, progress)

    def settle(unit: Unit, error: UserError | None) -> None:
        # A method that cannot run (a missing checkpoint, a hand without keypoints) fails its
        # own rows with the reason; the other methods and every finished unit are kept.
        if error is not None:
            failed.setdefault((unit.hand, unit.method), str(error))
        bar.update(left[unit])

    def skip(unit: Unit) -> None:
        # A unit of a method that already failed is not run: its stages leave the bars' totals.
        for stage in ("synthesis", *unit.stages):
            stage_bars[stage].total -= left[unit] if stage != "synthesis" else len(unit.object_ids)
            stage_bars[stage].refresh()
        bar.update(left[unit])

    try:
        if config.workers <= 1:
            events = _StageEvents(stage_bars)
            for unit in todo:
                if (unit.hand, unit.method) in failed:
                    skip(unit)
                    continue
                bar.set_postfix_str(f"{unit.hand}/{unit.method}/{_span(unit)}")
                try:
                    run_unit(
                        unit, spec_of[unit.method], config, str(stores[unit.hand].root), events
                    )
                    settle(unit, None)
                except UserError as error:
                    settle(unit, error)
        else:
            with (
                multiprocessing.Manager() as manager,
                ProcessPoolExecutor(max_workers=config.workers, mp_context=_spawn()) as pool,
            ):
                queue = manager.Queue()
                follower = threading.Thread(target=_follow, args=(queue, stage_bars), daemon=True)
                follower.start()
                futures = {
                    pool.submit(
                        run_unit, u, spec_of[u.method], config, str(stores[u.hand].root), queue
                    ): u
                    for u in todo
                }
                for future in as_completed(futures):
                    unit = futures[future]
                    try:
                        future.result()
                        bar.set_postfix_str(f"done {unit.hand}/{unit.method}/{_span(unit)}")
                        settle(unit, None)
                    except UserError as error:
                        settle(unit, error)
                queue.put(None)
                follower.join()
    finally:
        for stage_bar in stage_bars.values():
            stage_bar.close()
        bar.close()
    for (hand, method), reason in failed.items():
        for name in missing:
            if method in specs[name]:
                missing[name][method] = f"failed: {reason}"
        if progress is not None:
            print(f"sdx: {method} on {hand} could not run: {reason}", file=progress)

    tables = build_tables(config, stores, specs, missing)
    for table in tables:
        table.write(out / "tables")
    write_plots(stores, out / "plots", config)
    return tables


def _spawn():
    return multiprocessing.get_context("spawn")


def _span(unit: Unit) -> str:
    ids = unit.object_ids
    return ids[0] if len(ids) == 1 else f"{ids[0]}..{ids[-1]} ({len(ids)} objects)"


def _stage_bars(left: dict[Unit, int], progress: TextIO | None) -> dict:
    """One progress bar (with its own rate and ETA) per stage, over the objects that need it
    (`left`: the objects each unit still has to do; synthesis redoes a unit's whole batch)."""
    from tqdm import tqdm

    def total(name: str) -> int:
        if name == "synthesis":
            return sum(len(u.object_ids) for u in left)
        return sum(n for u, n in left.items() if name in u.stages)

    names = ["synthesis", *(s for s in STAGES if any(s in u.stages for u in left))]
    return {
        name: tqdm(
            total=total(name),
            desc=f"  {name}",
            unit="object",
            file=progress,
            disable=progress is None,
            dynamic_ncols=True,
            position=i + 1,
            leave=False,
        )
        for i, name in enumerate(names)
    }


class _StageEvents:
    """The in-process stand-in for the workers' queue: a finished stage moves its bar."""

    def __init__(self, bars: dict):
        self.bars = bars

    def put(self, stage: str) -> None:
        self.bars[stage].update()


def _follow(queue, bars: dict) -> None:
    """Move the stage bars as the workers report finished stages, until None arrives (or the
    queue's manager is gone, when the run was interrupted)."""
    try:
        while (stage := queue.get()) is not None:
            bars[stage].update()
    except (EOFError, OSError):
        pass


def build_tables(config: BenchConfig, stores, specs, missing) -> list:
    from sdx.metrics.wrenches import DEFAULT_FRICTION

    tables = []
    all_specs = builtin_tables()
    for name in config.tables:
        table = all_specs[name]
        results: dict[str, list] = {}
        if table.kind == "per_hand":
            for hand in table.rows:
                store = stores.get(hand)
                if store and table.method in specs[name]:
                    results[hand] = [
                        store.read_result(table.method, o) for _, o in store.results(table.method)
                    ]
            rows_missing = {
                h: missing[name].get(table.method, "not run")
                for h in table.rows
                if h not in results
            }
        else:
            store = stores.get(table.hand or config.hand)
            for method in specs[name]:
                if store is not None and not missing[name].get(method, "").startswith("failed"):
                    results[method] = [
                        store.read_result(method, o) for _, o in store.results(method)
                    ]
            rows_missing = missing[name]
        context = {
            "hand": table.hand or config.hand,
            "friction": DEFAULT_FRICTION,
            "candidates": config.candidates,
            "objects": f"{config.limit or 'all'} of {config.objects}",
            "seed": config.seed,
            "bench_sim": config.bench_sim,
            "lift_sim": config.sim,
            "method": table.method,
        }
        tables.append(build_table(table, results, context, specs[name], rows_missing))
    return tables


def default_workers() -> int:
    return max(1, min(2, os.cpu_count() or 1))
