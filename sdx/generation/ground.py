"""The SynManDex grounding refiner: make any seed a physically grounded keyframe.

    q* = argmin  w_c C_coll(q) + w_f L_FC(q) + w_r ‖q − q_init‖² + w_d D_contact(q) + w_t T(q)

over wrist translation, wrist rotation (6D) and actuated joints, batched over candidates:

- C_coll: hand into object plus object into hand (`terms.hand_in_object`,
  `terms.object_in_hand`) and self-collision (`terms.self_collision`), m;
- L_FC: the friction-cone margin loss over the 12 unit wrenches (`force_closure.py`): zero
  when the chosen contacts can produce every axis wrench of size ε with unit total normal
  force, at the metric's μ; it reaches the pose through the contact points and normals;
- D_contact: Σ |sdf| of the chosen contacts, m, which pulls them onto the surface;
- ‖q − q_init‖²: actuated joints (rad²) and wrist position (m², ×100) from the seed;
- T: the hand's depth below the table (the object's support plane), m.

Each fingertip contributes its candidate nearest the object, re-chosen every `reselect` steps.
Adam's step sizes decay to `final_scale` of their start and then settle (`optim.DecayingAdam`),
so the returned grasp has stopped moving; the joints are projected onto their limits after every
step. docs/methods.md gives each weight with its reason.
"""

from __future__ import annotations

from dataclasses import dataclass

import torch

from sdx.generation import terms
from sdx.generation.components import as_generators, batches_objects
from sdx.generation.force_closure import ForceClosureMargin
from sdx.generation.keyframes import make_keyframes
from sdx.generation.optim import DecayingAdam
from sdx.generation.refined import Refined
from sdx.generation.seeds import Seeds
from sdx.objects.batch import ObjectBatch
from sdx.transforms import homogeneous, matrix_from_6d, matrix_to_6d


@dataclass(frozen=True)
class GroundConfig:
    """SynManDex grounding; the paper publishes the objective, not its weights (docs/methods.md)."""

    steps: int = 300
    """Adam iterations."""
    lr_translation: float = 2e-3
    """Initial step size for the wrist position (m per step)."""
    lr_rotation: float = 1e-2
    """Initial step size for the 6D rotation entries."""
    lr_joints: float = 2e-2
    """Initial step size for the actuated joints (rad per step)."""
    final_scale: float = 0.3
    """Step sizes fall geometrically to this fraction of their start (measured: 0.05 stopped
    grasps short of closing at the quick budget; docs/methods.md)."""
    settle_fraction: float = 0.1
    """Share of the steps run at the final step size at the end."""
    w_contact: float = 100.0
    """Weight of Σ |sdf| at the chosen contacts (per m)."""
    w_collision: float = 300.0
    """Weight of the penetration sums, hand↔object (per m)."""
    w_self: float = 100.0
    """Weight of the self-collision sum (per m)."""
    w_table: float = 300.0
    """Weight of the hand's depth below the table (per m), as hand↔object collision."""
    w_fc: float = 10.0
    """Weight of the friction-cone margin loss L_FC (dimensionless wrench units²)."""
    fc_margin: float = 0.1
    """ε: the axis wrench every direction must reach with unit total normal force (Q1 ≥ ε/√6)."""
    fc_friction: float = 0.5
    """μ of L_FC: the friction the FC metric uses (docs/design.md §4)."""
    w_reg: float = 0.05
    """Weight of ‖q − q_init‖² over actuated joints (rad²) and wrist position (m², ×100)."""
    reselect: int = 25
    """Steps between re-choosing each finger's contact candidate."""
    object_points: int = 256
    """Object surface samples tested against the hand."""


def fingertip_groups(hand) -> list[torch.Tensor]:
    """Indices of the contact candidates on each fingertip link, one tensor per fingertip."""
    groups = []
    for link in hand.config.fingertips:
        idx = torch.tensor(
            [i for i, name in enumerate(hand.contact_links) if name == link], dtype=torch.long
        )
        if len(idx):
            groups.append(idx)
    return groups


