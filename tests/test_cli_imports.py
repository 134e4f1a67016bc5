"""`sdx --help` builds every subcommand's parser without importing the heavy packages: the
import graph is checked in a fresh interpreter, not the wall time."""

from __future__ import annotations

import json
import subprocess
import sys

HEAVY = ("torch", "sapien", "mujoco", "warp", "mani_skill", "trimesh", "pytorch_kinematics")


def test_the_parser_imports_no_heavy_package():
    probe = (
        "import json, sys\n"
        "from sdx.cli import build_parser\n"
        "build_parser().format_help()\n"
        f"print(json.dumps([m for m in {HEAVY!r} if m in sys.modules]))\n"
    )
    out = subprocess.run(
        [sys.executable, "-c", probe], capture_output=True, text=True, check=True
    ).stdout
    assert json.loads(out.strip().splitlines()[-1]) == []


def test_listing_hands_imports_no_torch():
    probe = (
        "import contextlib, io, json, sys\n"
        "from sdx.cli import main\n"
        "with contextlib.redirect_stdout(io.StringIO()):\n"
        "    code = main(['hands', 'list'])\n"
        "print(json.dumps([code, [m for m in ('torch', 'sapien', 'mujoco', 'warp') if m in sys.modules]]))\n"
    )
    out = subprocess.run(
        [sys.executable, "-c", probe], capture_output=True, text=True, check=True
    ).stdout
    assert json.loads(out.strip().splitlines()[-1]) == [0, []]


def test_the_lazy_packages_still_export_their_names():
    import sdx.hands
    import sdx.human
    import sdx.objects

    for package in (sdx.hands, sdx.human, sdx.objects):
        for name in package.__all__:
            assert getattr(package, name) is not None, f"{package.__name__}.{name}"
