"""Read the parts of a hand URDF that sdx needs: joints with limits and collision geometry.

Collisions are primitives (box, sphere, cylinder) or meshes (`sdx.hands.meshes`: each mesh's
convex hull). Parsing goes through yourdfpy; every failure becomes a `ConfigError` naming the
file.
"""

from __future__ import annotations

import contextlib
import io
import logging
import math
from dataclasses import dataclass
from pathlib import Path
from xml.etree import ElementTree

import numpy as np

from sdx.errors import ConfigError
from sdx.hands.meshes import LinkMesh, load_link_mesh, resolve_mesh_path

PRIMITIVE_KINDS = ("sphere", "box", "cylinder", "mesh")


@dataclass(frozen=True)
class UrdfJoint:
    name: str
    kind: str
    """"revolute", "prismatic", "continuous" or "fixed"."""
    parent: str
    child: str
    lower: float
    """Lower limit, rad or m (−π for a continuous joint)."""
    upper: float
    """Upper limit, rad or m (π for a continuous joint)."""
    mimic: tuple[str, float, float] | None = None
    """A URDF <mimic>: (joint it follows, multiplier, offset), q = multiplier · q_joint + offset."""

    @property
    def movable(self) -> bool:
        return self.kind != "fixed"


@dataclass(frozen=True)
class CollisionPrimitive:
    link: str
    kind: str
    """One of PRIMITIVE_KINDS."""
    origin: np.ndarray
    """(4, 4) pose of the primitive in its link frame."""
    size: tuple[float, ...]
    """sphere: (radius,); box: (half_x, half_y, half_z); cylinder: (radius, half_length), axis z;
    mesh: (). m."""
    mesh: LinkMesh | None = None
    """The mesh of a "mesh" primitive, in the primitive's frame."""


@dataclass(frozen=True)
class UrdfModel:
    path: Path
    text: str
    """The URDF file's text."""
    root: str
    links: tuple[str, ...]
    joints: tuple[UrdfJoint, ...]
    primitives: tuple[CollisionPrimitive, ...]
    package_root: Path | None = None
    """Where `package://` mesh names were looked for first."""

    def chain(self, dtype=None):
        """The pytorch_kinematics chain (float64 unless `dtype` is given)."""
        import pytorch_kinematics as pk
        import torch

        # Bytes: lxml refuses a str that carries an encoding declaration. Its URDF reader
        # prints every attribute it does not know (a <visual name>); yourdfpy has read the file.
        with contextlib.redirect_stderr(io.StringIO()):
            chain = pk.build_chain_from_urdf(self.text.encode())
        return chain.to(dtype=dtype or torch.float64)

    def joint(self, name: str) -> UrdfJoint:
        return next(j for j in self.joints if j.name == name)

    def parent_of(self, link: str) -> str | None:
        return next((j.parent for j in self.joints if j.child == link), None)


def _size(path: Path, link: str, geometry) -> tuple[str, tuple[float, ...]]:
    if geometry.sphere is not None:
        return "sphere", (float(geometry.sphere.radius),)
    if geometry.box is not None:
        return "box", tuple(float(s) / 2 for s in geometry.box.size)
    if geometry.cylinder is not None:
        return "cylinder", (float(geometry.cylinder.radius), float(geometry.cylinder.length) / 2)
    if geometry.mesh is not None:
        return "mesh", ()
    raise ConfigError(
        f"{path}: link {link!r} has a collision with no geometry; give it a box, sphere, cylinder "
        "or mesh."
    )


def mesh_scale(path: Path, link: str, mesh) -> tuple[float, float, float]:
    """The (x, y, z) scale of a yourdfpy <mesh> (1 when it has none)."""
    try:
        scale = np.broadcast_to(np.asarray(1.0 if mesh.scale is None else mesh.scale, float), (3,))
    except ValueError:
        scale = np.full(3, np.nan)
    if not (np.isfinite(scale).all() and (scale > 0).all()):
        raise ConfigError(
            f"{path}: link {link!r} has mesh {mesh.filename!r} with scale {mesh.scale!r}; "
            "give one or three positive numbers."
        )
    return tuple(float(v) for v in scale)


