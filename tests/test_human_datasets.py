"""GRAB and ContactPose loaders, on small fixtures the tests write in each data set's layout."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
import torch
import trimesh

from sdx.errors import UserError
from sdx.human import HumanHand
from sdx.human.datasets import (
    MANO_TIP_VERTICES,
    first_contact_frame,
    load_contactpose,
    load_grab,
    load_mano_joint_regressor,
    mano_keypoints,
)
from sdx.human.rotations import axis_angle_matrix
from sdx.human.training import recorded_set

# Our keypoint index of each MANO joint (wrist; index, middle, little, ring, thumb; 1-3 each).
MANO_JOINT_TO_KEYPOINT = (0, 5, 6, 7, 9, 10, 11, 17, 18, 19, 13, 14, 15, 1, 2, 3)
TIP_KEYPOINT = {"thumb": 4, "index": 8, "middle": 12, "ring": 16, "little": 20}


def fake_mano(rest_keypoints: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """A 778-vertex template whose first 16 vertices are the joints (a one-hot regressor picks them)
    and whose tip vertices sit at the tip keypoints."""
    template = np.random.default_rng(0).normal(scale=0.01, size=(778, 3)) + rest_keypoints.mean(0)
    regressor = np.zeros((16, 778))
    for joint, keypoint in enumerate(MANO_JOINT_TO_KEYPOINT):
        template[joint] = rest_keypoints[keypoint]
        regressor[joint, joint] = 1.0
    for finger, vertex in MANO_TIP_VERTICES.items():
        template[vertex] = rest_keypoints[TIP_KEYPOINT[finger]]
    return template, regressor


@pytest.fixture
def rest_keypoints() -> np.ndarray:
    return (
        HumanHand(dtype=torch.float64)
        .local_keypoints(torch.zeros(1, 20, dtype=torch.float64))[0]
        .numpy()
    )


def test_mano_chain_rotates_descendants_only(rest_keypoints):
    template, regressor = fake_mano(rest_keypoints)
    pose = np.zeros((1, 45))
    pose[0, 3:6] = [0.0, 0.0, 0.6]  # index joint 2 (the PIP): MANO joint 2, axis-angle slot 1
    posed = mano_keypoints(template, regressor, np.zeros((1, 3)), pose, np.zeros((1, 3)))[0]
    moved = np.linalg.norm(posed - rest_keypoints, axis=1) > 1e-9
    assert np.nonzero(moved)[0].tolist() == [7, 8]  # index DIP and tip
    assert np.linalg.norm(posed[7] - posed[6]) == pytest.approx(
        np.linalg.norm(rest_keypoints[7] - rest_keypoints[6])
    )
    # A global rotation turns the hand about the wrist; transl moves everything.
    orient = np.array([[0.3, -0.2, 0.5]])
    posed = mano_keypoints(
        template, regressor, orient, np.zeros((1, 45)), np.array([[0.1, 0.2, 0.3]])
    )[0]
    rotation = axis_angle_matrix(torch.as_tensor(orient))[0].numpy()
    expected = (
        (rest_keypoints - rest_keypoints[0]) @ rotation.T + rest_keypoints[0] + [0.1, 0.2, 0.3]
    )
    assert np.allclose(posed, expected, atol=1e-12)


def write_grab(
    root: Path, rest_keypoints: np.ndarray, frames: int = 120, contact_at: int = 80
) -> dict:
    """One GRAB sequence: a flat right hand moving straight onto a box; the object is rotated."""
    template, regressor = fake_mano(rest_keypoints)
    (root / "tools/subject_meshes/male").mkdir(parents=True)
    (root / "tools/object_meshes/contact_meshes").mkdir(parents=True)
    (root / "grab/s1").mkdir(parents=True)
    trimesh.PointCloud(template).export(root / "tools/subject_meshes/male/s1_rhand.ply")
    box = trimesh.creation.box([0.06, 0.06, 0.06])
    box.export(root / "tools/object_meshes/contact_meshes/cube.ply")
    np.savez(root / "mano.npz", J_regressor=regressor)
    # In the object frame the palm faces -z; the hand comes down onto the box top (z = 0.03),
    # 3 mm per frame, reaching it around `contact_at`.
    lowest = rest_keypoints[:, 2].min()
    height = 0.03 + 0.012 - lowest + 0.003 * (contact_at - np.arange(frames))
    local = (
        rest_keypoints[None]
        + np.stack([np.full(frames, -0.09), np.zeros(frames), height], 1)[:, None]
    )
    object_orient = np.tile([0.2, -0.4, 0.9], (frames, 1))
    object_transl = np.tile([0.5, -0.1, 0.8], (frames, 1))
    rodrigues = axis_angle_matrix(torch.as_tensor(object_orient))[0].numpy()
    world = local @ rodrigues + object_transl[0]  # GRAB's object convention: v @ R + t
    # Flat hand turned with the object: MANO's global rotation is R^T = Rodrigues(-orient), about the wrist.
    hand_orient = -object_orient
    transl = world[:, 0] - rest_keypoints[0]
    np.savez(
        root / "grab/s1/cube_pass_1.npz",
        framerate=np.array(120.0),
        obj_name=np.array("cube"),
        n_frames=np.array(frames),
        rhand=np.array(
            {
                "params": {
                    "global_orient": hand_orient,
                    "fullpose": np.zeros((frames, 45)),
                    "transl": transl,
                },
                "vtemp": "tools/subject_meshes/male/s1_rhand.ply",
            },
            dtype=object,
        ),
        object=np.array(
            {
                "params": {"global_orient": object_orient, "transl": object_transl},
                "object_mesh": "tools/object_meshes/contact_meshes/cube.ply",
            },
            dtype=object,
        ),
    )
    # Expected first contact from the analytic distance to the 6 cm cube (independent of trimesh).
    outside = np.clip(np.abs(local) - 0.03, 0, None)
    distance = np.linalg.norm(outside, axis=-1).min(axis=1)
    return {"local": local, "contact_at": int(np.nonzero(distance <= 0.012)[0][0])}


def test_grab_precontact_frame_is_0p2_s_before_first_contact(tmp_path, rest_keypoints):
    truth = write_grab(tmp_path, rest_keypoints)
    (record,) = load_grab(tmp_path, tmp_path / "mano.npz")
    assert record.source == "grab" and record.kind == "precontact"
    assert record.object_name == "cube"
    assert 40 < truth["contact_at"] < 110
    assert record.contact_frame == truth["contact_at"]
    assert record.frame == truth["contact_at"] - 24  # 0.2 s at 120 fps
    assert np.allclose(record.keypoints, truth["local"][record.frame], atol=1e-9)
    assert not record.clamped


def test_first_contact_falls_back_to_the_closest_frame():
    assert first_contact_frame(np.array([0.3, 0.2, 0.011, 0.005]), 0.012) == 2
    assert first_contact_frame(np.array([0.3, 0.05, 0.1]), 0.012) == 1


def test_grab_errors_name_the_missing_piece(tmp_path, rest_keypoints):
    with pytest.raises(UserError, match="no GRAB sequences"):
        load_grab(tmp_path, tmp_path / "mano.npz")
    write_grab(tmp_path, rest_keypoints)
    with pytest.raises(UserError, match="MANO_RIGHT.pkl"):
        load_grab(tmp_path, tmp_path / "missing.pkl")
    np.savez(tmp_path / "bad.npz", J_regressor=np.zeros((16, 10)))
    with pytest.raises(UserError, match="expected \\(16, 778\\)"):
        load_mano_joint_regressor(tmp_path / "bad.npz")


def write_contactpose(root: Path, joints: np.ndarray, moving: bool, h_t_o: np.ndarray) -> Path:
    folder = root / "full7_use" / "mug"
    folder.mkdir(parents=True)
    trimesh.creation.cylinder(radius=0.04, height=0.1).export(folder / "mug.ply")
    w, x, y, z = _quaternion(h_t_o[:3, :3])
    pose = {"translation": h_t_o[:3, 3].tolist(), "rotation": [w, x, y, z]}
    annotation = {
        "hands": [
            {"valid": False, "moving": False, "joints": []},
            {"valid": True, "moving": moving, "joints": joints.tolist()},
        ],
        "frames": [{"hTo": [pose, pose], "object_pose_optimized": True}],
        "cameras": {},
    }
    (folder / "annotations.json").write_text(json.dumps(annotation))
    return folder


def _quaternion(rotation: np.ndarray) -> tuple[float, float, float, float]:
    from scipy.spatial.transform import Rotation

    x, y, z, w = Rotation.from_matrix(rotation).as_quat()
    return w, x, y, z


def test_contactpose_static_grasp_in_object_frame(tmp_path, rest_keypoints):
    rotation = axis_angle_matrix(torch.tensor([0.1, 0.7, -0.3], dtype=torch.float64)).numpy()
    h_t_o = np.eye(4)
    h_t_o[:3, :3], h_t_o[:3, 3] = rotation, [0.02, -0.05, 0.1]
    object_keypoints = rest_keypoints + [0.0, 0.0, 0.08]
    # A moving hand stores its joints in the hand frame: hX = hTo · oX.
    hand_frame = object_keypoints @ rotation.T + h_t_o[:3, 3]
    write_contactpose(tmp_path, hand_frame, moving=True, h_t_o=h_t_o)
    (record,) = load_contactpose(tmp_path)
    assert record.source == "contactpose" and record.kind == "grasp" and record.object_name == "mug"
    assert np.allclose(record.keypoints, object_keypoints, atol=1e-9)
    assert load_contactpose(tmp_path, hand="left") == []


def test_recorded_set_fits_the_hand_and_moves_grasps_to_precontact(tmp_path, rest_keypoints):
    hand = HumanHand(dtype=torch.float64)
    angles = hand.preset("power")[None]
    grasp = hand.local_keypoints(angles)[0].numpy() + [0.0, 0.0, 0.12]
    write_contactpose(tmp_path, grasp, moving=False, h_t_o=np.eye(4))
    data = recorded_set(load_contactpose(tmp_path), "contactpose", seed=0)
    assert data.source == "contactpose" and len(data) == 1
    assert data.meta["fit_residual_mm_mean"] < 3.0
    # The pre-contact wrist sits behind the grasp, against the approach (palm normal -z), by 5–9 cm.
    retreat = float(data.wrist[0, 2, 3]) - 0.12
    assert 0.05 - 0.005 <= retreat <= 0.09 + 0.005
    assert data.clouds["mug"].shape == (1024, 6)
    assert math.isclose(float(data.clouds["mug"][:, 3:].norm(dim=1).mean()), 1.0, rel_tol=1e-4)
