"""The human pre-grasp prior: an object-conditioned DDPM over one pre-contact frame.

State (29 numbers): wrist translation in the object frame (3, standardised by the training data's
mean and spread), wrist rotation in the continuous 6D form (6) and the 20 joint angles of
`HumanHand`, mapped to [-1, 1] by their limits. Keypoints are not part of the state: they follow
from it by forward kinematics, so every sample is a kinematically valid human hand.

Condition: a PointNet-style encoder (shared per-point MLP, max and mean pooling) of `num_points`
object surface points with normals, in the object frame, plus a sinusoidal timestep embedding,
fed to a residual MLP denoiser through FiLM (a per-block scale and shift).

Training: the standard ε-prediction loss L_diff = E ‖ε − ε_θ(√ᾱ_t x₀ + √(1−ᾱ_t) ε, t, c)‖² over
t uniform in [0, T) with a cosine ᾱ schedule (Nichol & Dhariwal 2021), T = `diffusion_steps`.
Sampling: deterministic DDIM (η = 0) on `sample_steps` of the T steps; the only randomness is the
initial noise, drawn from a generator seeded by (seed, object id), so a seed gives the same samples.

    >>> prior = load_default_prior()
    >>> seeds = prior.sample(obj, n=32, seed=0)
    >>> seeds.wrist.shape, seeds.keypoints.shape, seeds.approach.shape
    (torch.Size([32, 4, 4]), torch.Size([32, 21, 3]), torch.Size([32, 3]))
"""

from __future__ import annotations

import dataclasses
import functools
import hashlib
import json
import math
import zlib
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import torch
from torch import nn

from sdx.errors import ConfigError, UserError
from sdx.human.hand import NUM_JOINTS, HumanHand
from sdx.human.rotations import homogeneous, matrix_from_6d, matrix_to_6d

STATE_SIZE = 3 + 6 + NUM_JOINTS
"""Length of the diffused state vector."""

CHECKPOINT_FORMAT = 1
"""Version of the checkpoint layout written by `PriorModel.save`."""

DEFAULT_CHECKPOINT = Path(__file__).parent / "checkpoints" / "human_prior.pt"
"""The checkpoint shipped with sdx (its card is the .json beside it)."""


@dataclass(frozen=True)
class PriorConfig:
    """Architecture and diffusion schedule of the prior (saved in the checkpoint)."""

    num_points: int = 256
    """Object surface points the encoder sees."""
    point_widths: tuple[int, ...] = (32, 64, 128)
    """Widths of the shared per-point MLP."""
    object_feature: int = 128
    """Size of the pooled object feature."""
    hidden: int = 256
    """Width of the denoiser's residual blocks."""
    blocks: int = 3
    """Residual blocks in the denoiser."""
    time_embedding: int = 64
    """Size of the sinusoidal timestep embedding."""
    diffusion_steps: int = 100
    """T: training noise levels."""
    sample_steps: int = 16
    """DDIM steps used by `sample` (a subset of the T levels)."""
    x0_clip: float = 3.0
    """Predicted clean states are clipped to ±this (the state is standardised) during sampling."""


@dataclass(frozen=True)
class TrainConfig:
    """How `train_prior` optimises (saved in the checkpoint card)."""

    steps: int = 12000
    """Optimizer steps."""
    objects_per_batch: int = 32
    """Objects per batch (the encoder runs once per object)."""
    grasps_per_object: int = 8
    """Grasps drawn (with replacement) per object in a batch."""
    learning_rate: float = 1e-3
    """Peak AdamW learning rate (cosine decay to 5 % of it, after a 200-step warm-up)."""
    weight_decay: float = 1e-4
    """AdamW weight decay."""
    ema_decay: float = 0.998
    """Decay of the exponential moving average of the weights that is saved and sampled from."""
    seed: int = 0
    """Seed of initial weights, batch draws and noise."""
    threads: int = 2
    """torch CPU threads while training."""


