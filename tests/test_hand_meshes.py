"""Hands whose URDF gives links mesh collisions, as vendors write them (`sdx.hands.meshes`).

The fixture is a two-finger hand built here: a box palm (STL), box proximal links (OBJ) and
capsule fingertips (STL), the distal joints following the proximal ones through URDF <mimic>.
Its twin has the same links as URDF primitives, so the mesh model can be checked against
analytic distances.
"""

from __future__ import annotations

import numpy as np
import pytest
import torch
import trimesh

from sdx.cli import main
from sdx.errors import ConfigError
from sdx.hands import load_hand
from sdx.hands.check import check_hand
from sdx.hands.meshes import (
    COVER_MAX_SPHERES,
    COVER_TOLERANCE,
    mesh_distance,
    mesh_geometry,
    mesh_surface,
)
from sdx.objects.support import SupportPlane, primitive_heights

PALM = (0.06, 0.02, 0.06)
PROXIMAL = (0.015, 0.015, 0.04)
TIP_RADIUS, TIP_LENGTH = 0.007, 0.016  # capsule: cylinder length between the end spheres
GRID_ERROR = 3e-4
"""m: the link grids answer within 0.2 mm of the exact distance; the margin is 0.3 mm."""

FINGER = """
  <joint name="{f}_1" type="revolute">
    <parent link="palm"/><child link="{f}_proximal"/>
    <origin xyz="{x} 0 0.03"/><axis xyz="1 0 0"/>
    <limit lower="0" upper="1.2" effort="1" velocity="1"/>
  </joint>
  <link name="{f}_proximal">
    <collision><origin xyz="0 0 0.02"/><geometry>{proximal}</geometry></collision>
  </link>
  <joint name="{f}_2" type="revolute">
    <parent link="{f}_proximal"/><child link="{f}_distal"/>
    <origin xyz="0 0 0.04"/><axis xyz="1 0 0"/>
    <limit lower="0" upper="1.2" effort="1" velocity="1"/>
    <mimic joint="{f}_1" multiplier="0.8" offset="0.05"/>
  </joint>
  <link name="{f}_distal">
    <collision><origin xyz="0 0 0.015"/><geometry>{tip}</geometry></collision>
  </link>
"""

HAND_YAML = """\
format_version: 1
name: {name}
urdf: hand.urdf
palm_link: palm
approach: [0, 1, 0]
fingers_axis: [0, 0, 1]
presets:
  open: {{}}
  closed: {{a_1: 1.0, b_1: 1.0}}
fingers:
  thumb: [a_proximal, a_distal]
  index: [b_proximal, b_distal]
fingertips: [a_distal, b_distal]
contacts:
  auto: {{per_link: 3, links: [palm, a_proximal, a_distal, b_proximal, b_distal]}}
"""


def mesh_element(filename: str, scale: str | None = None) -> str:
    attribute = f' scale="{scale}"' if scale else ""
    return f'<mesh filename="{filename}"{attribute}/>'


def write_urdf(folder, palm: str, proximal: str, tip: str) -> None:
    fingers = "".join(
        FINGER.format(f=f, x=x, proximal=proximal, tip=tip) for f, x in (("a", 0.02), ("b", -0.02))
    )
    folder.mkdir(parents=True, exist_ok=True)
    (folder / "hand.urdf").write_text(
        f'<?xml version="1.0" encoding="utf-8"?>\n<robot name="meshy">\n'
        f'  <link name="palm"><collision><geometry>{palm}</geometry></collision></link>'
        f"{fingers}</robot>\n"
    )


def write_meshes(folder, scale: float = 1.0) -> None:
    (folder / "meshes").mkdir(parents=True, exist_ok=True)
    trimesh.creation.box(extents=np.array(PALM) * scale).export(folder / "meshes" / "palm.stl")
    trimesh.creation.box(extents=np.array(PROXIMAL) * scale).export(
        folder / "meshes" / "proximal.obj"
    )
    tip = trimesh.creation.capsule(height=TIP_LENGTH, radius=TIP_RADIUS, count=[48, 48])
    tip.apply_scale(scale)
    tip.export(folder / "meshes" / "tip.stl")


