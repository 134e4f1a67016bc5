"""sdx installed from its wheel, outside the checkout, has what it needs at run time: the table
specs, the prepared objects and the prior ship as package data, and `sdx bench` runs."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest
import trimesh

ROOT = Path(__file__).resolve().parents[1]


@pytest.mark.slow
def test_a_wheel_installed_elsewhere_runs_the_bench(tmp_path):
    # Build from a copy of the package sources, so the checkout gets no build/ folder.
    source = tmp_path / "source"
    shutil.copytree(ROOT / "sdx", source / "sdx", ignore=shutil.ignore_patterns("__pycache__"))
    for name in ("pyproject.toml", "README.md", "LICENSE"):
        shutil.copy(ROOT / name, source / name)
    wheels = tmp_path / "wheels"
    subprocess.run(
        [sys.executable, "-m", "pip", "wheel", "--no-deps", "--no-build-isolation", "-q"]
        + ["-w", str(wheels), str(source)],
        check=True,
        capture_output=True,
        cwd=tmp_path,
    )
    (wheel,) = wheels.glob("sdx-*.whl")
    names = zipfile.ZipFile(wheel).namelist()
    assert {f"sdx/bench/table_specs/{t}.yaml" for t in ("main", "funnel")} <= set(names)
    # Install it into its own folder and run from there: the checkout is not on the path (the
    # built-in plugins are, from this environment's entry points).
    site = tmp_path / "site"
    subprocess.run(
        [sys.executable, "-m", "pip", "install", "--no-deps", "-q", "--target", str(site)]
        + [str(wheel)],
        check=True,
        capture_output=True,
    )
    objects = tmp_path / "objects"
    objects.mkdir()
    for i, size in enumerate((0.05, 0.06)):
        trimesh.creation.box(extents=(size, 0.04, 0.06)).export(objects / f"box_{i}.stl")
    probe = (
        "import sys, sdx, sdx.bench.tables as t\n"
        "print(sdx.__file__); print(sorted(t.builtin_tables()))\n"
        "from sdx.cli import main\n"
        "sys.exit(main(sys.argv[1:]))\n"
    )
    command = [sys.executable, "-c", probe, "bench", "--hand", "xhand", "--table", "funnel"]
    command += ["--methods", "optimization_only", "--objects", str(objects)]
    command += ["--candidates", "1", "--workers", "1", "--out", str(tmp_path / "run")]
    env = {**os.environ, "PYTHONPATH": str(site)}
    done = subprocess.run(command, capture_output=True, text=True, cwd=tmp_path, env=env)
    assert done.returncode == 0, done.stderr[-2000:]
    where, tables = done.stdout.splitlines()[:2]
    assert where.startswith(str(site)) and "funnel" in tables
    assert (tmp_path / "run" / "tables" / "funnel.md").is_file()
