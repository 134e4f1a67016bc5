"""`sdx hands new`: write a ready-to-install hand plugin folder.

From a user's URDF, the hand.yaml is drafted from the kinematic tree: the root is the palm, each
branch from it a finger, the last link with geometry on a branch its fingertip, the fingers'
direction and the closing direction measured by forward kinematics; the thumb is the finger
whose base stands apart from the row of the others, named from the end nearer the thumb; the
keypoints sit at each finger's last three joints and the far end of its tip link's geometry.
Every drafted value is marked in the file for the author to confirm. Without a URDF, a small two-finger example hand
written by sdx is used, so the flow can be tried end to end.
"""

from __future__ import annotations

import re
import shutil
from pathlib import Path

import numpy as np
import torch

from sdx.errors import UserError
from sdx.hands.config import HUMAN_FINGERS
from sdx.hands.meshes import resolve_mesh_path
from sdx.hands.urdf import read_urdf

EXAMPLE_URDF = """<?xml version="1.0"?>
<!-- A two-finger example hand written by sdx: palm faces +y, fingers extend along +z. -->
<robot name="{name}">
  <link name="palm">
    <inertial><origin xyz="0 0 0"/><mass value="0.3"/><inertia ixx="1e-4" iyy="1e-4" izz="1e-4" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0 0 0.04"/><geometry><box size="0.08 0.02 0.08"/></geometry></collision>
  </link>
{fingers}
</robot>
"""
EXAMPLE_FINGER = """  <link name="{f}_1">
    <inertial><origin xyz="0 0 0"/><mass value="0.03"/><inertia ixx="1e-5" iyy="1e-5" izz="1e-5" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0 0 0.02"/><geometry><cylinder radius="0.009" length="0.04"/></geometry></collision>
    <collision><origin xyz="0 0 0.04"/><geometry><sphere radius="0.009"/></geometry></collision>
  </link>
  <link name="{f}_2">
    <inertial><origin xyz="0 0 0"/><mass value="0.02"/><inertia ixx="1e-5" iyy="1e-5" izz="1e-5" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0 0 0.015"/><geometry><cylinder radius="0.008" length="0.03"/></geometry></collision>
    <collision><origin xyz="0 0 0.03"/><geometry><sphere radius="0.008"/></geometry></collision>
  </link>
  <joint name="{f}_joint_1" type="revolute">
    <parent link="palm"/><child link="{f}_1"/><origin xyz="{x} 0 0.09"/><axis xyz="-1 0 0"/>
    <limit lower="0" upper="1.6" effort="2" velocity="5"/>
  </joint>
  <joint name="{f}_joint_2" type="revolute">
    <parent link="{f}_1"/><child link="{f}_2"/><origin xyz="0 0 0.04"/><axis xyz="-1 0 0"/>
    <limit lower="0" upper="1.6" effort="1" velocity="5"/>
  </joint>
"""

PYPROJECT = """[build-system]
requires = ["setuptools>=68"]
build-backend = "setuptools.build_meta"

[project]
name = "sdx-hand-{dash}"
version = "0.1.0"
description = "{name} hand model for sdx"
requires-python = ">=3.10"
dependencies = ["sdx"]

[project.entry-points."sdx.hands"]
{name} = "{package}:spec"

[tool.setuptools]
packages = ["{package}"]

[tool.setuptools.package-data]
{package} = ["*.yaml", "*.urdf", "meshes/**/*", "retarget/*.sdx"]
"""

INIT = '''"""{name} hand for sdx."""

from pathlib import Path

from sdx.specs import HandSpec

spec = HandSpec(name="{name}", config=Path(__file__).parent / "hand.yaml", description="{description}")
'''

README = """# {name}

A hand plugin for sdx, created by `sdx hands new`.

- Model: `{package}/{urdf}` ({source}).
- Grasping facts: `{package}/hand.yaml` (schema: sdx docs/hand-yaml.md). Values marked `# check`
  were drafted from the kinematic tree by forward kinematics; confirm them.
- How the model was derived: (say where the kinematic numbers come from, and cite the source).

Try it without installing: `sdx hands check {package}/hand.yaml`.
Install it: `pip install -e .`, then `sdx hands list` shows `{name}`.
Test it: `pytest tests/`.
"""

