"""The Shadow and Allegro grasp types are Dexonomy's own annotations, read in its MJCF joint order
and signs: where an annotation gives a contact point in the hand frame, that point lies on the
link it names, on sdx's hand at the ported preset. A wrong joint sign or order moves it by
centimetres (the point's root frame is the hand.yaml `dexgraspbench` root)."""

from __future__ import annotations

import pytest
import torch
from sdx_gen_dexonomy.grasp_types import hand_templates

from sdx.hands import load_hand

# (template, link, xyz in the MJCF root frame): JYChen18/Dexonomy @ d561ff9,
# assets/hand/<hand>/raw_anno/<N_Name>.yaml, `contact` entries given as points with normals.
ANNOTATED = {
    "shadow": [
        ("tip_pinch", "ffdistal", (0.037841, -0.079346, 0.142546)),  # 24_Tip_Pinch
        ("tip_pinch", "thdistal", (0.038784, -0.080643, 0.121956)),
        ("tripod", "ffdistal", (0.041675, -0.072059, 0.151972)),  # 14_Tripod
        ("tripod", "mfdistal", (0.019518, -0.073991, 0.141528)),
        ("tripod", "thdistal", (0.052719, -0.082643, 0.118956)),
        ("lateral", "ffmiddle", (0.042081, -0.045732, 0.146085)),  # 16_Lateral
        ("lateral", "thdistal", (0.062602, -0.039107, 0.143404)),
        ("large_diameter", "thdistal", (0.032917, -0.079115, 0.102484)),  # 1_Large_Diameter
        ("large_diameter", "thmiddle", (0.037026, -0.055621, 0.086727)),
    ],
    "allegro": [
        ("lateral", "link_1.0", (0.009689, -0.058285, 0.027560)),  # 16_Lateral
        ("lateral", "link_15.0_tip", (-0.000792, -0.094278, 0.044641)),
        (
            "prismatic_4_finger",
            "link_3.0_tip",
            (0.055188, -0.045546, 0.095154),
        ),  # 6_Prismatic_4_Finger
        ("prismatic_4_finger", "link_7.0_tip", (0.057487, 0.003362, 0.094700)),
        ("prismatic_4_finger", "link_11.0_tip", (0.054531, 0.050076, 0.094640)),
        ("prismatic_4_finger", "link_15.0_tip", (-0.013608, -0.014715, 0.102877)),
        ("large_diameter", "link_14.0", (-0.048973, -0.032649, 0.052937)),  # 1_Large_Diameter
        ("large_diameter", "link_15.0_tip", (-0.016611, -0.006199, 0.085653)),
    ],
}
TOLERANCE = {"shadow": 0.004, "allegro": 0.002}
"""m. Measured over every annotated point (Shadow 93, at most 3.0 mm; Allegro 31, at most
0.8 mm): sdx's collision primitives are not Menagerie's meshes."""


@pytest.mark.parametrize("name", sorted(ANNOTATED))
def test_annotated_contacts_lie_on_their_links(name):
    hand = load_hand(name)
    templates = {t.name: t for t in hand_templates(hand)}
    palm_from_root = torch.linalg.inv(
        torch.as_tensor(hand.config.dexgraspbench.root_from_palm, dtype=hand.dtype)
    )
    for template, link, xyz in ANNOTATED[name]:
        joints = hand.joints_from_actuated(templates[template].joints[None])
        state = hand.forward_kinematics(joints)
        point = palm_from_root[:3, :3] @ torch.tensor(xyz, dtype=hand.dtype) + palm_from_root[:3, 3]
        distance = hand._primitive_distances(state, point[None, None])[0, 0]
        on_link = torch.tensor([owner == link for owner in hand.primitive_links])
        gap = float(distance[on_link].abs().min())
        assert gap <= TOLERANCE[name], f"{template}: {link} is {1000 * gap:.1f} mm from the point"


def test_every_numbered_dexonomy_type_is_ported():
    assert len(hand_templates(load_hand("shadow"))) == 33
    assert len(hand_templates(load_hand("allegro"))) == 7
