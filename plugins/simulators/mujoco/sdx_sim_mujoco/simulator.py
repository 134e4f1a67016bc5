"""MuJoCo simulator for sdx: the DexGraspBench disturbance protocol, and the floating-hand lift.

DexGraspBench protocol (docs/design.md §4, as in BODex's benchmark): timestep 0.004 s,
implicitfast integrator, elliptic friction cones, condim 4, friction (0.6 sliding, 0.02 torsional),
impratio 10, two no-slip iterations, gravity off. The hand's root hangs from a mocap body through
a weld; its joints are position actuators. For each of the six directions +-x +-y +-z, from the
pregrasp keyframe: 10 control steps x 10 physics steps to the grasp keyframe, 10 x 10 to squeeze,
then a force of 10 x mass on the object for 2 s (10 x 50 steps, checked every 50 and stopped at
the first failure). Success when in all six the object has moved < 5 cm and turned < 15 degrees
from its initial pose; a grasp whose pregrasp penetrates the object, or the hand itself, by more
than 10 mm fails. Every object weighs 0.1 kg, so the force is 1 N. The finger drives are
DexGraspBench's: position actuators with kp 5 and, per hand, its force limit, joint damping,
armature and friction loss (`DEXGRASPBENCH_DRIVES`; a hand DexGraspBench does not model gets its
Shadow drive; DexGraspBench's hands have no prismatic joints, whose drives keep the lift's
effort-based gains). docs/simulation.md gives each value with its source line and what sdx cannot
reproduce (DexGraspBench's own hand models, the Shadow's one tendon per finger).

Hand geoms use DexGraspBench's stiff contact parameters (solimp 0.5 0.99 0.0001, solref 0.005 1).
"""

from __future__ import annotations

import xml.etree.ElementTree as ElementTree
from dataclasses import dataclass
from typing import Any

import numpy as np
from scipy.spatial.transform import Rotation

from sdx.arm.scene import TableScene
from sdx.simulation.phases import PHASES, PhaseSchedule, interpolate_pose, lift_plan
from sdx.simulation.protocol import check_protocol
from sdx.simulation.types import ArmPlan, GraspKeyframes, SimHand, SimObject, SimResult, Trajectory
from sdx.simulation.urdf import hand_tree, palm_in_root, root_link
from sdx.simulation.verdicts import (
    DEXGRASPBENCH,
    SIX_DIRECTIONS,
    disturbance_verdict,
    lift_verdict,
    pose_change,
)


@dataclass(frozen=True)
class JointDrive:
    """How a hand's joints are driven in the DexGraspBench protocol."""

    kp: float
    """Position-actuator stiffness (N m / rad), no velocity gain."""
    force_limit: float | None
    """Actuator force limit (N m), None: unlimited."""
    damping: float
    """Joint damping (N m s / rad)."""
    armature: float
    """Joint armature (kg m²)."""
    frictionloss: float
    """Joint friction loss (N m)."""


DEXGRASPBENCH_DRIVES = {
    # DexGraspBench assets/hand/shadow/right_hand.xml L9-10 (commit 1e7a5a6).
    "shadow": JointDrive(kp=5.0, force_limit=3.0, damping=0.05, armature=2e-4, frictionloss=0.01),
    # DexGraspBench assets/hand/allegro/right_hand.xml L8-9: kp 5, no force range, damping 0.1.
    "allegro": JointDrive(kp=5.0, force_limit=None, damping=0.1, armature=0.0, frictionloss=0.0),
}
"""The drives of the hands DexGraspBench ships; any other hand gets its Shadow drive."""


