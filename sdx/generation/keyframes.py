"""Pregrasp and squeeze keyframes from a grasp, the same rule for every optimizing method.

pregrasp: the joints moved `open_fraction` of the way back to the open preset, and the palm
backed off along its approach by `backoff` m (Dexonomy places its pregrasp 4.5 cm out);
squeeze: grasp + (grasp − pregrasp joints) × `squeeze_gain`, clamped (UltraDexGrasp's rule,
gain 1.0 for one hand).
"""

from __future__ import annotations

import torch

BACKOFF = 0.05
"""m the palm retreats along its approach for the pregrasp."""
OPEN_FRACTION = 0.5
"""Share of the way from the grasp joints back to the open preset, for the pregrasp."""
SQUEEZE_GAIN = 1.0
"""Squeeze = grasp + gain × (grasp − pregrasp), UltraDexGrasp's single-hand value."""


def make_keyframes(
    hand,
    wrist: torch.Tensor,
    actuated: torch.Tensor,
    backoff: float = BACKOFF,
    open_fraction: float = OPEN_FRACTION,
    squeeze_gain: float = SQUEEZE_GAIN,
):
    """(pregrasp wrist (B,4,4), pregrasp joints (B,dof), squeeze joints (B,dof)) for grasps
    wrist (B, 4, 4), actuated (B, A)."""
    open_z = hand.preset("open").to(actuated)
    pre_z = actuated + open_fraction * (open_z - actuated)
    squeeze_z = hand.clamp_actuated(actuated + squeeze_gain * (actuated - pre_z))
    approach = wrist[:, :3, :3] @ torch.as_tensor(hand.config.approach, dtype=wrist.dtype)
    pre_wrist = wrist.clone()
    pre_wrist[:, :3, 3] -= backoff * approach
    return pre_wrist, hand.joints_from_actuated(pre_z), hand.joints_from_actuated(squeeze_z)
