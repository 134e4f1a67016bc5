"""The support plane: stable resting poses, exact plane depths of hand primitives, seeds that keep
clear of the table, and one object placement for IK and the simulators."""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np
import pytest
import torch
import trimesh

from sdx.arm import TableScene
from sdx.errors import UserError
from sdx.generation.seeds import (
    HullSeedConfig,
    back_off_from_table,
    hull_seeds,
    table_filter,
)
from sdx.generation.terms import table_penetration
from sdx.hands import load_hand
from sdx.hands.primitives import sample_surface
from sdx.hands.urdf import CollisionPrimitive
from sdx.objects.support import (
    SupportPlane,
    primitive_heights,
    resting_pose_of,
    stable_resting_pose,
)
from sdx.simulation import SimObject
from sdx.testing import AnalyticBall
from sdx.transforms import axis_angle_matrix, homogeneous


@pytest.fixture(scope="module")
def xhand():
    torch.set_num_threads(1)
    return load_hand("xhand")  # spheres, a box and cylinders: every primitive kind


class RestingMesh:
    """A mesh object in the sdx object frame (bottom centre at the origin) with its table."""

    def __init__(self, mesh: trimesh.Trimesh, object_id: str):
        low, high = mesh.bounds
        mesh.apply_translation([-(low[0] + high[0]) / 2, -(low[1] + high[1]) / 2, -low[2]])
        self.id, self.mesh = object_id, mesh
        self.resting = stable_resting_pose(mesh)

    @property
    def resting_pose(self) -> np.ndarray:
        return self.resting.pose

    @property
    def support_plane(self) -> SupportPlane:
        return self.resting.plane

    def convex_parts(self):
        return [self.mesh]


def long_box() -> RestingMesh:
    """6 x 8 x 20 cm standing on its small face in its file: it should lie on an 8 x 20 cm face."""
    return RestingMesh(trimesh.creation.box(extents=(0.06, 0.08, 0.20)), "long-box")


def _placed(rest, vertices):
    return vertices @ rest.pose[:3, :3].T + rest.pose[:3, 3]


def test_a_long_box_rests_on_its_largest_face():
    box = long_box()
    up = box.support_plane.normal
    assert abs(abs(up[0]) - 1.0) < 1e-9  # the 8 x 20 cm faces are the ±x ones
    placed = _placed(box.resting, box.mesh.vertices)
    assert placed[:, 2].min() == pytest.approx(0.0, abs=1e-9)
    assert np.allclose(np.ptp(placed, 0)[2], 0.06)  # lying down: 6 cm tall
    assert np.allclose((placed.min(0) + placed.max(0))[:2] / 2, 0.0, atol=1e-9)
    # The plane in the object frame is the table frame's z = 0.
    assert np.allclose(box.support_plane.height(box.mesh.vertices), placed[:, 2], atol=1e-9)


def test_a_tall_cylinder_lies_down_and_a_flat_one_keeps_its_pose():
    tall = RestingMesh(trimesh.creation.cylinder(radius=0.015, height=0.25, sections=64), "tall")
    assert abs(tall.support_plane.normal[2]) < 1e-6  # up is across the axis
    flat = RestingMesh(trimesh.creation.cylinder(radius=0.05, height=0.02, sections=64), "flat")
    # Both caps are equally probable; the tie goes to the file's own z-up: the pose is the identity.
    assert np.allclose(flat.resting_pose, np.eye(4), atol=1e-9)
    cube = RestingMesh(trimesh.creation.box(extents=(0.05, 0.05, 0.05)), "cube")
    assert np.allclose(cube.resting_pose, np.eye(4), atol=1e-9)


def _random_states(hand, count: int, seed: int):
    generator = torch.Generator().manual_seed(seed)
    u = torch.rand(count, hand.actuated_dof, generator=generator, dtype=hand.dtype)
    actuated = hand.actuated_lower + u * (hand.actuated_upper - hand.actuated_lower)
    axis = torch.nn.functional.normalize(torch.randn(count, 3, generator=generator), dim=-1)
    angle = torch.rand(count, generator=generator) * math.pi
    rotation = axis_angle_matrix(axis, angle).to(hand.dtype)
    wrist = homogeneous(rotation, 0.05 * torch.randn(count, 3, generator=generator))
    return actuated, wrist


