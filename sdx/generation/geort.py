"""GeoRT's learned retargeting map g_ψ: human fingertip positions to a robot hand's finger joints.

GeoRT (Yin et al. 2025, facebookresearch/GeoRT) learns, per robot hand, one small network per
finger that maps the human fingertip (in the hand frame) to that finger's joints. It needs no
paired data: five losses over a set of human hand poses shape the map (`geort/trainer.py`
L276-335):

- **direction** L_dir: a small motion of a human fingertip moves the robot fingertip the same way
  (cosine of the two displacements, steps of 1-11 mm);
- **coverage** L_cov: the robot fingertips the map reaches cover the robot's own fingertip
  workspace (chamfer distance to fingertips at uniformly drawn joints, per finger);
- **flatness** L_flat: the map is locally flat (second difference over ±2 mm);
- **pinch** L_pinch: human fingertips closer than 1.5 cm map to robot fingertips that touch
  (sdx tests the 1.5 cm, and takes the perturbation steps of the other losses, on the human
  fingertips already scaled to the robot's size; GeoRT on the raw human ones);
- **self-collision** L_self: the robot fingers do not overlap (sdx's sphere self-collision;
  GeoRT's trainer leaves this term at weight 0, "integration pending", L226 and L328).

sdx trains through the hand's exact differentiable forward kinematics where GeoRT trains a neural
FK first (`get_robot_neural_fk_model`), and on fingertips of the sdx human hand at joint angles
drawn uniformly in its ranges, where GeoRT uses a motion-capture recording of one person's free
hand motion (`data/human_alex.npy`). Each parameter's source is in docs/methods.md.

A trained map is stored per hand, keyed by a fingerprint of the hand's kinematics and the
training config: read from the hand plugin's folder (`retarget/KEY.sdx`, shipped for the
built-in hands), else from the user cache (`$SDX_CACHE`), else trained (90-200 s on an idle
two-core machine) and cached.

    >>> g = geort_map(hand)                       # trained once per hand, then cached
    >>> z = g(robot_frame_tips(hand, human_local_keypoints))   # (n, A) actuated joints
"""

from __future__ import annotations

import hashlib
import json
import logging
import time
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np
import torch
from torch import nn

from sdx.errors import UserError
from sdx.generation.components import config_record
from sdx.hands.config import HUMAN_FINGERS

log = logging.getLogger(__name__)

GEORT_VERSION = "1"
"""Bumped whenever training would give another map for the same hand and config: a change of
the training code, of sdx's human hand model, or of the hand code it trains through (FK, the
sphere cover, `terms.self_collision`), none of which the key hashes."""


@dataclass(frozen=True)
class GeoRTConfig:
    """Training settings of g_ψ; sources in docs/methods.md ("Retargeting")."""

    hidden: int = 128
    """Width of each finger's two hidden layers (model.py L21-31)."""
    steps: int = 1500
    """AdamW steps (GeoRT: 200 epochs of 25 batches of 2048, trainer.py L221 and L264-269)."""
    batch: int = 256
    """Human poses per step (GeoRT 2048)."""
    lr: float = 1e-3
    """AdamW learning rate (GeoRT 1e-4 at 8x the batch and 3.3x the steps, trainer.py L217)."""
    w_direction: float = 1.0
    """λ_dir (unweighted in trainer.py L331)."""
    w_coverage: float = 80.0
    """λ_cov (`w_chamfer`, trainer.py L224)."""
    w_flatness: float = 0.1
    """λ_flat (`w_curvature`, trainer.py L225)."""
    w_pinch: float = 1.0
    """λ_pinch (trainer.py L227)."""
    w_self: float = 1.0
    """λ_self on Σ sphere overlap (m); GeoRT 0 (not integrated, L226). sdx's: a 1 cm overlap
    costs what a chamfer distance of 1.25e-4 m² (about 8 mm each way) on one finger does."""
    pinch_distance: float = 0.015
    """m: human fingertips closer than this count as a pinch (trainer.py L284)."""
    flatness_step: float = 0.002
    """m, the perturbation of the flatness loss (trainer.py L290)."""
    direction_step: tuple[float, float] = (0.001, 0.011)
    """m, range of the direction loss's perturbations (trainer.py L309)."""
    robot_samples: int = 100_000
    """Uniform joint draws making the robot's fingertip workspace (trainer.py L71)."""
    coverage_samples: int = 1024
    """Workspace points per finger and step in the chamfer distance (GeoRT 2048, trainer.py L300)."""
    human_samples: int = 50_000
    """Human poses trained on (dataset.py L21, `resample_to`)."""
    seed: int = 0


