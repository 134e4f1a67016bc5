"""The runtime hand: batched forward kinematics and geometry in torch.

    >>> from sdx.hands import load_hand
    >>> hand = load_hand("xhand")
    >>> q = hand.joints_from_actuated(hand.preset("open")[None])      # (1, dof)
    >>> state = hand.forward_kinematics(q)                              # palm frame
    >>> state.contact_points.shape                                      # (1, C, 3)

Poses are homogeneous (B, 4, 4) matrices. The wrist pose handed to sdx is the pose of the
hand.yaml's `palm_link` in the world; with no wrist the palm frame is the world.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np
import torch

from sdx.errors import ConfigError
from sdx.hands.config import KEYPOINT_NAMES, HandConfig
from sdx.hands.meshes import mesh_geometry
from sdx.hands.primitives import (
    bounding_radius,
    box_sdf,
    cylinder_sdf,
    primitive_sdf_numpy,
    sample_edges,
    sample_surface,
    sphere_sdf,
)
from sdx.objects.sdf import GridSDF

CONTACT_SAMPLE_SPACING = 0.002
"""Spacing (m) of the dense samples that auto contacts are chosen from."""
PALMAR_CONE_COS = 0.7
"""Auto contacts keep samples whose normal is within ~45° of the link's palmar direction."""
MIN_PLATE_SPHERE_RADIUS = 0.005
"""Smallest collision-sphere radius (m) on a box: thinner plates get spheres standing out of them."""
GAP_POINT_SPACING = 0.004
"""Spacing (m) of the points along primitive edges (corners included) that gap points come from."""
GAP_TOLERANCE = 0.001
"""A surface point farther than this (m) outside every collision sphere of its link is a gap point."""
BOUND_BLOCK = 1 << 19
"""Entries (float32: 2 MB) per block of the bounding-sphere table of `Hand.inside_points`."""
BOUND_MARGIN = 0.001
"""Slack (m) on the bounding spheres `Hand.inside_points` culls with, above float32 round-off."""


def _transform_points(poses: torch.Tensor, points: torch.Tensor) -> torch.Tensor:
    """poses (B, N, 4, 4) applied to points (N, 3) -> (B, N, 3)."""
    return (poses[..., :3, :3] @ points[..., None]).squeeze(-1) + poses[..., :3, 3]


def _rotate(poses: torch.Tensor, vectors: torch.Tensor) -> torch.Tensor:
    return (poses[..., :3, :3] @ vectors[..., None]).squeeze(-1)


def _farthest_point_indices(points: np.ndarray, k: int, first: int) -> list[int]:
    chosen = [first]
    dist = np.linalg.norm(points - points[first], axis=1)
    while len(chosen) < min(k, len(points)):
        nxt = int(np.argmax(dist))
        chosen.append(nxt)
        dist = np.minimum(dist, np.linalg.norm(points - points[nxt], axis=1))
    return chosen


@dataclass(frozen=True)
class _PrimitiveGroup:
    """All primitives of one kind, as tensors."""

    kind: str
    link_index: torch.Tensor
    """(P,) index into Hand.links."""
    origin: torch.Tensor
    """(P, 4, 4) primitive pose in its link frame."""
    size: torch.Tensor
    """(P, 1|3|2) sizes as in CollisionPrimitive.size (meshes: (P, 0))."""
    field: GridSDF | None = None
    """Meshes: their grids stacked, grid p for primitive p."""
    hull: torch.Tensor | None = None
    """Meshes: (P, H, 3) convex hull vertices, padded by repeating a vertex."""

    def local_sdf(self, local: torch.Tensor) -> torch.Tensor:
        """local (..., P, N, 3) points in each primitive's frame -> (..., P, N)."""
        if self.kind == "mesh":
            index = torch.arange(len(self.link_index), device=local.device)[:, None]
            return self.field(local, index)[0]
        size = self.size[:, None, :]
        if self.kind == "sphere":
            return sphere_sdf(local, size[..., 0])
        if self.kind == "box":
            return box_sdf(local, size)
        return cylinder_sdf(local, size[..., 0], size[..., 1])

    def pair_sdf(self, local: torch.Tensor, index: torch.Tensor) -> torch.Tensor:
        """local (N, 3) points, each in the frame of its primitive `index` (N,) of this group -> (N,)."""
        if self.kind == "mesh":
            return self.field(local, index)[0]
        size = self.size[index]
        if self.kind == "sphere":
            return sphere_sdf(local, size[:, 0])
        if self.kind == "box":
            return box_sdf(local, size)
        return cylinder_sdf(local, size[:, 0], size[:, 1])


