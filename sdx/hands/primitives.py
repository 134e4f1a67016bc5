"""Signed distances to, and surface samples on, collision primitives.

All distances are in metres, negative inside. Points are given in the primitive's own frame
(box centred at the origin; cylinder axis along z, centred at the origin; a mesh in the frame
of its collision element). Spheres, boxes and cylinders are analytic; a mesh is answered by
its grid (`sdx.hands.meshes`). The numpy helpers take a `CollisionPrimitive`.
"""

from __future__ import annotations

import math

import numpy as np
import torch

from sdx.hands.meshes import mesh_distance, mesh_edge_points, mesh_surface

_EPS = 1e-18


def _norm(x: torch.Tensor) -> torch.Tensor:
    # A tiny epsilon keeps the gradient finite where x = 0 (bias 1e-9 m).
    return torch.sqrt((x * x).sum(-1) + _EPS)


def _from_face_distances(q: torch.Tensor) -> torch.Tensor:
    """Signed distance from per-axis face distances q (..., k): exact for boxes and cylinders.

    Inside (and on) the surface the distance is the largest q, whose gradient is the nearest
    face's normal; outside it is the length of the positive part.
    """
    inner = q.max(dim=-1).values
    outer = torch.sqrt((q.clamp(min=0.0) ** 2).sum(-1).clamp(min=_EPS))
    # Within 1 nm of the surface the inner branch is used, so the gradient stays the face normal.
    return torch.where(inner > 1e-9, outer, inner)


def sphere_sdf(points: torch.Tensor, radius: torch.Tensor) -> torch.Tensor:
    """Signed distance to spheres at the origin. points (..., 3), radius broadcastable to (...)."""
    return _norm(points) - radius


def box_sdf(points: torch.Tensor, half: torch.Tensor) -> torch.Tensor:
    """Signed distance to boxes centred at the origin. points (..., 3), half extents (..., 3)."""
    return _from_face_distances(points.abs() - half)


def cylinder_sdf(
    points: torch.Tensor, radius: torch.Tensor, half_length: torch.Tensor
) -> torch.Tensor:
    """Signed distance to z-axis cylinders centred at the origin. points (..., 3); radius, half_length (...)."""
    d = torch.stack([_norm(points[..., :2]) - radius, points[..., 2].abs() - half_length], dim=-1)
    return _from_face_distances(d)


def primitive_sdf_numpy(primitive, points: np.ndarray) -> np.ndarray:
    """The same distances for numpy points (N, 3) in the frame of `primitive` (a
    `CollisionPrimitive`)."""
    kind, size = primitive.kind, primitive.size
    if kind == "mesh":
        return mesh_distance(primitive.mesh, points)
    p = torch.as_tensor(points, dtype=torch.float64)
    if kind == "sphere":
        d = sphere_sdf(p, torch.tensor(size[0], dtype=torch.float64))
    elif kind == "box":
        d = box_sdf(p, torch.tensor(size, dtype=torch.float64))
    else:
        d = cylinder_sdf(
            p,
            torch.tensor(size[0], dtype=torch.float64),
            torch.tensor(size[1], dtype=torch.float64),
        )
    return d.numpy()


def _fibonacci_sphere(n: int) -> np.ndarray:
    i = np.arange(n) + 0.5
    z = 1 - 2 * i / n
    r = np.sqrt(np.clip(1 - z * z, 0, None))
    phi = i * math.pi * (3 - math.sqrt(5))
    return np.stack([r * np.cos(phi), r * np.sin(phi), z], axis=1)


def _grid(a: float, b: float, spacing: float) -> tuple[np.ndarray, np.ndarray]:
    """Cell-centred grid over [-a, a] × [-b, b]."""
    na, nb = max(1, round(2 * a / spacing)), max(1, round(2 * b / spacing))
    u = (np.arange(na) + 0.5) / na * 2 * a - a
    v = (np.arange(nb) + 0.5) / nb * 2 * b - b
    uu, vv = np.meshgrid(u, v, indexing="ij")
    return uu.ravel(), vv.ravel()


def bounding_radius(primitive) -> float:
    """Radius (m) of a sphere about the primitive's origin that holds it: a sphere's radius, a
    box's half diagonal, a cylinder's hypot(radius, half length), a mesh's farthest vertex."""
    if primitive.kind == "mesh":
        return primitive.mesh.bounding_radius
    return float(np.linalg.norm(primitive.size))


