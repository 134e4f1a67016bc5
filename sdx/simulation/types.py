"""What simulators take and give back: the hand, the object, the keyframes, the arm plan, results.

Every simulator plugin (`sdx.simulators` entry points) works with these, so a grasp batch can be
played in SAPIEN, MuJoCo or ManiSkill without conversion, and every result records the physical
settings it was obtained with (friction, mass, timestep, phase durations).
"""

from __future__ import annotations

import xml.etree.ElementTree as ElementTree
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from sdx.errors import ConfigError, UserError
from sdx.simulation.collision import excluded_link_pairs

MASS_CAP = 0.1
"""Object mass cap (kg): mass = min(0.1 kg, rho V), docs/design.md §4."""
DEFAULT_DENSITY = 1000.0
"""Object density (kg/m^3) when the object set gives none: that of water."""


@dataclass(frozen=True)
class SimHand:
    """What a simulator needs to know about a hand."""

    name: str
    """Hand name (as `--hand`)."""
    urdf_path: Path
    """URDF of the hand (primitive and mesh collisions)."""
    palm_link: str
    """Link whose pose is the wrist pose of a grasp."""
    joint_names: tuple[str, ...]
    """Movable joints in sdx order (the columns of a grasp's joints)."""
    lower: np.ndarray
    """(dof,) lower joint limits (rad or m)."""
    upper: np.ndarray
    """(dof,) upper joint limits (rad or m)."""
    effort: np.ndarray
    """(dof,) URDF effort limits (N m or N); used as the drives' force limits."""
    approach: np.ndarray
    """(3,) unit vector in the palm frame: where the palm faces."""
    fingers_axis: np.ndarray
    """(3,) unit vector in the palm frame: where the fingers extend."""
    friction: float = 0.8
    """Coulomb friction of the hand's surfaces (hand.yaml hint)."""
    mount: np.ndarray | None = None
    """(4, 4) palm pose in the arm's tool0 (flange) frame, or None for sdx's default mount."""
    excluded_link_pairs: tuple[tuple[str, str], ...] = ()
    """Pairs of the hand's links that must not collide with each other (`sdx.simulation.collision`):
    the same rigid body, or links joined through links without geometry. Simulators filter them."""
    package_root: Path | None = None
    """Where the URDF's `package://` mesh names are looked for first (hand.yaml `package_root`)."""

    @property
    def dof(self) -> int:
        return len(self.joint_names)

    @classmethod
    def from_hand(cls, hand: Any) -> SimHand:
        """From an `sdx.hands.Hand` (or anything with its `config`, `joint_names`, `lower`, `upper`)."""
        config = hand.config
        names = tuple(hand.joint_names)
        return cls(
            name=hand.name,
            urdf_path=Path(config.urdf_path),
            palm_link=config.palm_link,
            joint_names=names,
            lower=np.asarray(hand.lower, dtype=float),
            upper=np.asarray(hand.upper, dtype=float),
            effort=urdf_efforts(Path(config.urdf_path), names),
            approach=np.asarray(config.approach, dtype=float),
            fingers_axis=np.asarray(config.fingers_axis, dtype=float),
            friction=float(config.friction),
            mount=None if config.mount is None else np.asarray(config.mount, dtype=float),
            excluded_link_pairs=excluded_link_pairs(hand)
            if hasattr(hand, "_allowed_link_pairs")
            else (),
            package_root=getattr(config.urdf, "package_root", None),
        )


def urdf_efforts(urdf_path: Path, joint_names: tuple[str, ...], default: float = 5.0) -> np.ndarray:
    """(dof,) effort limits of `joint_names` read from the URDF; `default` where none is given."""
    try:
        root = ElementTree.parse(urdf_path).getroot()
    except (OSError, ElementTree.ParseError) as error:
        raise ConfigError(f"{urdf_path}: cannot read the URDF ({error})") from error
    efforts = {}
    for joint in root.findall("joint"):
        limit = joint.find("limit")
        if limit is not None and float(limit.get("effort", 0.0)) > 0:
            efforts[joint.get("name")] = float(limit.get("effort"))
    return np.array([efforts.get(name, default) for name in joint_names])


