"""Grounding's force-closure margin loss and its step rule."""

from __future__ import annotations

import math

import torch

from sdx.generation import terms
from sdx.generation.force_closure import ForceClosureMargin, project_capped_simplex
from sdx.generation.optim import DecayingAdam
from sdx.metrics.force_closure import force_closure_q1


def equator(count: int = 3) -> tuple[torch.Tensor, torch.Tensor]:
    """Contacts evenly spaced on the equator of a 3 cm sphere, outward normals."""
    angle = torch.arange(count, dtype=torch.float64) * 2 * math.pi / count
    normals = torch.stack([torch.cos(angle), torch.sin(angle), torch.zeros(count)], -1)[None]
    return 0.03 * normals, normals


def test_projection_onto_the_capped_simplex_is_the_euclidean_one():
    generator = torch.Generator().manual_seed(0)
    v = torch.randn(200, 7, generator=generator, dtype=torch.float64)
    p = project_capped_simplex(v)
    assert torch.all(p >= 0) and torch.all(p.sum(-1) <= 1 + 1e-12)
    # Optimality: no feasible point of a random sample is closer to v.
    trials = torch.rand(200, 500, 7, generator=generator, dtype=torch.float64)
    trials = trials / trials.sum(-1, keepdim=True).clamp(min=1) * torch.rand(200, 500, 1)
    best = (trials - v[:, None]).norm(dim=-1).min(-1).values
    assert torch.all((p - v).norm(dim=-1) <= best + 1e-12)


def test_the_margin_is_met_exactly_when_the_grasp_can_produce_it():
    points, normals = equator(3)
    q1 = float(force_closure_q1(points, normals, friction=0.5).q1[0])
    assert 0.27 < q1 < 0.28  # the 120° equator grasp at μ 0.5 (docs/metrics.md)
    # Inside the margin the loss is zero, past Q1·√6 it cannot be.
    assert float(ForceClosureMargin(margin=0.1, iterations=300)(points, normals)) < 1e-12
    assert (
        float(ForceClosureMargin(margin=q1 * math.sqrt(6) * 1.1, iterations=300)(points, normals))
        > 1e-4
    )


def test_a_one_sided_grasp_is_pushed_toward_closure():
    normals = torch.nn.functional.normalize(
        torch.tensor([[[0.0, 0.0, 1.0], [0.1, 0.0, 1.0]]], dtype=torch.float64), dim=-1
    )
    points = torch.tensor([[[0.0, 0.0, 0.03], [0.01, 0.0, 0.03]]], dtype=torch.float64)
    points.requires_grad_(True)
    loss = ForceClosureMargin(margin=0.1)(points, normals)
    loss.backward()
    assert float(loss.detach()) > 0.01 and float(points.grad.norm()) > 0


def test_each_answer_depends_only_on_its_own_problem_and_repeats_exactly():
    points, normals = equator(4)
    generator = torch.Generator().manual_seed(1)
    batch_points = points + 0.01 * torch.randn(6, 4, 3, generator=generator, dtype=torch.float64)
    batch_normals = torch.nn.functional.normalize(
        normals + 0.3 * torch.randn(6, 4, 3, generator=generator, dtype=torch.float64), dim=-1
    )
    together = ForceClosureMargin()(batch_points, batch_normals)
    again = ForceClosureMargin()(batch_points, batch_normals)
    alone = ForceClosureMargin()(batch_points[2:3], batch_normals[2:3])
    assert torch.equal(together, again)
    assert torch.allclose(together[2:3], alone, rtol=1e-12, atol=1e-15)


def test_decaying_adam_reaches_its_final_step_size_and_settles():
    x = torch.zeros(3, requires_grad=True)
    optimizer = DecayingAdam(
        [{"params": [x], "lr": 0.1}], steps=100, final_scale=0.3, settle_fraction=0.1
    )
    assert optimizer.scale(0) == 1.0
    assert math.isclose(optimizer.scale(90), 0.3) and math.isclose(optimizer.scale(99), 0.3)
    assert 0.3 < optimizer.scale(45) < 1.0


def test_self_collision_sums_every_overlapping_pair_with_its_gradient():
    # The sparse term (cdist without autograd, then the overlapping pairs) against the dense
    # definition Σ_{i<j, may collide} relu(r_i + r_j − ‖c_i − c_j‖), value and gradient.
    from sdx.hands import load_hand

    hand = load_hand("xhand", dtype=torch.float64)
    generator = torch.Generator().manual_seed(0)
    span = hand.actuated_upper - hand.actuated_lower
    z = hand.actuated_lower + span * torch.rand(
        64, hand.actuated_dof, generator=generator, dtype=hand.dtype
    )

    def dense(hand, state):
        c, r = state.sphere_centers, hand.sphere_radii
        overlap = r[:, None] + r[None, :] - torch.cdist(c, c)
        return torch.relu(overlap * hand.sphere_pair_mask).sum(dim=(1, 2))

    values = []
    for term in (terms.self_collision, dense):
        joints = z.clone().requires_grad_(True)
        value = term(hand, hand.forward_kinematics(hand.joints_from_actuated(joints), None))
        value.sum().backward()
        values.append((value.detach(), joints.grad))
    (sparse, sparse_grad), (reference, reference_grad) = values
    assert (reference > 1e-4).sum() >= 4  # random closures make the fingers overlap
    torch.testing.assert_close(sparse, reference, rtol=1e-9, atol=1e-12)
    torch.testing.assert_close(sparse_grad, reference_grad, rtol=1e-7, atol=1e-9)
