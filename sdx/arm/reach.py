"""A_IK: can the arm carry the hand through a candidate's keyframes, within limits and collision-free?

docs/design.md §4: the arm (UR5e) reaches the pregrasp, grasp and lift wrist poses within joint
limits, position error <= 5 mm, orientation error <= 0.05 rad, and the arm is collision-free with
the table and the object. Here the keyframe poses are joined by straight-line waypoints, every
waypoint is solved by IK seeded from the previous one, so a passing candidate comes with a joint
path a simulator can play, and a branch flip between waypoints (a joint jump larger than
`max_joint_step`) fails the candidate as a real controller would.

Example::

    result = check_reach(arm, scene, tool_from_palm, palm_path, object_points, ReachConfig(), generator)
    result.ik_valid   # (B,) bool, result.reason[i] says why candidate i failed
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import torch

from sdx.arm.ik import IKConfig, refine, solve_ik, wrap_toward
from sdx.arm.model import ArmModel
from sdx.arm.scene import TableScene
from sdx.transforms import interpolate_poses, invert_pose


@dataclass(frozen=True)
class ReachConfig:
    """Settings of the A_IK check."""

    ik: IKConfig = field(default_factory=IKConfig)
    """Solver settings (tolerances 5 mm / 0.05 rad as docs/design.md §4)."""
    segment_waypoints: int = 4
    """Waypoints solved between consecutive keyframes, the later keyframe included (count)."""
    max_joint_step: float = 0.6
    """Largest change of any joint between consecutive waypoints (rad); more means a branch flip."""
    collision_margin: float = 0.005
    """Clearance the arm's spheres must keep from the table and the object (m)."""
    self_collision_link_gap: int = 3
    """Spheres on links at least this many links apart in the chain are checked against each other (count)."""


@dataclass
class ReachResult:
    """A_IK for B candidates whose keyframes are named `keyframes`."""

    ik_valid: torch.Tensor
    """(B,) bool."""
    reason: list[str]
    """Per candidate: "" when valid, else one sentence."""
    joint_path: torch.Tensor
    """(B, W, dof) joint angles (rad) at every waypoint of the chosen restart."""
    keyframe_waypoint: tuple[int, ...]
    """Index in W of each keyframe."""
    keyframes: tuple[str, ...]
    """Names of the keyframes, e.g. ("pregrasp", "grasp", "squeeze", "lift")."""
    position_error: torch.Tensor
    """(B,) largest position error over the waypoints of the chosen restart (m)."""
    orientation_error: torch.Tensor
    """(B,) largest orientation error over the waypoints of the chosen restart (rad)."""


def _self_collision_pairs(arm: ArmModel, gap: int) -> torch.Tensor:
    link = arm.sphere_link_index
    i, j = torch.triu_indices(len(link), len(link), offset=1)
    keep = (link[j] - link[i]).abs() >= gap
    return torch.stack([i[keep], j[keep]], 1)


def _point_clearance(
    centers: torch.Tensor, radii: torch.Tensor, points: torch.Tensor, chunk: int = 16384
) -> torch.Tensor:
    """Per sphere: distance from its surface to the nearest point (m). centers (M, 3), radii (M,), points (N, 3)."""
    clearance = torch.full((centers.shape[0],), float("inf"), dtype=centers.dtype)
    if points.numel() == 0:
        return clearance
    middle = points.mean(0)
    bound = (points - middle).norm(dim=-1).max()
    # Only spheres that can touch the object's bounding sphere need the full distance.
    near = ((centers - middle).norm(dim=-1) - radii <= bound).nonzero().squeeze(-1)
    for start in range(0, near.numel(), chunk):
        rows = near[start : start + chunk]
        clearance[rows] = torch.cdist(centers[rows], points).amin(-1) - radii[rows]
    return clearance


