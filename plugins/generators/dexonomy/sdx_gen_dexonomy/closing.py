"""Dexonomy's grasp stage (`op/gen_grasp.py`) in torch: contact springs, filters, pregrasp, squeeze.

Dexonomy closes the hand in MuJoCo with the object fixed: virtual springs pull each template
contact on the hand toward its object point (500 N/m along the object normal, 100 N/m across,
`mujoco_env.py` L591-632) while frictionless contacts with a 1 mm object margin stop the hand,
the root welded loosely to its initial pose. sdx minimises the same spring energy plus stiff
penalties for the hand coming within the margin of the object (hand surface samples and
object samples against the hand's exact collision primitives), for the hand going below the
table and for its links overlapping, over the joints and (at a smaller step, the loose weld)
the wrist, by Adam. Nothing here runs a simulator.

Then Dexonomy's post-filters (`GraspFilter.forward`): joint limits; no penetration; every
required group touching (a contact candidate within 2 mm); the wrench error of the touching
candidates at μ 0.6 / 0.02 below 1e-3. The pregrasp pushes the hand out of an object margin
grown to 4.5 cm and must clear 4 cm; the squeeze adds JᵀF / kp to the joints, F = 10 × the
QP's contact forces.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
import torch

from sdx.transforms import homogeneous, matrix_from_6d, matrix_to_6d
from sdx_gen_dexonomy.adam import adam
from sdx_gen_dexonomy.grasp_types import GraspTemplate
from sdx_gen_dexonomy.table import SupportPlane, hand_heights
from sdx_gen_dexonomy.wrench_error import wrench_error_torch


class TemplateTables:
    """Per-type lookups of a batch mixing types, padded to the widest type G."""

    def __init__(self, hand, templates: list[GraspTemplate]):
        width = max(len(t.samples) for t in templates)
        self.width = width
        self.samples = torch.stack(
            [torch.nn.functional.pad(t.samples, (0, width - len(t.samples))) for t in templates]
        )
        """(K, G) each group's representative surface sample (0 for padding)."""
        self.mask = torch.stack([torch.arange(width) < len(t.samples) for t in templates])
        """(K, G) bool, the group is real."""
        member = torch.zeros(len(templates), width, len(hand.links), dtype=torch.bool)
        for k, t in enumerate(templates):
            for g, links in enumerate(t.group_links):
                member[k, g, links] = True
        self.member = member
        """(K, G, L) bool, link l belongs to group g."""


def _squared_hinge(x: torch.Tensor) -> torch.Tensor:
    return torch.relu(x).square()


def sphere_overlap(hand, state, margin: float = 0.0) -> torch.Tensor:
    """(B, K, K) overlap r_i + r_j + margin − ‖c_i − c_j‖ (m, ≥ 0) of spheres on links that may
    collide."""
    c = state.sphere_centers
    overlap = hand.sphere_radii[:, None] + hand.sphere_radii[None, :] + margin - torch.cdist(c, c)
    return torch.relu(overlap) * hand.sphere_pair_mask


@dataclass
class Scene:
    """What the grasp stage closes against: the object, its sample points and the table."""

    obj: object
    object_points: torch.Tensor
    """(M, 3) object surface samples kept off the hand while closing."""
    plane: SupportPlane | None
    """The support plane (None: no table)."""
    centre: np.ndarray
    """(3,) the point QP torques are taken about (the object's centre of mass, m)."""


