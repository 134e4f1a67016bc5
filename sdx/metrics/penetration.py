"""Penetration depths between hand and object, and of the hand into itself.

Definitions (docs/design.md §4), at the grasp keyframe, all depths in metres (reports show mm):

- hand into object: max over hand surface samples x of -sdf_object(x), clipped at 0;
- object into hand: max over object surface samples y of -sdf_hand(y), clipped at 0;
- penetration depth: the larger of the two;
- self-penetration: the deepest overlap between collision spheres of different, non-adjacent
  links, r_a + r_b - ||c_a - c_b|| clipped at 0;
- penetration link: the link that holds the deepest point of the penetration depth (the hand
  sample's link, or the link of the primitive the object sample lies deepest in).

Signed distances are positive outside. They are given either as tensors of values or as
callables: an object SDF `sdf(points (..., 3)) -> (distance (...), gradient (..., 3))` (the
`GraspObject.sdf` API) and a hand distance `hand_distance(points (B, N, 3)) -> (B, N)` (for
example `lambda p: hand.signed_distance(state, p)`).

    >>> depth = penetration_depth(hand_points, object_sdf, object_points, hand_distance)  # (B,)
    >>> summary = penetration_summary(depth)    # {"max_mm", "mean_mm", "count_over_threshold"}
    >>> depth, link = deepest_penetration(object_sdf_values, hand_sample_link)  # (B,), (B,)
"""

from __future__ import annotations

from collections.abc import Callable

import torch

PENETRATION_REPORT_THRESHOLD = 0.001
"""Candidates deeper than this (m) are counted in reports (docs/design.md §4: 1 mm)."""


def _values(distance_or_sdf, points: torch.Tensor | None) -> torch.Tensor:
    """Signed distances (...,) from a tensor of values or by calling an SDF on points."""
    if callable(distance_or_sdf):
        if points is None:
            raise ValueError("an SDF callable needs the points to evaluate it at")
        result = distance_or_sdf(points)
        return result[0] if isinstance(result, tuple) else result
    return torch.as_tensor(distance_or_sdf)


def depth_from_distances(distance: torch.Tensor, mask: torch.Tensor | None = None) -> torch.Tensor:
    """Deepest penetration (m, >= 0) from signed distances (B, N): max over N of max(0, -d).

    mask (B, N) bool selects the points that count; a row without points gives 0.
    """
    depth = (-distance).clamp_min(0.0)
    if mask is not None:
        depth = depth * mask.to(depth.dtype)
    if depth.shape[-1] == 0:
        return depth.new_zeros(depth.shape[:-1])
    return depth.max(dim=-1).values


def deepest_penetration(
    distance: torch.Tensor, owner: torch.Tensor
) -> tuple[torch.Tensor, torch.Tensor]:
    """Deepest penetration (m, >= 0) from signed distances (B, N), and who holds it.

    owner (N,) or (B, N) long: the part (a link's index, say) each point belongs to. Returns
    the depth (B,) as `depth_from_distances` gives it, and the owner (B,) of the deepest point,
    -1 where nothing penetrates.
    """
    batch = distance.shape[0]
    if distance.shape[-1] == 0:
        return distance.new_zeros(batch), torch.full(
            (batch,), -1, dtype=torch.long, device=distance.device
        )
    depth, index = (-distance).clamp_min(0.0).max(dim=-1)
    owner = torch.as_tensor(owner, dtype=torch.long, device=distance.device).expand(distance.shape)
    who = owner.gather(-1, index[:, None]).squeeze(-1)
    return depth, torch.where(depth > 0, who, torch.full_like(who, -1))


def penetration_link(
    into_object: tuple[torch.Tensor, torch.Tensor],
    into_hand: tuple[torch.Tensor, torch.Tensor],
    link_names: list[str],
) -> list[str]:
    """Per candidate, the name of the link that holds the deepest penetration either way.

    into_object, into_hand: (depth (B,), link index (B,)) pairs from `deepest_penetration` for
    hand samples against the object and object samples against the hand; ties go to the hand
    into the object. "" where nothing penetrates.
    """
    (depth_a, link_a), (depth_b, link_b) = into_object, into_hand
    link = torch.where(depth_a >= depth_b, link_a, link_b)
    return [link_names[i] if i >= 0 else "" for i in link.tolist()]


def hand_into_object_depth(
    hand_points: torch.Tensor, object_sdf: Callable | torch.Tensor
) -> torch.Tensor:
    """Deepest hand surface sample inside the object (m): hand_points (B, S, 3) -> (B,).

    object_sdf: the object's SDF callable, or its values at hand_points (B, S).
    """
    return depth_from_distances(_values(object_sdf, hand_points))


def object_into_hand_depth(
    object_points: torch.Tensor, hand_distance: Callable | torch.Tensor, batch: int | None = None
) -> torch.Tensor:
    """Deepest object surface sample inside the hand (m) -> (B,).

    object_points: (N, 3) object surface samples (the same for every candidate) or (B, N, 3).
    hand_distance: callable (B, N, 3) -> (B, N), or its values (B, N).
    batch: B, needed only when object_points is (N, 3) and hand_distance is a callable.
    """
    if callable(hand_distance) and object_points.ndim == 2:
        if batch is None:
            raise ValueError(
                "batch is needed to expand (N, 3) object points for a hand distance callable"
            )
        object_points = object_points.expand(batch, *object_points.shape)
    return depth_from_distances(_values(hand_distance, object_points))


def penetration_depth(
    hand_points: torch.Tensor, object_sdf, object_points: torch.Tensor, hand_distance
) -> torch.Tensor:
    """Penetration depth (m) both ways, the larger of the two: (B,).

    hand_points (B, S, 3) with the object's SDF (callable or (B, S) values); object_points
    (N, 3) or (B, N, 3) with the hand's signed distance (callable or (B, N) values).
    """
    into_object = hand_into_object_depth(hand_points, object_sdf)
    into_hand = object_into_hand_depth(object_points, hand_distance, batch=hand_points.shape[0])
    return torch.maximum(into_object, into_hand)


def sphere_self_penetration(
    centers: torch.Tensor, radii: torch.Tensor, pair_mask: torch.Tensor
) -> torch.Tensor:
    """Deepest overlap (m, >= 0) between collision spheres that may not touch: (B,).

    centers (B, K, 3) and radii (K,) of the hand's collision spheres; pair_mask (K, K) bool,
    True for pairs that count (different links that are not adjacent in the kinematic tree).
    """
    gap = torch.cdist(centers, centers) - (radii[:, None] + radii[None, :])
    overlap = (-gap).clamp_min(0.0) * pair_mask.to(gap.dtype)
    return (
        overlap.flatten(1).max(dim=1).values
        if overlap.numel()
        else centers.new_zeros(centers.shape[0])
    )


def penetration_summary(depth, threshold: float = PENETRATION_REPORT_THRESHOLD) -> dict[str, float]:
    """Report figures over candidates: max and mean depth (mm) and the count deeper than threshold (m)."""
    depth = torch.as_tensor(depth, dtype=torch.float64)
    if depth.numel() == 0:
        return {"max_mm": 0.0, "mean_mm": 0.0, "count_over_threshold": 0}
    return {
        "max_mm": float(depth.max()) * 1000.0,
        "mean_mm": float(depth.mean()) * 1000.0,
        "count_over_threshold": int((depth > threshold).sum()),
    }