def mesh_hand_folder(folder, name: str = "meshy"):
    write_meshes(folder)
    write_urdf(
        folder,
        mesh_element("meshes/palm.stl"),
        mesh_element("meshes/proximal.obj"),
        mesh_element("meshes/tip.stl"),
    )
    (folder / "hand.yaml").write_text(HAND_YAML.format(name=name))
    return folder / "hand.yaml"


def edited_hand_folder(folder, *replacements: tuple[str, str]):
    """`mesh_hand_folder` with each (old, new) text replacement made in its URDF; the hand.yaml."""
    hand_yaml = mesh_hand_folder(folder)
    urdf = folder / "hand.urdf"
    text = urdf.read_text()
    for old, new in replacements:
        text = text.replace(old, new)
    urdf.write_text(text)
    return hand_yaml


@pytest.fixture(scope="module")
def cache(tmp_path_factory):
    with pytest.MonkeyPatch.context() as patch:
        patch.setenv("SDX_CACHE", str(tmp_path_factory.mktemp("cache")))
        yield


@pytest.fixture(scope="module")
def hands(tmp_path_factory, cache):
    """(mesh hand, its primitive twin), float64."""
    root = tmp_path_factory.mktemp("hands")
    meshy = mesh_hand_folder(root / "meshy")
    twin = root / "twin"
    half_palm, half_proximal = [v / 2 for v in PALM], [v / 2 for v in PROXIMAL]
    cap = f'<cylinder radius="{TIP_RADIUS}" length="{TIP_LENGTH}"/>'
    write_urdf(
        twin,
        f'<box size="{" ".join(str(2 * v) for v in half_palm)}"/>',
        f'<box size="{" ".join(str(2 * v) for v in half_proximal)}"/>',
        cap,
    )
    # The capsule's end spheres: extra collision elements on the distal links.
    text = (twin / "hand.urdf").read_text()
    for f in ("a", "b"):
        spheres = "".join(
            f'<collision><origin xyz="0 0 {0.015 + z}"/><geometry><sphere radius="{TIP_RADIUS}"/>'
            "</geometry></collision>"
            for z in (-TIP_LENGTH / 2, TIP_LENGTH / 2)
        )
        text = text.replace(f'<link name="{f}_distal">', f'<link name="{f}_distal">{spheres}')
    (twin / "hand.urdf").write_text(text)
    (twin / "hand.yaml").write_text(HAND_YAML.format(name="twin"))
    return load_hand(meshy, dtype=torch.float64), load_hand(twin / "hand.yaml", dtype=torch.float64)


def random_state(hand, seed: int):
    g = torch.Generator().manual_seed(seed)
    z = hand.actuated_lower + torch.rand(2, hand.actuated_dof, generator=g, dtype=torch.float64) * (
        hand.actuated_upper - hand.actuated_lower
    )
    return hand.forward_kinematics(hand.joints_from_actuated(z))


def test_mimic_joints_are_couplings(hands, tmp_path):
    import yourdfpy

    meshy, _ = hands
    assert (meshy.dof, meshy.actuated_dof) == (4, 2)
    rule = meshy.config.coupling["a_2"]
    assert rule.ratio == {"a_1": 0.8} and rule.offset == pytest.approx(0.05)
    # Against yourdfpy's own mimic handling, given only the actuated joints.
    reference = yourdfpy.URDF.load(
        str(meshy.config.urdf_path),
        load_meshes=False,
        build_collision_scene_graph=False,
        load_collision_meshes=False,
    )
    actuated = torch.tensor([[0.7, 0.3]], dtype=torch.float64)
    state = meshy.forward_kinematics(meshy.joints_from_actuated(actuated))
    reference.update_cfg(dict(zip(meshy.actuated_names, actuated[0].tolist(), strict=True)))
    for link in ("a_distal", "b_distal"):
        np.testing.assert_allclose(
            state.link_poses[link][0].numpy(), reference.get_transform(link, "palm"), atol=1e-9
        )
    # A mimic of a mimic follows the first joint: b_2 = 0.8 a_2 + 0.05 = 0.64 a_1 + 0.09.
    hand_yaml = edited_hand_folder(
        tmp_path / "chained", ('<mimic joint="b_1"', '<mimic joint="a_2"')
    )
    chained = load_hand(hand_yaml, dtype=torch.float64)
    rule = chained.config.coupling["b_2"]
    assert rule.ratio == {"a_1": pytest.approx(0.64)} and rule.offset == pytest.approx(0.09)
    report = check_hand(str(hand_yaml))
    assert next(c for c in report.results if c.name == "FK against yourdfpy").passed


