"""The BODex refiner: bilevel grasp optimisation (Chen et al., ICRA 2025) as its source runs it.

Upper level (JYChen18/BODex `task/gradient_grasp_fc.yml`, cuRobo `NewtonOptBase`): 500 steps
of gradient descent with each variable group's gradient scaled to unit length per candidate,
momentum and stepwise-decayed step sizes (`sdx.generation.optim.GroupNormalizedDescent`), over
wrist translation, wrist rotation (6D) and actuated joints; the last iterate is the grasp. Its
cost, by stage (`grasp_contact_strategy`, progress p = k / iterations):

- p < 0.6: 100 · mean over the six unit forces of the lower-level QP energy ‖G f* − k w‖²
  (`contact_qp.py`, re-solved every 5 steps, f* held fixed) + 1000 · mean over the fingertips
  of (sdf − 0.01)²: one contact per fingertip, 1 cm off the surface, differentiated by BODex's
  clamped finite differences (`_Problem.perturbed_contacts`);
- p ≥ 0.6: contact points and normals frozen; 1000 · mean ‖pad − (p* + d n*)‖² (faded out
  over p ∈ [0.9, 1]) + 1000 · mean ‖m − (p* + d n*)‖² + 10 · mean (sdf(m) − d)², m each
  fingertip link's point nearest the object (re-chosen every 5 steps), d = 0.01 until p = 0.8,
  then 0: the pose at p = 0.8 is the **pregrasp**, the last one the **grasp**;
- always: collision 100 · Σ over the hand's spheres of a smooth hinge with an activation
  distance (1 cm; 2 mm in the last stage, when fingertip links may sink 2 mm) plus the depth of
  what the spheres miss (`terms.gap_points_in_object`, `terms.object_in_hand`); the table
  (`obj.support_plane`, BODex's tabletop cuboid) with the same hinge on every primitive's
  lowest point; self-collision 100 · the worst sphere pair within 2 mm; joint bounds 100 · the
  squared excursion into the outer 10 % of each range.

**Squeeze** = 2 · grasp − pregrasp joints, wrist at the grasp (BODex
`example_grasp/plan_batch_env.py`). docs/methods.md has every value with its source line.

    >>> batch = synthesize(hand, obj, get_plugin("sdx.generators", "bodex"), n=64)
"""

from __future__ import annotations

from dataclasses import dataclass

import torch

from sdx.generation import terms
from sdx.generation.components import as_generators, batches_objects
from sdx.generation.optim import GroupNormalizedDescent
from sdx.generation.refined import Refined
from sdx.generation.seeds import Seeds
from sdx.hands.config import HUMAN_FINGERS
from sdx.objects.batch import ObjectBatch
from sdx.objects.support import primitive_heights
from sdx.transforms import homogeneous, matrix_from_6d, matrix_to_6d
from sdx_gen_bodex.contact_qp import UNIT_FORCES, ContactForceQP, pressure_constraints