def cosine_alpha_bar(steps: int) -> torch.Tensor:
    """(steps,) cumulative signal share ᾱ_t of the cosine schedule, t = 0..steps-1 (float64)."""
    s = 0.008
    t = torch.arange(steps + 1, dtype=torch.float64) / steps
    f = torch.cos((t + s) / (1 + s) * math.pi / 2) ** 2
    alpha_bar = f / f[0]
    betas = (1 - alpha_bar[1:] / alpha_bar[:-1]).clamp(max=0.999)
    return torch.cumprod(1 - betas, dim=0)


def timestep_embedding(t: torch.Tensor, size: int) -> torch.Tensor:
    """(B,) integer timesteps -> (B, size) sinusoidal embedding."""
    half = size // 2
    frequencies = torch.exp(-math.log(10000.0) * torch.arange(half, dtype=torch.float32) / half)
    angles = t.float()[:, None] * frequencies[None]
    return torch.cat([torch.sin(angles), torch.cos(angles)], dim=1)


class PointEncoder(nn.Module):
    """(B, P, 6) points with normals -> (B, F): shared MLP, then max and mean pooling."""

    def __init__(self, widths: tuple[int, ...], out: int):
        super().__init__()
        layers: list[nn.Module] = []
        previous = 6
        for width in widths:
            layers += [nn.Linear(previous, width), nn.SiLU()]
            previous = width
        self.point_mlp = nn.Sequential(*layers[:-1])
        self.head = nn.Sequential(nn.SiLU(), nn.Linear(2 * previous, out))

    def forward(self, points: torch.Tensor) -> torch.Tensor:
        features = self.point_mlp(points)
        pooled = torch.cat([features.amax(dim=1), features.mean(dim=1)], dim=-1)
        return self.head(pooled)


class _FiLMBlock(nn.Module):
    def __init__(self, hidden: int, condition: int):
        super().__init__()
        self.norm = nn.LayerNorm(hidden, elementwise_affine=False)
        self.film = nn.Linear(condition, 2 * hidden)
        self.mlp = nn.Sequential(nn.Linear(hidden, hidden), nn.SiLU(), nn.Linear(hidden, hidden))

    def forward(self, h: torch.Tensor, c: torch.Tensor) -> torch.Tensor:
        scale, shift = self.film(c).chunk(2, dim=-1)
        return h + self.mlp(self.norm(h) * (1 + scale) + shift)


class Denoiser(nn.Module):
    """ε_θ(x_t, t, object): (B, STATE_SIZE), (B,), (B, F) -> (B, STATE_SIZE)."""

    def __init__(self, config: PriorConfig):
        super().__init__()
        self.config = config
        condition = config.object_feature + config.time_embedding
        self.encoder = PointEncoder(config.point_widths, config.object_feature)
        self.time_mlp = nn.Sequential(
            nn.Linear(config.time_embedding, config.time_embedding), nn.SiLU()
        )
        self.inp = nn.Linear(STATE_SIZE, config.hidden)
        self.blocks = nn.ModuleList(
            [_FiLMBlock(config.hidden, condition) for _ in range(config.blocks)]
        )
        self.out = nn.Sequential(
            nn.LayerNorm(config.hidden), nn.SiLU(), nn.Linear(config.hidden, STATE_SIZE)
        )

    def forward(
        self, x: torch.Tensor, t: torch.Tensor, object_feature: torch.Tensor
    ) -> torch.Tensor:
        c = torch.cat(
            [object_feature, self.time_mlp(timestep_embedding(t, self.config.time_embedding))],
            dim=-1,
        )
        h = self.inp(x)
        for block in self.blocks:
            h = block(h, c)
        return self.out(h)


@dataclass(frozen=True)
class HumanPregrasp:
    """Pre-contact human hands drawn from the prior for one object, in the object frame."""

    object_id: str
    wrist: torch.Tensor
    """(n, 4, 4) hand-frame poses (see `sdx.human.hand` for the frame)."""
    angles: torch.Tensor
    """(n, 20) joint angles, rad, inside the human ranges."""
    keypoints: torch.Tensor
    """(n, 21, 3) keypoints, m, MANO order."""
    approach: torch.Tensor
    """(n, 3) unit direction the palm faces."""
    source: str
    """What the prior was trained on ("synthetic", "grab", "contactpose"), from its checkpoint."""

    def __len__(self) -> int:
        return self.wrist.shape[0]