TEST = '''"""Conformance and size of the {name} hand (written by `sdx hands new`)."""

from pathlib import Path

from sdx.hands import load_hand
from sdx.testing import assert_hand_conforms

HAND_YAML = str(Path(__file__).resolve().parents[1] / "{package}" / "hand.yaml")


def test_conforms_to_sdx():
    assert_hand_conforms(HAND_YAML)


def test_joint_counts():
    hand = load_hand(HAND_YAML)
    assert (hand.dof, hand.actuated_dof) == ({dof}, {actuated})
'''


def _fingers_from_tree(urdf) -> list[list[str]]:
    """Branches of the kinematic tree from the root, each a list of links with geometry."""
    children: dict[str, list[str]] = {}
    for j in urdf.joints:
        children.setdefault(j.parent, []).append(j.child)
    has_geometry = {p.link for p in urdf.primitives}
    chains = []

    def walk(link: str, chain: list[str]) -> None:
        chain = chain + ([link] if link in has_geometry else [])
        if not children.get(link):
            if chain:
                chains.append(chain)
            return
        for child in children[link]:
            walk(child, chain)

    for child in children.get(urdf.root, []):
        walk(child, [])
    return chains


def _name_fingers(bases: np.ndarray, tips: np.ndarray) -> list[str]:
    """Human finger names for chains whose bases (first links with geometry) and tips lie at
    `bases` and `tips` (n, 3), palm frame, open hand. With four or five, the thumb is the chain
    without which the other bases lie closest to a line (a row of knuckles); with three, the one
    whose tip lies farthest from the line through the other two (it opposes them); the others
    are named index, middle, ... from the end of the row whose tip is nearer the thumb's tip.
    With one or two, tree order."""
    count = len(bases)
    if count < 3:
        return list(HUMAN_FINGERS[:count])

    def off_row(i: int) -> float:
        """How far the others are from a line without base i. With three fingers two bases
        always make a line (and a gripper's knuckles may all lie on one): then minus how far
        tip i is from the line through the other two tips."""
        if count == 3:
            others = np.delete(tips, i, axis=0)
            direction = (others[1] - others[0]) / (np.linalg.norm(others[1] - others[0]) or 1.0)
            offset = tips[i] - others[0]
            return -float(np.linalg.norm(offset - (offset @ direction) * direction))
        others = np.delete(bases, i, axis=0)
        return float(np.linalg.svd(others - others.mean(0), compute_uv=False)[1:].sum())

    thumb = min(range(count), key=off_row)
    rest = [i for i in range(count) if i != thumb]
    centre = bases[rest].mean(0)
    direction = np.linalg.svd(bases[rest] - centre)[2][0]
    along = {i: float((bases[i] - centre) @ direction) for i in rest}
    row = sorted(rest, key=along.get)
    if np.linalg.norm(tips[row[-1]] - tips[thumb]) < np.linalg.norm(tips[row[0]] - tips[thumb]):
        row.reverse()
    names = [""] * count
    names[thumb] = "thumb"
    for name, i in zip(HUMAN_FINGERS[1:], row, strict=False):
        names[i] = name
    return names


KEYPOINT_JOINTS = {"thumb": ("cmc", "mcp", "ip"), "other": ("mcp", "pip", "dip")}
"""The human joints a finger's last three movable joints are drafted as."""


def _draft_keypoints(urdf, chains, names, poses, fingers_axis) -> list[str]:
    """hand.yaml lines for keypoints drafted from the tree and the geometry: a finger's last
    three movable joints (at their child links' origins), its tip the point of the tip link's
    geometry farthest from the last joint, the wrist the palm geometry's far end against
    `fingers_axis`."""
    from sdx.hands.primitives import sample_surface

    def samples(link: str) -> np.ndarray:
        """Surface samples of `link`'s geometry in its own frame."""
        parts = [
            sample_surface(p, 0.003)[0] @ p.origin[:3, :3].T + p.origin[:3, 3]
            for p in urdf.primitives
            if p.link == link
        ]
        return np.concatenate(parts) if parts else np.zeros((1, 3))

    def local(link: str, point: np.ndarray) -> str:
        xyz = np.linalg.solve(poses[link], np.append(point, 1.0))[:3]
        return "[" + ", ".join(f"{v:.4f}" if abs(v) > 5e-5 else "0" for v in xyz) + "]"

    parent_joint = {j.child: j for j in urdf.joints}
    palm = samples(urdf.root)
    centre = palm.mean(0)
    wrist = centre + ((palm - centre) @ fingers_axis).min() * fingers_axis
    lines = [f"  wrist: {{link: {urdf.root}, xyz: {local(urdf.root, wrist)}}}   # check"]
    for chain, finger in zip(chains, names, strict=True):
        links, link = [], chain[-1]
        while link in parent_joint and link != urdf.root:  # movable joints, tip to root
            joint = parent_joint[link]
            if joint.movable:
                links.insert(0, joint.child)
            link = joint.parent
        kinds = KEYPOINT_JOINTS["thumb" if finger == "thumb" else "other"]
        for kind, child in zip(kinds[::-1], links[::-1], strict=False):
            lines.append(f"  {finger}_{kind}: {{link: {child}, xyz: [0, 0, 0]}}   # check")
        tip_link = chain[-1]
        points = samples(tip_link) @ poses[tip_link][:3, :3].T + poses[tip_link][:3, 3]
        last = poses[links[-1]][:3, 3] if links else poses[tip_link][:3, 3]
        tip = points[np.argmax(np.linalg.norm(points - last, axis=1))]
        lines.append(f"  {finger}_tip: {{link: {tip_link}, xyz: {local(tip_link, tip)}}}   # check")
    return lines


