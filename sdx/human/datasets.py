"""Loaders for the published human grasp sources the paper trains on: GRAB and ContactPose.

Neither data set may be redistributed and neither is on a default sdx machine; point these
loaders at your own download. They read the layouts the data sets document:

GRAB (Taheri et al., ECCV 2020), `ROOT/grab/<subject>/<object>_<intent>.npz`, one sequence per file,
loaded with `allow_pickle`. Keys used: `framerate` (120), `obj_name`, `rhand` = {params:
{global_orient (T, 3), fullpose (T, 45), transl (T, 3)}, vtemp: path of the subject's MANO hand
template relative to ROOT}, `object` = {params: {global_orient (T, 3), transl (T, 3)},
object_mesh: path relative to ROOT}. GRAB's right-hand MANO layer is built with
`flat_hand_mean=True`, so `fullpose` is the full axis-angle pose about the flat hand; its object
model places a vertex at `v @ R + t` with R = Rodrigues(global_orient) (row vectors), which is
what `_grab_object_poses` reproduces. Hand keypoints need MANO's joint regressor (the MANO model is
under its own licence; GRAB users already have it): pass `mano_model`, the MANO_RIGHT.pkl from
mano.is.tue.mpg.de or an .npz holding its `J_regressor`. Joints are regressed from the subject's
template and posed along MANO's kinematic tree; the five tips are template vertices carried
rigidly by their distal joint (ContactPose's tip vertices 745, 333, 444, 555, 672), which ignores
MANO's pose blend shapes at the tips (a few millimetres).

ContactPose (Brahmbhatt et al., ECCV 2020), `ROOT/full<participant>_<intent>/<object>/annotations.json`
with `hands` = [left, right], each {valid, moving, joints: 21 × 3 in OpenPose order (our order)},
and `frames` = [{hTo: [left, right] poses {translation, rotation (w, x, y, z)}, ...}]; the object
mesh is `<object>.ply` beside it. A hand that is not `moving` has its joints in the object frame; a
moving one is carried into it by inv(hTo) of the first frame. ContactPose grasps are static, so
they supply grasp poses; `to_precontact` turns them into pre-contact frames with the same rule as
the synthetic source (open toward the open hand, retreat along the approach by v · 0.2 s).

Sequences (GRAB): the first contact frame is the first frame whose hand–object distance (closest
keypoint to the object surface) falls to `contact_distance`, or the frame of minimum distance
if it never does; the pre-contact target is the frame `precontact_time` = 0.2 s earlier.
"""

from __future__ import annotations

import json
import math
import pickle
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import torch
import trimesh

from sdx.errors import UserError
from sdx.hands.urdf import wxyz_pose
from sdx.human.hand import HumanHand
from sdx.human.rotations import axis_angle_matrix

MANO_PARENTS = (-1, 0, 1, 2, 0, 4, 5, 0, 7, 8, 0, 10, 11, 0, 13, 14)
"""MANO's 16-joint kinematic tree: wrist; index 1-3; middle 1-3; little 1-3; ring 1-3; thumb 1-3."""

MANO_TIP_VERTICES = {"thumb": 745, "index": 333, "middle": 444, "ring": 555, "little": 672}
"""MANO template vertices used as fingertip keypoints (as in ContactPose's utilities/misc.py)."""

# Our 21-keypoint order from MANO's 16 joints plus the tips: -1..-5 stand for the tips.
_MANO_TO_KEYPOINTS = (0, 13, 14, 15, -1, 1, 2, 3, -2, 4, 5, 6, -3, 10, 11, 12, -4, 7, 8, 9, -5)
_TIP_JOINT = {"thumb": 15, "index": 3, "middle": 6, "ring": 12, "little": 9}
_TIP_ORDER = ("thumb", "index", "middle", "ring", "little")


