"""Candidates of several objects in one batch: stacked grid SDFs answer as each object's own grid,
per-candidate object samples and tables give what each object gives alone, and
`synthesize_many` returns what `synthesize` returns object by object."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
import torch
import trimesh

from sdx.generation import synthesize, synthesize_many, terms
from sdx.hands import load_hand
from sdx.objects.batch import ObjectBatch, PlaneBatch
from sdx.objects.sdf import GridSDF
from sdx.objects.sdf_grid import SDFGridConfig, build_sdf_grid
from sdx.objects.support import SupportPlane, primitive_heights
from sdx.registry import get_plugin
from sdx.testing import AnalyticBall


@pytest.fixture(scope="module")
def grids():
    box = trimesh.creation.box(extents=(0.06, 0.04, 0.08))
    cylinder = trimesh.creation.cylinder(radius=0.03, height=0.1, sections=48)
    cylinder.apply_translation([0.01, -0.02, 0.0])
    return [build_sdf_grid(mesh, SDFGridConfig()) for mesh in (box, cylinder)]


@pytest.fixture(scope="module")
def xhand():
    return load_hand("xhand")


def test_stacked_grids_answer_as_each_grid_alone(grids):
    rng = np.random.default_rng(0)
    # Points in, near and beyond both grids (the far ones read the outside extension).
    points = torch.tensor(rng.uniform(-0.12, 0.12, (2, 500, 3)), dtype=torch.float64)
    stacked = GridSDF(grids)
    weights = torch.tensor(rng.normal(size=(2, 500, 3)))

    def run(field, x, w, grid=None):
        x = x.clone().requires_grad_(True)
        distance, gradient = field(x) if grid is None else field(x, grid)
        (distance.sum() + (gradient * w).sum()).backward()  # through the normals' Hessian too
        return distance.detach(), gradient.detach(), x.grad

    together = run(stacked, points, weights, torch.tensor([[0], [1]]))
    for g, grid in enumerate(grids):
        alone = run(GridSDF(grid), points[g : g + 1], weights[g : g + 1])
        for a, b in zip(alone, together, strict=True):
            np.testing.assert_allclose(b[g : g + 1].numpy(), a.numpy(), rtol=0, atol=1e-12)
    with pytest.raises(ValueError, match="grid index"):
        stacked(points)


def test_the_older_single_object_call_still_refines():
    from sdx.generation.ground import GroundConfig, ground
    from sdx.generation.seeds import HullSeedConfig, hull_seeds

    hand = load_hand("xhand")
    ball = AnalyticBall(0.04)
    generator = torch.Generator().manual_seed(0)
    seeds = hull_seeds(hand, ball, 2, generator, HullSeedConfig())
    refined = ground(hand, ball, seeds, generator, GroundConfig(steps=3))
    assert refined.actuated.shape == (2, hand.actuated_dof)


def test_an_object_batch_gives_each_candidate_its_own_object(grids):
    class GridObject(AnalyticBall):  # an analytic ball's other parts, with a grid SDF
        def __init__(self, grid, name):
            super().__init__(0.03)
            self.id, self.sdf_grid, self._field = name, grid, GridSDF(grid)

        def sdf(self, points):
            return self._field(points)

    box, cylinder = GridObject(grids[0], "box"), GridObject(grids[1], "cylinder")
    objects = ObjectBatch([box, cylinder], [3, 2])
    assert objects.owner.tolist() == [0, 0, 0, 1, 1] and objects.rows(1) == slice(3, 5)
    points = torch.rand(5, 7, 3, dtype=torch.float64) * 0.1 - 0.05
    distance, _ = objects.sdf(points)
    assert torch.equal(distance[:3], box.sdf(points[:3])[0])
    assert torch.equal(distance[3:], cylinder.sdf(points[3:])[0])
    # Flat points with the candidate of each point (the gap points' query).
    rows = torch.tensor([4, 0, 3, 1])
    flat, _ = objects.sdf(points[rows, 0], rows=rows)
    assert torch.equal(flat, distance[rows, 0])
    # Objects without a grid are answered one object at a time, the same way.
    balls = ObjectBatch([AnalyticBall(0.03), AnalyticBall(0.05)], [2, 3])
    d, g = balls.sdf(points)
    for b, obj in enumerate(balls.objects[i] for i in balls.owner.tolist()):
        np.testing.assert_allclose(d[b].numpy(), obj.sdf(points[b])[0].numpy(), atol=1e-12)
    assert g.shape == points.shape


def test_own_samples_and_own_tables_match_the_shared_ones(xhand):
    torch.manual_seed(0)
    joints = xhand.joints_from_actuated(
        xhand.actuated_lower + torch.rand(4, xhand.actuated_dof, dtype=xhand.dtype) * 0.5
    )
    wrist = torch.eye(4, dtype=xhand.dtype).repeat(4, 1, 1)
    wrist[:, :3, 3] = torch.tensor([0.0, -0.05, 0.02], dtype=xhand.dtype)
    state = xhand.forward_kinematics(joints, wrist)
    ball = AnalyticBall(0.05)
    samples = ball.surface_points.to(xhand.dtype)
    shared = terms.object_in_hand(xhand, state, samples)
    own = terms.object_in_hand(xhand, state, samples.expand(4, -1, -1))
    assert shared.max() > 0  # the test sees penetration
    np.testing.assert_allclose(own.numpy(), shared.numpy(), rtol=1e-6, atol=1e-9)

    plane = SupportPlane(normal=np.array([0.0, 0.6, 0.8]), offset=-0.03)
    alone = primitive_heights(xhand, state, plane)
    each = primitive_heights(xhand, state, PlaneBatch(np.tile(plane.normal, (4, 1)), [-0.03] * 4))
    np.testing.assert_allclose(each.numpy(), alone.numpy(), rtol=0, atol=1e-9)


@pytest.mark.parametrize("method", ["synmandex", "bodex", "dexgraspnet"])
def test_synthesize_many_is_synthesize_per_object(xhand, method):
    spec = get_plugin("sdx.generators", method).at_scale("quick")
    short = {"synmandex": {"steps": 12}, "bodex": {"iterations": 12}}.get(
        method, {"iterations": 12}
    )
    spec = dataclasses.replace(
        spec, refiner_config=dataclasses.replace(spec.refiner_config, **short)
    )
    objects = [AnalyticBall(0.035), AnalyticBall(0.05)]
    many = synthesize_many(xhand, objects, spec, 3, seed=1)
    assert [b.object_id for b in many] == [o.id for o in objects]
    ids = [o.id for o in objects]
    assert [b.meta["refine_batch"] for b in many] == [
        {"objects": ids, "position": g, "candidates": 6} for g in range(2)
    ]
    if method == "dexgraspnet":  # its RMSProp statistic pools the batch, as DexGraspNet's does
        assert all(np.all(b.records["rmsprop_group_size"] == 6) for b in many)
        return
    # Each object draws only from its own stream, so alone it gets the same candidates, up to
    # the round-off of products whose blocking depends on the batch size (about 1e-7 after a
    # few iterations; the margin leaves room for other CPUs' kernels).
    for obj, batch in zip(objects, many, strict=True):
        alone = synthesize(xhand, obj, spec, 3, seed=1)
        np.testing.assert_allclose(batch.grasp_joints, alone.grasp_joints, rtol=0, atol=1e-4)
        np.testing.assert_allclose(batch.grasp_wrist, alone.grasp_wrist, rtol=0, atol=1e-4)


def test_spheres_far_from_the_box_are_not_queried_and_change_nothing(xhand, tmp_path):
    """`terms.sphere_distances` queries only centres near each object's bounding box; where the
    hinge can be nonzero it reads exactly the full query, and hand_in_object, value and
    gradient, is that of querying every centre."""
    from sdx.objects.catalog import mesh_file_entry

    objects = []
    for i, extents in enumerate(((0.06, 0.04, 0.05), (0.08, 0.05, 0.03))):
        path = tmp_path / f"box_{i}.stl"
        trimesh.creation.box(extents=extents).export(path)
        objects.append(mesh_file_entry(path, f"box_{i}", "box").load())
    batch = ObjectBatch(objects, [6, 6])
    generator = torch.Generator().manual_seed(4)
    wrist = torch.eye(4).repeat(12, 1, 1)
    wrist[:, :3, :3] = torch.linalg.qr(torch.randn(12, 3, 3, generator=generator))[0]
    wrist[:, :3, 3] = torch.tensor([0.0, 0.0, 0.02]) + 0.06 * torch.randn(
        12, 3, generator=generator
    )
    share = torch.rand(12, 1, generator=generator)
    z = (
        xhand.preset("open") + share * (xhand.preset("closed") - xhand.preset("open"))
    ).requires_grad_(True)

    def state():
        return xhand.forward_kinematics(xhand.joints_from_actuated(z), wrist)

    radii = xhand.sphere_radii
    full = batch.sdf(state().sphere_centers)[0]
    fast = terms.sphere_distances(state(), batch, radii)
    queried = fast == full
    assert bool((~queried).any()) and bool(queried.any())
    assert bool(queried[full < radii + terms.BOX_SLACK / 2].all())
    assert bool((fast[~queried] > (radii + terms.BOX_SLACK).expand_as(fast)[~queried]).all())
    dense = torch.relu(radii - full).sum(-1) + terms.gap_points_in_object(
        xhand, state(), batch, full
    )
    assert dense.sum() > 1e-3  # some placements penetrate
    culled = terms.hand_in_object(xhand, state(), batch)
    assert torch.allclose(culled, dense.detach(), rtol=0, atol=1e-9)
    (g_culled,) = torch.autograd.grad(culled.sum(), z)
    dense = torch.relu(radii - batch.sdf(state().sphere_centers)[0]).sum(
        -1
    ) + terms.gap_points_in_object(xhand, state(), batch, full)
    (g_dense,) = torch.autograd.grad(dense.sum(), z)
    assert torch.allclose(g_culled, g_dense, rtol=1e-6, atol=1e-9)