def _first_true(mask: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
    """(index (B, K), valid (B, K)): per row the columns where mask (B, N) is set, padded to the
    longest row (K ≥ 1)."""
    width = max(int(mask.sum(-1).max()), 1)
    order = torch.argsort((~mask).to(torch.int8), dim=-1, stable=True)[:, :width]
    return order, torch.gather(mask, 1, order)


def _surface_at(hand, state, index: torch.Tensor) -> torch.Tensor:
    """(B, K, 3) the hand surface samples `index` (B, K) of each candidate, world frame."""
    rows = torch.arange(state.batch_size)[:, None]
    poses = state.link_matrices[rows, hand._surface_link[index]]
    local = hand._surface_xyz[index]
    return (poses[..., :3, :3] @ local[..., None]).squeeze(-1) + poses[..., :3, 3]


class NearSamples:
    """The samples the closing penalties look at: hand surface samples within `reach` of the
    object and object samples within `reach` of the hand, per candidate, found again every
    few steps (the table is checked on the hand's exact primitives, all of them). Far samples have no penalty and no gradient, so leaving them out
    changes nothing but the cost (the hand moves far less than `reach` between refreshes)."""

    def __init__(self, hand, scene: Scene, reach: float):
        self.hand, self.scene, self.reach = hand, scene, reach

    def refresh(self, state) -> None:
        scene = self.scene
        with torch.no_grad():
            surface = state.surface_points
            near = scene.obj.sdf(surface)[0] < self.reach
            self.hand_index, self.hand_valid = _first_true(near)
            points = scene.object_points.to(surface.dtype)
            distance = self.hand.signed_distance(state, points.expand(len(surface), *points.shape))
            self.object_index, self.object_valid = _first_true(distance < self.reach)

    def penalty(self, state, margin: float) -> torch.Tensor:
        """(B,) Σ squared depths (m²) inside the margin (m): hand in object, object in hand,
        hand near the table (the margin keeps the penalty's balance point off the surfaces,
        as MuJoCo's margins do)."""
        scene = self.scene
        surface = _surface_at(self.hand, state, self.hand_index)
        weight = self.hand_valid.to(surface.dtype)
        into_object = (_squared_hinge(margin - scene.obj.sdf(surface)[0]) * weight).sum(-1)
        below = _squared_hinge(margin - hand_heights(self.hand, state, scene.plane)).sum(-1)
        points = scene.object_points.to(surface.dtype)[self.object_index]
        distance = self.hand.signed_distance(state, points)
        into_hand = (_squared_hinge(margin - distance) * self.object_valid).sum(-1)
        return into_object + below + into_hand


def close_springs(
    hand,
    scene: Scene,
    wrist: torch.Tensor,
    actuated: torch.Tensor,
    samples: torch.Tensor,
    mask: torch.Tensor,
    targets: torch.Tensor,
    target_normals: torch.Tensor,
    config,
) -> tuple[torch.Tensor, torch.Tensor]:
    """Close the contact springs; returns (wrist (B, 4, 4), actuated (B, A)).

    samples, mask: (B, G) the spring points (hand surface samples) and which are real;
    targets, target_normals: (B, G, 3) their object points and outward normals.
    """
    margin = config.contact_margin
    goal = targets + margin * target_normals  # where the margin stops the contact
    weight = mask.to(wrist.dtype)
    t = wrist[:, :3, 3].clone().requires_grad_(True)
    r = matrix_to_6d(wrist[:, :3, :3]).clone().requires_grad_(True)
    z = actuated.clone().requires_grad_(True)
    near = NearSamples(hand, scene, config.near_distance)
    step = [0]

    def energy() -> torch.Tensor:
        state = hand.forward_kinematics(
            hand.joints_from_actuated(z), homogeneous(matrix_from_6d(r), t)
        )
        if step[0] % config.near_refresh_steps == 0:
            near.refresh(state)
        step[0] += 1
        delta = goal - _surface_at(hand, state, samples)
        along = (delta * target_normals).sum(-1)
        across = delta - along[..., None] * target_normals
        spring = 0.5 * (
            config.spring_normal * along.square() + config.spring_tangent * across.square().sum(-1)
        )
        overlap = sphere_overlap(hand, state, margin).square().sum((1, 2))
        penalty = near.penalty(state, margin) + overlap
        return (spring * weight).sum(-1) + 0.5 * config.collision_stiffness * penalty

    adam(
        [z, t, r],
        [config.lr_joints, config.lr_wrist_translation, config.lr_wrist_rotation],
        config.close_steps,
        energy,
        lambda: z.copy_(hand.clamp_actuated(z)),
        config.settle_steps,
        config.close_restart_steps,
    )
    return homogeneous(matrix_from_6d(r.detach()), t.detach()), z.detach()


@dataclass
class GraspCheck:
    """Dexonomy's post-filter measures of a batch of grasps, (B,) each (numpy)."""

    within_limits: np.ndarray
    """bool, every actuated joint inside its limits."""
    penetration: np.ndarray
    """m, deepest hand/object interpenetration both ways (docs/design.md §4's definition)."""
    self_penetration: np.ndarray
    """m, `Hand.self_penetration`."""
    table_penetration: np.ndarray
    """m, deepest hand collision primitive below the support plane (≥ 0; 0 without a table)."""
    group_distance: np.ndarray
    """m, the farthest required group from the surface (its links' nearest surface sample)."""
    groups_touching: np.ndarray
    """bool, every required group has a link within the contact threshold."""
    contact_count: np.ndarray
    """links within the contact threshold (each makes one contact, at its nearest sample)."""
    qp_error: np.ndarray
    """Dexonomy's wrench error over those contacts (inf without any)."""
    contacts: torch.Tensor
    """(B, L) the surface sample of each link's contact (its nearest to the object)."""
    contact_forces: torch.Tensor
    """(B, L, 3) the QP's forces on the object at each link's contact (normal parts sum to 1;
    zero for links not touching)."""


def check_grasps(hand, scene: Scene, wrist, actuated, member: torch.Tensor, config) -> GraspCheck:
    """The post-filter measures at grasps wrist (B, 4, 4), actuated (B, A); member (B, G, L) says
    which links belong to each required group (all False for padding groups).

    Contacts as MuJoCo reports them, one per touching body: for each link, its surface sample
    nearest the object, if within `contact_threshold`, projected onto the surface.
    """
    obj = scene.obj
    with torch.no_grad():
        state = hand.forward_kinematics(hand.joints_from_actuated(actuated), wrist)
        surface = state.surface_points
        distance, gradient = obj.sdf(surface)
        into_object = (-distance).clamp_min(0).amax(-1)
        all_points = torch.as_tensor(obj.surface_points).to(wrist.dtype)
        into_hand = torch.cat(
            [
                (-hand.signed_distance(part, all_points.expand(part.batch_size, *all_points.shape)))
                .clamp_min(0)
                .amax(-1)
                for part in _chunks(hand, state, 64)
            ]
        )
        heights = hand_heights(hand, state, scene.plane)
        table = (
            (-heights).clamp_min(0).amax(-1)
            if heights.shape[-1]
            else heights.new_zeros(len(surface))
        )
        on_link = hand._surface_link[None, :] == torch.arange(len(hand.links))[:, None]  # (L, S)
        gap = torch.where(on_link[None], distance.abs()[:, None, :], torch.inf)  # (B, L, S)
        link_gap, nearest = gap.min(-1)  # (B, L)
        touching = link_gap <= config.contact_threshold
        per_group = torch.where(member, link_gap[:, None, :], torch.inf).amin(-1)  # (B, G)
        real = member.any(-1)
        group_distance = torch.where(real, per_group, 0.0).amax(-1)
        groups_touching = ((per_group <= config.contact_threshold) | ~real).all(-1)
        rows = torch.arange(len(surface))[:, None]
        outward = torch.nn.functional.normalize(gradient[rows, nearest], dim=-1)
        on_surface = surface[rows, nearest] - distance[rows, nearest][..., None] * outward
        self_depth = hand.self_penetration(state)
    error, forces = wrench_error_torch(
        on_surface, outward, touching, config.qp_friction, config.qp_torsion, scene.centre
    )
    limits = (actuated >= hand.actuated_lower) & (actuated <= hand.actuated_upper)
    return GraspCheck(
        within_limits=limits.all(-1).numpy(),
        penetration=torch.maximum(into_object, into_hand).double().numpy(),
        self_penetration=self_depth.double().numpy(),
        table_penetration=table.double().numpy(),
        group_distance=group_distance.double().numpy(),
        groups_touching=groups_touching.numpy(),
        contact_count=touching.sum(-1).numpy(),
        qp_error=error,
        contacts=nearest,
        contact_forces=torch.as_tensor(forces, dtype=wrist.dtype),
    )


def _chunks(hand, state, size: int):
    """The state's candidates in slices of `size` (the hand's distance at every object sample
    holds B × N × primitives values)."""
    for start in range(0, state.batch_size, size):
        stop = min(start + size, state.batch_size)
        yield type(state)(hand, state.link_matrices[start:stop], state.joints[start:stop])


def grasp_verdict(check: GraspCheck, config) -> tuple[np.ndarray, np.ndarray]:
    """(passed (B,) bool, reason (B,) str: the first post-filter failed, Dexonomy's order)."""
    tests = [
        ("joint_limits", check.within_limits),
        ("penetration", check.penetration <= config.max_penetration),
        ("self_penetration", check.self_penetration <= config.max_penetration),
        ("table_penetration", check.table_penetration <= config.max_penetration),
        ("contact", check.groups_touching),
        ("qp", check.qp_error <= config.qp_threshold),
    ]
    reason = np.full(len(check.penetration), "", dtype=object)
    for name, ok in tests:
        reason[(reason == "") & ~np.asarray(ok, dtype=bool)] = name
    return reason == "", reason.astype(str)


def pregrasp(hand, scene: Scene, wrist, actuated, config):
    """Dexonomy's pregrasp: the hand pushed out of an object margin that grows to
    `pregrasp_margin` over the first half of the steps (gen_grasp.py L204-223), here by Adam on
    Σ_spheres hinge(margin − clearance)² plus the table and self-overlap penalties, over the
    joints and the wrist. Returns (wrist (B, 4, 4), actuated (B, A), clearance (B,) m: the
    smallest distance of the hand's surface samples to the object)."""
    t = wrist[:, :3, 3].clone().requires_grad_(True)
    r = matrix_to_6d(wrist[:, :3, :3]).clone().requires_grad_(True)
    z = actuated.clone().requires_grad_(True)
    steps = max(config.pregrasp_steps, 1)
    step = [0]

    def energy() -> torch.Tensor:
        ramp = min((step[0] + 1) / steps * 2.0, 1.0)
        step[0] += 1
        state = hand.forward_kinematics(
            hand.joints_from_actuated(z), homogeneous(matrix_from_6d(r), t)
        )
        centres, radii = state.sphere_centers, hand.sphere_radii
        clearance = scene.obj.sdf(centres)[0] - radii
        push = _squared_hinge(config.pregrasp_margin * ramp - clearance).sum(-1)
        table = _squared_hinge(-hand_heights(hand, state, scene.plane)).sum(-1)
        overlap = sphere_overlap(hand, state).square().sum((1, 2))
        return push + table + overlap

    adam(
        [z, t, r],
        [config.lr_joints, config.pregrasp_lr_translation, config.lr_wrist_rotation],
        steps,
        energy,
        lambda: z.copy_(hand.clamp_actuated(z)),
    )
    pre_wrist, pre_z = homogeneous(matrix_from_6d(r.detach()), t.detach()), z.detach()
    with torch.no_grad():
        state = hand.forward_kinematics(hand.joints_from_actuated(pre_z), pre_wrist)
        clearance = scene.obj.sdf(state.surface_points)[0].amin(-1)
    return pre_wrist, pre_z, clearance.double().numpy()


def squeeze(hand, wrist, actuated, check: GraspCheck, config) -> torch.Tensor:
    """(B, A) squeeze joints: actuated + Jᵀ(s·F) / kp (Dexonomy `get_squeeze_qpos`,
    mujoco_env.py L681-721): F (B, L, 3) the QP's forces on the object at each link's contact,
    applied at that point of the hand, s = `squeeze_force_scale`, J the points' Jacobian w.r.t.
    the actuated joints (the wrist held), kp each actuated joint's drive stiffness:
    effort / `squeeze_saturation_angle`, as sdx's simulators set their position drives."""
    from sdx.simulation.types import urdf_efforts

    effort = urdf_efforts(Path(hand.config.urdf_path), tuple(hand.actuated_names))
    stiffness = torch.as_tensor(effort / config.squeeze_saturation_angle, dtype=actuated.dtype)
    z = actuated.clone().requires_grad_(True)
    state = hand.forward_kinematics(hand.joints_from_actuated(z), wrist)
    points = _surface_at(hand, state, check.contacts)
    work = (config.squeeze_force_scale * check.contact_forces * points).sum()
    (torque,) = torch.autograd.grad(work, z)
    return hand.clamp_actuated(actuated + torque / stiffness)