class FingerMaps(nn.Module):
    """g_ψ: (n, F, 3) fingertips in the robot palm frame -> (n, A) actuated joints.

    One network per finger, 3 -> hidden -> hidden -> the finger's joints (LeakyReLU, batch norm,
    tanh onto the joint range), as GeoRT's `IKModel`; joints of no finger stay at the open preset.
    """

    def __init__(self, joints: list[list[int]], lower, upper, rest, hidden: int):
        super().__init__()
        self.joints = joints
        self.nets = nn.ModuleList(
            nn.Sequential(
                nn.Linear(3, hidden),
                nn.LeakyReLU(),
                nn.BatchNorm1d(hidden),
                nn.Linear(hidden, hidden),
                nn.LeakyReLU(),
                nn.BatchNorm1d(hidden),
                nn.Linear(hidden, len(j)),
                nn.Tanh(),
            )
            for j in joints
        )
        self.register_buffer("lower", torch.as_tensor(lower, dtype=torch.float32))
        self.register_buffer("upper", torch.as_tensor(upper, dtype=torch.float32))
        self.register_buffer("rest", torch.as_tensor(rest, dtype=torch.float32))

    def forward(self, tips: torch.Tensor) -> torch.Tensor:
        tips = tips.to(self.lower.dtype)
        z = self.rest.expand(len(tips), -1).clone()
        for finger, (net, joints) in enumerate(zip(self.nets, self.joints, strict=True)):
            index = torch.as_tensor(joints)
            unit = net(tips[:, finger])  # in (-1, 1)
            low, high = self.lower[index], self.upper[index]
            z[:, index] = torch.minimum(
                torch.maximum(low + 0.5 * (unit + 1) * (high - low), low), high
            )
        return z  # clamped: a saturated tanh can land one float step past a bound


@dataclass(frozen=True)
class HandFrame:
    """How human fingertips enter a robot's palm frame: scaled about the human wrist to the
    robot's size (`hand_scale`), turned so the human's approach and fingers axes meet the robot's
    (hand.yaml `approach`, `fingers_axis`), the human wrist on the robot's wrist keypoint."""

    fingers: tuple[str, ...]
    """Human fingers the robot has a moving fingertip keypoint for, in hand order."""
    joints: tuple[tuple[int, ...], ...]
    """Per finger, the actuated joints (indices) that move it: what its network outputs."""
    human_tips: tuple[int, ...]
    """Their fingertip indices among the 21 human keypoints."""
    robot_tips: tuple[int, ...]
    """Their fingertip keypoints among the robot's."""
    scale: float
    rotation: torch.Tensor
    """(3, 3) palm <- human hand frame."""
    wrist: torch.Tensor
    """(3,) the robot's wrist keypoint in its palm frame at zero joints."""

    def tips(self, human_local: torch.Tensor) -> torch.Tensor:
        """(n, 21, 3) human keypoints in the human hand frame -> (n, F, 3) fingertips in the palm frame."""
        tips = human_local[:, list(self.human_tips)].to(self.rotation)
        return self.scale * tips @ self.rotation.T + self.wrist


