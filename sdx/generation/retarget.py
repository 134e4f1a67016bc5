"""Retargeting: a human pre-grasp (21 keypoints) to an open pre-grasp seed of any hand.

For each human seed, wrist pose T and actuated joints θ of the robot solve (batched, Adam)

    min  Σ_i w_i ‖x̄ᴴ_i − T xᴿ_i(θ)‖²  +  λ_dir L_dir  +  λ_pinch L_pinch  +  λ_ψ ‖θ − g_ψ(Xᴴ)‖²  +  λ_self L_self

(SynManDex's least-squares solve with GeoRT-style terms; docs/human-prior.md). x̄ᴴ are the
human keypoints scaled about the human wrist to the robot hand's size; xᴿ the robot keypoints
the hand.yaml maps; L_dir the misalignment of each finger's wrist-to-tip direction; L_pinch
keeps thumb–finger distances the human pinches (< 3 cm) at the human's distance; L_self is the
sphere self-collision of the robot. g_ψ(Xᴴ), which also starts the solve, is one of two maps
(`RetargetConfig.joint_map`):

- "flexion" (the default): each human finger's flexion (its share of its flexion range) placed
  on the robot finger's joints between the hand's open and closed presets; sdx's hand-written map.
- "geort": GeoRT's learned map from the human fingertips to the robot's finger joints, trained
  per hand with its direction, coverage, flatness, pinch and self-collision losses
  (`sdx.generation.geort`), the map SynManDex defines. It is not the default yet: on the quick
  XHand bench it closes and lifts no more often, and it retargets the human thumb as it is
  (a human pre-grasp's thumb, barely opposed, lands near XHand's flat thumb where the open
  preset opposes it); docs/methods.md has the figures.

The result is deliberately incomplete: an open seed near the object that grounding completes.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import torch

from sdx.errors import UserError
from sdx.generation import terms
from sdx.generation.geort import GeoRTConfig, geort_joints
from sdx.generation.seeds import Seeds
from sdx.hands.config import HUMAN_FINGERS, KEYPOINT_NAMES
from sdx.transforms import homogeneous, matrix_from_6d, matrix_to_6d

TIP_INDEX = {f: KEYPOINT_NAMES.index(f"{f}_tip") for f in HUMAN_FINGERS}
PINCH_DISTANCE = 0.03
"""m: human thumb–finger tip distances below this are pinches the robot must keep."""


@dataclass(frozen=True)
class RetargetConfig:
    steps: int = 150
    """Adam iterations."""
    lr_translation: float = 2e-3
    lr_rotation: float = 1e-2
    lr_joints: float = 3e-2
    tip_weight: float = 2.0
    """w_i for fingertip keypoints (others 1)."""
    w_dir: float = 0.01
    w_pinch: float = 10.0
    w_prior: float = 0.01
    """λ_ψ on ‖θ − g_ψ(Xᴴ)‖² (rad²)."""
    w_self: float = 10.0
    joint_map: str = "flexion"
    """g_ψ: "flexion" (sdx's map between the open and closed presets) or "geort" (GeoRT's learned
    map, `sdx.generation.geort`)."""
    geort: GeoRTConfig = field(default_factory=GeoRTConfig)
    """Training settings of the "geort" map (trained once per hand and cached)."""


JOINT_MAPS = ("flexion", "geort")


def check_joint_map(name: str) -> str:
    """ "" for a known retargeting map, else the sentence that says what is wrong."""
    if name in JOINT_MAPS:
        return ""
    return (
        f"retargeting joint_map {name!r} is not one of {', '.join(JOINT_MAPS)}; use one of those."
    )


def hand_scale(hand, human) -> float:
    """Robot-to-human size ratio: mean wrist-to-fingertip distance at the hands' straight poses,
    over the fingertips both have."""
    tips = [f for f in HUMAN_FINGERS if f"{f}_tip" in hand.keypoint_names]
    if "wrist" not in hand.keypoint_names or not tips:
        raise UserError(
            f"hand {hand.name!r} maps no wrist and fingertip keypoints in {hand.config.path}; "
            "add `keypoints` to use human-prior methods."
        )
    robot = hand.forward_kinematics(torch.zeros(1, hand.dof, dtype=hand.dtype)).keypoints[0]
    wrist = robot[hand.keypoint_names.index("wrist")]
    robot_len = torch.stack(
        [(robot[hand.keypoint_names.index(f"{f}_tip")] - wrist).norm() for f in tips]
    ).mean()
    human_kp = human.local_keypoints(torch.zeros(1, human.num_joints, dtype=torch.float64))[0]
    human_len = torch.stack([human_kp[TIP_INDEX[f]].norm() for f in tips]).mean()
    return float(robot_len / human_len)


def finger_joint_map(hand) -> dict[str, list[int]]:
    """Human finger -> indices (actuated space) of the robot joints that move that finger's links."""
    child_of = {j.name: j.child for j in hand.config.urdf.joints}
    out: dict[str, list[int]] = {}
    for finger, links in hand.config.fingers.items():
        out[finger] = [i for i, name in enumerate(hand.actuated_names) if child_of[name] in links]
    return out


