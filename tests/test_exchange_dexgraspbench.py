"""DexGraspBench's grasp-file layout: the hands' declared layouts, qpos <-> sdx poses, import.

The fixtures are written here, in the layout DexGraspBench's loader reads (one pickled dict per
`.npy`; `src/task/eval_func/base.py`): an object folder with `mesh/simplified.obj`, grasp files
whose poses are made from known sdx poses, then read back.
"""

from __future__ import annotations

import shutil

import numpy as np
import pytest
import trimesh

from sdx.cli import main
from sdx.errors import ConfigError, UserError
from sdx.exchange.dexgraspbench import (
    find_grasp_files,
    hand_to_qpos,
    import_grasps,
    object_entry,
    qpos_to_hand,
)
from sdx.hands import load_hand
from sdx.hands.config import load_hand_config
from sdx.hands.urdf import pose_matrix, quaternion_wxyz_matrix
from sdx.store import RunStore


def random_poses(count: int, rng) -> np.ndarray:
    poses = np.stack(
        [pose_matrix(rng.uniform(-0.2, 0.2, 3), rng.uniform(-3, 3, 3)) for _ in range(count)]
    )
    return poses


def random_joints(hand, count: int, rng) -> np.ndarray:
    low, high = (t.double().numpy() for t in (hand.lower, hand.upper))
    return rng.uniform(low, high, (count, hand.dof))


@pytest.mark.parametrize("name", ["shadow", "allegro"])
def test_qpos_round_trip_and_joint_conventions(name):
    hand = load_hand(name)
    rng = np.random.default_rng(3)
    wrist, joints = random_poses(6, rng), random_joints(hand, 6, rng)
    qpos = hand_to_qpos(hand, wrist, joints)
    assert qpos.shape == (6, 7 + hand.dof)
    assert np.allclose(np.linalg.norm(qpos[:, 3:7], axis=1), 1.0)
    back_wrist, back_joints = qpos_to_hand(hand, qpos)
    assert np.abs(back_wrist - wrist).max() < 1e-9
    assert np.abs(back_joints - joints).max() < 1e-9
    layout = hand.config.dexgraspbench
    for i, joint in enumerate(layout.joints):  # the file's column i is the named joint, signed
        sign = -1.0 if joint in layout.flipped else 1.0
        assert np.allclose(qpos[:, 7 + i], sign * joints[:, hand.joint_names.index(joint)])
    # The root frame is the palm's, moved by the declared transform.
    root = np.eye(4)[None].repeat(6, 0)
    root[:, :3, :3] = quaternion_wxyz_matrix(qpos[:, 3:7])
    root[:, :3, 3] = qpos[:, :3]
    assert np.abs(root @ layout.root_from_palm - wrist).max() < 1e-9


def test_shadow_declares_the_menagerie_sign_conventions():
    # MuJoCo Menagerie's Shadow (DexGraspBench's) turns these four joints the other way.
    layout = load_hand("shadow").config.dexgraspbench
    assert layout.flipped == {"FFJ4", "MFJ4", "THJ2", "THJ1"}
    assert np.allclose(layout.root_from_palm[:3, 3], [0, 0, 0.034])


def test_a_misspelt_layout_joint_is_refused_with_its_key(tmp_path):
    source = load_hand("shadow").config.path.parent
    shutil.copytree(source, tmp_path / "shadow")
    path = tmp_path / "shadow" / "hand.yaml"
    path.write_text(path.read_text().replace("flipped: [FFJ4,", "flipped: [FFJ9,"))
    with pytest.raises(ConfigError, match="dexgraspbench.flipped.*FFJ9"):
        load_hand_config(path)


def write_fixture(tmp_path, hand, rng, count=4, obj_pose=None):
    """A DexGraspBench-style tree: assets/objects/core_box_0001/mesh/simplified.obj and
    graspdata/core_box_0001/scale008_pose000/{0..count-1}.npy; returns (root, files, poses)."""
    root = tmp_path / "bench"
    obj_path = "assets/objects/core_box_0001"
    mesh_dir = root / obj_path / "mesh"
    mesh_dir.mkdir(parents=True)
    trimesh.creation.box(extents=(1.0, 0.6, 0.8)).export(mesh_dir / "simplified.obj")
    scale = 0.08
    obj = object_entry(root, obj_path, scale).load()
    obj_pose = np.array([0, 0, 0, 1, 0, 0, 0.0]) if obj_pose is None else obj_pose
    world_from_object = np.eye(4)
    world_from_object[:3, :3] = quaternion_wxyz_matrix(obj_pose[3:])
    world_from_object[:3, 3] = obj_pose[:3]
    source_from_sdx = np.eye(4)
    source_from_sdx[:3, 3] = obj.origin_in_source
    poses = {}
    folder = root / "graspdata" / "core_box_0001" / "scale008_pose000"
    folder.mkdir(parents=True)
    grasp_wrist = random_poses(count, rng)
    for key in ("pregrasp_qpos", "grasp_qpos", "squeeze_qpos"):
        wrist = random_poses(count, rng) if key == "pregrasp_qpos" else grasp_wrist
        joints = random_joints(hand, count, rng)
        poses[key] = (wrist, joints)
        world = world_from_object @ source_from_sdx @ wrist
        poses[key + "_file"] = hand_to_qpos(hand, world, joints).astype(np.float32)
    for i in range(count):
        data = {
            "obj_path": obj_path,
            "obj_scale": scale,
            "obj_pose": obj_pose,
            **{k: poses[k + "_file"][i] for k in ("pregrasp_qpos", "grasp_qpos", "squeeze_qpos")},
        }
        np.save(folder / f"{i}.npy", data, allow_pickle=True)
    return root, find_grasp_files(root / "graspdata"), poses


