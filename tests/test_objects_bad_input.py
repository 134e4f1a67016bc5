"""Bad meshes are reported with their path and reason; sets with bad members load the rest."""

from __future__ import annotations

import argparse

import numpy as np
import pytest
import trimesh

from sdx.cli import objects as objects_cli
from sdx.objects import MeshRejected, load_object_set
from sdx.objects.grasp_object import normalize_source
from sdx.objects.meshes import make_watertight, read_mesh


def _obj(path, vertices, faces):
    lines = [f"v {x} {y} {z}" for x, y, z in vertices] + [
        f"f {a + 1} {b + 1} {c + 1}" for a, b, c in faces
    ]
    path.write_text("\n".join(lines) + "\n")
    return path


def _rejected(path, match, scale=None):
    with pytest.raises(MeshRejected, match=match) as caught:
        mesh = read_mesh(path)
        normalized = normalize_source(mesh, str(path), scale)
        make_watertight(normalized.mesh, str(path))
    assert caught.value.path == str(path)
    assert str(path) in str(caught.value)
    return caught.value


def test_empty_mesh(tmp_path):
    path = tmp_path / "empty.obj"
    path.write_text("# nothing here\n")
    _rejected(path, "empty mesh|holds no triangles")


def test_nan_and_inf_vertices(tmp_path):
    box = trimesh.creation.box(extents=(0.05, 0.05, 0.05))
    vertices = np.array(box.vertices)
    vertices[2] = [np.nan, 0.0, 0.0]
    vertices[5] = [0.0, np.inf, 0.0]
    _rejected(_obj(tmp_path / "nan.obj", vertices, box.faces), "2 vertices are NaN or infinite")


def test_zero_volume_mesh(tmp_path):
    # A flat square: closing its outline leaves a double-sided sheet with no inside.
    square = [[0, 0, 0], [0.05, 0, 0], [0.05, 0.05, 0], [0, 0.05, 0]]
    _rejected(_obj(tmp_path / "flat.obj", square, [[0, 1, 2], [0, 2, 3]]), "zero-volume")


def test_non_manifold_mesh_that_cannot_be_repaired(tmp_path):
    # Five fins sharing one edge: every face is on an edge with more than two faces.
    vertices = [[0, 0, 0], [0, 0, 0.05]]
    faces = []
    for k in range(5):
        angle = 2 * np.pi * k / 5
        vertices.append([0.04 * np.cos(angle), 0.04 * np.sin(angle), 0.025])
        faces.append([0, 1, len(vertices) - 1])
    _rejected(
        _obj(tmp_path / "fins.obj", vertices, faces), "non-manifold mesh that cannot be repaired"
    )


def test_large_hole_is_not_guessed(tmp_path):
    tube = trimesh.creation.annulus(r_min=0.02, r_max=0.025, height=0.05, sections=96)
    keep = tube.face_normals[:, 2] < 0.9  # drop the top ring: a hole of 192 edges
    tube.update_faces(keep)
    path = tmp_path / "open_tube.stl"
    tube.export(path)
    _rejected(path, "hole of .* edges is too large")


def test_unreadable_and_unsupported_files(tmp_path):
    garbage = tmp_path / "garbage.stl"
    garbage.write_bytes(b"\x00\x01 this is not a mesh" * 7)
    _rejected(garbage, "unreadable mesh file|empty mesh|holds no triangles")
    text = tmp_path / "notes.txt"
    text.write_text("hello")
    _rejected(text, "unsupported file type '.txt'")
    _rejected(tmp_path / "missing.obj", "no such file")


def test_five_metre_object(tmp_path):
    path = tmp_path / "house.stl"
    trimesh.creation.box(extents=(5.0, 3.0, 2.5)).export(path)
    _rejected(path, "not a hand-graspable object in metres")
    _rejected(path, "not a hand-graspable object", scale=1.0)


def test_millimetre_file_is_detected_and_scaled(tmp_path):
    path = tmp_path / "mug_mm.stl"
    trimesh.creation.box(extents=(80.0, 60.0, 100.0)).export(path)
    normalized = normalize_source(read_mesh(path), str(path), None)
    assert normalized.scale == pytest.approx(1e-3)
    assert np.allclose(normalized.mesh.extents, [0.08, 0.06, 0.1])
    assert "millimetres" in normalized.note and str(path) in normalized.note


def test_set_with_bad_members_loads_the_good_ones(tmp_path, monkeypatch):
    monkeypatch.setenv("SDX_CACHE", str(tmp_path / "cache"))
    folder = tmp_path / "objects"
    folder.mkdir()
    trimesh.creation.box(extents=(0.04, 0.03, 0.02)).export(folder / "good_block.stl")
    (folder / "broken.obj").write_text("# empty\n")
    trimesh.creation.box(extents=(5.0, 3.0, 2.5)).export(folder / "house.stl")
    objects = load_object_set(folder)
    log = []
    prepared = list(objects.objects(log=log.append))
    assert [obj.id for obj in prepared] == ["good_block"]
    skipped = dict(objects.skipped)
    assert set(skipped) == {str(folder / "broken.obj"), str(folder / "house.stl")}
    summary = objects.skip_summary()
    assert "2 of 3 objects" in summary and "house.stl" in summary and "broken.obj" in summary
    assert any("house.stl" in line for line in log)


def _run_check(path, capsys):
    parser = argparse.ArgumentParser()
    objects_cli.add_parser(parser.add_subparsers())
    args = parser.parse_args(["objects", "check", str(path)])
    status = args.func(args)
    return status, capsys.readouterr().out


def test_check_command_explains_one_file(tmp_path, capsys):
    good = tmp_path / "block.stl"
    trimesh.creation.box(extents=(0.04, 0.03, 0.02)).export(good)
    status, out = _run_check(good, capsys)
    assert status == 0 and out.startswith("ok") and "40 x 30 x 20 mm" in out
    bad = tmp_path / "house.stl"
    trimesh.creation.box(extents=(5.0, 3.0, 2.5)).export(bad)
    status, out = _run_check(bad, capsys)
    assert status == 1 and out.startswith("rejected") and "house.stl" in out
    assert "not a hand-graspable object" in out
