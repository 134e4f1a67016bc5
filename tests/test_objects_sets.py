"""The built-in sets, the parametric families, folder layouts and a prepared object's fields."""

from __future__ import annotations

import numpy as np
import pytest
import torch
import trimesh

from sdx.errors import UserError
from sdx.objects import CLASS_COUNTS, DEFAULT_DENSITY, catalog, families, load_object_set
from sdx.objects.grasp_object import content_hash

PAPER_CLASSES = ("camera", "flute", "bottle", "teapot", "phone", "vase", "apple", "spray_bottle")


@pytest.fixture(scope="module")
def prepared_phone(tmp_path_factory):
    with pytest.MonkeyPatch.context() as patch:
        patch.setenv("SDX_CACHE", str(tmp_path_factory.mktemp("cache")))
        yield load_object_set("sdx-312")["gen-phone-00"].load()


def test_sdx_312_has_312_objects_in_25_classes():
    objects = load_object_set("sdx-312")
    assert len(objects) == 312
    assert objects.class_counts() == CLASS_COUNTS
    assert len(CLASS_COUNTS) == 25 and sum(CLASS_COUNTS.values()) == 312
    ids = [entry.id for entry in objects]
    assert len(set(ids)) == 312
    assert sum(entry.source.startswith("ycb:") for entry in objects) == 78
    assert set(PAPER_CLASSES) <= set(CLASS_COUNTS)


def test_sdx_25_is_one_object_per_class_preferring_scans():
    objects = load_object_set("sdx-25")
    assert sorted(objects.class_counts()) == sorted(CLASS_COUNTS)
    assert set(objects.class_counts().values()) == {1}
    assert objects["ycb-013_apple"].cls == "apple"
    assert objects["gen-camera-00"].cls == "camera"


def test_listing_reads_no_mesh(monkeypatch):
    def refuse(*args):
        raise AssertionError("listing read a mesh")

    monkeypatch.setattr(catalog, "_read_ycb", refuse)
    monkeypatch.setattr(catalog, "_read_generated", refuse)
    objects = load_object_set("sdx-312")
    assert [entry.cls for entry in objects][:1] == ["apple"]


def test_unknown_set_and_object_names_suggest_the_closest():
    with pytest.raises(UserError, match="did you mean 'sdx-312'"):
        load_object_set("sdx-321")
    with pytest.raises(UserError, match="did you mean 'ycb-013_apple'"):
        load_object_set("sdx-25")["ycb-013_aple"]


def test_every_family_builds_a_closed_solid_of_hand_size():
    for cls in CLASS_COUNTS:
        for variant in range(2):
            rng = np.random.default_rng(variant)
            solid, params = families.build(cls, rng, variant)
            mesh = families.to_trimesh(solid)
            mesh.merge_vertices()
            assert mesh.is_watertight and mesh.volume > 0, cls
            assert 0.01 < max(mesh.extents) < 0.8, (cls, mesh.extents)
            assert params, cls


def test_generated_objects_are_deterministic_and_varied():
    first = catalog._read_generated("mug", 3, "gen-mug-03")[0]
    again = catalog._read_generated("mug", 3, "gen-mug-03")[0]
    other = catalog._read_generated("mug", 4, "gen-mug-04")[0]
    assert content_hash(first) == content_hash(again)
    assert not np.allclose(first.extents, other.extents)
    # The handles vary by kind across a class.
    shapes = {catalog._read_generated("mug", v, f"gen-mug-{v:02d}")[1]["handle"] for v in range(3)}
    assert shapes == {"ring", "d", "square"}


def test_prepared_object_fields(prepared_phone):
    phone = prepared_phone
    assert phone.id == "gen-phone-00" and phone.cls == "phone"
    assert phone.is_watertight
    # Object frame: standing on z = 0, centred in x and y.
    low, high = phone.mesh.bounds
    assert abs(low[2]) < 1e-9 and np.allclose((low[:2] + high[:2]) / 2, 0.0, atol=1e-9)
    assert phone.mass == pytest.approx(DEFAULT_DENSITY * phone.mesh.volume)
    assert len(phone.content_hash) == 64
    points, normals = phone.surface_points, phone.surface_normals
    assert points.dtype == torch.float32 and points.shape == (2048, 3)
    assert torch.allclose(normals.norm(dim=1), torch.ones(2048), atol=1e-5)
    on_surface, _ = phone.sdf(points)
    assert on_surface.abs().max() < 5e-4  # the grid SDF tolerance
    outside, _ = phone.sdf(points + 0.002 * normals)
    inside, _ = phone.sdf(points - 0.001 * normals)
    assert torch.all(outside > 0) and torch.all(inside < 0)
    assert outside.median() == pytest.approx(0.002, abs=2e-4)


def test_surface_samples_are_evenly_spread(prepared_phone):
    points = prepared_phone.surface_points.double()
    nearest = torch.cdist(points, points).fill_diagonal_(1.0).min(dim=1).values
    # Random area sampling leaves pairs almost on top of each other; thinning does not.
    area_spacing = (prepared_phone.mesh.area / len(points)) ** 0.5
    assert nearest.min() > 0.3 * area_spacing
    rng = np.random.default_rng(0)
    random_points, _ = trimesh.sample.sample_surface(prepared_phone.mesh, len(points), seed=rng)
    random_points = torch.tensor(random_points)
    random_nearest = torch.cdist(random_points, random_points).fill_diagonal_(1.0).min(1).values
    assert random_nearest.min() < nearest.min()


