"""The optimisers' penetration model sees every part of every built-in hand's collision geometry.

Object samples anywhere inside a primitive (corners, edges, faces, interior) give a positive
`terms.object_in_hand`; a primitive corner, edge or rim point inside an object gives a positive
`terms.hand_in_object`; the fast culled terms equal their dense definitions; the collision
spheres stand out of the primitives only where thin plates allow; and the penetration-link
record names the link that penetrates.
"""

from __future__ import annotations

import functools

import numpy as np
import pytest
import torch

from sdx.generation import terms
from sdx.hands import load_hand
from sdx.hands.meshes import mesh_distance, mesh_surface
from sdx.hands.model import GAP_TOLERANCE, MIN_PLATE_SPHERE_RADIUS
from sdx.hands.primitives import primitive_sdf_numpy, sample_edges, sample_surface
from sdx.hands.urdf import CollisionPrimitive
from sdx.metrics.evaluate import EvaluationConfig, evaluate_grasps
from sdx.metrics.penetration import deepest_penetration, penetration_link
from sdx.registry import find_plugins

HANDS = sorted(find_plugins("sdx.hands"))
INSET = 0.0005
"""Object samples sit this far (m) inside a primitive, so each has a depth to report."""
POKE = 0.0015
"""Hand points sit this far (m) inside the object, more than `GAP_TOLERANCE`."""


@functools.cache
def _hand(name: str):
    return load_hand(name)


class Ball:
    """An analytic ball with the `obj.sdf` interface the terms use."""

    def __init__(self, centre, radius: float, count: int = 0):
        self.centre = torch.as_tensor(centre, dtype=torch.float32)
        self.radius = radius
        direction = torch.nn.functional.normalize(
            torch.randn(count, 3, generator=torch.Generator().manual_seed(0)), dim=-1
        )
        self.surface_points = self.centre + radius * direction

    def sdf(self, points: torch.Tensor):
        offset = points - self.centre.to(points)
        length = offset.norm(dim=-1)
        return length - self.radius, offset / length.clamp(min=1e-9)[..., None]


def _open_state(hand, wrist: torch.Tensor | None = None):
    batch = 1 if wrist is None else len(wrist)
    joints = hand.joints_from_actuated(hand.preset("open")[None]).expand(batch, -1)
    return hand.forward_kinematics(joints, wrist)


def _primitive_frames(hand) -> list[tuple[object, np.ndarray]]:
    """Each collision primitive with its pose (4, 4) in the palm frame at the open preset."""
    links = _open_state(hand).link_poses
    return [(p, links[p.link][0].double().numpy() @ p.origin) for p in hand.config.urdf.primitives]


def _inside_samples(primitive, rng: np.random.Generator) -> np.ndarray:
    """Points `INSET` inside a primitive, in its frame: near every corner and edge, at face
    centres, and at random in the interior."""
    kind, size = primitive.kind, primitive.size
    if kind == "mesh":
        # A convex hull: its vertices and face samples moved inward, 4 x INSET so that the
        # grid's error (0.2 mm) stays well inside the margin; kept where at least 3 x INSET deep.
        mesh = primitive.mesh.trimesh
        corners = mesh.vertices + 8 * INSET * _unit(mesh.centroid - mesh.vertices)
        faces, normals = mesh_surface(primitive.mesh, 0.004)
        inner = np.concatenate([corners, faces - 4 * INSET * normals])
        return inner[mesh_distance(primitive.mesh, inner) < -3 * INSET]
    if kind == "sphere":
        direction = rng.normal(size=(16, 3))
        direction /= np.linalg.norm(direction, axis=1, keepdims=True)
        depth = rng.uniform(INSET, size[0], size=(16, 1))
        return np.concatenate([np.zeros((1, 3)), direction * (size[0] - depth)])
    if kind == "box":
        inner = np.asarray(size) - INSET
        signs = np.array(np.meshgrid(*[[-1.0, 0.0, 1.0]] * 3, indexing="ij")).reshape(3, -1).T
        # corners (three signs), edge midpoints (two), face centres (one) and the centre
        return np.concatenate([signs * inner, rng.uniform(-inner, inner, size=(16, 3))])
    radius, half = size[0] - INSET, size[1] - INSET
    theta = rng.uniform(0, 2 * np.pi, 8)
    rim = np.stack(
        [radius * np.cos(theta), radius * np.sin(theta), half * np.sign(theta - np.pi)], 1
    )
    rho, phi = radius * np.sqrt(rng.uniform(size=16)), rng.uniform(0, 2 * np.pi, 16)
    interior = np.stack([rho * np.cos(phi), rho * np.sin(phi), rng.uniform(-half, half, 16)], 1)
    faces = np.array([[0, 0, half], [0, 0, -half], [radius, 0, 0], [0, -radius, 0]])
    return np.concatenate([rim, faces, interior])