def object_cloud(points: torch.Tensor, normals: torch.Tensor, count: int, key: str) -> torch.Tensor:
    """A fixed subset of `count` surface samples (P, 3) + normals -> (count, 6), chosen by `key`."""
    generator = torch.Generator().manual_seed(zlib.crc32(key.encode("utf-8")))
    total = points.shape[0]
    index = torch.randperm(total, generator=generator)[:count]
    if total < count:
        index = torch.cat([index, torch.randint(total, (count - total,), generator=generator)])
    return torch.cat([points[index], normals[index]], dim=-1).float()


class PriorModel:
    """A trained prior: denoiser weights, state normalisation and the card it was trained with."""

    def __init__(
        self,
        denoiser: Denoiser,
        translation_mean: torch.Tensor,
        translation_std: torch.Tensor,
        card: dict[str, Any],
    ):
        self.denoiser = denoiser.eval()
        self.config = denoiser.config
        self.translation_mean = translation_mean.float()
        self.translation_std = translation_std.float()
        self.card = card
        self.hand = HumanHand()
        alpha_bar = cosine_alpha_bar(self.config.diffusion_steps)
        self.alpha_bar = alpha_bar.float()

    @property
    def source(self) -> str:
        return str(self.card.get("data", {}).get("source", "unknown"))

    # -- state <-> hand ----------------------------------------------------------------------------
    def encode(self, wrist: torch.Tensor, angles: torch.Tensor) -> torch.Tensor:
        """wrist (B, 4, 4), angles (B, 20) -> (B, STATE_SIZE) normalised state."""
        translation = (wrist[:, :3, 3].float() - self.translation_mean) / self.translation_std
        six = matrix_to_6d(wrist[:, :3, :3].float())
        lower, upper = self.hand.lower, self.hand.upper
        unit = 2 * (angles.float() - lower) / (upper - lower) - 1
        return torch.cat([translation, six, unit], dim=-1)

    def decode(self, state: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        """(B, STATE_SIZE) -> wrist (B, 4, 4), angles (B, 20) clamped into the joint ranges."""
        translation = state[:, :3] * self.translation_std + self.translation_mean
        rotation = matrix_from_6d(state[:, 3:9])
        lower, upper = self.hand.lower, self.hand.upper
        angles = self.hand.clamp(lower + (state[:, 9:] + 1) / 2 * (upper - lower))
        return homogeneous(rotation, translation), angles

    # -- sampling ----------------------------------------------------------------------------------
    @torch.no_grad()
    def sample(self, obj: Any, n: int, seed: int = 0, steps: int | None = None) -> HumanPregrasp:
        """Draw n pre-contact hands for `obj` (anything with id, surface_points, surface_normals)."""
        cloud = object_cloud(
            obj.surface_points, obj.surface_normals, self.config.num_points, str(obj.id)
        )
        generator = torch.Generator().manual_seed(
            int(seed) * 1_000_003 + zlib.crc32(str(obj.id).encode())
        )
        noise = torch.randn(n, STATE_SIZE, generator=generator)
        state = self.denoise(noise, cloud[None].expand(n, -1, -1), steps)
        wrist, angles = self.decode(state)
        return HumanPregrasp(
            object_id=str(obj.id),
            wrist=wrist,
            angles=angles,
            keypoints=self.hand.keypoints(wrist, angles),
            approach=self.hand.approach(wrist),
            source=self.source,
        )

    @torch.no_grad()
    def denoise(
        self, noise: torch.Tensor, clouds: torch.Tensor, steps: int | None = None
    ) -> torch.Tensor:
        """DDIM (η = 0) from noise (B, STATE_SIZE) given clouds (B, P, 6) -> clean states (B, STATE_SIZE)."""
        steps = steps or self.config.sample_steps
        total = self.config.diffusion_steps
        schedule = torch.linspace(total - 1, 0, steps).round().long().unique_consecutive()
        feature = (
            self.denoiser.encoder(clouds[:1]).expand(clouds.shape[0], -1)
            if _same_cloud(clouds)
            else self.denoiser.encoder(clouds)
        )
        x = noise
        clip = self.config.x0_clip
        for i, t in enumerate(schedule.tolist()):
            alpha = self.alpha_bar[t]
            epsilon = self.denoiser(x, torch.full((x.shape[0],), t, dtype=torch.long), feature)
            x0 = ((x - (1 - alpha).sqrt() * epsilon) / alpha.sqrt()).clamp(-clip, clip)
            epsilon = (x - alpha.sqrt() * x0) / (1 - alpha).sqrt()
            if i + 1 < len(schedule):
                alpha_next = self.alpha_bar[schedule[i + 1]]
                x = alpha_next.sqrt() * x0 + (1 - alpha_next).sqrt() * epsilon
            else:
                x = x0
        return x

    # -- storage -----------------------------------------------------------------------------------
    def save(self, path: str | Path, half: bool = True) -> Path:
        """Write the checkpoint (weights in float16 when `half`) and its JSON card beside it."""
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        state = {
            k: (v.half() if half and v.is_floating_point() else v)
            for k, v in self.denoiser.state_dict().items()
        }
        payload = {
            "format": CHECKPOINT_FORMAT,
            "config": dataclasses.asdict(self.config),
            "weights": state,
            "translation_mean": self.translation_mean,
            "translation_std": self.translation_std,
            "card": json.loads(json.dumps(self.card, default=str)),  # plain JSON types only
        }
        torch.save(payload, path)
        card = dict(self.card)
        card["checkpoint"] = {
            "file": path.name,
            "bytes": path.stat().st_size,
            "sha256": _sha256(path),
        }
        path.with_suffix(".json").write_text(json.dumps(card, indent=2, sort_keys=True) + "\n")
        return path

    @classmethod
    def load(cls, path: str | Path) -> PriorModel:
        """Read a checkpoint written by `save`."""
        path = Path(path)
        if not path.is_file():
            raise UserError(
                f"prior checkpoint {path} does not exist; train one with `sdx prior train` or omit --checkpoint."
            )
        try:
            payload = torch.load(path, map_location="cpu", weights_only=True)
        except Exception as error:  # torch raises several types for a corrupt file
            raise ConfigError(
                f"prior checkpoint {path} cannot be read ({error}); re-create it with `sdx prior train`."
            ) from error
        if not isinstance(payload, dict) or payload.get("format") != CHECKPOINT_FORMAT:
            raise ConfigError(
                f"prior checkpoint {path} has format {payload.get('format') if isinstance(payload, dict) else '?'}, expected {CHECKPOINT_FORMAT}; re-create it with `sdx prior train`."
            )
        raw = dict(payload["config"])
        raw["point_widths"] = tuple(raw["point_widths"])
        config = PriorConfig(**raw)
        denoiser = Denoiser(config)
        denoiser.load_state_dict(
            {k: v.float() if v.is_floating_point() else v for k, v in payload["weights"].items()}
        )
        return cls(
            denoiser, payload["translation_mean"], payload["translation_std"], payload["card"]
        )


def _same_cloud(clouds: torch.Tensor) -> bool:
    return clouds.shape[0] > 1 and bool((clouds[0:1] == clouds).all())


def _sha256(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def load_default_prior() -> PriorModel:
    """The prior shipped with sdx (trained on the synthetic source; see its JSON card).

    Read once per process: sampling never changes the model, so callers share one instance.
    """
    return _default_prior()


@functools.lru_cache(maxsize=1)
def _default_prior() -> PriorModel:
    if not DEFAULT_CHECKPOINT.is_file():
        raise UserError(
            f"the shipped prior checkpoint {DEFAULT_CHECKPOINT} is missing; reinstall sdx or train one with `sdx prior train`."
        )
    return PriorModel.load(DEFAULT_CHECKPOINT)


__all__ = [
    "CHECKPOINT_FORMAT",
    "DEFAULT_CHECKPOINT",
    "STATE_SIZE",
    "Denoiser",
    "HumanPregrasp",
    "PointEncoder",
    "PriorConfig",
    "PriorModel",
    "TrainConfig",
    "cosine_alpha_bar",
    "load_default_prior",
    "object_cloud",
]