def _check_visual_meshes(path: Path, robot, package_root: Path | None) -> None:
    for link in robot.links:
        for element in link.visuals:
            mesh = element.geometry.mesh if element.geometry is not None else None
            if mesh is not None and resolve_mesh_path(path, mesh.filename, package_root) is None:
                raise ConfigError(
                    f"{path}: link {link.name!r} refers to visual mesh {mesh.filename!r}, which "
                    "does not exist; fix the path (relative to the URDF) or remove the element."
                )


def read_urdf(path: Path, package_root: Path | None = None) -> UrdfModel:
    """Parse `path` into an `UrdfModel`, or raise a ConfigError naming the file and the problem.

    `package_root` is where `package://` mesh names are looked for first (see
    `sdx.hands.meshes.resolve_mesh_path`).
    """
    import yourdfpy

    if not path.is_file():
        raise ConfigError(f"URDF {path} does not exist; check the `urdf` key of the hand.yaml.")
    text = path.read_text()
    try:
        # yourdfpy recovers from broken XML; sdx refuses it instead.
        ElementTree.fromstring(text)
    except ElementTree.ParseError as error:
        raise ConfigError(f"URDF {path} could not be parsed ({error}); fix the XML.") from error
    # yourdfpy warns about what sdx reads itself (mimic chains, through its couplings).
    logging.getLogger("yourdfpy").setLevel(logging.ERROR)
    try:
        urdf = yourdfpy.URDF.load(
            str(path),
            build_scene_graph=False,
            load_meshes=False,
            build_collision_scene_graph=False,
            load_collision_meshes=False,
        )
    except Exception as error:
        raise ConfigError(
            f"URDF {path} could not be parsed ({type(error).__name__}: {error}); fix the XML."
        ) from error
    robot = urdf.robot
    if not robot.links:
        raise ConfigError(f"URDF {path} has no links; a hand needs at least a palm link.")
    _check_visual_meshes(path, robot, package_root)

    joints = []
    for j in robot.joints:
        if j.type in ("revolute", "prismatic"):
            if j.limit is None or j.limit.lower is None or j.limit.upper is None:
                raise ConfigError(f"{path}: joint {j.name!r} has no <limit lower upper>; add them.")
            lower, upper = float(j.limit.lower), float(j.limit.upper)
        elif j.type == "continuous":
            lower, upper = -math.pi, math.pi
        elif j.type == "fixed":
            lower = upper = 0.0
        else:
            raise ConfigError(
                f"{path}: joint {j.name!r} has type {j.type!r}; sdx supports "
                "revolute, prismatic, continuous and fixed joints."
            )
        if not (math.isfinite(lower) and math.isfinite(upper)):
            raise ConfigError(
                f"{path}: joint {j.name!r} has a non-finite limit ({lower}, {upper}); "
                "give finite numbers."
            )
        if lower > upper:
            raise ConfigError(
                f"{path}: joint {j.name!r} has lower limit {lower} above upper limit "
                f"{upper}; swap them."
            )
        mimic = None
        if j.mimic is not None and j.type != "fixed":
            multiplier = 1.0 if j.mimic.multiplier is None else float(j.mimic.multiplier)
            offset = 0.0 if j.mimic.offset is None else float(j.mimic.offset)
            mimic = (j.mimic.joint, multiplier, offset)
        joints.append(UrdfJoint(j.name, j.type, j.parent, j.child, lower, upper, mimic))

    movable = {j.name for j in joints if j.movable}
    for j in joints:
        if j.mimic is not None and j.mimic[0] not in movable:
            raise ConfigError(
                f"{path}: joint {j.name!r} mimics {j.mimic[0]!r}, which is not a movable joint "
                "of the URDF; name a revolute or prismatic joint."
            )
    children = {j.child for j in joints}
    roots = [link.name for link in robot.links if link.name not in children]
    if len(roots) != 1:
        raise ConfigError(f"URDF {path} must form one tree; it has roots {roots}.")

    primitives = []
    for link in robot.links:
        for collision in link.collisions:
            kind, size = _size(path, link.name, collision.geometry)
            if not all(math.isfinite(s) and s > 0 for s in size):
                raise ConfigError(
                    f"{path}: link {link.name!r} has a {kind} collision with size {size}; "
                    "sizes must be positive numbers."
                )
            mesh = None
            if kind == "mesh":
                element = collision.geometry.mesh
                scale = mesh_scale(path, link.name, element)
                mesh = load_link_mesh(path, link.name, element.filename, scale, package_root)
            origin = np.eye(4) if collision.origin is None else np.asarray(collision.origin, float)
            primitives.append(CollisionPrimitive(link.name, kind, origin, size, mesh))

    return UrdfModel(
        path=path,
        text=text,
        root=roots[0],
        links=tuple(link.name for link in robot.links),
        joints=tuple(joints),
        primitives=tuple(primitives),
        package_root=package_root,
    )


