"""Verdicts computed from simulated trajectories (never from grasp metrics).

Lift (UltraDexGrasp): y = 1[max over t >= t_lift of (z_t - z_0) > tau_z], tau_z = 0.1 m.
Disturbance tests (docs/design.md §4): MultiDex (6 pushes, < 2 cm), DexGraspNet (6 gravity
directions, contact persists), DexGraspBench (6 forces of 10 m, < 5 cm and < 15 degrees).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.spatial.transform import Rotation

SIX_DIRECTIONS = np.array(
    [[-1.0, 0, 0], [1.0, 0, 0], [0, -1.0, 0], [0, 1.0, 0], [0, 0, -1.0], [0, 0, 1.0]]
)
"""-x, +x, -y, +y, -z, +z: the order disturbance tests apply their six directions in."""
DIRECTION_NAMES = ("-x", "+x", "-y", "+y", "-z", "+z")


@dataclass(frozen=True)
class DisturbanceProtocol:
    """One published disturbance test."""

    name: str
    """"multidex", "dexgraspnet" or "dexgraspbench"."""
    acceleration: float
    """Magnitude of the disturbing acceleration (m/s^2): force = mass x acceleration."""
    duration_s: float
    """How long each direction is applied (s)."""
    max_displacement: float | None
    """Success needs the object to move less than this (m); None: not checked."""
    max_rotation: float | None
    """Success needs the object to turn less than this (rad); None: not checked."""
    needs_contact: bool
    """Success needs hand-object contact at the end of each direction."""
    friction: float | None
    """Friction coefficient the protocol prescribes (None: the hand's own)."""
    physics_hz: float
    """Physics rate the protocol prescribes (Hz)."""


MULTIDEX = DisturbanceProtocol("multidex", 0.5, 1.0, 0.02, None, False, None, 240.0)
"""GenDexGrasp/MultiDex: push along 6 axes with 0.5 m/s^2 for 1 s each; success if displacement < 2 cm."""
DEXGRASPNET = DisturbanceProtocol("dexgraspnet", 9.8, 100 / 60, None, None, True, 3.0, 60.0)
"""DexGraspNet: gravity along 6 directions, mu = 3, 100 steps at 60 Hz; contact must persist in all six."""
DEXGRASPBENCH = DisturbanceProtocol(
    "dexgraspbench", 10.0, 2.0, 0.05, np.deg2rad(15.0), False, 0.6, 250.0
)
"""DexGraspBench: force 10 m along +-x +-y +-z for 2 s; success if < 5 cm and < 15 degrees in all six."""
DISTURBANCE_PROTOCOLS = {p.name: p for p in (MULTIDEX, DEXGRASPNET, DEXGRASPBENCH)}


def lift_verdict(
    object_z: np.ndarray, lift_start: int, threshold: float = 0.1
) -> tuple[bool, float]:
    """Lift verdict from object heights (T,) sampled from t = 0; `lift_start` is t_lift's index.

    Returns (lifted, max rise in m). z_0 is the height at t = 0.
    """
    rise = (
        float(np.max(object_z[lift_start:] - object_z[0]))
        if len(object_z) > lift_start
        else float("-inf")
    )
    return bool(rise > threshold), rise


def pose_change(before: np.ndarray, after: np.ndarray) -> tuple[float, float]:
    """Displacement (m) and rotation angle (rad) between two (7,) poses (xyz, wxyz quaternion)."""
    displacement = float(np.linalg.norm(after[:3] - before[:3]))
    r0 = Rotation.from_quat(before[3:], scalar_first=True)
    r1 = Rotation.from_quat(after[3:], scalar_first=True)
    return displacement, float((r1 * r0.inv()).magnitude())


def disturbance_verdict(
    protocol: DisturbanceProtocol,
    displacements: list[float],
    rotations: list[float],
    contact_at_end: list[bool],
) -> tuple[bool, str]:
    """Verdict over the six directions and a reason naming the first failing one."""
    for name, displacement, rotation, contact in zip(
        DIRECTION_NAMES, displacements, rotations, contact_at_end, strict=False
    ):
        if protocol.max_displacement is not None and not displacement < protocol.max_displacement:
            return (
                False,
                f"{protocol.name}: object moved {100 * displacement:.1f} cm >= {100 * protocol.max_displacement:.0f} cm under the {name} disturbance",
            )
        if protocol.max_rotation is not None and not rotation < protocol.max_rotation:
            return (
                False,
                f"{protocol.name}: object turned {np.rad2deg(rotation):.1f} deg >= {np.rad2deg(protocol.max_rotation):.0f} deg under the {name} disturbance",
            )
        if protocol.needs_contact and not contact:
            return (
                False,
                f"{protocol.name}: hand lost contact with the object under the {name} disturbance",
            )
    return True, ""