def joint_prior(hand, human_angles: torch.Tensor | None, human) -> torch.Tensor:
    """g_ψ(Xᴴ): (n, A) robot actuated joints from each human finger's flexion share."""
    open_z, closed_z = hand.preset("open"), hand.preset("closed")
    n = 1 if human_angles is None else human_angles.shape[0]
    z = open_z.expand(n, -1).clone()
    if human_angles is None:
        return z
    lower, upper = human.lower.to(human_angles), human.upper.to(human_angles)
    for finger, joints in finger_joint_map(hand).items():
        f = HUMAN_FINGERS.index(finger)
        flex = slice(4 * f + 1, 4 * f + 4)  # the finger's three flexion-type angles
        share = (
            ((human_angles[:, flex] - lower[flex]) / (upper[flex] - lower[flex]))
            .mean(-1)
            .clamp(0, 1)
        )
        for j in joints:
            z[:, j] = open_z[j] + share.to(z) * (closed_z[j] - open_z[j])
    return z


def palm_axes(approach: torch.Tensor, fingers: torch.Tensor) -> torch.Tensor:
    """(3, 3) columns: the approach, the fingers axis made orthogonal to it, their cross product."""
    fingers = torch.nn.functional.normalize(fingers - (fingers @ approach) * approach, dim=0)
    return torch.stack([approach, fingers, torch.linalg.cross(approach, fingers)], dim=1)


def _initial_wrist(hand, human_kp: torch.Tensor, human_wrist: torch.Tensor, human) -> torch.Tensor:
    """Robot palm poses aligning its approach / fingers axes with the human's, wrists coincident."""
    dtype = hand.dtype
    a_h, f_h = human.approach(human_wrist).to(dtype), human.fingers_axis(human_wrist).to(dtype)
    world = torch.stack([a_h, f_h, torch.linalg.cross(a_h, f_h)], dim=2)
    local = palm_axes(
        torch.as_tensor(hand.config.approach, dtype=dtype),
        torch.as_tensor(hand.config.fingers_axis, dtype=dtype),
    )
    rotation = world @ local.T
    robot0 = hand.forward_kinematics(torch.zeros(1, hand.dof, dtype=dtype)).keypoints[0]
    wrist_local = robot0[hand.keypoint_names.index("wrist")]
    translation = human_kp[:, 0].to(dtype) - rotation @ wrist_local
    return homogeneous(rotation, translation)