@dataclass(frozen=True)
class BenchSettings:
    """DexGraspBench's simulation settings (defaults are the published ones)."""

    timestep: float = 0.004
    """Physics timestep (s)."""
    friction: tuple[float, float] = (0.6, 0.02)
    """Sliding and torsional friction of every geom."""
    condim: int = 4
    """Contact dimensionality: normal, 2 tangential, torsional."""
    impratio: float = 10.0
    """Ratio of frictional to normal constraint impedance."""
    noslip_iterations: int = 2
    """No-slip solver iterations."""
    interpolation_steps: int = 10
    """Control steps from one keyframe to the next."""
    physics_per_control: int = 10
    """Physics steps per control step while closing."""
    force_checks: int = 10
    """Checks during the force phase (one every `steps_per_check`)."""
    steps_per_check: int = 50
    """Physics steps between checks (10 x 50 x 0.004 s = 2 s)."""
    force_per_mass: float = 10.0
    """External force / object mass (N/kg)."""
    max_displacement: float = 0.05
    """Success threshold on the object's translation (m)."""
    max_rotation_deg: float = 15.0
    """Success threshold on the object's rotation (degrees)."""
    max_initial_penetration: float = 0.01
    """Pregrasp penetration of the object, or of the hand into itself, beyond which the grasp
    fails at once (m; DexGraspBench src/task/eval_func/base.py L115-124)."""
    object_mass: float = 0.1
    """Every object's mass (kg; DexGraspBench config/task/eval.yaml L2, base.py L25-32)."""
    hand_solimp: tuple[float, float, float] = (0.5, 0.99, 0.0001)
    """Hand geoms' solimp (first three), stiff contacts with little penetration."""
    hand_solref: tuple[float, float] = (0.005, 1.0)
    """Hand geoms' solref."""
    finger_saturation_angle: float = 0.1
    """The floating-hand lift's position actuators: kp = effort / this (rad); prismatic joints
    use `finger_saturation_distance`. (The DexGraspBench protocol uses `DEXGRASPBENCH_DRIVES`.)"""
    finger_saturation_distance: float = 0.01
    """(m), see above."""
    finger_damping_time: float = 0.05
    """kv = kp x this (s)."""


def dexgraspbench_drive(hand_name: str) -> JointDrive:
    """The drive the DexGraspBench protocol gives `hand_name`'s joints (its own, or Shadow's)."""
    return DEXGRASPBENCH_DRIVES.get(hand_name, DEXGRASPBENCH_DRIVES["shadow"])


def _floats(text: str | None, default: str) -> np.ndarray:
    return np.array([float(v) for v in (text or default).split()])


def _quat(matrix: np.ndarray) -> np.ndarray:
    return Rotation.from_matrix(matrix).as_quat(scalar_first=True)


def _origin(element: ElementTree.Element | None) -> tuple[np.ndarray, np.ndarray]:
    if element is None:
        return np.zeros(3), np.array([1.0, 0, 0, 0])
    xyz = _floats(element.get("xyz"), "0 0 0")
    rpy = _floats(element.get("rpy"), "0 0 0")
    return xyz, Rotation.from_euler("xyz", rpy).as_quat(scalar_first=True)


