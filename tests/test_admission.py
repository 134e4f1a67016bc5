"""The admission gate (A_coll, A_FC, A_IK, A_lift), the funnel, `sdx admit`, and self-collision filtering.

The gate is exercised end to end on a parallel gripper (written as an sdx hand here) and a 5 cm
cube with an analytic SDF: one candidate of each fate (admitted, no force closure, penetrating,
NaN, out of the arm's reach, not lifting), each failing where and why it should.
"""

from __future__ import annotations

import json
from dataclasses import replace

import numpy as np
import pytest
import torch
import trimesh

from sdx.admission import AdmissionConfig, admit_batch, admit_run, funnel_counts, funnel_summary
from sdx.errors import UserError
from sdx.grasp import GraspBatch
from sdx.hands import load_hand
from sdx.registry import find_plugins
from sdx.simulation import GraspKeyframes, PhaseSchedule, SimHand, load_simulator
from sdx.simulation.collision import excluded_link_pairs, exclusion_bits
from sdx.simulation.testing import (
    BOX_SIZE,
    FINGER_TRAVEL,
    box_grasp_pose,
    box_object,
    parallel_gripper,
)
from sdx.store import RunStore

HANDS = sorted(find_plugins("sdx.hands"))

GRIPPER_YAML = """\
format_version: 1
name: test_gripper
side: right
urdf: sdx_test_gripper.urdf
palm_link: gripper_palm
approach: [0, 0, 1]
fingers_axis: [0, 0, 1]
presets:
  open: {}
  closed: {left_finger_joint: 0.035, right_finger_joint: 0.035}
fingers:
  thumb: [left_finger]
  index: [right_finger]
fingertips: [left_finger, right_finger]
contacts:
  points:
    - {link: left_finger, xyz: [0, 0, 0.02], normal: [0, -1, 0]}
    - {link: left_finger, xyz: [0, 0, 0.05], normal: [0, -1, 0]}
    - {link: right_finger, xyz: [0, 0, 0.02], normal: [0, 1, 0]}
    - {link: right_finger, xyz: [0, 0, 0.05], normal: [0, 1, 0]}
keypoints:
  wrist: {link: gripper_palm}
friction: 0.8
"""