def test_mesh_distance_matches_the_primitive_twin(hands):
    meshy, twin = hands
    state_mesh, state_twin = random_state(meshy, 1), random_state(twin, 1)
    # Points near the links' surfaces: the twin's surface samples pushed in and out by up to 8 mm.
    g = torch.Generator().manual_seed(2)
    surface = state_twin.surface_points
    push = (torch.rand(surface.shape[:2], generator=g, dtype=torch.float64) - 0.5) * 0.016
    points = surface + push[..., None] * state_twin.surface_normals
    d_mesh = meshy.signed_distance(state_mesh, points)
    d_twin = twin.signed_distance(state_twin, points)
    # Outside, the nearest primitive's distance is the exact one; inside a capsule the twin's
    # min over cylinder and spheres reads shallower than the capsule's depth near its caps.
    outside = d_twin > 0
    assert outside.float().mean() > 0.3 and (~outside).float().mean() > 0.3
    assert (d_mesh - d_twin)[outside].abs().max() < GRID_ERROR
    assert (d_mesh - d_twin)[~outside].max() < GRID_ERROR
    # The sparse path used by the object-into-hand energy agrees with the dense one.
    b, m, _, depth = meshy.inside_points(state_mesh, points)
    assert torch.allclose(depth, d_mesh[b, m], atol=1e-9)
    assert len(b) == int((d_mesh < 0).sum())


def test_mesh_penetration_matches_trimesh_on_a_known_placement(hands):
    meshy, _ = hands
    state = meshy.forward_kinematics(torch.zeros(1, meshy.dof, dtype=torch.float64))
    tip = meshy.config.urdf.primitives[-1]
    assert tip.kind == "mesh" and tip.link == "b_distal"
    pose = state.link_poses["b_distal"][0].numpy() @ tip.origin
    placed = tip.mesh.trimesh.copy()
    placed.apply_transform(pose)
    points = pose[:3, 3] + np.array([[0.0, 0.0, 0.0], [0.004, 0.0, 0.005], [0.0, -0.006, 0.0]])
    reference = -trimesh.proximity.signed_distance(placed, points)  # trimesh: positive inside
    ours = meshy.signed_distance(state, torch.tensor(points)[None])[0].numpy()
    np.testing.assert_allclose(ours, reference, atol=GRID_ERROR)
    assert (ours < -0.0005).all()


def test_sphere_cover_lies_inside_and_within_its_stated_error(hands):
    meshy, _ = hands
    for primitive in [p for p in meshy.config.urdf.primitives if p.kind == "mesh"]:
        geometry = mesh_geometry(primitive.mesh)
        assert 0 < len(geometry.sphere_radii) <= COVER_MAX_SPHERES
        if primitive.link.endswith("distal"):  # a rounded shape is covered to the tolerance
            assert geometry.cover_error <= COVER_TOLERANCE + 1e-9
        # Each sphere's surface lies inside the mesh (within the grid's error).
        directions = trimesh.creation.icosphere(2).vertices
        shell = geometry.sphere_centres[:, None] + geometry.sphere_radii[:, None, None] * directions
        assert mesh_distance(primitive.mesh, shell.reshape(-1, 3)).max() < GRID_ERROR
        # Every surface sample is within the stated error of the union of spheres.
        samples = mesh_surface(primitive.mesh, 0.002)[0]
        gap = np.linalg.norm(samples[:, None] - geometry.sphere_centres[None], axis=-1)
        gap = (gap - geometry.sphere_radii).min(1)
        assert gap.max() <= geometry.cover_error + 1e-3  # denser samples than the fit's: 1 mm