@dataclass(frozen=True)
class SimObject:
    """The object to grasp, in its own frame (m), with the convex parts a simulator collides with."""

    name: str
    """Object id (as in the object set)."""
    vertices: np.ndarray
    """(V, 3) mesh vertices (m), object frame."""
    faces: np.ndarray
    """(F, 3) mesh triangles."""
    convex_parts: tuple[np.ndarray, ...]
    """Vertices (n_i, 3) of each convex part (m)."""
    mass: float
    """Mass (kg): min(0.1 kg, rho V) unless the object set says otherwise."""
    volume: float
    """Mesh volume (m^3)."""
    resting_pose: np.ndarray | None = None
    """(4, 4) table frame <- object frame (`sdx.objects.support`); None: the stable resting pose
    of the mesh, computed on construction. `TableScene.object_pose` places the object with it."""

    def __post_init__(self) -> None:
        if self.resting_pose is None:
            import trimesh

            from sdx.objects.support import stable_resting_pose

            mesh = trimesh.Trimesh(self.vertices, self.faces, process=False)
            object.__setattr__(self, "resting_pose", stable_resting_pose(mesh).pose)

    @classmethod
    def from_mesh(
        cls,
        name: str,
        mesh: Any,
        convex_parts: list[Any] | None = None,
        mass: float | None = None,
        density: float = DEFAULT_DENSITY,
        resting_pose: np.ndarray | None = None,
    ) -> SimObject:
        """From a trimesh mesh and its convex parts (trimesh meshes; None: the mesh's convex hull).

        `resting_pose` (4, 4) table <- object; None: the mesh's stable resting pose.
        """
        vertices = np.asarray(mesh.vertices, dtype=float)
        if vertices.size == 0 or not np.all(np.isfinite(vertices)):
            raise UserError(
                f"object {name!r}: the mesh has no vertices or non-finite ones; re-export the mesh."
            )
        if convex_parts is None:
            convex_parts = [mesh.convex_hull]
        parts = tuple(np.asarray(part.vertices, dtype=float) for part in convex_parts)
        if not parts or any(len(p) < 4 or not np.all(np.isfinite(p)) for p in parts):
            raise UserError(
                f"object {name!r}: its convex decomposition is empty or degenerate; "
                "rebuild it (sdx objects prepare) or check the mesh is watertight."
            )
        volume = float(abs(mesh.volume)) if mesh.is_volume else float(mesh.convex_hull.volume)
        if mass is None:
            mass = min(MASS_CAP, density * volume)
        if resting_pose is not None:
            resting_pose = np.asarray(resting_pose, dtype=float)
        return cls(name, vertices, np.asarray(mesh.faces), parts, float(mass), volume, resting_pose)

    @classmethod
    def from_grasp_object(cls, grasp_object: Any, density: float = DEFAULT_DENSITY) -> SimObject:
        """From an `sdx.objects` object (`.mesh`, `.convex_parts()`, optional `.mass`, `.name`/`.id`,
        and its table: `sdx.objects.support.resting_pose_of`).

        A failing convex decomposition becomes a UserError naming the object, so a run can record
        it and go on with the other objects.
        """
        from sdx.objects.support import resting_pose_of

        name = str(getattr(grasp_object, "name", None) or getattr(grasp_object, "id", "object"))
        try:
            parts = list(grasp_object.convex_parts())
        except UserError:
            raise
        except Exception as error:
            raise UserError(
                f"object {name!r}: convex decomposition failed ({type(error).__name__}: {error}); "
                "it cannot be simulated."
            ) from error
        mass = getattr(grasp_object, "mass", None)
        mass = None if mass is None else min(MASS_CAP, float(mass))
        return cls.from_mesh(
            name,
            grasp_object.mesh,
            parts,
            mass=mass,
            density=density,
            resting_pose=resting_pose_of(grasp_object),
        )


KEYFRAMES = ("pregrasp", "grasp", "squeeze")
"""The keyframes a simulator plays, in order."""


@dataclass(frozen=True)
class GraspKeyframes:
    """B candidates, each as palm poses and joint targets at pregrasp, grasp and squeeze."""

    wrist: np.ndarray
    """(B, 3, 4, 4) palm poses in the object frame (m) at (pregrasp, grasp, squeeze)."""
    joints: np.ndarray
    """(B, 3, dof) joint targets (rad or m) at (pregrasp, grasp, squeeze)."""

    def __post_init__(self) -> None:
        if self.wrist.ndim != 4 or self.wrist.shape[1:] != (3, 4, 4):
            raise ValueError(f"wrist must be (B, 3, 4, 4), got {self.wrist.shape}")
        if self.joints.ndim != 3 or self.joints.shape[:2] != self.wrist.shape[:2]:
            raise ValueError(f"joints must be (B, 3, dof) matching wrist, got {self.joints.shape}")

    def __len__(self) -> int:
        return self.wrist.shape[0]

    @classmethod
    def from_grasp(
        cls,
        wrist: np.ndarray,
        joints: np.ndarray,
        lower: np.ndarray,
        upper: np.ndarray,
        pregrasp: np.ndarray | None = None,
        squeeze: np.ndarray | None = None,
    ) -> GraspKeyframes:
        """Keyframes from grasp poses wrist (B, 4, 4) and joints (B, dof).

        Methods without pregrasp or squeeze get `sdx.grasp.baseline_keyframes` (docs/design.md §4);
        the wrist stays at the grasp pose.
        """
        from sdx.grasp import baseline_keyframes

        wrist = np.asarray(wrist, dtype=float)
        joints = np.asarray(joints, dtype=float)
        rule_pregrasp, rule_squeeze = baseline_keyframes(joints, lower, upper)
        pregrasp = rule_pregrasp if pregrasp is None else pregrasp
        squeeze = rule_squeeze if squeeze is None else squeeze
        return cls(
            wrist=np.repeat(wrist[:, None], 3, axis=1),
            joints=np.stack([np.asarray(pregrasp, float), joints, np.asarray(squeeze, float)], 1),
        )

    def select(self, index) -> GraspKeyframes:
        """The candidates at `index` (integer indices or a bool mask)."""
        index = np.asarray(index)
        return GraspKeyframes(wrist=self.wrist[index], joints=self.joints[index])

    def invalid_reasons(self, hand: SimHand) -> list[str]:
        """Per candidate "" or why it cannot be simulated (non-finite values, wrong joint count)."""
        reasons = []
        for b in range(len(self)):
            if self.joints.shape[2] != hand.dof:
                reasons.append(
                    f"candidate has {self.joints.shape[2]} joints but hand {hand.name!r} has {hand.dof}"
                )
            elif not np.all(np.isfinite(self.joints[b])):
                reasons.append("candidate has non-finite joint values (NaN or inf)")
            elif not np.all(np.isfinite(self.wrist[b])):
                reasons.append("candidate has a non-finite wrist pose (NaN or inf)")
            else:
                reasons.append("")
        return reasons