def hand_frame(hand, human) -> HandFrame:
    from sdx.generation.retarget import TIP_INDEX, finger_joint_map, hand_scale, palm_axes

    joints = finger_joint_map(hand)
    fingers = tuple(
        f for f in HUMAN_FINGERS if f"{f}_tip" in hand.keypoint_names and joints.get(f)
    )  # fingers with a fingertip that some actuated joint moves
    dtype = torch.float64
    robot = palm_axes(
        torch.as_tensor(hand.config.approach, dtype=dtype),
        torch.as_tensor(hand.config.fingers_axis, dtype=dtype),
    )
    human_axes = palm_axes(human.approach_local.to(dtype), human.fingers_axis_local.to(dtype))
    zero = hand.forward_kinematics(torch.zeros(1, hand.dof, dtype=hand.dtype)).keypoints[0]
    return HandFrame(
        fingers=fingers,
        joints=tuple(tuple(joints[f]) for f in fingers),
        human_tips=tuple(TIP_INDEX[f] for f in fingers),
        robot_tips=tuple(hand.keypoint_names.index(f"{f}_tip") for f in fingers),
        scale=hand_scale(hand, human),
        rotation=robot @ human_axes.T,
        wrist=zero[hand.keypoint_names.index("wrist")].to(dtype),
    )


def hand_fingerprint(hand) -> str:
    """SHA-256 of what g_ψ depends on, from the hand's files as parsed (not from FK or other
    floats computed here, whose rounding differs between machines): the URDF text, the
    collision meshes' content keys (their hulls, from trimesh), and the hand.yaml's palm, axes,
    coupling, open preset, fingers, keypoints and ignored collision pairs."""
    cfg = hand.config
    parts = {
        "urdf": hashlib.sha256(cfg.urdf.text.encode()).hexdigest(),
        "meshes": [p.mesh.key for p in cfg.urdf.primitives if p.mesh is not None],
        "palm": cfg.palm_link,
        "approach": np.asarray(cfg.approach).tolist(),
        "fingers_axis": np.asarray(cfg.fingers_axis).tolist(),
        "coupling": {k: [c.ratio, c.offset] for k, c in sorted(cfg.coupling.items())},
        "open": cfg.presets["open"],
        "fingers": {k: list(v) for k, v in cfg.fingers.items()},
        "keypoints": {k: [link, list(xyz)] for k, (link, xyz) in cfg.keypoints.items()},
        "ignore_collisions": [list(pair) for pair in cfg.ignore_collisions],
    }
    return hashlib.sha256(json.dumps(parts, sort_keys=True).encode()).hexdigest()


def _untrained_map(hand, frame: HandFrame, config: GeoRTConfig) -> FingerMaps:
    return FingerMaps(
        [list(j) for j in frame.joints],
        hand.actuated_lower.float(),
        hand.actuated_upper.float(),
        hand.preset("open").float(),
        config.hidden,
    )


def human_training_tips(human, frame: HandFrame, count: int, generator) -> torch.Tensor:
    """(count, F, 3) human fingertips in the palm frame at joint angles drawn uniformly in the
    human hand's ranges."""
    lower, upper = human.lower.double(), human.upper.double()
    angles = lower + torch.rand(count, len(lower), generator=generator, dtype=torch.float64) * (
        upper - lower
    )
    with torch.no_grad():
        return frame.tips(human.local_keypoints(angles.to(human.dtype)).double()).float()


def robot_workspace(hand, frame: HandFrame, count: int, generator) -> torch.Tensor:
    """(count, F, 3) the robot's fingertips at actuated joints drawn uniformly in their ranges."""
    lower, upper = hand.actuated_lower.double(), hand.actuated_upper.double()
    out = []
    with torch.no_grad():
        for start in range(0, count, 4096):
            n = min(4096, count - start)
            z = lower + torch.rand(n, len(lower), generator=generator, dtype=torch.float64) * (
                upper - lower
            )
            state = hand.forward_kinematics(hand.joints_from_actuated(z.to(hand.dtype)))
            out.append(state.keypoints[:, list(frame.robot_tips)].float())
    return torch.cat(out)


def _chamfer(points: torch.Tensor, target: torch.Tensor) -> torch.Tensor:
    """Mean squared nearest distance both ways between (n, 3) and (m, 3) (GeoRT's loss.py)."""
    squared = torch.cdist(points, target).square()
    return squared.min(1).values.mean() + squared.min(0).values.mean()


