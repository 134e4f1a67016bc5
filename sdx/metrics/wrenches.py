"""Contact wrenches: friction-cone edges, primitive wrenches and the grasp's contacts.

Everything here works on plain arrays so the metrics do not depend on a hand or object class:

- contact points `(B, C, 3)` in metres, world frame;
- outward object normals at them `(B, C, 3)` (a contact pushes along -n, into the object);
- a validity mask `(B, C)` for grasps with fewer real contacts than slots.

Conventions (docs/design.md §4, with the choices it leaves open made here):

- The friction cone of each contact is linearised with `num_edges` edges
  `f_ij = -n_i + mu (cos t_j u_i + sin t_j v_i)`, t_j = 2 pi j / num_edges. Each edge has a
  *unit normal component*, as in Ferrari & Canny (1992): a convex combination of edges is a
  contact force whose normal components sum to one, which is the "||f||_1 <= 1" of Q_FC.
- The tangent frame (u_i, v_i) is built from the grasp itself (towards the other contact with
  the longest tangential offset), so it moves with the grasp and Q1 is invariant under rigid
  motions; a world axis is used only when every other contact lies on the normal line.
- Torques are taken about `torque_origin` (default: the centroid of the valid contacts) and
  divided by the characteristic length L = mean distance of the valid contacts from their
  centroid, so forces and torques are commensurate and the metric is scale free.

Functions take numpy arrays or torch tensors; given tensors they return tensors and are
differentiable (the torch path is the one implementation, numpy input runs it in float64).

    >>> wrenches, valid = primitive_wrenches(points, normals, friction=0.5)   # (B, C*8, 6)
"""

from __future__ import annotations

import numpy as np
import torch

DEFAULT_FRICTION = 0.5
"""Friction coefficient mu of Q_FC unless a table says otherwise (docs/design.md §4)."""
DEFAULT_NUM_EDGES = 8
"""Edges of the linearised friction cone (docs/design.md §4)."""
DEFAULT_CONTACT_DISTANCE = 0.005
"""A contact candidate within this distance (m) of the surface takes part in Q_FC (docs/design.md §4)."""


def _as_numpy(x) -> np.ndarray:
    if isinstance(x, torch.Tensor):
        return x.detach().cpu().double().numpy()
    return np.asarray(x, dtype=np.float64)


def _as_tensor(x, like: torch.Tensor | None = None) -> torch.Tensor:
    if isinstance(x, torch.Tensor):
        return x
    array = np.asarray(x)
    if not array.flags.writeable:  # e.g. a broadcast view: torch wants memory it may write
        array = array.copy()
    tensor = torch.as_tensor(array)
    if like is not None:
        return tensor.to(like.device, like.dtype if tensor.is_floating_point() else tensor.dtype)
    return tensor.double() if tensor.is_floating_point() else tensor


def _contact_mask(mask, points: torch.Tensor) -> torch.Tensor:
    if mask is None:
        return torch.ones(points.shape[:2], dtype=torch.bool, device=points.device)
    return _as_tensor(mask).to(points.device).bool()


def contact_centroid(points: torch.Tensor, mask: torch.Tensor) -> torch.Tensor:
    """Centroid (m) of the valid contacts: points (B, C, 3), mask (B, C) bool -> (B, 3)."""
    weight = mask.to(points.dtype)
    count = weight.sum(1, keepdim=True).clamp_min(1.0)
    return (points * weight[..., None]).sum(1) / count


def characteristic_length(points, mask=None):
    """Mean distance (m) of the valid contacts from their centroid: (B, C, 3), (B, C) -> (B,).

    This is the length that divides torques in the primitive wrenches (docs/design.md §4).
    """
    numpy_in = not isinstance(points, torch.Tensor)
    points = _as_tensor(points)
    mask = _contact_mask(mask, points)
    radius = (points - contact_centroid(points, mask)[:, None]).norm(dim=-1)
    weight = mask.to(points.dtype)
    length = (radius * weight).sum(1) / weight.sum(1).clamp_min(1.0)
    return length.numpy() if numpy_in else length


def tangent_frames(points: torch.Tensor, normals: torch.Tensor, mask: torch.Tensor):
    """Orthonormal tangent axes (u, v) at each contact, both (B, C, 3), with u x v = n.

    u points towards the valid contact whose offset has the longest component in the tangent
    plane, which makes the frame move rigidly with the grasp (so Q1 is rigid-motion invariant).
    Where every other contact lies on the normal line (for example two antipodal contacts) the
    world axis least aligned with n is used instead.
    """
    offset = points[:, None, :, :] - points[:, :, None, :]  # (B, C_i, C_j, 3): p_j - p_i
    along = (offset * normals[:, :, None, :]).sum(-1, keepdim=True)
    tangential = offset - along * normals[:, :, None, :]
    length = tangential.norm(dim=-1).masked_fill(~mask[:, None, :], -1.0)
    best_length, best = length.max(dim=2)  # (B, C)
    u = torch.gather(tangential, 2, best[..., None, None].expand(*best.shape, 1, 3))[:, :, 0]
    scale = offset.detach().norm(dim=-1).flatten(1).max(1).values.clamp_min(1e-12)[:, None]
    degenerate = best_length <= 1e-9 * scale
    if bool(degenerate.any()):
        axis = torch.eye(3, dtype=points.dtype, device=points.device)[
            normals.detach().abs().argmin(-1)
        ]
        fallback = axis - (axis * normals).sum(-1, keepdim=True) * normals
        u = torch.where(degenerate[..., None], fallback, u)
    u = u / u.norm(dim=-1, keepdim=True)
    v = torch.cross(normals, u, dim=-1)
    return u, v


