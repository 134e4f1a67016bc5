"""The admission gate: which grasps a real arm-hand system can execute, A = A_coll ∧ A_FC ∧ A_IK ∧ A_lift.

Per candidate of a `GraspBatch` (docs/design.md §1, §4), in order, each stage only on the survivors
of the stages before it:

| stage | passes when | records |
|---|---|---|
| a_coll | at the grasp keyframe: hand/object penetration ≤ `max_penetration` (2 mm), the hand below the table ≤ `max_table_penetration` (1 mm), self-penetration ≤ `max_self_penetration` (1 mm) | a_coll, a_coll_penetration_mm, a_coll_table_mm, a_coll_self_mm |
| a_fc | force closure, Q_FC > 0 (`fc_success` of the metrics) | a_fc |
| a_ik | the UR5e reaches pregrasp → grasp → squeeze → lift (`sdx.arm.check_reach`); along that path the hand's depth below the table and into the arm is recorded (open up to the grasp pose, squeezed from it on) and, with `gate_hand_path`, must stay ≤ 1 mm | a_ik, ik_reason, ik_hand_table_mm, ik_hand_arm_mm |
| a_lift | y = 1[max_{t ≥ t_lift}(z_t − z_0) > 0.1 m] in a simulated lift on the arm | a_lift, lift_reason, lift_dz_max |

and `admitted` (all four), `failed_stage` (the first failing gate, "" when admitted) and
`admission_reason` (why that gate failed). A stage that did not run says so in its reason
("skipped: failed a_fc"). Penetration and force closure come from `batch.records` when the
metrics stage wrote them (`penetration_mm`, `fc_success`); otherwise they are computed here
(hand surface samples into `obj.sdf`; `sdx.metrics.evaluate` for Q_FC). Friction, mass, timestep
and phase durations of the simulation go to `batch.meta["admission"]`.

    >>> from sdx.admission import AdmissionConfig, admit_batch
    >>> admit_batch(hand, obj, batch, load_simulator("sapien"))
    >>> batch.records["admitted"].mean(), batch.records["failed_stage"][:3]

`admit_run` runs the gate over every result of a run folder (`sdx admit`) and writes
`funnel.json`: grounded (FC-valid) → IK-valid → lift-admitted, as counts and as rates among the
grounded candidates, the way the SynManDex paper reports its funnel.
"""

from __future__ import annotations

import json
import time
from collections.abc import Callable, Mapping
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any, TextIO

import numpy as np
import torch

from sdx.arm import ReachConfig, TableScene, check_reach, lift_keyframe, load_ur5e
from sdx.arm.scene import hand_mount
from sdx.errors import UserError
from sdx.grasp import GraspBatch
from sdx.metrics.contacts import CONTACT_THRESHOLD
from sdx.objects.support import resting_pose_of
from sdx.simulation import MASS_CAP, ArmPlan, GraspKeyframes, SimHand, SimObject

GATES = ("a_coll", "a_fc", "a_ik", "a_lift")
"""The gates in the order they run; `failed_stage` names one of them."""

ADMISSION_RECORDS = (
    *GATES,
    "a_coll_penetration_mm",
    "a_coll_table_mm",
    "a_coll_self_mm",
    "ik_reason",
    "ik_hand_table_mm",
    "ik_hand_arm_mm",
    "ik_position_error_mm",
    "ik_orientation_error_rad",
    "lift_reason",
    "lift_dz_max",
    "admitted",
    "failed_stage",
    "admission_reason",
)
"""Every record `admit_batch` writes."""