@dataclass(frozen=True)
class BilevelConfig:
    """BODex's published settings (JYChen18/BODex, `src/curobo/content/configs/task/
    gradient_grasp_fc.yml` and the hands' `fc.yml`); docs/methods.md traces each to its line."""

    # ------------------------------------------------------------------ upper level: steps
    iterations: int = 500
    """Upper-level steps (`n_iters`)."""
    step_sizes: tuple[float, float, float] = (0.001, 0.02, 0.01)
    """Step size per unit-norm direction for translation (m), rotation and joints (rad):
    BODex's `base_scale` × `line_search_scale` = 0.001, 0.01, 0.01, with the rotation a unit
    quaternion, where a tangent step of 0.01 turns the hand by 2 × 0.01 = 0.02 rad. Here the
    rotation is 6D (two frame columns, Gram–Schmidt); a step of length δ along the gradient
    turns the frame by δ, so 0.02 gives BODex's turn per step."""
    momentum: float = 0.9
    """m ← (momentum · m + d) / 2 (`momentum: True`, newton_base.py)."""
    decay: float = 0.95
    """Step sizes are multiplied by this every `decay_every` steps (`lr_decay_rate`)."""
    decay_every: int = 50
    """Steps between decays (`inner_iters`)."""
    step_cap: float = 0.9
    """A step is scaled down so that no joint's |m| exceeds this fraction of its range
    (`step_scale` 0.9, grasp_solver.py)."""
    joint_groups: str = "fingers"
    """How joint gradients are normalised: "fingers", one unit-norm group per finger of
    hand.yaml `fingers` (BODex's Shadow `grad_group_names`), or "all", one group for every
    joint (BODex's Allegro and LEAP, which name no groups)."""

    # ------------------------------------------------------------------ lower level: the QP
    friction: float = 0.1
    """μ of the friction pyramid during synthesis (`miu_coef`)."""
    cone_edges: int = 8
    """Edges of the friction pyramid."""
    pressure: tuple[float, float] = (0.01, 1.0)
    """Bounds of each contact's normal force (units of the unit target force)."""
    pressure_sums: tuple[tuple[str, float], ...] = (("all", 1.0), ("opposing", 0.4), ("thumb", 0.5))
    """(fingers, lower bound) of Σ pressure (`pressure_constraints`): "all" the fingertips,
    "opposing" the non-thumb fingers but the outermost (Shadow ff+mf+rf, Allegro/LEAP
    index+middle), "thumb" the thumb; a group the hand lacks is left out."""
    pressure_regularization: float = 0.01
    """ε of ε Σ p² in the QP objective (not in the energy the upper level sees)."""
    wrench_scale: float = 0.21
    """k, the target wrench's scale. BODex's k row reads l = −k_lower + 0.01 = −0.19 above
    h = −k_lower − 0.01 = −0.21, and ReLU-QP's clamp then pins −k at −0.21 (qp.py), so k is a
    constant 0.21, not a variable ≥ 0.2."""
    solve_interval: int = 5
    """Steps between QP solves; the forces are held in between (`solve_interval`)."""
    qp_iterations: int = 20
    """Interior-point iterations of a cold QP solve (sdx's solver; BODex's ReLU-QP ADMM
    stops at 1e-3 residual)."""
    qp_warm_iterations: int = 15
    """Interior-point iterations of a solve warm-started from the previous one."""

    # ------------------------------------------------------------------ upper level: cost
    w_grasp: float = 100.0
    """Weight of the mean QP energy over the six unit forces."""
    w_distance: float = 1000.0
    """Weight of the mean squared contact-distance error (per m²)."""
    w_regularization: float = 10.0
    """Weight of the mean squared signed-distance error of the nearest fingertip points once
    the contacts are frozen (per m²)."""
    w_collision: float = 100.0
    """Weight of the hand–object and hand–table collision costs (per m)."""
    w_self: float = 100.0
    """Weight of the self-collision cost (per m)."""
    w_bound: float = 100.0
    """Weight of the joint-bound cost (per rad²; divided by the range where it is < 1 rad)."""
    stages: tuple[float, float, float] = (0.0, 0.6, 0.8)
    """Progress at which each stage starts (`opt_progress`); the pregrasp is the pose at the last."""
    stage_distances: tuple[float, float, float] = (0.01, 0.01, 0.0)
    """Target distance (m) of the fingertip contacts from the surface per stage (`distance`)."""
    clearance_floor: float = 0.002
    """Smallest contact distance (m) of a sphere not on a fingertip link."""
    fingertip_sink: float = 0.002
    """m subtracted from the stage distance for spheres of fingertip links, so that at the end
    they may sink this far into the object."""
    activation_floor: float = 0.005
    """Smallest activation distance (m) of the collision hinge (`max(cd.max(), 0.005)`)."""
    fade_start: float = 0.9
    """Progress from which the pad-to-target term fades linearly to 0 at the end."""
    perturbation: tuple[float, float] = (0.01, 0.02)
    """Range (m) of the finite-difference steps of the stage-0 contact query
    (`perturb_strength_bound`), one per axis direction ±x ±y ±z, from a Halton sequence."""
    perturbation_clamp: tuple[float, float] = (0.01, 0.1)
    """Largest change of the contact point (m) and of the unit normal that one perturbation
    may count (warp_primitives.py: "clamp derivative to help balance gws cost and distance
    cost")."""
    nearest_interval: int = 5
    """Steps between re-choosing each fingertip link's point nearest the object."""
    self_activation: float = 0.002
    """Activation distance (m) of the self-collision cost; a sphere pair already closer than
    this at the open preset keeps its rest gap instead (cuRobo configs ignore such pairs)."""
    bound_activation: float = 0.1
    """Fraction of each joint's range, at either end, where the bound cost acts."""
    object_points: int = 512
    """Object surface samples tested against the hand's exact primitives (sdx)."""