class _Model:
    """A compiled MuJoCo model of (hand on a mocap weld, object, optional table)."""

    def __init__(
        self,
        sim: MujocoSimulator,
        hand: SimHand,
        obj: SimObject,
        gravity: bool,
        table: bool,
        timestep: float,
        friction: tuple[float, float],
        drive: JointDrive | None = None,
        mass: float | None = None,
    ) -> None:
        """`drive`: every joint's drive (None: the lift's effort-based gains); `mass`: the
        object's mass (kg; None: `obj.mass`)."""
        import mujoco

        self.mujoco = mujoco
        self.hand, self.obj = hand, obj
        self.drive = drive
        self.mass = obj.mass if mass is None else mass
        settings = sim.bench
        spec = mujoco.MjSpec()
        # MjSpec reads angles (joint ranges) in degrees unless told otherwise; URDF limits are radians.
        spec.compiler.degree = False
        # Vendor URDFs carry inertias that break the triangle inequality (mani-skill's Allegro);
        # MuJoCo refuses those unless told to nudge them into a valid tensor.
        spec.compiler.balanceinertia = True
        spec.option.timestep = timestep
        spec.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
        spec.option.cone = mujoco.mjtCone.mjCONE_ELLIPTIC
        spec.option.impratio = settings.impratio
        spec.option.noslip_iterations = settings.noslip_iterations
        if not gravity:
            spec.option.disableflags |= mujoco.mjtDisableBit.mjDSBL_GRAVITY
        tree = hand_tree(hand)
        self.palm_in_root = palm_in_root(tree, hand.palm_link)
        self.placement = sim.scene_layout.object_pose(obj) if table else np.eye(4)

        mocap = spec.worldbody.add_body(name="sdx_mocap", mocap=True)
        del mocap
        links = {link.get("name"): link for link in tree.findall("link")}
        children: dict[str, list] = {}
        for joint in tree.findall("joint"):
            children.setdefault(joint.find("parent").get("link"), []).append(joint)
        root_name = root_link(tree)
        root_body = spec.worldbody.add_body(name=f"hand_{root_name}")
        root_body.add_freejoint(name="sdx_hand_free")
        self.hand_bodies = [f"hand_{root_name}"]
        self._add_link(spec, root_body, links[root_name], friction, settings)
        self._add_children(spec, root_body, root_name, links, children, friction, settings)
        weld = spec.add_equality(
            type=mujoco.mjtEq.mjEQ_WELD,
            name1="sdx_mocap",
            name2=f"hand_{root_name}",
            objtype=mujoco.mjtObj.mjOBJ_BODY,
        )
        data = np.zeros(len(weld.data))
        data[6], data[10] = 1.0, 1.0  # anchor 0, relative pose identity (w = 1), torque scale 1
        weld.data = data

        # The hand's own link pairs that must not collide (primitives overlapping where links meet);
        # MuJoCo already skips parent-child bodies, not links joined through geometry-less ones.
        for a, b in hand.excluded_link_pairs:
            if f"hand_{a}" in self.hand_bodies and f"hand_{b}" in self.hand_bodies:
                spec.add_exclude(bodyname1=f"hand_{a}", bodyname2=f"hand_{b}")

        for k, name in enumerate(hand.joint_names):
            joint_type = tree.find(f"joint[@name='{name}']").get("type")
            if drive is not None and joint_type != "prismatic":
                actuator = spec.add_actuator(
                    name=f"act_{name}", target=f"hand_{name}", trntype=mujoco.mjtTrn.mjTRN_JOINT
                )
                actuator.set_to_position(kp=drive.kp, kv=0.0)
                if drive.force_limit is not None:
                    actuator.forcelimited = mujoco.mjtLimited.mjLIMITED_TRUE
                    actuator.forcerange = [-drive.force_limit, drive.force_limit]
                continue
            saturation = (
                settings.finger_saturation_distance
                if joint_type == "prismatic"
                else settings.finger_saturation_angle
            )
            effort = float(hand.effort[k])
            kp = effort / saturation
            actuator = spec.add_actuator(
                name=f"act_{name}", target=f"hand_{name}", trntype=mujoco.mjtTrn.mjTRN_JOINT
            )
            actuator.set_to_position(kp=kp, kv=kp * settings.finger_damping_time)
            actuator.forcelimited = mujoco.mjtLimited.mjLIMITED_TRUE
            actuator.forcerange = [-effort, effort]

        object_body = spec.worldbody.add_body(
            name="sdx_object", pos=self.placement[:3, 3], quat=_quat(self.placement[:3, :3])
        )
        object_body.add_freejoint(name="sdx_object_free")
        hull_volume = 0.0
        from scipy.spatial import ConvexHull

        for part in obj.convex_parts:
            try:
                hull_volume += ConvexHull(part).volume
            except Exception:
                pass
        density = self.mass / max(hull_volume, 1e-9)
        for index, part in enumerate(obj.convex_parts):
            spec.add_mesh(
                name=f"object_part_{index}", uservert=np.asarray(part, dtype=float).ravel().tolist()
            )
            object_body.add_geom(
                name=f"object_collision_{index}",
                type=mujoco.mjtGeom.mjGEOM_MESH,
                meshname=f"object_part_{index}",
                density=density,
                friction=[friction[0], friction[1], 0.0001],
                condim=settings.condim,
            )
        if table:
            layout = sim.scene_layout
            spec.worldbody.add_geom(
                name="table",
                type=mujoco.mjtGeom.mjGEOM_BOX,
                size=np.array(layout.table_size) / 2,
                pos=layout.table_pose()[:3, 3],
                friction=[sim.table_friction, friction[1], 0.0001],
                condim=settings.condim,
            )
        self.model = spec.compile()
        self.data = mujoco.MjData(self.model)
        self.object_body = self.model.body("sdx_object").id
        self.hand_body_ids = {
            self.model.body(name).id: i for i, name in enumerate(self.hand_bodies)
        }
        self.link_names = tuple(name.removeprefix("hand_") for name in self.hand_bodies)
        self.hand_qpos = np.array(
            [self.model.jnt_qposadr[self.model.joint(f"hand_{n}").id] for n in hand.joint_names]
        )
        self.hand_free = self.model.jnt_qposadr[self.model.joint("sdx_hand_free").id]
        self.object_free = self.model.jnt_qposadr[self.model.joint("sdx_object_free").id]
        self.actuators = np.array([self.model.actuator(f"act_{n}").id for n in hand.joint_names])

    def _add_children(self, spec, body, link_name, links, children, friction, settings) -> None:
        import mujoco

        for joint in children.get(link_name, []):
            child = joint.find("child").get("link")
            pos, quat = _origin(joint.find("origin"))
            child_body = body.add_body(name=f"hand_{child}", pos=pos, quat=quat)
            self.hand_bodies.append(f"hand_{child}")
            kind = joint.get("type")
            if kind in ("revolute", "continuous", "prismatic"):
                axis = _floats(
                    joint.find("axis").get("xyz") if joint.find("axis") is not None else None,
                    "1 0 0",
                )
                limit = joint.find("limit")
                joint_type = (
                    mujoco.mjtJoint.mjJNT_SLIDE
                    if kind == "prismatic"
                    else mujoco.mjtJoint.mjJNT_HINGE
                )
                added = child_body.add_joint(
                    name=f"hand_{joint.get('name')}", type=joint_type, axis=axis
                )
                if kind != "continuous" and limit is not None:
                    added.range = [float(limit.get("lower", 0)), float(limit.get("upper", 0))]
                    added.limited = mujoco.mjtLimited.mjLIMITED_TRUE
                if self.drive is None or kind == "prismatic":
                    added.armature = 1e-4  # keeps light finger links stable at the 4 ms step
                else:
                    added.armature = self.drive.armature
                    added.damping = [
                        self.drive.damping,
                        0.0,
                        0.0,
                    ]  # linear term (MuJoCo 4: a polynomial)
                    added.frictionloss = self.drive.frictionloss
            elif kind != "fixed":
                raise ValueError(f"hand joint type {kind!r} is not supported by the MuJoCo plugin")
            self._add_link(spec, child_body, links[child], friction, settings)
            self._add_children(spec, child_body, child, links, children, friction, settings)

    def _add_link(self, spec, body, link, friction, settings) -> None:
        import mujoco

        inertial = link.find("inertial")
        if inertial is not None and inertial.find("mass") is not None:
            body.explicitinertial = True
            body.mass = max(float(inertial.find("mass").get("value")), 1e-4)
            pos, quat = _origin(inertial.find("origin"))
            body.ipos, body.iquat = pos, quat
            element = inertial.find("inertia")
            if element is not None:
                values = [
                    float(element.get(k, 0.0)) for k in ("ixx", "iyy", "izz", "ixy", "ixz", "iyz")
                ]
                body.fullinertia = [
                    max(values[0], 1e-8),
                    max(values[1], 1e-8),
                    max(values[2], 1e-8),
                    *values[3:],
                ]
            else:
                body.inertia = [1e-6, 1e-6, 1e-6]
        for index, collision in enumerate(link.findall("collision")):
            pos, quat = _origin(collision.find("origin"))
            geometry = collision.find("geometry")
            common = dict(
                pos=pos,
                quat=quat,
                friction=[friction[0], friction[1], 0.0001],
                condim=settings.condim,
                solimp=[*settings.hand_solimp, 0.5, 2.0],
                solref=list(settings.hand_solref),
                density=0.0 if body.explicitinertial else 1000.0,
            )
            name = f"hand_{link.get('name')}_{index}"
            if geometry.find("box") is not None:
                size = _floats(geometry.find("box").get("size"), "0 0 0") / 2
                body.add_geom(name=name, type=mujoco.mjtGeom.mjGEOM_BOX, size=size, **common)
            elif geometry.find("sphere") is not None:
                body.add_geom(
                    name=name,
                    type=mujoco.mjtGeom.mjGEOM_SPHERE,
                    size=[float(geometry.find("sphere").get("radius")), 0, 0],
                    **common,
                )
            elif geometry.find("cylinder") is not None:
                cylinder = geometry.find("cylinder")
                body.add_geom(
                    name=name,
                    type=mujoco.mjtGeom.mjGEOM_CYLINDER,
                    size=[float(cylinder.get("radius")), float(cylinder.get("length")) / 2, 0],
                    **common,
                )
            elif geometry.find("mesh") is not None:
                import trimesh

                mesh = trimesh.load(geometry.find("mesh").get("filename"), force="mesh")
                scale = _floats(geometry.find("mesh").get("scale"), "1 1 1")
                spec.add_mesh(
                    name=f"{name}_mesh",
                    uservert=(np.asarray(mesh.vertices) * scale).ravel().tolist(),
                )
                body.add_geom(
                    name=name, type=mujoco.mjtGeom.mjGEOM_MESH, meshname=f"{name}_mesh", **common
                )

    # ------------------------------------------------------------------ state

    def set_hand(self, palm_pose: np.ndarray, joints: np.ndarray, reset: bool) -> None:
        """Command the palm pose (mocap) and joint targets; `reset` also teleports the hand there."""
        root = palm_pose @ np.linalg.inv(self.palm_in_root)
        self.data.mocap_pos[0] = root[:3, 3]
        self.data.mocap_quat[0] = _quat(root[:3, :3])
        self.data.ctrl[self.actuators] = joints
        if reset:
            self.data.qpos[self.hand_free : self.hand_free + 3] = root[:3, 3]
            self.data.qpos[self.hand_free + 3 : self.hand_free + 7] = _quat(root[:3, :3])
            self.data.qpos[self.hand_qpos] = joints

    def reset(self) -> None:
        self.mujoco.mj_resetData(self.model, self.data)
        self.data.qpos[self.object_free : self.object_free + 3] = self.placement[:3, 3]
        self.data.qpos[self.object_free + 3 : self.object_free + 7] = _quat(self.placement[:3, :3])

    def object_pose(self) -> np.ndarray:
        return np.array(self.data.qpos[self.object_free : self.object_free + 7])

    def contacts(self, threshold: float = 0.002) -> tuple[np.ndarray, float]:
        """(L,) bool hand links touching the object, and the deepest hand-object penetration (m)."""
        touching = np.zeros(len(self.link_names), dtype=bool)
        deepest = 0.0
        for contact in self.data.contact[: self.data.ncon]:
            bodies = (self.model.geom_bodyid[contact.geom1], self.model.geom_bodyid[contact.geom2])
            if self.object_body not in bodies:
                continue
            other = bodies[1] if bodies[0] == self.object_body else bodies[0]
            if other not in self.hand_body_ids:
                continue
            deepest = max(deepest, -float(contact.dist))
            if contact.dist <= threshold:
                touching[self.hand_body_ids[other]] = True
        return touching, deepest

    def self_penetration(self) -> float:
        """The deepest contact between two of the hand's own bodies (m, 0 when none)."""
        deepest = 0.0
        for contact in self.data.contact[: self.data.ncon]:
            first = self.model.geom_bodyid[contact.geom1]
            second = self.model.geom_bodyid[contact.geom2]
            if first in self.hand_body_ids and second in self.hand_body_ids:
                deepest = max(deepest, -float(contact.dist))
        return deepest

    def step(self, count: int) -> None:
        for _ in range(count):
            self.mujoco.mj_step(self.model, self.data)


