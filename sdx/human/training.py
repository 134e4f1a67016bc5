"""Training data for the prior and the training loop.

A `PregraspSet` is what the prior learns from, whatever the source: per sample the object id, the
pre-contact wrist pose (object frame), joint angles and keypoints; per object a surface cloud with
normals. It is built from the synthetic source (`synthetic_set`) or from recorded data
(`recorded_set`: GRAB sequences, ContactPose grasps), and saved as one .npz.

    >>> data = synthetic_set("sdx-312", per_object=48, seed=0, exclude_classes=("camera",))
    >>> model, report = train_prior(data, PriorConfig(), TrainConfig(steps=12000))
    >>> model.save("human_prior.pt")
"""

from __future__ import annotations

import dataclasses
import hashlib
import math
import time
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import torch
import trimesh

from sdx import __version__
from sdx.errors import UserError
from sdx.human.hand import HumanHand
from sdx.human.prior import (
    STATE_SIZE,
    Denoiser,
    PriorConfig,
    PriorModel,
    TrainConfig,
    cosine_alpha_bar,
)
from sdx.human.synthetic import SYNTHETIC_SOURCE, SyntheticConfig, synthesize_pregrasps

CLOUD_POINTS = 1024
"""Surface samples stored per object; each training step draws `PriorConfig.num_points` of them."""


@dataclass
class PregraspSet:
    """Pre-contact human hands and the objects they belong to. N samples, M objects."""

    source: str
    """"synthetic", "grab" or "contactpose"."""
    object_ids: list[str]
    """(N,) object of each sample."""
    wrist: torch.Tensor
    """(N, 4, 4) hand-frame pose, object frame."""
    angles: torch.Tensor
    """(N, 20) joint angles, rad."""
    keypoints: torch.Tensor
    """(N, 21, 3) keypoints, m."""
    clouds: dict[str, torch.Tensor]
    """object id -> (CLOUD_POINTS, 6) surface points and outward normals, object frame."""
    classes: dict[str, str]
    """object id -> class name."""
    labels: dict[str, list[str]] = field(default_factory=dict)
    """Optional per-sample string columns (e.g. grasp_type, rule), each (N,)."""
    meta: dict[str, Any] = field(default_factory=dict)
    """How the set was made (command inputs, config, counts)."""

    def __len__(self) -> int:
        return len(self.object_ids)

    def digest(self) -> str:
        """sha256 of the numbers and ids: the identity of the training data in a checkpoint card."""
        h = hashlib.sha256()
        h.update(self.source.encode())
        h.update("\n".join(self.object_ids).encode())
        for tensor in (self.wrist, self.angles):
            h.update(np.ascontiguousarray(tensor.numpy(), dtype=np.float32).tobytes())
        for key in sorted(self.clouds):
            h.update(key.encode())
            h.update(np.ascontiguousarray(self.clouds[key].numpy(), dtype=np.float32).tobytes())
        return h.hexdigest()

    def save(self, path: str | Path) -> Path:
        """Write the set as one .npz (no pickles)."""
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        ids = sorted(self.clouds)
        arrays = {
            "source": np.array(self.source),
            "object_ids": np.array(self.object_ids),
            "wrist": self.wrist.numpy().astype(np.float32),
            "angles": self.angles.numpy().astype(np.float32),
            "keypoints": self.keypoints.numpy().astype(np.float32),
            "cloud_ids": np.array(ids),
            "cloud_classes": np.array([self.classes[i] for i in ids]),
            "clouds": np.stack([self.clouds[i].numpy() for i in ids]).astype(np.float32),
            "meta": np.array(_json(self.meta)),
        }
        for name, column in self.labels.items():
            arrays[f"label_{name}"] = np.array(column)
        np.savez_compressed(path, **arrays)
        return path

    @classmethod
    def load(cls, path: str | Path) -> PregraspSet:
        import json

        path = Path(path)
        try:
            with np.load(path, allow_pickle=False) as data:
                ids = [str(i) for i in data["cloud_ids"]]
                return cls(
                    source=str(data["source"]),
                    object_ids=[str(i) for i in data["object_ids"]],
                    wrist=torch.from_numpy(data["wrist"]),
                    angles=torch.from_numpy(data["angles"]),
                    keypoints=torch.from_numpy(data["keypoints"]),
                    clouds={
                        i: torch.from_numpy(c) for i, c in zip(ids, data["clouds"], strict=True)
                    },
                    classes={i: str(c) for i, c in zip(ids, data["cloud_classes"], strict=True)},
                    labels={
                        k[6:]: [str(v) for v in data[k]]
                        for k in data.files
                        if k.startswith("label_")
                    },
                    meta=json.loads(str(data["meta"])),
                )
        except (OSError, KeyError, ValueError) as error:
            raise UserError(
                f"pre-grasp set {path} cannot be read ({error}); re-create it with `sdx prior data`."
            ) from error


