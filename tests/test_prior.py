"""The diffusion prior: state coding, L_diff training, deterministic DDIM sampling, checkpoints, CLI."""

from __future__ import annotations

import json

import numpy as np
import pytest
import torch
import trimesh

from sdx.cli import main
from sdx.human import HumanHand, PriorModel, load_default_prior
from sdx.human.prior import DEFAULT_CHECKPOINT, PriorConfig, TrainConfig
from sdx.human.training import PregraspSet, synthetic_set, train_prior

TINY = PriorConfig(
    num_points=64, point_widths=(16, 32), object_feature=16, hidden=32, blocks=1, sample_steps=8
)


@pytest.fixture(scope="module")
def objects(tmp_path_factory):
    from sdx.objects import ObjectEntry, PrepareConfig, SDFGridConfig

    config = PrepareConfig(
        surface_samples=1024, sdf=SDFGridConfig(coarse_spacing=0.006, refine_factors=(2,))
    )
    meshes = {
        "test-can": ("can", trimesh.creation.cylinder(radius=0.03, height=0.11)),
        "test-ball": ("ball", trimesh.creation.icosphere(subdivisions=2, radius=0.035)),
    }
    with pytest.MonkeyPatch.context() as patch:
        patch.setenv("SDX_CACHE", str(tmp_path_factory.mktemp("cache")))
        yield [
            ObjectEntry(
                id=i, cls=c, source="test", license="test", reader=lambda m=m: (m, {})
            ).load(config)
            for i, (c, m) in meshes.items()
        ]


@pytest.fixture(scope="module")
def data(objects) -> PregraspSet:
    return synthetic_set(objects, per_object=6, seed=0)


@pytest.fixture(scope="module")
def trained(data):
    losses = []
    model, report = train_prior(
        data,
        TINY,
        TrainConfig(steps=120, objects_per_batch=2, grasps_per_object=8, threads=1),
        progress=lambda step, loss: losses.append(loss),
        card={"data": {"source": data.source}},
    )
    return model, report, losses


def test_state_round_trip(data, trained):
    model = trained[0]
    wrist, angles = model.decode(model.encode(data.wrist, data.angles))
    assert torch.allclose(wrist, data.wrist, atol=1e-5)
    assert torch.allclose(angles, data.angles, atol=1e-5)


def test_training_lowers_the_diffusion_loss(trained):
    _, report, losses = trained
    assert report.steps == 120 and report.objects == 2
    assert losses[-1] < 0.8 * losses[0]  # running mean of L_diff at step 100 vs step 0


def test_sampling_is_deterministic_and_human(objects, trained):
    model = trained[0]
    obj = objects[0]
    a, b = model.sample(obj, 5, seed=7), model.sample(obj, 5, seed=7)
    assert torch.equal(a.wrist, b.wrist) and torch.equal(a.angles, b.angles)
    c = model.sample(obj, 5, seed=8)
    assert not torch.allclose(a.wrist, c.wrist)
    assert (
        a.wrist.shape == (5, 4, 4)
        and a.keypoints.shape == (5, 21, 3)
        and a.approach.shape == (5, 3)
    )
    assert a.source == "synthetic" and a.object_id == obj.id
    hand = HumanHand()
    assert bool(((a.angles >= hand.lower - 1e-6) & (a.angles <= hand.upper + 1e-6)).all())
    assert torch.allclose(hand.keypoints(a.wrist, a.angles), a.keypoints, atol=1e-5)
    rotation = a.wrist[:, :3, :3]
    assert torch.allclose(
        rotation.transpose(1, 2) @ rotation, torch.eye(3).expand(5, 3, 3), atol=1e-5
    )


def test_checkpoint_round_trip(tmp_path, objects, trained):
    model = trained[0]
    path = model.save(tmp_path / "prior.pt", half=False)
    again = PriorModel.load(path)
    assert torch.equal(
        again.sample(objects[1], 4, seed=1).wrist, model.sample(objects[1], 4, seed=1).wrist
    )
    card = json.loads(path.with_suffix(".json").read_text())
    assert card["checkpoint"]["bytes"] == path.stat().st_size
    half = PriorModel.load(model.save(tmp_path / "half.pt"))
    assert torch.allclose(
        half.sample(objects[1], 4, seed=1).wrist,
        again.sample(objects[1], 4, seed=1).wrist,
        atol=0.02,
    )


def test_shipped_checkpoint_has_its_card_and_samples(objects):
    card = json.loads(DEFAULT_CHECKPOINT.with_suffix(".json").read_text())
    assert card["data"]["source"] == "synthetic"
    assert card["command"].startswith("sdx prior train")
    assert card["checkpoint"]["bytes"] == DEFAULT_CHECKPOINT.stat().st_size < 5_000_000
    assert set(card["evaluation"]["summary"]) == {"seen", "held_out"}
    seeds = load_default_prior().sample(objects[0], 3, seed=0)
    assert seeds.keypoints.shape == (3, 21, 3) and seeds.source == "synthetic"


def test_cli_trains_and_samples(tmp_path, objects, data, capsys, monkeypatch):
    monkeypatch.setenv("SDX_CACHE", str(tmp_path / "cache"))
    data_path = data.save(tmp_path / "data.npz")
    assert PregraspSet.load(data_path).digest() == data.digest()
    ckpt = tmp_path / "tiny.pt"
    assert (
        main(
            [
                "prior",
                "train",
                "--data",
                str(data_path),
                "--steps",
                "3",
                "--threads",
                "1",
                "--out",
                str(ckpt),
            ]
        )
        == 0
    )
    folder = tmp_path / "meshes"
    folder.mkdir()
    trimesh.creation.cylinder(radius=0.03, height=0.1).export(folder / "bottle.obj")
    out = tmp_path / "seeds.npz"
    argv = [
        "prior",
        "sample",
        "--objects",
        str(folder),
        "--n",
        "3",
        "--seed",
        "2",
        "--checkpoint",
        str(ckpt),
        "--out",
        str(out),
    ]
    assert main(argv) == 0
    with np.load(out) as seeds:
        assert seeds["keypoints"].shape == (3, 21, 3) and seeds["wrist"].shape == (3, 4, 4)
        assert str(seeds["source"]) == "synthetic" and len(set(seeds["object_ids"])) == 1
    capsys.readouterr()
    assert main(["prior", "train", "--data", "mocap:/nowhere", "--out", str(ckpt)]) == 2
    assert "synthetic[:SET], grab:DIR, contactpose:DIR or FILE.npz" in capsys.readouterr().err
    assert main(["prior", "sample", "--objects", str(folder), "--n", "0", "--out", str(out)]) == 2