class MujocoSimulator:
    """The DexGraspBench protocol in MuJoCo, plus a floating-hand lift comparable with SAPIEN's."""

    name = "mujoco"
    protocols = ("dexgraspbench", "lift")

    def __init__(
        self,
        bench: BenchSettings = BenchSettings(),
        schedule: PhaseSchedule = PhaseSchedule(),  # noqa: B008 - frozen dataclass, immutable
        scene_layout: TableScene = TableScene(),  # noqa: B008 - frozen dataclass, immutable
        table_friction: float = 0.5,
    ) -> None:
        self.bench = bench
        self.schedule = schedule
        self.scene_layout = scene_layout
        self.table_friction = table_friction
        self._cache: tuple[tuple, _Model] | None = None

    def settings(self) -> dict[str, Any]:
        import mujoco

        return {
            "simulator": self.name,
            "engine": f"mujoco {mujoco.__version__}",
            "dexgraspbench": self.bench.__dict__,
            "lift_schedule": self.schedule.record(),
            "table_friction": self.table_friction,
        }

    def _model(
        self, hand, obj, gravity, table, timestep, friction, drive=None, mass=None
    ) -> _Model:
        key = (
            hand.name,
            str(hand.urdf_path),
            obj.name,
            id(obj),
            gravity,
            table,
            timestep,
            friction,
            drive,
            mass,
        )
        if self._cache is None or self._cache[0] != key:
            self._cache = (
                key,
                _Model(self, hand, obj, gravity, table, timestep, friction, drive, mass),
            )
        return self._cache[1]

    def run(
        self,
        protocol: str,
        hand: SimHand,
        obj: SimObject,
        keyframes: GraspKeyframes,
        arm: ArmPlan | None = None,
        record: bool = False,
    ) -> list[SimResult]:
        check_protocol(self, protocol)
        if arm is not None:
            from sdx.errors import UserError

            raise UserError(
                "the mujoco simulator plays the floating hand only; use --sim sapien for the arm, or `sdx admit --floating`"
            )
        reasons = keyframes.invalid_reasons(hand)
        if protocol == "dexgraspbench":
            drive = dexgraspbench_drive(hand.name)
            model = self._model(
                hand,
                obj,
                False,
                False,
                self.bench.timestep,
                self.bench.friction,
                drive,
                self.bench.object_mass,
            )
            settings = {
                "simulator": self.name,
                "protocol": protocol,
                "friction": list(self.bench.friction),
                "object_mass_kg": self.bench.object_mass,
                "joint_drive": {
                    "source": hand.name if hand.name in DEXGRASPBENCH_DRIVES else "shadow",
                    **drive.__dict__,
                },
                "timestep_s": self.bench.timestep,
                "control_hz": 1.0 / (self.bench.timestep * self.bench.physics_per_control),
                "phase_durations_s": {
                    "pregrasp_to_grasp": self.bench.interpolation_steps
                    * self.bench.physics_per_control
                    * self.bench.timestep,
                    "grasp_to_squeeze": self.bench.interpolation_steps
                    * self.bench.physics_per_control
                    * self.bench.timestep,
                    "force_per_direction": self.bench.force_checks
                    * self.bench.steps_per_check
                    * self.bench.timestep,
                },
                "on_arm": False,
                "hand": hand.name,
                "object": obj.name,
            }
        else:
            timestep = 1.0 / self.schedule.physics_hz
            friction = (hand.friction, self.bench.friction[1])
            model = self._model(hand, obj, True, True, timestep, friction)
            settings = {
                "simulator": self.name,
                "protocol": protocol,
                "friction": hand.friction,
                "table_friction": self.table_friction,
                "object_mass_kg": obj.mass,
                "timestep_s": timestep,
                "control_hz": self.schedule.control_hz,
                "phase_durations_s": self.schedule.durations(),
                "lift_height_m": self.schedule.lift_height,
                "lift_threshold_m": self.schedule.lift_threshold,
                "on_arm": False,
                "hand": hand.name,
                "object": obj.name,
            }
        results = []
        for b in range(len(keyframes)):
            if reasons[b]:
                results.append(
                    SimResult(b, protocol, False, reasons[b], settings=settings, simulated=False)
                )
                continue
            if protocol == "dexgraspbench":
                result = self._bench(model, keyframes, b)
            else:
                result = self._lift(model, keyframes, b, record)
            result.settings = settings
            results.append(result)
        return results

    def _bench(self, model: _Model, keyframes: GraspKeyframes, b: int) -> SimResult:
        bench = self.bench
        wrist = model.placement[None] @ keyframes.wrist[b]
        joints = keyframes.joints[b]
        fractions = np.arange(1, bench.interpolation_steps + 1) / bench.interpolation_steps
        max_rotation = np.deg2rad(bench.max_rotation_deg)
        displacements, rotations = [], []
        for d, direction in enumerate(SIX_DIRECTIONS):
            model.reset()
            model.set_hand(wrist[0], joints[0], reset=True)
            model.mujoco.mj_forward(model.model, model.data)
            if d == 0:
                _, depth = model.contacts()
                itself = model.self_penetration()
                if max(depth, itself) > bench.max_initial_penetration:
                    what = "the object" if depth >= itself else "the hand itself"
                    return SimResult(
                        b,
                        "dexgraspbench",
                        False,
                        f"dexgraspbench: pregrasp penetrates {what} by "
                        f"{1000 * max(depth, itself):.1f} mm > "
                        f"{1000 * bench.max_initial_penetration:.0f} mm",
                        measurements={
                            "initial_penetration_m": depth,
                            "initial_self_penetration_m": itself,
                        },
                    )
            initial = model.object_pose()
            for start, end in ((0, 1), (1, 2)):
                poses = interpolate_pose(wrist[start], wrist[end], fractions)
                for pose, fraction in zip(poses, fractions, strict=False):
                    model.set_hand(
                        pose, joints[start] + fraction * (joints[end] - joints[start]), reset=False
                    )
                    model.step(bench.physics_per_control)
            if d == 0:  # what closing alone did, before any external force
                closing_push, _ = pose_change(initial, model.object_pose())
                bodies_in_contact = float(model.contacts()[0].sum())
            model.data.xfrc_applied[model.object_body, :3] = (
                bench.force_per_mass * model.mass * direction
            )
            displacement = rotation = 0.0
            for _ in range(bench.force_checks):
                model.step(bench.steps_per_check)
                displacement, rotation = pose_change(initial, model.object_pose())
                if not (displacement < bench.max_displacement and rotation < max_rotation):
                    break
            model.data.xfrc_applied[:] = 0.0
            displacements.append(displacement)
            rotations.append(rotation)
            if not (displacement < bench.max_displacement and rotation < max_rotation):
                break  # DexGraspBench stops at the first failing direction
        padded = displacements + [0.0] * (6 - len(displacements))
        padded_rotations = rotations + [0.0] * (6 - len(rotations))
        protocol = DEXGRASPBENCH.__class__(
            **{
                **DEXGRASPBENCH.__dict__,
                "max_displacement": bench.max_displacement,
                "max_rotation": max_rotation,
            }
        )
        success, reason = disturbance_verdict(protocol, padded, padded_rotations, [True] * 6)
        return SimResult(
            b,
            "dexgraspbench",
            success,
            reason,
            measurements={
                "max_displacement_m": float(max(displacements)),
                "max_rotation_rad": float(max(rotations)),
                "directions_passed": float(len(displacements) - (0 if success else 1)),
                "closing_push_m": float(closing_push),
                "bodies_in_contact": bodies_in_contact,
            },
        )

    def _lift(self, model: _Model, keyframes: GraspKeyframes, b: int, record: bool) -> SimResult:
        schedule = self.schedule
        wrist = model.placement[None] @ keyframes.wrist[b]
        plan = lift_plan(schedule, wrist, keyframes.joints[b])
        model.reset()
        model.set_hand(wrist[0], keyframes.joints[b, 0], reset=True)
        model.mujoco.mj_forward(model.model, model.data)
        steps = len(plan.phase)
        heights = np.empty(steps + 1)
        heights[0] = model.object_pose()[2]
        poses = np.empty((steps, 7))
        contacts = np.zeros((steps, len(model.link_names)), dtype=bool)
        measured = np.empty((steps, model.hand.dof))
        for c in range(steps):
            model.set_hand(plan.wrist[c], plan.joints[c], reset=False)
            model.step(schedule.substeps)
            poses[c] = model.object_pose()
            heights[c + 1] = poses[c, 2]
            if record:
                contacts[c] = model.contacts()[0]
                measured[c] = model.data.qpos[model.hand_qpos]
        lifted, rise = lift_verdict(heights, plan.lift_start + 1, schedule.lift_threshold)
        reason = (
            ""
            if lifted
            else (
                f"object rose at most {100 * rise:.1f} cm after t_lift, not more than {100 * schedule.lift_threshold:.0f} cm"
            )
        )
        trajectory = None
        if record:
            trajectory = Trajectory(
                rate_hz=schedule.control_hz,
                phase_names=PHASES,
                phase=plan.phase,
                object_pose=poses,
                wrist_target=np.concatenate(
                    [
                        plan.wrist[:, :3, 3],
                        Rotation.from_matrix(plan.wrist[:, :3, :3]).as_quat(scalar_first=True),
                    ],
                    1,
                ),
                joint_target=plan.joints,
                joint_position=measured,
                contact_links=model.link_names,
                contacts=contacts,
            )
        return SimResult(
            b,
            "lift",
            lifted,
            reason,
            measurements={"max_rise_m": rise, "final_rise_m": float(heights[-1] - heights[0])},
            trajectory=trajectory,
        )
