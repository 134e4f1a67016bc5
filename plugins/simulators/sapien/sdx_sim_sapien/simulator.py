"""SAPIEN 3 (CPU PhysX, no render system) simulator for sdx: lift rollouts and disturbance tests.

Scenes are built with `sapien.Scene(systems=[PhysxCpuSystem()])` only: a default `sapien.Scene()`
also creates a render system, which asks for a Vulkan device and fails on a machine without one.
URDFs are composed without visual elements for the same reason.

Several candidates run side by side in one scene (`slots`, spaced `slot_spacing` apart, collision
groups keeping slots apart). Every chunk of `slots` candidates gets a freshly built scene: PhysX
keeps solver state across steps that a pose reset does not clear, so a reused scene gives results
that depend on what ran before (1e-4 to 1e-3 m in the final object height, measured). Fresh
scenes make a candidate's result depend only on its chunk, so runs are reproducible and the
same with any number of worker processes. The URDF is parsed once per simulator (parsing was
85 % of building a scene); building the articulations from the parsed builder is cheap.

`workers > 1` runs chunks in that many worker processes (spawned, each with its own SAPIEN).
The hand's link pairs listed in `SimHand.excluded_link_pairs` never collide (SAPIEN collision
group 2 bits, `sdx.simulation.collision`).
"""

from __future__ import annotations

import multiprocessing
import tempfile
from concurrent.futures import ProcessPoolExecutor
from dataclasses import asdict, dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np
from scipy.spatial import ConvexHull

from sdx.arm.model import UR5E_URDF
from sdx.arm.scene import TableScene
from sdx.simulation.collision import add_sapien_exclusion_bits, exclusion_bits
from sdx.simulation.phases import PHASES, PhaseSchedule, lift_plan
from sdx.simulation.protocol import check_protocol
from sdx.simulation.types import ArmPlan, GraspKeyframes, SimHand, SimObject, SimResult, Trajectory
from sdx.simulation.urdf import (
    VIRTUAL_JOINTS,
    arm_hand_urdf,
    floating_hand_urdf,
    virtual_joint_values,
)
from sdx.simulation.verdicts import (
    DISTURBANCE_PROTOCOLS,
    SIX_DIRECTIONS,
    DisturbanceProtocol,
    disturbance_verdict,
    lift_verdict,
    pose_change,
)

POSITION_ITERATIONS = {"lift": 32, "dexgraspnet": 32, "multidex": 8}
"""PhysX TGS position iterations per protocol. At PhysX's usual 8 a grasp's contacts are not
converged and grasps slip (docs/simulation.md, "Do the engines agree?"): at 32, Shadow BODex
grasps on the UR5e lift 11 of 14 instead of 1 of 14, SAPIEN's floating lift agrees with
MuJoCo's on 88.0 % of sdx's Allegro BODex grasps instead of 79.5 % (κ 0.76, was 0.59), and
DexGraspNet's gravity test passes 66.2 % of 80 BODex Shadow grasps instead of 1.2 %; a rollout
costs 2.5–3.5× as much. The MultiDex test keeps 8: its verdicts moved 93.8 → 96.2 % at 3× the
cost, and the bench's MultiDex table runs it on every candidate."""


@dataclass(frozen=True)
class DriveGains:
    """PD gains of the position drives (SAPIEN force-mode drives)."""

    virtual_stiffness: float = 1.0e4
    """Floating hand translation (N/m)."""
    virtual_damping: float = 4.0e2
    """Floating hand translation (N s/m)."""
    virtual_force: float = 200.0
    """Floating hand translation force limit (N)."""
    virtual_rotation_stiffness: float = 5.0e2
    """Floating hand rotation (N m/rad)."""
    virtual_rotation_damping: float = 2.0e1
    """Floating hand rotation (N m s/rad)."""
    virtual_torque: float = 50.0
    """Floating hand rotation torque limit (N m)."""
    arm_stiffness: float = 5.0e3
    """UR5e joints (N m/rad); the force limit is the URDF effort (150 / 28 N m)."""
    arm_damping: float = 3.0e2
    """UR5e joints (N m s/rad)."""
    finger_saturation_angle: float = 0.1
    """Hand revolute joints: stiffness = effort / this angle, so the drive reaches full effort 0.1 rad off target (rad)."""
    finger_saturation_distance: float = 0.01
    """Hand prismatic joints: stiffness = effort / this distance (m)."""
    finger_damping_time: float = 0.05
    """Hand joints: damping = stiffness x this time constant (s)."""