def test_plane_depth_of_every_primitive_kind_matches_dense_samples(xhand):
    actuated, wrist = _random_states(xhand, 3, seed=1)
    state = xhand.forward_kinematics(xhand.joints_from_actuated(actuated), wrist)
    normal = np.array([0.3, -0.5, 0.8])
    plane = SupportPlane(normal / np.linalg.norm(normal), 0.01)
    heights = primitive_heights(xhand, state, plane).double().numpy()  # (B, P)
    column, checked = 0, set()
    for group in xhand.primitive_groups:
        poses = state.primitive_poses(group).double().numpy()  # (B, P, 4, 4)
        for p in range(len(group.link_index)):
            size = tuple(float(x) for x in group.size[p])
            shape = CollisionPrimitive("", group.kind, np.eye(4), size)
            local, _ = sample_surface(shape, spacing=0.00025)
            world = np.einsum("bij,nj->bni", poses[:, p, :3, :3], local) + poses[:, p, None, :3, 3]
            dense = plane.height(world).min(-1)  # (B,)
            assert np.abs(heights[:, column] - dense).max() < 5e-4, (group.kind, p)
            column += 1
        checked.add(group.kind)
    assert checked == {"sphere", "box", "cylinder"}


def test_table_penetration_is_the_summed_depth_and_is_differentiable(xhand):
    actuated, wrist = _random_states(xhand, 4, seed=2)
    plane = SupportPlane(np.array([0.0, 0.0, 1.0]), 0.0)
    shift = torch.zeros(4, requires_grad=True)  # moves each hand up along the plane normal
    lifted = wrist.clone()
    lifted[:, 2, 3] = lifted[:, 2, 3] + shift
    state = xhand.forward_kinematics(xhand.joints_from_actuated(actuated), lifted)
    heights = primitive_heights(xhand, state, plane)
    value = table_penetration(xhand, state, plane)
    assert (heights < 0).any()  # some hands do reach below the plane
    assert torch.allclose(value, torch.relu(-heights).sum(-1))
    (gradient,) = torch.autograd.grad(value.sum(), shift)
    # Lifting by dz lifts every primitive by dz: d(depth sum)/dz = -(primitives below).
    assert torch.allclose(gradient, -(heights < 0).sum(-1).to(gradient.dtype))


def _approach_up(hand, wrist, plane):
    local = torch.as_tensor(hand.config.approach, dtype=hand.dtype)
    return (wrist[:, :3, :3] @ (local / local.norm())) @ torch.as_tensor(
        plane.normal, dtype=hand.dtype
    )


@pytest.mark.parametrize("backoff", [0.0, 0.1])
def test_hull_seeds_keep_clear_of_the_table_and_come_from_above(xhand, backoff):
    box, n = long_box(), 24
    config = HullSeedConfig(table_backoff=backoff)
    seeds = hull_seeds(xhand, box, n, torch.Generator().manual_seed(0), config)
    assert len(seeds) == n and seeds.wrist.shape == (n, 4, 4)
    assert seeds.rejected > 0  # the face on the table can only be approached from below
    state = xhand.forward_kinematics(xhand.joints_from_actuated(seeds.actuated), seeds.wrist)
    lowest = primitive_heights(xhand, state, box.support_plane).min(-1).values
    assert (lowest >= config.table_clearance - 1e-6).all()
    assert (_approach_up(xhand, seeds.wrist, box.support_plane) <= config.max_upward + 1e-6).all()

    # An object that declares no support plane has no table to reject seeds by.
    free = hull_seeds(
        xhand, SimpleNamespace(id="no-table", mesh=box.mesh), n, torch.Generator().manual_seed(0)
    )
    assert len(free) == n and free.rejected == 0


