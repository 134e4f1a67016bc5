"""The support plane: how an object rests on the table, defined once for seeding, refinement,
metrics and admission.

An object rests in its most probable stable pose (trimesh's quasi-static drop probabilities on the
convex hull, at the mesh's centre of mass; no sampling noise). The object frame is kept: grasps,
surface samples, the SDF and the convex parts all stay in it. What changes is where the table is:

- `RestingPose.pose` (4, 4): table frame <- object frame. The table top is z = 0 of the table
  frame; the object's lowest point touches it and its bounding box is centred on x = y = 0.
  `TableScene.object_pose` puts the table frame at the scene's `object_xy` and `table_top`.
- `SupportPlane` (object frame): unit normal `n` pointing up and `offset`; a point x is above the
  table when n·x - offset >= 0. Hand geometry is compared with it through `primitive_heights`.

Example::

    rest = stable_resting_pose(obj.mesh)          # RestingPose; cached on a GraspObject
    plane = rest.plane                            # SupportPlane in the object frame
    heights = primitive_heights(hand, state, plane)   # (B, P) m, negative below the table
"""

from __future__ import annotations

import hashlib
import json
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:
    import torch
    import trimesh

SUPPORT_VERSION = "1"
"""Bumped whenever `stable_resting_pose` would return another pose for the same mesh."""

TIE_TOLERANCE = 0.05
"""Stable poses within this fraction of the most probable one's probability count as equally
probable; among them the one closest to the object frame's own z-up is taken. Tessellation alone
moves trimesh's probabilities by ~1-3 % (a phone's two faces read 0.459 and 0.456), so without
this a symmetric object would flip upside down on a re-exported mesh."""


@dataclass(frozen=True)
class SupportPlane:
    """The table top in an object's frame: above it where normal·x - offset >= 0."""

    normal: np.ndarray
    """(3,) unit normal pointing up (away from the table), object frame."""
    offset: float
    """normal·x of the points on the table top (m)."""

    @classmethod
    def from_resting_pose(cls, pose: np.ndarray) -> SupportPlane:
        """The plane z = 0 of the table frame, for `pose` (4, 4) table <- object."""
        pose = np.asarray(pose, dtype=np.float64)
        # z_table(x) = R[2]·x + t_z, so n = R[2] (= Rᵀ e_z) and offset = -t_z.
        return cls(normal=pose[2, :3].copy(), offset=float(-pose[2, 3]))

    def height(self, points: np.ndarray) -> np.ndarray:
        """Height (m) above the table of points (..., 3) in the object frame; negative below."""
        return np.asarray(points, dtype=np.float64) @ self.normal - self.offset

    def tensors(self, dtype: torch.dtype, device: Any = None) -> tuple[torch.Tensor, torch.Tensor]:
        """(normal (3,), offset ()) as tensors of `dtype` on `device`."""
        import torch

        return (
            torch.as_tensor(self.normal, dtype=dtype, device=device),
            torch.as_tensor(self.offset, dtype=dtype, device=device),
        )

    def record(self) -> dict:
        """JSON-able: {"normal": [3 floats], "offset_m": float}."""
        normal = [round(float(x), 6) + 0.0 for x in self.normal]  # + 0.0: no "-0.0"
        return {"normal": normal, "offset_m": round(self.offset, 7) + 0.0}


@dataclass(frozen=True)
class RestingPose:
    """How an object rests on the table."""

    pose: np.ndarray
    """(4, 4) table frame <- object frame; the table top is z = 0 of the table frame."""
    probability: float
    """trimesh's quasi-static probability of landing in this pose (0..1)."""

    @property
    def plane(self) -> SupportPlane:
        """The table top in the object frame."""
        return SupportPlane.from_resting_pose(self.pose)

    @property
    def tilt(self) -> float:
        """Angle (rad) between the object frame's z axis and the table's up: 0 when the object
        stands as its file has it, pi when it rests upside down."""
        return float(np.arccos(np.clip(self.pose[2, 2], -1.0, 1.0)))

    def record(self) -> dict:
        """JSON-able summary: pose (rows), probability, tilt (deg) and the plane."""
        return {
            "resting_pose": np.round(self.pose, 6).tolist(),
            "resting_probability": round(self.probability, 4),
            "resting_tilt_deg": round(float(np.degrees(self.tilt)), 2),
            "support_plane": self.plane.record(),
        }