def test_table_height_of_a_mesh_is_its_lowest_vertex(hands):
    meshy, _ = hands
    state = random_state(meshy, 3)
    normal = np.array([0.2, -0.4, 0.9]) / np.linalg.norm([0.2, -0.4, 0.9])
    plane = SupportPlane(normal, 0.01)
    heights = primitive_heights(meshy, state, plane).numpy()  # (B, P)
    column = 0
    for group in meshy.primitive_groups:
        poses = state.primitive_poses(group).numpy()
        for p in range(len(group.link_index)):
            if group.kind == "mesh":
                vertices = [q for q in meshy.config.urdf.primitives if q.kind == "mesh"][p]
                world = vertices.mesh.vertices @ poses[:, p, :3, :3].transpose(0, 2, 1)
                world += poses[:, p, None, :3, 3]
                np.testing.assert_allclose(
                    heights[:, column], plane.height(world).min(-1), atol=1e-12
                )
            column += 1


def test_a_mesh_hand_passes_the_conformance_check(hands):
    report = check_hand(str(hands[0].config.path))
    assert report.passed, [(c.name, c.detail) for c in report.failures]
    model = next(c for c in report.results if c.name == "collision model")
    assert "5 meshes (convex hulls)" in model.detail and "sphere-cover error" in model.detail


def test_millimetre_meshes_are_refused_until_scaled(tmp_path, cache):
    folder = tmp_path / "mm"
    write_meshes(folder, scale=1000.0)
    elements = [mesh_element(f"meshes/{f}") for f in ("palm.stl", "proximal.obj", "tip.stl")]
    write_urdf(folder, *elements)
    (folder / "hand.yaml").write_text(HAND_YAML.format(name="mm"))
    with pytest.raises(
        ConfigError, match=r"palm\.stl is 60 m across.*scale=\"0\.001 0\.001 0\.001\""
    ):
        load_hand(folder / "hand.yaml")
    scaled = [
        mesh_element(f"meshes/{f}", "0.001 0.001 0.001")
        for f in ("palm.stl", "proximal.obj", "tip.stl")
    ]
    write_urdf(folder, *scaled)
    hand = load_hand(folder / "hand.yaml")
    extents = hand.config.urdf.primitives[0].mesh.trimesh.extents
    np.testing.assert_allclose(extents, PALM, atol=1e-9)


def test_missing_and_broken_meshes_are_refused_with_the_file_named(tmp_path, cache):
    folder = tmp_path / "broken"
    write_meshes(folder)
    (folder / "meshes" / "garbage.stl").write_bytes(b"solid nothing\nendsolid nothing\n")
    for tip, message in (
        (
            "meshes/none.stl",
            r"link 'a_distal' refers to mesh 'meshes/none\.stl', which does not exist",
        ),
        (
            "meshes/garbage.stl",
            r"link 'a_distal': mesh .*garbage\.stl (has no triangles|could not be read)",
        ),
    ):
        write_urdf(
            folder,
            mesh_element("meshes/palm.stl"),
            mesh_element("meshes/proximal.obj"),
            mesh_element(tip),
        )
        (folder / "hand.yaml").write_text(HAND_YAML.format(name="broken"))
        with pytest.raises(ConfigError, match=message):
            load_hand(folder / "hand.yaml")
        assert main(["hands", "check", str(folder / "hand.yaml")]) == 1


def test_package_paths_resolve_above_the_urdf_or_from_package_root(tmp_path, cache):
    # package://meshy_description/... with the URDF inside the package folder.
    package = tmp_path / "src" / "meshy_description"
    write_meshes(package)
    names = [
        f"package://meshy_description/meshes/{f}" for f in ("palm.stl", "proximal.obj", "tip.stl")
    ]
    write_urdf(package / "urdf", *[mesh_element(n) for n in names])
    (package / "urdf" / "hand.yaml").write_text(HAND_YAML.format(name="pkg"))
    hand = load_hand(package / "urdf" / "hand.yaml")
    assert hand.config.urdf.primitives[0].mesh.path == (package / "meshes" / "palm.stl").resolve()

    # The same URDF elsewhere: found only through the hand.yaml's package_root.
    elsewhere = tmp_path / "dst" / "elsewhere"
    elsewhere.mkdir(parents=True)
    (elsewhere / "hand.urdf").write_text((package / "urdf" / "hand.urdf").read_text())
    (elsewhere / "hand.yaml").write_text(HAND_YAML.format(name="pkg"))
    with pytest.raises(
        ConfigError, match="give the folder that holds the package as `package_root`"
    ):
        load_hand(elsewhere / "hand.yaml")
    root = tmp_path / "src"
    (elsewhere / "hand.yaml").write_text(HAND_YAML.format(name="pkg") + f"package_root: {root}\n")
    assert load_hand(elsewhere / "hand.yaml").config.urdf.package_root == root.resolve()