def sample_surface(primitive, spacing: float) -> tuple[np.ndarray, np.ndarray]:
    """Deterministic, roughly even surface samples with outward normals, in the primitive frame.

    Returns points (N, 3) and unit normals (N, 3); `spacing` is the target sample distance in m.
    """
    kind, size = primitive.kind, primitive.size
    if kind == "mesh":  # half a spacing clear of sharp edges, as the boxes' cell-centred grids
        return mesh_surface(primitive.mesh, spacing, clearance=spacing / 2)
    if kind == "sphere":
        radius = size[0]
        n = max(8, math.ceil(4 * math.pi * radius**2 / spacing**2))
        normals = _fibonacci_sphere(n)
        return normals * radius, normals
    if kind == "box":
        points, normals = [], []
        for axis in range(3):
            u_axis, v_axis = [a for a in range(3) if a != axis]
            u, v = _grid(size[u_axis], size[v_axis], spacing)
            for sign in (-1.0, 1.0):
                p = np.zeros((len(u), 3))
                p[:, u_axis], p[:, v_axis], p[:, axis] = u, v, sign * size[axis]
                n = np.zeros_like(p)
                n[:, axis] = sign
                points.append(p)
                normals.append(n)
        return np.concatenate(points), np.concatenate(normals)
    if kind == "cylinder":
        radius, half = size
        n_around = max(8, math.ceil(2 * math.pi * radius / spacing))
        n_along = max(1, round(2 * half / spacing))
        theta = (np.arange(n_around) + 0.5) / n_around * 2 * math.pi
        z = (np.arange(n_along) + 0.5) / n_along * 2 * half - half
        tt, zz = np.meshgrid(theta, z, indexing="ij")
        side_n = np.stack([np.cos(tt.ravel()), np.sin(tt.ravel()), np.zeros(tt.size)], axis=1)
        side_p = side_n * radius + np.stack(
            [np.zeros(zz.size), np.zeros(zz.size), zz.ravel()], axis=1
        )
        u, v = _grid(radius, radius, spacing)
        inside = u**2 + v**2 <= radius**2
        u, v = u[inside], v[inside]
        caps_p, caps_n = [], []
        for sign in (-1.0, 1.0):
            caps_p.append(np.stack([u, v, np.full(len(u), sign * half)], axis=1))
            caps_n.append(np.tile([0.0, 0.0, sign], (len(u), 1)))
        return np.concatenate([side_p, *caps_p]), np.concatenate([side_n, *caps_n])
    raise ValueError(f"unknown primitive kind {kind!r}")


def _ticks(half: float, spacing: float) -> np.ndarray:
    """Node-centred ticks over [-half, half], both ends included, at most `spacing` apart."""
    return np.linspace(-half, half, max(2, math.ceil(2 * half / spacing) + 1))


def sample_edges(primitive, spacing: float) -> np.ndarray:
    """Points at most `spacing` apart along a primitive's edges, in its frame: (N, 3).

    A box's 12 edges, its 8 corners included; a cylinder's two rims; a sphere has none. These
    are the parts of a primitive that poke into an object first, and the ones an inner sphere
    cover reaches last. A mesh gives its sharp edges, vertices and surface samples: a cover
    fitted to it can fall short anywhere.
    """
    kind, size = primitive.kind, primitive.size
    if kind == "mesh":
        edges = mesh_edge_points(primitive.mesh, spacing)
        return np.concatenate([edges, mesh_surface(primitive.mesh, spacing)[0]])
    if kind == "sphere":
        return np.zeros((0, 3))
    if kind == "box":
        edges = []
        for axis in range(3):
            ticks = _ticks(size[axis], spacing)
            for s1 in (-1.0, 1.0):
                for s2 in (-1.0, 1.0):
                    u_axis, v_axis = [a for a in range(3) if a != axis]
                    p = np.zeros((len(ticks), 3))
                    p[:, axis] = ticks
                    p[:, u_axis] = s1 * size[u_axis]
                    p[:, v_axis] = s2 * size[v_axis]
                    edges.append(p)
        # Corners end three edges: keep one copy.
        return np.unique(np.round(np.concatenate(edges), 12), axis=0)
    if kind == "cylinder":
        radius, half = size
        n_around = max(8, math.ceil(2 * math.pi * radius / spacing))
        theta = np.arange(n_around) / n_around * 2 * math.pi
        rim = np.stack([radius * np.cos(theta), radius * np.sin(theta)], axis=1)
        return np.concatenate(
            [np.concatenate([rim, np.full((n_around, 1), z)], axis=1) for z in (-half, half)]
        )
    raise ValueError(f"unknown primitive kind {kind!r}")