def train_geort(hand, config: GeoRTConfig | None = None) -> tuple[FingerMaps, dict]:
    """Train g_ψ for `hand` (deterministic for a seed on one machine); returns it (eval mode) and
    each weighted loss every 100 steps and at the last."""
    from sdx.generation import terms
    from sdx.hands.model import HandState
    from sdx.human import HumanHand

    config = config or GeoRTConfig()
    human = HumanHand(dtype=torch.float64)
    frame = hand_frame(hand, human)
    generator = torch.Generator().manual_seed(config.seed)
    if not frame.joints:
        raise UserError(
            f"hand {hand.name!r} has no fingertip keypoint that an actuated joint moves "
            f"({hand.config.path}); GeoRT's map needs `keypoints` NAME_tip on moving fingers."
        )
    with (
        torch.random.fork_rng()
    ):  # the networks' initial weights, without touching the caller's RNG
        torch.manual_seed(config.seed)
        model = _untrained_map(hand, frame, config)
    human_tips = human_training_tips(human, frame, config.human_samples, generator)
    workspace = robot_workspace(hand, frame, config.robot_samples, generator)
    optimizer = torch.optim.AdamW(model.parameters(), lr=config.lr)
    tip_index = list(frame.robot_tips)
    fingers = len(frame.fingers)
    pairs = [(i, j) for i in range(fingers) for j in range(i + 1, fingers)]
    n = config.batch
    history: list[dict[str, float]] = []
    for step in range(config.steps):
        rows = torch.randint(0, len(human_tips), (n,), generator=generator)
        point = human_tips[rows]
        unit = torch.nn.functional.normalize(torch.randn(point.shape, generator=generator), dim=-1)
        flat_step = config.flatness_step * unit
        lo, hi = config.direction_step
        unit2 = torch.nn.functional.normalize(torch.randn(point.shape, generator=generator), dim=-1)
        moved = point + unit2 * (lo + (hi - lo) * torch.rand(n, 1, 1, generator=generator))
        # Four separate calls, as GeoRT's trainer (batch norm statistics per call), one FK.
        z = torch.cat([model(p) for p in (point, point + flat_step, point - flat_step, moved)])
        state = hand.forward_kinematics(hand.joints_from_actuated(z.to(hand.dtype)))
        tips = state.keypoints[:, tip_index].float().reshape(4, n, len(tip_index), 3)
        out, plus, minus, out_moved = tips
        direction = (
            -(
                torch.nn.functional.normalize((moved - point).reshape(-1, 3), dim=-1, eps=1e-5)
                * torch.nn.functional.normalize((out_moved - out).reshape(-1, 3), dim=-1, eps=1e-5)
            )
            .sum(-1)
            .mean()
        )
        flatness = (plus + minus - 2 * out).square().mean()
        pick = torch.randint(0, len(workspace), (config.coverage_samples,), generator=generator)
        coverage = torch.stack(
            [_chamfer(out[:, f], workspace[pick, f]) for f in range(len(tip_index))]
        ).sum()
        pinch = torch.zeros(())
        for i, j in pairs:
            mask = ((point[:, i] - point[:, j]).norm(dim=-1) < config.pinch_distance).float()
            gap = (out[:, i] - out[:, j]).square().sum(-1)
            pinch = pinch + (mask * gap).sum() / (mask.sum() + 1e-7)
        unperturbed = HandState(hand, state.link_matrices[:n], state.joints[:n])
        own = terms.self_collision(hand, unperturbed).float().mean()
        parts = {
            "direction": config.w_direction * direction,
            "coverage": config.w_coverage * coverage,
            "flatness": config.w_flatness * flatness,
            "pinch": config.w_pinch * pinch,
            "self": config.w_self * own,
        }
        loss = sum(parts.values())
        optimizer.zero_grad(set_to_none=True)
        loss.backward()
        optimizer.step()
        if step % 100 == 0 or step == config.steps - 1:
            history.append({"step": step, **{k: float(v.detach()) for k, v in parts.items()}})
    model.eval()
    return model, history