class HandState:
    """Hand geometry at a batch of configurations, in world frame. Derived parts are computed on use."""

    def __init__(self, hand: Hand, link_matrices: torch.Tensor, joints: torch.Tensor):
        self.hand = hand
        self.link_matrices = link_matrices
        """(B, L, 4, 4) world poses of `hand.links`."""
        self.joints = joints
        """(B, dof) the joint values this state was computed from."""

    @property
    def batch_size(self) -> int:
        return self.link_matrices.shape[0]

    @functools.cached_property
    def link_poses(self) -> dict[str, torch.Tensor]:
        """Link name -> (B, 4, 4) world pose."""
        return {name: self.link_matrices[:, i] for i, name in enumerate(self.hand.links)}

    def _points(self, link_index: torch.Tensor, local: torch.Tensor) -> torch.Tensor:
        return _transform_points(self.link_matrices[:, link_index], local)

    @functools.cached_property
    def contact_points(self) -> torch.Tensor:
        """(B, C, 3) candidate contact points."""
        h = self.hand
        return self._points(h._contact_link, h._contact_xyz)

    @functools.cached_property
    def contact_normals(self) -> torch.Tensor:
        """(B, C, 3) outward unit normals of the hand surface at the contact candidates."""
        h = self.hand
        return _rotate(self.link_matrices[:, h._contact_link], h._contact_normal)

    @functools.cached_property
    def keypoints(self) -> torch.Tensor:
        """(B, K, 3) keypoints, in the order of `hand.keypoint_names`."""
        h = self.hand
        return self._points(h._keypoint_link, h._keypoint_xyz)

    @functools.cached_property
    def surface_points(self) -> torch.Tensor:
        """(B, S, 3) even samples on the hand's collision surface."""
        h = self.hand
        return self._points(h._surface_link, h._surface_xyz)

    @functools.cached_property
    def surface_normals(self) -> torch.Tensor:
        """(B, S, 3) outward unit normals at `surface_points`."""
        h = self.hand
        return _rotate(self.link_matrices[:, h._surface_link], h._surface_normal)

    @functools.cached_property
    def sphere_centers(self) -> torch.Tensor:
        """(B, K, 3) centres of the hand's collision spheres (see `Hand.sphere_radii`)."""
        h = self.hand
        return self._points(h._sphere_link, h._sphere_xyz)

    @functools.cached_property
    def gap_points(self) -> torch.Tensor:
        """(B, Q, 3) the hand's gap points: points on primitive edges the spheres miss (see
        `Hand._build_gap_points`)."""
        h = self.hand
        return self._points(h._gap_link, h._gap_xyz)

    def primitive_poses(self, group: _PrimitiveGroup) -> torch.Tensor:
        """(B, P, 4, 4) world poses of the primitives in `group`."""
        return self.link_matrices[:, group.link_index] @ group.origin


