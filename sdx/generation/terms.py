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


def object_in_hand(hand, state, object_points: torch.Tensor) -> torch.Tensor:
    """(B,) Σ over object surface samples (M, 3) of their depth inside the hand's collision spheres (m)."""
    gap = (
        torch.cdist(
            object_points.to(state.sphere_centers.dtype)[None].expand(state.batch_size, -1, -1),
            state.sphere_centers,
        )
        - hand.sphere_radii
    )  # (B, M, K)
    return torch.relu(-gap.min(dim=-1).values).sum(-1)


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


def net_wrench_energy(
    points: torch.Tensor, normals: torch.Tensor, mask: torch.Tensor | None = None
) -> torch.Tensor:
    """(B,) DexGraspNet's E_fc = ‖nᵀG‖²: the squared net wrench of unit forces along the inward
    object normals at the contacts, G_i = [I₃; [p_i]×] (points (B, K, 3) relative to the object
    origin, outward normals (B, K, 3))."""
    forces = -normals if mask is None else -normals * mask[..., None]
    torque = torch.linalg.cross(points, forces, dim=-1)
    wrench = torch.cat([forces.sum(1), torque.sum(1)], dim=-1)
    return (wrench * wrench).sum(-1)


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
    antipodal contacts; unlike `net_wrench_energy` it does not ask every contact to push equally.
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
