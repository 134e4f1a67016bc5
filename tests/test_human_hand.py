"""The human hand model: published bone lengths, joint semantics, plausibility and the keypoint fit."""

from __future__ import annotations

import math

import pytest
import torch

from sdx.human import JOINT_NAMES, HumanHand, human_keypoints
from sdx.human.hand import GRASP_TYPES, JOINT_LIMITS, bone_lengths
from sdx.human.rotations import axis_angle_matrix, homogeneous


@pytest.fixture(scope="module")
def hand() -> HumanHand:
    return HumanHand(dtype=torch.float64)


def random_wrist(batch: int, seed: int) -> torch.Tensor:
    g = torch.Generator().manual_seed(seed)
    rotation = axis_angle_matrix(torch.randn(batch, 3, generator=g, dtype=torch.float64))
    return homogeneous(rotation, 0.3 * torch.randn(batch, 3, generator=g, dtype=torch.float64))


def random_angles(hand: HumanHand, batch: int, seed: int, share: float = 1.0) -> torch.Tensor:
    """Uniform angles in the middle `share` of every joint range."""
    g = torch.Generator().manual_seed(seed)
    u = torch.rand(batch, len(JOINT_NAMES), generator=g, dtype=torch.float64)
    mid, half = (hand.lower + hand.upper) / 2, (hand.upper - hand.lower) / 2
    return mid + (2 * u - 1) * half * share


def test_rest_bones_are_the_published_lengths(hand):
    lengths = hand.rest_bone_lengths() * 1000  # mm, bone ending at keypoints 1..20
    # MANO mean shape, wrist to the first keypoint of each finger.
    assert lengths[[0, 4, 8, 12, 16]].tolist() == pytest.approx(
        [38.6, 90.6, 94.7, 86.1, 81.8], abs=1e-6
    )
    # Buryanov & Kotiuk 2010: proximal, middle, distal + soft tip (index), thumb metacarpal etc.
    assert lengths[[5, 6, 7]].tolist() == pytest.approx([39.8, 22.4, 15.8 + 3.8], abs=1e-6)
    assert lengths[[1, 2, 3]].tolist() == pytest.approx([46.2, 31.6, 21.7 + 5.7], abs=1e-6)
    assert lengths[[17, 18, 19]].tolist() == pytest.approx([32.6, 18.1, 16.0 + 3.7], abs=1e-6)


def test_ranges_are_the_aaos_ranges_in_radians():
    limits = dict(zip(JOINT_NAMES, JOINT_LIMITS, strict=True))
    assert limits["index_mcp_flexion"] == pytest.approx((math.radians(-45), math.radians(90)))
    assert limits["middle_pip_flexion"] == pytest.approx((0.0, math.radians(100)))
    assert limits["thumb_cmc_abduction"] == pytest.approx((0.0, math.radians(70)))
    assert limits["thumb_ip_flexion"] == pytest.approx((math.radians(-20), math.radians(80)))


def test_fk_is_batched_and_follows_the_wrist(hand):
    wrist, angles = random_wrist(5, 0), random_angles(hand, 5, 1)
    world = hand.keypoints(wrist, angles)
    local = hand.local_keypoints(angles)
    expected = local @ wrist[:, :3, :3].transpose(1, 2) + wrist[:, None, :3, 3]
    assert world.shape == (5, 21, 3)
    assert torch.allclose(world, expected, atol=1e-12)
    one = torch.stack([hand.keypoints(wrist[i : i + 1], angles[i : i + 1])[0] for i in range(5)])
    assert torch.allclose(world, one, atol=1e-12)
    assert torch.allclose(human_keypoints(wrist, angles, hand), world)
    # Rotations keep every bone at its rest length.
    assert torch.allclose(bone_lengths(world), hand.rest_bone_lengths().expand(5, -1), atol=1e-9)


def test_flexion_curls_toward_the_palm_and_abduction_goes_radial(hand):
    base = torch.zeros(1, 20, dtype=torch.float64)
    flexed, abducted = base.clone(), base.clone()
    flexed[0, JOINT_NAMES.index("index_mcp_flexion")] = math.radians(60)
    abducted[0, JOINT_NAMES.index("index_mcp_abduction")] = math.radians(15)
    tip0 = hand.local_keypoints(base)[0, 8]
    palm_side = hand.approach_local.double()
    assert float((hand.local_keypoints(flexed)[0, 8] - tip0) @ palm_side) > 0.03
    assert float(hand.local_keypoints(abducted)[0, 8, 1] - tip0[1]) > 0.01  # +y is the thumb side
    identity = torch.eye(4, dtype=torch.float64)[None]
    assert hand.approach(identity)[0].tolist() == [0.0, 0.0, -1.0]
    assert hand.fingers_axis(identity)[0].tolist() == [1.0, 0.0, 0.0]


def test_presets_are_plausible_and_the_pinch_closes_thumb_on_index(hand):
    for name in ("flat", "open", *GRASP_TYPES):
        check = hand.plausibility(hand.preset(name)[None])
        assert bool(check.plausible), name
    pinch = hand.local_keypoints(hand.preset("pinch")[None])[0]
    assert float((pinch[4] - pinch[8]).norm()) < 0.03  # thumb tip meets the index tip
    opened = hand.local_keypoints(hand.preset("open")[None])[0]
    assert float((opened[4] - opened[8]).norm()) > 0.08


def test_plausibility_flags_each_failure(hand):
    angles = hand.preset("open")[None].repeat(3, 1)
    angles[0, JOINT_NAMES.index("middle_pip_flexion")] = math.radians(130)  # beyond 100°
    crossed = angles[2]
    crossed[JOINT_NAMES.index("index_mcp_abduction")] = math.radians(-20)
    crossed[JOINT_NAMES.index("middle_mcp_abduction")] = math.radians(20)  # index crosses middle
    keypoints = hand.local_keypoints(hand.clamp(angles))
    keypoints[1, 8] = keypoints[1, 7] + (keypoints[1, 8] - keypoints[1, 7]) * 1.6  # stretched tip
    check = hand.plausibility(angles, keypoints)
    assert check.plausible.tolist() == [False, False, False]
    assert float(check.joint_range_violation[0]) == pytest.approx(math.radians(30), abs=1e-9)
    assert float(check.bone_length_error[1]) == pytest.approx(0.6, abs=1e-6)
    assert float(check.finger_overlap[2]) > 0.002
    assert float(hand.plausibility(hand.preset("power")[None]).finger_overlap[0]) == 0.0


def test_fit_recovers_a_pose_from_its_keypoints(hand):
    wrist, angles = random_wrist(6, 3), random_angles(hand, 6, 4, share=0.6)
    target = hand.keypoints(wrist, angles)
    fit = hand.fit(target, steps=250)
    assert float(fit.residual.max()) < 0.003  # m, mean keypoint error
    assert torch.allclose(hand.keypoints(fit.wrist, fit.angles), target, atol=0.01)
    assert bool(((fit.angles >= hand.lower - 1e-9) & (fit.angles <= hand.upper + 1e-9)).all())