class Hand:
    """A robot hand built from a validated `HandConfig`: kinematics, contacts, keypoints, geometry."""

    def __init__(
        self,
        config: HandConfig,
        dtype: torch.dtype | None = None,
        device: str | torch.device = "cpu",
        surface_spacing: float = 0.005,
    ):
        """`surface_spacing` (m) sets the density of `HandState.surface_points`."""
        self.config = config
        self.name = config.name
        self.surface_spacing = surface_spacing
        self.dtype = dtype or torch.float32
        self.device = torch.device(device)
        try:
            self.chain = config.urdf.chain(self.dtype).to(device=self.device)
        except Exception as error:
            raise ConfigError(
                f"URDF {config.urdf_path} could not be turned into a kinematic chain "
                f"({type(error).__name__}: {error})."
            ) from error
        self.joint_names: list[str] = list(self.chain.get_joint_parameter_names())
        if set(self.joint_names) != set(config.movable_joints):
            raise ConfigError(
                f"URDF {config.urdf_path}: the kinematic chain has joints {self.joint_names}, "
                f"but the URDF declares {list(config.movable_joints)}; check for disconnected links."
            )
        self.actuated_names = [j for j in self.joint_names if j not in config.coupling]
        self.dof, self.actuated_dof = len(self.joint_names), len(self.actuated_names)
        tensor = functools.partial(torch.tensor, dtype=self.dtype, device=self.device)

        joints = {j.name: j for j in config.urdf.joints}
        self.lower = tensor([joints[j].lower for j in self.joint_names])
        """(dof,) lower joint limits."""
        self.upper = tensor([joints[j].upper for j in self.joint_names])
        """(dof,) upper joint limits."""
        coupling = np.zeros((self.dof, self.actuated_dof))
        offset = np.zeros(self.dof)
        for i, name in enumerate(self.joint_names):
            if name in config.coupling:
                rule = config.coupling[name]
                for source, k in rule.ratio.items():
                    coupling[i, self.actuated_names.index(source)] = k
                offset[i] = rule.offset
            else:
                coupling[i, self.actuated_names.index(name)] = 1.0
        self.coupling_matrix = tensor(coupling)
        """(dof, A) the A of q = A z + b."""
        self.coupling_offset = tensor(offset)
        """(dof,) the b of q = A z + b."""
        actuated_index = [self.joint_names.index(j) for j in self.actuated_names]
        self._actuated_index = torch.tensor(actuated_index, device=self.device)
        self.actuated_lower = self.lower[self._actuated_index]
        self.actuated_upper = self.upper[self._actuated_index]

        self._build_geometry(tensor)

    # ---------------------------------------------------------------- joints

    def joints_from_actuated(self, actuated: torch.Tensor) -> torch.Tensor:
        """(B, A) actuated values -> (B, dof) joint values through the coupling q = A z + b."""
        return actuated @ self.coupling_matrix.T + self.coupling_offset

    def actuated_from_joints(self, joints: torch.Tensor) -> torch.Tensor:
        """(B, dof) -> (B, A): the actuated joints' values."""
        return joints[..., self._actuated_index]

    def preset(self, name: str) -> torch.Tensor:
        """(A,) actuated values of a hand.yaml preset; joints it leaves out take 0 clamped to limits."""
        if name not in self.config.presets:
            raise ConfigError(
                f"hand {self.name!r} has no preset {name!r}; it has {', '.join(self.config.presets)}."
            )
        values = self.config.presets[name]
        z = torch.tensor(
            [values.get(j, 0.0) for j in self.actuated_names], dtype=self.dtype, device=self.device
        )
        return torch.clamp(z, self.actuated_lower, self.actuated_upper)

    def clamp_actuated(self, actuated: torch.Tensor) -> torch.Tensor:
        return torch.clamp(actuated, self.actuated_lower, self.actuated_upper)

    # ---------------------------------------------------------------- kinematics

    def forward_kinematics(
        self, joints: torch.Tensor, wrist: torch.Tensor | None = None
    ) -> HandState:
        """Link poses for joints (B, dof) and palm poses wrist (B, 4, 4) (identity when None)."""
        if joints.ndim != 2 or joints.shape[1] != self.dof:
            raise ValueError(
                f"joints must be (B, {self.dof}) for hand {self.name}, got {tuple(joints.shape)}"
            )
        batch = joints.shape[0]
        frames = self.chain.forward_kinematics(joints)
        mats = torch.stack(
            [frames[name].get_matrix().expand(batch, 4, 4) for name in self.links], dim=1
        )
        palm = mats[:, self._palm_index]
        base = torch.linalg.inv(palm)
        if wrist is not None:
            base = wrist @ base
        return HandState(self, base[:, None] @ mats, joints)

    # ---------------------------------------------------------------- geometry

    def signed_distance(self, state: HandState, points: torch.Tensor) -> torch.Tensor:
        """Signed distance (m, negative inside) from points (B, N, 3) to the hand's collision geometry -> (B, N)."""
        return self._primitive_distances(state, points).min(dim=-1).values

    def closest_primitive(
        self, state: HandState, points: torch.Tensor
    ) -> tuple[torch.Tensor, torch.Tensor]:
        """`signed_distance` at points (B, N, 3) -> (B, N), and the primitive it is measured to,
        (B, N) columns of `primitive_links` (for a point inside, the one it lies deepest in)."""
        distance, primitive = self._primitive_distances(state, points).min(dim=-1)
        return distance, primitive

    def inside_points(
        self, state: HandState, points: torch.Tensor
    ) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor, torch.Tensor]:
        """Every (candidate, point) pair where one of points (M, 3), or of each candidate's own
        points (B, M, 3), lies inside the hand.

        Returns batch (N,) and point (N,) indices, the primitive (N,) (a column of
        `primitive_links`) the point lies deepest in, and the exact signed distance (N,) (m,
        negative) to it, differentiable in `state`: the pairs where `signed_distance` < 0, and
        its values there. Without autograd, pairs outside a primitive's bounding sphere are
        dropped by one (B x P, M) matrix product, the rest get exact distances, and only the
        inside pairs are recomputed with autograd.
        """
        links = state.link_matrices
        points = points.to(links.dtype)
        own = points.dim() == 3  # each candidate has its own points
        batch, primitives = links.shape[0], len(self.primitive_links)
        count = points.shape[-2]
        flat_points = points.reshape(-1, 3)
        with torch.no_grad():
            poses = links.detach()[:, self._primitive_link] @ self._primitive_origin  # (B, P, 4, 4)
            # ‖c − x‖² − R² for every primitive's bounding sphere and point, as one product:
            # [c, 1, ‖c‖² − R²] · [−2x, ‖x‖², 1].
            centre = poses[..., :3, 3].reshape(-1, 3)
            ones = centre.new_ones(len(flat_points), 1)
            lift = (centre * centre).sum(-1) - self._primitive_reach.repeat(batch) ** 2
            rows = torch.cat([centre, ones[:1].expand(len(centre), 1), lift[:, None]], dim=1)
            columns = torch.cat(
                [-2 * flat_points, (flat_points * flat_points).sum(-1, keepdim=True), ones], 1
            )
            # In blocks of about 2 MB: a fresh (B·P, M) table costs more in page faults than in
            # arithmetic, and a block stays in cache between the product and the test.
            if own:
                rows_b = rows.reshape(batch, primitives, 5)
                columns_b = columns.reshape(batch, count, 5).transpose(1, 2)
                step = max(1, BOUND_BLOCK // (count * primitives))
                hits = [
                    (rows_b[start : start + step] @ columns_b[start : start + step] < 0).nonzero()
                    + rows.new_tensor([start, 0, 0], dtype=torch.long)
                    for start in range(0, batch, step)
                ]
                b_hit, p_hit, m = torch.cat(hits).unbind(1)
                row = b_hit * primitives + p_hit
                point_row = b_hit * count + m  # row of the pair's point in flat_points
            else:
                step = max(1, BOUND_BLOCK // count)
                columns_t = columns.T.contiguous()
                hits = [
                    (rows[start : start + step] @ columns_t < 0).nonzero()
                    + rows.new_tensor([start, 0], dtype=torch.long)
                    for start in range(0, len(rows), step)
                ]
                row, m = torch.cat(hits).unbind(1)  # row = b · P + p
                point_row = m
            # Exact distances of the near pairs, through each pair's world-to-primitive map
            # [Rᵀ | −Rᵀ t] (index_select on flat rows: far faster than a 2-index gather).
            rotation_t = poses[..., :3, :3].transpose(-1, -2)
            inverse = torch.cat([rotation_t, -rotation_t @ poses[..., :3, 3:]], dim=-1)
            homogeneous = torch.cat([flat_points, ones], dim=1)
            local = torch.einsum(
                "nij,nj->ni",
                inverse.reshape(-1, 3, 4).index_select(0, row),
                homogeneous.index_select(0, point_row),
            )
            p = row % primitives
            distance = self._local_sdf(local, p)
            inside = distance < 0
            row, p, m, point_row = row[inside], p[inside], m[inside], point_row[inside]
            distance = distance[inside]
            b = torch.div(row, primitives, rounding_mode="floor")
            # A point inside two primitives (a capsule's cylinder and end sphere) keeps the deeper.
            order = torch.argsort(distance)
            _, pair = torch.unique(b[order] * count + m[order], return_inverse=True)
            first = torch.full(
                (int(pair.max()) + 1 if len(pair) else 0,), len(pair), device=row.device
            )
            first = first.scatter_reduce(
                0, pair, torch.arange(len(pair), device=row.device), "amin"
            )
            keep = order[first]
            b, p, m, point_row = b[keep], p[keep], m[keep], point_row[keep]
        frame = links.reshape(-1, 4, 4).index_select(
            0, b * links.shape[1] + self._primitive_link[p]
        )
        pose = frame @ self._primitive_origin.index_select(0, p)
        x = flat_points.index_select(0, point_row)
        local = ((x - pose[:, :3, 3])[:, None, :] @ pose[:, :3, :3]).squeeze(1)
        return b, m, p, self._local_sdf(local, p)

    def _local_sdf(self, local: torch.Tensor, primitive: torch.Tensor) -> torch.Tensor:
        """Signed distance (N,) of points (N, 3), each given in the frame of its primitive (N,)
        (columns of `primitive_links`)."""
        out = local[:, 0] * 0.0  # zeros that keep the graph, even with no points
        start = 0
        for group in self.primitive_groups:
            stop = start + len(group.link_index)
            sel = ((primitive >= start) & (primitive < stop)).nonzero().squeeze(1)
            if len(sel):
                out = out.index_copy(0, sel, group.pair_sdf(local[sel], primitive[sel] - start))
            start = stop
        return out

    def _primitive_distances(self, state: HandState, points: torch.Tensor) -> torch.Tensor:
        """(B, N, 3) -> (B, N, P_total): distance to every primitive, groups concatenated in `self.primitive_groups` order."""
        out = []
        for group in self.primitive_groups:
            pose = state.primitive_poses(group)  # (B, P, 4, 4), rigid: inverse is the transpose
            rel = points[:, None, :, :] - pose[:, :, None, :3, 3]
            local = rel @ pose[:, :, :3, :3]  # row vectors: (Rᵀ x)ᵀ = xᵀ R
            out.append(group.local_sdf(local).transpose(1, 2))
        return torch.cat(out, dim=-1)

    def self_penetration(self, state: HandState) -> torch.Tensor:
        """(B,) deepest penetration (m, ≥ 0) of any link's surface samples into a non-adjacent link's primitives.

        Sample-based: it can under-read by up to about `surface_spacing` / 2 at sharp overlaps.
        """
        dist = self._primitive_distances(state, state.surface_points)  # (B, S, P)
        dist = dist.masked_fill(~self._self_collision_mask, float("inf"))
        return (-dist.min(dim=-1).values).clamp(min=0).max(dim=-1).values

    # ---------------------------------------------------------------- set-up

    def _build_geometry(self, tensor) -> None:
        cfg = self.config
        prims = cfg.urdf.primitives
        used = {
            cfg.palm_link,
            *(p.link for p in prims),
            *(c.link for c in cfg.contact_points),
            *(link for link, _ in cfg.keypoints.values()),
            *cfg.fingertips,
        }
        if cfg.auto_contacts:
            used.update(cfg.auto_contacts.links)
        self.links: list[str] = [link for link in cfg.urdf.links if link in used]
        self._palm_index = self.links.index(cfg.palm_link)
        link_index = {name: i for i, name in enumerate(self.links)}

        self.primitive_groups: list[_PrimitiveGroup] = []
        ordered = []
        for kind in ("sphere", "box", "cylinder", "mesh"):
            group = [p for p in prims if p.kind == kind]
            if not group:
                continue
            ordered.extend(group)
            field = hull = None
            if kind == "mesh":
                field = GridSDF([mesh_geometry(p.mesh).grid for p in group])
                count = max(len(p.mesh.vertices) for p in group)
                hull = tensor(np.stack([np.resize(p.mesh.vertices, (count, 3)) for p in group]))
            self.primitive_groups.append(
                _PrimitiveGroup(
                    kind,
                    torch.tensor([link_index[p.link] for p in group], device=self.device),
                    tensor(np.stack([p.origin for p in group])),
                    tensor([list(p.size) for p in group]).reshape(len(group), -1),
                    field,
                    hull,
                )
            )
        self.primitive_links = [p.link for p in ordered]
        """Link of each primitive, in `_primitive_distances` column order."""
        self._primitive_link = torch.tensor(
            [link_index[p.link] for p in ordered], dtype=torch.long, device=self.device
        )
        self._primitive_origin = tensor(np.stack([p.origin for p in ordered]))
        self._primitive_reach = tensor([bounding_radius(p) + BOUND_MARGIN for p in ordered])
        """(P,) radius (m) of a sphere about each primitive's origin that holds it, plus slack."""

        # Dense samples per link, minus those inside another primitive of the same link
        # (a capsule's cylinder caps lie inside its end spheres).
        def link_samples(link: str, spacing: float) -> tuple[np.ndarray, np.ndarray]:
            # Samples of each primitive that lie inside or on another primitive of the same link
            # are dropped: a capsule's cylinder caps and their rims lie within its end spheres.
            mine = [p for p in prims if p.link == link]
            pts, nrm = [], []
            for i, p in enumerate(mine):
                local_p, local_n = sample_surface(p, spacing)
                world_p = local_p @ p.origin[:3, :3].T + p.origin[:3, 3]
                keep = np.ones(len(world_p), dtype=bool)
                for other in mine[:i] + mine[i + 1 :]:
                    inv = np.linalg.inv(other.origin)
                    keep &= primitive_sdf_numpy(other, world_p @ inv[:3, :3].T + inv[:3, 3]) > 1e-4
                pts.append(world_p[keep])
                nrm.append((local_n @ p.origin[:3, :3].T)[keep])
            if not pts:
                return np.zeros((0, 3)), np.zeros((0, 3))
            return np.concatenate(pts), np.concatenate(nrm)

        surface = [(link, *link_samples(link, self.surface_spacing)) for link in self.links]
        self._surface_link = torch.tensor(
            [link_index[name] for name, p, _ in surface for _ in range(len(p))],
            dtype=torch.long,
            device=self.device,
        )
        self._surface_xyz = tensor(np.concatenate([p for _, p, _ in surface]))
        self._surface_normal = tensor(np.concatenate([n for _, _, n in surface]))
        self._self_collision_mask = self._build_self_collision_mask(surface, ordered)

        self._build_spheres(ordered, link_index, tensor)
        self._build_gap_points(ordered, link_index, tensor)

        contacts = list(cfg.contact_points)
        if cfg.auto_contacts:
            contacts += self._auto_contacts(link_samples)
        if not contacts:
            raise ConfigError(
                f"{cfg.path}: no contact candidates could be generated; list `contacts.points`."
            )
        self.contact_links: list[str] = [c.link for c in contacts]
        """(C,) link of each contact candidate."""
        self._contact_link = torch.tensor(
            [link_index[c.link] for c in contacts], device=self.device
        )
        self._contact_xyz = tensor([list(c.xyz) for c in contacts])
        self._contact_normal = tensor([list(c.normal) for c in contacts])
        self.fingertip_mask = torch.tensor(
            [c.link in cfg.fingertips for c in contacts], device=self.device
        )
        """(C,) bool: the contact candidate is on a fingertip link."""
        finger_of_link = {link: f for f, links in cfg.fingers.items() for link in links}
        self.contact_fingers: list[str] = [finger_of_link.get(c.link, "palm") for c in contacts]
        """(C,) human finger name of each candidate's link, or "palm"."""

        self.keypoint_names: list[str] = list(cfg.keypoints)
        self.keypoint_indices = torch.tensor(
            [KEYPOINT_NAMES.index(k) for k in self.keypoint_names], dtype=torch.long
        )
        """(K,) index of each keypoint in the 21-point MANO order."""
        self._keypoint_link = torch.tensor(
            [link_index[link] for link, _ in cfg.keypoints.values()],
            dtype=torch.long,
            device=self.device,
        )
        self._keypoint_xyz = tensor([list(xyz) for _, xyz in cfg.keypoints.values()]).reshape(-1, 3)

    def _build_spheres(self, primitives, link_index, tensor) -> None:
        """Cover each primitive with spheres, the fast collision model optimizers use (as BODex does).

        A sphere is itself; a cylinder at least as long as it is wide gets spheres of its radius
        along its axis, at most a radius apart, the end ones touching the caps; a shorter one (a
        disc) gets spheres of its half-length on rings over its mid-plane; a box gets spheres of
        its smallest half-extent over its mid-plane, at most a radius apart; a mesh gets the
        inscribed spheres fitted to it (`sdx.hands.meshes.fit_spheres`). The cover lies inside
        the primitive, so sphere penetrations never over-state the exact ones, except on plates
        thinner than 2 × `MIN_PLATE_SPHERE_RADIUS`: their spheres take that radius (at most the
        middle half-extent) and stand out of the two faces by the difference, since a true cover
        would need hundreds of spheres (an EZGripper palm plate of 3 mm: 1,600 spheres, which made
        self-collision cost minutes per batch).

        The cover is not complete: box edges and corners, cylinder rims and the faces between
        spheres lie outside it (up to 18 mm at the XHand palm's corners). `_build_gap_points`
        puts points on the edges, and the object-into-hand energy uses the exact primitives
        (`inside_points`), so optimizers see the whole hand. A complete cover standing
        out at most 1 mm would need 384 (XHand) to 1,839 (Robotiq 3F) spheres; at 384-387 spheres
        the quadratic self-collision term ran 7 (Shadow) to 40 (XHand) times slower
        (benchmarks/collision_terms.py), and XHand's proximal finger spheres then overlapped at
        the open preset.
        """
        links, centres, radii, bodies = [], [], [], []
        for p in primitives:
            if p.kind == "mesh":
                geometry = mesh_geometry(p.mesh)
                local, radius = geometry.sphere_centres, geometry.sphere_radii
            elif p.kind == "sphere":
                local = np.zeros((1, 3))
                radius = p.size[0]
            elif p.kind == "cylinder" and p.size[1] >= p.size[0]:
                radius, half = p.size
                span = half - radius
                count = int(np.ceil(2 * span / radius)) + 1 if span > 1e-9 else 1
                local = np.stack(
                    [np.zeros(count), np.zeros(count), np.linspace(-span, span, count)], axis=1
                )
            elif p.kind == "cylinder":
                # A disc: spheres centred at the old cap centres stood out by its whole radius
                # (44 mm over the Barrett palm).
                radius = p.size[1]
                span = p.size[0] - radius
                ring = []
                for rho in np.linspace(0.0, span, int(np.ceil(span / radius)) + 1):
                    n = max(1, int(np.ceil(2 * np.pi * rho / radius)))
                    phi = np.arange(n) / n * 2 * np.pi
                    ring.append(np.stack([rho * np.cos(phi), rho * np.sin(phi), np.zeros(n)], 1))
                local = np.unique(np.round(np.concatenate(ring), 12), axis=0)
            else:
                half = np.asarray(p.size)
                thin = int(np.argmin(half))
                radius = max(
                    float(half[thin]), min(MIN_PLATE_SPHERE_RADIUS, float(np.median(half)))
                )
                axes = [a for a in range(3) if a != thin]
                ticks = []
                for a in axes:
                    span = half[a] - radius
                    count = int(np.ceil(2 * span / radius)) + 1 if span > 1e-9 else 1
                    ticks.append(np.linspace(-span, span, count))
                u, v = np.meshgrid(*ticks, indexing="ij")
                local = np.zeros((u.size, 3))
                local[:, axes[0]], local[:, axes[1]] = u.ravel(), v.ravel()
            centres.append(local @ p.origin[:3, :3].T + p.origin[:3, 3])
            links += [link_index[p.link]] * len(local)
            radii += list(np.broadcast_to(radius, len(local)))
            bodies += [p.link] * len(local)
        self._sphere_link = torch.tensor(links, dtype=torch.long, device=self.device)
        self._sphere_xyz = tensor(np.concatenate(centres)) if centres else tensor(np.zeros((0, 3)))
        self.sphere_radii = tensor(radii)
        """(K,) radii (m) of the collision spheres."""
        allowed = self._allowed_link_pairs()
        names = sorted(set(bodies))
        may_collide = np.array(
            [[(a, b) in allowed for b in names] for a in names], dtype=bool
        ).reshape(len(names), len(names))
        body = np.array([names.index(b) for b in bodies], dtype=int)
        mask = np.triu(may_collide[body[:, None], body[None, :]], k=1)
        self.sphere_pair_mask = torch.tensor(mask, device=self.device)
        """(K, K) True for sphere pairs i < j on links that may collide (not adjacent); the
        dense masked form was faster on CPU than gathering the pairs, even for 350 spheres."""

    @property
    def sphere_pair_reach(self) -> torch.Tensor:
        """(K, K) r_i + r_j for the pairs of `sphere_pair_mask`, −inf elsewhere: a pair overlaps
        where its centres are closer than this."""
        reach = self.sphere_radii[:, None] + self.sphere_radii[None, :]
        return torch.where(self.sphere_pair_mask, reach, -torch.inf)

    def _build_gap_points(self, primitives, link_index, tensor) -> None:
        """Points on the primitives' edges that the spheres miss, for the hand-into-object energy.

        Each primitive's edges at `GAP_POINT_SPACING` (box edges and corners, cylinder rims:
        `sample_edges`), less points inside another primitive of the same link, keeping those
        more than `GAP_TOLERANCE` outside every sphere of the link. Edges are where the inner
        spheres fall short most (18 mm at the XHand palm's corners) and what pokes into an object
        first. Faces get no points: a face pressed into a surface that is flat on the scale of
        the sphere spacing sinks the spheres beneath it as deep, and an object feature smaller
        than that pushing into a face is seen from the object's side (`inside_points`, exact).
        Each point keeps its link's nearest sphere and the distance to its centre, so the
        object's distance at that centre bounds the point's (an SDF changes by at most the
        distance moved) and points far from the object need no query.
        """
        centres = self._sphere_xyz.detach().cpu().double().numpy()
        radii = self.sphere_radii.detach().cpu().double().numpy()
        sphere_link = self._sphere_link.cpu().numpy()
        links, points, nearest, reach = [], [], [], []
        for link in self.links:
            mine = [p for p in primitives if p.link == link]
            if not mine:
                continue
            local = np.concatenate(
                [
                    sample_edges(p, GAP_POINT_SPACING) @ p.origin[:3, :3].T + p.origin[:3, 3]
                    for p in mine
                ]
            )
            union = np.full(len(local), np.inf)
            for p in mine:
                inv = np.linalg.inv(p.origin)
                union = np.minimum(
                    union, primitive_sdf_numpy(p, local @ inv[:3, :3].T + inv[:3, 3])
                )
            own = np.nonzero(sphere_link == link_index[link])[0]
            to_centre = np.linalg.norm(local[:, None] - centres[own][None], axis=-1)
            keep = (union > -1e-6) & ((to_centre - radii[own]).min(1) > GAP_TOLERANCE)
            closest = to_centre[keep].argmin(1)
            links += [link_index[link]] * int(keep.sum())
            points.append(local[keep])
            nearest.append(own[closest])
            reach.append(to_centre[keep][np.arange(len(closest)), closest])
        self._gap_link = torch.tensor(links, dtype=torch.long, device=self.device)
        self._gap_xyz = tensor(np.concatenate(points)) if points else tensor(np.zeros((0, 3)))
        self._gap_sphere = torch.tensor(
            np.concatenate(nearest) if nearest else np.zeros(0),
            dtype=torch.long,
            device=self.device,
        )
        """(Q,) the sphere nearest each gap point, on its link."""
        self._gap_reach = tensor(np.concatenate(reach)) if reach else tensor(np.zeros(0))
        """(Q,) distance (m) from each gap point to that sphere's centre."""

    def _zero_link_poses(self) -> dict[str, np.ndarray]:
        """Link poses relative to the palm at q = 0, float64 numpy (for set-up only)."""
        chain = self.config.urdf.chain()
        frames = chain.forward_kinematics(torch.zeros(1, self.dof, dtype=torch.float64))
        palm_inv = np.linalg.inv(frames[self.config.palm_link].get_matrix()[0].numpy())
        return {
            name: palm_inv @ frames[name].get_matrix()[0].numpy() for name in self.config.urdf.links
        }

    def _auto_contacts(self, link_samples) -> list:
        from sdx.hands.config import ContactPoint

        auto = self.config.auto_contacts
        poses = self._zero_link_poses()
        contacts = []
        for link in auto.links:
            if link in auto.palmar:
                palmar = np.asarray(auto.palmar[link])
            else:
                palmar = poses[link][:3, :3].T @ self.config.approach
            pts, nrm = link_samples(link, CONTACT_SAMPLE_SPACING)
            facing = nrm @ palmar
            keep = facing >= PALMAR_CONE_COS
            if not keep.any():
                raise ConfigError(
                    f"{self.config.path}: `contacts.auto` found no palmar surface on link {link!r}; "
                    f"set `contacts.auto.palmar.{link}` to its palmar direction."
                )
            pts, nrm, facing = pts[keep], nrm[keep], facing[keep]
            for i in _farthest_point_indices(pts, auto.per_link, int(np.argmax(facing))):
                contacts.append(
                    ContactPoint(link, tuple(pts[i]), tuple(nrm[i] / np.linalg.norm(nrm[i])))
                )
        return contacts

    def _allowed_link_pairs(self) -> set[tuple[str, str]]:
        """Ordered and reversed pairs of links that may collide with each other.

        Links joined by fixed joints form one rigid body; two bodies are adjacent (never
        checked) when a joint path joins them through bodies that carry no collision geometry.
        Pairs the hand.yaml lists in `ignore_collisions` never collide either.
        """
        if hasattr(self, "_allowed_pairs"):
            return self._allowed_pairs
        urdf = self.config.urdf
        body = {link: link for link in urdf.links}

        def find(link: str) -> str:
            while body[link] != link:
                link = body[link]
            return link

        for j in urdf.joints:
            if not j.movable:
                body[find(j.child)] = find(j.parent)
        has_geometry = {find(p.link) for p in urdf.primitives}
        neighbours: dict[str, set[str]] = {}
        for j in urdf.joints:
            if j.movable:
                a, b = find(j.parent), find(j.child)
                neighbours.setdefault(a, set()).add(b)
                neighbours.setdefault(b, set()).add(a)

        def near(start: str) -> set[str]:
            seen, frontier = {start}, [start]
            while frontier:
                for nxt in neighbours.get(frontier.pop(), ()):
                    if nxt not in seen:
                        seen.add(nxt)
                        if nxt not in has_geometry:
                            frontier.append(nxt)
            return seen

        geometry_links = sorted({p.link for p in urdf.primitives})
        ignored = {frozenset(pair) for pair in self.config.ignore_collisions}
        self._allowed_pairs = {
            (a, b)
            for a in geometry_links
            for b in geometry_links
            if find(b) not in near(find(a)) and frozenset((a, b)) not in ignored
        }
        return self._allowed_pairs

    def _build_self_collision_mask(self, surface, ordered) -> torch.Tensor:
        """(S, P) True where surface sample s may collide with primitive p (their links may collide)."""
        allowed = self._allowed_link_pairs()
        sample_links = [link for link, p, _ in surface for _ in range(len(p))]
        mask = np.array(
            [[(sl, p.link) in allowed for p in ordered] for sl in sample_links], dtype=bool
        )
        return torch.tensor(mask, device=self.device).reshape(len(sample_links), len(ordered))
