"""The SynManDex seeder: human pre-grasps from the diffusion prior, retargeted to the hand.

The prior proposes where a functional grasp lives (approach, wrist orientation, finger
coordination) for the object; retargeting maps each proposal onto the robot as an open
pre-grasp that grounding (or any other refiner) then completes.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
import torch

from sdx.errors import UserError
from sdx.generation.components import batches_objects
from sdx.generation.geort import GeoRTConfig
from sdx.generation.seeds import MAX_UPWARD, TABLE_CLEARANCE, Seeds, draw_until_clear_many


@dataclass(frozen=True)
class HumanPriorSeedConfig:
    """Which prior proposes the human pre-grasps and how long they are retargeted."""

    checkpoint: str | None = None
    """Path of a prior checkpoint; None: the one shipped with sdx (docs/human-prior.md)."""
    retarget_steps: int = 150
    """Iterations of the retargeting solve per batch of seeds."""
    table_clearance: float = TABLE_CLEARANCE
    """Gap (m) every hand collision primitive keeps above the table at a seed (`table_filter`)."""
    max_upward: float = MAX_UPWARD
    """Largest upward component of a seed's approach direction along the table normal
    (sin 30°); steeper approaches come from below the table and are redrawn."""
    joint_map: str = "flexion"
    """The retargeting map g_ψ: "flexion" (sdx's) or "geort" (GeoRT's learned map, trained once
    per hand; `sdx.generation.geort`)."""
    geort: GeoRTConfig = field(default_factory=GeoRTConfig)
    """Training settings of the "geort" map, recorded with every run."""
    table_backoff: float = 0.1
    """Furthest (m) a seed that reaches into the table, approaching downward, is moved back along
    its approach to clear it (`back_off_from_table`); 0: such seeds are redrawn instead."""

    def __post_init__(self):
        from sdx.generation.retarget import check_joint_map

        if problem := check_joint_map(self.joint_map):
            raise UserError(problem)


def human_prior_seeds(
    hand,
    obj,
    n: int,
    generator: torch.Generator,
    config: HumanPriorSeedConfig | None = None,
) -> Seeds:
    """n seeds: prior samples for `obj` (seeded from `generator`), retargeted to the hand; those
    that end in or below the object's table, or approach from below, are redrawn (`table_filter`)."""
    return human_prior_seeds_many(hand, [obj], n, [generator], config)[0]


@batches_objects
def human_prior_seeds_many(
    hand,
    objects: Sequence,
    n: int,
    generators: Sequence[torch.Generator],
    config: HumanPriorSeedConfig | None = None,
) -> list[Seeds]:
    """`human_prior_seeds` for each of `objects` (object g from `generators[g]`), with every
    round's retargeting done as one batch; each object's seeds are those it gets alone."""
    config = config or HumanPriorSeedConfig()
    checkpoint, retarget_steps = config.checkpoint, config.retarget_steps
    from sdx.generation.retarget import RetargetConfig, retarget
    from sdx.human import HumanHand
    from sdx.human.prior import PriorModel, load_default_prior

    if not hand.keypoint_names:
        raise UserError(
            f"hand {hand.name!r} has no `keypoints` in {hand.config.path}; human-prior methods need "
            "the MANO keypoints mapped onto the hand (see docs/hand-yaml.md)."
        )
    prior = PriorModel.load(checkpoint) if checkpoint else load_default_prior()
    human = HumanHand(dtype=hand.dtype)
    # The prior learnt hands around objects standing on a table at z = 0: show it each object
    # as it rests (the table frame), then bring its hands back into the object frame.
    views = [_resting_view(obj) for obj in objects]

    def draw(requests) -> list[Seeds]:
        keypoints, wrists, angles = [], [], []
        for g, _, count in requests:
            seed = int(torch.randint(0, 2**31 - 1, (1,), generator=generators[g]))
            sample = prior.sample(views[g], count, seed=seed)
            object_from_table = torch.linalg.inv(views[g].pose)
            wrists.append(object_from_table.to(sample.wrist) @ sample.wrist)
            rotation = object_from_table[:3, :3].T.to(sample.keypoints)
            keypoints.append(sample.keypoints @ rotation + object_from_table[:3, 3].to(rotation))
            angles.append(sample.angles)
        seeds = retarget(
            hand,
            torch.cat(keypoints),
            torch.cat(wrists),
            None if any(a is None for a in angles) else torch.cat(angles),
            human,
            RetargetConfig(steps=retarget_steps, joint_map=config.joint_map, geort=config.geort),
        )
        bounds = np.cumsum([0] + [count for _, _, count in requests])
        return [seeds.rows(slice(a, b)) for a, b in zip(bounds[:-1], bounds[1:], strict=True)]

    return draw_until_clear_many(
        hand,
        objects,
        n,
        draw,
        config.table_clearance,
        config.max_upward,
        what="human-prior seeds",
        backoff=config.table_backoff,
    )


@dataclass(frozen=True)
class _RestingView:
    """An object's surface samples in its table frame (`resting_pose`), what the prior reads."""

    id: str
    surface_points: torch.Tensor
    surface_normals: torch.Tensor
    pose: torch.Tensor
    """(4, 4) float64, table frame <- object frame."""


def _resting_view(obj) -> _RestingView:
    from sdx.objects.support import resting_pose_of

    has_table = getattr(obj, "support_plane", None) is not None or hasattr(obj, "resting_pose")
    pose = torch.as_tensor(resting_pose_of(obj) if has_table else torch.eye(4).numpy())
    pose = pose.to(torch.float64)
    rotation = pose[:3, :3].to(obj.surface_points.dtype)
    shift = pose[:3, 3].to(obj.surface_points.dtype)
    return _RestingView(
        id=str(obj.id),
        surface_points=obj.surface_points @ rotation.T + shift,
        surface_normals=obj.surface_normals @ rotation.T,
        pose=pose,
    )
