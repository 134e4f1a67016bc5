"""The table scene shared by IK and the simulators: table, arm base, object placement, hand mount.

World frame: z up, the table top at z = `table_top` (m), the object resting on it at
`object_xy` in its resting pose (`sdx.objects.support`), the arm's base on the table at
`arm_base_xy`, yawed to face the object.

Example::

    scene = TableScene()
    world_from_object = scene.object_pose(obj)     # (4, 4); obj.resting_pose, or a (4, 4) pose
    tool_from_palm = mount_transform(mount=None, fingers_axis=(0, 0, -1), approach=(0, 1, 0))
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from sdx.errors import ConfigError
from sdx.transforms import pose_matrix


@dataclass(frozen=True)
class TableScene:
    """Where the table, the arm and the object are. Units m and rad."""

    table_top: float = 0.0
    """Height of the table's top surface (m)."""
    table_size: tuple[float, float, float] = (1.6, 1.0, 0.05)
    """Table box length along x, width along y, thickness (m); centred under the object."""
    object_xy: tuple[float, float] = (0.0, 0.0)
    """Where the resting object's bounding-box centre stands on the table, x, y in world (m)."""
    arm_base_xy: tuple[float, float] = (-0.45, 0.0)
    """Arm base position on the table (m): 0.45 m from the object, inside the UR5e's 0.85 m reach."""
    arm_base_yaw: float = 0.0
    """Arm base yaw (rad). At yaw 0 the UR5e's zero configuration stretches toward +x, i.e. toward the object."""
    lift_height: float = 0.2
    """How far the lift keyframe raises the wrist above the squeeze keyframe (m); must exceed tau_z = 0.1 m."""

    def arm_base_pose(self) -> np.ndarray:
        """(4, 4) world pose of `ur5e_base_link`."""
        return pose_matrix((*self.arm_base_xy, self.table_top), (0.0, 0.0, self.arm_base_yaw))

    def object_pose(self, resting) -> np.ndarray:
        """(4, 4) world pose of the object frame: the object in its resting pose on the table top.

        Args:
            resting: the object's resting pose (4, 4), table frame <- object frame (the table top
                is z = 0 of that frame), or an object with a `resting_pose` (`GraspObject`,
                `SimObject`); one without gets the stable pose of its `mesh`
                (`sdx.objects.support.resting_pose_of`), so IK, metrics and every simulator place
                an object the same way.
        """
        from sdx.objects.support import resting_pose_of

        return pose_matrix((*self.object_xy, self.table_top)) @ resting_pose_of(resting)

    def table_pose(self) -> np.ndarray:
        """(4, 4) world pose of the table box centre."""
        return pose_matrix(
            (self.object_xy[0], self.object_xy[1], self.table_top - self.table_size[2] / 2)
        )


def _unit(vector, name: str) -> np.ndarray:
    vector = np.asarray(vector, dtype=float)
    norm = np.linalg.norm(vector)
    if vector.shape != (3,) or not np.isfinite(norm) or norm < 1e-9:
        raise ConfigError(f"hand {name} must be a non-zero 3-vector, got {vector.tolist()}")
    return vector / norm


def mount_transform(
    mount: np.ndarray | None,
    fingers_axis=(0.0, 0.0, 1.0),
    approach=(1.0, 0.0, 0.0),
) -> np.ndarray:
    """Palm pose in the arm's tool0 frame (z out of the flange), (4, 4).

    A hand that declares `mount` (its hand.yaml `mount`, given here as a (4, 4) matrix) uses it.
    Otherwise the default: the palm origin on the flange face, the fingers extending along the
    flange axis (+z of tool0) and the palm facing +x of tool0 (for a gripper whose palm faces along
    its fingers, the palm x-ish axis goes to tool x). A real adapter plate adds an offset
    along z; declare it in hand.yaml to have IK account for it.
    """
    if mount is not None:
        mount = np.asarray(mount, dtype=float)
        if mount.shape != (4, 4) or not np.all(np.isfinite(mount)):
            raise ConfigError(
                "hand mount must be a finite (4, 4) pose of the palm in the flange frame"
            )
        return mount
    fingers, facing = _unit(fingers_axis, "fingers_axis"), _unit(approach, "approach")
    facing = facing - fingers * float(facing @ fingers)
    if np.linalg.norm(facing) < 1e-6:
        # A gripper whose palm faces where its fingers point: any perpendicular will do.
        helper = np.eye(3)[int(np.argmin(np.abs(fingers)))]
        facing = helper - fingers * float(helper @ fingers)
    facing /= np.linalg.norm(facing)
    # Columns: the tool's x (palm facing), y, z (fingers) axes written in the palm frame.
    palm_axes = np.stack([facing, np.cross(fingers, facing), fingers], 1)
    pose = np.eye(4)
    pose[:3, :3] = palm_axes.T  # tool_from_palm rotation
    return pose


FLANGE_CLEARANCE = 0.0
"""How far in front of the flange face (m) the default mount puts the hand's rearmost point."""


def hand_mount(hand) -> np.ndarray:
    """The palm's pose in the tool0 frame for an sdx `Hand`: its hand.yaml `mount` when it
    declares one, else `mount_transform`'s default orientation moved out along the flange axis
    until no collision primitive of the hand at its open preset lies behind the flange face.

    Without that shift, a hand whose palm origin sits near its finger roots starts inside the
    arm: the Allegro's palm reaches 95 mm behind its origin and its thumb links 84–90 mm, so on
    the UR5e its thumb began inside the wrist and was jammed at its joint limit in SAPIEN.
    """
    config = hand.config
    if config.mount is not None:
        return mount_transform(config.mount)
    import torch

    from sdx.objects.support import SupportPlane, primitive_heights

    pose = mount_transform(None, config.fingers_axis, config.approach)
    wrist = torch.as_tensor(pose, dtype=hand.dtype)[None]
    state = hand.forward_kinematics(hand.joints_from_actuated(hand.preset("open")[None]), wrist)
    flange = SupportPlane(np.array([0.0, 0.0, 1.0]), 0.0)
    heights = primitive_heights(hand, state, flange)
    behind = float(-heights.min()) if heights.numel() else 0.0
    pose[2, 3] += max(0.0, behind + FLANGE_CLEARANCE)
    return pose
