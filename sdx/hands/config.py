"""hand.yaml: the grasping facts a URDF cannot say, parsed and validated (docs/hand-yaml.md).

`load_hand_config(path)` reads the hand.yaml and its URDF and checks every name it mentions
against the URDF, so that a `HandConfig` is always consistent. Every problem is a `ConfigError`
naming the file and the key.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from sdx.errors import ConfigError
from sdx.hands.urdf import UrdfModel, pose_matrix, read_urdf, wxyz_pose

FORMAT_VERSION = 1
HUMAN_FINGERS = ("thumb", "index", "middle", "ring", "little")
KEYPOINT_NAMES = (
    "wrist",
    "thumb_cmc",
    "thumb_mcp",
    "thumb_ip",
    "thumb_tip",
    "index_mcp",
    "index_pip",
    "index_dip",
    "index_tip",
    "middle_mcp",
    "middle_pip",
    "middle_dip",
    "middle_tip",
    "ring_mcp",
    "ring_pip",
    "ring_dip",
    "ring_tip",
    "little_mcp",
    "little_pip",
    "little_dip",
    "little_tip",
)
"""The 21 human-hand keypoints in MANO / OpenPose order."""

TOP_KEYS = {
    "format_version",
    "name",
    "side",
    "urdf",
    "package_root",
    "palm_link",
    "approach",
    "fingers_axis",
    "description",
    "coupling",
    "presets",
    "fingers",
    "fingertips",
    "contacts",
    "keypoints",
    "friction",
    "mass",
    "mount",
    "templates",
    "dexgraspbench",
    "ignore_collisions",
}
REQUIRED_KEYS = (
    "format_version",
    "name",
    "urdf",
    "palm_link",
    "approach",
    "fingers_axis",
    "presets",
    "fingers",
    "fingertips",
    "contacts",
)


@dataclass(frozen=True)
class Coupling:
    """q_joint = Σ ratio[a] · z_a + offset, for one dependent joint."""

    ratio: dict[str, float]
    offset: float


@dataclass(frozen=True)
class ContactPoint:
    link: str
    xyz: tuple[float, float, float]
    """Position in the link frame, m."""
    normal: tuple[float, float, float]
    """Outward unit normal in the link frame."""


@dataclass(frozen=True)
class AutoContacts:
    per_link: int
    """Points generated per link."""
    links: tuple[str, ...]
    palmar: dict[str, tuple[float, float, float]]
    """Per-link palmar direction overrides, in the link frame."""


@dataclass(frozen=True)
class DexGraspBenchLayout:
    """How DexGraspBench (and BODex, Dexonomy) store this hand's poses: a qpos of the root
    position, root quaternion (w, x, y, z) and the joints in its MJCF's order."""

    root_from_palm: np.ndarray
    """(4, 4) the sdx palm frame in the root frame of DexGraspBench's hand model."""
    joints: tuple[str, ...]
    """Every movable sdx joint, in DexGraspBench's qpos order."""
    flipped: frozenset[str]
    """Joints whose positive direction is the opposite in DexGraspBench's model."""


@dataclass(frozen=True)
class HandConfig:
    """A validated hand.yaml together with its URDF."""

    path: Path
    """The hand.yaml file."""
    name: str
    side: str
    """"right" or "left"."""
    urdf: UrdfModel
    palm_link: str
    approach: np.ndarray
    """(3,) unit vector in the palm frame: the direction the palm faces an object."""
    fingers_axis: np.ndarray
    """(3,) unit vector in the palm frame: the direction the fingers extend."""
    description: str
    coupling: dict[str, Coupling]
    presets: dict[str, dict[str, float]]
    """Preset name -> actuated joint values (rad); at least "open" and "closed"."""
    fingers: dict[str, tuple[str, ...]]
    """Human finger name -> this hand's links for that finger, proximal to distal."""
    fingertips: tuple[str, ...]
    contact_points: tuple[ContactPoint, ...]
    auto_contacts: AutoContacts | None
    keypoints: dict[str, tuple[str, tuple[float, float, float]]]
    """Keypoint name (from KEYPOINT_NAMES) -> (link, xyz in the link frame)."""
    friction: float
    """Coulomb friction hint for simulation."""
    mass: float | None
    """Total mass hint, kg."""
    mount: np.ndarray | None
    """(4, 4) palm pose in the arm's flange frame, or None."""
    templates: dict[str, Any]
    """Named grasp types for template-based generators (raw; validated by the generator)."""
    dexgraspbench: DexGraspBenchLayout | None = None
    """The hand's pose layout in DexGraspBench's grasp files, where the plugin declares it."""
    ignore_collisions: tuple[tuple[str, str], ...] = ()
    """Link pairs (a, b), a < b, whose collision shapes overlap by design and never collide."""

    @property
    def urdf_path(self) -> Path:
        return self.urdf.path

    @property
    def movable_joints(self) -> tuple[str, ...]:
        return tuple(j.name for j in self.urdf.joints if j.movable)