@dataclass
class _Slot:
    """One candidate's place in a scene."""

    offset: np.ndarray
    articulation: Any
    joints: list
    hand_index: np.ndarray
    """Index in `joints` of each sdx hand joint."""
    virtual_index: np.ndarray | None
    arm_index: np.ndarray | None
    body: Any
    """The object's rigid body."""
    object_id: int
    link_ids: dict[int, int]
    """Entity per-scene id -> index in the hand's link list."""


def _hull_volume(vertices: np.ndarray) -> float:
    try:
        return float(ConvexHull(vertices).volume)
    except Exception:  # flat part: contributes no mass
        return 0.0


class _Scene:
    """A SAPIEN scene holding `count` slots of (table?, object, hand or arm+hand)."""

    def __init__(
        self,
        sim: SapienSimulator,
        hand: SimHand,
        obj: SimObject,
        count: int,
        physics_hz: float,
        friction: float,
        table: bool,
        arm: ArmPlan | None,
        iterations: int,
    ) -> None:
        import sapien

        self.sim, self.hand, self.obj, self.table = sim, hand, obj, table
        self.scene = sapien.Scene(systems=[sapien.physx.PhysxCpuSystem()])
        self.scene.set_timestep(1.0 / physics_hz)
        hand_material = self.scene.create_physical_material(friction, friction, 0.0)
        object_material = self.scene.create_physical_material(friction, friction, 0.0)
        table_material = self.scene.create_physical_material(
            sim.table_friction, sim.table_friction, 0.0
        )

        builder = sim._articulation_builder(hand, arm)
        builder.set_scene(self.scene)
        hand_links = self._hand_link_names()
        self.link_names = tuple(hand_links)

        placement = sim.scene_layout.object_pose(obj)
        self.object_pose = placement
        parts_volume = sum(_hull_volume(p) for p in obj.convex_parts) or obj.volume
        density = obj.mass / max(parts_volume, 1e-9)

        # The hand's own link pairs that must not collide (its primitives overlap where links meet),
        # as SAPIEN group-2 bits from 1 up; bit 0 is the arm-and-palm block's (below).
        exclusion = exclusion_bits(hand.excluded_link_pairs, first_bit=1)
        self.slots: list[_Slot] = []
        if count > 32:
            raise ValueError("at most 32 slots per scene (one SAPIEN collision-group bit each)")
        for index in range(count):
            offset = np.array([index * sim.slot_spacing, 0.0, 0.0])
            self._last_table_shapes = self._add_table(offset, table_material) if table else []
            articulation = builder.build()
            articulation.set_name(f"slot{index}")
            for link in articulation.get_links():
                link.disable_gravity = (
                    True  # the arm or the virtual joints carry the hand, as a real arm would
                )
                for shape in link.get_collision_shapes():
                    shape.set_physical_material(hand_material)
                    shape.set_contact_offset(sim.hand_contact_offset)
            add_sapien_exclusion_bits(articulation.get_links(), exclusion)
            if arm is not None:
                # The arm's own links and the hand's palm are bolted together; collisions among them
                # (e.g. the palm box inside the wrist_3 housing) are a modelling artefact, and arm
                # self-collision is checked by IK. Shapes sharing a bit in SAPIEN group 2 never collide.
                rigid = set(self._rigid_hand_links()) | {
                    link.get_name()
                    for link in articulation.get_links()
                    if link.get_name().startswith("ur5e_")
                }
                add_sapien_exclusion_bits(articulation.get_links(), dict.fromkeys(rigid, 1))
            articulation.set_sleep_threshold(0.0)
            articulation.set_solver_position_iterations(iterations)
            # Loaded articulations sit at the world origin, inside slot 0: move each to its own slot.
            self.rest_root = (
                arm.base_pose
                if arm is not None
                else self._shifted(np.eye(4), np.array([0.0, 0.0, 1.0]))
            )
            articulation.set_root_pose(sapien.Pose(self._shifted(self.rest_root, offset)))
            joints = articulation.get_active_joints()
            names = [j.get_name() for j in joints]
            hand_index = np.array([names.index(n) for n in hand.joint_names])
            virtual_index = (
                np.array([names.index(n) for n in VIRTUAL_JOINTS]) if arm is None else None
            )
            arm_index = (
                np.array([i for i, n in enumerate(names) if n.startswith("ur5e_")])
                if arm is not None
                else None
            )
            self._set_drives(joints, hand_index, virtual_index, arm_index)

            entity = sapien.Entity()
            entity.set_name(f"slot{index}_object")
            body = sapien.physx.PhysxRigidDynamicComponent()
            for part in obj.convex_parts:
                shape = sapien.physx.PhysxCollisionShapeConvexMesh(
                    vertices=np.asarray(part, dtype=np.float32),
                    scale=np.ones(3, dtype=np.float32),
                    material=object_material,
                )
                shape.set_density(density)
                shape.set_contact_offset(sim.contact_offset)
                body.attach(shape)
            body.set_sleep_threshold(0.0)
            body.set_solver_position_iterations(iterations)
            entity.add_component(body)
            entity.set_pose(sapien.Pose(self._shifted(placement, offset)))
            self.scene.add_entity(entity)
            # Only shapes of the same slot collide (SAPIEN groups 0/1: A.g0 & B.g1), so an object
            # knocked away in one slot cannot fly into another.
            slot_shapes = [
                shape for link in articulation.get_links() for shape in link.get_collision_shapes()
            ]
            slot_shapes += list(body.get_collision_shapes()) + self._last_table_shapes
            for shape in slot_shapes:
                groups = shape.get_collision_groups()
                groups[0] = groups[1] = 1 << index
                shape.set_collision_groups(groups)
            link_ids = {
                link.entity.per_scene_id: hand_links.index(link.get_name())
                for link in articulation.get_links()
                if link.get_name() in hand_links
            }
            self.slots.append(
                _Slot(
                    offset,
                    articulation,
                    joints,
                    hand_index,
                    virtual_index,
                    arm_index,
                    body,
                    entity.per_scene_id,
                    link_ids,
                )
            )

    def _hand_link_names(self) -> list[str]:
        import xml.etree.ElementTree as ElementTree

        root = ElementTree.parse(self.hand.urdf_path).getroot()
        return [link.get("name") for link in root.findall("link")]

    def _rigid_hand_links(self) -> list[str]:
        """The hand's root and every link joined to it by fixed joints only (the palm block)."""
        import xml.etree.ElementTree as ElementTree

        root = ElementTree.parse(self.hand.urdf_path).getroot()
        children = {j.find("child").get("link") for j in root.findall("joint")}
        rigid = [
            link.get("name") for link in root.findall("link") if link.get("name") not in children
        ]
        grown = True
        while grown:
            grown = False
            for joint in root.findall("joint"):
                child = joint.find("child").get("link")
                if (
                    joint.get("type") == "fixed"
                    and joint.find("parent").get("link") in rigid
                    and child not in rigid
                ):
                    rigid.append(child)
                    grown = True
        return rigid

    def _add_table(self, offset: np.ndarray, material: Any) -> list:
        import sapien

        layout = self.sim.scene_layout
        entity = sapien.Entity()
        body = sapien.physx.PhysxRigidStaticComponent()
        body.attach(
            sapien.physx.PhysxCollisionShapeBox(
                half_size=np.array(layout.table_size, dtype=np.float32) / 2, material=material
            )
        )
        entity.add_component(body)
        entity.set_pose(sapien.Pose(self._shifted(layout.table_pose(), offset)))
        self.scene.add_entity(entity)
        return list(body.get_collision_shapes())

    @staticmethod
    def _shifted(pose: np.ndarray, offset: np.ndarray) -> np.ndarray:
        shifted = np.array(pose, dtype=float)
        shifted[:3, 3] += offset
        return shifted

    def _set_drives(self, joints, hand_index, virtual_index, arm_index) -> None:
        gains = self.sim.gains
        for k, i in enumerate(hand_index):
            joint = joints[i]
            saturation = (
                gains.finger_saturation_distance
                if joint.get_type() == "prismatic"
                else gains.finger_saturation_angle
            )
            stiffness = float(self.hand.effort[k]) / saturation
            joint.set_drive_properties(
                stiffness,
                stiffness * gains.finger_damping_time,
                float(self.hand.effort[k]),
                "force",
            )
        if virtual_index is not None:
            for k, i in enumerate(virtual_index):
                if k < 3:
                    joints[i].set_drive_properties(
                        gains.virtual_stiffness, gains.virtual_damping, gains.virtual_force, "force"
                    )
                else:
                    joints[i].set_drive_properties(
                        gains.virtual_rotation_stiffness,
                        gains.virtual_rotation_damping,
                        gains.virtual_torque,
                        "force",
                    )
        if arm_index is not None:
            efforts = (150.0, 150.0, 150.0, 28.0, 28.0, 28.0)
            for k, i in enumerate(arm_index):
                joints[i].set_drive_properties(
                    gains.arm_stiffness, gains.arm_damping, efforts[k], "force"
                )

    # ------------------------------------------------------------------ state

    def object_poses(self) -> np.ndarray:
        """(slots, 7) object poses relative to each slot's origin (xyz, wxyz)."""
        poses = np.empty((len(self.slots), 7))
        for i, slot in enumerate(self.slots):
            pose = slot.body.get_entity_pose()
            poses[i, :3] = np.asarray(pose.p) - slot.offset
            poses[i, 3:] = pose.q
        return poses

    def contacts(self, threshold: float = 0.002) -> np.ndarray:
        """(slots, L) bool: which hand links touch the object (a contact point within `threshold` m)."""
        touching = np.zeros((len(self.slots), len(self.link_names)), dtype=bool)
        owners = {}
        for s, slot in enumerate(self.slots):
            owners[slot.object_id] = (s, -1)
            for entity_id, link in slot.link_ids.items():
                owners[entity_id] = (s, link)
        for contact in self.scene.get_contacts():
            first, second = (owners.get(body.entity.per_scene_id) for body in contact.bodies)
            if first is None or second is None or first[0] != second[0]:
                continue
            if (first[1] == -1) == (second[1] == -1):
                continue
            if min(point.separation for point in contact.points) > threshold:
                continue
            link = second[1] if first[1] == -1 else first[1]
            touching[first[0], link] = True
        return touching

    def reset(self, slot: _Slot, q: np.ndarray, root_pose: np.ndarray | None) -> None:
        import sapien

        if root_pose is not None:
            slot.articulation.set_root_pose(sapien.Pose(self._shifted(root_pose, slot.offset)))
        slot.articulation.set_qpos(q)
        slot.articulation.set_qvel(np.zeros_like(q))
        for joint, value in zip(slot.joints, q, strict=False):
            joint.set_drive_target(float(value))
        slot.body.set_entity_pose(sapien.Pose(self._shifted(self.object_pose, slot.offset)))
        slot.body.set_linear_velocity(np.zeros(3))
        slot.body.set_angular_velocity(np.zeros(3))

    def park(self, slot: _Slot) -> None:
        """Move an unused slot's object (and a floating hand) out of the way, gravity off."""
        import sapien

        if slot.virtual_index is not None:
            slot.articulation.set_root_pose(
                sapien.Pose(self._shifted(self.rest_root, slot.offset + np.array([0.0, 20.0, 0.0])))
            )
        slot.body.set_entity_pose(
            sapien.Pose(self._shifted(self.object_pose, slot.offset + np.array([0.0, 50.0, 0.0])))
        )
        slot.body.disable_gravity = True
        slot.body.set_linear_velocity(np.zeros(3))
        slot.body.set_angular_velocity(np.zeros(3))