def test_new_hand_from_a_mesh_urdf_copies_its_meshes_and_synthesises(tmp_path, cache):
    import dataclasses

    from sdx.generation import synthesize
    from sdx.metrics.evaluate import evaluate_grasps
    from sdx.objects.catalog import mesh_file_entry
    from sdx.registry import get_plugin
    from sdx.testing import assert_hand_conforms

    source = tmp_path / "vendor" / "meshy_description"
    write_meshes(source)
    names = [
        f"package://meshy_description/meshes/{f}" for f in ("palm.stl", "proximal.obj", "tip.stl")
    ]
    write_urdf(source / "urdf", *[mesh_element(n) for n in names])
    urdf = source / "urdf" / "hand.urdf"
    # A flange and a wrist joint above the palm, as arm-mounted vendor models have.
    urdf.write_text(
        urdf.read_text().replace(
            "</robot>",
            '<link name="flange"><collision><geometry><box size="0.05 0.05 0.01"/></geometry>'
            '</collision></link><joint name="wrist" type="revolute"><parent link="flange"/>'
            '<child link="palm"/><origin xyz="0 0 0.04"/><axis xyz="0 0 1"/>'
            '<limit lower="-1" upper="1" effort="1" velocity="1"/></joint></robot>',
        )
    )
    assert main(["hands", "new", "meshy", "--urdf", str(urdf), "--out", str(tmp_path)]) == 0
    package = tmp_path / "meshy" / "sdx_hand_meshy"
    assert sorted(p.name for p in (package / "meshes").iterdir()) == [
        "palm.stl",
        "proximal.obj",
        "tip.stl",
    ]
    copied = (package / "hand.urdf").read_text()
    assert "package://" not in copied and "flange" not in copied
    assert "joints wrist are left out" in (tmp_path / "meshy" / "README.md").read_text()
    assert_hand_conforms(package / "hand.yaml")

    hand = load_hand(package / "hand.yaml")
    assert (hand.dof, hand.actuated_dof) == (4, 2)
    box = tmp_path / "box.stl"
    trimesh.creation.box(extents=(0.05, 0.04, 0.06)).export(box)
    obj = mesh_file_entry(box, "box", "box").load()
    spec = get_plugin("sdx.generators", "bodex")
    small = dataclasses.replace(spec.refiner_config, iterations=10, object_points=128)
    batch = synthesize(hand, obj, dataclasses.replace(spec, refiner_config=small), 4, seed=0)
    metrics = evaluate_grasps(hand, obj, batch.grasp_joints, batch.grasp_wrist)
    assert len(metrics["penetration_mm"]) == 4 and np.isfinite(metrics["penetration_mm"]).all()


def test_continuous_joints_get_a_full_turn(tmp_path, cache):
    hand_yaml = edited_hand_folder(
        tmp_path / "continuous",
        ('<joint name="a_1" type="revolute">', '<joint name="a_1" type="continuous">'),
    )
    hand = load_hand(hand_yaml, dtype=torch.float64)
    index = hand.joint_names.index("a_1")
    assert (float(hand.lower[index]), float(hand.upper[index])) == pytest.approx((-np.pi, np.pi))


def test_mimic_cycles_are_refused_with_the_joints_named(tmp_path, cache):
    hand_yaml = edited_hand_folder(
        tmp_path / "cycle",
        ('<mimic joint="b_1"', '<mimic joint="a_2"'),
        ('<mimic joint="a_1"', '<mimic joint="b_2"'),
    )
    with pytest.raises(ConfigError, match=r"follow each other in a circle"):
        load_hand(hand_yaml)