# ------------------------------------------------------------------------------- the hand's parts


def fingertip_pads(hand) -> tuple[torch.Tensor, list[str], list[str]]:
    """Per fingertip link that has contact candidates: the candidate farthest from the link's
    origin (the pad at the tip, where BODex puts its one contact sphere per finger, e.g.
    `rh_ffdistal/2`), as (n,) indices into the contacts, with the link and finger names."""
    finger_of = {link: f for f, links in hand.config.fingers.items() for link in links}
    pads, links, fingers = [], [], []
    for link in hand.config.fingertips:
        index = [i for i, name in enumerate(hand.contact_links) if name == link]
        if index:
            reach = hand._contact_xyz[index].norm(dim=-1)
            pads.append(index[int(reach.argmax())])
            links.append(link)
            fingers.append(finger_of.get(link, link))
    return torch.tensor(pads, dtype=torch.long), links, fingers


def pressure_groups(
    fingers: list[str], sums: tuple[tuple[str, float], ...]
) -> list[tuple[list[int], float]]:
    """The pressure-sum constraints as (contact indices, lower bound) for contacts on
    `fingers` (human finger names, one per contact); see `BilevelConfig.pressure_sums`."""
    order = [f for f in HUMAN_FINGERS if f in fingers and f != "thumb"]
    members = {
        "all": list(range(len(fingers))),
        "thumb": [i for i, f in enumerate(fingers) if f == "thumb"],
        "opposing": [i for i, f in enumerate(fingers) if f in order[:-1]],
    }
    out = []
    for name, lower in sums:
        if name not in members:
            raise ValueError(f"pressure_sums: unknown group {name!r}; use all, opposing or thumb")
        if members[name]:
            out.append((members[name], lower))
    return out


def joint_group_labels(hand, mode: str) -> torch.Tensor:
    """(A,) a group label per actuated joint: the finger (hand.yaml `fingers`) its child link
    belongs to with `mode` "fingers" (joints on no finger share one more group), all 0 with
    "all"."""
    if mode == "all":
        return torch.zeros(hand.actuated_dof, dtype=torch.long)
    if mode != "fingers":
        raise ValueError(f"joint_groups must be 'fingers' or 'all', got {mode!r}")
    finger_of = {link: f for f, links in hand.config.fingers.items() for link in links}
    child = {j.name: j.child for j in hand.config.urdf.joints}
    names = [finger_of.get(child[j], "") for j in hand.actuated_names]
    labels = sorted(set(names))
    return torch.tensor([labels.index(n) for n in names], dtype=torch.long)


# --------------------------------------------------------------------------------- the lower level


