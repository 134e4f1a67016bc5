"""Human-likeness, a computed proxy on a 1–5 scale (no human raters here; label it as a proxy).

For a robot grasp and a human pre-grasp of the same object (its seed, or for methods without a
seed the best-matching of the prior's samples for that object), three agreements in [0, 1]:

- orientation o = 1 − (∠(approach_R, approach_H) + ∠(fingers_R, fingers_H)) / π, clipped;
- placement p = 1 − d / 5 cm, clipped, d = distance of the robot palm centre from the human
  approach line through the human palm centre (the pre-grasp is retreated along that line);
- posture a = 1 − mean_f |curl_R,f − curl_H,f| / 0.5, clipped, over fingers both hands map, with
  curl = 1 − ‖tip − base‖ / (length of the keypoint chain from base to tip);

score = 1 + 4 (o + p + a) / 3. Inputs are in the object frame.
"""

from __future__ import annotations

import math

import torch

from sdx.hands.config import HUMAN_FINGERS, KEYPOINT_NAMES

PLACEMENT_SCALE = 0.05
"""m at which placement agreement reaches 0."""
CURL_SCALE = 0.5
"""Curl difference at which posture agreement reaches 0."""
PALM_KEYPOINTS = ("wrist", "index_mcp", "middle_mcp", "ring_mcp", "little_mcp")
CHAINS = {
    f: ([f"{f}_cmc"] if f == "thumb" else [])
    + [f"{f}_mcp"]
    + ([f"{f}_ip"] if f == "thumb" else [f"{f}_pip", f"{f}_dip"])
    + [f"{f}_tip"]
    for f in HUMAN_FINGERS
}


def _curls(keypoints: torch.Tensor, names: list[str]) -> dict[str, torch.Tensor]:
    """Per finger (B,) curl from keypoints (B, K, 3) named `names`; fingers lacking a base or tip are left out."""
    out = {}
    for finger, chain in CHAINS.items():
        present = [names.index(k) for k in chain if k in names]
        if len(present) < 2 or chain[-1] not in names:
            continue
        pts = keypoints[:, present]
        length = (pts[:, 1:] - pts[:, :-1]).norm(dim=-1).sum(-1).clamp(min=1e-6)
        out[finger] = 1 - (pts[:, -1] - pts[:, 0]).norm(dim=-1) / length
    return out


def _angle(a: torch.Tensor, b: torch.Tensor) -> torch.Tensor:
    return torch.acos(
        (torch.nn.functional.normalize(a, dim=-1) * torch.nn.functional.normalize(b, dim=-1))
        .sum(-1)
        .clamp(-1, 1)
    )


def human_likeness(
    robot_keypoints: torch.Tensor,
    robot_names: list[str],
    robot_approach: torch.Tensor,
    robot_fingers: torch.Tensor,
    human_keypoints: torch.Tensor,
    human_approach: torch.Tensor,
    human_fingers: torch.Tensor,
) -> torch.Tensor:
    """(B,) proxy scores in [1, 5] for robot grasps against human pre-grasps (B, 21, 3), pairwise."""
    orientation = (
        1
        - (_angle(robot_approach, human_approach) + _angle(robot_fingers, human_fingers)) / math.pi
    ).clamp(0, 1)
    robot_palm = robot_keypoints[
        :, [robot_names.index(k) for k in PALM_KEYPOINTS if k in robot_names]
    ].mean(1)
    human_palm = human_keypoints[:, [KEYPOINT_NAMES.index(k) for k in PALM_KEYPOINTS]].mean(1)
    offset = robot_palm - human_palm
    direction = torch.nn.functional.normalize(human_approach, dim=-1)
    off_line = offset - (offset * direction).sum(-1, keepdim=True) * direction
    placement = (1 - off_line.norm(dim=-1) / PLACEMENT_SCALE).clamp(0, 1)
    robot_curl = _curls(robot_keypoints, robot_names)
    human_curl = _curls(human_keypoints, list(KEYPOINT_NAMES))
    shared = [f for f in robot_curl if f in human_curl]
    if shared:
        diff = torch.stack([(robot_curl[f] - human_curl[f]).abs() for f in shared], -1).mean(-1)
        posture = (1 - diff / CURL_SCALE).clamp(0, 1)
    else:
        posture = torch.zeros_like(orientation)
    return 1 + 4 * (orientation + placement + posture) / 3


def grasp_human_likeness(
    hand,
    batch,
    human_keypoints: torch.Tensor,
    human_approach: torch.Tensor,
    human_fingers: torch.Tensor,
) -> torch.Tensor:
    """(B,) scores of a GraspBatch's grasp keyframes against human pre-grasps.

    human_keypoints (M, 21, 3) with approach and fingers axes (M, 3): M = B pairs each grasp with
    its own seed; otherwise every grasp is scored against all M and keeps its best score.
    """
    dtype = hand.dtype
    state = hand.forward_kinematics(batch.grasp_joints.to(dtype), batch.grasp_wrist.to(dtype))
    rot = batch.grasp_wrist[:, :3, :3].to(dtype)
    approach = rot @ torch.as_tensor(hand.config.approach, dtype=dtype)
    fingers = rot @ torch.as_tensor(hand.config.fingers_axis, dtype=dtype)
    kp, ha, hf = human_keypoints.to(dtype), human_approach.to(dtype), human_fingers.to(dtype)
    if kp.shape[0] == len(batch):
        return human_likeness(state.keypoints, hand.keypoint_names, approach, fingers, kp, ha, hf)
    b, m = len(batch), kp.shape[0]
    scores = human_likeness(
        state.keypoints.repeat_interleave(m, 0),
        hand.keypoint_names,
        approach.repeat_interleave(m, 0),
        fingers.repeat_interleave(m, 0),
        kp.repeat(b, 1, 1),
        ha.repeat(b, 1),
        hf.repeat(b, 1),
    )
    return scores.reshape(b, m).max(dim=1).values
