"""The DexGraspNet energy (Wang et al. 2023), term by term, differentiable in torch.

    E = E_fc + 100 E_dis + 100 E_pen + 10 E_spen + E_joints           (docs/design.md §4)

- E_fc = ||G n||^2 with G = [G_1 ... G_n], G_i = [I_3; [p_i]x] (6 x 3), n the stacked contact
  normals: the net force sum_i n_i and net torque sum_i p_i x n_i of unit normal forces, which
  vanish for a balanced grasp. Points in the object frame (m); with 4 contacts in DexGraspNet.
  Flipping every normal leaves it unchanged, so inward or outward normals give the same value.
- E_dis = sum_i |sdf_object(p_i)| over the contact points (m).
- E_pen = sum_j max(0, -sdf_hand(y_j)) over object surface samples y_j (m).
- E_spen = sum over ordered pairs (i, j) of hand sample points on different links of
  max(0, d - ||x_i - x_j||), d = 0.02 m (DexGraspNet's self-penetration energy on its
  penetration keypoints; both orders counted, as its pairwise sum does).
- E_joints = sum_k max(0, q_k - upper_k) + max(0, lower_k - q_k) (rad).

    >>> terms = dexgraspnet_energy(points, normals, contact_distance, object_in_hand_distance,
    ...                            keypoints, keypoint_links, joints, lower, upper)
    >>> terms["total"]    # (B,)
"""

from __future__ import annotations

from dataclasses import dataclass

import torch

SELF_PENETRATION_DISTANCE = 0.02
"""Hand sample points of different links closer than this (m) are penalised (DexGraspNet)."""


@dataclass(frozen=True)
class DexGraspNetWeights:
    """Weights of the DexGraspNet energy terms (dimensionless), docs/design.md §4."""

    force_closure: float = 1.0
    """Weight of E_fc."""
    distance: float = 100.0
    """Weight of E_dis."""
    penetration: float = 100.0
    """Weight of E_pen."""
    self_penetration: float = 10.0
    """Weight of E_spen."""
    joint_limits: float = 1.0
    """Weight of E_joints."""


def _skew(p: torch.Tensor) -> torch.Tensor:
    """(..., 3) -> (..., 3, 3) cross-product matrices [p]x."""
    zero = torch.zeros_like(p[..., 0])
    return torch.stack(
        [
            torch.stack([zero, -p[..., 2], p[..., 1]], -1),
            torch.stack([p[..., 2], zero, -p[..., 0]], -1),
            torch.stack([-p[..., 1], p[..., 0], zero], -1),
        ],
        -2,
    )


def grasp_matrix(points: torch.Tensor) -> torch.Tensor:
    """DexGraspNet's grasp matrix G = [G_1 ... G_n], G_i = [I_3; [p_i]x]: (B, n, 3) -> (B, 6, 3n)."""
    batch, count, _ = points.shape
    eye = torch.eye(3, dtype=points.dtype, device=points.device).expand(batch, count, 3, 3)
    blocks = torch.cat([eye, _skew(points)], dim=-2)  # (B, n, 6, 3)
    return blocks.permute(0, 2, 1, 3).reshape(batch, 6, 3 * count)


def force_closure_energy(
    points: torch.Tensor, normals: torch.Tensor, mask: torch.Tensor | None = None
) -> torch.Tensor:
    """E_fc = ||G n||^2: points (B, n, 3) (m, object frame), normals (B, n, 3) -> (B,).

    mask (B, n) bool drops padding contacts (their normals are zeroed).
    """
    if mask is not None:
        normals = normals * mask[..., None].to(normals.dtype)
    wrench = grasp_matrix(points) @ normals.reshape(normals.shape[0], -1, 1)
    return (wrench[..., 0] ** 2).sum(-1)


def distance_energy(contact_distance: torch.Tensor) -> torch.Tensor:
    """E_dis = sum_i |sdf_object(p_i)|: contact distances (B, n) (m) -> (B,)."""
    return contact_distance.abs().sum(-1)


def penetration_energy(object_in_hand_distance: torch.Tensor) -> torch.Tensor:
    """E_pen = sum_j max(0, -sdf_hand(y_j)): hand SDF at object samples (B, N) (m) -> (B,)."""
    return (-object_in_hand_distance).clamp_min(0.0).sum(-1)


def self_penetration_energy(
    points: torch.Tensor, links: torch.Tensor, distance: float = SELF_PENETRATION_DISTANCE
) -> torch.Tensor:
    """E_spen: points (B, K, 3) on the hand, links (K,) int link of each -> (B,).

    Sum over ordered pairs on different links of max(0, distance - ||x_i - x_j||) (m).
    """
    gap = torch.cdist(points, points)
    different = (links[:, None] != links[None, :]).to(points.dtype)
    return ((distance - gap).clamp_min(0.0) * different).sum(dim=(1, 2))


def joint_limit_energy(
    joints: torch.Tensor, lower: torch.Tensor, upper: torch.Tensor
) -> torch.Tensor:
    """E_joints = sum_k max(0, q_k - upper_k) + max(0, lower_k - q_k): (B, dof) (rad) -> (B,)."""
    return ((joints - upper).clamp_min(0.0) + (lower - joints).clamp_min(0.0)).sum(-1)


def dexgraspnet_energy(
    points: torch.Tensor,
    normals: torch.Tensor,
    contact_distance: torch.Tensor,
    object_in_hand_distance: torch.Tensor,
    hand_points: torch.Tensor,
    hand_point_links: torch.Tensor,
    joints: torch.Tensor,
    lower: torch.Tensor,
    upper: torch.Tensor,
    weights: DexGraspNetWeights = DexGraspNetWeights(),
    mask: torch.Tensor | None = None,
) -> dict[str, torch.Tensor]:
    """All DexGraspNet terms and their weighted total, each (B,).

    Args:
        points: (B, n, 3) contact points in the object frame (m).
        normals: (B, n, 3) object normals at them.
        contact_distance: (B, n) object SDF at the contact points (m).
        object_in_hand_distance: (B, N) hand signed distance at object surface samples (m).
        hand_points: (B, K, 3) hand sample points for self-penetration; hand_point_links (K,) int.
        joints: (B, dof) (rad); lower, upper: (dof,) limits (rad).
        weights: term weights; mask: (B, n) bool real contacts.

    Returns:
        {"E_fc", "E_dis", "E_pen", "E_spen", "E_joints", "total"}.
    """
    if mask is not None:
        contact_distance = contact_distance * mask.to(contact_distance.dtype)
    terms = {
        "E_fc": force_closure_energy(points, normals, mask),
        "E_dis": distance_energy(contact_distance),
        "E_pen": penetration_energy(object_in_hand_distance),
        "E_spen": self_penetration_energy(hand_points, hand_point_links),
        "E_joints": joint_limit_energy(joints, lower, upper),
    }
    terms["total"] = (
        weights.force_closure * terms["E_fc"]
        + weights.distance * terms["E_dis"]
        + weights.penetration * terms["E_pen"]
        + weights.self_penetration * terms["E_spen"]
        + weights.joint_limits * terms["E_joints"]
    )
    return terms