def contact_frames(normals: torch.Tensor) -> torch.Tensor:
    """(..., 3, 3) contact frames [inward normal, tangent, tangent] (columns) from outward
    object normals (..., 3); the first tangent from world y (z when the normal is within 8° of
    y), as BODex's `utils_1axis_to_3axes` builds them."""
    inward = -normals
    y = torch.tensor([0.0, 1.0, 0.0], dtype=normals.dtype)
    z = torch.tensor([0.0, 0.0, 1.0], dtype=normals.dtype)
    reference = torch.where((inward * y).sum(-1, keepdim=True).abs() > 0.99, z, y)
    tangent = torch.nn.functional.normalize(
        reference - (reference * inward).sum(-1, keepdim=True) * inward, dim=-1
    )
    return torch.stack([inward, tangent, torch.linalg.cross(inward, tangent, dim=-1)], dim=-1)


def grasp_matrix(
    points: torch.Tensor, normals: torch.Tensor, centre: torch.Tensor, length
) -> torch.Tensor:
    """(B, 6, 3n) grasp matrix of contact points (B, n, 3) with outward normals (B, n, 3):
    per contact, the wrench [a; (p − centre) / length × a] of each frame axis a (BODex
    `grasp_energy/base.py`: torques about the centre of gravity over half the OBB diagonal);
    `centre` (3,) or (B, 1, 3) and `length` (m, a float or (B, 1, 1)) per candidate's object."""
    frames = contact_frames(normals)  # (B, n, 3, 3)
    arm = ((points - centre) / length)[..., None].expand_as(frames)
    torques = torch.linalg.cross(arm, frames, dim=-2)
    blocks = torch.cat([frames, torques], dim=-2)  # (B, n, 6, 3)
    return blocks.permute(0, 2, 1, 3).reshape(points.shape[0], 6, -1)


def qp_energy(grasp: torch.Tensor, forces: torch.Tensor, targets: torch.Tensor) -> torch.Tensor:
    """(B, E) ‖G f − t_e‖² for grasp matrices (B, 6, 3n), fixed forces (B, E, 3n) and scaled
    target wrenches (E, 6); differentiable in G."""
    residual = torch.einsum("bdc,bec->bed", grasp, forces.to(grasp.dtype)) - targets.to(grasp.dtype)
    return (residual**2).sum(-1)


# --------------------------------------------------------------------------------- the upper level

HALTON_BASES = (2, 3, 5, 7, 11, 13)


def halton(start: int, count: int, dims: int) -> torch.Tensor:
    """(count, dims) points start … start + count − 1 of the unscrambled Halton sequence in
    [0, 1) (scipy's `qmc.Halton(scramble=False)`, which cuRobo's `HaltonGenerator` wraps)."""
    index = torch.arange(start, start + count, dtype=torch.int64)
    columns = []
    for base in HALTON_BASES[:dims]:
        value = torch.zeros(count, dtype=torch.float64)
        rest, scale = index.clone(), 1.0 / base
        while bool((rest > 0).any()):
            value += scale * (rest % base).double()
            rest //= base
            scale /= base
        columns.append(value)
    return torch.stack(columns, dim=1)


def clamp_length(change: torch.Tensor, limit: float) -> torch.Tensor:
    """change (..., 3) shortened to at most `limit` long."""
    length = change.norm(dim=-1, keepdim=True).clamp(min=1e-7)
    return change * (limit / length).clamp(max=1.0)


def through_jacobian(value: torch.Tensor, jacobian: torch.Tensor, at: torch.Tensor) -> torch.Tensor:
    """`value` (..., k) whose derivative in `at` (..., 3) is `jacobian` (..., k, 3): the value
    is unchanged, autograd sees the given Jacobian instead of the true one."""
    moved = at - at.detach()
    return value.detach() + (jacobian @ moved[..., None])[..., 0]


def self_collision_worst(hand, state, activation: torch.Tensor) -> torch.Tensor:
    """(B,) the worst pair's r_i + r_j − ‖c_i − c_j‖ + a_ij over sphere pairs on links that may
    collide, clamped at 0 (cuRobo's self-collision kernel keeps only the worst pair); a_ij
    (K, K) m."""
    batch, overlap = terms.overlapping_sphere_pairs(hand, state, activation)
    worst = state.sphere_centers.new_zeros(state.batch_size)
    return worst.scatter_reduce(0, batch, overlap, "amax", include_self=True)


