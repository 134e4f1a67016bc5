"""BODex's upper level: the step rule, the staged run and its keyframes."""

from __future__ import annotations

import math

import pytest
import torch
from sdx_gen_bodex.bilevel import (
    BilevelConfig,
    _Problem,
    bilevel,
    joint_group_labels,
    qp_energy,
)

from sdx.generation.optim import GroupNormalizedDescent
from sdx.generation.seeds import hull_seeds
from sdx.hands import load_hand
from sdx.objects.batch import ObjectBatch
from sdx.registry import get_plugin
from sdx.testing import AnalyticBall as Ball
from sdx.transforms import matrix_to_6d

SEEDER = get_plugin("sdx.generators", "bodex").seeder_config


@pytest.fixture(scope="module")
def xhand():
    torch.set_num_threads(1)
    return load_hand("xhand")


@pytest.fixture(scope="module")
def ball():
    return Ball(0.04)


def test_step_rule_takes_unit_group_steps_with_momentum_and_decay():
    # f(x) = ½‖x − c‖² with the optimum far away: every step is the full normalised one.
    groups = torch.tensor([0, 0, 0, 1, 1])
    size = torch.tensor([0.001, 0.001, 0.001, 0.01, 0.01], dtype=torch.float64)
    rule = GroupNormalizedDescent(groups, size, decay=0.95, decay_every=50)
    x = torch.zeros(2, 5, dtype=torch.float64)
    optimum = torch.tensor(
        [[3.0, 4.0, 0.0, 100.0, 0.0], [0.0, 0.0, -1.0, 0.0, -7.0]], dtype=torch.float64
    )
    unit = optimum / torch.stack(
        [optimum[:, :3].norm(dim=-1)] * 3 + [optimum[:, 3:].norm(dim=-1)] * 2, dim=1
    )
    moved = []
    for _ in range(120):
        new = rule.step(x, x - optimum)
        moved.append(new - x)
        x = new
    # The first step is half a unit step per group (m = d / 2), along the descent direction.
    assert torch.allclose(moved[0], 0.5 * size * unit, atol=1e-15)
    # m_k = (0.9 m_{k−1} + d) / 2 along a fixed direction: |m_k| = Σ 0.5 · 0.45^i → 0.5 / 0.55.
    assert torch.allclose(moved[1], (0.5 + 0.45 * 0.5) * size * unit, atol=1e-15)
    steady = 0.5 / 0.55
    assert torch.allclose(moved[48], steady * size * unit, atol=1e-12)
    # Step k moves x_k to x_{k+1}, BODex's iteration k + 1, whose size is decayed
    # ⌊k / 50⌋ times: steps 1–49 at the start size, 50–99 at 0.95 of it, then 0.95².
    assert torch.allclose(moved[49], 0.95 * steady * size * unit, atol=1e-12)
    assert torch.allclose(moved[99], 0.95**2 * steady * size * unit, atol=1e-12)


def test_step_rule_caps_the_whole_step_by_the_narrowest_range():
    rule = GroupNormalizedDescent(
        torch.tensor([0, 1]),
        torch.tensor([1.0, 1.0]),
        cap=torch.tensor([torch.inf, 0.25]),
    )
    step = rule.step(torch.zeros(1, 2), torch.tensor([[-1.0, -1.0]]))
    # m = (0.5, 0.5); the second entry may not exceed 0.25, so the whole step halves.
    assert torch.allclose(step, torch.tensor([[0.25, 0.25]]))


def test_joint_groups_are_the_hand_yaml_fingers(xhand):
    labels = joint_group_labels(xhand, "fingers")
    fingers = {
        name: int(label) for name, label in zip(xhand.actuated_names, labels.tolist(), strict=True)
    }
    assert len(set(labels.tolist())) == 5  # thumb, index, middle, ring, little
    assert fingers["right_index_bend"] == fingers["right_index_2"] != fingers["right_mid_1"]
    assert set(joint_group_labels(xhand, "all").tolist()) == {0}


@pytest.fixture(scope="module")
def short_run(xhand, ball):
    generator = torch.Generator().manual_seed(0)
    seeds = hull_seeds(xhand, ball, 4, generator, SEEDER)
    config = BilevelConfig(iterations=60, object_points=128)
    return (
        seeds,
        config,
        bilevel(xhand, ObjectBatch.single(ball, len(seeds)), seeds, [generator], config),
    )


