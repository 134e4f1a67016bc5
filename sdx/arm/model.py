"""The UR5e arm: a serial chain read from sdx's own URDF, with batched FK, Jacobian and collision spheres.

Example::

    from sdx.arm import load_ur5e
    arm = load_ur5e()
    tool = arm.forward_kinematics(torch.zeros(1, 6, dtype=torch.float64))  # (1, 4, 4), base frame

Frames: poses are in the arm's `ur5e_base_link` frame unless said otherwise; the tip is `ur5e_tool0`
(z out of the flange), which is where a hand mount is declared.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ElementTree
from dataclasses import dataclass
from importlib import resources
from pathlib import Path

import numpy as np
import torch

from sdx.errors import ConfigError
from sdx.transforms import axis_angle_matrix, pose_matrix

UR5E_URDF = Path(str(resources.files("sdx.arm") / "ur5e.urdf"))
"""Path of the UR5e URDF shipped with sdx."""

UR5E_HOME = (0.0, -math.pi / 2, math.pi / 2, -math.pi / 2, -math.pi / 2, 0.0)
"""Elbow-up home configuration (rad), tool pointing down: the first IK seed and the rest pose."""


@dataclass(frozen=True)
class ChainJoint:
    """One joint of the serial chain, as read from the URDF."""

    name: str
    """URDF joint name."""
    child: str
    """Child link name."""
    origin: np.ndarray
    """(4, 4) transform parent link -> joint frame (m)."""
    axis: np.ndarray | None
    """(3,) unit rotation axis in the joint frame; None for a fixed joint."""
    lower: float = 0.0
    """Lower position limit (rad)."""
    upper: float = 0.0
    """Upper position limit (rad)."""
    velocity: float = 0.0
    """Velocity limit (rad/s)."""
    effort: float = 0.0
    """Effort limit (N m)."""


@dataclass(frozen=True)
class CollisionSphere:
    """A sphere approximating part of a link's collision primitive."""

    link: str
    """Link the sphere is attached to."""
    center: tuple[float, float, float]
    """Centre in the link frame (m)."""
    radius: float
    """Radius (m)."""


def _floats(text: str | None, count: int) -> list[float]:
    values = [float(v) for v in (text or " ".join(["0"] * count)).split()]
    if len(values) != count:
        raise ConfigError(f"expected {count} numbers, got {text!r}")
    return values


def _spheres_for_primitive(
    link: str, element: ElementTree.Element, origin: np.ndarray
) -> list[CollisionSphere]:
    """Cover a URDF <cylinder> or <sphere> with spheres (a cylinder by spheres along its axis)."""
    cylinder, sphere = element.find("cylinder"), element.find("sphere")
    if sphere is not None:
        return [CollisionSphere(link, tuple(origin[:3, 3]), float(sphere.get("radius")))]
    if cylinder is None:
        raise ConfigError(
            f"arm link {link!r}: only <cylinder> and <sphere> collision primitives are supported"
        )
    radius, length = float(cylinder.get("radius")), float(cylinder.get("length"))
    inner = max(length - 2 * radius, 0.0)
    count = max(1, math.ceil(inner / radius) + 1)
    offsets = np.linspace(-inner / 2, inner / 2, count) if count > 1 else np.zeros(1)
    axis = origin[:3, 2]
    return [
        CollisionSphere(link, tuple(origin[:3, 3] + offset * axis), radius) for offset in offsets
    ]


