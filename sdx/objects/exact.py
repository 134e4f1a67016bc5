"""Exact signed distance to a triangle mesh, through NVIDIA Warp's CPU mesh queries.

This is the reference that the fast grid SDF (`sdx.objects.sdf`) is built from and checked against.
Warp runs its kernels on one CPU thread; measured here it answers about 0.3-0.6 M queries/s on a
16k-triangle YCB scan, some 35-60x faster than trimesh's closest-point query, but well under the
2 M queries/s an optimizer needs, which is why queries go through the grid.

Example:
    exact = ExactMeshDistance(mesh)
    distance, gradient, closest = exact.query(points)   # (N,), (N, 3), (N, 3)
"""

from __future__ import annotations

import contextlib
import os
import sys
import tempfile
from functools import lru_cache
from typing import Any

import numpy as np
import trimesh


@contextlib.contextmanager
def _quiet_native_stderr():
    """Hide what Warp's native library writes to stderr while it starts.

    On a machine without a CUDA driver Warp prints a warning from C code, which every sdx
    command would otherwise show. Anything else written meanwhile is passed on.
    """
    try:
        fd = sys.stderr.fileno()
    except (AttributeError, OSError, ValueError):
        yield
        return
    sys.stderr.flush()
    saved = os.dup(fd)
    with tempfile.TemporaryFile(mode="w+b") as sink:
        os.dup2(sink.fileno(), fd)
        try:
            yield
        finally:
            os.dup2(saved, fd)
            os.close(saved)
            sink.seek(0)
            lines = sink.read().decode(errors="replace").splitlines()
            passed_on = [line for line in lines if "CUDA driver" not in line]
            if passed_on:
                print("\n".join(passed_on), file=sys.stderr)


@lru_cache(maxsize=1)
def _warp() -> Any:
    """Import and start Warp once per process, quietly; returns the module and its kernels."""
    try:
        import warp as wp
    except ImportError as error:  # pragma: no cover - warp-lang is a dependency
        raise ImportError(
            "sdx needs NVIDIA Warp for exact mesh distances; install it with `pip install warp-lang`."
        ) from error
    wp.config.log_level = wp.LOG_ERROR
    with _quiet_native_stderr():
        wp.init()
    return wp, _build_kernels(wp)


def _build_kernels(wp: Any) -> dict[str, Any]:
    """Define the Warp kernels (compiled for the CPU on first launch, then cached by Warp)."""

    @wp.kernel
    def signed_distance_gradient(
        mesh_id: wp.uint64,
        points: wp.array(dtype=wp.vec3),
        max_distance: float,
        surface_tolerance: float,
        out_distance: wp.array(dtype=float),
        out_gradient: wp.array(dtype=wp.vec3),
        out_closest: wp.array(dtype=wp.vec3),
    ):
        tid = wp.tid()
        p = points[tid]
        # Angle-weighted pseudo-normals give the exact sign on a watertight, consistently
        # wound mesh (what `make_watertight` delivers); measured here it is 6x faster than
        # the winding-number sign near the surface, where most grid nodes are.
        hit = wp.mesh_query_point_sign_normal(mesh_id, p, max_distance, 1.0e-6)
        if hit.result:
            closest = wp.mesh_eval_position(mesh_id, hit.face, hit.u, hit.v)
            offset = p - closest
            length = wp.length(offset)
            out_distance[tid] = length * hit.sign
            out_closest[tid] = closest
            if length > surface_tolerance:
                out_gradient[tid] = offset * (hit.sign / length)
            else:
                # On the surface the direction to the closest point is rounding noise.
                out_gradient[tid] = wp.mesh_eval_face_normal(mesh_id, hit.face)
        else:
            out_distance[tid] = max_distance
            out_gradient[tid] = wp.vec3(0.0, 0.0, 1.0)
            out_closest[tid] = p

    @wp.kernel
    def winding_number_sign(
        mesh_id: wp.uint64,
        points: wp.array(dtype=wp.vec3),
        max_distance: float,
        out_sign: wp.array(dtype=float),
    ):
        tid = wp.tid()
        hit = wp.mesh_query_point_sign_winding_number(mesh_id, points[tid], max_distance, 2.0, 0.5)
        out_sign[tid] = 1.0
        if hit.result:
            out_sign[tid] = hit.sign

    return {
        "signed_distance_gradient": signed_distance_gradient,
        "winding_number_sign": winding_number_sign,
    }


