"""Which hand contact candidates touch the object, per finger and per fingertip.

Definitions (docs/design.md §4; the open choices made here are stated in each docstring):

- a contact candidate is *in contact* when |sdf_object| <= 2 mm at it;
- per-finger contact distance: the smallest |sdf| over the finger's candidates (m);
- fingertip contact count: the number of distinct fingertip links with at least one candidate
  in contact (so three points on one fingertip count once);
- "Contact %": the share of grasp candidates with at least 3 fingertip contacts.

Inputs are plain tensors: distances (B, C) at the C candidates, and per-candidate labels.

    >>> touching = contact_mask(distance)                         # (B, C) bool
    >>> count = fingertip_contact_count(distance, hand.contact_links, hand.fingertip_mask)
    >>> contact_rate(count)                                       # "Contact %" as a fraction
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import torch

CONTACT_THRESHOLD = 0.002
"""A candidate touches when |sdf| <= this (m), docs/design.md §4."""
REQUIRED_FINGERTIP_CONTACTS = 3
"""A grasp counts towards "Contact %" with at least this many fingertip contacts."""


def contact_mask(distance: torch.Tensor, threshold: float = CONTACT_THRESHOLD) -> torch.Tensor:
    """(B, C) bool: candidate c of grasp b touches, |distance| <= threshold (m)."""
    return torch.as_tensor(distance).abs() <= threshold


def _group_index(labels: Sequence) -> tuple[list, torch.Tensor]:
    names, index = np.unique(np.asarray(labels), return_inverse=True)
    return list(names), torch.as_tensor(index, dtype=torch.long)


def finger_contact_distance(
    distance: torch.Tensor, fingers: Sequence[str]
) -> tuple[list[str], torch.Tensor]:
    """Per-finger contact distance (m): the smallest |sdf| over each finger's candidates.

    distance (B, C); fingers (C,) the finger (or "palm") of each candidate, e.g.
    `hand.contact_fingers`. Returns the finger names (sorted) and distances (B, F).
    """
    names, index = _group_index(fingers)
    distance = torch.as_tensor(distance).abs()
    out = distance.new_full((distance.shape[0], len(names)), float("inf"))
    out = out.scatter_reduce(
        1, index.to(distance.device).expand_as(distance), distance, reduce="amin"
    )
    return names, out


def fingertip_contact_count(
    distance: torch.Tensor,
    links: Sequence[str],
    fingertip_mask,
    threshold: float = CONTACT_THRESHOLD,
) -> torch.Tensor:
    """(B,) int: fingertip links with at least one candidate within threshold (m) of the surface.

    distance (B, C); links (C,) link name of each candidate (`hand.contact_links`);
    fingertip_mask (C,) bool, True for candidates on fingertip links (`hand.fingertip_mask`).
    """
    touching = contact_mask(distance, threshold) & torch.as_tensor(
        fingertip_mask, dtype=torch.bool, device=torch.as_tensor(distance).device
    )
    names, index = _group_index(links)
    per_link = touching.new_zeros((touching.shape[0], len(names)), dtype=torch.long)
    per_link = per_link.scatter_reduce(
        1, index.to(touching.device).expand_as(touching), touching.long(), reduce="amax"
    )
    return per_link.sum(1)


def contact_rate(fingertip_count, required: int = REQUIRED_FINGERTIP_CONTACTS) -> float:
    """ "Contact %" as a fraction: share of grasps with >= `required` fingertip contacts."""
    count = torch.as_tensor(fingertip_count)
    if count.numel() == 0:
        return 0.0
    return float((count >= required).double().mean())
