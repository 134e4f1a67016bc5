"""Grasp batches: the artifact every generator emits and every later stage reads.

A `GraspBatch` holds B candidates for one (hand, object) pair, each as three keyframes —
pregrasp (open, backed off), grasp, squeeze (closed further) — in the object's frame (the
object at the origin, as `GraspObject` defines it). Per-candidate metrics and gate verdicts
travel with it in `records` (columns of length B), so a candidate that fails a stage keeps
the stage and the reason.

On disk a batch is one `.npz` file: poses as position + quaternion (w, x, y, z), joints in
radians, records as columns, metadata as JSON. `save` writes atomically.

    >>> batch = GraspBatch.load("run/results/bodex/ycb_025_mug.npz")
    >>> batch.grasp_wrist.shape, batch.grasp_joints.shape      # (B, 4, 4), (B, dof)
"""

from __future__ import annotations

import json
import os
import tempfile
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np
import torch

from sdx.errors import UserError
from sdx.transforms import homogeneous, matrix_to_quaternion, quaternion_to_matrix

FORMAT_VERSION = 1
PREGRASP_SCALE = 0.9
"""Baselines without a pregrasp use 0.9 × the grasp joints (docs/design.md §4)."""
SQUEEZE_SCALE = 1.1
"""Baselines without a squeeze use 1.1 × the grasp joints, clamped (docs/design.md §4)."""


def baseline_keyframes(joints, lower, upper):
    """(pregrasp, squeeze) joints by docs/design.md §4's rule for methods that make neither:
    0.9 × and 1.1 × the grasp joints, clamped into [lower, upper]; torch tensors or numpy arrays."""
    clamp = torch.clamp if isinstance(joints, torch.Tensor) else np.clip
    return clamp(PREGRASP_SCALE * joints, lower, upper), clamp(SQUEEZE_SCALE * joints, lower, upper)


