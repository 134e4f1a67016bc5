"""URDFs composed for simulation: a floating hand (six virtual joints) and a hand on the UR5e.

Visual elements are dropped (no renderer is needed, and a headless simulator must not try to
load them) and mesh paths are made absolute, so the composed file can be written anywhere.
"""

from __future__ import annotations

import copy
import xml.etree.ElementTree as ElementTree
from pathlib import Path

import numpy as np
from scipy.spatial.transform import Rotation

from sdx.errors import ConfigError
from sdx.hands.meshes import resolve_mesh_path
from sdx.simulation.types import SimHand

VIRTUAL_JOINTS = (
    "sdx_virtual_x",
    "sdx_virtual_y",
    "sdx_virtual_z",
    "sdx_virtual_rx",
    "sdx_virtual_ry",
    "sdx_virtual_rz",
)
"""The floating hand's six joints: translation along, then rotation about, the root frame's x, y, z."""
VIRTUAL_ROOT = "sdx_floating_root"
"""Root link of a floating hand; its pose is the candidate's grasp palm pose."""


def _origin_text(pose: np.ndarray) -> dict[str, str]:
    xyz = pose[:3, 3]
    rpy = Rotation.from_matrix(pose[:3, :3]).as_euler("xyz")  # URDF rpy = extrinsic x, y, z
    return {"xyz": " ".join(f"{v:.9g}" for v in xyz), "rpy": " ".join(f"{v:.9g}" for v in rpy)}


def _pose_from_origin(element: ElementTree.Element | None) -> np.ndarray:
    pose = np.eye(4)
    if element is None:
        return pose
    xyz = [float(v) for v in element.get("xyz", "0 0 0").split()]
    rpy = [float(v) for v in element.get("rpy", "0 0 0").split()]
    pose[:3, :3] = Rotation.from_euler("xyz", rpy).as_matrix()
    pose[:3, 3] = xyz
    return pose


def hand_tree(hand: SimHand) -> ElementTree.Element:
    """The hand URDF's <robot> element without visuals, mesh filenames made absolute."""
    try:
        root = copy.deepcopy(ElementTree.parse(hand.urdf_path).getroot())
    except (OSError, ElementTree.ParseError) as error:
        raise ConfigError(f"{hand.urdf_path}: cannot read the hand URDF ({error})") from error
    for link in root.findall("link"):
        for visual in link.findall("visual"):
            link.remove(visual)
        for mesh in link.iter("mesh"):
            filename = mesh.get("filename", "")
            path = resolve_mesh_path(hand.urdf_path, filename, hand.package_root)
            if path is None:
                raise ConfigError(
                    f"{hand.urdf_path}: link {link.get('name')!r} refers to mesh {filename!r}, "
                    "which does not exist; fix the path (relative to the URDF)."
                )
            mesh.set("filename", str(path))
    return root


def root_link(tree: ElementTree.Element) -> str:
    children = {j.find("child").get("link") for j in tree.findall("joint")}
    roots = [link.get("name") for link in tree.findall("link") if link.get("name") not in children]
    if len(roots) != 1:
        raise ConfigError(f"URDF must have exactly one root link, found {roots}")
    return roots[0]


def palm_in_root(tree: ElementTree.Element, palm_link: str) -> np.ndarray:
    """(4, 4) pose of `palm_link` in the root link's frame; the palm must hang from fixed joints."""
    by_child = {j.find("child").get("link"): j for j in tree.findall("joint")}
    pose = np.eye(4)
    link = palm_link
    while link in by_child:
        joint = by_child[link]
        if joint.get("type") != "fixed":
            raise ConfigError(
                f"palm link {palm_link!r} must be the root or fixed to it; joint {joint.get('name')!r} moves"
            )
        pose = _pose_from_origin(joint.find("origin")) @ pose
        link = joint.find("parent").get("link")
    return pose


def _link(name: str, mass: float = 0.0, inertia: float = 0.0) -> ElementTree.Element:
    link = ElementTree.Element("link", {"name": name})
    if mass > 0:
        inertial = ElementTree.SubElement(link, "inertial")
        ElementTree.SubElement(inertial, "mass", {"value": f"{mass}"})
        ElementTree.SubElement(
            inertial,
            "inertia",
            {
                k: (f"{inertia}" if k in ("ixx", "iyy", "izz") else "0")
                for k in ("ixx", "iyy", "izz", "ixy", "ixz", "iyz")
            },
        )
    return link