class SapienSimulator:
    """sdx's primary simulator: SAPIEN 3 on the CPU PhysX system, headless."""

    name = "sapien"
    protocols = ("lift", "multidex", "dexgraspnet")

    def __init__(
        self,
        schedule: PhaseSchedule = PhaseSchedule(),  # noqa: B008 - frozen dataclass, immutable
        slots: int = 8,
        slot_spacing: float = 3.0,
        table_friction: float = 0.5,
        solver_position_iterations: int | None = None,
        contact_offset: float = 0.004,
        hand_contact_offset: float = 0.001,
        workers: int = 1,
        scene_layout: TableScene = TableScene(),  # noqa: B008 - frozen dataclass, immutable
        gains: DriveGains = DriveGains(),  # noqa: B008 - frozen dataclass, immutable
    ) -> None:
        """`slots`: candidates per scene (at most 32); `slot_spacing` (m) between them.
        `solver_position_iterations`: PhysX TGS position iterations of every articulation and
        object (None: `POSITION_ITERATIONS` per protocol). `contact_offset` (m): the object's contact offset; `hand_contact_offset` (m): every
        hand and arm shape's (see below). `workers`: processes that run chunks in parallel."""
        self.schedule = schedule
        self.slots = int(slots)
        if not 1 <= self.slots <= 32:
            raise ValueError("slots must be 1..32 (one SAPIEN collision-group bit each)")
        self.slot_spacing = float(slot_spacing)
        self.table_friction = float(table_friction)
        self.solver_position_iterations = (
            None if solver_position_iterations is None else int(solver_position_iterations)
        )
        # PhysX makes a contact pair when two shapes are closer than the sum of their contact
        # offsets (its default is 2 cm per shape). Object 4 mm + hand 1 mm: hand-object contacts start
        # 5 mm out, ahead of the <= 1 mm/step finger motions at 240 Hz. The hand's own offset is kept
        # small because its fingers lie side by side within 8 mm: at 4 mm per hand shape those
        # finger-finger pairs cost more than the grasp (XHand: 4.0 -> 8.6 rollouts/s CPU at 1 mm).
        self.contact_offset = float(contact_offset)
        self.hand_contact_offset = float(hand_contact_offset)
        self.workers = max(1, int(workers))
        self.scene_layout = scene_layout
        self.gains = gains
        self._work = tempfile.TemporaryDirectory(prefix="sdx_sapien_")
        self.work_dir = self._work.name
        self._builders: dict[tuple, Any] = {}
        self._pool: ProcessPoolExecutor | None = None

    def options(self) -> dict[str, Any]:
        """The constructor arguments, to build an identical simulator (in a worker process)."""
        return {
            "schedule": self.schedule,
            "slots": self.slots,
            "slot_spacing": self.slot_spacing,
            "table_friction": self.table_friction,
            "solver_position_iterations": self.solver_position_iterations,
            "contact_offset": self.contact_offset,
            "hand_contact_offset": self.hand_contact_offset,
            "scene_layout": self.scene_layout,
            "gains": self.gains,
        }

    def settings(self) -> dict[str, Any]:
        import sapien

        return {
            "simulator": self.name,
            "engine": f"sapien {sapien.__version__} (PhysX CPU, no render system)",
            "schedule": self.schedule.record(),
            "table_friction": self.table_friction,
            "friction_combine": "average (PhysX default)",
            "solver_position_iterations": {p: self.iterations(p) for p in self.protocols},
            "contact_offset_m": self.contact_offset,
            "hand_contact_offset_m": self.hand_contact_offset,
            "slots_per_scene": self.slots,
            "workers": self.workers,
            "scene_per_chunk": True,
            "hand_self_collision": "pairs allowed by the hand (SimHand.excluded_link_pairs filtered)",
            "drive_gains": asdict(self.gains),
        }

    def close(self) -> None:
        """Stop the worker processes, if any."""
        if self._pool is not None:
            self._pool.shutdown(cancel_futures=True)
            self._pool = None

    def __del__(self) -> None:
        try:
            self.close()
        except Exception:  # interpreter shutdown: the pool's own exit hook stops the workers
            pass

    # ------------------------------------------------------------------ API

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
        reasons = keyframes.invalid_reasons(hand)
        if arm is not None:
            if protocol != "lift":
                raise ValueError(
                    "only the lift protocol runs on the arm; disturbance tests use the floating hand"
                )
            reasons = [
                r
                or (
                    ""
                    if arm.ik_valid[b]
                    else f"not simulated on the arm: {arm.reason[b] or 'IK failed'}"
                )
                for b, r in enumerate(reasons)
            ]
        disturbance = DISTURBANCE_PROTOCOLS.get(protocol)
        schedule = (
            self.schedule
            if disturbance is None
            else replace(
                self.schedule,
                physics_hz=disturbance.physics_hz,
                control_hz=min(self.schedule.control_hz, disturbance.physics_hz),
            )
        )
        friction = (
            hand.friction
            if disturbance is None or disturbance.friction is None
            else disturbance.friction
        )
        settings = self._result_settings(protocol, hand, obj, schedule, friction, arm is not None)

        results: dict[int, SimResult] = {
            b: SimResult(b, protocol, False, reason, settings=settings, simulated=False)
            for b, reason in enumerate(reasons)
            if reason
        }
        todo = [b for b, reason in enumerate(reasons) if not reason]
        chunks = [todo[start : start + self.slots] for start in range(0, len(todo), self.slots)]
        if self.workers > 1 and len(chunks) > 1:
            pool = self._worker_pool()
            futures = [
                pool.submit(
                    _run_chunk,
                    self.options(),
                    protocol,
                    hand,
                    obj,
                    keyframes.select(chunk),
                    None if arm is None else arm.select(chunk),
                    record,
                )
                for chunk in chunks
            ]
            outcomes = [future.result() for future in futures]
        else:
            outcomes = [
                self._run_chunk(protocol, hand, obj, keyframes, chunk, arm, record)
                for chunk in chunks
            ]
        for chunk, outcome in zip(chunks, outcomes, strict=True):
            for b, result in zip(chunk, outcome, strict=True):
                result.candidate = b
                result.settings = settings
                results[b] = result
        return [results[b] for b in range(len(keyframes))]

    # ------------------------------------------------------------------ internals

    def _run_chunk(
        self,
        protocol: str,
        hand: SimHand,
        obj: SimObject,
        keyframes: GraspKeyframes,
        chunk: list[int],
        arm: ArmPlan | None,
        record: bool,
    ) -> list[SimResult]:
        """Simulate candidates `chunk` (indices into keyframes) in a freshly built scene."""
        disturbance = DISTURBANCE_PROTOCOLS.get(protocol)
        schedule = (
            self.schedule
            if disturbance is None
            else replace(
                self.schedule,
                physics_hz=disturbance.physics_hz,
                control_hz=min(self.schedule.control_hz, disturbance.physics_hz),
            )
        )
        friction = (
            hand.friction
            if disturbance is None or disturbance.friction is None
            else disturbance.friction
        )
        scene = _Scene(
            self,
            hand,
            obj,
            len(chunk),
            schedule.physics_hz,
            friction,
            disturbance is None,
            arm,
            self.iterations(protocol),
        )
        if disturbance is None:
            return self._lift(scene, schedule, keyframes, chunk, arm, record)
        return self._disturb(scene, schedule, disturbance, keyframes, chunk)

    def iterations(self, protocol: str) -> int:
        """PhysX position iterations of `protocol`'s scenes."""
        if self.solver_position_iterations is not None:
            return self.solver_position_iterations
        return POSITION_ITERATIONS[protocol]

    def _worker_pool(self) -> ProcessPoolExecutor:
        if self._pool is None:
            # spawn, not fork: a forked PhysX (and torch) state is not safe to use in the child.
            self._pool = ProcessPoolExecutor(
                self.workers,
                mp_context=multiprocessing.get_context("spawn"),
                initializer=_init_worker,
            )
        return self._pool

    def _articulation_builder(self, hand: SimHand, arm: ArmPlan | None) -> Any:
        """The parsed SAPIEN articulation builder of the floating hand or the arm with the hand."""
        key = (
            hand.name,
            str(hand.urdf_path),
            None if arm is None else arm.tool_from_palm.tobytes(),
        )
        if key not in self._builders:
            import sapien

            if arm is not None:
                urdf_text = arm_hand_urdf(hand, UR5E_URDF, arm.tool_from_palm)
            else:
                urdf_text = floating_hand_urdf(hand)
            urdf_path = (
                Path(self.work_dir)
                / f"{hand.name}_{'arm' if arm is not None else 'floating'}_{len(self._builders)}.urdf"
            )
            urdf_path.write_text(urdf_text)
            loader = sapien.Scene(systems=[sapien.physx.PhysxCpuSystem()]).create_urdf_loader()
            loader.fix_root_link = True
            builders, actors, _ = loader.parse(str(urdf_path))
            if len(builders) != 1 or actors:
                raise ValueError(
                    f"{urdf_path}: expected one articulation, got {len(builders)} and {len(actors)} actors"
                )
            self._builders[key] = builders[0]
        return self._builders[key]

    def _result_settings(self, protocol, hand, obj, schedule, friction, on_arm) -> dict[str, Any]:
        return {
            "simulator": self.name,
            "protocol": protocol,
            "friction": friction,
            "table_friction": self.table_friction if protocol == "lift" else None,
            "object_mass_kg": obj.mass,
            "timestep_s": 1.0 / schedule.physics_hz,
            "control_hz": schedule.control_hz,
            "phase_durations_s": schedule.durations(),
            "lift_height_m": schedule.lift_height,
            "lift_threshold_m": schedule.lift_threshold,
            "solver_position_iterations": self.iterations(protocol),
            "on_arm": on_arm,
            "hand": hand.name,
            "object": obj.name,
        }

    def _initial_q(
        self,
        scene: _Scene,
        slot: _Slot,
        root: np.ndarray | None,
        wrist: np.ndarray,
        joints: np.ndarray,
        arm_q: np.ndarray | None,
    ) -> np.ndarray:
        q = np.zeros(len(slot.joints))
        q[slot.hand_index] = joints
        if slot.virtual_index is not None:
            q[slot.virtual_index] = virtual_joint_values(root, wrist[None])[0]
        if slot.arm_index is not None:
            q[slot.arm_index] = arm_q
        return q

    def _lift(
        self,
        scene: _Scene,
        schedule: PhaseSchedule,
        keyframes: GraspKeyframes,
        chunk: list[int],
        arm: ArmPlan | None,
        record: bool,
    ) -> list[SimResult]:
        plans, virtual_targets = [], []
        for s, slot in enumerate(scene.slots):
            if s >= len(chunk):
                scene.park(slot)
                continue
            b = chunk[s]
            slot.body.disable_gravity = False
            wrist_world = scene.object_pose[None] @ keyframes.wrist[b]
            arm_path = None if arm is None else arm.joint_path[b]
            plan = lift_plan(
                schedule,
                wrist_world,
                keyframes.joints[b],
                arm_path,
                None if arm is None else arm.keyframe_waypoint,
            )
            root = wrist_world[1] if arm is None else None
            q0 = self._initial_q(
                scene,
                slot,
                root,
                wrist_world[0],
                keyframes.joints[b, 0],
                None if arm_path is None else arm_path[0],
            )
            scene.reset(slot, q0, root if arm is None else arm.base_pose)
            plans.append(plan)
            virtual_targets.append(
                None if arm is not None else virtual_joint_values(root, plan.wrist)
            )
        steps = len(plans[0].phase)
        active = scene.slots[: len(chunk)]
        heights = np.empty((steps + 1, len(chunk)))
        heights[0] = scene.object_poses()[: len(chunk), 2]
        poses = np.empty((steps, len(chunk), 7)) if record else None
        contacts = (
            np.empty((steps, len(chunk), len(scene.link_names)), dtype=bool) if record else None
        )
        measured = np.empty((steps, len(chunk), scene.hand.dof)) if record else None
        for c in range(steps):
            for s, slot in enumerate(active):
                plan = plans[s]
                for k, i in enumerate(slot.hand_index):
                    slot.joints[i].set_drive_target(float(plan.joints[c, k]))
                if slot.virtual_index is not None:
                    for k, i in enumerate(slot.virtual_index):
                        slot.joints[i].set_drive_target(float(virtual_targets[s][c, k]))
                if slot.arm_index is not None:
                    for k, i in enumerate(slot.arm_index):
                        slot.joints[i].set_drive_target(float(plan.arm_joints[c, k]))
            for _ in range(schedule.substeps):
                scene.scene.step()
            object_poses = scene.object_poses()[: len(chunk)]
            heights[c + 1] = object_poses[:, 2]
            if record:
                poses[c] = object_poses
                contacts[c] = scene.contacts()[: len(chunk)]
                for s, slot in enumerate(active):
                    measured[c, s] = slot.articulation.get_qpos()[slot.hand_index]

        results = []
        for s, b in enumerate(chunk):
            plan = plans[s]
            lifted, rise = lift_verdict(heights[:, s], plan.lift_start + 1, schedule.lift_threshold)
            final_rise = float(heights[-1, s] - heights[0, s])
            reason = (
                ""
                if lifted
                else (
                    f"object rose at most {100 * rise:.1f} cm after t_lift, not more than {100 * schedule.lift_threshold:.0f} cm"
                )
            )
            trajectory = None
            if record:
                wrist_target = np.concatenate([plan.wrist[:, :3, 3], _quaternions(plan.wrist)], 1)
                trajectory = Trajectory(
                    rate_hz=schedule.control_hz,
                    phase_names=PHASES,
                    phase=plan.phase,
                    object_pose=poses[:, s],
                    wrist_target=wrist_target,
                    joint_target=plan.joints,
                    joint_position=measured[:, s],
                    contact_links=scene.link_names,
                    contacts=contacts[:, s],
                    arm_joint_target=plan.arm_joints,
                )
            results.append(
                SimResult(
                    b,
                    "lift",
                    lifted,
                    reason,
                    measurements={"max_rise_m": rise, "final_rise_m": final_rise},
                    trajectory=trajectory,
                )
            )
        return results

    def _disturb(
        self,
        scene: _Scene,
        schedule: PhaseSchedule,
        protocol: DisturbanceProtocol,
        keyframes: GraspKeyframes,
        chunk: list[int],
    ) -> list[SimResult]:
        plans, targets = [], []
        active = scene.slots[: len(chunk)]
        for s, slot in enumerate(scene.slots):
            if s >= len(chunk):
                scene.park(slot)
                continue
            b = chunk[s]
            slot.body.disable_gravity = True  # the disturbance replaces gravity
            wrist_world = scene.object_pose[None] @ keyframes.wrist[b]
            plan = lift_plan(schedule, wrist_world, keyframes.joints[b])
            root = wrist_world[1]
            scene.reset(
                slot,
                self._initial_q(scene, slot, root, wrist_world[0], keyframes.joints[b, 0], None),
                root,
            )
            plans.append(plan)
            targets.append(virtual_joint_values(root, plan.wrist))
        initial = scene.object_poses()[: len(chunk)]

        def drive(c: int) -> None:
            for s, slot in enumerate(active):
                for k, i in enumerate(slot.hand_index):
                    slot.joints[i].set_drive_target(float(plans[s].joints[c, k]))
                for k, i in enumerate(slot.virtual_index):
                    slot.joints[i].set_drive_target(float(targets[s][c, k]))

        grasp_steps = plans[0].lift_start  # approach, close, squeeze
        for c in range(grasp_steps):
            drive(c)
            for _ in range(schedule.substeps):
                scene.scene.step()
        state = scene.scene.physx_system.pack()
        steps = max(1, round(protocol.duration_s * schedule.physics_hz))
        displacement = np.zeros((len(chunk), 6))
        rotation = np.zeros((len(chunk), 6))
        touching = np.zeros((len(chunk), 6), dtype=bool)
        for d, direction in enumerate(SIX_DIRECTIONS):
            scene.scene.physx_system.unpack(state)
            drive(grasp_steps - 1)
            force = direction * protocol.acceleration * scene.obj.mass
            for _ in range(steps):
                for slot in active:
                    slot.body.add_force_torque(force, np.zeros(3))
                scene.scene.step()
            final = scene.object_poses()[: len(chunk)]
            in_contact = scene.contacts()[: len(chunk)].any(1)
            for s in range(len(chunk)):
                displacement[s, d], rotation[s, d] = pose_change(initial[s], final[s])
                touching[s, d] = in_contact[s]
        results = []
        for s, b in enumerate(chunk):
            success, reason = disturbance_verdict(
                protocol, list(displacement[s]), list(rotation[s]), list(touching[s])
            )
            results.append(
                SimResult(
                    b,
                    protocol.name,
                    success,
                    reason,
                    measurements={
                        "max_displacement_m": float(displacement[s].max()),
                        "max_rotation_rad": float(rotation[s].max()),
                        "contact_in_all_directions": float(touching[s].all()),
                    },
                )
            )
        return results


def _quaternions(poses: np.ndarray) -> np.ndarray:
    from scipy.spatial.transform import Rotation

    return Rotation.from_matrix(poses[:, :3, :3]).as_quat(scalar_first=True)


_WORKER: dict[str, Any] = {}
"""Per worker process: the simulator it reuses (keyed by its options), so each worker parses a URDF once."""


def _init_worker() -> None:
    import torch

    torch.set_num_threads(1)  # one core per worker process


def _run_chunk(
    options: dict[str, Any],
    protocol: str,
    hand: SimHand,
    obj: SimObject,
    keyframes: GraspKeyframes,
    arm: ArmPlan | None,
    record: bool,
) -> list[SimResult]:
    """Worker side of `SapienSimulator.run`: every candidate of `keyframes` as one chunk."""
    key = repr(sorted(options.items()))
    if _WORKER.get("key") != key:
        _WORKER.update(key=key, simulator=SapienSimulator(**options))
    return _WORKER["simulator"]._run_chunk(
        protocol, hand, obj, keyframes, list(range(len(keyframes))), arm, record
    )