def test_convex_parts_are_lazy_convex_and_cached(prepared_phone, tmp_path, monkeypatch):
    monkeypatch.setenv("SDX_CACHE", str(tmp_path))
    assert not prepared_phone._convex
    parts = prepared_phone.convex_parts(threshold=0.2)
    assert parts and all(part.is_convex for part in parts)
    total = sum(part.volume for part in parts)
    assert total == pytest.approx(prepared_phone.mesh.volume, rel=0.15)
    assert prepared_phone.convex_parts(threshold=0.2) is parts
    assert prepared_phone.convex_seconds(threshold=0.2) >= 0.0
    assert list(tmp_path.glob("objects/convex/*/*.sdx"))


def _write_box(path, size=(0.04, 0.03, 0.02)):
    path.parent.mkdir(parents=True, exist_ok=True)
    trimesh.creation.box(extents=size).export(path)


def test_folder_layouts_are_recognised(tmp_path):
    dexgraspnet = tmp_path / "dgn"
    _write_box(dexgraspnet / "meshdata" / "core-mug-8570d9a8" / "coacd" / "decomposed.obj")
    _write_box(dexgraspnet / "meshdata" / "ddg-gd_banana_poisson_001" / "coacd" / "decomposed.obj")
    objects = load_object_set(dexgraspnet)
    assert objects.layout == "dexgraspnet"
    assert {(e.id, e.cls) for e in objects} == {
        ("core-mug-8570d9a8", "mug"),
        ("ddg-gd_banana_poisson_001", "unknown"),
    }

    ycb = tmp_path / "ycb"
    _write_box(ycb / "013_apple" / "google_16k" / "textured.obj")
    _write_box(ycb / "099_thing" / "google_16k" / "textured.obj")
    objects = load_object_set(ycb)
    assert objects.layout == "ycb"
    assert {(e.id, e.cls) for e in objects} == {("013_apple", "apple"), ("099_thing", "thing")}

    multidex = tmp_path / "multidex"
    _write_box(multidex / "contactdb" / "alarm_clock" / "alarm_clock.stl")
    _write_box(multidex / "ycb" / "banana" / "banana.stl")
    objects = load_object_set(multidex)
    assert objects.layout == "multidex"
    assert {e.id for e in objects} == {"contactdb+alarm_clock", "ycb+banana"}

    plain = tmp_path / "plain"
    _write_box(plain / "mugs" / "mug_01.ply")
    _write_box(plain / "camera.glb")
    objects = load_object_set(plain)
    assert objects.layout == "folder"
    assert {(e.id, e.cls) for e in objects} == {("mugs+mug_01", "mugs"), ("camera", "camera")}
    assert all(entry.inspect()[1].is_watertight for entry in objects)


def _cli(argv, capsys):
    import argparse

    from sdx.cli import objects as objects_cli

    parser = argparse.ArgumentParser()
    objects_cli.add_parser(parser.add_subparsers())
    args = parser.parse_args(["objects", *argv])
    status = args.func(args)
    return status, capsys.readouterr().out


def test_cli_list_and_show(capsys, tmp_path, monkeypatch):
    import json

    status, out = _cli(["list", "sdx-312", "--json"], capsys)
    listing = json.loads(out)
    assert status == 0 and len(listing["objects"]) == 312 and len(listing["classes"]) == 25
    status, out = _cli(["list", "sdx-312"], capsys)
    assert "312 objects in 25 classes" in out
    monkeypatch.setenv("SDX_CACHE", str(tmp_path))
    status, out = _cli(["show", "gen-block-01", "--json"], capsys)
    shown = json.loads(out)
    assert status == 0 and shown["class"] == "block" and shown["watertight"] is True
    assert len(shown["content_hash"]) == 64 and shown["mass_g"] > 0
    assert len(shown["dimensions_mm"]) == 3
    status, out = _cli(["show", "gen-block-01"], capsys)
    for label in ("dimensions", "mass", "watertight", "content hash"):
        assert label in out


def test_sets_are_the_same_on_every_machine():
    """Golden sizes recorded when sdx-312 was made: a change means the meshes changed."""
    golden = {
        ("mug", 3): ([0.097037, 0.080137, 0.085954], 1.15630e-4, 7866),
        ("camera", 1): ([0.120947, 0.145270, 0.116361], 8.92221e-4, 840),
    }
    for (cls, variant), (extents, volume, faces) in golden.items():
        mesh, _ = catalog._read_generated(cls, variant, f"gen-{cls}-{variant:02d}")
        mesh.merge_vertices()
        assert np.allclose(mesh.extents, extents, atol=2e-6), cls
        assert mesh.volume == pytest.approx(volume, rel=1e-4) and len(mesh.faces) == faces
    scan, _ = catalog._read_ycb("013_apple")
    assert content_hash(scan) == "e5574c6113575bf4bdfe8c6e3fc1b2a3359d85bbb1ba571bf96b8f4efb4aec03"