def _trained(hand, config: GeoRTConfig) -> tuple[FingerMaps, dict[str, np.ndarray], dict]:
    """A newly trained map of `hand`, its stored arrays and the metadata stored with them."""
    start = time.perf_counter()
    model, history = train_geort(hand, config)
    meta = {
        "hand": hand.name,
        "config": config_record(config),
        "version": GEORT_VERSION,
        "losses": history,
        "train_seconds": time.perf_counter() - start,
        "threads": torch.get_num_threads(),
        "torch": torch.__version__,
    }
    arrays = {k: v.detach().cpu().numpy() for k, v in model.state_dict().items()}
    return model, arrays, meta


def _from_arrays(hand, arrays, config: GeoRTConfig) -> FingerMaps:
    from sdx.human import HumanHand

    model = _untrained_map(hand, hand_frame(hand, HumanHand(dtype=torch.float64)), config)
    model.load_state_dict({k: torch.from_numpy(np.array(v)) for k, v in arrays.items()})
    model.eval()
    return model


def map_key(hand, config: GeoRTConfig) -> str:
    """The key a trained map of `hand` is stored under."""
    text = json.dumps(
        {"hand": hand_fingerprint(hand), "config": config_record(config), "version": GEORT_VERSION},
        sort_keys=True,
    )
    return hashlib.sha256(text.encode()).hexdigest()


def shipped_map_path(hand, key: str) -> Path:
    """Where a hand plugin ships its trained map (beside its hand.yaml)."""
    return Path(hand.config.path).parent / "retarget" / f"{key}.sdx"


_MAPS: dict[str, FingerMaps] = {}


def geort_map(hand, config: GeoRTConfig | None = None) -> FingerMaps:
    """The trained g_ψ of `hand`: from this process, the hand plugin's folder or the user cache,
    else trained now and cached (logged; 90-200 s on an idle two-core machine)."""
    from sdx.objects.cache import entry_path, read_entry, write_entry

    config = config or GeoRTConfig()
    key = map_key(hand, config)
    if key not in _MAPS:
        hit = read_entry(shipped_map_path(hand, key)) or read_entry(entry_path("geort", key))
        if hit is None:
            log.warning(
                "training the GeoRT retargeting map of hand %r (once; cached under $SDX_CACHE)",
                hand.name,
            )
            model, arrays, meta = _trained(hand, config)
            try:
                write_entry(entry_path("geort", key), arrays, meta)
            except OSError:
                pass  # a read-only cache only costs the training next time
            _MAPS[key] = model
        else:
            _MAPS[key] = _from_arrays(hand, hit[0], config)
    return _MAPS[key]


def geort_joints(
    hand,
    human_local: torch.Tensor,
    config: GeoRTConfig | None = None,
    human=None,
    scale: float | None = None,
) -> torch.Tensor:
    """g_ψ(Xᴴ): (n, A) actuated joints for human keypoints (n, 21, 3) in the human hand frame;
    `scale` overrides the robot-to-human size ratio (as `retarget`'s does)."""
    from sdx.human import HumanHand

    model = geort_map(hand, config)
    frame = hand_frame(hand, human or HumanHand(dtype=torch.float64))
    if scale is not None:
        frame = replace(frame, scale=float(scale))
    with torch.no_grad():
        return model(frame.tips(human_local.double()).float()).to(hand.dtype)


def ship(names: list[str], config: GeoRTConfig | None = None) -> None:
    """Train each named hand's map and store it in its plugin's folder (`shipped_map_path`),
    replacing the one shipped before for that hand."""
    from sdx.hands import load_hand
    from sdx.objects.cache import read_entry, write_entry

    config = config or GeoRTConfig()
    for name in names:
        hand = load_hand(name)
        path = shipped_map_path(hand, map_key(hand, config))
        _, arrays, meta = _trained(hand, config)
        for old in path.parent.glob("*.sdx"):
            hit = read_entry(old)
            if hit is not None and hit[1].get("hand") == hand.name and old != path:
                old.unlink()
        write_entry(path, arrays, meta)
        last = {k: round(v, 5) for k, v in meta["losses"][-1].items()}
        print(f"{hand.name}: {meta['train_seconds']:.0f} s, last losses {last} -> {path}")


if __name__ == "__main__":
    import sys

    ship(sys.argv[1:])