@dataclass
class GraspBatch:
    """B grasp candidates of one (hand, object, method): their pregrasp, grasp and squeeze
    keyframes in the object frame (m, rad), every per-candidate record a stage added (metrics,
    verdicts and their reasons) and the run's meta. What the run store writes, one file each."""

    hand: str
    """Hand plugin name."""
    object_id: str
    """Object id in its set (e.g. "ycb-013_apple")."""
    method: str
    """Generator (table row) name."""
    joint_names: tuple[str, ...]
    """The hand's joints, in the order of the joint columns."""
    grasp_wrist: torch.Tensor
    """(B, 4, 4) palm pose at the grasp keyframe, object frame."""
    grasp_joints: torch.Tensor
    """(B, dof) joint values (rad) at the grasp keyframe."""
    pregrasp_wrist: torch.Tensor
    """(B, 4, 4) palm pose at the pregrasp keyframe."""
    pregrasp_joints: torch.Tensor
    """(B, dof)"""
    squeeze_joints: torch.Tensor
    """(B, dof) the squeeze keyframe keeps the grasp wrist pose."""
    human_keypoints: torch.Tensor | None = None
    """(B, 21, 3) the human seed each candidate came from, when the method has one."""
    records: dict[str, np.ndarray] = field(default_factory=dict)
    """Per-candidate columns (length B): metrics, verdicts (bool), reasons (str)."""
    meta: dict[str, Any] = field(default_factory=dict)
    """Free-form JSON-able metadata (seed, parameters, timings)."""

    def __len__(self) -> int:
        return self.grasp_joints.shape[0]

    def select(self, index: torch.Tensor | np.ndarray) -> GraspBatch:
        """The candidates at `index` (a bool mask or integer indices), records included."""
        index_np = np.asarray(index.cpu() if isinstance(index, torch.Tensor) else index)
        index_t = torch.as_tensor(index_np)
        human = None if self.human_keypoints is None else self.human_keypoints[index_t]
        return replace(
            self,
            grasp_wrist=self.grasp_wrist[index_t],
            grasp_joints=self.grasp_joints[index_t],
            pregrasp_wrist=self.pregrasp_wrist[index_t],
            pregrasp_joints=self.pregrasp_joints[index_t],
            squeeze_joints=self.squeeze_joints[index_t],
            human_keypoints=human,
            records={k: v[index_np] for k, v in self.records.items()},
            meta=dict(self.meta),
        )

    def set_record(self, name: str, values) -> None:
        values = np.asarray(values.detach().cpu() if isinstance(values, torch.Tensor) else values)
        if values.shape[:1] != (len(self),):
            raise ValueError(
                f"record {name!r} has shape {values.shape}, expected ({len(self)}, ...)"
            )
        self.records[name] = values

    # ------------------------------------------------------------------ files

    def to_arrays(self) -> dict[str, np.ndarray]:
        def pose(prefix: str, wrist: torch.Tensor) -> dict[str, np.ndarray]:
            return {
                f"{prefix}_pos": wrist[:, :3, 3].detach().cpu().double().numpy(),
                f"{prefix}_quat": matrix_to_quaternion(
                    wrist[:, :3, :3].detach().cpu().double()
                ).numpy(),
            }

        arrays = {
            **pose("grasp", self.grasp_wrist),
            **pose("pregrasp", self.pregrasp_wrist),
            "grasp_joints": self.grasp_joints.detach().cpu().double().numpy(),
            "pregrasp_joints": self.pregrasp_joints.detach().cpu().double().numpy(),
            "squeeze_joints": self.squeeze_joints.detach().cpu().double().numpy(),
        }
        if self.human_keypoints is not None:
            arrays["human_keypoints"] = self.human_keypoints.detach().cpu().double().numpy()
        for name, values in self.records.items():
            arrays[f"record.{name}"] = values
        header = {
            "format_version": FORMAT_VERSION,
            "hand": self.hand,
            "object_id": self.object_id,
            "method": self.method,
            "joint_names": list(self.joint_names),
            "meta": self.meta,
        }
        arrays["header"] = np.array(json.dumps(header, sort_keys=True, default=str))
        return arrays

    def save(self, path: str | Path) -> Path:
        """Write the batch to `path` (.npz) atomically: a reader never sees half a file."""
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
        try:
            with os.fdopen(fd, "wb") as handle:
                np.savez(handle, **self.to_arrays())
                handle.flush()
                os.fsync(handle.fileno())
            os.replace(tmp, path)
        finally:
            if os.path.exists(tmp):
                os.unlink(tmp)
        return path

    @classmethod
    def load(cls, path: str | Path, dtype: torch.dtype = torch.float32) -> GraspBatch:
        path = Path(path)
        try:
            with np.load(path, allow_pickle=False) as data:
                arrays = {k: data[k] for k in data.files}
            header = json.loads(str(arrays.pop("header")))
        except (OSError, ValueError, KeyError, json.JSONDecodeError) as error:
            raise UserError(
                f"{path} is not a readable sdx grasp batch ({type(error).__name__}: {error}); "
                "point at a .npz written by sdx."
            ) from error
        if header.get("format_version") != FORMAT_VERSION:
            raise UserError(
                f"{path} has grasp-batch format {header.get('format_version')!r}; this sdx reads "
                f"{FORMAT_VERSION}."
            )

        def pose(prefix: str) -> torch.Tensor:
            rotation = quaternion_to_matrix(torch.as_tensor(arrays[f"{prefix}_quat"]))
            return homogeneous(rotation, torch.as_tensor(arrays[f"{prefix}_pos"])).to(dtype)

        def tensor(name: str) -> torch.Tensor:
            return torch.as_tensor(arrays[name]).to(dtype)

        return cls(
            hand=header["hand"],
            object_id=header["object_id"],
            method=header["method"],
            joint_names=tuple(header["joint_names"]),
            grasp_wrist=pose("grasp"),
            grasp_joints=tensor("grasp_joints"),
            pregrasp_wrist=pose("pregrasp"),
            pregrasp_joints=tensor("pregrasp_joints"),
            squeeze_joints=tensor("squeeze_joints"),
            human_keypoints=tensor("human_keypoints") if "human_keypoints" in arrays else None,
            records={
                k.removeprefix("record."): v for k, v in arrays.items() if k.startswith("record.")
            },
            meta=header.get("meta", {}),
        )