@dataclass(frozen=True)
class AdmissionConfig:
    """Settings of the admission gate. Lengths in m."""

    max_penetration: float = CONTACT_THRESHOLD
    """A_coll: deepest hand/object interpenetration allowed at the grasp keyframe (m). 2 mm, the
    contact band of docs/design.md §4: a point up to 2 mm inside counts as touching, deeper is collision."""
    max_table_penetration: float = 0.001
    """A_coll: deepest point of the hand's collision shapes below the table (the object's support
    plane) allowed at the grasp keyframe (m)."""
    max_self_penetration: float = 0.001
    """A_coll: deepest penetration of one link into a non-adjacent link allowed at the grasp
    keyframe (m; `Hand.self_penetration`)."""
    reach: ReachConfig = field(default_factory=ReachConfig)
    """A_IK settings (5 mm / 0.05 rad, 4 waypoints per segment, 5 mm arm clearance)."""
    scene: TableScene = field(default_factory=TableScene)
    """Table, arm base and object placement, shared by IK and the simulator (lift height 0.2 m)."""
    on_arm: bool = True
    """Simulate the lift with the hand on the UR5e along the IK joint path; False: the floating hand
    follows the same palm path (for simulators without the arm, e.g. mujoco)."""
    gate_hand_path: bool = False
    """A_IK also refuses a path along which the hand goes more than `max_table_penetration` below
    the table or `max_self_penetration` into the arm (`ik_hand_table_mm`, `ik_hand_arm_mm` are
    recorded either way). Off by default: on the quick XHand bench 53 of 176 IK-valid candidates
    arrive at the grasp pose with their open (pregrasp) fingers below the table, a defect of the
    methods' pregrasp poses to fix before the gate counts it (docs/simulation.md)."""
    ik_seed: int = 0
    """Seed of the IK restarts (random seeds inside the joint limits)."""
    convex_threshold: float = 0.05
    """CoACD concavity threshold of the object's convex parts for simulation (CoACD's default)."""
    record_trajectories: bool = False
    """Keep the simulated trajectories in `batch.meta` (large; for inspection only)."""

    def record(self) -> dict[str, Any]:
        """The config as JSON-able values, as stored with every admitted batch."""
        return json.loads(json.dumps(asdict(self), default=str))


def _finite_reasons(batch: GraspBatch) -> list[str]:
    """Per candidate "" or why its keyframes are not finite."""
    arrays = [batch.pregrasp_joints, batch.grasp_joints, batch.squeeze_joints]
    joints_ok = torch.stack([torch.isfinite(a).all(-1) for a in arrays]).all(0)
    wrist_ok = torch.isfinite(batch.grasp_wrist).flatten(1).all(1) & torch.isfinite(
        batch.pregrasp_wrist
    ).flatten(1).all(1)
    return [
        ""
        if j and w
        else (
            "candidate has non-finite joint values (NaN or inf)"
            if not j
            else "candidate has a non-finite wrist pose (NaN or inf)"
        )
        for j, w in zip(joints_ok.tolist(), wrist_ok.tolist(), strict=True)
    ]


def _table_and_self_mm(
    hand, obj, batch: GraspBatch, rows: np.ndarray, chunk: int = 64
) -> tuple[np.ndarray, np.ndarray]:
    """(len(rows),) twice: the hand's deepest point below the object's support plane (NaN for an
    object without one) and its deepest self-penetration, at the grasp keyframe (mm)."""
    from sdx.objects.support import depth_below, support_plane_of

    plane = support_plane_of(obj)
    table, own = [], []
    with torch.no_grad():
        for start in range(0, len(rows), chunk):
            index = torch.as_tensor(rows[start : start + chunk])
            state = hand.forward_kinematics(
                batch.grasp_joints[index].to(hand.dtype), batch.grasp_wrist[index].to(hand.dtype)
            )
            below = torch.full((len(index),), float("nan"), dtype=torch.float64)
            if plane is not None:
                below = depth_below(hand, state, plane).double()
            table.append(below.numpy())
            own.append(hand.self_penetration(state).double().numpy())
    if not table:
        return np.zeros(0), np.zeros(0)
    return 1000.0 * np.concatenate(table), 1000.0 * np.concatenate(own)


