"""MultiDex export / import round trip, split files and bad input."""

from __future__ import annotations

import json

import numpy as np
import torch

from sdx.cli import main
from sdx.store import RunStore


def test_export_then_import_recovers_the_grasps(run_folder, tmp_path, capsys):
    run, meshes = run_folder
    out = tmp_path / "multidex"
    assert (
        main(
            [
                "export",
                str(run),
                "--format",
                "multidex",
                str(out),
                "--select",
                "all",
                "--objects",
                str(meshes),
            ]
        )
        == 0
    )
    samples = sorted((out / "hands" / "allegro").glob("*/samples/*.npz"))
    assert len(samples) == 9
    with np.load(samples[0]) as sample:
        assert sample["q_global"].shape == (6,) and sample["q_joint"].shape == (16,)
        assert (
            sample["verts"].shape == sample["normals"].shape
            and sample["contact_map"].shape == sample["verts"].shape[:1]
        )
        assert 0 < sample["contact_map"].min() and sample["contact_map"].max() <= 1
    train = json.loads((out / "train_objects.json").read_text())
    test = json.loads((out / "test_objects.json").read_text())
    assert sorted(train + test) == sorted(p.name for p in (out / "hands" / "allegro").iterdir())
    assert set(train).isdisjoint(test) and len(test) == 1

    assert (
        main(
            [
                "import",
                "multidex",
                str(out),
                "--hand",
                "allegro",
                "--out",
                str(tmp_path / "imported"),
                "--objects",
                str(meshes),
            ]
        )
        == 0
    )
    original, imported = RunStore(run), RunStore(tmp_path / "imported")
    for _, object_id in original.results():
        a = original.read_result("hull_only", object_id)
        b = imported.read_result("imported", object_id)
        assert torch.allclose(a.grasp_joints.double(), b.grasp_joints.double(), atol=1e-6)
        assert torch.allclose(a.grasp_wrist.double(), b.grasp_wrist.double(), atol=1e-5)


def test_export_needs_admission_records_by_default(run_folder, tmp_path, capsys):
    run, meshes = run_folder
    assert main(["export", str(run), str(tmp_path / "x"), "--objects", str(meshes)]) == 2
    assert "has no `admitted` records; run `sdx admit` first" in capsys.readouterr().err


def test_import_of_a_folder_without_the_layout(tmp_path, capsys):
    assert (
        main(
            ["import", "multidex", str(tmp_path), "--hand", "allegro", "--out", str(tmp_path / "r")]
        )
        == 2
    )
    assert "hands/<HandName>/<object>/samples/" in capsys.readouterr().err