def _json(value: Any) -> str:
    import json

    return json.dumps(value, sort_keys=True, default=str)


def cloud_of(points: torch.Tensor, normals: torch.Tensor, seed: int = 0) -> torch.Tensor:
    """(N, 3) points and normals -> (CLOUD_POINTS, 6), a seeded subset (with repeats if N is small)."""
    generator = torch.Generator().manual_seed(seed)
    count = points.shape[0]
    index = torch.randperm(count, generator=generator)[:CLOUD_POINTS]
    if count < CLOUD_POINTS:
        index = torch.cat(
            [index, torch.randint(count, (CLOUD_POINTS - count,), generator=generator)]
        )
    return torch.cat([points[index].float(), normals[index].float()], dim=-1)


def _object_grasps(
    obj: Any, per_object: int, seed: int, config: SyntheticConfig, hand: HumanHand
) -> dict:
    """Synthetic pre-grasps of one object as plain tensors and lists (what a worker sends back)."""
    grasps = synthesize_pregrasps(obj, per_object, seed=seed, config=config, hand=hand)
    return {
        "id": obj.id,
        "cls": obj.cls,
        "count": len(grasps),
        "cloud": cloud_of(obj.surface_points, obj.surface_normals),
        "wrist": grasps.wrist,
        "angles": grasps.angles,
        "keypoints": grasps.keypoints,
        "grasp_type": list(grasps.grasp_type),
        "rule": list(grasps.rule),
    }


def _set_worker(job: tuple[str, list[int], int, int, SyntheticConfig]) -> list[dict]:
    """Worker process: load the given members of a named set and synthesise their grasps."""
    from sdx.objects import load_object_set

    set_name, indices, per_object, seed, config = job
    torch.set_num_threads(1)
    entries = list(load_object_set(set_name))
    hand = HumanHand()
    return [_object_grasps(entries[i].load(), per_object, seed, config, hand) for i in indices]


def synthetic_set(
    objects: Iterable[Any] | str,
    per_object: int,
    seed: int = 0,
    config: SyntheticConfig | None = None,
    exclude_classes: Iterable[str] = (),
    progress: Callable[[int, str], None] | None = None,
    meta: dict[str, Any] | None = None,
    workers: int = 1,
) -> PregraspSet:
    """Synthetic pre-grasps of every object whose class is not excluded.

    `objects` is an iterable of objects, or the name of an object set (`sdx.objects`), which can
    then be split over `workers` processes; the result does not depend on `workers`.
    """
    config = config or SyntheticConfig()
    excluded = set(exclude_classes)
    results: list[dict] = []
    if isinstance(objects, str):
        from sdx.objects import load_object_set

        entries = list(load_object_set(objects))
        chosen = [i for i, e in enumerate(entries) if e.cls not in excluded]
        if workers > 1:
            import concurrent.futures
            import multiprocessing

            chunks = [chosen[w::workers] for w in range(workers)]
            context = multiprocessing.get_context("spawn")
            with concurrent.futures.ProcessPoolExecutor(workers, mp_context=context) as pool:
                jobs = [(objects, c, per_object, seed, config) for c in chunks if c]
                for part in pool.map(_set_worker, jobs):
                    results += part
            order = {entries[i].id: k for k, i in enumerate(chosen)}
            results.sort(key=lambda r: order[r["id"]])
            if progress:
                progress(len(results) - 1, f"{len(results)} objects in {workers} workers")
        else:
            objects = (entries[i].load() for i in chosen)
    if not results:
        hand = HumanHand()
        # One thread, as in the workers, so the numbers do not depend on how the work was split.
        threads = torch.get_num_threads()
        torch.set_num_threads(1)
        try:
            for k, obj in enumerate(objects):
                if obj.cls in excluded:
                    continue
                results.append(_object_grasps(obj, per_object, seed, config, hand))
                if progress:
                    progress(k, f"{obj.id}: {results[-1]['count']}/{per_object}")
        finally:
            torch.set_num_threads(threads)
    results = [r for r in results if r["count"] > 0]
    if not results:
        raise UserError(
            "the synthetic source produced no pre-grasps for these objects; check the object set and --exclude-classes."
        )
    info = {
        "per_object": per_object,
        "seed": seed,
        "config": dataclasses.asdict(config),
        "excluded_classes": sorted(excluded),
    }
    info.update(meta or {})
    return PregraspSet(
        source=SYNTHETIC_SOURCE,
        object_ids=[r["id"] for r in results for _ in range(r["count"])],
        wrist=torch.cat([r["wrist"] for r in results]),
        angles=torch.cat([r["angles"] for r in results]),
        keypoints=torch.cat([r["keypoints"] for r in results]),
        clouds={r["id"]: r["cloud"] for r in results},
        classes={r["id"]: r["cls"] for r in results},
        labels={
            "grasp_type": [t for r in results for t in r["grasp_type"]],
            "rule": [t for r in results for t in r["rule"]],
        },
        meta=info,
    )