class AnalyticBox:
    """A cube centred on its frame with an exact SDF: the object interface admission reads."""

    def __init__(self, size: float = BOX_SIZE):
        self.id = "test_box"
        self.half = size / 2
        self.mesh = trimesh.creation.box(extents=(size, size, size))
        self.mass = 1000.0 * size**3
        points, _ = trimesh.sample.sample_surface_even(self.mesh, 600, seed=0)
        self.surface_points = torch.as_tensor(np.asarray(points), dtype=torch.float32)

    def sdf(self, points: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        q = points.abs() - self.half
        outside = q.clamp_min(0.0)
        distance = outside.norm(dim=-1) + q.amax(-1).clamp_max(0.0)
        inside_axis = torch.nn.functional.one_hot(q.argmax(-1), 3).to(points.dtype)
        direction = torch.where((q > 0).any(-1, keepdim=True), outside, inside_axis)
        gradient = points.sign() * direction / direction.norm(dim=-1, keepdim=True).clamp_min(1e-12)
        return distance, gradient

    def convex_parts(self):
        return [self.mesh]


@pytest.fixture
def gripper(tmp_path):
    parallel_gripper(tmp_path)
    (tmp_path / "hand.yaml").write_text(GRIPPER_YAML)
    return load_hand(str(tmp_path / "hand.yaml"))


def _batch(hand, wrist: np.ndarray, joints: np.ndarray, fc: list[bool]) -> GraspBatch:
    """Candidates grasping from above: pregrasp 5 cm higher and open, squeeze 10 % further closed."""
    wrist_t = torch.as_tensor(wrist, dtype=torch.float32)
    pregrasp = wrist_t.clone()
    pregrasp[:, 2, 3] += 0.05
    q = torch.as_tensor(joints, dtype=torch.float32)
    batch = GraspBatch(
        hand=hand.name,
        object_id="test_box",
        method="test",
        joint_names=tuple(hand.joint_names),
        grasp_wrist=wrist_t,
        grasp_joints=q,
        pregrasp_wrist=pregrasp,
        pregrasp_joints=torch.zeros_like(q),
        squeeze_joints=(1.1 * q).clamp(max=FINGER_TRAVEL),
    )
    batch.set_record("fc_success", np.array(fc))
    return batch


def _fates_batch(hand) -> GraspBatch:
    """0 admitted, 1 no force closure, 2 palm 1 cm inside the cube, 3 NaN, 4 out of reach, 5 open (drops)."""
    top = box_grasp_pose()
    closed = 0.06 - BOX_SIZE / 2  # the fingers touch the cube's faces
    wrist = np.repeat(top[None], 6, 0)
    wrist[2, 2, 3] -= 0.04
    wrist[4, 0, 3] += 2.0
    joints = np.full((6, 2), closed)
    joints[[1, 5]] = 0.0
    joints[3, 0] = np.nan
    return _batch(hand, wrist, joints, fc=[True, False, True, True, True, True])


@pytest.mark.slow
def test_every_stage_records_where_and_why_a_candidate_fails(gripper):
    batch = _fates_batch(gripper)
    admit_batch(gripper, AnalyticBox(), batch, load_simulator("sapien"))
    r = batch.records
    assert r["admitted"].tolist() == [True, False, False, False, False, False]
    assert r["failed_stage"].tolist() == ["", "a_fc", "a_coll", "a_coll", "a_ik", "a_lift"]
    assert r["a_coll_penetration_mm"][2] == pytest.approx(
        10.0, abs=1.0
    )  # computed here: no metrics record
    assert "non-finite joint" in r["admission_reason"][3]
    assert "no IK solution" in r["ik_reason"][4]
    assert (
        r["lift_reason"][1] == "skipped: failed a_fc"
        and r["ik_reason"][2] == "skipped: failed a_coll"
    )
    assert (
        r["lift_dz_max"][0] > 0.1 and r["lift_dz_max"][5] < 0.05
    )  # y = 1[max dz > 0.1 m] from the rollout
    assert np.isnan(r["lift_dz_max"][[1, 2, 3, 4]]).all()  # not simulated
    # The hand along the arm path, measured where IK holds: clear of the table and the arm.
    assert np.isfinite(r["ik_hand_table_mm"][[0, 5]]).all() and r["ik_hand_table_mm"][0] < 1.0
    assert r["ik_hand_arm_mm"][0] < 1.0 and np.isnan(r["ik_hand_table_mm"][[1, 2, 3, 4]]).all()
    meta = batch.meta["admission"]
    assert meta["on_arm"] and meta["timestep_s"] == pytest.approx(1 / 240)
    assert meta["friction"] == pytest.approx(0.8) and meta["object_mass_kg"] == pytest.approx(0.1)
    assert set(meta["phase_durations_s"]) == {"approach", "close", "squeeze", "lift", "hold"}
    assert meta["counts"] == {
        "candidates": 6,
        "a_coll": 4,
        "a_fc": 4,
        "a_ik": 2,
        "a_lift": 1,
        "admitted": 1,
        "simulated": 2,
    }


def test_metrics_records_are_used_when_present_and_computed_when_not(gripper):
    batch = _fates_batch(gripper).select(np.array([1, 4]))
    batch.set_record(
        "penetration_mm", np.array([0.5, 3.0])
    )  # the metrics stage's values, not the geometry's
    admit_batch(gripper, AnalyticBox(), batch, load_simulator("sapien"))
    assert batch.records["failed_stage"].tolist() == ["a_fc", "a_coll"]
    assert batch.meta["admission"]["penetration_source"].startswith("records.")

    pinch = _fates_batch(gripper).select(np.array([0]))
    del pinch.records["fc_success"]
    admit_batch(gripper, AnalyticBox(), pinch, load_simulator("sapien"))
    # Q_FC computed here: two opposed point contacts cannot resist a torque about the line joining them.
    assert pinch.records["failed_stage"].tolist() == ["a_fc"]
    assert pinch.meta["admission"]["fc_source"].startswith("sdx.metrics")


def test_collision_gate_refuses_the_table_and_self_penetration(gripper):
    """A_coll = into the object <= 2 mm, below the table <= 1 mm and self-penetration <= 1 mm,
    each named in the reason; the metrics' records are read where they exist."""
    batch = _fates_batch(gripper).select(np.array([1, 1, 1, 1]))  # no force closure: stops at a_fc
    batch.set_record("penetration_mm", np.array([0.5, 0.5, 0.5, 2.5]))
    batch.set_record("table_penetration_mm", np.array([0.9, 1.5, 0.0, 0.0]))
    batch.set_record("self_penetration_mm", np.array([0.9, 0.0, 1.2, 0.0]))
    admit_batch(gripper, AnalyticBox(), batch, load_simulator("sapien"))
    r = batch.records
    assert r["failed_stage"].tolist() == ["a_fc", "a_coll", "a_coll", "a_coll"]
    reasons = r["admission_reason"].tolist()
    assert reasons[1].startswith("below the table 1.50 mm > 1.0 mm")
    assert reasons[2].startswith("self-penetration 1.20 mm > 1.0 mm")
    assert reasons[3].startswith("into the object 2.50 mm > 2.0 mm")
    np.testing.assert_array_equal(r["a_coll_table_mm"], [0.9, 1.5, 0.0, 0.0])


def test_the_hand_path_gate_refuses_with_the_waypoint_named(gripper):
    """With `gate_hand_path`, a hand deeper below the table than the limit anywhere on the arm
    path fails A_IK (a limit below zero makes every path fail: the plumbing, not the geometry)."""
    batch = _fates_batch(gripper).select(np.array([0]))
    config = AdmissionConfig(gate_hand_path=True, max_table_penetration=-1.0)
    admit_batch(gripper, AnalyticBox(), batch, load_simulator("sapien"), config=config)
    assert batch.records["failed_stage"].tolist() == ["a_ik"]
    assert "below the table at waypoint" in batch.records["ik_reason"][0]


def test_funnel_rates_are_among_grounded_candidates():
    records = {
        "a_fc": np.array([1, 1, 1, 1, 0, 0], bool),
        "a_coll": np.array([1, 1, 1, 0, 1, 1], bool),
        "a_ik": np.array([1, 1, 0, 0, 0, 0], bool),
        "admitted": np.array([1, 0, 0, 0, 0, 0], bool),
        "failed_stage": np.array(["", "a_lift", "a_ik", "a_coll", "a_fc", "a_fc"]),
    }
    assert funnel_counts(records) == {
        "candidates": 6,
        "grounded": 4,
        "collision_free": 3,
        "ik_valid": 2,
        "lift_admitted": 1,
    }
    pose, joint = torch.eye(4).repeat(6, 1, 1), torch.zeros(6, 1)
    batch = GraspBatch(
        "h",
        "o",
        "m",
        ("j",),
        grasp_wrist=pose,
        grasp_joints=joint,
        pregrasp_wrist=pose,
        pregrasp_joints=joint,
        squeeze_joints=joint,
        records=records,
    )
    summary = funnel_summary([batch])
    assert summary["rate_among_grounded"]["ik_valid"] == pytest.approx(0.5)
    assert summary["rate_among_grounded"]["lift_admitted"] == pytest.approx(0.25)
    assert summary["failed_stage"] == {
        "admitted": 1,
        "a_lift": 1,
        "a_ik": 1,
        "a_coll": 1,
        "a_fc": 2,
    }
    assert summary["object_success_rate"] == 1.0


def test_admit_run_rewrites_results_writes_the_funnel_and_resumes(gripper, tmp_path):
    store = RunStore.open(tmp_path / "run", {"job": {"hand": "test_gripper", "objects": "test"}})
    batch = _fates_batch(gripper).select(
        np.array([1, 3])
    )  # no force closure, NaN: nothing to simulate
    store.write_result(batch)
    sim = load_simulator("sapien")
    outcome = admit_run(store, gripper, lambda object_id: AnalyticBox(), sim)
    assert [row[-1] for row in outcome.rows] == ["admitted"]
    written = store.read_result("test", "test_box")
    assert written.records["failed_stage"].tolist() == ["a_fc", "a_coll"]
    funnel = json.loads((store.root / "funnel.json").read_text())
    assert funnel["methods"]["test"]["counts"] == {
        "candidates": 2,
        "grounded": 0,
        "collision_free": 0,
        "ik_valid": 0,
        "lift_admitted": 0,
    }

    again = admit_run(
        store,
        gripper,
        lambda object_id: pytest.fail("a resumed file must not be redone"),
        sim,
        resume=True,
    )
    assert [row[-1] for row in again.rows] == ["resumed"]
    with pytest.raises(UserError, match="admitted with different settings"):
        admit_run(
            store,
            gripper,
            lambda object_id: AnalyticBox(),
            sim,
            AdmissionConfig(max_penetration=0.004),
            resume=True,
        )


def test_admit_command_explains_bad_folders_and_simulators(tmp_path, capsys):
    from sdx.cli import main

    assert main(["admit", str(tmp_path)]) == 2
    assert "not an sdx run folder" in capsys.readouterr().err
    (tmp_path / "config.json").write_text(
        json.dumps({"job": {"hand": "xhand", "objects": "sdx-25"}})
    )
    assert main(["admit", str(tmp_path), "--sim", "sapein"]) == 2
    assert "did you mean 'sapien'" in capsys.readouterr().err
    assert main(["admit", str(tmp_path), "--sim", "mujoco", "--workers", "2"]) == 2
    assert "drop --workers" in capsys.readouterr().err


def test_exclusion_bits_share_a_bit_exactly_for_excluded_pairs():
    rng = np.random.default_rng(0)
    links = [f"l{i}" for i in range(12)]
    pairs = [(a, b) for i, a in enumerate(links) for b in links[i + 1 :] if rng.random() < 0.3]
    bits = exclusion_bits(pairs, first_bit=1)
    excluded = {frozenset(p) for p in pairs}
    for i, a in enumerate(links):
        for b in links[i + 1 :]:
            assert bool(bits.get(a, 0) & bits.get(b, 0)) == (frozenset((a, b)) in excluded), (a, b)
    assert all(mask & 1 == 0 for mask in bits.values())  # bit 0 stays free for the arm


@pytest.mark.parametrize("name", HANDS)
def test_every_hand_excludes_only_links_that_cannot_touch_and_fits_the_bits(name):
    hand = load_hand(name)
    pairs = excluded_link_pairs(hand)
    allowed = hand._allowed_link_pairs()
    assert pairs and not any(p in allowed for p in pairs)
    assert max(exclusion_bits(pairs, first_bit=1).values()) < 2**32


REST_SCHEDULE = PhaseSchedule(
    approach_s=1.0, close_s=1 / 60, squeeze_s=1 / 60, lift_s=1 / 60, hold_s=1 / 60, lift_height=0.0
)
"""1 s holding still (the approach phase with pregrasp = grasp), then one control step per other phase."""


def _rest_error(simulator: str, hand_name: str, filtered: bool = True) -> float:
    """Largest joint error (rad) after 1 s of the floating hand holding its open preset, away from the object."""
    hand = load_hand(hand_name)
    q = hand.joints_from_actuated(hand.preset("open")[None]).double().numpy()
    pose = np.eye(4)
    pose[:3, 3] = (0.3, 0.0, 0.5)  # 0.3 m beside and 0.5 m above the cube: nothing to touch
    keyframes = GraspKeyframes.from_grasp(
        pose[None],
        q,
        hand.lower.double().numpy(),
        hand.upper.double().numpy(),
        pregrasp=q,
        squeeze=q,
    )
    sim_hand = SimHand.from_hand(hand)
    if not filtered:
        sim_hand = replace(sim_hand, excluded_link_pairs=())
    result = load_simulator(simulator, schedule=REST_SCHEDULE).run(
        "lift", sim_hand, box_object(), keyframes, record=True
    )[0]
    at_one_second = REST_SCHEDULE.steps("approach") - 1
    trajectory = result.trajectory
    return float(
        np.abs(
            trajectory.joint_position[at_one_second] - trajectory.joint_target[at_one_second]
        ).max()
    )


@pytest.mark.parametrize("simulator", ["sapien", "mujoco", "maniskill"])
@pytest.mark.parametrize("name", HANDS)
def test_every_hand_holds_its_open_preset_at_rest(simulator, name):
    assert _rest_error(simulator, name) < 0.05


def test_shadow_needs_its_overlapping_links_filtered():
    # Shadow is a built-in plugin, installed by `make`.
    assert (
        _rest_error("sapien", "shadow", filtered=False) > 0.3
    )  # unfiltered, it pushes itself apart
