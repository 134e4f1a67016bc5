"""MultiDex layout: export admitted grasps, and import MultiDex-format data for evaluation.

    OUT/hands/<HandName>/<object>/samples/<NNNNN>.npz
    OUT/train_objects.json, OUT/test_objects.json

Each sample holds `q_global` (6: palm translation in m, then axis-angle rotation in rad, object
frame), `q_joint` (dof, rad, in the order of `joint_names`, which sdx adds to every sample since
hand models order joints differently), `verts` and `normals` (N, 3: object surface samples),
`contact_map` (N,: the MultiDex contact map C(v_o, H), γ = 1) and `dfc` (scalar ‖G c‖ at the
grasp's contacts, when the run recorded it). The object split is deterministic: objects are
ordered by a hash of their id and the first 80 % train.
"""

from __future__ import annotations

import hashlib
import json
from pathlib import Path

import numpy as np
import torch

from sdx.errors import UserError
from sdx.exchange.runs import selected_batches
from sdx.grasp import GraspBatch, baseline_keyframes
from sdx.transforms import homogeneous, rotation_exp, rotation_log

MULTIDEX_NAMES = {
    "ezgripper": "ezgripper",
    "barrett": "barrett",
    "robotiq3f": "robotiq_3finger",
    "allegro": "allegro",
    "shadow": "shadowhand",
}
"""sdx hand name -> MultiDex folder name (other hands keep their sdx name)."""
TRAIN_SHARE = 0.8


def split_objects(object_ids: list[str]) -> tuple[list[str], list[str]]:
    ordered = sorted(object_ids, key=lambda o: hashlib.sha256(o.encode()).hexdigest())
    cut = max(1, round(TRAIN_SHARE * len(ordered))) if len(ordered) > 1 else len(ordered)
    return sorted(ordered[:cut]), sorted(ordered[cut:])


def export_multidex(
    run: Path, out: Path, select: str = "admitted", objects: str | None = None
) -> dict[str, int]:
    """Write the chosen grasps of `run` in the MultiDex layout; returns grasps written per hand."""
    from sdx.hands import load_hand
    from sdx.metrics.multidex import contact_map
    from sdx.objects import find_object

    counts: dict[str, int] = {}
    object_ids: set[str] = set()
    hands: dict[str, object] = {}
    for hand_name, batch, chosen in selected_batches(run, select):
        hand = hands.setdefault(hand_name, load_hand(hand_name, dtype=torch.float64))
        obj = find_object(batch.object_id, objects).load()
        state = hand.forward_kinematics(chosen.grasp_joints, chosen.grasp_wrist)
        verts = obj.surface_points.double()
        normals = obj.surface_normals.double()
        cmap = contact_map(
            verts.expand(len(chosen), -1, -1),
            normals.expand(len(chosen), -1, -1),
            state.surface_points,
        ).numpy()
        folder = (
            out / "hands" / MULTIDEX_NAMES.get(hand_name, hand_name) / batch.object_id / "samples"
        )
        folder.mkdir(parents=True, exist_ok=True)
        start = len(list(folder.glob("*.npz")))
        q_global = torch.cat(
            [chosen.grasp_wrist[:, :3, 3], rotation_log(chosen.grasp_wrist[:, :3, :3])], -1
        ).numpy()
        dfc = chosen.records.get("dfc")
        for i in range(len(chosen)):
            sample = {
                "q_global": q_global[i],
                "q_joint": chosen.grasp_joints[i].numpy(),
                "verts": verts.numpy(),
                "normals": normals.numpy(),
                "contact_map": cmap[i],
                "joint_names": np.array(batch.joint_names),
                "method": np.array(batch.method),
            }
            if dfc is not None:
                sample["dfc"] = np.asarray(dfc[i])
            np.savez(folder / f"{start + i:05d}.npz", **sample)
        counts[hand_name] = counts.get(hand_name, 0) + len(chosen)
        object_ids.add(batch.object_id)
    train, test = split_objects(sorted(object_ids))
    out.mkdir(parents=True, exist_ok=True)
    (out / "train_objects.json").write_text(json.dumps(train, indent=1))
    (out / "test_objects.json").write_text(json.dumps(test, indent=1))
    return counts


def import_multidex(
    folder: Path, hand_name: str, out: Path, objects: str | None = None
) -> list[Path]:
    """Read MultiDex-format samples of one hand into an sdx run folder (results/imported/<object>.npz)."""
    from sdx.hands import load_hand
    from sdx.store import RunStore

    hand = load_hand(hand_name, dtype=torch.float64)
    hand_dir = folder / "hands" / MULTIDEX_NAMES.get(hand.name, hand.name)
    if not hand_dir.is_dir():
        raise UserError(
            f"{hand_dir} does not exist; a MultiDex folder has hands/<HandName>/<object>/samples/."
        )
    store = RunStore.open(
        out,
        {
            "stage": "import",
            "format": "multidex",
            "source": str(folder.resolve()),
            "hand": hand.name,
            "objects": objects,
        },
        {"hand": hand.provenance},
    )
    written = []
    for object_dir in sorted(p for p in hand_dir.iterdir() if (p / "samples").is_dir()):
        files = sorted((object_dir / "samples").glob("*.npz"))
        q_global, q_joint = [], []
        for path in files:
            with np.load(path, allow_pickle=False) as sample:
                if "q_global" not in sample or "q_joint" not in sample:
                    raise UserError(
                        f"{path} lacks `q_global` or `q_joint`; it is not a MultiDex sample."
                    )
                joints = sample["q_joint"].astype(float)
                if "joint_names" in sample:
                    names = [str(n) for n in sample["joint_names"]]
                    if set(names) != set(hand.joint_names):
                        raise UserError(
                            f"{path} has joints {names}, not those of hand {hand.name!r}."
                        )
                    joints = joints[[names.index(n) for n in hand.joint_names]]
                elif joints.shape[0] != hand.dof:
                    raise UserError(
                        f"{path} has {joints.shape[0]} joint values; hand {hand.name!r} has {hand.dof}."
                    )
                q_global.append(sample["q_global"].astype(float))
                q_joint.append(joints)
        if not files:
            continue
        g = torch.as_tensor(np.stack(q_global))
        wrist = homogeneous(rotation_exp(g[:, 3:6]), g[:, :3])
        joints = torch.as_tensor(np.stack(q_joint))
        pre, squeeze = baseline_keyframes(joints, hand.lower, hand.upper)
        batch = GraspBatch(
            hand.name,
            object_dir.name,
            "imported",
            tuple(hand.joint_names),
            wrist,
            joints,
            wrist.clone(),
            pre,
            squeeze,
            meta={"source": str(object_dir)},
        )
        written.append(store.write_result(batch))
    if not written:
        raise UserError(f"{hand_dir} holds no samples.")
    return written
