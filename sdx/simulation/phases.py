"""The phases every simulator plays, and the per-control-step targets they produce.

approach: the palm moves from the pregrasp to the grasp pose, joints at pregrasp;
close: joints pregrasp -> grasp; squeeze: joints grasp -> squeeze (palm to the squeeze pose);
lift: the palm rises `lift_height` along world z; hold: targets stay at the top.
Targets are piecewise linear in each phase (poses: straight translation, geodesic rotation), so
pregrasp -> grasp -> squeeze stays stage-wise linear as in DexGraspBench.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np
from scipy.spatial.transform import Rotation, Slerp

PHASES = ("approach", "close", "squeeze", "lift", "hold")
"""Phase names, in order; `LiftPlan.phase` indexes this tuple."""


@dataclass(frozen=True)
class PhaseSchedule:
    """Timing of a lift rollout. Durations in s, rates in Hz, heights in m."""

    physics_hz: float = 240.0
    """Physics steps per second (timestep 1/240 s)."""
    control_hz: float = 60.0
    """Target updates per second; physics substeps per control step = physics_hz / control_hz.
    Trajectories are recorded at this rate."""
    approach_s: float = 0.2
    """Palm from pregrasp to grasp pose."""
    close_s: float = 0.4
    """Joints from pregrasp to grasp."""
    squeeze_s: float = 0.2
    """Joints from grasp to squeeze."""
    lift_s: float = 0.8
    """Palm raised by `lift_height` (0.25 m/s with the defaults)."""
    hold_s: float = 0.4
    """Targets held at the top; the object must still be up for the verdict's max to count it."""
    lift_height: float = 0.2
    """How far the palm rises (m); must exceed lift_threshold."""
    lift_threshold: float = 0.1
    """tau_z (m): lifted when max over t >= t_lift of z_t - z_0 exceeds it (UltraDexGrasp)."""

    def durations(self) -> dict[str, float]:
        return {
            "approach": self.approach_s,
            "close": self.close_s,
            "squeeze": self.squeeze_s,
            "lift": self.lift_s,
            "hold": self.hold_s,
        }

    def steps(self, phase: str) -> int:
        """Control steps in `phase` (at least 1)."""
        return max(1, round(self.durations()[phase] * self.control_hz))

    @property
    def substeps(self) -> int:
        """Physics steps per control step."""
        return max(1, round(self.physics_hz / self.control_hz))

    def record(self) -> dict[str, float]:
        """The schedule as recorded with every result."""
        return asdict(self)


@dataclass
class LiftPlan:
    """Per control step targets of one candidate (C control steps)."""

    phase: np.ndarray
    """(C,) index into PHASES."""
    wrist: np.ndarray
    """(C, 4, 4) palm target poses, world frame."""
    joints: np.ndarray
    """(C, dof) hand joint targets."""
    arm_joints: np.ndarray | None
    """(C, 6) arm joint targets when on the arm."""
    lift_start: int
    """Index of the first control step of the lift phase (t_lift)."""


def interpolate_pose(start: np.ndarray, end: np.ndarray, fractions: np.ndarray) -> np.ndarray:
    """Poses (S, 4, 4) from start to end (4, 4) at fractions (S,) in [0, 1]."""
    rotations = Rotation.from_matrix(np.stack([start[:3, :3], end[:3, :3]]))
    slerp = Slerp([0.0, 1.0], rotations)
    poses = np.tile(np.eye(4), (len(fractions), 1, 1))
    poses[:, :3, :3] = slerp(np.clip(fractions, 0.0, 1.0)).as_matrix()
    poses[:, :3, 3] = start[:3, 3] + fractions[:, None] * (end[:3, 3] - start[:3, 3])
    return poses


def _along_path(path: np.ndarray, start: int, end: int, fractions: np.ndarray) -> np.ndarray:
    """Piecewise-linear samples of waypoints path[start..end] (W, n) at fractions (S,)."""
    if end == start:
        return np.repeat(path[start][None], len(fractions), 0)
    position = start + fractions * (end - start)
    low = np.clip(np.floor(position).astype(int), start, end - 1)
    weight = (position - low)[:, None]
    return (1 - weight) * path[low] + weight * path[low + 1]


def lift_plan(
    schedule: PhaseSchedule,
    wrist_world: np.ndarray,
    joints: np.ndarray,
    arm_path: np.ndarray | None = None,
    keyframe_waypoint: tuple[int, ...] | None = None,
) -> LiftPlan:
    """Targets for one candidate: wrist_world (3, 4, 4) and joints (3, dof) at pregrasp/grasp/squeeze.

    arm_path (W, 6) with keyframe_waypoint (pregrasp, grasp, squeeze, lift) indices: the arm's joint
    targets, sampled along the waypoints within each phase.
    """
    pre, grasp, squeeze = wrist_world
    top = squeeze.copy()
    top[2, 3] += schedule.lift_height
    segments = {
        "approach": ((pre, grasp), (joints[0], joints[0])),
        "close": ((grasp, grasp), (joints[0], joints[1])),
        "squeeze": ((grasp, squeeze), (joints[1], joints[2])),
        "lift": ((squeeze, top), (joints[2], joints[2])),
        "hold": ((top, top), (joints[2], joints[2])),
    }
    if arm_path is not None:
        k = keyframe_waypoint
        arm_segments = {
            "approach": (k[0], k[1]),
            "close": (k[1], k[1]),
            "squeeze": (k[1], k[2]),
            "lift": (k[2], k[3]),
            "hold": (k[3], k[3]),
        }
    phase, wrist, joint_targets, arm_targets = [], [], [], []
    lift_start = 0
    for index, name in enumerate(PHASES):
        count = schedule.steps(name)
        fractions = np.arange(1, count + 1) / count
        (pose_a, pose_b), (q_a, q_b) = segments[name]
        if name == "lift":
            lift_start = len(phase)
        phase.extend([index] * count)
        wrist.append(interpolate_pose(pose_a, pose_b, fractions))
        joint_targets.append(q_a + fractions[:, None] * (q_b - q_a))
        if arm_path is not None:
            arm_targets.append(_along_path(arm_path, *arm_segments[name], fractions))
    return LiftPlan(
        phase=np.asarray(phase),
        wrist=np.concatenate(wrist),
        joints=np.concatenate(joint_targets),
        arm_joints=np.concatenate(arm_targets) if arm_path is not None else None,
        lift_start=lift_start,
    )