def _joint(
    name: str, kind: str, parent: str, child: str, pose: np.ndarray, axis=None, limit=None
) -> ElementTree.Element:
    joint = ElementTree.Element("joint", {"name": name, "type": kind})
    ElementTree.SubElement(joint, "parent", {"link": parent})
    ElementTree.SubElement(joint, "child", {"link": child})
    ElementTree.SubElement(joint, "origin", _origin_text(pose))
    if axis is not None:
        ElementTree.SubElement(joint, "axis", {"xyz": " ".join(str(v) for v in axis)})
    if limit is not None:
        ElementTree.SubElement(
            joint,
            "limit",
            {
                "lower": str(limit[0]),
                "upper": str(limit[1]),
                "effort": str(limit[2]),
                "velocity": str(limit[3]),
            },
        )
    return joint


def floating_hand_urdf(hand: SimHand, reach: float = 1.0) -> str:
    """A URDF whose root `VIRTUAL_ROOT` carries the hand through six virtual joints.

    With all virtual joints at 0 the palm sits at the root's pose; the joints move it by a
    translation (m, within +-reach) then a rotation (x-y-z, rad) expressed in the root frame.
    """
    tree = hand_tree(hand)
    hand_root = root_link(tree)
    robot = ElementTree.Element("robot", {"name": f"{hand.name}_floating"})
    robot.append(_link(VIRTUAL_ROOT))
    parent = VIRTUAL_ROOT
    axes = np.eye(3)
    for index, name in enumerate(VIRTUAL_JOINTS):
        child = f"{name}_link"
        # Small but non-zero masses keep the articulation well conditioned.
        robot.append(_link(child, mass=0.05, inertia=1e-4))
        kind = "prismatic" if index < 3 else "revolute"
        limit = (-reach, reach, 1000, 10) if index < 3 else (-np.pi, np.pi, 1000, 10)
        robot.append(_joint(name, kind, parent, child, np.eye(4), axes[index % 3], limit))
        parent = child
    robot.append(
        _joint(
            "sdx_virtual_to_hand",
            "fixed",
            parent,
            hand_root,
            np.linalg.inv(palm_in_root(tree, hand.palm_link)),
        )
    )
    for element in tree:
        robot.append(element)
    return ElementTree.tostring(robot, encoding="unicode")


def arm_hand_urdf(
    hand: SimHand, arm_urdf: Path, tool_from_palm: np.ndarray, tool_link: str = "ur5e_tool0"
) -> str:
    """The arm URDF with the hand fixed to `tool_link` so that the palm sits at `tool_from_palm`."""
    arm = ElementTree.parse(arm_urdf).getroot()
    tree = hand_tree(hand)
    hand_root = root_link(tree)
    arm_links = {link.get("name") for link in arm.findall("link")}
    clash = arm_links & {link.get("name") for link in tree.findall("link")}
    if clash:
        raise ConfigError(f"hand {hand.name!r} has links named like the arm's: {sorted(clash)}")
    robot = ElementTree.Element("robot", {"name": f"ur5e_{hand.name}"})
    for element in arm:
        if element.tag in ("link", "joint"):
            robot.append(copy.deepcopy(element))
    mount = np.asarray(tool_from_palm) @ np.linalg.inv(palm_in_root(tree, hand.palm_link))
    robot.append(_joint("sdx_tool_to_hand", "fixed", tool_link, hand_root, mount))
    for element in tree:
        robot.append(element)
    return ElementTree.tostring(robot, encoding="unicode")


def virtual_joint_values(root_pose: np.ndarray, palm_poses: np.ndarray) -> np.ndarray:
    """Virtual joint values (S, 6) that put the palm at palm_poses (S, 4, 4), root at root_pose (4, 4)."""
    local = np.linalg.inv(root_pose)[None] @ palm_poses
    angles = Rotation.from_matrix(local[:, :3, :3]).as_euler(
        "XYZ"
    )  # intrinsic: rx, then ry, then rz
    return np.concatenate([local[:, :3, 3], angles], 1)
