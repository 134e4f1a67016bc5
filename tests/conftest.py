"""Shared fixtures: small hands and fake plugin distributions that tests build themselves."""

from __future__ import annotations

import textwrap
from pathlib import Path

import pytest

from sdx.hands.scaffold import EXAMPLE_FINGER, EXAMPLE_URDF

HAND_YAML = """\
format_version: 1
name: {name}
side: right
urdf: hand.urdf
palm_link: palm
approach: [0, 1, 0]
fingers_axis: [0, 0, 1]
presets:
  open: {{}}
  closed: {{finger_a_joint_1: 1.0, finger_a_joint_2: 1.0, finger_b_joint_1: 1.0, finger_b_joint_2: 1.0}}
fingers:
  thumb: [finger_a_1, finger_a_2]
  index: [finger_b_1, finger_b_2]
fingertips: [finger_a_2, finger_b_2]
contacts:
  auto: {{per_link: 3, links: [palm, finger_a_1, finger_a_2, finger_b_1, finger_b_2]}}
keypoints:
  wrist: {{link: palm}}
  thumb_tip: {{link: finger_a_2, xyz: [0, 0, 0.038]}}
  index_tip: {{link: finger_b_2, xyz: [0, 0, 0.038]}}
"""


def example_urdf(name: str = "tiny") -> str:
    fingers = "".join(
        EXAMPLE_FINGER.format(f=f, x=x) for f, x in (("finger_a", 0.02), ("finger_b", -0.02))
    )
    return EXAMPLE_URDF.format(name=name, fingers=fingers)


@pytest.fixture
def tiny_hand(tmp_path: Path) -> Path:
    """A valid two-finger hand (hand.yaml + URDF) in a temporary folder; returns the hand.yaml path."""
    folder = tmp_path / "tiny"
    folder.mkdir()
    (folder / "hand.urdf").write_text(example_urdf())
    (folder / "hand.yaml").write_text(HAND_YAML.format(name="tiny"))
    return folder / "hand.yaml"


@pytest.fixture
def make_distribution(tmp_path: Path, monkeypatch):
    """Install a fake distribution by putting a *.dist-info folder (and its modules) on sys.path."""

    def make(
        dist: str,
        entry_points: dict[str, dict[str, str]],
        modules: dict[str, str] | None = None,
        version: str = "1.0",
    ) -> Path:
        site = tmp_path / f"site-{dist}"
        info = site / f"{dist.replace('-', '_')}-{version}.dist-info"
        info.mkdir(parents=True)
        (info / "METADATA").write_text(f"Metadata-Version: 2.1\nName: {dist}\nVersion: {version}\n")
        lines = []
        for group, eps in entry_points.items():
            lines.append(f"[{group}]")
            lines += [f"{name} = {target}" for name, target in eps.items()]
        (info / "entry_points.txt").write_text("\n".join(lines) + "\n")
        for relative, text in (modules or {}).items():
            path = site / relative
            path.parent.mkdir(parents=True, exist_ok=True)
            path.write_text(textwrap.dedent(text))
        monkeypatch.syspath_prepend(str(site))
        return site

    return make


HULL_ONLY_METHOD = (
    "from sdx.specs import GeneratorSpec\n"
    "spec = GeneratorSpec(name='hull_only', seeder='hull', refiner='none', "
    "seeder_config={'distance': (0.01, 0.02)})\n"
)
"""A third-party generator that only seeds: a run of it takes seconds."""


@pytest.fixture
def run_folder(tmp_path, make_distribution):
    """A `sdx synth` run of the seed-only method on three boxes (allegro, 3 candidates each);
    returns (run folder, mesh folder)."""
    import trimesh

    from sdx.pipeline import SynthJob, run_synth

    make_distribution(
        "hull-only",
        {"sdx.generators": {"hull_only": "hull_only_mod:spec"}},
        {"hull_only_mod.py": HULL_ONLY_METHOD},
    )
    meshes = tmp_path / "meshes"
    meshes.mkdir()
    for i, size in enumerate((0.05, 0.06, 0.07)):
        trimesh.creation.box(extents=(size, 0.04, 0.03)).export(meshes / f"box_{i}.stl")
    run_synth(
        SynthJob(hand="allegro", method="hull_only", objects=str(meshes), n=3, seed=1),
        tmp_path / "run",
    )
    return tmp_path / "run", meshes