def _rotation_to_up(up: np.ndarray) -> np.ndarray:
    """(3, 3) the smallest rotation taking unit `up` to +z (a half turn about x when up = -z)."""
    z = np.array([0.0, 0.0, 1.0])
    axis = np.cross(up, z)
    sine, cosine = float(np.linalg.norm(axis)), float(up @ z)
    if sine < 1e-12:
        return np.eye(3) if cosine > 0 else np.diag([1.0, -1.0, -1.0])
    axis /= sine
    cross = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    return np.eye(3) + sine * cross + (1 - cosine) * cross @ cross


def stable_resting_pose(mesh: trimesh.Trimesh, tie_tolerance: float = TIE_TOLERANCE) -> RestingPose:
    """The most probable stable pose of `mesh` (object frame, m) on a table.

    trimesh's `compute_stable_poses` on the convex hull, centre of mass of the (uniform-density)
    mesh, no noise (sigma 0, one sample). The rotation tilts the supporting face's outward normal
    to -z by the smallest rotation, so an object already standing on that face keeps its yaw and
    its pose is a pure translation. Then the lowest point goes to z = 0 and the bounding box is
    centred in x, y. Deterministic for a mesh. Cost grows with the hull's faces (sdx-25, one
    core): 40-150 ms at 140-250 faces, 0.1-0.7 s at 500-1,500, 1.5-3.7 s at 5,700-8,700;
    `GraspObject` caches it on the instance and on disk.
    """
    import trimesh

    hull = mesh.convex_hull
    centre = mesh.center_mass if mesh.is_volume else hull.center_mass
    transforms, probabilities = trimesh.poses.compute_stable_poses(
        mesh, center_mass=centre, sigma=0.0, n_samples=1, threshold=0.0, seed=0
    )
    if len(transforms) == 0:  # no face holds the centre of mass (a degenerate hull)
        up, probability = np.array([0.0, 0.0, 1.0]), 0.0
    else:
        # Row 2 of each rotation is the object-frame direction that points up when resting.
        ups = np.asarray(transforms)[:, 2, :3]
        near_best = np.flatnonzero(probabilities >= (1.0 - tie_tolerance) * probabilities[0])
        chosen = near_best[int(np.argmax(ups[near_best, 2]))]
        up, probability = ups[chosen] / np.linalg.norm(ups[chosen]), float(probabilities[chosen])
    return RestingPose(pose=_pose_on_table(up, hull.vertices), probability=probability)


def _pose_on_table(up: np.ndarray, vertices, offset: float | None = None) -> np.ndarray:
    """(4, 4) table <- object: unit `up` (object frame) turned to +z by the smallest rotation,
    the plane up·x = `offset` (None: the lowest vertex) on z = 0, the vertices' bounding box
    centred in x, y (no vertices: the object-frame origin stays on x = y = 0)."""
    rotation = _rotation_to_up(np.asarray(up, dtype=np.float64))
    pose = np.eye(4)
    pose[:3, :3] = rotation
    vertices = np.asarray(vertices if vertices is not None else np.zeros((0, 3)), dtype=np.float64)
    if len(vertices):
        turned = vertices @ rotation.T
        low, high = turned.min(0), turned.max(0)
        pose[:2, 3] = -(low[:2] + high[:2]) / 2
        lowest = low[2]
    else:
        lowest = 0.0
    pose[2, 3] = -(lowest if offset is None else offset)  # (R x)_z = up·x
    return pose


def resting_cache_key(mesh: trimesh.Trimesh) -> str:
    """Cache key of a mesh's resting pose: its geometry and `SUPPORT_VERSION`."""
    from sdx.objects.grasp_object import content_hash

    text = json.dumps({"support": SUPPORT_VERSION, "hash": content_hash(mesh)}, sort_keys=True)
    return hashlib.sha256(text.encode()).hexdigest()


def cached_resting_pose(mesh: trimesh.Trimesh, label: str = "") -> RestingPose:
    """`stable_resting_pose(mesh)`, read from or written to the object cache ("support" entries)."""
    from sdx.objects.cache import entry_path, read_prepared, write_entry

    key = resting_cache_key(mesh)
    hit = read_prepared("support", key)
    if hit is not None:
        arrays, meta = hit
        try:
            pose = np.array(arrays["pose"], dtype=np.float64)
            return RestingPose(pose, float(meta["probability"]))
        except (KeyError, ValueError):
            pass  # an entry from an incompatible writer: recompute it
    rest = stable_resting_pose(mesh)
    write_entry(
        entry_path("support", key),
        {"pose": rest.pose},
        {"probability": rest.probability, "object": label, "version": SUPPORT_VERSION},
    )
    return rest