def test_a_short_run_lowers_the_qp_error(xhand, ball, short_run):
    seeds, config, refined = short_run
    problem = _Problem(xhand, ObjectBatch.single(ball, 4), config, ball.surface_points[:128])
    x = torch.cat([seeds.wrist[:, :3, 3], matrix_to_6d(seeds.wrist[:, :3, :3]), seeds.actuated], 1)
    with torch.no_grad():
        grasp = problem.grasp(problem.state(x))
        forces = problem.qp.solve(grasp, problem.targets)
        before = qp_energy(grasp.double(), forces, problem.targets.double()).sqrt().amax(-1)
    assert refined.records["qp_error"].mean() < 0.8 * before.mean()


def test_stages_give_distinct_keyframes_and_the_source_squeeze(xhand, short_run):
    _, _, refined = short_run
    assert not torch.allclose(refined.pregrasp_wrist, refined.wrist)
    grasp = xhand.joints_from_actuated(refined.actuated)
    assert not torch.allclose(refined.pregrasp_joints, grasp)
    # BODex plan_batch_env.py: squeeze joints = 2 · grasp − pregrasp (the wrist stays at the grasp).
    assert torch.allclose(refined.squeeze_joints, 2 * grasp - refined.pregrasp_joints, atol=1e-6)


def test_the_pregrasp_is_the_pose_where_the_last_stage_starts(xhand, ball, monkeypatch):
    # Record the iterate each stage saw; the pregrasp is the first one of stage 2.
    seen = []
    original = _Problem.gradient

    def gradient(self, x):
        seen.append((self.stage, x.clone()))
        return original(self, x)

    monkeypatch.setattr(_Problem, "gradient", gradient)
    generator = torch.Generator().manual_seed(1)
    seeds = hull_seeds(xhand, ball, 2, generator, SEEDER)
    refined = bilevel(
        xhand,
        ObjectBatch.single(ball, len(seeds)),
        seeds,
        [generator],
        BilevelConfig(iterations=20, object_points=64),
    )
    stages = [stage for stage, _ in seen]
    assert stages == [0] * 11 + [1] * 4 + [2] * 5  # progress k / 20 against 0.6 and 0.8
    first_last_stage = seen[15][1]
    assert torch.allclose(refined.pregrasp_wrist[:, :3, 3], first_last_stage[:, :3])
    assert torch.allclose(
        xhand.actuated_from_joints(refined.pregrasp_joints), first_last_stage[:, 9:], atol=1e-6
    )
    assert math.isclose(len(seen), 20)


@pytest.mark.parametrize("hand_name", ["xhand", "ezgripper"])
def test_the_worst_self_collision_pair_matches_the_dense_definition(hand_name):
    # The sparse term (overlapping pairs found without autograd) against
    # max(0, max over pairs that may collide of r_i + r_j − ‖c_i − c_j‖ + a_ij), with gradient.
    from sdx_gen_bodex.bilevel import rest_activation, self_collision_worst

    from sdx.hands import load_hand

    hand = load_hand(hand_name, dtype=torch.float64)
    generator = torch.Generator().manual_seed(0)
    span = hand.actuated_upper - hand.actuated_lower
    z0 = hand.actuated_lower + span * torch.rand(
        64, hand.actuated_dof, generator=generator, dtype=hand.dtype
    )
    activation = rest_activation(hand, 0.002)

    def dense(state):
        c, r = state.sphere_centers, hand.sphere_radii
        overlap = r[:, None] + r[None, :] - torch.cdist(c, c) + activation
        overlap = overlap.masked_fill(~hand.sphere_pair_mask, -torch.inf)
        return overlap.flatten(1).amax(-1).clamp(min=0)

    results = []
    for term in (lambda s: self_collision_worst(hand, s, activation), dense):
        z = z0.clone().requires_grad_(True)
        value = term(hand.forward_kinematics(hand.joints_from_actuated(z), None))
        value.sum().backward()
        results.append((value.detach(), z.grad))
    (sparse, sparse_grad), (reference, reference_grad) = results
    assert (reference > 0).sum() >= 8
    torch.testing.assert_close(sparse, reference, rtol=1e-7, atol=1e-10)
    torch.testing.assert_close(sparse_grad, reference_grad, rtol=1e-5, atol=1e-6)
