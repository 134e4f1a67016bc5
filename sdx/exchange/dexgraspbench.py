"""Grasps in DexGraspBench's file layout, the one BODex's and Dexonomy's datasets and
DexGraspBench's own examples use (JYChen18/DexGraspBench `src/task/eval_func/base.py`).

One `.npy` file per grasp holds a pickled dict:

| key | value |
|---|---|
| obj_path | the object's folder, relative to the repository root; its mesh is `mesh/simplified.obj` |
| obj_scale | the factor the mesh is scaled by (the meshes are normalised, about 1–2 units across) |
| obj_pose | (7,) the object's pose in the world: x, y, z, then the quaternion w, x, y, z |
| pregrasp_qpos, grasp_qpos, squeeze_qpos | (7 + J,) the hand root's x, y, z and quaternion w, x, y, z in the world, then its J joints in the order of the hand's MJCF |

A hand plugin says how its hand sits in those files (hand.yaml `dexgraspbench`: the palm in
the MJCF root frame, the joint order, the joints that turn the other way; docs/hand-yaml.md).
Poses map to sdx's as wrist = T_sdx←source · T_world←object⁻¹ · T_world←root · T_root←palm,
where T_sdx←source is the shift of the object frame (sdx puts the origin at the centre of the
bottom face of the scaled mesh's bounding box, `GraspObject.origin_in_source`).

    >>> files = find_grasp_files("DexGraspBench/output/example_shadow/graspdata")
    >>> for entry, obj, batch in import_grasps(files, load_hand("shadow"), root="DexGraspBench"):
    ...     evaluate_batch(hand, obj, batch)

The files are pickles: `np.load(..., allow_pickle=True)` runs code a file carries, so read
only files from a source you trust (DexGraspBench's loader does the same).
"""

from __future__ import annotations

from collections import defaultdict
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from sdx.errors import UserError
from sdx.hands.urdf import wxyz_pose

KEYFRAMES = ("pregrasp_qpos", "grasp_qpos", "squeeze_qpos")
"""The hand poses a file holds, in the order the protocol plays them."""
OBJECT_MESH = "mesh/simplified.obj"
"""The object mesh inside `obj_path` (what DexGraspBench simulates and draws)."""
SAME_ROOT = 1e-6
"""Largest difference (m, or quaternion component) between the grasp and squeeze roots: sdx's
squeeze keyframe keeps the grasp's wrist."""


@dataclass(frozen=True)
class GraspFile:
    """One grasp file, read."""

    path: Path
    obj_path: str
    obj_scale: float
    obj_pose: np.ndarray
    """(7,) x, y, z, w, x, y, z."""
    qpos: dict[str, np.ndarray]
    """Keyframe key -> (7 + J,) float64."""


def find_grasp_files(folder: str | Path) -> list[Path]:
    """Every `.npy` under `folder` (DexGraspBench's `graspdata/<object>/<scale_pose>/<i>.npy`),
    in a stable order: by folder, then by number where the name is one."""
    folder = Path(folder).expanduser()
    if not folder.is_dir():
        raise UserError(f"{folder} is not a folder; give the folder that holds the grasp files.")
    files = sorted(
        folder.rglob("*.npy"),
        key=lambda p: (str(p.parent), int(p.stem) if p.stem.isdigit() else float("inf"), p.stem),
    )
    if not files:
        raise UserError(
            f"{folder} holds no .npy grasp files (DexGraspBench's layout: one per grasp)."
        )
    return files


def read_grasp_file(path: Path, joints: int) -> GraspFile:
    """Read one file; `joints` is the hand's J. A missing key or a wrong shape is a UserError
    naming the file and the key."""
    try:
        data = np.load(path, allow_pickle=True).item()
    except (OSError, ValueError, AttributeError, EOFError) as error:
        raise UserError(
            f"{path} is not a DexGraspBench grasp file (a pickled dict in .npy): {error}"
        ) from error
    if not isinstance(data, dict):
        raise UserError(f"{path} holds a {type(data).__name__}, not the dict of a grasp file.")
    for key in ("obj_path", "obj_scale", "obj_pose", *KEYFRAMES):
        if key not in data:
            raise UserError(f"{path} has no `{key}`; a DexGraspBench grasp file needs it.")
    qpos = {}
    for key in KEYFRAMES:
        value = np.asarray(data[key], dtype=np.float64)
        if value.shape != (7 + joints,) or not np.isfinite(value).all():
            raise UserError(
                f"{path}: `{key}` must be {7 + joints} finite numbers (root xyz, quaternion wxyz, "
                f"{joints} joints) for this hand, got shape {value.shape}; is it another hand's file?"
            )
        qpos[key] = value
    grasp_root, squeeze_root = qpos["grasp_qpos"][:7], qpos["squeeze_qpos"][:7]
    apart = np.abs(squeeze_root - grasp_root)
    apart[3:] = np.minimum(apart[3:], np.abs(squeeze_root[3:] + grasp_root[3:]))  # q ~ -q
    if apart.max() > SAME_ROOT:
        raise UserError(
            f"{path}: the squeeze root differs from the grasp root by {apart.max():.2g}; sdx's "
            "squeeze keyframe keeps the grasp's wrist, so it cannot hold this grasp."
        )
    pose = np.asarray(data["obj_pose"], dtype=np.float64)
    if pose.shape != (7,):
        raise UserError(
            f"{path}: `obj_pose` must be 7 numbers (xyz, quaternion wxyz), got {pose.shape}."
        )
    scale = float(data["obj_scale"])
    if not scale > 0:
        raise UserError(f"{path}: `obj_scale` must be positive, got {scale}.")
    return GraspFile(path, str(data["obj_path"]), scale, pose, qpos)