class ExactMeshDistance:
    """Exact signed distance (positive outside) and closest surface point for one mesh.

    The mesh must be watertight with outward normals (`sdx.objects.meshes.make_watertight`
    makes it so). `query` takes the sign from the angle-weighted pseudo-normal at the closest
    point, which is fast but
    flips on about 1 point in 30 000 on YCB scans (near-degenerate or self-touching triangles);
    `winding_sign` is the robust definition of inside (generalized winding number > 1/2), six
    times slower near the surface. The grid builder uses the first and checks it with the second.
    """

    def __init__(self, mesh: trimesh.Trimesh, max_edge: float = 0.004):
        """Args:
        mesh: watertight, outward-wound, metres.
        max_edge: longest triangle edge (m) of the copy that Warp searches.
        """
        wp, kernels = _warp()
        self._wp = wp
        self._kernel = kernels["signed_distance_gradient"]
        self._sign_kernel = kernels["winding_number_sign"]
        # Warp leaves near-degenerate triangles out of its closest-point search, and long
        # slivers (a 65 cm flute's side is 1 mm x 65 cm triangles) count as such, which gave
        # distances off by a quarter millimetre. Splitting long edges keeps the same surface
        # with well-shaped triangles.
        vertices, faces = trimesh.remesh.subdivide_to_size(
            np.asarray(mesh.vertices, dtype=np.float64),
            np.asarray(mesh.faces, dtype=np.int64),
            max_edge=max_edge,
            max_iter=20,
        )
        vertices = np.ascontiguousarray(vertices, dtype=np.float32)
        faces = np.ascontiguousarray(faces, dtype=np.int32).ravel()
        self._mesh = wp.Mesh(
            points=wp.array(vertices, dtype=wp.vec3, device="cpu"),
            indices=wp.array(faces, dtype=wp.int32, device="cpu"),
            support_winding_number=True,
        )
        # Far beyond any hand-graspable object, so every query finds its closest point.
        self._max_distance = float(10.0 + np.linalg.norm(mesh.extents))

    def query(self, points: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Signed distance, its gradient and the closest surface point.

        Args:
            points: (N, 3) metres, in the mesh's frame.
        Returns:
            distance (N,) metres, positive outside; gradient (N, 3), the unit vector away from
            the closest point (outward), or the face normal within 1 micrometre of the
            surface; closest (N, 3) metres. All float64.
        """
        wp = self._wp
        points = np.ascontiguousarray(np.asarray(points, dtype=np.float32).reshape(-1, 3))
        count = len(points)
        if count == 0:
            return np.zeros(0), np.zeros((0, 3)), np.zeros((0, 3))
        distance = wp.zeros(count, dtype=float, device="cpu")
        gradient = wp.zeros(count, dtype=wp.vec3, device="cpu")
        closest = wp.zeros(count, dtype=wp.vec3, device="cpu")
        wp.launch(
            self._kernel,
            dim=count,
            inputs=[
                self._mesh.id,
                wp.array(points, dtype=wp.vec3, device="cpu"),
                self._max_distance,
                1e-6,
            ],
            outputs=[distance, gradient, closest],
            device="cpu",
        )
        wp.synchronize_device("cpu")
        return (
            distance.numpy().astype(np.float64),
            gradient.numpy().astype(np.float64),
            closest.numpy().astype(np.float64),
        )

    def winding_sign(self, points: np.ndarray) -> np.ndarray:
        """Inside/outside from the generalized winding number.

        Args:
            points: (N, 3) metres.
        Returns:
            (N,) float64, -1 inside and +1 outside.
        """
        wp = self._wp
        points = np.ascontiguousarray(np.asarray(points, dtype=np.float32).reshape(-1, 3))
        if len(points) == 0:
            return np.zeros(0)
        sign = wp.zeros(len(points), dtype=float, device="cpu")
        wp.launch(
            self._sign_kernel,
            dim=len(points),
            inputs=[
                self._mesh.id,
                wp.array(points, dtype=wp.vec3, device="cpu"),
                self._max_distance,
            ],
            outputs=[sign],
            device="cpu",
        )
        wp.synchronize_device("cpu")
        return sign.numpy().astype(np.float64)

    def query_robust(self, points: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """`query` with the sign (and the gradient's direction) from the winding number."""
        distance, gradient, closest = self.query(points)
        flip = np.sign(distance) * self.winding_sign(points) < 0
        distance[flip] *= -1.0
        # Within a micrometre the gradient is the face normal, which does not depend on the sign.
        gradient[flip & (np.abs(distance) > 1e-6)] *= -1.0
        return distance, gradient, closest