class _Reader:
    """Small helpers that raise ConfigErrors naming the file and key."""

    def __init__(self, path: Path):
        self.path = path

    def fail(self, key: str, message: str) -> ConfigError:
        return ConfigError(f"{self.path}: `{key}` {message}")

    def mapping(self, value: Any, key: str, allowed: set[str] | None = None) -> dict:
        if value is None:
            return {}
        if not isinstance(value, dict):
            raise self.fail(key, f"must be a mapping, got {type(value).__name__}.")
        if allowed is not None:
            unknown = sorted(set(value) - allowed)
            if unknown:
                raise self.fail(
                    key,
                    f"has unknown key {unknown[0]!r}; allowed keys: {', '.join(sorted(allowed))}.",
                )
        return value

    def number(self, value: Any, key: str) -> float:
        if (
            isinstance(value, bool)
            or not isinstance(value, (int, float))
            or not math.isfinite(value)
        ):
            raise self.fail(key, f"must be a finite number, got {value!r}.")
        return float(value)

    def vector(self, value: Any, key: str, unit: bool = False) -> np.ndarray:
        if not isinstance(value, (list, tuple)) or len(value) != 3:
            raise self.fail(key, f"must be a list of 3 numbers, got {value!r}.")
        vec = np.array([self.number(v, key) for v in value])
        if unit and abs(np.linalg.norm(vec) - 1.0) > 1e-3:
            raise self.fail(
                key, f"must be a unit vector; {list(value)} has length {np.linalg.norm(vec):.4f}."
            )
        return vec

    def link(self, value: Any, key: str, urdf: UrdfModel) -> str:
        if value not in urdf.links:
            raise self.fail(key, f"names link {value!r}, which is not in {urdf.path.name}.")
        return value

    def joint(self, value: Any, key: str, names: tuple[str, ...]) -> str:
        if value not in names:
            raise self.fail(
                key,
                f"names joint {value!r}, which is not a movable joint of the URDF "
                f"({', '.join(names)}).",
            )
        return value


def _looks_like_xml(path: Path) -> bool:
    with path.open("rb") as f:
        return f.read(256).lstrip().startswith(b"<")


def _urdf_file(r: _Reader, value: Any, folder: Path) -> Path:
    """The URDF a hand.yaml's `urdf` names: a path (relative to the hand.yaml, or absolute), or
    `{package: NAME, path: RELATIVE}`, a file inside an installed Python package."""
    if isinstance(value, str):
        return (folder / Path(value).expanduser()).resolve()
    entry = r.mapping(value, "urdf", {"package", "path"})
    if not isinstance(entry.get("package"), str) or not isinstance(entry.get("path"), str):
        raise r.fail("urdf", "must be a path, or {package: NAME, path: FILE in that package}.")
    import importlib.util

    try:
        found = importlib.util.find_spec(entry["package"])
    except (ImportError, ValueError):
        found = None
    if found is None or not found.submodule_search_locations:
        raise r.fail(
            "urdf.package",
            f"names Python package {entry['package']!r}, which is not installed; install it.",
        )
    file = Path(next(iter(found.submodule_search_locations))) / entry["path"]
    if not file.is_file():
        raise r.fail("urdf.path", f"names {file}, which is not in the installed package.")
    return file.resolve()