def draft_hand_yaml(name: str, urdf_file: str, urdf) -> tuple[str, int, int]:
    """The text of a drafted hand.yaml for `urdf`, its number of movable joints and of actuated
    joints (those without a URDF <mimic>, which sdx reads as couplings)."""
    chains = _fingers_from_tree(urdf)
    if not chains:
        raise UserError(
            f"{urdf.path}: no links with collision geometry hang below the root "
            f"{urdf.root!r}; add collisions to the finger links."
        )
    if len(chains) > len(HUMAN_FINGERS):
        raise UserError(
            f"{urdf.path}: found {len(chains)} fingers; sdx maps at most five onto human fingers."
        )
    chain = urdf.chain()
    names = chain.get_joint_parameter_names()
    limits = {j.name: (j.lower, j.upper) for j in urdf.joints}
    lo = np.array([limits[n][0] for n in names])
    hi = np.array([limits[n][1] for n in names])
    zero = np.clip(np.zeros(len(names)), lo, hi)
    closing = np.where(hi > 0, 0.6 * hi, 0.6 * lo)
    closing = np.clip(np.where(np.abs(closing) < 1e-9, lo + 0.6 * (hi - lo), closing), lo, hi)

    def link_poses(q: np.ndarray) -> dict[str, np.ndarray]:
        frames = chain.forward_kinematics(torch.tensor(q[None]))
        palm_inv = torch.linalg.inv(frames[urdf.root].get_matrix()[0])
        return {link: (palm_inv @ frames[link].get_matrix()[0]).numpy() for link in frames}

    def tip_positions(q: np.ndarray) -> np.ndarray:
        poses = link_poses(q)
        return np.stack([poses[c[-1]][:3, 3] for c in chains])

    open_tips = tip_positions(zero)
    fingers_axis = open_tips.mean(0)
    fingers_axis = fingers_axis / (np.linalg.norm(fingers_axis) or 1.0)
    moved = (tip_positions(np.clip(zero + 0.3 * np.sign(closing - zero), lo, hi)) - open_tips).mean(
        0
    )
    approach = moved - (moved @ fingers_axis) * fingers_axis
    if np.linalg.norm(approach) < 1e-6:
        approach = np.cross(
            fingers_axis, [1.0, 0, 0] if abs(fingers_axis[0]) < 0.9 else [0, 1.0, 0]
        )
    approach = approach / np.linalg.norm(approach)

    def vec(v: np.ndarray) -> str:
        return "[" + ", ".join(f"{x:.3f}" if abs(x) > 5e-4 else "0" for x in v) + "]"

    poses = link_poses(zero)
    finger_names = _name_fingers(
        np.stack([poses[c[0]][:3, 3] for c in chains]),
        np.stack([poses[c[-1]][:3, 3] for c in chains]),
    )
    order = sorted(range(len(chains)), key=lambda i: HUMAN_FINGERS.index(finger_names[i]))
    finger_lines = "\n".join(f"  {finger_names[i]}: [{', '.join(chains[i])}]" for i in order)
    keypoint_lines = "\n".join(_draft_keypoints(urdf, chains, finger_names, poses, fingers_axis))
    mimics = {j.name for j in urdf.joints if j.mimic is not None}
    closed = ", ".join(
        f"{n}: {v:.3f}" for n, v in zip(names, closing, strict=True) if n not in mimics
    )
    geometry_links = [p.link for p in urdf.primitives]
    contact_links = list(dict.fromkeys(geometry_links))
    text = f"""# {name}: drafted by `sdx hands new` from {urdf_file}. Confirm every line marked `# check`.
format_version: 1
name: {name}
side: right        # check
urdf: {urdf_file}
palm_link: {urdf.root}
approach: {vec(approach)}        # check: palm normal, measured from how the fingertips move when closing
fingers_axis: {vec(fingers_axis)}        # check: mean direction from the palm to the fingertips

presets:
  open: {{}}          # every joint at 0 (clamped into its limits)
  closed: {{{closed}}}        # check: 60% of the way to each joint's closing limit

fingers:           # check: the thumb is the finger set apart from the row of the others
{finger_lines}
fingertips: [{", ".join(chains[i][-1] for i in order)}]

contacts:
  auto:
    per_link: 4
    links: [{", ".join(contact_links)}]

keypoints:         # check: a finger's last three joints, its tip the far end of its last link
{keypoint_lines}

friction: 0.8
"""
    return text, len(names), len(names) - len(mimics)


