"""The sdx LEAP Hand against the published LEAP URDF, and the conformance checks.

REFERENCE holds link origins (m, in `hand_base_link`) at six joint vectors, computed with
yourdfpy from the published LEAP URDF (`leap_hand.urdf`, as shipped in BODex's cuRobo fork,
src/curobo/content/assets/robot/leap_description/urdf/, commit 063a5db); joint vectors are
given in the URDF's names j0..j15. README.md says how the model was written.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import torch

from sdx.hands import load_hand
from sdx.testing import assert_hand_conforms, assert_sapien_drives_reach_presets

HAND_YAML = Path(__file__).resolve().parents[1] / "sdx_hand_leap" / "hand.yaml"
TIPS = ("fingertip", "fingertip_2", "fingertip_3", "thumb_fingertip")

REFERENCE = [
    (
        [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        [
            [0.082105, 0.022658, -0.019522],
            [0.082105, -0.022792, -0.019522],
            [0.082105, -0.068242, -0.019522],
            [-0.082395, 0.076658, -0.006922],
        ],
    ),
    (
        [
            -0.5235,
            0.322,
            0.0918,
            0.236,
            -0.5235,
            0.322,
            0.0918,
            0.236,
            -0.5235,
            0.322,
            0.0918,
            0.236,
            0.2617,
            0.2583,
            -0.425,
            -0.535,
        ],
        [
            [0.062917, 0.046239, -0.046411],
            [0.062917, 0.000789, -0.046411],
            [0.062917, -0.044661, -0.046411],
            [-0.097217, 0.074948, -0.022235],
        ],
    ),
    (
        [
            0.0,
            0.958,
            0.6895,
            0.838,
            0.0,
            0.958,
            0.6895,
            0.838,
            0.0,
            0.958,
            0.6895,
            0.838,
            0.8725,
            0.9865,
            0.35,
            0.27,
        ],
        [
            [0.020025, 0.022658, -0.098614],
            [0.020025, -0.022792, -0.098614],
            [0.020025, -0.068242, -0.098614],
            [-0.06132, 0.043027, -0.082481],
        ],
    ),
    (
        [
            0.5235,
            1.594,
            1.2872,
            1.44,
            0.5235,
            1.594,
            1.2872,
            1.44,
            0.5235,
            1.594,
            1.2872,
            1.44,
            1.4832,
            1.7148,
            1.125,
            1.075,
        ],
        [
            [-0.044096, 0.008221, -0.08477],
            [-0.044096, -0.037229, -0.08477],
            [-0.044096, -0.082679, -0.08477],
            [-0.073881, -0.040299, -0.076643],
        ],
    ),
    (
        [
            0.262,
            1.969,
            1.349,
            0.176,
            -0.418,
            1.908,
            -0.493,
            1.612,
            0.622,
            0.876,
            0.219,
            0.304,
            0.274,
            0.827,
            0.364,
            0.442,
        ],
        [
            [-0.065075, 0.016234, -0.063667],
            [-0.01659, -0.005008, -0.095026],
            [0.042058, -0.100155, -0.091199],
            [-0.060344, 0.070202, -0.044046],
        ],
    ),
    (
        [
            1.038,
            1.703,
            0.982,
            2.015,
            -0.596,
            0.094,
            0.959,
            -0.26,
            -0.972,
            0.996,
            0.609,
            1.843,
            1.188,
            1.028,
            0.34,
            -0.543,
        ],
        [
            [-0.046617, -0.014471, -0.082114],
            [0.04955, -0.005165, -0.054549],
            [0.002953, -0.037546, -0.07369],
            [-0.061781, 0.021558, -0.093544],
        ],
    ),
]


@pytest.fixture(scope="module")
def hand():
    return load_hand(HAND_YAML, dtype=torch.float64)


def test_conforms_to_sdx():
    assert_hand_conforms(str(HAND_YAML))


def test_joint_counts(hand):
    assert (hand.dof, hand.actuated_dof) == (16, 16)


@pytest.mark.parametrize("joints, tips", REFERENCE)
def test_forward_kinematics_matches_the_published_urdf(hand, joints, tips):
    by_name = dict(zip([f"j{i}" for i in range(16)], joints, strict=True))
    q = torch.tensor([[by_name[name] for name in hand.joint_names]], dtype=torch.float64)
    poses = hand.forward_kinematics(q).link_poses
    ours = np.stack([poses[link][0, :3, 3].numpy() for link in TIPS])
    # The URDF's numbers are written to the micrometre; the reference keeps six decimals.
    np.testing.assert_allclose(ours, np.array(tips), atol=5e-6)


def test_presets_open_the_thumb_in_front_of_the_palm_and_close_it(hand):
    tip = {
        "thumb": ("thumb_fingertip", [-0.0008, -0.062, -0.0145, 1.0]),
        "middle": ("fingertip_2", [-0.0008, -0.050, 0.0145, 1.0]),
    }
    gap = {}
    for preset in ("open", "closed"):
        poses = hand.forward_kinematics(hand.joints_from_actuated(hand.preset(preset)[None]))
        points = {
            k: (poses.link_poses[link][0].numpy() @ np.array(local))[:3]
            for k, (link, local) in tip.items()
        }
        assert points["thumb"][2] < -0.05, preset  # in front of the palm (approach is -z)
        gap[preset] = np.linalg.norm(points["thumb"] - points["middle"])
    assert gap["closed"] < 0.03 < 0.08 < gap["open"]


@pytest.mark.slow
def test_sapien_drives_reach_the_presets(hand):
    assert_sapien_drives_reach_presets(hand)
