"""Contact wrenches: friction-cone edges, primitive wrenches and the grasp's contacts.

Everything here works on plain arrays so the metrics do not depend on a hand or object class:

- contact points `(B, C, 3)` in metres, world frame;
- outward object normals at them `(B, C, 3)` (a contact pushes along -n, into the object);
- a validity mask `(B, C)` for grasps with fewer real contacts than slots.

Conventions (DESIGN.md §4, with the choices it leaves open made here):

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

    >>> wrenches, valid = primitive_wrenches(points, normals, friction=0.5)   # (B, C*8, 6)
"""

from __future__ import annotations

import numpy as np
import torch

DEFAULT_FRICTION = 0.5
"""Friction coefficient mu of Q_FC unless a table says otherwise (DESIGN.md §4)."""
DEFAULT_NUM_EDGES = 8
"""Edges of the linearised friction cone (DESIGN.md §4)."""
DEFAULT_CONTACT_DISTANCE = 0.005
"""A contact candidate within this distance (m) of the surface takes part in Q_FC (DESIGN.md §4)."""


def _as_numpy(x) -> np.ndarray:
    if isinstance(x, torch.Tensor):
        return x.detach().cpu().double().numpy()
    return np.asarray(x, dtype=np.float64)


def contact_centroid(points: np.ndarray, mask: np.ndarray) -> np.ndarray:
    """Centroid of the valid contacts: points (B, C, 3), mask (B, C) -> (B, 3)."""
    weight = mask.astype(np.float64)
    count = np.maximum(weight.sum(1, keepdims=True), 1.0)
    return (points * weight[..., None]).sum(1) / count


def characteristic_length(points: np.ndarray, mask: np.ndarray) -> np.ndarray:
    """Mean distance (m) of the valid contacts from their centroid: (B, C, 3), (B, C) -> (B,).

    This is the length that divides torques in the primitive wrenches (DESIGN.md §4).
    """
    centre = contact_centroid(points, mask)
    radius = np.linalg.norm(points - centre[:, None], axis=-1)
    count = np.maximum(mask.sum(1), 1)
    return (radius * mask).sum(1) / count