@dataclass(frozen=True)
class HumanGraspRecord:
    """One human hand pose from a recorded data set, in the object's frame."""

    source: str
    """"grab" or "contactpose"."""
    object_name: str
    """The data set's object name (e.g. "mug", "camera")."""
    object_mesh: Path
    """Mesh file of the object, in the frame the keypoints are given in."""
    keypoints: np.ndarray
    """(21, 3) m, MANO / OpenPose order."""
    sequence: str
    """File the record came from."""
    frame: int
    """Frame index of the record (0 for static grasps)."""
    kind: str
    """"precontact" (0.2 s before first contact) or "grasp" (a static grasp pose)."""
    contact_frame: int = -1
    """For sequences: the first contact frame found; -1 for static grasps."""
    clamped: bool = False
    """For sequences: True when contact came earlier than 0.2 s into the recording (frame 0 used)."""


# -- GRAB ------------------------------------------------------------------------------------------
class _Placeholder:
    """Stands in for chumpy objects when reading an official MANO pickle without chumpy installed."""

    def __init__(self, *args, **kwargs):
        pass

    def __setstate__(self, state):
        self.state = state


class _ManoUnpickler(pickle.Unpickler):
    def find_class(self, module: str, name: str):
        if module.startswith("chumpy"):
            return _Placeholder
        return super().find_class(module, name)


def load_mano_joint_regressor(path: str | Path) -> np.ndarray:
    """(16, 778) MANO joint regressor from MANO_RIGHT.pkl or an .npz with a `J_regressor` array."""
    path = Path(path)
    if not path.is_file():
        raise UserError(
            f"MANO model {path} does not exist; pass the MANO_RIGHT.pkl you downloaded from mano.is.tue.mpg.de."
        )
    if path.suffix == ".npz":
        with np.load(path, allow_pickle=False) as data:
            if "J_regressor" not in data:
                raise UserError(
                    f"MANO model {path} has no `J_regressor` array; pass MANO_RIGHT.pkl or an .npz that holds it."
                )
            regressor = data["J_regressor"]
    else:
        with path.open("rb") as f:
            model = _ManoUnpickler(f, encoding="latin1").load()
        if not isinstance(model, dict) or "J_regressor" not in model:
            raise UserError(
                f"MANO model {path} has no `J_regressor`; pass the official MANO_RIGHT.pkl."
            )
        regressor = model["J_regressor"]
    if hasattr(regressor, "toarray"):
        regressor = regressor.toarray()
    regressor = np.asarray(regressor, dtype=np.float64)
    if regressor.shape != (16, 778):
        raise UserError(
            f"MANO model {path}: J_regressor has shape {regressor.shape}, expected (16, 778)."
        )
    return regressor


def mano_keypoints(
    template: np.ndarray,
    regressor: np.ndarray,
    global_orient: np.ndarray,
    hand_pose: np.ndarray,
    transl: np.ndarray,
) -> np.ndarray:
    """Posed MANO keypoints without MANO's blend shapes.

    template (778, 3) rest vertices of the subject's hand, regressor (16, 778), global_orient (T, 3),
    hand_pose (T, 45) axis-angle about the flat hand, transl (T, 3) -> (T, 21, 3) in our order.
    """
    rest = regressor @ template  # (16, 3)
    pose = np.concatenate([global_orient, hand_pose], axis=1).reshape(-1, 16, 3)
    rotations = axis_angle_matrix(
        torch.as_tensor(pose, dtype=torch.float64)
    ).numpy()  # (T, 16, 3, 3)
    frames = len(pose)
    world_rot = np.zeros((frames, 16, 3, 3))
    world_pos = np.zeros((frames, 16, 3))
    for j, parent in enumerate(MANO_PARENTS):
        if parent < 0:
            world_rot[:, j] = rotations[:, j]
            world_pos[:, j] = rest[j]
        else:
            world_rot[:, j] = world_rot[:, parent] @ rotations[:, j]
            world_pos[:, j] = world_pos[:, parent] + np.einsum(
                "tij,j->ti", world_rot[:, parent], rest[j] - rest[parent]
            )
    tips = {}
    for name in _TIP_ORDER:
        joint = _TIP_JOINT[name]
        offset = template[MANO_TIP_VERTICES[name]] - rest[joint]
        tips[name] = world_pos[:, joint] + np.einsum("tij,j->ti", world_rot[:, joint], offset)
    out = np.zeros((frames, 21, 3))
    for k, source in enumerate(_MANO_TO_KEYPOINTS):
        out[:, k] = tips[_TIP_ORDER[-source - 1]] if source < 0 else world_pos[:, source]
    return out + transl[:, None]