def retarget(
    hand,
    human_keypoints: torch.Tensor,
    human_wrist: torch.Tensor,
    human_angles: torch.Tensor | None,
    human,
    config: RetargetConfig | None = None,
    scale: float | None = None,
) -> Seeds:
    """Robot seeds (n) for human keypoints (n, 21, 3) with their hand-frame poses (n, 4, 4).

    `scale` overrides the robot-to-human size ratio (1.0 for keypoints that came from the robot itself).
    """
    config = config or RetargetConfig()
    dtype = hand.dtype
    scale = hand_scale(hand, human) if scale is None else scale
    kp_h = human_keypoints.to(dtype)
    kp_h = kp_h[:, :1] + scale * (kp_h - kp_h[:, :1])  # x̄ᴴ: scaled about the human wrist
    target = kp_h[:, hand.keypoint_indices]  # (n, K, 3) the keypoints the robot has
    weights = torch.tensor(
        [config.tip_weight if name.endswith("_tip") else 1.0 for name in hand.keypoint_names],
        dtype=dtype,
    )
    tips = [
        (f, hand.keypoint_names.index(f"{f}_tip"))
        for f in HUMAN_FINGERS
        if f"{f}_tip" in hand.keypoint_names
    ]
    wrist_k = hand.keypoint_names.index("wrist")
    human_dirs = torch.nn.functional.normalize(
        torch.stack([kp_h[:, TIP_INDEX[f]] - kp_h[:, 0] for f, _ in tips], 1), dim=-1
    )
    pinch_pairs = [
        (i, j)
        for i, (f, _) in enumerate(tips)
        for j, (g, _) in enumerate(tips)
        if f == "thumb" and g != f
    ]
    pinch_human = (
        torch.stack(
            [
                (kp_h[:, TIP_INDEX[tips[i][0]]] - kp_h[:, TIP_INDEX[tips[j][0]]]).norm(dim=-1)
                for i, j in pinch_pairs
            ],
            1,
        )
        if pinch_pairs
        else None
    )

    if config.joint_map == "geort":
        wrist_h = human_wrist.to(torch.float64)
        local = (human_keypoints.to(torch.float64) - wrist_h[:, None, :3, 3]) @ wrist_h[:, :3, :3]
        z_prior = geort_joints(hand, local, config.geort, human, scale)
    elif config.joint_map == "flexion":
        angles = None if human_angles is None else human_angles.to(dtype)
        z_prior = joint_prior(hand, angles, human).expand(kp_h.shape[0], -1)
    else:
        raise UserError(check_joint_map(config.joint_map))
    wrist0 = _initial_wrist(hand, human_keypoints, human_wrist.to(dtype), human)
    t = wrist0[:, :3, 3].clone().requires_grad_(True)
    r = matrix_to_6d(wrist0[:, :3, :3]).clone().requires_grad_(True)
    z = z_prior.clone().requires_grad_(True)
    optimizer = torch.optim.Adam(
        [
            {"params": [t], "lr": config.lr_translation},
            {"params": [r], "lr": config.lr_rotation},
            {"params": [z], "lr": config.lr_joints},
        ]
    )
    for _ in range(config.steps):
        optimizer.zero_grad(set_to_none=True)
        state = hand.forward_kinematics(
            hand.joints_from_actuated(z), homogeneous(matrix_from_6d(r), t)
        )
        kp_r = state.keypoints
        loss = (weights * ((kp_r - target) ** 2).sum(-1)).sum(-1)
        robot_dirs = torch.nn.functional.normalize(
            torch.stack([kp_r[:, k] - kp_r[:, wrist_k] for _, k in tips], 1), dim=-1
        )
        loss = loss + config.w_dir * (1 - (robot_dirs * human_dirs).sum(-1)).sum(-1)
        if pinch_human is not None:
            pinch_robot = torch.stack(
                [(kp_r[:, tips[i][1]] - kp_r[:, tips[j][1]]).norm(dim=-1) for i, j in pinch_pairs],
                1,
            )
            pinched = (pinch_human < PINCH_DISTANCE).to(dtype)
            loss = loss + config.w_pinch * (pinched * (pinch_robot - pinch_human) ** 2).sum(-1)
        loss = (
            loss
            + config.w_prior * ((z - z_prior) ** 2).sum(-1)
            + config.w_self * terms.self_collision(hand, state)
        )
        loss.sum().backward()
        optimizer.step()
        with torch.no_grad():
            z.copy_(hand.clamp_actuated(z))
    wrist = homogeneous(matrix_from_6d(r.detach()), t.detach())
    return Seeds(wrist=wrist, actuated=z.detach(), human_keypoints=human_keypoints.to(dtype))
