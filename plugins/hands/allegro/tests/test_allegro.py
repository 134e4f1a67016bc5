"""Golden forward-kinematics values of the sdx Allegro Hand (right) model.

Expected positions are in the frame of `base_link` (the URDF root and sdx palm_link), in
metres, derived by hand from the joint origins of the source URDF (see README.md).
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
import torch

from sdx.hands import load_hand
from sdx.testing import assert_hand_conforms, assert_sapien_drives_reach_presets

HAND_YAML = Path(__file__).resolve().parents[1] / "sdx_hand_allegro" / "hand.yaml"
TIPS = ("link_3.0_tip", "link_7.0_tip", "link_11.0_tip", "link_15.0_tip")

# Each finger: 0.0164 (abduction -> MCP) + 0.054 + 0.0384 + 0.0267 (tip) = 0.1355 m along its z.
FINGER_LENGTH = 0.0164 + 0.054 + 0.0384 + 0.0267
TILT = 0.08727  # index and ring bases are turned -/+ 5 deg about x


@pytest.fixture(scope="module")
def hand():
    return load_hand(str(HAND_YAML), dtype=torch.float64)


def tip_positions(hand, values: dict[str, float]) -> dict[str, np.ndarray]:
    q = torch.zeros(1, hand.dof, dtype=torch.float64)
    for name, value in values.items():
        q[0, hand.joint_names.index(name)] = value
    poses = hand.forward_kinematics(q).link_poses
    return {t: poses[t][0, :3, 3].numpy() for t in TIPS}


def test_joint_counts(hand):
    assert hand.dof == hand.actuated_dof == 16
    assert hand.joint_names == [f"joint_{i}.0" for i in range(16)]
    assert "little" not in hand.config.fingers
    assert not any(name.startswith("little") for name in hand.keypoint_names)


def test_zero_pose_tips(hand):
    # Index: base (0, 0.0435, -0.001542) turned -5 deg about x, so its z axis is
    # (0, sin 5deg, cos 5deg): tip = base + 0.1355 (0, 0.08716, 0.99619). Ring mirrors it in y.
    # Middle: straight up from (0, 0, 0.0007).
    s, c = math.sin(TILT), math.cos(TILT)
    tips = tip_positions(hand, {})
    np.testing.assert_allclose(
        tips["link_3.0_tip"],
        (0, 0.0435 + FINGER_LENGTH * s, -0.001542 + FINGER_LENGTH * c),
        atol=1e-6,
    )
    np.testing.assert_allclose(tips["link_7.0_tip"], (0, 0, 0.0007 + FINGER_LENGTH), atol=1e-9)
    np.testing.assert_allclose(
        tips["link_11.0_tip"],
        (0, -0.0435 - FINGER_LENGTH * s, -0.001542 + FINGER_LENGTH * c),
        atol=1e-6,
    )
    # Thumb: the joint_12.0 frame is Rz(-pi/2) Ry(-1.65806) with rows (0, 1, 0),
    # (0.08716, 0, 0.99619), (0.99619, 0, -0.08716). link_13.0 sits at R (-0.027, 0.005, 0.0399)
    # from (-0.0182, 0.019333, -0.045987) = (-0.0132, 0.056728, -0.076362); the thumb then runs
    # 0.0177 + 0.0514 + 0.0423 = 0.1114 along R z = (0, 0.99619, -0.08716) (sideways, +y).
    np.testing.assert_allclose(tips["link_15.0_tip"], (-0.0132, 0.167704, -0.086072), atol=1e-5)


def test_index_mcp_flexion_moves_the_tip_to_the_palm_side(hand):
    # joint_1.0 = pi/2 turns the 0.1191 m beyond the MCP from the link's +z to its +x. In the
    # index base frame the tip is (0.1191, 0, 0.0164); turning that by -5 deg about x:
    # (0.1191, 0.0164 sin 5deg, 0.0164 cos 5deg), plus the base (0, 0.0435, -0.001542).
    s, c = math.sin(TILT), math.cos(TILT)
    beyond = 0.054 + 0.0384 + 0.0267
    tips = tip_positions(hand, {"joint_1.0": math.pi / 2})
    np.testing.assert_allclose(
        tips["link_3.0_tip"], (beyond, 0.0435 + 0.0164 * s, -0.001542 + 0.0164 * c), atol=1e-6
    )


def test_thumb_rotation_brings_it_in_front_of_the_palm(hand):
    # joint_12.0 = pi/2 about k = -(R x axis) = (0, -0.08716, -0.99619), through the joint at
    # (-0.0182, 0.019333, -0.045987). The tip's lever at q = 0 is v = (0.005, 0.148371, -0.040085);
    # for a quarter turn v' = k x v + k (k . v) with k . v = 0.027, k x v = (0.151300, -0.004981,
    # 0.000436), so v' = (0.151300, -0.007334, -0.026461): the tip ends at (0.1331, 0.011999,
    # -0.072448), in front of the palm (+x, the approach side).
    tips = tip_positions(hand, {"joint_12.0": math.pi / 2})
    np.testing.assert_allclose(tips["link_15.0_tip"], (0.1331, 0.011999, -0.072448), atol=1e-5)


def test_palm_link_is_the_root_and_faces_plus_x(hand):
    assert hand.config.palm_link == "base_link" == hand.config.urdf.root
    np.testing.assert_allclose(hand.config.approach, (1, 0, 0))
    np.testing.assert_allclose(hand.config.fingers_axis, (0, 0, 1))
    wrist = (
        hand.forward_kinematics(torch.zeros(1, hand.dof, dtype=torch.float64))
        .keypoints[0, 0]
        .numpy()
    )
    np.testing.assert_allclose(wrist, (0, 0, -0.095), atol=1e-12)


def test_tip_spheres(hand):
    spheres = {p.link: p.size[0] for p in hand.config.urdf.primitives if p.kind == "sphere"}
    assert spheres == {tip: 0.012 for tip in TIPS}


def test_conforms():
    report = assert_hand_conforms(str(HAND_YAML))
    assert report.passed


@pytest.mark.slow
def test_sapien_drives_reach_the_presets(hand):
    pytest.importorskip("sapien")
    assert_sapien_drives_reach_presets(hand)