def resting_pose_of(obj: Any) -> np.ndarray:
    """(4, 4) table <- object, from the first of: `obj` itself if it is a pose;
    `obj.resting_pose`; `obj.support_plane` (an analytic test object that declares only its
    table: its normal turned up by the smallest rotation, the mesh centred in x, y); the stable
    pose of `obj.mesh`."""
    if isinstance(obj, np.ndarray):
        pose = np.asarray(obj, dtype=np.float64)
        if pose.shape != (4, 4):
            raise ValueError(f"a resting pose is a (4, 4) matrix, got shape {pose.shape}")
        return pose
    pose = getattr(obj, "resting_pose", None)
    if pose is not None:
        return np.asarray(pose, dtype=np.float64)
    plane = getattr(obj, "support_plane", None)
    mesh = getattr(obj, "mesh", None)
    if plane is not None:
        return _pose_on_table(plane.normal, None if mesh is None else mesh.vertices, plane.offset)
    return stable_resting_pose(mesh).pose


def support_plane_of(obj: Any) -> SupportPlane | None:
    """`obj.support_plane`, or None for an object with no table (analytic test objects)."""
    return getattr(obj, "support_plane", None)


def primitive_heights(hand, state, plane: SupportPlane) -> torch.Tensor:
    """(B, P) height (m) above the plane of the lowest point of each hand collision primitive.

    Exact and analytic through each primitive's support function along -n: a sphere's lowest
    point is r below its centre, a box's Σ_i h_i |n·a_i| (a_i its axes, h_i half extents), a
    cylinder's L |n·a| + r ‖n - (n·a) a‖ (a its axis, L half length), a mesh's lowest hull
    vertex. Negative below the table;
    differentiable (the absolute values have a subgradient at 0). Columns follow
    `hand.primitive_groups` concatenated, the order of `hand.primitive_links`.

    Args:
        hand: a `sdx.hands.Hand`.
        state: its `HandState` (B configurations) in the plane's frame (the object frame).
        plane: the support plane in that frame (a `SupportPlane`), or one per configuration
            (`sdx.objects.batch.PlaneBatch`).
    """
    import torch

    dtype, device = state.link_matrices.dtype, state.link_matrices.device
    normal, offset = plane.tensors(dtype, device)
    columns = []
    for group in hand.primitive_groups:
        poses = state.primitive_poses(group)  # (B, P, 4, 4)
        centre = (poses[..., None, :3, 3] @ normal[..., None])[..., 0, 0] - offset  # (B, P)
        local = (poses[..., :3, :3].transpose(-1, -2) @ normal[..., None])[
            ..., 0
        ]  # n, primitive frame
        size = group.size.to(dtype)
        if group.kind == "mesh":  # the lowest hull vertex
            reach = -(group.hull.to(dtype) @ local[..., None])[..., 0].min(-1).values
        elif group.kind == "sphere":
            reach = size[:, 0].expand_as(centre)
        elif group.kind == "box":
            reach = (local.abs() * size).sum(-1)
        else:  # cylinder: (radius, half length), axis z
            across = torch.sqrt(local[..., 0] ** 2 + local[..., 1] ** 2 + 1e-18)
            reach = size[:, 1] * local[..., 2].abs() + size[:, 0] * across
        columns.append(centre - reach)
    if not columns:
        return torch.zeros(state.batch_size, 0, dtype=dtype, device=device)
    return torch.cat(columns, dim=-1)


def depth_below(hand, state, plane: SupportPlane):
    """(B,) how far (m, >= 0) the hand's collision shapes reach below the plane: the deepest of
    `primitive_heights`, 0 where all are above (and for a hand without primitives)."""
    import torch

    return torch.nn.functional.pad(-primitive_heights(hand, state, plane), (0, 1)).amax(-1)


def support_record(obj: Any) -> dict | None:
    """JSON-able record of how `obj` rests (`RestingPose.record`), None for an object without a
    table; batch meta and `sdx objects show` carry it."""
    resting = getattr(obj, "resting", None)
    return resting.record() if isinstance(resting, RestingPose) else None