def recorded_set(
    records: list[Any], source: str, seed: int = 0, fit_steps: int = 300
) -> PregraspSet:
    """A set from GRAB / ContactPose records (`sdx.human.datasets`): fit the hand model to each
    record's keypoints; static grasps are turned into pre-contact frames (`to_precontact`)."""
    from sdx.human.datasets import to_precontact

    if not records:
        raise UserError(f"no {source} records to train on.")
    hand = HumanHand()
    keypoints = torch.as_tensor(np.stack([r.keypoints for r in records]), dtype=torch.float32)
    fit = hand.fit(keypoints, steps=fit_steps)
    wrist, angles = fit.wrist, fit.angles
    grasp = torch.tensor([r.kind == "grasp" for r in records])
    if grasp.any():
        rng = np.random.default_rng(seed)
        config = SyntheticConfig()
        speed = torch.as_tensor(
            rng.uniform(*config.reach_speed, int(grasp.sum())), dtype=torch.float32
        )
        moved, opened = to_precontact(
            wrist[grasp],
            angles[grasp],
            hand,
            speed,
            config.precontact_time,
            config.aperture_opening,
        )
        wrist, angles = wrist.clone(), angles.clone()
        wrist[grasp], angles[grasp] = moved, opened
    clouds, classes = {}, {}
    for r in records:
        if r.object_name not in clouds:
            mesh = trimesh.load(r.object_mesh, force="mesh", process=False)
            points, faces = trimesh.sample.sample_surface_even(mesh, CLOUD_POINTS, seed=seed)
            clouds[r.object_name] = cloud_of(
                torch.as_tensor(points), torch.as_tensor(mesh.face_normals[faces])
            )
            classes[r.object_name] = r.object_name
    meta = {
        "records": len(records),
        "fit_residual_mm_mean": float(fit.residual.mean() * 1000),
        "fit_residual_mm_max": float(fit.residual.max() * 1000),
    }
    return PregraspSet(
        source=source,
        object_ids=[r.object_name for r in records],
        wrist=wrist,
        angles=angles,
        keypoints=hand.keypoints(wrist, angles),
        clouds=clouds,
        classes=classes,
        labels={"kind": [r.kind for r in records], "sequence": [r.sequence for r in records]},
        meta=meta,
    )


@dataclass(frozen=True)
class TrainReport:
    """What a training run did."""

    steps: int
    seconds: float
    final_loss: float
    """Mean L_diff over the last 200 steps."""
    samples: int
    objects: int


