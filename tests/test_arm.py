"""UR5e model and batched IK: published kinematics, recovery of reachable poses, refusal of unreachable ones."""

from __future__ import annotations

import math

import numpy as np
import pytest
import torch

from sdx.arm import (
    IKConfig,
    ReachConfig,
    TableScene,
    check_reach,
    lift_keyframe,
    load_ur5e,
    mount_transform,
    solve_ik,
)
from sdx.registry import find_plugins
from sdx.transforms import rotation_angle_between


@pytest.fixture(scope="module")
def arm():
    return load_ur5e()


def test_zero_configuration_matches_universal_robots(arm):
    # docs/sources.md (UR5e): tool0 at (-0.8172, -0.2329, 0.0628) in UR's `base` frame, which is
    # base_link turned by pi about z.
    tool = arm.forward_kinematics(torch.zeros(1, 6, dtype=torch.float64))[0]
    assert torch.allclose(
        tool[:3, 3], torch.tensor([0.8172, 0.2329, 0.0628], dtype=torch.float64), atol=1e-9
    )
    assert arm.joint_names[2] == "ur5e_elbow_joint"
    assert torch.allclose(
        arm.upper,
        torch.tensor(
            [2 * math.pi, 2 * math.pi, math.pi, 2 * math.pi, 2 * math.pi, 2 * math.pi],
            dtype=torch.float64,
        ),
    )


def test_kinematics_match_pytorch_kinematics(arm):
    import pytorch_kinematics as pk

    chain = pk.build_serial_chain_from_urdf(arm.urdf_path.read_text(), "ur5e_tool0").to(
        dtype=torch.float64
    )
    q = (
        torch.rand(16, 6, generator=torch.Generator().manual_seed(3), dtype=torch.float64) - 0.5
    ) * 6
    tool, jacobian = arm.forward_kinematics_with_jacobian(q)
    assert torch.allclose(tool, chain.forward_kinematics(q).get_matrix(), atol=1e-6)
    assert torch.allclose(jacobian, chain.jacobian(q), atol=1e-6)


def test_ik_recovers_random_reachable_poses(arm):
    generator = torch.Generator().manual_seed(0)
    q_true = arm.lower + torch.rand(64, 6, generator=generator, dtype=torch.float64) * (
        arm.upper - arm.lower
    )
    targets = arm.forward_kinematics(q_true)
    q, success = solve_ik(arm, targets, IKConfig(), generator=generator).best()
    assert bool(success.all())
    reached = arm.forward_kinematics(q)
    assert float((reached[:, :3, 3] - targets[:, :3, 3]).norm(dim=-1).max()) <= 0.005
    assert float(rotation_angle_between(reached[:, :3, :3], targets[:, :3, :3]).max()) <= 0.05
    assert bool(((q >= arm.lower) & (q <= arm.upper)).all())


def test_ik_refuses_unreachable_poses(arm):
    targets = torch.eye(4, dtype=torch.float64).repeat(8, 1, 1)
    targets[:, 0, 3] = torch.linspace(1.2, 2.0, 8, dtype=torch.float64)  # beyond the 0.85 m reach
    solution = solve_ik(
        arm,
        targets,
        IKConfig(restarts=4, retry_rounds=1),
        generator=torch.Generator().manual_seed(0),
    )
    assert not bool(solution.converged.any())
    assert float(solution.position_error.min()) > 0.2


def test_ik_is_deterministic_for_a_seed(arm):
    targets = arm.forward_kinematics(torch.full((4, 6), 0.3, dtype=torch.float64))
    first = solve_ik(arm, targets, generator=torch.Generator().manual_seed(5)).q
    second = solve_ik(arm, targets, generator=torch.Generator().manual_seed(5)).q
    assert torch.equal(first, second)


def test_default_mount_points_fingers_out_of_the_flange():
    mount = mount_transform(None, fingers_axis=(0, 0, -1), approach=(0, 1, 0))
    assert np.allclose(mount[:3, :3] @ np.array([0, 0, -1.0]), [0, 0, 1])
    assert np.allclose(mount[:3, :3] @ np.array([0, 1.0, 0]), [1, 0, 0])
    assert np.isclose(np.linalg.det(mount[:3, :3]), 1.0)


def _top_grasp(z: float) -> torch.Tensor:
    palm = torch.eye(4, dtype=torch.float64)
    palm[:3, :3] = torch.diag(torch.tensor([1.0, -1.0, -1.0], dtype=torch.float64))
    palm[2, 3] = z
    return palm


def test_reach_check_passes_a_top_grasp_and_explains_failures(arm):
    scene = TableScene()
    mount = np.eye(4)  # palm on the flange face, fingers along the flange axis
    grasps = torch.stack([_top_grasp(0.10), _top_grasp(-0.30), _top_grasp(0.10)])
    grasps[2, 0, 3] = float("nan")
    path = torch.stack([grasps, grasps, grasps, lift_keyframe(grasps, scene.lift_height)], 1)
    result = check_reach(
        arm, scene, mount, path, None, ReachConfig(), torch.Generator().manual_seed(0)
    )
    assert result.ik_valid.tolist() == [True, False, False]
    assert result.reason[0] == ""
    assert "table" in result.reason[1] or "no IK solution" in result.reason[1]
    assert "not finite" in result.reason[2]
    assert float(result.position_error[0]) <= 0.005
    # The path ends at the lift keyframe: the tool rises by the lift height.
    tool = arm.forward_kinematics(
        result.joint_path[0, [result.keyframe_waypoint[2], result.keyframe_waypoint[3]]]
    )
    assert float(tool[1, 2, 3] - tool[0, 2, 3]) == pytest.approx(scene.lift_height, abs=0.005)


def test_reach_check_detects_the_arm_hitting_the_object(arm):
    scene = TableScene()
    grasp = _top_grasp(0.10)[None]
    path = torch.stack([grasp, grasp, grasp, lift_keyframe(grasp, 0.2)], 1)
    # A tall pillar of points right where the wrist must pass.
    z = torch.linspace(0.1, 0.6, 200, dtype=torch.float64)
    pillar = torch.stack([torch.zeros_like(z), torch.zeros_like(z), z], 1)
    result = check_reach(
        arm, scene, np.eye(4), path, pillar, ReachConfig(), torch.Generator().manual_seed(0)
    )
    assert not bool(result.ik_valid[0]) and "object" in result.reason[0]


@pytest.mark.parametrize("name", sorted(find_plugins("sdx.hands")))
def test_the_hand_mount_keeps_every_hand_in_front_of_the_flange(name):
    """A hand that declares no mount is moved out along the flange axis until none of its
    collision primitives at the open preset lies behind the flange face; a declared mount is
    used as it is."""
    from sdx.arm.scene import hand_mount
    from sdx.hands import load_hand
    from sdx.objects.support import SupportPlane, primitive_heights

    hand = load_hand(name)
    pose = hand_mount(hand)
    if hand.config.mount is not None:
        np.testing.assert_array_equal(pose, hand.config.mount)
        return
    wrist = torch.as_tensor(pose, dtype=hand.dtype)[None]
    state = hand.forward_kinematics(hand.joints_from_actuated(hand.preset("open")[None]), wrist)
    heights = primitive_heights(hand, state, SupportPlane(np.array([0.0, 0.0, 1.0]), 0.0))
    assert float(heights.min()) > -1e-6  # nothing behind the flange face
    assert float(heights.min()) < 1e-3  # and flush with it, not further out