def tangent_frames(points: np.ndarray, normals: np.ndarray, mask: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Orthonormal tangent axes (u, v) at each contact, both (B, C, 3), with u x v = n.

    u points towards the valid contact whose offset has the longest component in the tangent
    plane, which makes the frame move rigidly with the grasp (so Q1 is rigid-motion invariant).
    Where every other contact lies on the normal line (for example two antipodal contacts) the
    world axis least aligned with n is used instead.
    """
    offset = points[:, None, :, :] - points[:, :, None, :]  # (B, C_i, C_j, 3): p_j - p_i
    along = np.einsum("bijd,bid->bij", offset, normals)
    tangential = offset - along[..., None] * normals[:, :, None, :]
    length = np.linalg.norm(tangential, axis=-1)
    length = np.where(mask[:, None, :], length, -1.0)
    best = np.argmax(length, axis=2)  # (B, C)
    u = np.take_along_axis(tangential, best[..., None, None].repeat(3, -1), axis=2)[:, :, 0]
    best_length = np.take_along_axis(length, best[..., None], axis=2)[..., 0]
    scale = np.maximum(np.linalg.norm(offset, axis=-1).max(axis=(1, 2)), 1e-12)[:, None]
    degenerate = best_length <= 1e-9 * scale
    if degenerate.any():
        axis_index = np.argmin(np.abs(normals), axis=-1)
        axis = np.eye(3)[axis_index]
        fallback = axis - np.einsum("bcd,bcd->bc", axis, normals)[..., None] * normals
        u = np.where(degenerate[..., None], fallback, u)
    u = u / np.linalg.norm(u, axis=-1, keepdims=True)
    v = np.cross(normals, u)
    return u, v


def friction_cone_edges(
    points: np.ndarray,
    normals: np.ndarray,
    mask: np.ndarray,
    friction: float = DEFAULT_FRICTION,
    num_edges: int = DEFAULT_NUM_EDGES,
) -> np.ndarray:
    """Edge forces of the linearised cones, each with unit normal component: (B, C, E, 3).

    normals (B, C, 3) are the object's outward normals, so every edge pushes along -n.
    """
    u, v = tangent_frames(points, normals, mask)
    angle = 2.0 * np.pi * np.arange(num_edges) / num_edges
    tangential = np.cos(angle)[:, None] * u[:, :, None, :] + np.sin(angle)[:, None] * v[:, :, None, :]
    return -normals[:, :, None, :] + friction * tangential


def primitive_wrenches(
    points,
    normals,
    mask=None,
    friction: float = DEFAULT_FRICTION,
    num_edges: int = DEFAULT_NUM_EDGES,
    torque_origin=None,
) -> tuple[np.ndarray, np.ndarray]:
    """Primitive wrenches of a batch of grasps and which of them are real.

    Args:
        points: (B, C, 3) contact points (m).
        normals: (B, C, 3) outward unit object normals at the contacts.
        mask: (B, C) bool, True for real contacts; None means all are real.
        friction: Coulomb friction coefficient mu (dimensionless).
        num_edges: edges E of each linearised friction cone.
        torque_origin: (B, 3) point (m) torques are taken about; None = centroid of the contacts.

    Returns:
        wrenches: (B, C*E, 6) float64, [force; torque / L] of every cone edge, L the
            characteristic length (mean distance of the contacts from their centroid).
        valid: (B, C*E) bool, the wrenches of real contacts.
    """
    points = _as_numpy(points)
    normals = _as_numpy(normals)
    normals = normals / np.maximum(np.linalg.norm(normals, axis=-1, keepdims=True), 1e-300)
    batch, count = points.shape[:2]
    mask = np.ones((batch, count), dtype=bool) if mask is None else _as_numpy(mask).astype(bool)
    origin = contact_centroid(points, mask) if torque_origin is None else _as_numpy(torque_origin)
    length = characteristic_length(points, mask)
    length = np.where(length > 0, length, 1.0)
    forces = friction_cone_edges(points, normals, mask, friction, num_edges)  # (B, C, E, 3)
    arm = (points - origin[:, None])[:, :, None, :]
    torques = np.cross(arm, forces) / length[:, None, None, None]
    wrenches = np.concatenate([forces, torques], axis=-1).reshape(batch, count * num_edges, 6)
    valid = np.repeat(mask, num_edges, axis=1)
    return wrenches, valid


def grasp_contacts(
    points,
    normals,
    distance,
    link_index,
    threshold: float = DEFAULT_CONTACT_DISTANCE,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The contacts Q_FC uses: one per touching link, the mean of its candidates near the surface.

    Args:
        points: (B, C, 3) contact candidates (m), ideally already projected onto the surface.
        normals: (B, C, 3) outward object normals at them.
        distance: (B, C) signed distance (m) of each candidate to the object.
        link_index: (C,) int, which link each candidate belongs to.
        threshold: a candidate takes part when |distance| <= threshold (m); DESIGN.md: 5 mm.

    Returns:
        points (B, L, 3), normals (B, L, 3) (unit) and mask (B, L), L = number of distinct links;
        mask is False for links with no candidate within the threshold.
    """
    points = _as_numpy(points)
    normals = _as_numpy(normals)
    distance = _as_numpy(distance)
    links, inverse = np.unique(np.asarray(link_index), return_inverse=True)
    near = (np.abs(distance) <= threshold).astype(np.float64)  # (B, C)
    member = np.eye(len(links))[inverse]  # (C, L)
    weight = near[:, :, None] * member[None]  # (B, C, L)
    count = weight.sum(1)  # (B, L)
    safe = np.maximum(count, 1.0)[..., None]
    link_points = np.einsum("bcl,bcd->bld", weight, points) / safe
    link_normals = np.einsum("bcl,bcd->bld", weight, normals)
    norm = np.linalg.norm(link_normals, axis=-1, keepdims=True)
    mask = (count > 0) & (norm[..., 0] > 1e-9)
    link_normals = np.where(mask[..., None], link_normals / np.maximum(norm, 1e-300), 0.0)
    return link_points, link_normals, mask