def train_prior(
    data: PregraspSet,
    config: PriorConfig | None = None,
    train: TrainConfig | None = None,
    progress: Callable[[int, float], None] | None = None,
    card: dict[str, Any] | None = None,
) -> tuple[PriorModel, TrainReport]:
    """Fit the DDPM to `data` with L_diff; returns the EMA model and a report."""
    config = config or PriorConfig()
    train = train or TrainConfig()
    previous_threads = torch.get_num_threads()
    torch.set_num_threads(max(1, train.threads))
    try:
        return _train(data, config, train, progress, card or {})
    finally:
        torch.set_num_threads(previous_threads)


def _train(data, config, train, progress, card) -> tuple[PriorModel, TrainReport]:
    torch.manual_seed(train.seed)
    rng = np.random.default_rng(train.seed)
    generator = torch.Generator().manual_seed(train.seed)
    object_names = sorted(data.clouds)
    index_of = {name: i for i, name in enumerate(object_names)}
    sample_object = np.array([index_of[o] for o in data.object_ids])
    by_object = [np.nonzero(sample_object == i)[0] for i in range(len(object_names))]
    clouds = torch.stack([data.clouds[name] for name in object_names])  # (M, CLOUD_POINTS, 6)

    translation = data.wrist[:, :3, 3].float()
    mean = translation.mean(0)
    std = translation.std(0).clamp(min=1e-3)
    denoiser = Denoiser(config)
    model = PriorModel(denoiser, mean, std, card)
    states = model.encode(data.wrist, data.angles)  # (N, STATE_SIZE)
    denoiser.train()
    ema = Denoiser(config)
    ema.load_state_dict(denoiser.state_dict())
    for p in ema.parameters():
        p.requires_grad_(False)

    alpha_bar = cosine_alpha_bar(config.diffusion_steps).float()
    optimizer = torch.optim.AdamW(
        denoiser.parameters(), lr=train.learning_rate, weight_decay=train.weight_decay
    )
    warmup = min(200, train.steps // 10)

    def learning_rate(step: int) -> float:
        if step < warmup:
            return (step + 1) / warmup
        progress_share = (step - warmup) / max(1, train.steps - warmup)
        return 0.05 + 0.95 * 0.5 * (1 + math.cos(math.pi * progress_share))

    schedule = torch.optim.lr_scheduler.LambdaLR(optimizer, learning_rate)
    k_objects = min(train.objects_per_batch, len(object_names))
    losses: list[float] = []
    start = time.perf_counter()
    for step in range(train.steps):
        chosen = rng.choice(len(object_names), size=k_objects, replace=False)
        picks = np.concatenate(
            [rng.choice(by_object[i], size=train.grasps_per_object) for i in chosen]
        )
        point_index = torch.from_numpy(
            rng.choice(clouds.shape[1], size=config.num_points, replace=False)
        )
        batch_clouds = clouds[torch.from_numpy(chosen)][:, point_index]
        feature = denoiser.encoder(batch_clouds).repeat_interleave(train.grasps_per_object, dim=0)
        x0 = states[torch.from_numpy(picks)]
        t = torch.randint(config.diffusion_steps, (x0.shape[0],), generator=generator)
        noise = torch.randn(x0.shape, generator=generator)
        a = alpha_bar[t][:, None]
        xt = a.sqrt() * x0 + (1 - a).sqrt() * noise
        loss = (denoiser(xt, t, feature) - noise).square().mean()
        optimizer.zero_grad(set_to_none=True)
        loss.backward()
        torch.nn.utils.clip_grad_norm_(denoiser.parameters(), 1.0)
        optimizer.step()
        schedule.step()
        with torch.no_grad():
            decay = min(train.ema_decay, (1 + step) / (10 + step))
            for p_ema, p in zip(ema.parameters(), denoiser.parameters(), strict=True):
                p_ema.mul_(decay).add_(p.detach(), alpha=1 - decay)
        losses.append(loss.item())
        if progress and (step % 100 == 0 or step == train.steps - 1):
            progress(step, float(np.mean(losses[-100:])))
    seconds = time.perf_counter() - start
    trained = PriorModel(ema, mean, std, card)
    report = TrainReport(
        train.steps, seconds, float(np.mean(losses[-200:])), len(data), len(object_names)
    )
    return trained, report


__all__ = [
    "CLOUD_POINTS",
    "PregraspSet",
    "TrainReport",
    "cloud_of",
    "recorded_set",
    "synthetic_set",
    "train_prior",
]
_ = STATE_SIZE, __version__