def layout_of(hand):
    """The hand's declared `DexGraspBenchLayout`, or a UserError naming its hand.yaml."""
    layout = hand.config.dexgraspbench
    if layout is None:
        raise UserError(
            f"hand {hand.name!r} does not declare its DexGraspBench layout; add `dexgraspbench` "
            f"to {hand.config.path} (docs/hand-yaml.md)."
        )
    return layout


def qpos_to_hand(hand, qpos: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """qpos (N, 7 + J) -> the palm pose in the file's world (N, 4, 4) and sdx joints (N, dof)."""
    layout = layout_of(hand)
    qpos = np.asarray(qpos, dtype=np.float64)
    root = wxyz_pose(qpos[:, :3], qpos[:, 3:7])
    wrist = root @ layout.root_from_palm
    column = {name: i for i, name in enumerate(layout.joints)}
    joints = np.stack(
        [
            qpos[:, 7 + column[name]] * (-1.0 if name in layout.flipped else 1.0)
            for name in hand.joint_names
        ],
        axis=1,
    )
    return wrist, joints


def hand_to_qpos(hand, wrist: np.ndarray, joints: np.ndarray) -> np.ndarray:
    """The inverse of `qpos_to_hand`: palm poses (N, 4, 4) and sdx joints (N, dof) -> (N, 7 + J)."""
    from sdx.hands.urdf import wxyz_quaternion

    layout = layout_of(hand)
    root = np.asarray(wrist, dtype=np.float64) @ np.linalg.inv(layout.root_from_palm)
    index = {name: i for i, name in enumerate(hand.joint_names)}
    joints = np.asarray(joints, dtype=np.float64)
    ordered = np.stack(
        [
            joints[:, index[name]] * (-1.0 if name in layout.flipped else 1.0)
            for name in layout.joints
        ],
        axis=1,
    )
    return np.concatenate([root[:, :3, 3], wxyz_quaternion(root[:, :3, :3]), ordered], axis=1)


def resolve_root(files: list[Path], obj_path: str, root: str | Path | None) -> Path:
    """The folder `obj_path` is relative to: `root`, or the nearest folder above the grasp files
    that holds it."""
    if root is not None:
        folder = Path(root).expanduser() / obj_path
        if not (folder / OBJECT_MESH).is_file():
            raise UserError(
                f"{folder / OBJECT_MESH} does not exist; --root must be the folder obj_path "
                f"({obj_path!r}) is relative to (DexGraspBench's repository root)."
            )
        return Path(root).expanduser()
    for parent in files[0].resolve().parents:
        if (parent / obj_path / OBJECT_MESH).is_file():
            return parent
    raise UserError(
        f"no folder above {files[0].parent} holds {obj_path}/{OBJECT_MESH}; pass --root, the "
        "folder obj_path is relative to (DexGraspBench's repository root)."
    )


def object_entry(root: Path, obj_path: str, scale: float):
    """The sdx object of one (object folder, scale): the scaled `mesh/simplified.obj`."""
    from sdx.objects.catalog import mesh_file_entry

    name = Path(obj_path).name
    cls = name.split("_")[1] if name.count("_") >= 2 else name  # core_bottle_<hash> -> bottle
    return mesh_file_entry(root / obj_path / OBJECT_MESH, f"{name}-scale{scale:g}", cls, scale)


def import_grasps(
    files: list[Path], hand, root: str | Path | None = None, method: str = "imported"
) -> Iterator[tuple]:
    """Read grasp files for `hand` (every file is read and checked first: a bad one is a
    UserError before anything is returned), grouped by object and scale. Returns an iterator of
    (ObjectEntry, its loaded object, GraspBatch) with the keyframes in the sdx object frame, in
    file order; each object is loaded when its group comes."""
    layout_of(hand)
    groups: dict[tuple, list[GraspFile]] = defaultdict(list)
    for path in files:
        grasp = read_grasp_file(path, len(hand.joint_names))
        groups[(grasp.obj_path, grasp.obj_scale, tuple(grasp.obj_pose))].append(grasp)
    roots = {key[0]: resolve_root(files, key[0], root) for key in groups}
    return (
        _group_batch(hand, roots[key[0]], *key, grasps, method) for key, grasps in groups.items()
    )


def _group_batch(hand, root: Path, obj_path, scale, obj_pose, grasps, method):
    import torch

    from sdx.grasp import GraspBatch

    entry = object_entry(root, obj_path, scale)
    obj = entry.load()  # a mesh sdx cannot use raises MeshRejected, a UserError naming the file
    sdx_from_world = np.eye(4)
    sdx_from_world[:3, 3] = -np.asarray(obj.origin_in_source, dtype=np.float64)
    sdx_from_world = sdx_from_world @ np.linalg.inv(
        wxyz_pose(np.array(obj_pose[:3]), np.array(obj_pose[3:]))
    )
    frames = {}
    for key in KEYFRAMES:
        wrist, joints = qpos_to_hand(hand, np.stack([g.qpos[key] for g in grasps]))
        frames[key] = (torch.as_tensor(sdx_from_world @ wrist), torch.as_tensor(joints))
    batch = GraspBatch(
        hand=hand.name,
        object_id=entry.id,
        method=method,
        joint_names=tuple(hand.joint_names),
        grasp_wrist=frames["grasp_qpos"][0],
        grasp_joints=frames["grasp_qpos"][1],
        pregrasp_wrist=frames["pregrasp_qpos"][0],
        pregrasp_joints=frames["pregrasp_qpos"][1],
        squeeze_joints=frames["squeeze_qpos"][1],
        meta={
            "imported_from": "dexgraspbench",
            "files": [str(g.path) for g in grasps],
            "obj_path": obj_path,
            "obj_scale": scale,
            "obj_pose": list(obj_pose),
            "object_source": entry.source,
        },
    )
    return entry, obj, batch


def write_object(obj, folder: Path) -> None:
    """An sdx object as DexGraspBench reads one: `mesh/simplified.obj` (the prepared mesh in
    the sdx object frame, metres), `urdf/meshes/convex_piece_NNN.obj` (the convex parts its
    simulation uses) and `info/simplified.json` (mass, density and scale, from which it sets
    its own mass; the centre of mass and the oriented box's extents)."""
    from sdx.store import write_json_atomic

    (folder / "mesh").mkdir(parents=True, exist_ok=True)
    obj.mesh.export(folder / "mesh" / "simplified.obj")
    parts = folder / "urdf" / "meshes"
    parts.mkdir(parents=True, exist_ok=True)
    for i, part in enumerate(obj.convex_parts()):
        part.export(parts / f"convex_piece_{i:03d}.obj")
    info = {
        "gravity_center": [float(v) for v in obj.mesh.center_mass],
        "obb": [float(v) for v in obj.mesh.bounding_box_oriented.primitive.extents],
        "scale": 1.0,
        "density": float(obj.density),
        "mass": float(obj.mass),
    }
    write_json_atomic(folder / "info" / "simplified.json", info)


def export_grasps(
    run: Path, out: Path, select: str = "admitted", objects: str | None = None
) -> dict[str, int]:
    """Write the chosen grasps of `run` in DexGraspBench's layout under `out`; returns the grasps
    written per hand.

        out/objects/<object>/{mesh,urdf/meshes,info}                    each object once
        out/graspdata/<hand>/<method>/<object>/scale1_pose000/<i>.npy  one file per grasp

    `obj_path` is `objects/<object>`, relative to `out` (run DexGraspBench from `out`, or import
    the files back with `sdx import dexgraspbench out/graspdata/<hand>/<method>`); `obj_scale` 1,
    `obj_pose` the identity: the world is the sdx object frame."""
    import torch

    from sdx.exchange.runs import selected_batches
    from sdx.hands import load_hand
    from sdx.objects import find_object

    out = Path(out)
    counts: dict[str, int] = {}
    hands: dict[str, object] = {}
    written: set[str] = set()
    for hand_name, batch, chosen in selected_batches(run, select):
        hand = hands.setdefault(hand_name, load_hand(hand_name, dtype=torch.float64))
        layout_of(hand)
        obj_path = f"objects/{batch.object_id}"
        if batch.object_id not in written:
            write_object(find_object(batch.object_id, objects).load(), out / obj_path)
            written.add(batch.object_id)
        joints = {
            "pregrasp_qpos": (chosen.pregrasp_wrist, chosen.pregrasp_joints),
            "grasp_qpos": (chosen.grasp_wrist, chosen.grasp_joints),
            "squeeze_qpos": (chosen.grasp_wrist, chosen.squeeze_joints),
        }
        qpos = {key: hand_to_qpos(hand, w.numpy(), j.numpy()) for key, (w, j) in joints.items()}
        folder = out / "graspdata" / hand_name / batch.method / batch.object_id / "scale1_pose000"
        folder.mkdir(parents=True, exist_ok=True)
        start = len(list(folder.glob("*.npy")))
        for i in range(len(chosen)):
            data = {
                "obj_path": obj_path,
                "obj_scale": 1.0,
                "obj_pose": np.array([0.0, 0, 0, 1, 0, 0, 0]),
                **{key: value[i].astype(np.float32) for key, value in qpos.items()},
            }
            np.save(folder / f"{start + i}.npy", data, allow_pickle=True)
        counts[hand_name] = counts.get(hand_name, 0) + len(chosen)
    return counts
