"""MultiDex / GenDexGrasp quantities: the object contact map and the `dfc` force-closure value.

Contact map (docs/design.md §4, GenDexGrasp eq. for the aligned distance):

    D(v_o, H) = min_{v_h in H} exp(gamma (1 - <(v_o - v_h) / ||v_o - v_h||, n_o>)) ||v_o - v_h||,
    C(v_o, H) = 1 - 2 (sigmoid(D) - 0.5)                       in (0, 1], 1 where the hand touches,

v_o an object surface point with outward unit normal n_o, H the hand surface points, gamma = 1.
D is in metres; C is dimensionless.

dfc (Liu et al. 2021, "Synthesizing diverse and physically stable grasps with arbitrary hand
structures using differentiable force closure estimator"): with G = [I ... I; [x_1]x ... [x_n]x]
(6 x 3n) and c the stacked unit contact normals, `dfc_residual` = G c (B, 6) and
`dfc` = ||G c|| (B,), 0 for a balanced grasp. (DexGraspNet's E_fc is dfc squared.)

    >>> cmap = contact_map(object_points, object_normals, hand_points)   # (B, N)
    >>> dfc(points, normals)                                              # (B,)
"""

from __future__ import annotations

import torch

from sdx.metrics.energy import grasp_matrix

CONTACT_MAP_GAMMA = 1.0
"""The gamma of the aligned distance (docs/design.md §4)."""


def aligned_distance(
    object_points: torch.Tensor,
    object_normals: torch.Tensor,
    hand_points: torch.Tensor,
    gamma: float = CONTACT_MAP_GAMMA,
    chunk: int = 64,
) -> torch.Tensor:
    """D(v_o, H) (m): object_points, object_normals (N, 3) or (B, N, 3), hand_points (B, M, 3) -> (B, N).

    Computed `chunk` grasps at a time to bound memory (B x N x M pairs).
    """
    batch = hand_points.shape[0]
    if object_points.ndim == 2:
        object_points = object_points.expand(batch, *object_points.shape)
        object_normals = object_normals.expand(batch, *object_normals.shape)
    out = []
    for start in range(0, batch, chunk):
        v_o = object_points[start : start + chunk, :, None, :]  # (b, N, 1, 3)
        n_o = object_normals[start : start + chunk, :, None, :]
        offset = v_o - hand_points[start : start + chunk, None, :, :]  # (b, N, M, 3)
        length = offset.norm(dim=-1)
        cosine = (offset * n_o).sum(-1) / length.clamp_min(1e-12)
        out.append((torch.exp(gamma * (1.0 - cosine)) * length).min(dim=-1).values)
    return torch.cat(out)


def contact_map(
    object_points: torch.Tensor,
    object_normals: torch.Tensor,
    hand_points: torch.Tensor,
    gamma: float = CONTACT_MAP_GAMMA,
) -> torch.Tensor:
    """C(v_o, H) = 1 - 2 (sigmoid(D) - 0.5) in (0, 1]: same inputs as `aligned_distance` -> (B, N)."""
    return 1.0 - 2.0 * (
        torch.sigmoid(aligned_distance(object_points, object_normals, hand_points, gamma)) - 0.5
    )


def dfc_residual(
    points: torch.Tensor, normals: torch.Tensor, mask: torch.Tensor | None = None
) -> torch.Tensor:
    """G c: points (B, n, 3) (m), unit normals (B, n, 3), mask (B, n) -> (B, 6) net force and torque."""
    if mask is not None:
        normals = normals * mask[..., None].to(normals.dtype)
    return (grasp_matrix(points) @ normals.reshape(normals.shape[0], -1, 1))[..., 0]


def dfc(
    points: torch.Tensor, normals: torch.Tensor, mask: torch.Tensor | None = None
) -> torch.Tensor:
    """||G c||: (B, n, 3), (B, n, 3) -> (B,), 0 for a balanced grasp (force part per unit normal force, torque part in m)."""
    return dfc_residual(points, normals, mask).norm(dim=-1)
