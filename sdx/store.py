"""The run store: one folder per run, the only state shared between workers.

    RUNDIR/
      config.json        the resolved config (what makes two runs comparable)
      provenance.json    plugin distributions and versions
      environment.json   python, platform, package versions, host
      results/<method>/<object_id>.npz    one GraspBatch per (method, object), written atomically
      logs/

A work unit writes its result file atomically when done, so a killed run resumes where it
stopped (`--resume`) and never leaves a half result. A folder written with another config is
refused, naming the first differing key.
"""

from __future__ import annotations

import json
import os
import platform
import socket
import sys
import tempfile
from importlib import metadata
from pathlib import Path
from typing import Any

from sdx.errors import UserError
from sdx.grasp import GraspBatch

ENVIRONMENT_PACKAGES = (
    "sdx",
    "torch",
    "numpy",
    "scipy",
    "pytorch-kinematics",
    "trimesh",
    "sapien",
    "mani-skill",
    "mujoco",
    "proxsuite",
    "qpsolvers",
    "python-fcl",
    "warp-lang",
    "coacd",
    "yourdfpy",
)


def write_json_atomic(path: Path, data: Any) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "w") as handle:
            json.dump(data, handle, indent=2, sort_keys=True, default=str)
            handle.write("\n")
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)


def environment() -> dict[str, Any]:
    """What produced a run: interpreter, platform, host and the versions of the packages that matter."""
    versions = {}
    for name in ENVIRONMENT_PACKAGES:
        try:
            versions[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            versions[name] = None
    import torch

    return {
        "python": sys.version.split()[0],
        "platform": platform.platform(),
        "machine": platform.machine(),
        "host": socket.gethostname(),
        "cpu_count": os.cpu_count(),
        "torch_threads": torch.get_num_threads(),
        "packages": versions,
    }


def _first_difference(a: Any, b: Any, prefix: str = "") -> str | None:
    if isinstance(a, dict) and isinstance(b, dict):
        for key in sorted(set(a) | set(b)):
            found = _first_difference(a.get(key), b.get(key), f"{prefix}.{key}" if prefix else key)
            if found:
                return found
        return None
    return None if a == b else prefix or "(config)"


class RunStore:
    """A run folder. Create it with `RunStore.open(root, config, resume=...)`."""

    def __init__(self, root: Path):
        self.root = Path(root)

    @classmethod
    def open(
        cls,
        root: str | Path,
        config: dict[str, Any],
        provenance: dict[str, Any] | None = None,
        resume: bool = False,
    ) -> RunStore:
        """Start a run in `root`, or continue one with the same config when `resume` is set."""
        store = cls(Path(root))
        config = json.loads(json.dumps(config, default=str))  # normalise to what JSON keeps
        config_path = store.root / "config.json"
        if config_path.exists():
            try:
                existing = json.loads(config_path.read_text())
            except json.JSONDecodeError as error:
                raise UserError(
                    f"{config_path} is not valid JSON ({error}); use another --out folder."
                ) from error
            if not resume:
                raise UserError(
                    f"{store.root} already holds a run; pass --resume to continue it or choose "
                    "another --out folder."
                )
            difference = _first_difference(existing, config)
            if difference:
                raise UserError(
                    f"{store.root} was written with a different config (`{difference}`: "
                    f"{_lookup(existing, difference)!r} there, {_lookup(config, difference)!r} now); "
                    "resume it with the same options or choose another --out folder."
                )
        elif store.root.exists() and any(store.root.iterdir()):
            raise UserError(
                f"{store.root} exists and is not an sdx run folder; choose another --out folder."
            )
        else:
            write_json_atomic(config_path, config)
        write_json_atomic(store.root / "environment.json", environment())
        if provenance is not None:
            write_json_atomic(store.root / "provenance.json", provenance)
        (store.root / "logs").mkdir(parents=True, exist_ok=True)
        return store

    @property
    def config(self) -> dict[str, Any]:
        return json.loads((self.root / "config.json").read_text())

    def result_path(self, method: str, object_id: str) -> Path:
        return self.root / "results" / method / f"{object_id}.npz"

    def has_result(self, method: str, object_id: str) -> bool:
        return self.result_path(method, object_id).is_file()

    def write_result(self, batch: GraspBatch) -> Path:
        return batch.save(self.result_path(batch.method, batch.object_id))

    def read_result(self, method: str, object_id: str) -> GraspBatch:
        return GraspBatch.load(self.result_path(method, object_id))

    def results(self, method: str | None = None) -> list[tuple[str, str]]:
        """(method, object_id) of every finished result, sorted."""
        base = self.root / "results"
        methods = (
            [method]
            if method
            else sorted(p.name for p in base.iterdir() if p.is_dir())
            if base.is_dir()
            else []
        )
        return [(m, p.stem) for m in methods for p in sorted((base / m).glob("*.npz"))]


def _lookup(config: dict, dotted: str) -> Any:
    value: Any = config
    for key in dotted.split("."):
        value = value.get(key) if isinstance(value, dict) else None
    return value
