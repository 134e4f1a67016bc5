"""Evenly spread surface samples with outward normals.

Area-weighted random samples clump and leave gaps; grasp energies that sum over object points
(contact maps, penetration of object points into the hand) then weight some regions twice.
Here a 4x oversample is thinned by farthest-point sampling, which keeps the spacing close to
uniform at any count.

Example:
    points, normals = sample_surface_even(mesh, 2048, seed=0)   # (2048, 3), (2048, 3)
"""

from __future__ import annotations

import numpy as np
import trimesh


def sample_surface_even(
    mesh: trimesh.Trimesh, count: int, seed: int, oversample: int = 4
) -> tuple[np.ndarray, np.ndarray]:
    """Sample `count` points spread evenly over the surface, with the normals of their faces.

    Args:
        mesh: watertight, outward-wound, metres.
        count: number of samples.
        seed: the random stream; the same seed gives the same samples.
        oversample: candidates per kept sample.
    Returns:
        points (count, 3) float64 metres; normals (count, 3) float64 unit, outward.
    """
    rng = np.random.default_rng(seed)
    areas = np.asarray(mesh.area_faces, dtype=np.float64)
    candidates = max(count * oversample, count)
    face = rng.choice(len(areas), size=candidates, p=areas / areas.sum())
    # Uniform barycentric coordinates (reflect the unit square onto the triangle).
    u, v = rng.random(candidates), rng.random(candidates)
    flip = u + v > 1.0
    u[flip], v[flip] = 1.0 - u[flip], 1.0 - v[flip]
    triangles = np.asarray(mesh.triangles)[face]
    points = triangles[:, 0] + u[:, None] * (triangles[:, 1] - triangles[:, 0])
    points += v[:, None] * (triangles[:, 2] - triangles[:, 0])
    normals = np.asarray(mesh.face_normals)[face]

    chosen = np.empty(count, dtype=np.int64)
    chosen[0] = 0
    nearest = np.sum((points - points[0]) ** 2, axis=1)
    for i in range(1, count):
        chosen[i] = int(np.argmax(nearest))
        np.minimum(nearest, np.sum((points - points[chosen[i]]) ** 2, axis=1), out=nearest)
    return points[chosen], normals[chosen]