def friction_cone_edges(
    points,
    normals,
    mask=None,
    friction: float = DEFAULT_FRICTION,
    num_edges: int = DEFAULT_NUM_EDGES,
):
    """Edge forces of the linearised cones, each with unit normal component: (B, C, E, 3).

    points, normals (B, C, 3) (normals: the object's outward unit normals, so every edge
    pushes along -n); mask (B, C) bool or None.
    """
    numpy_in = not isinstance(points, torch.Tensor)
    points = _as_tensor(points)
    normals = _as_tensor(normals, points)
    mask = _contact_mask(mask, points)
    u, v = tangent_frames(points, normals, mask)
    angle = (
        2.0
        * torch.pi
        * torch.arange(num_edges, dtype=points.dtype, device=points.device)
        / num_edges
    )
    tangential = (
        torch.cos(angle)[:, None] * u[:, :, None, :] + torch.sin(angle)[:, None] * v[:, :, None, :]
    )
    edges = -normals[:, :, None, :] + friction * tangential
    return edges.numpy() if numpy_in else edges


def primitive_wrenches(
    points,
    normals,
    mask=None,
    friction: float = DEFAULT_FRICTION,
    num_edges: int = DEFAULT_NUM_EDGES,
    torque_origin=None,
):
    """Primitive wrenches of a batch of grasps and which of them are real.

    Args:
        points: (B, C, 3) contact points (m).
        normals: (B, C, 3) outward object normals at the contacts (normalised here).
        mask: (B, C) bool, True for real contacts; None means all are real.
        friction: Coulomb friction coefficient mu (dimensionless).
        num_edges: edges E of each linearised friction cone.
        torque_origin: (B, 3) point (m) torques are taken about; None = centroid of the contacts.

    Returns:
        wrenches: (B, C*E, 6), [force; torque / L] of every cone edge, L the characteristic
            length (mean distance of the contacts from their centroid). Rows of padding
            contacts are zero. numpy float64 for numpy input, else a tensor like `points`.
        valid: (B, C*E) bool, the wrenches of real contacts.
    """
    numpy_in = not isinstance(points, torch.Tensor)
    points = _as_tensor(points)
    normals = _as_tensor(normals, points)
    normals = normals / normals.norm(dim=-1, keepdim=True).clamp_min(1e-300)
    mask = _contact_mask(mask, points)
    batch, count = points.shape[:2]
    origin = (
        contact_centroid(points, mask)
        if torque_origin is None
        else _as_tensor(torque_origin, points)
    )
    length = characteristic_length(points, mask)
    length = torch.where(length > 0, length, torch.ones_like(length))
    forces = friction_cone_edges(points, normals, mask, friction, num_edges)  # (B, C, E, 3)
    arm = (points - origin[:, None])[:, :, None, :].expand_as(forces)
    torques = torch.cross(arm, forces, dim=-1) / length[:, None, None, None]
    wrenches = torch.cat([forces, torques], dim=-1) * mask[:, :, None, None]
    wrenches = wrenches.reshape(batch, count * num_edges, 6)
    valid = mask.repeat_interleave(num_edges, dim=1)
    if numpy_in:
        return wrenches.numpy(), valid.numpy()
    return wrenches, valid


def grasp_contacts(
    points, normals, distance, link_index, threshold: float = DEFAULT_CONTACT_DISTANCE
):
    """The contacts Q_FC uses: one per touching link, the mean of its candidates near the surface.

    Args:
        points: (B, C, 3) contact candidates (m), ideally already projected onto the surface.
        normals: (B, C, 3) outward object normals at them.
        distance: (B, C) signed distance (m) of each candidate to the object.
        link_index: (C,) int, which link each candidate belongs to.
        threshold: a candidate takes part when |distance| <= threshold (m); docs/design.md: 5 mm.

    Returns:
        points (B, L, 3), unit normals (B, L, 3) and mask (B, L) as numpy arrays, L = number of
        distinct links; mask is False for links with no candidate within the threshold.
    """
    points = _as_numpy(points)
    normals = _as_numpy(normals)
    distance = _as_numpy(distance)
    links, inverse = np.unique(np.asarray(link_index), return_inverse=True)
    near = (np.abs(distance) <= threshold).astype(np.float64)  # (B, C)
    member = np.eye(len(links))[inverse]  # (C, L)
    weight = near[:, :, None] * member[None]  # (B, C, L)
    count = weight.sum(1)  # (B, L)
    link_points = np.einsum("bcl,bcd->bld", weight, points) / np.maximum(count, 1.0)[..., None]
    link_normals = np.einsum("bcl,bcd->bld", weight, normals)
    norm = np.linalg.norm(link_normals, axis=-1, keepdims=True)
    mask = (count > 0) & (norm[..., 0] > 1e-9)
    link_normals = np.where(mask[..., None], link_normals / np.maximum(norm, 1e-300), 0.0)
    return link_points, link_normals, mask
