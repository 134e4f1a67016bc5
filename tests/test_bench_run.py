"""`sdx bench` end to end on a tiny folder: tables and plots written, stage progress shown, the same
results with one or two workers and after a kill and --resume, a mismatched folder refused."""

from __future__ import annotations

import io

import numpy as np
import pytest
import trimesh

from sdx.bench.runner import BenchConfig, run_bench
from sdx.errors import UserError
from sdx.store import RunStore


@pytest.fixture(scope="module")
def boxes(tmp_path_factory):
    folder = tmp_path_factory.mktemp("boxes")
    for i, size in enumerate((0.05, 0.06, 0.07)):
        trimesh.creation.box(extents=(size, 0.04, 0.06)).export(folder / f"box_{i}.stl")
    return folder


def config(boxes, workers: int, candidates: int = 2, batch_candidates: int = 256) -> BenchConfig:
    # retarget_only: the fastest row (no refinement); the ablation table needs metrics and
    # human-likeness only, so no simulator runs.
    return BenchConfig(
        hand="xhand",
        tables=("ablation",),
        scale="quick",
        objects=str(boxes),
        limit=None,
        candidates=candidates,
        methods=("retarget_only",),
        sim="sapien",
        bench_sim="mujoco",
        seed=3,
        workers=workers,
        batch_candidates=batch_candidates,
    )


def results(out):
    store = RunStore(out / "xhand")
    return {
        key: {k: v for k, v in store.read_result(*key).to_arrays().items() if k != "header"}
        for key in store.results()
    }


def test_bench_runs_resumes_and_refuses(tmp_path, boxes, monkeypatch):
    progress = io.StringIO()
    # Two workers on one object per unit; then one worker on all three objects in one batch,
    # killed between objects and resumed: the same results (each object has its own stream).
    tables = run_bench(
        config(boxes, workers=2, batch_candidates=2), tmp_path / "two", progress=progress
    )
    expected = results(tmp_path / "two")
    assert len(expected) == 3 and [t.spec.name for t in tables] == ["ablation"]
    for suffix in ("md", "csv", "json", "tex"):
        assert (tmp_path / "two" / "tables" / f"ablation.{suffix}").is_file()
    assert "synthesis" in progress.getvalue() and "human_likeness" in progress.getvalue()

    real = RunStore.write_result
    kill_after = int(np.random.default_rng().integers(1, 3))  # a random point between units
    calls = {"n": 0}

    def dying_write(self, batch):
        if calls["n"] == kill_after:
            raise KeyboardInterrupt
        calls["n"] += 1
        return real(self, batch)

    monkeypatch.setattr(RunStore, "write_result", dying_write)
    with pytest.raises(KeyboardInterrupt):
        run_bench(config(boxes, workers=1), tmp_path / "one")
    monkeypatch.setattr(RunStore, "write_result", real)
    assert len(results(tmp_path / "one")) == kill_after
    run_bench(config(boxes, workers=1), tmp_path / "one", resume=True)
    resumed = results(tmp_path / "one")
    assert resumed.keys() == expected.keys()  # nothing lost, nothing twice
    for key, arrays in expected.items():
        for name, value in arrays.items():
            np.testing.assert_array_equal(resumed[key][name], value, err_msg=f"{key} {name}")

    with pytest.raises(UserError, match=r"different bench config \(`candidates`: 2 there, 3 now\)"):
        run_bench(config(boxes, workers=1, candidates=3), tmp_path / "one", resume=True)
    with pytest.raises(UserError, match="pass --resume"):
        run_bench(config(boxes, workers=1), tmp_path / "one")