def rpy_matrix(roll: float, pitch: float, yaw: float) -> np.ndarray:
    """URDF fixed-axis roll-pitch-yaw (R = Rz(yaw) Ry(pitch) Rx(roll)) as a (3, 3) array."""
    cr, sr = math.cos(roll), math.sin(roll)
    cp, sp = math.cos(pitch), math.sin(pitch)
    cy, sy = math.cos(yaw), math.sin(yaw)
    return np.array(
        [
            [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
            [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
            [-sp, cp * sr, cp * cr],
        ]
    )


def quaternion_wxyz_matrix(quaternion: np.ndarray) -> np.ndarray:
    """Unit quaternion(s) (..., 4) in (w, x, y, z) order -> (..., 3, 3), in numpy."""
    q = np.asarray(quaternion, dtype=float)
    q = q / np.linalg.norm(q, axis=-1, keepdims=True)
    w, x, y, z = np.moveaxis(q, -1, 0)
    return np.stack(
        [
            1 - 2 * (y * y + z * z),
            2 * (x * y - w * z),
            2 * (x * z + w * y),
            2 * (x * y + w * z),
            1 - 2 * (x * x + z * z),
            2 * (y * z - w * x),
            2 * (x * z - w * y),
            2 * (y * z + w * x),
            1 - 2 * (x * x + y * y),
        ],
        axis=-1,
    ).reshape(*q.shape[:-1], 3, 3)


def wxyz_pose(xyz, wxyz) -> np.ndarray:
    """(..., 4, 4) homogeneous transforms from translations (..., 3) (m) and unit quaternions
    (..., 4) in (w, x, y, z) order."""
    xyz = np.asarray(xyz, dtype=float)
    pose = np.zeros(xyz.shape[:-1] + (4, 4))
    pose[..., :3, :3] = quaternion_wxyz_matrix(wxyz)
    pose[..., :3, 3] = xyz
    pose[..., 3, 3] = 1.0
    return pose


def wxyz_quaternion(rotation: np.ndarray) -> np.ndarray:
    """Rotation matrices (..., 3, 3) -> unit quaternions (..., 4) in (w, x, y, z) order, w >= 0."""
    from scipy.spatial.transform import Rotation

    r = np.asarray(rotation, dtype=float)
    xyzw = Rotation.from_matrix(r.reshape(-1, 3, 3)).as_quat()
    wxyz = np.concatenate([xyzw[:, 3:], xyzw[:, :3]], axis=1)
    wxyz *= np.where(wxyz[:, :1] < 0, -1.0, 1.0)
    return wxyz.reshape(*r.shape[:-2], 4)


def pose_matrix(xyz=(0.0, 0.0, 0.0), rpy=(0.0, 0.0, 0.0)) -> np.ndarray:
    """A (4, 4) homogeneous transform from a translation (m) and URDF rpy (rad)."""
    pose = np.eye(4)
    pose[:3, :3] = rpy_matrix(*rpy)
    pose[:3, 3] = xyz
    return pose