def _palm_link(urdf) -> str:
    """The link where the fingers branch: the deepest common ancestor of the fingertips (the
    root unless a flange, base or wrist links come first)."""
    parent = {j.child: j.parent for j in urdf.joints}

    def ancestry(link: str) -> list[str]:
        path = [link]
        while path[-1] in parent:
            path.append(parent[path[-1]])
        return path[::-1]

    paths = [ancestry(chain[-1]) for chain in _fingers_from_tree(urdf)]
    if len(paths) < 2:  # one finger: nothing branches
        return urdf.root
    palm = urdf.root
    for links in zip(*paths, strict=False):
        if len(set(links)) > 1:
            break
        palm = links[0]
    return palm


def _cut_above(urdf_file: Path, palm: str) -> list[str]:
    """Rewrite the URDF copy at `urdf_file` with `palm` as its root: the links above it (and
    anything else hanging from them) and their joints are left out. Returns the names of the
    movable joints left out."""
    from xml.etree import ElementTree

    tree = ElementTree.parse(urdf_file)
    robot = tree.getroot()
    joints = robot.findall("joint")
    children: dict[str, list[str]] = {}
    for joint in joints:
        children.setdefault(joint.find("parent").get("link"), []).append(
            joint.find("child").get("link")
        )
    keep, frontier = {palm}, [palm]
    while frontier:
        for child in children.get(frontier.pop(), []):
            keep.add(child)
            frontier.append(child)
    dropped = []
    for joint in joints:
        if joint.find("parent").get("link") not in keep:  # above the palm, or into it
            if joint.get("type") != "fixed":
                dropped.append(joint.get("name"))
            robot.remove(joint)
    for link in robot.findall("link"):
        if link.get("name") not in keep:
            robot.remove(link)
    tree.write(urdf_file, encoding="unicode", xml_declaration=False)
    return dropped


def _copy_urdf(urdf_path: Path, package: Path, package_root: Path | None) -> int:
    """Copy the URDF into `package` with every mesh it names, under `package/meshes/`, the
    filenames in the copy rewritten to match; returns the number of mesh files copied.

    A mesh inside the URDF's folder keeps its path below it; any other (`package://`, absolute,
    outside) goes to `meshes/<file name>`, numbered where two names clash.
    """
    text = urdf_path.read_text()
    names = dict.fromkeys(re.findall(r"<mesh\b[^>]*\bfilename\s*=\s*[\"']([^\"']+)[\"']", text))
    taken: set[Path] = set()
    renamed: dict[str, str] = {}
    for filename in names:
        source = resolve_mesh_path(urdf_path, filename, package_root)
        if source is None:  # read_urdf has refused missing meshes already
            continue
        try:
            relative = source.relative_to(urdf_path.parent.resolve())
            target = relative if relative.parts[0] == "meshes" else Path("meshes") / relative
        except ValueError:
            target = Path("meshes") / source.name
        stem, number = target, 1
        while target in taken:
            number += 1
            target = stem.with_name(f"{stem.stem}_{number}{stem.suffix}")
        taken.add(target)
        (package / target).parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(source, package / target)
        renamed[filename] = target.as_posix()
    # One pass, so that a new name equal to another mesh's old name is not renamed again.
    pattern = r"(filename\s*=\s*[\"'])([^\"']+)([\"'])"
    text = re.sub(
        pattern, lambda m: m.group(1) + renamed.get(m.group(2), m.group(2)) + m.group(3), text
    )
    (package / urdf_path.name).write_text(text)
    return len(taken)