def _grab_object_poses(
    global_orient: np.ndarray, transl: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """GRAB object params -> (T, 3, 3) R_world_object and (T, 3) t: p_world = R @ p_object + t.

    GRAB writes vertices as `v @ Rodrigues(global_orient) + t` (row vectors), i.e. R_world_object
    is the transpose of the Rodrigues matrix.
    """
    rodrigues = axis_angle_matrix(torch.as_tensor(global_orient, dtype=torch.float64)).numpy()
    return np.transpose(rodrigues, (0, 2, 1)), np.asarray(transl, dtype=np.float64)


def _item(value):
    return value.item() if isinstance(value, np.ndarray) and value.dtype == object else value


def _surface_distance(mesh: trimesh.Trimesh, points: np.ndarray) -> np.ndarray:
    """Unsigned distance (m) from points (N, 3) to the mesh surface."""
    _, distance, _ = trimesh.proximity.closest_point(mesh, points)
    return np.asarray(distance)


def first_contact_frame(distance: np.ndarray, contact_distance: float) -> int:
    """First frame whose hand–object distance (T,) is at most `contact_distance`; else the argmin."""
    hits = np.nonzero(distance <= contact_distance)[0]
    return int(hits[0]) if len(hits) else int(np.argmin(distance))


def load_grab_sequence(
    path: str | Path,
    root: str | Path,
    regressor: np.ndarray,
    precontact_time: float = 0.2,
    contact_distance: float = 0.012,
) -> HumanGraspRecord:
    """The pre-contact right-hand keypoints of one GRAB sequence, in the object frame.

    contact_distance: closest keypoint-to-surface distance (m) that counts as contact; keypoints are
    joint centres about a finger radius (~1 cm) inside the skin, hence 12 mm.
    """
    path, root = Path(path), Path(root)
    try:
        data = np.load(path, allow_pickle=True)
        framerate = float(data["framerate"])
        rhand = _item(data["rhand"])
        obj = _item(data["object"])
        obj_name = str(data["obj_name"]) if "obj_name" in data else path.stem.split("_")[0]
        hand_params, obj_params = rhand["params"], obj["params"]
        template_path = root / str(rhand["vtemp"])
        mesh_path = root / str(obj["object_mesh"])
    except (KeyError, ValueError, OSError, TypeError) as error:
        raise UserError(
            f"GRAB sequence {path} is not in GRAB's layout ({error}); expected keys framerate, obj_name, rhand, object."
        ) from error
    for needed in (template_path, mesh_path):
        if not needed.is_file():
            raise UserError(
                f"GRAB sequence {path} refers to {needed}, which does not exist; pass the GRAB root that holds tools/."
            )
    template = np.asarray(trimesh.load(template_path, process=False).vertices, dtype=np.float64)
    if template.shape != (778, 3):
        raise UserError(
            f"GRAB hand template {template_path} has {len(template)} vertices, expected MANO's 778."
        )
    mesh = trimesh.load(mesh_path, force="mesh", process=False)
    keypoints = mano_keypoints(
        template,
        regressor,
        np.asarray(hand_params["global_orient"], dtype=np.float64),
        np.asarray(hand_params["fullpose"], dtype=np.float64),
        np.asarray(hand_params["transl"], dtype=np.float64),
    )
    rotation, translation = _grab_object_poses(obj_params["global_orient"], obj_params["transl"])
    # Keypoints into the object frame of the same frame: p_obj = R^T (p_world - t).
    local = np.einsum("tji,tkj->tki", rotation, keypoints - translation[:, None])
    frames = len(local)
    distance = _surface_distance(mesh, local.reshape(-1, 3)).reshape(frames, 21).min(axis=1)
    contact = first_contact_frame(distance, contact_distance)
    back = int(round(precontact_time * framerate))
    target = contact - back
    return HumanGraspRecord(
        source="grab",
        object_name=obj_name,
        object_mesh=mesh_path,
        keypoints=local[max(target, 0)],
        sequence=str(path),
        frame=max(target, 0),
        kind="precontact",
        contact_frame=contact,
        clamped=target < 0,
    )


def load_grab(
    root: str | Path,
    mano_model: str | Path,
    precontact_time: float = 0.2,
    contact_distance: float = 0.012,
) -> list[HumanGraspRecord]:
    """Every sequence under ROOT/grab/s*/ (GRAB's layout), one pre-contact record each, sorted by path."""
    root = Path(root)
    files = sorted((root / "grab").glob("s*/*.npz"))
    if not files:
        raise UserError(
            f"no GRAB sequences under {root / 'grab'}/s*/*.npz; pass the folder that holds GRAB's grab/ and tools/."
        )
    regressor = load_mano_joint_regressor(mano_model)
    return [
        load_grab_sequence(f, root, regressor, precontact_time, contact_distance) for f in files
    ]


# -- ContactPose ----------------------------------------------------------------------------------
def _pose_matrix(pose: dict) -> np.ndarray:
    return wxyz_pose(pose["translation"], pose["rotation"])


def load_contactpose_grasp(directory: str | Path, hand: str = "right") -> HumanGraspRecord | None:
    """The static grasp of one ContactPose session folder (…/full<P>_<intent>/<object>/), or None when
    that hand did not take part."""
    directory = Path(directory)
    annotation = directory / "annotations.json"
    try:
        data = json.loads(annotation.read_text())
        hand_index = {"left": 0, "right": 1}[hand]
        record = data["hands"][hand_index]
        if not record.get("valid", False):
            return None
        joints = np.asarray(record["joints"], dtype=np.float64)
        if record.get("moving", False):
            object_from_hand = np.linalg.inv(_pose_matrix(data["frames"][0]["hTo"][hand_index]))
            joints = joints @ object_from_hand[:3, :3].T + object_from_hand[:3, 3]
    except (OSError, json.JSONDecodeError, KeyError, IndexError, TypeError) as error:
        raise UserError(
            f"ContactPose annotation {annotation} is not in ContactPose's layout ({error})."
        ) from error
    if joints.shape != (21, 3):
        raise UserError(
            f"ContactPose annotation {annotation}: hand joints have shape {joints.shape}, expected (21, 3)."
        )
    mesh = directory / f"{directory.name}.ply"
    if not mesh.is_file():
        raise UserError(
            f"ContactPose session {directory} has no object mesh {mesh.name}; download its contact maps."
        )
    return HumanGraspRecord(
        source="contactpose",
        object_name=directory.name,
        object_mesh=mesh,
        keypoints=joints,
        sequence=str(annotation),
        frame=0,
        kind="grasp",
    )


def load_contactpose(root: str | Path, hand: str = "right") -> list[HumanGraspRecord]:
    """Every grasp under ROOT/full*_*/<object>/annotations.json with that hand, sorted by path."""
    root = Path(root)
    folders = sorted(p.parent for p in root.glob("full*_*/*/annotations.json"))
    if not folders:
        raise UserError(
            f"no ContactPose grasps under {root}/full*_*/*/annotations.json; pass ContactPose's contactpose_data folder."
        )
    records = [load_contactpose_grasp(folder, hand) for folder in folders]
    return [r for r in records if r is not None]


def to_precontact(
    wrist: torch.Tensor,
    angles: torch.Tensor,
    hand: HumanHand,
    reach_speed: torch.Tensor,
    precontact_time: float = 0.2,
    aperture_opening: float = 0.5,
) -> tuple[torch.Tensor, torch.Tensor]:
    """Grasp pose -> pre-contact pose: open part of the way to the open hand, retreat along the approach.

    wrist (B, 4, 4), angles (B, 20), reach_speed (B,) m/s -> wrist (B, 4, 4), angles (B, 20).
    """
    opened = hand.clamp(angles + aperture_opening * (hand.preset("open").to(angles) - angles))
    moved = wrist.clone()
    moved[:, :3, 3] = (
        wrist[:, :3, 3] - hand.approach(wrist) * (reach_speed * precontact_time)[:, None]
    )
    return moved, opened


__all__ = [
    "MANO_PARENTS",
    "MANO_TIP_VERTICES",
    "HumanGraspRecord",
    "first_contact_frame",
    "load_contactpose",
    "load_contactpose_grasp",
    "load_grab",
    "load_grab_sequence",
    "load_mano_joint_regressor",
    "mano_keypoints",
    "to_precontact",
]
_ = math