def test_import_recovers_the_poses_written_in_the_layout(tmp_path):
    hand = load_hand("allegro")
    rng = np.random.default_rng(5)
    turned = np.array(
        [
            0.01,
            -0.02,
            0.03,
            *np.array([0.9, 0.1, -0.3, 0.2]) / np.linalg.norm([0.9, 0.1, -0.3, 0.2]),
        ]
    )
    root, files, poses = write_fixture(tmp_path, hand, rng, obj_pose=turned)
    [(entry, obj, batch)] = import_grasps(files, hand)  # the root is found above the files
    assert entry.id == "core_box_0001-scale0.08"
    assert np.allclose(obj.mesh.extents, [0.08, 0.048, 0.064], atol=1e-6)
    # float32 files: poses come back to float32 precision.
    assert (batch.grasp_wrist.numpy() - poses["grasp_qpos"][0]).__abs__().max() < 1e-6
    assert (batch.pregrasp_wrist.numpy() - poses["pregrasp_qpos"][0]).__abs__().max() < 1e-6
    for field, key in (
        ("grasp_joints", "grasp_qpos"),
        ("pregrasp_joints", "pregrasp_qpos"),
        ("squeeze_joints", "squeeze_qpos"),
    ):
        assert np.abs(getattr(batch, field).numpy() - poses[key][1]).max() < 1e-6
    assert batch.meta["files"] == [str(f) for f in files]


def test_import_command_writes_a_run_with_metrics(tmp_path, capsys):
    hand = load_hand("allegro")
    root, files, _ = write_fixture(tmp_path, hand, np.random.default_rng(7), count=3)
    out = tmp_path / "run"
    args = [
        "import",
        "dexgraspbench",
        str(root / "graspdata"),
        "--hand",
        "allegro",
        "--out",
        str(out),
        "--root",
        str(root),
    ]
    assert main(args) == 0
    assert "3 grasps from 3 files" in capsys.readouterr().out
    batch = RunStore(out).read_result("imported", "core_box_0001-scale0.08")
    assert len(batch) == 3 and "fc_success" in batch.records and "penetration_mm" in batch.records


def test_bad_grasp_files_get_one_sentence(tmp_path, capsys):
    hand = load_hand("allegro")
    root, files, _ = write_fixture(tmp_path, hand, np.random.default_rng(9), count=2)
    # Another hand's files: the joint count does not match, and the command says so.
    out = tmp_path / "shadow_run"
    command = ["import", "dexgraspbench", str(root / "graspdata"), "--hand", "shadow"]
    assert main([*command, "--out", str(out)]) == 2
    assert "is it another hand's file?" in capsys.readouterr().err
    data = np.load(files[0], allow_pickle=True).item()
    data["squeeze_qpos"] = data["squeeze_qpos"].copy()
    data["squeeze_qpos"][0] += 0.01  # a squeeze root 1 cm from the grasp root
    np.save(files[0], data, allow_pickle=True)
    with pytest.raises(UserError, match="squeeze root differs from the grasp root"):
        import_grasps(files, hand)
    del data["grasp_qpos"]
    np.save(files[0], data, allow_pickle=True)
    with pytest.raises(UserError, match="has no `grasp_qpos`"):
        import_grasps(files, hand)
    with pytest.raises(UserError, match="--root must be the folder"):
        import_grasps(files[1:], hand, root=tmp_path / "elsewhere")


def test_a_hand_without_a_layout_is_named():
    hand = load_hand("xhand")
    with pytest.raises(UserError, match="does not declare its DexGraspBench layout"):
        qpos_to_hand(hand, np.zeros((1, 7 + hand.dof)))


def test_export_then_import_reproduces_every_grasp(run_folder, tmp_path, capsys):
    run, meshes = run_folder
    out = tmp_path / "dgb"
    command = ["export", str(run), "--format", "dexgraspbench", str(out), "--select", "all"]
    assert main([*command, "--objects", str(meshes)]) == 0
    assert "allegro: 9 grasps" in capsys.readouterr().out
    files = find_grasp_files(out / "graspdata" / "allegro" / "hull_only")
    assert len(files) == 9
    assert (out / "objects" / "box_0" / "urdf" / "meshes" / "convex_piece_000.obj").is_file()
    assert (out / "objects" / "box_0" / "info" / "simplified.json").is_file()
    imported = {entry.id: batch for entry, _, batch in import_grasps(files, load_hand("allegro"))}
    store = RunStore(run)
    for object_id in ("box_0", "box_1", "box_2"):
        original = store.read_result("hull_only", object_id)
        back = imported[f"{object_id}-scale1"]
        for field in (
            "grasp_wrist",
            "grasp_joints",
            "pregrasp_wrist",
            "pregrasp_joints",
            "squeeze_joints",
        ):
            difference = (getattr(back, field) - getattr(original, field).double()).abs().max()
            assert float(difference) < 1e-6, (object_id, field, float(difference))