def rest_activation(hand, activation: float) -> torch.Tensor:
    """(K, K) per sphere pair, `activation` or the pair's gap at the open preset if smaller."""
    with torch.no_grad():
        z = hand.preset("open")[None]
        state = hand.forward_kinematics(hand.joints_from_actuated(z), None)
        c = state.sphere_centers[0]
        gap = torch.cdist(c, c) - hand.sphere_radii[:, None] - hand.sphere_radii[None, :]
    return gap.clamp(min=0, max=activation)


def joint_bound_cost(actuated, lower, upper, fraction: float) -> torch.Tensor:
    """(B,) cuRobo's bound cost: Σ_j w_j · (excursion into the outer `fraction` of the range)²,
    w_j = 1 / range where the range is below 1 rad."""
    span = upper - lower
    inner_low, inner_high = lower + fraction * span, upper - fraction * span
    excursion = torch.relu(inner_low - actuated) + torch.relu(actuated - inner_high)
    weight = torch.where(span < 1.0, 1.0 / span, torch.ones_like(span))
    return (weight * excursion**2).sum(-1)


class _Problem:
    """The upper-level cost of one batch: the pose, the contacts, the staged terms."""

    def __init__(self, hand, objects: ObjectBatch, config: BilevelConfig, object_points):
        self.hand, self.obj, self.config = hand, objects, config
        dtype = hand.dtype
        self.object_points = object_points
        self.centre = objects.centres(dtype)  # (B, 1, 3)
        self.length = objects.half_diagonals(dtype)  # (B, 1, 1)
        self.pads, self.tip_links, fingers = fingertip_pads(hand)
        constraints = pressure_constraints(
            len(self.pads),
            config.friction,
            config.cone_edges,
            config.pressure,
            pressure_groups(fingers, config.pressure_sums),
        )
        self.qp = ContactForceQP(
            constraints,
            config.pressure_regularization,
            config.qp_iterations,
            config.qp_warm_iterations,
        )
        self.targets = (config.wrench_scale * UNIT_FORCES).to(dtype)
        tips = set(self.tip_links)
        sphere_links = [hand.links[i] for i in hand._sphere_link.tolist()]
        self.on_tip = torch.tensor([link in tips for link in sphere_links])
        self.self_activation = rest_activation(hand, config.self_activation)
        self.plane = objects.planes()
        # Each fingertip link's surface samples, for its point nearest the object.
        link_index = [hand.links.index(link) for link in self.tip_links]
        self.tip_link_index = torch.tensor(link_index, dtype=torch.long)
        self.tip_samples = [torch.nonzero(hand._surface_link == i).squeeze(-1) for i in link_index]
        # Stage state, set by the driver.
        self.forces: torch.Tensor | None = None  # (B, E, 3n) held lower-level solution
        self.frozen: tuple[torch.Tensor, torch.Tensor] | None = None  # p*, n* (B, n, 3)
        self.nearest: torch.Tensor | None = None  # (B, n) sample index per fingertip link
        self.stage = 0
        self.progress = 0.0
        self.perturbations = 0  # Halton points used so far

    @staticmethod
    def pose(x: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        return homogeneous(matrix_from_6d(x[:, 3:9]), x[:, :3]), x[:, 9:]

    def state(self, x: torch.Tensor):
        wrist, actuated = self.pose(x)
        return self.hand.forward_kinematics(self.hand.joints_from_actuated(actuated), wrist)

    def contacts(self, state):
        """Pads (B, n, 3), their signed distances (B, n), outward normals and surface points."""
        points = state.contact_points[:, self.pads]
        distance, gradient = self.obj.sdf(points)
        normals = torch.nn.functional.normalize(gradient, dim=-1)
        return points, distance, normals, points - distance[..., None] * normals

    def perturbed_contacts(self, state):
        """`contacts` with BODex's stage-0 derivatives: the contact point, distance and normal
        as functions of each pad are differentiated by one-sided finite differences along
        ±x ±y ±z (steps from `perturbation`), each change clamped to `perturbation_clamp`, the
        six quotients averaged (warp_primitives.py `get_sphere_pdn_w_perturb`, backward:
        `mean(dim=-3)`); an axis gets two of the six, so the Jacobian is about a third of the
        true one, for the QP and distance terms alike."""
        c = self.config
        points = state.contact_points[:, self.pads]
        with torch.no_grad():
            base = points.detach()
            distance, gradient = self.obj.sdf(base)
            normals = torch.nn.functional.normalize(gradient, dim=-1)
            surface = base - distance[..., None] * normals
            count = base.shape[1]
            low, high = c.perturbation
            strength = low + (high - low) * halton(self.perturbations, count, 6)
            self.perturbations += count
            directions = torch.cat([torch.eye(3), -torch.eye(3)]).to(base.dtype)  # (6, 3)
            steps = directions * strength.to(base.dtype)[..., None]  # (n, 6, 3)
            moved = base[:, :, None] + steps  # (B, n, 6, 3)
            d_moved, g_moved = self.obj.sdf(moved)
            n_moved = torch.nn.functional.normalize(g_moved, dim=-1)
            s_moved = moved - d_moved[..., None] * n_moved
            limit_point, limit_normal = c.perturbation_clamp
            change = clamp_length(s_moved - surface[:, :, None], limit_point)
            turn = clamp_length(n_moved - normals[:, :, None], limit_normal)
            turn = torch.nn.functional.normalize(normals[:, :, None] + turn, dim=-1)
            turn = turn - normals[:, :, None]
            # One-sided quotients: perturbation j along axis a fills column a only.
            axis = steps.sum(-1)  # (n, 6) the signed step along its axis
            column = torch.eye(3, dtype=base.dtype)[[0, 1, 2, 0, 1, 2]]  # (6, 3)
            weight = column / axis[..., None] / 6.0  # (n, 6, 3)
            j_surface = torch.einsum("bnjk,njl->bnkl", change, weight)
            j_normal = torch.einsum("bnjk,njl->bnkl", turn, weight)
            j_distance = torch.einsum("bnj,njl->bnl", d_moved - distance[..., None], weight)
        surface = through_jacobian(surface, j_surface, points)
        normals = through_jacobian(normals, j_normal, points)
        distance = through_jacobian(distance[..., None], j_distance[..., None, :], points)[..., 0]
        return points, distance, normals, surface

    def grasp(self, state) -> torch.Tensor:
        _, _, normals, surface = self.contacts(state)
        return grasp_matrix(surface, normals, self.centre, self.length)

    def solve(self, x: torch.Tensor) -> None:
        """Re-solve the lower level at x and hold the forces."""
        with torch.no_grad():
            grasp = self.grasp(self.state(x))
        self.forces = self.qp.solve(grasp, self.targets)

    def freeze(self, x: torch.Tensor) -> None:
        with torch.no_grad():
            _, _, normals, surface = self.contacts(self.state(x))
        self.frozen = (surface, normals)

    def tip_points(self, state) -> torch.Tensor:
        """(B, n, 3) each fingertip link's chosen nearest point, moved with its link."""
        local = self.hand._surface_xyz[self.nearest]  # (B, n, 3)
        poses = state.link_matrices[:, self.tip_link_index]  # (B, n, 4, 4)
        return (poses[..., :3, :3] @ local[..., None])[..., 0] + poses[..., :3, 3]

    def choose_nearest(self, x: torch.Tensor) -> None:
        with torch.no_grad():
            samples = self.state(x).surface_points
            chosen = []
            for index in self.tip_samples:
                distance, _ = self.obj.sdf(samples[:, index])
                chosen.append(index[distance.argmin(-1)])
        self.nearest = torch.stack(chosen, dim=1)

    def distances(self) -> tuple[float, float, float, float]:
        """The current stage's contact distance d and, for the collision cost, the contact
        distance of fingertip-link spheres and of the others and the activation distance (m)
        (primitive_collision_cost.py: d − 0.002, max(d, 0.002), max of both and 0.005)."""
        c = self.config
        d = c.stage_distances[self.stage]
        tip, other = d - c.fingertip_sink, max(d, c.clearance_floor)
        return d, tip, other, max(tip, other, c.activation_floor)

    def terms(self, x: torch.Tensor) -> dict[str, torch.Tensor]:
        c = self.config
        hand = self.hand
        state = self.state(x)
        d, tip_distance, other_distance, activation = self.distances()
        parts: dict[str, torch.Tensor] = {}
        if self.frozen is None:
            points, distance, normals, surface = self.perturbed_contacts(state)
            grasp = grasp_matrix(surface, normals, self.centre, self.length)
            parts["grasp"] = qp_energy(grasp, self.forces, self.targets).mean(-1)
            parts["distance"] = ((distance - d) ** 2).mean(-1)
        else:
            target_points, target_normals = self.frozen
            points = state.contact_points[:, self.pads]
            fade = min(max((1.0 - self.progress) / (1.0 - c.fade_start), 0.0), 1.0)
            aim = target_points + target_normals * d
            nearest = self.tip_points(state)
            parts["distance"] = fade * ((points - aim) ** 2).sum(-1).mean(-1) + (
                (nearest - aim) ** 2
            ).sum(-1).mean(-1)
            parts["regularization"] = ((self.obj.sdf(nearest)[0] - d) ** 2).mean(-1)
        # Hand–object: BODex's cost on the collision spheres, then what the spheres miss
        # (the primitives' edges, and object samples inside the exact primitives) as depth.
        margin = torch.where(self.on_tip, tip_distance, other_distance).to(x.dtype)
        sphere_distance = terms.sphere_distances(state, self.obj, margin + hand.sphere_radii)
        spheres = terms.smooth_hinge(margin - sphere_distance + hand.sphere_radii, activation)
        parts["collision"] = (
            spheres.sum(-1)
            + terms.gap_points_in_object(hand, state, self.obj, sphere_distance)
            + terms.object_in_hand(hand, state, self.object_points)
        )
        if self.plane is not None:
            heights = primitive_heights(hand, state, self.plane)
            parts["table"] = terms.smooth_hinge(activation - heights, activation).sum(-1)
        parts["self"] = self_collision_worst(hand, state, self.self_activation)
        parts["bound"] = joint_bound_cost(
            x[:, 9:], hand.actuated_lower, hand.actuated_upper, c.bound_activation
        )
        weights = {
            "grasp": c.w_grasp,
            "distance": c.w_distance,
            "regularization": c.w_regularization,
            "collision": c.w_collision,
            "table": c.w_collision,
            "self": c.w_self,
            "bound": c.w_bound,
        }
        parts["total"] = sum(weights[k] * v for k, v in parts.items())
        return parts

    def gradient(self, x: torch.Tensor) -> torch.Tensor:
        x = x.detach().requires_grad_(True)
        (gradient,) = torch.autograd.grad(self.terms(x)["total"].sum(), x)
        return gradient


@batches_objects
def bilevel(
    hand,
    objects: ObjectBatch,
    seeds: Seeds,
    generators: list[torch.Generator],
    config: BilevelConfig | None = None,
) -> Refined:
    """Refine `seeds` on their objects by BODex's bilevel optimisation.

    Returns the grasp (the last iterate: wrist (B, 4, 4), actuated (B, A)), the pregrasp (the
    iterate at the last stage's start), the squeeze joints 2 · grasp − pregrasp (B, dof), and
    records: the QP error (B,) (max over the six unit forces of ‖G f* − k w‖ at the grasp, a
    fresh solve), the contact distance error (B,) (m, max over fingertips) and the final cost
    terms.
    """
    objects, generators = ObjectBatch.of(objects, len(seeds)), as_generators(generators)
    config = config or BilevelConfig()
    dtype = hand.dtype
    object_points = objects.surface_samples(config.object_points, generators, dtype)
    problem = _Problem(hand, objects, config, object_points)
    wrist0 = seeds.wrist.to(dtype)
    x = torch.cat(
        [wrist0[:, :3, 3], matrix_to_6d(wrist0[:, :3, :3]), seeds.actuated.to(dtype)], dim=1
    )
    count = hand.actuated_dof
    labels = torch.cat(
        [
            torch.tensor([0, 0, 0, 1, 1, 1, 1, 1, 1]),
            2 + joint_group_labels(hand, config.joint_groups),
        ]
    )
    step_size = torch.cat(
        [
            torch.full((3,), config.step_sizes[0]),
            torch.full((6,), config.step_sizes[1]),
            torch.full((count,), config.step_sizes[2]),
        ]
    ).to(dtype)
    span = hand.actuated_upper - hand.actuated_lower
    cap = torch.cat([torch.full((9,), torch.inf, dtype=dtype), config.step_cap * span])
    rule = GroupNormalizedDescent(
        labels, step_size, cap, config.momentum, config.decay, config.decay_every
    )

    def project(x: torch.Tensor) -> torch.Tensor:
        six = matrix_to_6d(matrix_from_6d(x[:, 3:9]))
        joints = torch.clamp(x[:, 9:], hand.actuated_lower, hand.actuated_upper)
        return torch.cat([x[:, :3], six, joints], dim=1)

    iterations = config.iterations
    pregrasp = None
    calls = 0  # cost evaluations, BODex's `count` for the solve interval
    for k in range(1, iterations + 1):
        problem.progress = k / iterations
        stage = sum(1 for start in config.stages if start <= problem.progress) - 1
        if stage > 0 and problem.frozen is None:
            problem.freeze(x)
        if stage == len(config.stages) - 1 and pregrasp is None:
            pregrasp = x.clone()
        problem.stage = stage
        if problem.frozen is None:
            if calls % config.solve_interval == 0:
                problem.solve(x)
        elif (calls % config.nearest_interval == 0) or problem.nearest is None:
            problem.choose_nearest(x)
        gradient = problem.gradient(x)
        calls += 1
        if k < iterations:
            x = project(rule.step(x, gradient))
    if pregrasp is None:  # fewer iterations than stages
        pregrasp = x.clone()

    with torch.no_grad():
        if problem.frozen is None:
            problem.freeze(x)
        if problem.nearest is None:
            problem.choose_nearest(x)
        parts = problem.terms(x)
        state = problem.state(x)
        _, distance, _, _ = problem.contacts(state)
        grasp = problem.grasp(state)
        problem.qp.reset()
        forces = problem.qp.solve(grasp, problem.targets)
        error = qp_energy(grasp.double(), forces, problem.targets.double()).clamp(min=0).sqrt()
    wrist, actuated = problem.pose(x)
    pre_wrist, pre_actuated = problem.pose(pregrasp)
    joints = hand.joints_from_actuated(actuated)
    squeeze = 2 * joints - hand.joints_from_actuated(pre_actuated)
    records = {f"energy_{k}": v for k, v in parts.items() if k != "total"}
    records |= {
        "energy": parts["total"],
        "qp_error": error.amax(-1).to(dtype),
        "contact_distance_error": distance.abs().amax(-1),
    }
    return Refined(
        wrist.detach(),
        actuated.detach(),
        pre_wrist.detach(),
        hand.joints_from_actuated(pre_actuated).detach(),
        squeeze.detach(),
        records,
    )