def test_back_off_moves_seeds_along_their_approach_to_the_clearance(xhand):
    flat = RestingMesh(trimesh.creation.box(extents=(0.10, 0.16, 0.01)), "flat-box")
    anything = HullSeedConfig(table_clearance=-1.0, max_upward=1.0, table_backoff=0.0)
    raw = hull_seeds(xhand, flat, 64, torch.Generator().manual_seed(3), anything)
    moved = back_off_from_table(xhand, flat, raw.wrist, raw.actuated, 0.01, max_distance=0.1)
    assert torch.equal(moved[:, :3, :3], raw.wrist[:, :3, :3])
    step = moved[:, :3, 3] - raw.wrist[:, :3, 3]
    local = torch.as_tensor(xhand.config.approach, dtype=xhand.dtype)
    approach = raw.wrist[:, :3, :3] @ (local / local.norm())
    shifted = step.norm(dim=-1) > 0
    assert shifted.sum() >= 8  # a flat box leaves many open hands in the table
    assert torch.allclose(torch.linalg.cross(step, approach), torch.zeros(1), atol=1e-6)
    assert ((step * approach).sum(-1) <= 1e-9).all()  # back, never further in
    assert (step.norm(dim=-1) <= 0.1 + 1e-6).all()
    state = xhand.forward_kinematics(xhand.joints_from_actuated(raw.actuated), moved)
    lowest = primitive_heights(xhand, state, flat.support_plane).min(-1).values
    assert torch.allclose(lowest[shifted], torch.full_like(lowest[shifted], 0.01), atol=5e-5)


def test_human_prior_seeds_keep_clear_of_the_table(xhand):
    from sdx.generation.human_seeds import human_prior_seeds

    ball = AnalyticBall(0.04)  # its table is z = 0 of its frame
    seeds = human_prior_seeds(xhand, ball, 8, torch.Generator().manual_seed(0))
    assert len(seeds) == 8 and seeds.human_keypoints.shape == (8, 21, 3)
    assert table_filter(xhand, ball, seeds.wrist, seeds.actuated).all()


def test_hull_seeds_are_deterministic_for_a_generator_seed(xhand):
    box = long_box()
    first, second = (
        hull_seeds(xhand, box, 16, torch.Generator().manual_seed(5), HullSeedConfig())
        for _ in range(2)
    )
    assert torch.equal(first.wrist, second.wrist) and torch.equal(first.actuated, second.actuated)
    assert first.rejected == second.rejected


def test_hull_seeds_give_up_naming_the_object(xhand):
    config = HullSeedConfig(table_clearance=1.0)  # no seed 5-10 cm from the box is 1 m up
    with pytest.raises(UserError, match="long-box.*table_clearance"):
        hull_seeds(xhand, long_box(), 4, torch.Generator().manual_seed(0), config)


def test_the_scene_places_objects_in_their_resting_pose():
    box = long_box()
    scene = TableScene(table_top=0.7, object_xy=(0.1, -0.2))
    table_from_scene = np.eye(4)
    table_from_scene[:3, 3] = (0.1, -0.2, 0.7)
    expected = table_from_scene @ box.resting_pose
    assert np.allclose(scene.object_pose(box), expected)
    assert np.allclose(scene.object_pose(box.resting_pose), expected)

    # The simulators place their SimObject with the same pose, read or computed alike.
    for sim_object in (
        SimObject.from_grasp_object(box),
        SimObject.from_mesh("long-box", box.mesh, [box.mesh]),
    ):
        assert np.allclose(sim_object.resting_pose, box.resting_pose, atol=1e-12)
        world = scene.object_pose(sim_object)
        assert np.allclose(world, expected, atol=1e-12)
        placed = sim_object.vertices @ world[:3, :3].T + world[:3, 3]
        assert placed[:, 2].min() == pytest.approx(0.7, abs=1e-9)


def test_an_object_that_declares_only_its_plane_is_placed_by_it():
    box = long_box()
    declared = SimpleNamespace(id="plane-only", mesh=box.mesh, support_plane=box.support_plane)
    # The pose rebuilt from the plane is the stable pose the plane came from.
    assert np.allclose(resting_pose_of(declared), box.resting_pose, atol=1e-12)
    ball = AnalyticBall(0.04)  # stands on z = 0 of its own frame
    assert np.allclose(TableScene().object_pose(ball), np.eye(4), atol=1e-12)


def test_a_grasp_object_caches_its_resting_pose(tmp_path, monkeypatch):
    from sdx.objects import load_object_set, support

    monkeypatch.setenv("SDX_CACHE", str(tmp_path))
    entry = load_object_set("sdx-312")["gen-block-01"]
    obj = entry.load()
    assert obj.resting is obj.resting  # computed once per instance
    expected = stable_resting_pose(obj.mesh)
    assert np.allclose(obj.resting_pose, expected.pose)
    assert np.allclose(obj.support_plane.normal, expected.plane.normal)
    assert list((tmp_path / "objects" / "support").rglob("*.sdx"))

    def recompute(*_args, **_kwargs):
        raise AssertionError("the cached resting pose should have been read back")

    monkeypatch.setattr(support, "stable_resting_pose", recompute)
    again = entry.load()
    assert np.array_equal(again.resting_pose, obj.resting_pose)