def _hand_along_path(
    hand,
    arm,
    scene: TableScene,
    tool_from_palm: np.ndarray,
    joint_path: torch.Tensor,
    grasp_waypoint: int,
    open_joints: torch.Tensor,
    closed_joints: torch.Tensor,
    chunk: int = 16,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The hand along its arm path (B, W, dof): at every waypoint, with the joints the simulator
    holds there (`open_joints` (B, dof) up to the grasp pose, `closed_joints` from it on; both
    at the grasp pose), the deepest point of its collision shapes below the table and the deepest
    overlap of its collision spheres with the arm's, the wrist link that carries it left out.

    Returns per candidate: table depth (m), the waypoint of it, arm overlap (m), the waypoint of it.
    Candidates are measured `chunk` at a time (the sphere-pair table is chunk x S x K x K_arm).
    """
    from sdx.objects.support import SupportPlane, depth_below

    batch, width, dof = joint_path.shape
    dtype = hand.dtype
    base = torch.as_tensor(scene.arm_base_pose(), dtype=arm.dtype)
    mount = torch.as_tensor(tool_from_palm, dtype=arm.dtype)
    table = SupportPlane(np.array([0.0, 0.0, 1.0]), float(scene.table_top))
    carrier = arm.sphere_link_index == arm.links.index("ur5e_wrist_3_link")
    arm_radii = arm.sphere_radii[~carrier].to(dtype)
    # The grasp waypoint twice: arriving open, then closed.
    steps = list(range(grasp_waypoint + 1)) + list(range(grasp_waypoint, width))
    closed = torch.tensor([i > grasp_waypoint for i in range(len(steps))])
    below, overlap = [], []
    for start in range(0, batch, chunk):
        q = joint_path[start : start + chunk, steps].to(arm.dtype)  # (b, S, dof)
        flat_q = q.reshape(-1, dof)
        palm = base @ arm.forward_kinematics(flat_q) @ mount
        joints = torch.where(
            closed[None, :, None],
            closed_joints[start : start + chunk, None],
            open_joints[start : start + chunk, None],
        )
        state = hand.forward_kinematics(joints.reshape(-1, hand.dof).to(dtype), palm.to(dtype))
        below.append(depth_below(hand, state, table).reshape(len(q), -1))
        arm_centres = arm.sphere_world(flat_q, base)[:, ~carrier].to(dtype)
        gap = torch.cdist(state.sphere_centers, arm_centres)
        depth = hand.sphere_radii[None, :, None] + arm_radii[None, None, :] - gap
        overlap.append(depth.amax((-1, -2)).clamp(min=0).reshape(len(q), -1))
    below, overlap = torch.cat(below), torch.cat(overlap)
    where = torch.tensor(steps)
    table_depth, table_at = below.max(-1)
    arm_depth, arm_at = overlap.max(-1)
    return (
        table_depth.double().numpy(),
        where[table_at].numpy(),
        arm_depth.double().numpy(),
        where[arm_at].numpy(),
    )


def _hand_into_object_mm(
    hand, obj, batch: GraspBatch, rows: np.ndarray, chunk: int = 64
) -> np.ndarray:
    """(len(rows),) deepest hand surface sample inside the object at the grasp keyframe (mm)."""
    from sdx.metrics.penetration import depth_from_distances

    depths = []
    with torch.no_grad():
        for start in range(0, len(rows), chunk):
            index = torch.as_tensor(rows[start : start + chunk])
            state = hand.forward_kinematics(
                batch.grasp_joints[index].to(hand.dtype), batch.grasp_wrist[index].to(hand.dtype)
            )
            depths.append(depth_from_distances(obj.sdf(state.surface_points)[0]).double().numpy())
    return 1000.0 * np.concatenate(depths) if depths else np.zeros(0)


def keyframes_of(batch: GraspBatch) -> GraspKeyframes:
    """The batch's pregrasp / grasp / squeeze keyframes for a simulator (squeeze keeps the grasp pose)."""
    grasp = batch.grasp_wrist.detach().double().cpu().numpy()
    wrist = np.stack([batch.pregrasp_wrist.detach().double().cpu().numpy(), grasp, grasp], 1)
    joints = np.stack(
        [
            t.detach().double().cpu().numpy()
            for t in (batch.pregrasp_joints, batch.grasp_joints, batch.squeeze_joints)
        ],
        1,
    )
    return GraspKeyframes(wrist=wrist, joints=joints)


def admit_batch(
    hand,
    obj,
    batch: GraspBatch,
    simulator,
    arm=None,
    config: AdmissionConfig = AdmissionConfig(),  # noqa: B008 - frozen dataclass, immutable
    sim_object: SimObject | None = None,
) -> None:
    """Run the admission gate on every candidate of `batch`; results go to `batch.records` and `batch.meta`.

    Args:
        hand: the `sdx.hands.Hand` the batch was made for (joint order must match).
        obj: the `GraspObject` (`.sdf`, `.surface_points`, `.mesh`, `.mass`, `.convex_parts()`).
        batch: B candidates in the object frame.
        simulator: an `sdx.simulation.Simulator` with the "lift" protocol.
        arm: the `sdx.arm.ArmModel` (None: the UR5e).
        config: thresholds and scene.
        sim_object: the object as the simulator sees it (None: built from `obj`, CoACD parts).
    A candidate never raises: bad inputs, IK failures and objects that cannot be simulated are
    recorded as failed with the reason.
    """
    started = time.perf_counter()
    if tuple(batch.joint_names) != tuple(hand.joint_names):
        raise UserError(
            f"grasp batch {batch.method}/{batch.object_id} has joints {list(batch.joint_names)[:3]}... "
            f"but hand {hand.name!r} has {list(hand.joint_names)[:3]}...; admit it with the hand it was made for."
        )
    if "lift" not in simulator.protocols:
        raise UserError(f"simulator {simulator.name!r} has no lift protocol; use --sim sapien.")
    layout = getattr(simulator, "scene_layout", None)
    if layout is not None and layout != config.scene:
        raise ValueError(
            "the simulator's scene_layout differs from AdmissionConfig.scene; IK and simulation must share one"
        )
    count = len(batch)
    seconds: dict[str, float] = {}
    reason = np.full(count, "", dtype=object)  # why the first failing gate failed
    failed = np.full(count, "", dtype=object)

    def fail(gate: str, mask: np.ndarray, why) -> None:
        """Mark candidates in `mask` (not failed before) as failing `gate`, with `why` (str or per-candidate)."""
        new = mask & (failed == "")
        failed[new] = gate
        reason[new] = why[new] if isinstance(why, np.ndarray) else why

    # A_coll (non-finite candidates fail here: nothing downstream can use them).
    tick = time.perf_counter()
    finite_reason = np.array(_finite_reasons(batch), dtype=object)
    finite = finite_reason == ""
    if "penetration_mm" in batch.records:
        penetration_mm = np.asarray(batch.records["penetration_mm"], dtype=float).copy()
        penetration_source = "records.penetration_mm (max of hand into object and object into hand)"
    else:
        penetration_mm = np.full(count, np.nan)
        penetration_mm[finite] = _hand_into_object_mm(hand, obj, batch, np.flatnonzero(finite))
        penetration_source = "hand surface samples into the object SDF (admission)"
    penetration_mm[~finite] = np.nan
    table_mm, self_mm = np.full(count, np.nan), np.full(count, np.nan)
    if "table_penetration_mm" in batch.records and "self_penetration_mm" in batch.records:
        table_mm = np.asarray(batch.records["table_penetration_mm"], dtype=float).copy()
        self_mm = np.asarray(batch.records["self_penetration_mm"], dtype=float).copy()
    else:
        rows = np.flatnonzero(finite)
        table_mm[rows], self_mm[rows] = _table_and_self_mm(hand, obj, batch, rows)
    limits = (
        ("penetration", penetration_mm, config.max_penetration, "into the object"),
        ("table", table_mm, config.max_table_penetration, "below the table"),
        ("self", self_mm, config.max_self_penetration, "self-penetration"),
    )
    fail("a_coll", ~finite, finite_reason)
    for name, depth_mm, limit, what in limits:
        # NaN is a value not measured: no table under an object without one, else a failure.
        unmeasured = -np.inf if name == "table" else np.inf
        fail(
            "a_coll",
            finite & ~(np.nan_to_num(depth_mm, nan=unmeasured) <= 1000.0 * limit),
            np.array(
                [
                    f"{what} {d:.2f} mm > {1000 * limit:.1f} mm at the grasp keyframe"
                    for d in depth_mm
                ],
                dtype=object,
            ),
        )
    a_coll = finite & (failed == "")
    seconds["a_coll"] = time.perf_counter() - tick

    # A_FC.
    tick = time.perf_counter()
    if "fc_success" in batch.records:
        fc = np.asarray(batch.records["fc_success"]).astype(bool)
        fc_source = "records.fc_success"
    else:
        from sdx.metrics.evaluate import EvaluationConfig, evaluate_grasps

        fc = np.zeros(count, dtype=bool)
        rows = np.flatnonzero(finite)
        if len(rows):
            index = torch.as_tensor(rows)
            computed = evaluate_grasps(
                hand,
                obj,
                batch.grasp_joints[index],
                batch.grasp_wrist[index],
                EvaluationConfig(qp_residual=False),
            )
            fc[rows] = computed["fc_success"].astype(bool)
        fc_source = "sdx.metrics.evaluate (Q1 > 0, mu 0.5, 8 edges)"
    a_fc = fc & finite
    fail("a_fc", ~a_fc, "no force closure at the grasp keyframe (Q_FC = 0)")
    seconds["a_fc"] = time.perf_counter() - tick

    # A_IK on the survivors.
    tick = time.perf_counter()
    arm = arm if arm is not None else load_ur5e()
    scene = config.scene
    sim_hand = SimHand.from_hand(hand)
    tool_from_palm = hand_mount(hand)
    ik_rows = np.flatnonzero(failed == "")
    a_ik = np.zeros(count, dtype=bool)
    ik_reason = np.array([f"skipped: failed {g}" if g else "" for g in failed], dtype=object)
    ik_position_mm = np.full(count, np.nan)
    ik_orientation = np.full(count, np.nan)
    joint_path = None
    keyframe_waypoint: tuple[int, ...] = ()
    path_table_mm, path_arm_mm = np.full(count, np.nan), np.full(count, np.nan)
    world_from_object = torch.as_tensor(scene.object_pose(obj), dtype=arm.dtype)
    if len(ik_rows):
        index = torch.as_tensor(ik_rows)
        pre = world_from_object @ batch.pregrasp_wrist[index].to(arm.dtype)
        grasp = world_from_object @ batch.grasp_wrist[index].to(arm.dtype)
        palm_path = torch.stack([pre, grasp, grasp, lift_keyframe(grasp, scene.lift_height)], 1)
        points = (
            torch.as_tensor(obj.surface_points).to(arm.dtype) @ world_from_object[:3, :3].T
            + world_from_object[:3, 3]
        )
        generator = torch.Generator().manual_seed(config.ik_seed)
        reach = check_reach(arm, scene, tool_from_palm, palm_path, points, config.reach, generator)
        valid = reach.ik_valid.cpu().numpy().astype(bool)
        a_ik[ik_rows] = valid
        ik_reason[ik_rows] = np.array(reach.reason, dtype=object)
        ik_position_mm[ik_rows] = 1000.0 * reach.position_error.double().cpu().numpy()
        ik_orientation[ik_rows] = reach.orientation_error.double().cpu().numpy()
        joint_path = reach.joint_path.detach().double().cpu().numpy()
        keyframe_waypoint = tuple(reach.keyframe_waypoint)
        # The hand along the same path: how far below the table and into the arm it goes.
        valid_rows = np.flatnonzero(valid)
        if len(valid_rows):
            chosen = torch.as_tensor(ik_rows[valid_rows])
            table_m, table_w, arm_m, arm_w = _hand_along_path(
                hand,
                arm,
                scene,
                tool_from_palm,
                reach.joint_path[torch.as_tensor(valid_rows)],
                keyframe_waypoint[1],
                batch.pregrasp_joints[chosen],
                batch.squeeze_joints[chosen],
            )
            path_table_mm[chosen.numpy()] = 1000.0 * table_m
            path_arm_mm[chosen.numpy()] = 1000.0 * arm_m
            if config.gate_hand_path:
                names = dict(zip(keyframe_waypoint, reach.keyframes, strict=True))
                for k, row in enumerate(chosen.tolist()):
                    why, at = "", 0
                    if table_m[k] > config.max_table_penetration:
                        why, at = (
                            f"the hand goes {1000 * table_m[k]:.1f} mm below the table",
                            table_w[k],
                        )
                    elif arm_m[k] > config.max_self_penetration:
                        why, at = f"the hand overlaps the arm by {1000 * arm_m[k]:.1f} mm", arm_w[k]
                    if why:
                        a_ik[row] = False
                        where = names.get(int(at), "between keyframes")
                        ik_reason[row] = f"{why} at waypoint {int(at)} ({where})"
    fail("a_ik", ~a_ik, ik_reason)
    seconds["a_ik"] = time.perf_counter() - tick

    # A_lift: simulate only what passed everything else.
    tick = time.perf_counter()
    lift_rows = np.flatnonzero(failed == "")
    a_lift = np.zeros(count, dtype=bool)
    lift_reason = np.array([f"skipped: failed {g}" if g else "" for g in failed], dtype=object)
    lift_dz = np.full(count, np.nan)
    sim_settings: dict[str, Any] = {}
    trajectories = {}
    if len(lift_rows):
        try:
            if sim_object is None:
                convex_tick = time.perf_counter()
                sim_object = SimObject.from_grasp_object(_ConvexParts(obj, config.convex_threshold))
                seconds["convex_parts"] = (
                    time.perf_counter() - convex_tick
                )  # CoACD on first use, then cached
        except UserError as error:
            lift_reason[lift_rows] = f"not simulated: {error}"
        else:
            keyframes = keyframes_of(batch).select(lift_rows)
            plan = None
            if config.on_arm:
                position = {row: k for k, row in enumerate(ik_rows)}
                picked = [position[row] for row in lift_rows]
                plan = ArmPlan(
                    joint_path=joint_path[picked],
                    keyframe_waypoint=keyframe_waypoint,
                    ik_valid=np.ones(len(lift_rows), dtype=bool),
                    reason=("",) * len(lift_rows),
                    base_pose=scene.arm_base_pose(),
                    tool_from_palm=tool_from_palm,
                )
            results = simulator.run(
                "lift", sim_hand, sim_object, keyframes, arm=plan, record=config.record_trajectories
            )
            for row, result in zip(lift_rows, results, strict=True):
                a_lift[row] = bool(result.success)
                lift_reason[row] = result.reason
                lift_dz[row] = float(result.measurements.get("max_rise_m", np.nan))
                if result.trajectory is not None:
                    trajectories[int(row)] = {
                        k: v.tolist() for k, v in result.trajectory.as_arrays().items()
                    }
            sim_settings = dict(results[0].settings) if results else {}
    fail("a_lift", ~a_lift, lift_reason)
    seconds["a_lift"] = time.perf_counter() - tick

    admitted = failed == ""
    columns = {
        "a_coll": a_coll,
        "a_coll_penetration_mm": penetration_mm,
        "a_coll_table_mm": table_mm,
        "a_coll_self_mm": self_mm,
        "ik_hand_table_mm": path_table_mm,
        "ik_hand_arm_mm": path_arm_mm,
        "a_fc": a_fc,
        "a_ik": a_ik,
        "ik_reason": ik_reason.astype(str),
        "ik_position_error_mm": ik_position_mm,
        "ik_orientation_error_rad": ik_orientation,
        "a_lift": a_lift,
        "lift_reason": lift_reason.astype(str),
        "lift_dz_max": lift_dz,
        "admitted": admitted,
        "failed_stage": failed.astype(str),
        "admission_reason": reason.astype(str),
    }
    for name, values in columns.items():
        batch.set_record(name, values)

    simulator_settings = simulator.settings()
    batch.meta["admission"] = {
        "config": config.record(),
        "simulator": simulator.name,
        "simulator_provenance": getattr(simulator, "provenance", None),
        "simulator_settings": simulator_settings,
        "friction": sim_settings.get("friction", sim_hand.friction),
        "table_friction": sim_settings.get("table_friction"),
        "object_mass_kg": sim_settings.get(
            "object_mass_kg",
            sim_object.mass
            if sim_object is not None
            else min(MASS_CAP, float(getattr(obj, "mass", MASS_CAP))),
        ),
        "timestep_s": sim_settings.get("timestep_s"),
        "control_hz": sim_settings.get("control_hz"),
        "phase_durations_s": sim_settings.get("phase_durations_s"),
        "lift_threshold_m": sim_settings.get("lift_threshold_m"),
        "on_arm": config.on_arm,
        "penetration_source": penetration_source,
        "fc_source": fc_source,
        "excluded_link_pairs": [list(p) for p in sim_hand.excluded_link_pairs],
        "counts": {
            "candidates": count,
            **{
                g: int(v.sum())
                for g, v in (("a_coll", a_coll), ("a_fc", a_fc), ("a_ik", a_ik), ("a_lift", a_lift))
            },
            "admitted": int(admitted.sum()),
            "simulated": int(len(lift_rows)),
        },
        "seconds": {**seconds, "total": time.perf_counter() - started},
    }
    if config.record_trajectories:
        batch.meta["admission"]["trajectories"] = trajectories


class _ConvexParts:
    """`obj` with `convex_parts()` fixed to the admission config's CoACD threshold."""

    def __init__(self, obj, threshold: float):
        self._obj, self._threshold = obj, threshold
        self.mesh, self.mass = obj.mesh, getattr(obj, "mass", None)
        self.resting_pose = resting_pose_of(obj)  # where IK placed it, for the simulator too
        self.name = getattr(obj, "id", None) or getattr(obj, "name", "object")

    def convex_parts(self):
        try:
            return self._obj.convex_parts(threshold=self._threshold)
        except TypeError:  # an object whose decomposition takes no settings
            return self._obj.convex_parts()


# ---------------------------------------------------------------------- funnel

FUNNEL_STAGES = (
    ("candidates", "all candidates the method produced"),
    ("grounded", "force closure after grounding (A_FC)"),
    ("collision_free", "grounded and A_coll"),
    ("ik_valid", "grounded, A_coll and A_IK"),
    ("lift_admitted", "A_coll, A_FC, A_IK and A_lift (admitted)"),
)
"""Funnel rows: name and what a candidate must pass to be counted."""

PAPER_FUNNEL = {
    "grounded": "86.4% force-closure among optimized XHand candidates",
    "ik_valid": "82.3% IK-valid among grounded candidates",
    "lift_admitted": "65.8% lift-admitted among grounded candidates",
}
"""SynManDex's funnel (arXiv 2606.09798), printed beside ours, labelled as the paper's."""


def funnel_counts(records: Mapping[str, np.ndarray]) -> dict[str, int]:
    """Stage counts from admission records (one batch's or several concatenated)."""
    a_fc = np.asarray(records["a_fc"], dtype=bool)
    a_coll = np.asarray(records["a_coll"], dtype=bool)
    a_ik = np.asarray(records["a_ik"], dtype=bool)
    admitted = np.asarray(records["admitted"], dtype=bool)
    return {
        "candidates": len(a_fc),
        "grounded": int(a_fc.sum()),
        "collision_free": int((a_fc & a_coll).sum()),
        "ik_valid": int((a_fc & a_coll & a_ik).sum()),
        "lift_admitted": int(admitted.sum()),
    }


def funnel_summary(batches: list[GraspBatch]) -> dict[str, Any]:
    """Funnel of admitted batches: counts, rates among all and among grounded candidates,
    failure counts per stage, and the per-object success rate (objects with >= 1 admitted grasp)."""
    if not batches:
        return {
            "counts": funnel_counts(
                {k: np.zeros(0) for k in ("a_fc", "a_coll", "a_ik", "admitted")}
            ),
            "objects": 0,
            "objects_with_admitted": 0,
        }
    columns = {
        k: np.concatenate([np.asarray(b.records[k]) for b in batches])
        for k in ("a_fc", "a_coll", "a_ik", "admitted", "failed_stage")
    }
    counts = funnel_counts(columns)
    total, grounded = counts["candidates"], counts["grounded"]
    stages, failures = np.unique(columns["failed_stage"].astype(str), return_counts=True)
    objects = {b.object_id for b in batches}
    admitted_objects = {
        b.object_id for b in batches if np.asarray(b.records["admitted"], dtype=bool).any()
    }
    return {
        "counts": counts,
        "rate_among_all": {k: (v / total if total else 0.0) for k, v in counts.items()},
        "rate_among_grounded": {
            k: (v / grounded if grounded else 0.0)
            for k, v in counts.items()
            if k not in ("candidates",)
        },
        "failed_stage": {
            str(s) or "admitted": int(n) for s, n in zip(stages, failures, strict=True)
        },
        "objects": len(objects),
        "objects_with_admitted": len(admitted_objects),
        "object_success_rate": len(admitted_objects) / len(objects) if objects else 0.0,
    }


def funnel_rows(summary: dict[str, Any]) -> list[list[str]]:
    """Table rows: stage, rule, count, % of all, % of grounded, the paper's figure."""
    rows = []
    for name, rule in FUNNEL_STAGES:
        count = summary["counts"][name]
        among_all = summary.get("rate_among_all", {}).get(name, 0.0)
        among_grounded = summary.get("rate_among_grounded", {}).get(name)
        rows.append(
            [
                name,
                rule,
                str(count),
                f"{among_all:.1%}",
                "-" if among_grounded is None else f"{among_grounded:.1%}",
                PAPER_FUNNEL.get(name, "-"),
            ]
        )
    return rows


# ---------------------------------------------------------------------- runs

ADMISSION_FILE = "admission.json"
"""In a run folder: the admission config and simulator settings the results were admitted with."""
FUNNEL_FILE = "funnel.json"
"""In a run folder: the funnel per method and over all methods."""


@dataclass
class AdmitOutcome:
    """What `admit_run` did."""

    funnel: dict[str, Any]
    """The content written to funnel.json."""
    rows: list[list[str]] = field(default_factory=list)
    """Per result file: method, object, candidates, admitted, status."""


def _admission_record(simulator, config: AdmissionConfig) -> dict[str, Any]:
    return json.loads(
        json.dumps(
            {
                "simulator": simulator.name,
                "simulator_settings": simulator.settings(),
                "config": config.record(),
            },
            default=str,
        )
    )


def admit_run(
    store,
    hand,
    load_object: Callable[[str], Any],
    simulator,
    config: AdmissionConfig = AdmissionConfig(),  # noqa: B008 - frozen dataclass, immutable
    resume: bool = False,
    progress: TextIO | None = None,
) -> AdmitOutcome:
    """Admit every result file of a run (`sdx.store.RunStore`), rewriting each atomically.

    `load_object(object_id)` returns the object a result was made for. With `resume`, files
    already admitted with the same config and simulator settings are kept as they are; a run
    admitted with other settings is refused unless `resume` is off (then everything is redone).
    Writes RUNDIR/admission.json and RUNDIR/funnel.json.
    """
    from tqdm import tqdm

    from sdx.store import write_json_atomic

    root = Path(store.root)
    record = _admission_record(simulator, config)
    record_path = root / ADMISSION_FILE
    if resume and record_path.is_file():
        existing = json.loads(record_path.read_text())
        if existing != record:
            from sdx.store import _first_difference, _lookup

            key = _first_difference(existing, record)
            raise UserError(
                f"{root} was admitted with different settings (`{key}`: {_lookup(existing, key)!r} there, "
                f"{_lookup(record, key)!r} now); run `sdx admit` without --resume to redo it."
            )
    write_json_atomic(record_path, record)

    results = store.results()
    if not results:
        raise UserError(
            f"{root} has no result files under results/; run `sdx synth` into it first."
        )
    outcome = AdmitOutcome(funnel={})
    by_method: dict[str, list[GraspBatch]] = {}
    arm = load_ur5e()
    bar = tqdm(results, desc="admit", unit="file", file=progress, disable=progress is None)
    for method, object_id in bar:
        batch = store.read_result(method, object_id)
        done = batch.meta.get("admission", {})
        if (
            resume
            and done
            and all(k in batch.records for k in ADMISSION_RECORDS)
            and _admission_record_of(done) == record
        ):
            status = "resumed"
        else:
            obj = load_object(object_id)
            admit_batch(hand, obj, batch, simulator, arm, config)
            store.write_result(batch)
            status = "admitted"
        by_method.setdefault(method, []).append(batch)
        outcome.rows.append(
            [
                method,
                object_id,
                str(len(batch)),
                str(int(np.sum(batch.records["admitted"]))),
                status,
            ]
        )
    outcome.funnel = _write_funnel(root, by_method, record)
    return outcome


def _write_funnel(
    root: Path, by_method: dict[str, list[GraspBatch]], record: dict[str, Any]
) -> dict[str, Any]:
    from sdx.store import write_json_atomic

    funnel = {
        "methods": {m: funnel_summary(b) for m, b in by_method.items()},
        "all": funnel_summary([b for batches in by_method.values() for b in batches]),
        "grounded_means": "force closure (Q_FC > 0) after grounding, as the SynManDex paper counts it",
        "paper": PAPER_FUNNEL,
        **record,
    }
    write_json_atomic(Path(root) / FUNNEL_FILE, funnel)
    return funnel


def write_funnel(store) -> dict[str, Any]:
    """Write RUNDIR/funnel.json from the admitted result files of a run (`sdx synth --admit`)."""
    by_method: dict[str, list[GraspBatch]] = {}
    record: dict[str, Any] = {}
    for method, object_id in store.results():
        batch = store.read_result(method, object_id)
        if "admitted" in batch.records:
            by_method.setdefault(method, []).append(batch)
            record = record or _admission_record_of(batch.meta.get("admission", {}))
    return _write_funnel(store.root, by_method, record)


def _admission_record_of(meta: dict[str, Any]) -> dict[str, Any]:
    return json.loads(
        json.dumps(
            {
                "simulator": meta.get("simulator"),
                "simulator_settings": meta.get("simulator_settings"),
                "config": meta.get("config"),
            },
            default=str,
        )
    )