@dataclass(frozen=True)
class ArmPlan:
    """Arm joint paths from `sdx.arm.check_reach`, for simulating the hand on the arm."""

    joint_path: np.ndarray
    """(B, W, 6) arm joint angles (rad) at the reach waypoints."""
    keyframe_waypoint: tuple[int, ...]
    """Waypoint index of (pregrasp, grasp, squeeze, lift)."""
    ik_valid: np.ndarray
    """(B,) bool: A_IK; candidates without it are not simulated on the arm."""
    reason: tuple[str, ...]
    """(B,) why IK failed ("" when valid)."""
    base_pose: np.ndarray
    """(4, 4) world pose of the arm base link."""
    tool_from_palm: np.ndarray
    """(4, 4) palm pose in tool0, the mount the plan was solved with."""

    def select(self, index) -> ArmPlan:
        """The plans of the candidates at `index` (integer indices)."""
        index = np.asarray(index, dtype=int)
        return ArmPlan(
            self.joint_path[index],
            self.keyframe_waypoint,
            self.ik_valid[index],
            tuple(self.reason[i] for i in index),
            self.base_pose,
            self.tool_from_palm,
        )

    @classmethod
    def from_reach(cls, result: Any, base_pose: np.ndarray, tool_from_palm: np.ndarray) -> ArmPlan:
        return cls(
            joint_path=result.joint_path.detach().cpu().numpy().astype(float),
            keyframe_waypoint=tuple(result.keyframe_waypoint),
            ik_valid=result.ik_valid.detach().cpu().numpy().astype(bool),
            reason=tuple(result.reason),
            base_pose=np.asarray(base_pose, dtype=float),
            tool_from_palm=np.asarray(tool_from_palm, dtype=float),
        )


@dataclass
class Trajectory:
    """One rollout, sampled at `rate_hz` (the control rate), for later policy learning."""

    rate_hz: float
    """Samples per second."""
    phase_names: tuple[str, ...]
    """Names indexed by `phase`."""
    phase: np.ndarray
    """(T,) int phase index of each sample."""
    object_pose: np.ndarray
    """(T, 7) object position (m) and quaternion (w, x, y, z), world frame."""
    wrist_target: np.ndarray
    """(T, 7) commanded palm pose, world frame (same layout)."""
    joint_target: np.ndarray
    """(T, dof) commanded hand joints."""
    joint_position: np.ndarray
    """(T, dof) measured hand joints."""
    contact_links: tuple[str, ...]
    """Hand links, the columns of `contacts`."""
    contacts: np.ndarray
    """(T, L) bool: the link touches the object at that sample."""
    arm_joint_target: np.ndarray | None = None
    """(T, 6) commanded arm joints when the hand rides on the arm."""

    def as_arrays(self) -> dict[str, np.ndarray]:
        """Flat dict of arrays, e.g. for `np.savez`."""
        arrays = {
            "rate_hz": np.array(self.rate_hz),
            "phase": self.phase,
            "object_pose": self.object_pose,
            "wrist_target": self.wrist_target,
            "joint_target": self.joint_target,
            "joint_position": self.joint_position,
            "contacts": self.contacts,
        }
        if self.arm_joint_target is not None:
            arrays["arm_joint_target"] = self.arm_joint_target
        return arrays


@dataclass
class SimResult:
    """The verdict of one candidate under one protocol."""

    candidate: int
    """Index in the keyframe batch."""
    protocol: str
    """"lift", "multidex", "dexgraspnet" or "dexgraspbench"."""
    success: bool
    """The verdict."""
    reason: str
    """"" on success, else one sentence (what was measured against which threshold, or why not simulated)."""
    measurements: dict[str, float] = field(default_factory=dict)
    """Numbers behind the verdict, SI units (e.g. max_rise_m, displacement_m, rotation_rad)."""
    settings: dict[str, Any] = field(default_factory=dict)
    """Simulator, friction, mass, timestep, control rate, phase durations, on_arm."""
    trajectory: Trajectory | None = None
    """The rollout (lift protocol, when recorded)."""
    simulated: bool = True
    """False when the candidate was rejected before simulation (bad input, IK failed)."""