class ArmModel:
    """A serial-chain arm with batched kinematics in torch.

    Attributes: `joint_names` (dof,), `lower`/`upper` (dof,) limits in rad, `spheres` the collision
    spheres, `home` (dof,) the rest configuration.
    """

    def __init__(
        self,
        urdf_path: Path = UR5E_URDF,
        base_link: str = "ur5e_base_link",
        tip_link: str = "ur5e_tool0",
        home: tuple[float, ...] = UR5E_HOME,
        dtype: torch.dtype = torch.float64,
        device: str | torch.device = "cpu",
    ) -> None:
        self.urdf_path = Path(urdf_path)
        self.base_link, self.tip_link = base_link, tip_link
        self.dtype, self.device = dtype, torch.device(device)
        root = ElementTree.parse(self.urdf_path).getroot()
        by_child = {j.find("child").get("link"): j for j in root.findall("joint")}
        chain: list[ChainJoint] = []
        link = tip_link
        while link != base_link:
            if link not in by_child:
                raise ConfigError(
                    f"{self.urdf_path}: link {link!r} is not connected to {base_link!r}"
                )
            chain.append(self._read_joint(by_child[link]))
            link = by_child[link].find("parent").get("link")
        self.chain = tuple(reversed(chain))
        self.links = (base_link,) + tuple(j.child for j in self.chain)
        movable = [j for j in self.chain if j.axis is not None]
        self.joint_names = tuple(j.name for j in movable)
        self.dof = len(movable)
        self.lower = torch.tensor([j.lower for j in movable], dtype=dtype, device=self.device)
        self.upper = torch.tensor([j.upper for j in movable], dtype=dtype, device=self.device)
        self.velocity_limit = torch.tensor(
            [j.velocity for j in movable], dtype=dtype, device=self.device
        )
        self.home = torch.tensor(home, dtype=dtype, device=self.device)
        self._origins = [
            torch.tensor(j.origin, dtype=dtype, device=self.device) for j in self.chain
        ]
        self._axes = [
            None if j.axis is None else torch.tensor(j.axis, dtype=dtype, device=self.device)
            for j in self.chain
        ]
        self._is_z_axis = [
            j.axis is not None and bool(np.allclose(j.axis, (0.0, 0.0, 1.0))) for j in self.chain
        ]

        spheres: list[CollisionSphere] = []
        for link_element in root.findall("link"):
            name = link_element.get("name")
            if name not in self.links:
                continue
            for collision in link_element.findall("collision"):
                origin_element = collision.find("origin")
                origin = pose_matrix(
                    _floats(None if origin_element is None else origin_element.get("xyz"), 3),
                    _floats(None if origin_element is None else origin_element.get("rpy"), 3),
                )
                spheres.extend(_spheres_for_primitive(name, collision.find("geometry"), origin))
        self.spheres = tuple(spheres)
        self.sphere_link_index = torch.tensor(
            [self.links.index(s.link) for s in spheres], device=self.device
        )
        self.sphere_centers = torch.tensor(
            [s.center for s in spheres], dtype=dtype, device=self.device
        )
        self.sphere_radii = torch.tensor(
            [s.radius for s in spheres], dtype=dtype, device=self.device
        )

    @staticmethod
    def _read_joint(element: ElementTree.Element) -> ChainJoint:
        origin_element = element.find("origin")
        origin = pose_matrix(
            _floats(None if origin_element is None else origin_element.get("xyz"), 3),
            _floats(None if origin_element is None else origin_element.get("rpy"), 3),
        )
        kind = element.get("type")
        if kind == "fixed":
            return ChainJoint(element.get("name"), element.find("child").get("link"), origin, None)
        if kind not in ("revolute", "continuous"):
            raise ConfigError(
                f"arm joint {element.get('name')!r}: type {kind!r} is not supported (revolute only)"
            )
        axis = np.array(_floats(element.find("axis").get("xyz"), 3))
        limit = element.find("limit")
        lower, upper = (
            (-math.pi, math.pi)
            if kind == "continuous"
            else (float(limit.get("lower")), float(limit.get("upper")))
        )
        return ChainJoint(
            element.get("name"),
            element.find("child").get("link"),
            origin,
            axis / np.linalg.norm(axis),
            lower,
            upper,
            float(limit.get("velocity", 0.0)),
            float(limit.get("effort", 0.0)),
        )

    def _walk(
        self, q: torch.Tensor
    ) -> tuple[list[torch.Tensor], list[torch.Tensor], list[torch.Tensor]]:
        """Per link its rotation (B, 3, 3) and position (B, 3), and per movable joint its world axis (B, 3).

        Rotations and translations are kept apart (no 4x4 products) and a joint about its own z
        axis is applied by mixing two columns: both matter, FK runs inside every IK iteration.
        """
        batch = q.shape[0]
        rotation = torch.eye(3, dtype=q.dtype, device=q.device).expand(batch, 3, 3)
        position = torch.zeros(batch, 3, dtype=q.dtype, device=q.device)
        rotations, positions, axes = [rotation], [position], []
        index = 0
        for origin, axis, z_axis in zip(self._origins, self._axes, self._is_z_axis, strict=False):
            position = position + rotation @ origin[:3, 3]
            rotation = rotation @ origin[:3, :3]
            if axis is not None:
                angle = q[:, index]
                if z_axis:
                    axes.append(rotation[:, :, 2])
                    c, s = torch.cos(angle)[:, None], torch.sin(angle)[:, None]
                    x_column, y_column = rotation[:, :, 0], rotation[:, :, 1]
                    rotation = torch.stack(
                        [
                            c * x_column + s * y_column,
                            c * y_column - s * x_column,
                            rotation[:, :, 2],
                        ],
                        -1,
                    )
                else:
                    axes.append(rotation @ axis)
                    rotation = rotation @ axis_angle_matrix(axis, angle)
                index += 1
            rotations.append(rotation)
            positions.append(position)
        return rotations, positions, axes

    def _joint_positions(self, positions: list[torch.Tensor]) -> list[torch.Tensor]:
        return [positions[i + 1] for i, axis in enumerate(self._axes) if axis is not None]

    def forward_kinematics(self, q: torch.Tensor) -> torch.Tensor:
        """Tip (tool0) pose in the base frame: q (B, dof) rad -> (B, 4, 4)."""
        rotations, positions, _ = self._walk(q)
        return _homogeneous(rotations[-1], positions[-1])

    def link_poses(self, q: torch.Tensor) -> torch.Tensor:
        """Every link's pose in the base frame: q (B, dof) -> (B, L, 4, 4), order `self.links`."""
        rotations, positions, _ = self._walk(q)
        return _homogeneous(torch.stack(rotations, 1), torch.stack(positions, 1))

    def forward_kinematics_with_jacobian(
        self, q: torch.Tensor
    ) -> tuple[torch.Tensor, torch.Tensor]:
        """Tip pose (B, 4, 4) and geometric Jacobian (B, 6, dof): rows (linear; angular), base frame."""
        rotations, positions, axes = self._walk(q)
        axis = torch.stack(axes, -1)  # (B, 3, dof)
        # A joint's origin is its child link's origin (rotation about the axis does not move it).
        lever = positions[-1][..., None] - torch.stack(self._joint_positions(positions), -1)
        linear = torch.cross(axis, lever, dim=1)
        return _homogeneous(rotations[-1], positions[-1]), torch.cat([linear, axis], 1)

    def sphere_world(self, q: torch.Tensor, base_pose: torch.Tensor | None = None) -> torch.Tensor:
        """Collision sphere centres: q (B, dof) -> (B, S, 3); in world if `base_pose` (4, 4) is given."""
        rotations, positions, _ = self._walk(q)
        rotation = torch.stack(rotations, 1)[:, self.sphere_link_index]  # (B, S, 3, 3)
        centers = (rotation @ self.sphere_centers[None, :, :, None]).squeeze(-1) + torch.stack(
            positions, 1
        )[:, self.sphere_link_index]
        if base_pose is not None:
            base_pose = base_pose.to(centers)
            centers = centers @ base_pose[:3, :3].T + base_pose[:3, 3]
        return centers

    def clamp(self, q: torch.Tensor) -> torch.Tensor:
        """Clamp joint angles (B, dof) into the limits."""
        return torch.maximum(torch.minimum(q, self.upper), self.lower)


def load_ur5e(dtype: torch.dtype = torch.float64, device: str | torch.device = "cpu") -> ArmModel:
    """The UR5e shipped with sdx (`sdx/arm/ur5e.urdf`), tip at `ur5e_tool0`."""
    return ArmModel(UR5E_URDF, dtype=dtype, device=device)


def _homogeneous(rotation: torch.Tensor, position: torch.Tensor) -> torch.Tensor:
    """Stack rotation (..., 3, 3) and position (..., 3) into poses (..., 4, 4)."""
    pose = torch.zeros(*rotation.shape[:-2], 4, 4, dtype=rotation.dtype, device=rotation.device)
    pose[..., :3, :3] = rotation
    pose[..., :3, 3] = position
    pose[..., 3, 3] = 1.0
    return pose