def load_hand_config(path: str | Path, overrides: dict[str, Any] | None = None) -> HandConfig:
    """Read and validate a hand.yaml and the URDF it names; `overrides` replaces top-level keys
    first (a plugin's variant of a hand, `HandSpec.overrides`)."""
    path = Path(path).expanduser().resolve()
    if not path.is_file():
        raise ConfigError(f"hand file {path} does not exist; give the path of a hand.yaml.")
    if path.suffix.lower() in (".urdf", ".xacro", ".xml") or _looks_like_xml(path):
        raise ConfigError(
            f"{path} is a URDF, not a hand.yaml; make a hand from it with "
            f"`sdx hands new NAME --urdf {path}`, then check the hand.yaml that writes."
        )
    try:
        raw = yaml.safe_load(path.read_text())
    except yaml.YAMLError as error:
        mark = getattr(error, "problem_mark", None)
        where = f" at line {mark.line + 1}" if mark is not None else ""
        problem = getattr(error, "problem", None) or "syntax error"
        raise ConfigError(
            f"{path} is not valid YAML ({problem}{where}); fix the syntax."
        ) from error
    r = _Reader(path)
    raw = r.mapping(raw, "(top level)", TOP_KEYS)
    raw = {**raw, **r.mapping(overrides or {}, "(overrides)", TOP_KEYS)}
    for key in REQUIRED_KEYS:
        if key not in raw:
            raise r.fail(key, "is required; see docs/hand-yaml.md.")
    if raw["format_version"] != FORMAT_VERSION:
        raise r.fail(
            "format_version",
            f"is {raw['format_version']!r}; this sdx reads version {FORMAT_VERSION}.",
        )
    name = raw["name"]
    if not isinstance(name, str) or not re.fullmatch(r"[a-z0-9_]+", name):
        raise r.fail("name", f"must be lowercase letters, digits and underscores, got {name!r}.")
    side = raw.get("side", "right")
    if side not in ("right", "left"):
        raise r.fail("side", f"must be 'right' or 'left', got {side!r}.")
    package_root = raw.get("package_root")
    if package_root is not None:
        if not isinstance(package_root, str):
            raise r.fail("package_root", "must be a folder path relative to the hand.yaml.")
        package_root = (path.parent / Path(package_root).expanduser()).resolve()
        if not package_root.is_dir():
            raise r.fail("package_root", f"names {package_root}, which is not a folder.")
    urdf = read_urdf(_urdf_file(r, raw["urdf"], path.parent), package_root)
    joints = tuple(j.name for j in urdf.joints if j.movable)

    palm_link = r.link(raw["palm_link"], "palm_link", urdf)
    approach = r.vector(raw["approach"], "approach", unit=True)
    fingers_axis = r.vector(raw["fingers_axis"], "fingers_axis", unit=True)

    coupling: dict[str, Coupling] = {}
    for joint, rule in r.mapping(raw.get("coupling"), "coupling").items():
        key = f"coupling.{joint}"
        r.joint(joint, key, joints)
        rule = r.mapping(rule, key, {"ratio", "offset"})
        ratio = {}
        for source, k in r.mapping(rule.get("ratio"), f"{key}.ratio").items():
            r.joint(source, f"{key}.ratio", joints)
            ratio[source] = r.number(k, f"{key}.ratio.{source}")
        if not ratio:
            raise r.fail(f"{key}.ratio", "must name at least one actuated joint.")
        coupling[joint] = Coupling(ratio, r.number(rule.get("offset", 0.0), f"{key}.offset"))
    # A URDF <mimic> is a coupling the hand.yaml need not repeat (its own entry wins); a joint
    # that mimics a mimic joint follows that joint's source.
    mimic = {j.name: j.mimic for j in urdf.joints if j.mimic is not None}
    declared = set(coupling)
    for joint, (source, multiplier, offset) in mimic.items():
        if joint in declared:
            continue
        seen = [joint]
        while source in mimic and source not in declared:
            if source in seen:
                raise ConfigError(
                    f"{urdf.path}: the <mimic> elements of joints {seen} follow each other in a "
                    "circle; make one of them mimic a joint that moves on its own."
                )
            seen.append(source)
            inner, inner_multiplier, inner_offset = mimic[source]
            source, multiplier, offset = (
                inner,
                multiplier * inner_multiplier,
                multiplier * inner_offset + offset,
            )
        coupling[joint] = Coupling({source: multiplier}, offset)
    for joint, rule in coupling.items():
        for source in rule.ratio:
            if source in coupling:
                raise r.fail(
                    f"coupling.{joint}.ratio",
                    f"names {source!r}, which is itself coupled; couple to actuated joints only.",
                )
    actuated = [j for j in joints if j not in coupling]

    presets: dict[str, dict[str, float]] = {}
    for preset, values in r.mapping(raw["presets"], "presets").items():
        values = r.mapping(values, f"presets.{preset}")
        presets[preset] = {}
        for joint, value in values.items():
            key = f"presets.{preset}.{joint}"
            if joint in coupling:
                raise r.fail(
                    key, f"sets coupled joint {joint!r}; presets list actuated joints only."
                )
            r.joint(joint, key, joints)
            value = r.number(value, key)
            j = urdf.joint(joint)
            if not j.lower - 1e-6 <= value <= j.upper + 1e-6:
                raise r.fail(key, f"is {value}, outside the joint's limits [{j.lower}, {j.upper}].")
            presets[preset][joint] = value
    for preset in ("open", "closed"):
        if preset not in presets:
            raise r.fail("presets", f"must define {preset!r}.")
    del actuated

    fingers = {}
    for finger, links in r.mapping(raw["fingers"], "fingers", set(HUMAN_FINGERS)).items():
        if not isinstance(links, list) or not links:
            raise r.fail(
                f"fingers.{finger}", "must be a non-empty list of links, proximal to distal."
            )
        fingers[finger] = tuple(r.link(link, f"fingers.{finger}", urdf) for link in links)
    if not fingers:
        raise r.fail("fingers", "must map at least one human finger to this hand's links.")

    if not isinstance(raw["fingertips"], list) or not raw["fingertips"]:
        raise r.fail("fingertips", "must be a non-empty list of links.")
    fingertips = tuple(r.link(link, "fingertips", urdf) for link in raw["fingertips"])

    contacts = r.mapping(raw["contacts"], "contacts", {"auto", "points"})
    points = []
    for i, item in enumerate(contacts.get("points") or []):
        key = f"contacts.points[{i}]"
        item = r.mapping(item, key, {"link", "xyz", "normal"})
        for field in ("link", "xyz", "normal"):
            if field not in item:
                raise r.fail(key, f"needs `{field}`.")
        points.append(
            ContactPoint(
                r.link(item["link"], f"{key}.link", urdf),
                tuple(r.vector(item["xyz"], f"{key}.xyz")),
                tuple(r.vector(item["normal"], f"{key}.normal", unit=True)),
            )
        )
    auto = None
    if contacts.get("auto") is not None:
        a = r.mapping(contacts["auto"], "contacts.auto", {"per_link", "links", "palmar"})
        per_link = a.get("per_link", 4)
        if isinstance(per_link, bool) or not isinstance(per_link, int) or per_link < 1:
            raise r.fail("contacts.auto.per_link", f"must be a positive integer, got {per_link!r}.")
        links = a.get("links")
        if not isinstance(links, list) or not links:
            raise r.fail("contacts.auto.links", "must be a non-empty list of links.")
        links = tuple(r.link(link, "contacts.auto.links", urdf) for link in links)
        for link in links:
            if not any(p.link == link for p in urdf.primitives):
                raise r.fail(
                    "contacts.auto.links",
                    f"names {link!r}, which has no collision primitives to put contacts on.",
                )
        palmar = {
            r.link(link, "contacts.auto.palmar", urdf): tuple(
                r.vector(v, f"contacts.auto.palmar.{link}", unit=True)
            )
            for link, v in r.mapping(a.get("palmar"), "contacts.auto.palmar").items()
        }
        auto = AutoContacts(per_link, links, palmar)
    if not points and auto is None:
        raise r.fail("contacts", "must give `auto` or `points` (a hand needs candidate contacts).")

    keypoints = {}
    for kp, spec in r.mapping(raw.get("keypoints"), "keypoints", set(KEYPOINT_NAMES)).items():
        spec = r.mapping(spec, f"keypoints.{kp}", {"link", "xyz"})
        if "link" not in spec:
            raise r.fail(f"keypoints.{kp}", "needs `link`.")
        keypoints[kp] = (
            r.link(spec["link"], f"keypoints.{kp}.link", urdf),
            tuple(r.vector(spec.get("xyz", [0, 0, 0]), f"keypoints.{kp}.xyz")),
        )
    keypoints = {kp: keypoints[kp] for kp in KEYPOINT_NAMES if kp in keypoints}

    friction = r.number(raw.get("friction", 0.8), "friction")
    if friction <= 0:
        raise r.fail("friction", f"must be positive, got {friction}.")
    mass = None if raw.get("mass") is None else r.number(raw["mass"], "mass")
    mount = None
    if raw.get("mount") is not None:
        m = r.mapping(raw["mount"], "mount", {"xyz", "rpy"})
        mount = pose_matrix(
            r.vector(m.get("xyz", [0, 0, 0]), "mount.xyz"),
            r.vector(m.get("rpy", [0, 0, 0]), "mount.rpy"),
        )
    description = raw.get("description", "")
    if not isinstance(description, str):
        raise r.fail("description", "must be a string.")
    ignored = raw.get("ignore_collisions") or []
    if not isinstance(ignored, list) or not all(
        isinstance(pair, list) and len(pair) == 2 for pair in ignored
    ):
        raise r.fail("ignore_collisions", "must be a list of [link, link] pairs.")
    ignore_collisions = tuple(
        tuple(sorted(r.link(link, "ignore_collisions", urdf) for link in pair)) for pair in ignored
    )

    return HandConfig(
        path=path,
        name=name,
        side=side,
        urdf=urdf,
        palm_link=palm_link,
        approach=approach,
        fingers_axis=fingers_axis,
        description=description,
        coupling=coupling,
        presets=presets,
        fingers=fingers,
        fingertips=fingertips,
        contact_points=tuple(points),
        auto_contacts=auto,
        keypoints=keypoints,
        friction=friction,
        mass=mass,
        mount=mount,
        templates=r.mapping(raw.get("templates"), "templates"),
        dexgraspbench=_dexgraspbench_layout(r, raw.get("dexgraspbench"), joints),
        ignore_collisions=ignore_collisions,
    )