def _edge_points(primitive, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    """Points on a primitive's corners, edges and rims (spheres: anywhere on the surface), with
    the outward direction a flat object would meet them from, in its frame."""
    kind, size = primitive.kind, primitive.size
    if kind == "mesh":  # hull vertices, met along their vertex normals
        mesh = primitive.mesh.trimesh
        return np.asarray(mesh.vertices), _unit(np.asarray(mesh.vertex_normals))
    if kind == "sphere":
        direction = rng.normal(size=(8, 3))
        direction /= np.linalg.norm(direction, axis=1, keepdims=True)
        return direction * size[0], direction
    if kind == "box":
        half = np.asarray(size)
        corners = np.array(np.meshgrid(*[[-1.0, 1.0]] * 3, indexing="ij")).reshape(3, -1).T
        points, normals = [corners * half], [corners / np.sqrt(3)]
        for axis in range(3):
            for s1 in (-1.0, 1.0):
                for s2 in (-1.0, 1.0):
                    u, v = [a for a in range(3) if a != axis]
                    p = np.zeros((2, 3))
                    p[:, axis] = rng.uniform(-half[axis], half[axis], 2)
                    p[:, u], p[:, v] = s1 * half[u], s2 * half[v]
                    n = np.zeros((2, 3))
                    n[:, u], n[:, v] = s1 / np.sqrt(2), s2 / np.sqrt(2)
                    points.append(p)
                    normals.append(n)
        return np.concatenate(points), np.concatenate(normals)
    radius, half = size
    theta = rng.uniform(0, 2 * np.pi, 8)
    sign = np.where(np.arange(8) % 2, 1.0, -1.0)
    points = np.stack([radius * np.cos(theta), radius * np.sin(theta), half * sign], 1)
    normals = np.stack([np.cos(theta), np.sin(theta), sign], 1) / np.sqrt(2)
    return points, normals


def _unit(v: np.ndarray) -> np.ndarray:
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def _rotation_taking_to_z(n: np.ndarray) -> np.ndarray:
    """(3, 3) rotations R with R n = e_z, for unit n (N, 3) -> (N, 3, 3)."""
    helper = np.where(np.abs(n[:, :1]) < 0.9, [[1.0, 0.0, 0.0]], [[0.0, 1.0, 0.0]])
    u = np.cross(helper, n)
    u /= np.linalg.norm(u, axis=1, keepdims=True)
    return np.stack([u, np.cross(n, u), n], axis=1)


@pytest.mark.parametrize("name", HANDS)
def test_object_samples_anywhere_inside_a_primitive_are_seen(name):
    """An object sample near any corner, edge, face or inside any primitive: object_in_hand
    reads at least its depth (the old sphere-only term read 0 near the XHand palm's corners)."""
    hand, rng = _hand(name), np.random.default_rng(0)
    points = []
    for primitive, pose in _primitive_frames(hand):
        local = _inside_samples(primitive, rng)
        points.append(local @ pose[:3, :3].T + pose[:3, 3])
    points = torch.tensor(np.concatenate(points), dtype=hand.dtype)
    # Move the hand so that each candidate's point lands on the one object sample at the origin.
    wrist = torch.eye(4, dtype=hand.dtype).repeat(len(points), 1, 1)
    wrist[:, :3, 3] = -points
    energy = terms.object_in_hand(hand, _open_state(hand, wrist), torch.zeros(1, 3))
    assert energy.min() >= 0.9 * INSET, f"{name}: a point {int(energy.argmin())} inside is unseen"


@pytest.mark.parametrize("name", HANDS)
def test_primitive_corners_edges_and_rims_inside_an_object_are_seen(name):
    """A corner, edge or rim point `POKE` inside a small ball: hand_in_object is positive, even
    where the nearest collision sphere is 18 mm away."""
    hand, rng = _hand(name), np.random.default_rng(1)
    points, normals = [], []
    for primitive, pose in _primitive_frames(hand):
        local, outward = _edge_points(primitive, rng)
        points.append(local @ pose[:3, :3].T + pose[:3, 3])
        normals.append(outward @ pose[:3, :3].T)
    points, normals = np.concatenate(points), np.concatenate(normals)
    # Points inside another primitive are not on the hand's surface: nothing to poke.
    state = _open_state(hand)
    on_surface = hand.signed_distance(state, torch.tensor(points, dtype=hand.dtype)[None])[0]
    keep = on_surface.numpy() > -1e-6
    points, normals = points[keep], normals[keep]
    # Turn each point's outward direction to +z and move the point to the origin; the ball of
    # radius 2·POKE centred POKE up +z holds it POKE deep.
    rotation = _rotation_taking_to_z(normals)
    wrist = np.tile(np.eye(4), (len(points), 1, 1))
    wrist[:, :3, :3] = rotation
    wrist[:, :3, 3] = -(rotation @ points[:, :, None])[..., 0]
    wrist = torch.tensor(wrist, dtype=hand.dtype)
    ball = Ball([0.0, 0.0, POKE], 2 * POKE)
    energy = terms.hand_in_object(hand, _open_state(hand, wrist), ball)
    assert len(points) > 0
    assert energy.min() > 1e-4, f"{name}: edge point {int(energy.argmin())} inside is unseen"


@pytest.mark.parametrize("name", HANDS)
def test_culled_terms_equal_their_dense_definitions(name):
    """object_in_hand = Σ relu(−signed_distance) and the gap-point part of hand_in_object = Σ
    relu(−sdf) over all gap points, values and gradients, on placements that penetrate."""
    hand = load_hand(name, dtype=torch.float64)
    generator = torch.Generator().manual_seed(2)
    ball = Ball([0.0, 0.0, 0.0], 0.03, count=600)
    # Palms around the ball, pointing at it, fingers part-closed.
    batch = 12
    approach = torch.nn.functional.normalize(
        torch.randn(batch, 3, generator=generator, dtype=torch.float64), dim=-1
    )
    a = torch.tensor(hand.config.approach, dtype=torch.float64)
    axis = torch.linalg.cross(a.expand(batch, 3), approach)
    angle = torch.atan2(axis.norm(dim=-1), approach @ a)
    k = torch.nn.functional.normalize(axis, dim=-1)
    skew = torch.zeros(batch, 3, 3, dtype=torch.float64)
    skew[:, 0, 1], skew[:, 0, 2], skew[:, 1, 2] = -k[:, 2], k[:, 1], -k[:, 0]
    skew = skew - skew.transpose(1, 2)
    rotation = (
        torch.eye(3, dtype=torch.float64)
        + torch.sin(angle)[:, None, None] * skew
        + (1 - torch.cos(angle))[:, None, None] * skew @ skew
    )
    wrist = torch.eye(4, dtype=torch.float64).repeat(batch, 1, 1)
    wrist[:, :3, :3] = rotation
    wrist[:, :3, 3] = -approach * torch.linspace(0.02, 0.06, batch, dtype=torch.float64)[:, None]
    share = torch.rand(batch, 1, generator=generator, dtype=torch.float64)
    z0 = hand.preset("open") + share * (hand.preset("closed") - hand.preset("open"))
    z = z0.clone().requires_grad_(True)

    def state():
        return hand.forward_kinematics(hand.joints_from_actuated(z), wrist)

    fast = terms.object_in_hand(hand, state(), ball.surface_points)
    points = ball.surface_points.double()[None].expand(batch, -1, -1)
    dense = torch.relu(-hand.signed_distance(state(), points)).sum(-1)
    assert dense.sum() > 0.01  # the placements do penetrate
    assert torch.allclose(fast, dense, atol=1e-9)
    (g_fast,) = torch.autograd.grad(fast.sum(), z)
    (g_dense,) = torch.autograd.grad(dense.sum(), z)
    assert torch.allclose(g_fast, g_dense, atol=1e-8)

    fast = terms.gap_points_in_object(hand, state(), ball)
    dense = torch.relu(-ball.sdf(state().gap_points)[0]).sum(-1)
    assert torch.allclose(fast, dense, atol=1e-9)
    if dense.sum() > 0:
        (g_fast,) = torch.autograd.grad(fast.sum(), z)
        (g_dense,) = torch.autograd.grad(dense.sum(), z)
        assert torch.allclose(g_fast, g_dense, atol=1e-8)


@pytest.mark.parametrize("name", HANDS)
def test_gap_points_are_on_the_surface_where_spheres_do_not_reach(name):
    hand = _hand(name)
    state = _open_state(hand)
    if hand._gap_xyz.shape[0] == 0:  # then the spheres themselves must reach every edge
        centres = hand._sphere_xyz.double().numpy()
        for p in hand.config.urdf.primitives:
            edges = sample_edges(p, 0.004) @ p.origin[:3, :3].T + p.origin[:3, 3]
            own = (hand._sphere_link == hand.links.index(p.link)).numpy()
            reach = np.linalg.norm(edges[:, None] - centres[own][None], axis=-1)
            assert (reach - hand.sphere_radii.double().numpy()[own]).min(1).max() <= GAP_TOLERANCE
        return
    # On the surface of their own link's primitives (another link may overlap them for now).
    distance = hand._primitive_distances(state, state.gap_points)[0]  # (Q, P)
    own = hand._gap_link[:, None] == hand._primitive_link[None, :]
    on_surface = distance.masked_fill(~own, float("inf")).min(dim=1).values
    assert on_surface.abs().max() < 1e-5
    gap = torch.cdist(state.gap_points[0], state.sphere_centers[0]) - hand.sphere_radii
    same_link = hand._gap_link[:, None] == hand._sphere_link[None, :]
    assert (gap.masked_fill(~same_link, float("inf")).min(dim=1).values > GAP_TOLERANCE).all()


@pytest.mark.parametrize("name", HANDS)
def test_collision_spheres_stand_out_only_of_thin_plates(name):
    """Spheres stay inside their link's primitives, except on boxes thinner than
    2 × MIN_PLATE_SPHERE_RADIUS, which they may overhang by the difference (a cover that
    bulges blocks fingers from touching)."""
    hand = _hand(name)
    directions = sample_surface(CollisionPrimitive("", "sphere", np.eye(4), (1.0,)), 0.1)[
        0
    ]  # about 1,300 unit directions
    centres = hand._sphere_xyz.double().numpy()
    radii = hand.sphere_radii.double().numpy()
    for link in sorted(set(hand.primitive_links)):
        mine = [p for p in hand.config.urdf.primitives if p.link == link]
        spheres = np.nonzero(hand._sphere_link.numpy() == hand.links.index(link))[0]
        surface = centres[spheres, None] + radii[spheres, None, None] * directions  # (k, D, 3)
        union = np.full(surface.shape[:2], np.inf)
        for p in mine:
            inv = np.linalg.inv(p.origin)
            local = surface @ inv[:3, :3].T + inv[:3, 3]
            union = np.minimum(union, primitive_sdf_numpy(p, local))
        plates = [
            MIN_PLATE_SPHERE_RADIUS - min(p.size)
            for p in mine
            if p.kind == "box" and min(p.size) < MIN_PLATE_SPHERE_RADIUS
        ]
        allowed = max(plates, default=0.0) + 1e-6
        assert union.max() <= allowed, f"{name}: a sphere on {link} stands out {union.max():.4f} m"


@pytest.mark.parametrize("name", HANDS)
def test_open_preset_spheres_do_not_overlap(name):
    hand = _hand(name)
    assert float(terms.self_collision(hand, _open_state(hand))) == 0.0


def test_penetration_link_names_the_penetrating_link():
    """A ball 3 mm into the index fingertip, one 3 mm into the thumb tip, one clear of the hand:
    the record names the two tip links and "" for the third."""
    hand = _hand("xhand")
    state = _open_state(hand)
    tips = {"index": "right_hand_index_2_link", "thumb": "right_hand_thumb_rota2_link"}
    radius, depth = 0.01, 0.003
    wrists = []
    for link in tips.values():
        # The tip link's farthest end sphere from the palm, and outward along its tip.
        ends = [p for p in hand.config.urdf.primitives if p.link == link and p.kind == "sphere"]
        pose = state.link_poses[link][0].double().numpy()
        centres = [pose[:3, :3] @ p.origin[:3, 3] + pose[:3, 3] for p in ends]
        end = max(centres, key=np.linalg.norm)
        outward = end / np.linalg.norm(end)
        target = end + outward * (ends[0].size[0] + radius - depth)
        wrist = np.eye(4)
        wrist[:3, 3] = -target  # put the ball's centre (the origin) there
        wrists.append(wrist)
    far = np.eye(4)
    far[:3, 3] = [1.0, 1.0, 1.0]
    wrists.append(far)
    ball = Ball([0.0, 0.0, 0.0], radius, count=4000)
    joints = hand.joints_from_actuated(hand.preset("open")[None]).expand(3, -1)
    records = evaluate_grasps(
        hand,
        ball,
        joints,
        torch.tensor(np.stack(wrists), dtype=torch.float32),
        EvaluationConfig(qp_residual=False),
    )
    assert list(records["penetration_link"]) == [tips["index"], tips["thumb"], ""]
    np.testing.assert_allclose(records["penetration_mm"][:2], 1000 * depth, atol=0.5)
    assert records["penetration_mm"][2] == 0.0


def test_a_hand_far_from_the_object_has_zero_energies_that_still_backpropagate():
    hand = _hand("xhand")
    z = hand.preset("open")[None].repeat(2, 1).requires_grad_(True)
    wrist = torch.eye(4).repeat(2, 1, 1)
    wrist[:, :3, 3] = 1.0
    state = hand.forward_kinematics(hand.joints_from_actuated(z), wrist)
    ball = Ball([0.0, 0.0, 0.0], 0.03, count=100)
    energy = terms.object_in_hand(hand, state, ball.surface_points) + terms.hand_in_object(
        hand, state, ball
    )
    assert energy.tolist() == [0.0, 0.0]
    (grad,) = torch.autograd.grad(energy.sum(), z)
    assert grad.abs().max() == 0.0


def test_deepest_penetration_and_its_link():
    distance = torch.tensor([[0.01, -0.002, -0.004], [0.01, 0.02, 0.0], [-0.001, 0.0, 0.0]])
    depth, owner = deepest_penetration(distance, torch.tensor([0, 1, 2]))
    assert torch.allclose(depth, torch.tensor([0.004, 0.0, 0.001]))
    assert owner.tolist() == [2, -1, 0]
    # Object samples against the hand: candidate 2 is deeper that way; ties go to the hand side.
    into_hand = (torch.tensor([0.001, 0.0, 0.003]), torch.tensor([1, -1, 1]))
    names = penetration_link((depth, owner), into_hand, ["palm", "index", "thumb"])
    assert names == ["thumb", "", "index"]
