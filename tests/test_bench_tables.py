"""Table rendering from fixed records: values, paper columns kept apart, every output format."""

from __future__ import annotations

import csv
import io
import json

import numpy as np
import pytest
import torch

from sdx.bench.tables import build_table, builtin_tables, funnel_values, load_table_spec
from sdx.errors import ConfigError
from sdx.grasp import GraspBatch


def batch(method: str, object_id: str, **records) -> GraspBatch:
    n = len(next(iter(records.values())))
    eye = torch.eye(4).repeat(n, 1, 1)
    joints = torch.arange(n * 2, dtype=torch.float32).reshape(n, 2) / 10
    b = GraspBatch(
        "xhand",
        object_id,
        method,
        ("j0", "j1"),
        eye,
        joints,
        eye,
        joints,
        joints,
        meta={"time_total_s": 2.0 * n},
    )
    for key, values in records.items():
        b.set_record(key, np.asarray(values))
    return b


def test_builtin_table_specs_load():
    tables = builtin_tables()
    assert {"main", "ablation", "funnel", "shadow-seed", "multidex"} <= set(tables)
    assert tables["shadow-seed"].variants == {
        "bodex_human_seed": {"base": "bodex", "seeder": "human_prior"}
    }


def test_main_table_values_and_paper_columns():
    spec = builtin_tables()["main"]
    results = {
        "bodex": [
            batch(
                "bodex",
                "a",
                penetration_mm=[1.0, 3.0],
                fc_success=[True, False],
                bench_success=[True, True],
                admitted=[False, False],
            ),
            batch(
                "bodex",
                "b",
                penetration_mm=[2.0, 2.0],
                fc_success=[True, True],
                bench_success=[False, False],
                admitted=[True, False],
            ),
        ]
    }
    table = build_table(
        spec,
        results,
        {
            "hand": "xhand",
            "friction": 0.5,
            "candidates": 2,
            "objects": 2,
            "seed": 0,
            "bench_sim": "mujoco",
            "lift_sim": "sapien",
        },
        missing={"ultradexgrasp": "not implemented"},
    )
    row = {r[0]: r for r in table.rows}
    h = table.headers
    bodex = dict(zip(h, row["bodex"], strict=True))
    # Rates carry their Wilson 95 % interval over the candidates (here 4).
    assert bodex["Pen. mm"] == "2.00" and bodex["FC"] == "75.0% [30–95]"
    assert bodex["Bench success"] == "50.0% [15–85]"
    assert bodex["IK/lift"] == "25.0% [5–70]" and bodex["Objects solved"] == "50.0%"
    # Paper values stay in their own labelled columns.
    assert bodex["Pen. mm (paper)"] == "1.40" and bodex["IK/lift (paper)"] == "45.7%"
    assert dict(zip(h, row["ultradexgrasp"], strict=True))["FC"] == "not implemented"
    assert dict(zip(h, row["dexgraspnet"], strict=True))["FC"] == "not run"
    assert "{" not in table.caption and "mu = 0.5" in table.caption and "SynManDex" in table.caption


def test_every_format_carries_the_same_cells(tmp_path):
    spec = builtin_tables()["ablation"]
    results = {
        "optimization_only": [
            batch(
                "optimization_only",
                "a",
                penetration_mm=[0.5, 1.5],
                contact_success=[1, 0],
                fc_success=[1, 1],
                human_likeness=[2.0, 3.0],
            )
        ]
    }
    table = build_table(spec, results, {"hand": "xhand", "candidates": 2, "objects": 1, "seed": 0})
    paths = table.write(tmp_path)
    assert sorted(p.suffix for p in paths) == [".csv", ".json", ".md", ".tex"]
    rows = list(csv.reader(io.StringIO((tmp_path / "ablation.csv").read_text())))
    assert rows[0] == table.headers
    parsed = json.loads((tmp_path / "ablation.json").read_text())
    cells = ["1.00", "50.0% [9–91]", "100.0% [34–100]", "2.50"]
    row = next(r for r in parsed["rows"] if r[0] == "Optimization-only")
    assert row[1:5] == cells
    assert f"| Optimization-only | {' | '.join(cells)} |" in (tmp_path / "ablation.md").read_text()
    tex = (tmp_path / "ablation.tex").read_text()
    assert "\\begin{tabular}" in tex and "50.0\\% [9–91]" in tex


def test_funnel_counts_among_grounded():
    values = funnel_values(
        [batch("m", "a", fc_success=[1, 1, 1, 0], a_ik=[1, 1, 0, 1], admitted=[1, 0, 0, 0])]
    )
    assert values["grounded"] == 0.75 and values["grounded_count"] == 3
    assert values["ik_valid_count"] == 2 and values["ik_valid"] == pytest.approx(2 / 3)
    assert values["lift_admitted_count"] == 1 and values["lift_admitted"] == pytest.approx(1 / 3)
    table = build_table(
        builtin_tables()["funnel"],
        {
            "synmandex": [
                batch(
                    "synmandex",
                    "a",
                    fc_success=[1, 1, 1, 0],
                    a_ik=[1, 1, 0, 1],
                    admitted=[1, 0, 0, 0],
                )
            ]
        },
        {},
    )
    synmandex = dict(zip(table.headers, table.rows[0], strict=True))
    assert synmandex["IK-valid"] == "2 (66.7%)" and synmandex["IK-valid (paper)"] == "82.3%"


def test_a_bad_table_spec_names_the_key(tmp_path):
    path = tmp_path / "bad.yaml"
    path.write_text("name: bad\nmethods: [a]\ncolumns:\n  - {key: x, header: X, stat: mode}\n")
    with pytest.raises(ConfigError, match=r"`columns\[0\]\.stat` is 'mode'"):
        load_table_spec(path)


def test_per_hand_rows_are_named_by_hand_and_paper_values_stay_apart():
    spec = builtin_tables()["multidex"]
    shadow = batch("bodex", "a", multidex_success=[True, False])
    table = build_table(
        spec, {"shadow": [shadow]}, {"candidates": 2, "objects": 1, "method": "bodex"}
    )
    row = dict(zip(table.headers, next(r for r in table.rows if r[0] == "shadow"), strict=True))
    assert row["Success"] == "50.0% [9–91]" and row["Success (paper)"] == "77.2%"
    assert "GenDexGrasp" in table.caption and not any(
        "GenDexGrasp" in str(r[0]) for r in table.rows
    )


def test_wilson_interval_matches_the_formula():
    from sdx.bench.tables import Rate

    low, high = Rate(8, 10).wilson()
    assert abs(low - 0.4901625) < 1e-6 and abs(high - 0.9433178) < 1e-6
    assert Rate(0, 20).wilson()[0] == 0.0 and Rate(20, 20).wilson()[1] == 1.0


def test_a_median_column_skips_what_was_not_simulated():
    from sdx.bench.tables import Column, column_value

    class Result:
        def __init__(self, values):
            self.records = {"push": np.array(values)}

    column = Column("push", "Push", "median", "{:.1f}")
    assert column_value(column, [Result([1.0, np.nan, 3.0]), Result([10.0])]) == 3.0
    assert column_value(column, [Result([np.nan])]) is None