def _quaternion_angle(q: np.ndarray, rotation: np.ndarray) -> float:
    """Angle (rad) between the rotation of quaternion q (w, x, y, z) and `rotation` (3, 3)."""
    from scipy.spatial.transform import Rotation

    simulated = Rotation.from_quat(q, scalar_first=True)
    return float((simulated * Rotation.from_matrix(rotation).inv()).magnitude())


@pytest.mark.slow
@pytest.mark.parametrize("name", ["sapien", "mujoco", "maniskill"])
def test_simulators_start_the_object_in_its_resting_pose(name, tmp_path):
    from sdx.simulation import GraspKeyframes, load_simulator
    from sdx.simulation.testing import FINGER_TRAVEL, parallel_gripper

    simulator = load_simulator(name)  # all three are built in: a missing one is a failure
    box = long_box()  # rests on its side: the placement has a real rotation
    sim_object = SimObject.from_grasp_object(box)
    layout = getattr(simulator, "scene_layout", TableScene())  # ManiSkill's env takes the default
    world_from_object = layout.object_pose(sim_object)
    assert abs(world_from_object[2, 0]) > 0.99  # object x is the world's up
    hand_in_world = np.eye(4)
    hand_in_world[:3, :3] = np.diag([1.0, -1.0, -1.0])  # fingers down, 40 cm above the table
    hand_in_world[2, 3] = 0.4
    wrist = np.linalg.inv(world_from_object) @ hand_in_world
    keyframes = GraspKeyframes.from_grasp(
        wrist[None], np.zeros((1, 2)), np.zeros(2), np.full(2, FINGER_TRAVEL)
    )
    (result,) = simulator.run(
        "lift", parallel_gripper(tmp_path), sim_object, keyframes, record=True
    )
    start = result.trajectory.object_pose[0]
    assert np.allclose(start[:3], world_from_object[:3, 3], atol=1e-3)
    assert _quaternion_angle(start[3:], world_from_object[:3, :3]) < 0.01
    # It rests: nothing moves it while the hand stays away.
    assert np.abs(result.trajectory.object_pose[:, :3] - start[:3]).max() < 2e-3


def test_plane_depth_of_every_primitive_matches_python_fcl(xhand):
    """The table depth A_coll reads (`primitive_heights`, analytic) against python-fcl's
    halfspace contacts, primitive by primitive, at random hand states."""
    import fcl

    actuated, wrist = _random_states(xhand, 4, seed=2)
    state = xhand.forward_kinematics(xhand.joints_from_actuated(actuated), wrist)
    normal = np.array([0.2, 0.3, 0.93]) / np.linalg.norm([0.2, 0.3, 0.93])
    plane = SupportPlane(normal, 0.005)
    ours = (-primitive_heights(xhand, state, plane).double()).clamp(min=0).numpy()  # (B, P)
    table = fcl.CollisionObject(fcl.Halfspace(normal, 0.005), fcl.Transform())
    request = fcl.CollisionRequest(enable_contact=True, num_max_contacts=16)
    column, compared = 0, 0
    for group in xhand.primitive_groups:
        poses = state.primitive_poses(group).double().numpy()
        for p in range(len(group.link_index)):
            size = [float(x) for x in group.size[p]]
            if group.kind == "sphere":
                shape = fcl.Sphere(size[0])
            elif group.kind == "box":
                shape = fcl.Box(*(2 * np.array(size)))
            else:
                shape = fcl.Cylinder(size[0], 2 * size[1])
            for b in range(len(poses)):
                pose = poses[b, p]
                result = fcl.CollisionResult()
                placed = fcl.CollisionObject(shape, fcl.Transform(pose[:3, :3], pose[:3, 3]))
                fcl.collide(table, placed, request, result)
                depth = max((c.penetration_depth for c in result.contacts), default=0.0)
                assert abs(depth - ours[b, column]) < 1e-5, (group.kind, p, b)
                compared += depth > 0
            column += 1
    assert compared > 10  # the states put a good part of the hand below the plane