def check_reach(
    arm: ArmModel,
    scene: TableScene,
    tool_from_palm: np.ndarray,
    palm_path: torch.Tensor,
    object_points: torch.Tensor | None,
    config: ReachConfig = ReachConfig(),
    generator: torch.Generator | None = None,
    keyframes: tuple[str, ...] = ("pregrasp", "grasp", "squeeze", "lift"),
) -> ReachResult:
    """A_IK for candidates whose palm passes through `palm_path` (B, P, 4, 4), world frame.

    object_points (N, 3): surface samples of the placed object in world (m), or None to skip the
    object check. Returns per-candidate verdicts, reasons and joint paths.
    """
    dtype = arm.dtype
    batch, count = palm_path.shape[:2]
    if count != len(keyframes):
        raise ValueError(f"palm_path has {count} keyframes but {len(keyframes)} names were given")
    base = torch.as_tensor(scene.arm_base_pose(), dtype=dtype)
    tool_path = (
        invert_pose(base)
        @ palm_path.to(dtype)
        @ invert_pose(torch.as_tensor(tool_from_palm, dtype=dtype))
    )

    finite = torch.isfinite(tool_path).flatten(1).all(1)
    tool_path = torch.where(finite[:, None, None, None], tool_path, torch.eye(4, dtype=dtype))

    fractions = torch.linspace(0, 1, config.segment_waypoints + 1, dtype=dtype)[1:]
    waypoints = [tool_path[:, :1]]
    keyframe_waypoint = [0]
    for k in range(1, count):
        waypoints.append(interpolate_poses(tool_path[:, k - 1], tool_path[:, k], fractions))
        keyframe_waypoint.append(keyframe_waypoint[-1] + config.segment_waypoints)
    waypoints = torch.cat(waypoints, 1)  # (B, W, 4, 4)
    width = waypoints.shape[1]

    first = solve_ik(arm, waypoints[:, 0], config.ik, generator)
    restarts = first.q.shape[1]
    q_path = [first.q]
    position_error = [first.position_error]
    orientation_error = [first.orientation_error]
    for w in range(1, width):
        flat_target = waypoints[:, w, None].expand(batch, restarts, 4, 4).reshape(-1, 4, 4)
        previous = q_path[-1].reshape(-1, arm.dof)
        q, p_err, o_err = refine(
            arm, flat_target, previous, config.ik, config.ik.tracking_iterations
        )
        q = wrap_toward(q, previous, arm)
        q_path.append(q.reshape(batch, restarts, arm.dof))
        position_error.append(p_err.reshape(batch, restarts))
        orientation_error.append(o_err.reshape(batch, restarts))
    q_path = torch.stack(q_path, 2)  # (B, K, W, dof)
    position_error = torch.stack(position_error, 2)  # (B, K, W)
    orientation_error = torch.stack(orientation_error, 2)

    reached = (position_error <= config.ik.position_tolerance) & (
        orientation_error <= config.ik.orientation_tolerance
    )
    jump = torch.zeros_like(reached)
    jump[..., 1:] = (q_path[..., 1:, :] - q_path[..., :-1, :]).abs().amax(
        -1
    ) > config.max_joint_step

    flat_q = q_path.reshape(-1, arm.dof)
    centers = arm.sphere_world(flat_q, base)  # (B*K*W, S, 3)
    radii = arm.sphere_radii
    mounted = arm.sphere_link_index <= arm.links.index("ur5e_shoulder_link")  # bolted to the table
    table_clear = centers[..., 2] - radii - scene.table_top
    table_hit = (
        ((table_clear < config.collision_margin) & ~mounted).any(-1).reshape(batch, restarts, width)
    )
    if object_points is not None and len(object_points) > 0:
        points = torch.as_tensor(object_points, dtype=dtype)
        clearance = _point_clearance(centers.reshape(-1, 3), radii.repeat(centers.shape[0]), points)
        object_hit = (
            (clearance.reshape(centers.shape[:2]) < config.collision_margin)
            .any(-1)
            .reshape(batch, restarts, width)
        )
    else:
        object_hit = torch.zeros_like(reached)
    pairs = _self_collision_pairs(arm, config.self_collision_link_gap)
    gaps = (
        (centers[:, pairs[:, 0]] - centers[:, pairs[:, 1]]).norm(dim=-1)
        - radii[pairs[:, 0]]
        - radii[pairs[:, 1]]
    )
    self_hit = (gaps < 0).any(-1).reshape(batch, restarts, width)

    ok = reached & ~jump & ~table_hit & ~object_hit & ~self_hit  # (B, K, W)
    chain_ok = ok.all(-1) & finite[:, None]
    motion = (q_path[..., 1:, :] - q_path[..., :-1, :]).abs().sum((-1, -2)) + (
        q_path[..., 0, :] - arm.home
    ).abs().sum(-1)
    # Prefer a valid chain; among them the least joint motion; among invalid ones the one that got furthest.
    progress = ok.to(torch.int64).cumprod(-1).sum(-1)
    score = torch.where(chain_ok, motion, 1e6 - progress.to(dtype))
    chosen = score.argmin(1)
    rows = torch.arange(batch)

    reasons: list[str] = []
    for b in range(batch):
        if chain_ok[b, chosen[b]]:
            reasons.append("")
            continue
        if not finite[b]:
            reasons.append("the wrist pose is not finite (NaN or inf)")
            continue
        k = chosen[b]
        w = int(progress[b, k].clamp(max=width - 1))
        segment = next(i for i, index in enumerate(keyframe_waypoint) if index >= w)
        where = (
            keyframes[segment]
            if keyframe_waypoint[segment] == w
            else f"the way to the {keyframes[segment]} pose"
        )
        if not reached[b, k, w]:
            reasons.append(
                f"no IK solution at {where}: best error {1000 * position_error[b, :, w].min():.1f} mm, "
                f"{orientation_error[b, :, w].min():.3f} rad"
            )
        elif jump[b, k, w]:
            reasons.append(
                f"joint jump over {config.max_joint_step} rad on {where} (arm would change branch)"
            )
        elif table_hit[b, k, w]:
            reasons.append(f"arm collides with the table at {where}")
        elif object_hit[b, k, w]:
            reasons.append(f"arm collides with the object at {where}")
        else:
            reasons.append(f"arm collides with itself at {where}")

    return ReachResult(
        ik_valid=chain_ok[rows, chosen],
        reason=reasons,
        joint_path=q_path[rows, chosen],
        keyframe_waypoint=tuple(keyframe_waypoint),
        keyframes=tuple(keyframes),
        position_error=position_error[rows, chosen].amax(-1),
        orientation_error=orientation_error[rows, chosen].amax(-1),
    )


def lift_keyframe(palm: torch.Tensor, height: float) -> torch.Tensor:
    """The lift keyframe: `palm` (B, 4, 4) world poses raised by `height` (m) along world z."""
    lifted = palm.clone()
    lifted[:, 2, 3] += height
    return lifted