def choose_contacts(points: torch.Tensor, obj, groups: list[torch.Tensor]) -> torch.Tensor:
    """(B, F) index of the candidate nearest the surface in each fingertip group (`obj`: an
    object or an `ObjectBatch`)."""
    with torch.no_grad():
        d, _ = obj.sdf(points)
        chosen = [g[d[:, g].abs().argmin(dim=1)] for g in groups]
    return torch.stack(chosen, dim=1)


@batches_objects
def ground(
    hand,
    objects: ObjectBatch,
    seeds: Seeds,
    generators: list[torch.Generator],
    config: GroundConfig | None = None,
) -> Refined:
    """Refine `seeds` on their objects. Returns the grasp wrist (B,4,4), actuated (B,A),
    keyframes and the final energy terms per candidate."""
    objects, generators = ObjectBatch.of(objects, len(seeds)), as_generators(generators)
    config = config or GroundConfig()
    dtype = hand.dtype
    wrist0, z0 = seeds.wrist.to(dtype), seeds.actuated.to(dtype)
    t = wrist0[:, :3, 3].clone().requires_grad_(True)
    r = matrix_to_6d(wrist0[:, :3, :3]).clone().requires_grad_(True)
    z = z0.clone().requires_grad_(True)
    optimizer = DecayingAdam(
        [
            {"params": [t], "lr": config.lr_translation},
            {"params": [r], "lr": config.lr_rotation},
            {"params": [z], "lr": config.lr_joints},
        ],
        steps=config.steps,
        final_scale=config.final_scale,
        settle_fraction=config.settle_fraction,
    )
    groups = fingertip_groups(hand)
    object_points = objects.surface_samples(config.object_points, generators, dtype)
    plane = objects.planes()
    batch = torch.arange(len(seeds))[:, None]
    force_closure = ForceClosureMargin(config.fc_margin, config.fc_friction)
    chosen = None

    def energies(final: bool = False):
        nonlocal chosen
        wrist = homogeneous(matrix_from_6d(r), t)
        state = hand.forward_kinematics(hand.joints_from_actuated(z), wrist)
        if chosen is None or final:
            chosen = choose_contacts(state.contact_points, objects, groups)
        contacts = state.contact_points[batch, chosen]
        d, grad = objects.sdf(contacts)
        normals = torch.nn.functional.normalize(grad, dim=-1)
        # Forces act where the contact would touch: project the candidate onto the surface.
        on_surface = contacts - d[..., None] * normals
        parts = {
            "contact": d.abs().sum(-1),
            "collision": terms.hand_in_object(hand, state, objects)
            + terms.object_in_hand(hand, state, object_points),
            "self": terms.self_collision(hand, state),
            "table": terms.table_penetration(hand, state, plane),
            "fc": force_closure(on_surface, normals),
            "reg": ((z - z0) ** 2).sum(-1) + 100 * ((t - wrist0[:, :3, 3]) ** 2).sum(-1),
        }
        total = (
            config.w_contact * parts["contact"]
            + config.w_collision * parts["collision"]
            + config.w_self * parts["self"]
            + config.w_table * parts["table"]
            + config.w_fc * parts["fc"]
            + config.w_reg * parts["reg"]
        )
        return total, parts

    for step in range(config.steps):
        if step % config.reselect == 0:
            chosen = None
        optimizer.zero_grad()
        total, _ = energies()
        total.sum().backward()
        optimizer.step()
        with torch.no_grad():
            z.copy_(hand.clamp_actuated(z))

    with torch.no_grad():
        total, parts = energies(final=True)
    wrist = homogeneous(matrix_from_6d(r.detach()), t.detach())
    actuated = z.detach()
    pre_wrist, pre_joints, squeeze_joints = make_keyframes(hand, wrist, actuated)
    records = {f"energy_{k}": v.detach() for k, v in parts.items()} | {"energy": total.detach()}
    return Refined(wrist, actuated, pre_wrist, pre_joints, squeeze_joints, records)