def _dexgraspbench_layout(
    r: _Reader, raw: Any, joints: tuple[str, ...]
) -> DexGraspBenchLayout | None:
    if raw is None:
        return None
    raw = r.mapping(raw, "dexgraspbench", {"root_from_palm", "joints", "flipped"})
    for key in ("root_from_palm", "joints"):
        if key not in raw:
            raise r.fail(f"dexgraspbench.{key}", "is required; see docs/hand-yaml.md.")
    pose = r.mapping(raw["root_from_palm"], "dexgraspbench.root_from_palm", {"xyz", "quat"})
    quat = pose.get("quat", [1, 0, 0, 0])
    if not isinstance(quat, list) or len(quat) != 4:
        raise r.fail(
            "dexgraspbench.root_from_palm.quat", f"must be 4 numbers (w, x, y, z), got {quat!r}."
        )
    q = np.array([r.number(v, "dexgraspbench.root_from_palm.quat") for v in quat])
    if not np.linalg.norm(q) > 0:
        raise r.fail("dexgraspbench.root_from_palm.quat", "must not be zero.")
    matrix = wxyz_pose(r.vector(pose.get("xyz", [0, 0, 0]), "dexgraspbench.root_from_palm.xyz"), q)
    order = raw["joints"]
    if not isinstance(order, list):
        raise r.fail("dexgraspbench.joints", "must be a list of joint names.")
    order = tuple(r.joint(j, "dexgraspbench.joints", joints) for j in order)
    missing = [j for j in joints if j not in order]
    if missing or len(set(order)) != len(order):
        raise r.fail(
            "dexgraspbench.joints",
            f"must list every movable joint once; missing {missing}"
            if missing
            else "lists a joint twice.",
        )
    flipped = raw.get("flipped") or []
    if not isinstance(flipped, list):
        raise r.fail("dexgraspbench.flipped", "must be a list of joint names.")
    return DexGraspBenchLayout(
        matrix, order, frozenset(r.joint(j, "dexgraspbench.flipped", joints) for j in flipped)
    )
