"""Differentiable energy terms shared by the refiners (ground, anneal, bilevel, template).

Every term takes a batch and returns (B,) values; distances in metres. Object geometry comes
through `obj.sdf(points) -> (distance, gradient)` (positive outside), hand geometry through
`Hand.signed_distance` and its surface samples.
"""

from __future__ import annotations

import torch


def hand_in_object(hand, state, obj) -> torch.Tensor:
    """(B,) Σ over the hand's collision spheres of their depth inside the object, r − sdf(c) (m)."""
    d, _ = obj.sdf(state.sphere_centers)
    return torch.relu(hand.sphere_radii - d).sum(-1)


def smooth_hinge(x: torch.Tensor, width: float) -> torch.Tensor:
    """0 for x ≤ 0, x²/(2·width) up to `width`, then x − width/2: a hinge whose slope rises
    continuously, so gradient methods see a constraint coming (cuRobo's activation distance)."""
    if width <= 0:
        return torch.relu(x)
    x = torch.relu(x)
    return torch.where(x < width, x * x / (2 * width), x - width / 2)


def object_in_hand(
    hand, state, object_points: torch.Tensor, smoothing: float = 0.0
) -> torch.Tensor:
    """(B,) Σ over object surface samples (M, 3) of their depth inside the nearest-surface
    collision sphere (m); with `smoothing` (m) > 0 each depth goes through `smooth_hinge`.

    The min over spheres has a gradient only through its arg-min, so the distance table is
    built without autograd and only the penetrating (sample, nearest sphere) pairs are
    recomputed with it.
    """
    centres = state.sphere_centers
    radii = hand.sphere_radii
    points = object_points.to(centres.dtype)
    with torch.no_grad():
        # (B, K, M): a min over the strided sphere axis is far faster on CPU than an arg-min over
        # a short contiguous one, and only penetrating samples need their arg-min at all.
        table = torch.cdist(centres.detach(), points[None].expand(centres.shape[0], -1, -1)).sub_(
            radii[:, None]
        )
        batch, sample = (table.amin(dim=1) < 0).nonzero(as_tuple=True)
        sphere = table[batch, :, sample].argmin(dim=-1)
    gap = (points[sample] - centres[batch, sphere]).norm(dim=-1) - radii[sphere]
    return torch.zeros(centres.shape[0], dtype=centres.dtype).index_add(
        0, batch, smooth_hinge(-gap, smoothing)
    )


def self_collision(hand, state) -> torch.Tensor:
    """(B,) Σ over sphere pairs on links that may collide of their overlap r_i + r_j − ‖c_i − c_j‖ (m)."""
    c = state.sphere_centers
    overlap = hand.sphere_radii[:, None] + hand.sphere_radii[None, :] - torch.cdist(c, c)
    return torch.relu(overlap * hand.sphere_pair_mask).sum(dim=(1, 2))


def contact_distance(points: torch.Tensor, obj, mask: torch.Tensor | None = None) -> torch.Tensor:
    """(B,) Σ |sdf| of contact points (B, K, 3), only where `mask` (B, K) is set."""
    d, _ = obj.sdf(points)
    d = d.abs()
    return (d if mask is None else d * mask).sum(-1)


def joint_limit_violation(
    actuated: torch.Tensor, lower: torch.Tensor, upper: torch.Tensor
) -> torch.Tensor:
    """(B,) DexGraspNet's E_joints: Σ of how far each joint lies outside its limits (rad)."""
    return (torch.relu(actuated - upper) + torch.relu(lower - actuated)).sum(-1)


def _project_to_simplex(v: torch.Tensor) -> torch.Tensor:
    """Euclidean projection of each row of v (B, K) onto {λ ≥ 0, Σλ = 1}."""
    u, _ = torch.sort(v, dim=-1, descending=True)
    cumulative = u.cumsum(-1) - 1
    k = torch.arange(1, v.shape[-1] + 1, dtype=v.dtype, device=v.device)
    rho = ((u - cumulative / k) > 0).to(v.dtype).cumsum(-1).argmax(-1, keepdim=True)
    theta = cumulative.gather(-1, rho) / (rho + 1).to(v.dtype)
    return torch.clamp(v - theta, min=0)


def balanced_wrench_energy(
    points: torch.Tensor, normals: torch.Tensor, iterations: int = 30
) -> torch.Tensor:
    """(B,) min over force shares λ ≥ 0, Σλ = 1 of ‖Σ_i λ_i w_i‖², w_i the unit inward-normal wrench
    of contact i with torque divided by the grasp's characteristic length (mean contact distance
    from the contacts' centroid).

    Zero when some positively weighted set of frictionless contact forces balances, e.g. two
    antipodal contacts; unlike DexGraspNet's ‖nᵀG‖² it does not ask every contact to push equally.
    λ* is found by projected gradient and held fixed for differentiation (envelope theorem).
    """
    centroid = points.mean(1, keepdim=True)
    length = (points - centroid).norm(dim=-1).mean(-1).clamp(min=1e-3)  # (B,)
    forces = -normals
    torques = torch.linalg.cross(points - centroid, forces, dim=-1) / length[:, None, None]
    wrenches = torch.cat([forces, torques], dim=-1)  # (B, K, 6)
    with torch.no_grad():
        gram = wrenches @ wrenches.transpose(1, 2)  # (B, K, K)
        step = 1.0 / gram.diagonal(dim1=1, dim2=2).sum(-1).clamp(min=1e-9)
        share = torch.full(
            points.shape[:2], 1.0 / points.shape[1], dtype=points.dtype, device=points.device
        )
        for _ in range(iterations):
            share = _project_to_simplex(
                share - step[:, None] * (gram @ share[..., None]).squeeze(-1)
            )
    net = (share[..., None] * wrenches).sum(1)
    return (net * net).sum(-1)