def _overlapping_pairs(hand_yaml: Path) -> list[tuple[str, str]]:
    """Link pairs whose collision shapes overlap by more than the check's tolerance at the open
    preset (the drafted hand's), sorted."""
    from sdx.hands.check import SELF_COLLISION_TOLERANCE
    from sdx.hands.config import load_hand_config
    from sdx.hands.model import Hand

    hand = Hand(load_hand_config(hand_yaml), dtype=torch.float64)
    state = hand.forward_kinematics(hand.joints_from_actuated(hand.preset("open")[None]))
    distance = hand._primitive_distances(state, state.surface_points)[0]
    distance = distance.masked_fill(~hand._self_collision_mask, float("inf"))
    deep = (distance < -SELF_COLLISION_TOLERANCE).nonzero().tolist()
    links = hand._surface_link.tolist()
    return sorted({tuple(sorted((hand.links[links[s]], hand.primitive_links[p]))) for s, p in deep})


def create_hand_plugin(
    name: str, out_dir: Path, urdf_path: Path | None = None, package_root: Path | None = None
) -> Path:
    """Write the plugin folder `out_dir/<name>/` and return it. Refuses to overwrite anything.

    From a URDF, the plugin holds a copy of it and of every mesh it names (`package://` names
    resolved against `package_root` and the folders above the URDF).
    """
    if not re.fullmatch(r"[a-z][a-z0-9_]*", name):
        raise UserError(
            f"hand name {name!r} must start with a letter and use lowercase letters, digits "
            "and underscores (e.g. 'my_hand')."
        )
    root = out_dir / name
    if root.exists():
        raise UserError(f"{root} already exists; choose another name or --out directory.")
    package = f"sdx_hand_{name}"
    if urdf_path is not None:
        urdf_path = urdf_path.expanduser().resolve()
        urdf = read_urdf(urdf_path, package_root)  # validates before anything is written
        urdf_file = urdf_path.name
        source = f"copied from {urdf_path}"
        if any(p.kind == "mesh" for p in urdf.primitives):
            source += ", with its meshes under meshes/"
    else:
        urdf_file = f"{name}.urdf"
        source = "the two-finger example hand written by sdx"
        urdf = None
    staging = out_dir / f".{name}.partial"
    if staging.exists():
        shutil.rmtree(staging)
    try:
        pkg = staging / package
        pkg.mkdir(parents=True)
        (staging / "tests").mkdir()
        cut = ""
        if urdf is not None:
            _copy_urdf(urdf_path, pkg, package_root)
            palm = _palm_link(urdf)
            if palm != urdf.root:
                dropped = _cut_above(pkg / urdf_file, palm)
                cut = (
                    f"; the copy starts at `{palm}`, where the fingers branch: the links above it"
                    + (f" and their joints {', '.join(dropped)}" if dropped else "")
                    + " are left out (sdx's wrist pose is the palm's)"
                )
        else:
            fingers = "".join(
                EXAMPLE_FINGER.format(f=f, x=x)
                for f, x in (("finger_a", 0.02), ("finger_b", -0.02))
            )
            (pkg / urdf_file).write_text(EXAMPLE_URDF.format(name=name, fingers=fingers))
        urdf = read_urdf(pkg / urdf_file)
        hand_yaml, dof, actuated = draft_hand_yaml(name, urdf_file, urdf)
        (pkg / "hand.yaml").write_text(hand_yaml)
        overlapping = _overlapping_pairs(pkg / "hand.yaml")
        if overlapping:
            pairs = ", ".join(f"[{a}, {b}]" for a, b in overlapping)
            (pkg / "hand.yaml").write_text(
                hand_yaml + "# check: these links' shapes overlap at the open preset; if by design"
                " (a joint's housing), keep them here, else fix the geometry\n"
                f"ignore_collisions: [{pairs}]\n"
            )
        (pkg / "__init__.py").write_text(INIT.format(name=name, description=f"{name} hand"))
        (staging / "pyproject.toml").write_text(
            PYPROJECT.format(name=name, dash=name.replace("_", "-"), package=package)
        )
        (staging / "README.md").write_text(
            README.format(name=name, package=package, urdf=urdf_file, source=source + cut)
        )
        (staging / "tests" / f"test_{name}.py").write_text(
            TEST.format(name=name, package=package, dof=dof, actuated=actuated)
        )
        staging.rename(root)
    finally:
        if staging.exists():
            shutil.rmtree(staging)
    return root
