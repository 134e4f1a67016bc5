"""The robot arm that carries a hand: UR5e model, batched IK, table scene, and the A_IK check.

Example::

    from sdx.arm import ReachConfig, TableScene, check_reach, load_ur5e, mount_transform
    arm = load_ur5e()
    result = check_reach(arm, TableScene(), mount_transform(None, (0, 0, -1), (0, 1, 0)), palm_path, points)
"""

from __future__ import annotations

from sdx.arm.ik import IKConfig, IKSolution, solve_ik
from sdx.arm.model import UR5E_HOME, UR5E_URDF, ArmModel, load_ur5e
from sdx.arm.reach import ReachConfig, ReachResult, check_reach, lift_keyframe
from sdx.arm.scene import TableScene, mount_transform

__all__ = [
    "UR5E_HOME",
    "UR5E_URDF",
    "ArmModel",
    "IKConfig",
    "IKSolution",
    "ReachConfig",
    "ReachResult",
    "TableScene",
    "check_reach",
    "lift_keyframe",
    "load_ur5e",
    "mount_transform",
    "solve_ik",
]
