"""The objects under a batch of grasp candidates, so one refinement batch can span several objects.

Refiners run fastest on large batches: at a few candidates per object, an iteration is mostly
Python and torch dispatch. An `ObjectBatch` lets candidates of many objects share one batch:
rows `rows(g)` of every per-candidate tensor belong to `objects[g]`, and each object quantity
comes per candidate, so the refiner's code is the same for one object and for many.

    objects = ObjectBatch([mug, drill], counts=[8, 8])     # candidates 0-7 on the mug, 8-15 the drill
    distance, gradient = objects.sdf(points)               # points (16, K, 3): row b in its object
    distance, gradient = objects.sdf(flat, rows=index)     # flat (N, 3), index (N,) candidate rows
    samples = objects.surface_samples(256, generators)     # (16, 256, 3), or (256, 3) for one object

Grid SDFs are stacked (`GridSDF` over several grids): a query reads only its own object's grid,
so a candidate's distances are those its object gives alone, to the last bit. (A refiner's own
batched products may still round differently at another batch size: docs/objects.md.)
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import torch

from sdx.errors import UserError
from sdx.objects.geometry import obb_half_diagonal, object_centre
from sdx.objects.support import support_plane_of

MAX_OBJECTS_PER_BATCH = 64
"""Most objects a refinement batch stacks: their grids are copied into one field (tens of MB per
object), so this bounds the memory a batch of few candidates per object takes."""
FAR_AWAY = 1e3
"""Where (m) padding samples sit when objects have fewer surface samples than asked: far from
every hand, so they add nothing to a penetration sum."""


class ObjectBatch:
    """Objects of a candidate batch: candidates `rows(g)` (contiguous, in order) grasp `objects[g]`."""

    @staticmethod
    def objects_per_batch(batch_candidates: int, candidates: int) -> int:
        """How many objects of `candidates` each fill a batch of about `batch_candidates`."""
        return max(1, min(MAX_OBJECTS_PER_BATCH, batch_candidates // candidates))

    def __init__(self, objects: Sequence, counts: Sequence[int]):
        if len(objects) != len(counts) or not objects:
            raise ValueError("ObjectBatch needs one candidate count per object, and an object")
        self.objects = tuple(objects)
        self.counts = tuple(int(c) for c in counts)
        bounds = np.cumsum((0,) + self.counts)
        self.bounds = tuple(int(b) for b in bounds)
        self.size = self.bounds[-1]
        self.owner = torch.repeat_interleave(
            torch.arange(len(self.objects)), torch.tensor(self.counts, dtype=torch.long)
        )
        """(B,) index into `objects` of each candidate."""
        self._field = None
        self._boxes: dict[torch.dtype, tuple[torch.Tensor, torch.Tensor] | None] = {}

    @classmethod
    def single(cls, obj, count: int) -> ObjectBatch:
        """`count` candidates, all on `obj`."""
        return cls([obj], [count])

    @classmethod
    def of(cls, objects, count: int) -> ObjectBatch:
        """`objects` itself if it is an ObjectBatch, else `count` candidates on that one object
        (so a batched refiner still takes the older single-object call)."""
        return objects if isinstance(objects, ObjectBatch) else cls.single(objects, count)

    def __len__(self) -> int:
        return self.size

    def rows(self, g: int) -> slice:
        """The candidate rows of object g."""
        return slice(self.bounds[g], self.bounds[g + 1])

    # ------------------------------------------------------------------ geometry per candidate

    def sdf(
        self, points: torch.Tensor, rows: torch.Tensor | None = None
    ) -> tuple[torch.Tensor, torch.Tensor]:
        """Each candidate's object's signed distance and gradient (as `GraspObject.sdf`).

        points: (B, ..., 3), row b in candidate b's object; or with `rows` (N,) (the candidate of
        each point), points (N, 3).
        """
        if len(self.objects) == 1:
            return self.objects[0].sdf(points)
        leading = points.shape[0] if points.dim() > 1 else None
        if leading != (len(rows) if rows is not None else self.size):
            raise ValueError(
                f"ObjectBatch.sdf: points {tuple(points.shape)} must lead with one row per "
                f"candidate ({self.size}), or per entry of `rows`"
            )
        owner = self.owner.to(points.device)
        owner = owner[rows] if rows is not None else owner
        owner = owner.reshape(owner.shape + (1,) * (points.dim() - 1 - owner.dim()))
        field = self._stacked_field()
        if field is not None:
            return field(points, owner)
        return self._sdf_each(points, owner)

    def _stacked_field(self):
        if self._field is None:
            grids = [getattr(o, "sdf_grid", None) for o in self.objects]
            factors = {g.refine_factors for g in grids if g is not None}
            if all(g is not None for g in grids) and len(factors) == 1:
                from sdx.objects.sdf import GridSDF

                self._field = GridSDF(grids)
            else:
                self._field = False
        return self._field or None

    def _sdf_each(self, points: torch.Tensor, owner: torch.Tensor):
        """Objects without a grid (analytic test shapes), or grids that cannot be stacked
        (different refine factors): one query per object."""
        shape = points.shape[:-1]
        flat = points.reshape(-1, 3)
        which = torch.broadcast_to(owner, shape).reshape(-1)
        order = torch.argsort(which, stable=True)
        pieces = []
        for g, obj in enumerate(self.objects):
            index = order[which[order] == g]
            pieces.append((index, *obj.sdf(flat.index_select(0, index))))
        index = torch.cat([p[0] for p in pieces])
        distance = torch.cat([p[1] for p in pieces])
        gradient = torch.cat([p[2] for p in pieces])
        inverse = torch.empty_like(index)
        inverse[index] = torch.arange(len(index), device=index.device)
        return distance[inverse].reshape(shape), gradient[inverse].reshape(*shape, 3)

    def surface_samples(
        self, count: int, generators: Sequence[torch.Generator], dtype: torch.dtype
    ) -> torch.Tensor:
        """`count` surface samples of each object, drawn with its own generator (a random subset,
        as a single-object refiner draws it): (count, 3) for one object, else (B, count, 3)
        (an object with fewer samples is padded with points `FAR_AWAY`)."""
        picked = []
        for obj, generator in zip(self.objects, generators, strict=True):
            pick = torch.randperm(obj.surface_points.shape[0], generator=generator)[:count]
            picked.append(obj.surface_points[pick].to(dtype))
        if len(picked) == 1:
            return picked[0]
        width = max(len(p) for p in picked)
        padded = torch.full((len(picked), width, 3), FAR_AWAY, dtype=dtype)
        for g, p in enumerate(picked):
            padded[g, : len(p)] = p
        return padded[self.owner]

    def centres(self, dtype: torch.dtype) -> torch.Tensor:
        """(B, 1, 3) each candidate's object centre (`object_centre`), to broadcast over contacts."""
        centres = torch.stack([object_centre(o, dtype) for o in self.objects])
        return centres[self.owner][:, None]

    def boxes(self, dtype: torch.dtype) -> tuple[torch.Tensor, torch.Tensor] | None:
        """Each candidate's object's axis-aligned bounding box, (low, high) each (B, 1, 3), or
        (1, 1, 3) for one object; None when an object has no mesh (analytic test shapes).
        Built once per dtype: the refiners ask at every step."""
        if dtype not in self._boxes:
            meshes = [getattr(o, "mesh", None) for o in self.objects]
            box = None
            if all(m is not None for m in meshes):
                bounds = torch.as_tensor(np.stack([m.bounds for m in meshes]), dtype=dtype)
                if len(self.objects) > 1:
                    bounds = bounds[self.owner]  # (G, 2, 3) -> (B, 2, 3)
                box = bounds[:, :1], bounds[:, 1:]
            self._boxes[dtype] = box
        return self._boxes[dtype]

    def half_diagonals(self, dtype: torch.dtype) -> torch.Tensor:
        """(B, 1, 1) half the oriented bounding box diagonal of each candidate's object (m)."""
        lengths = torch.tensor([obb_half_diagonal(o) for o in self.objects], dtype=dtype)
        return lengths[self.owner][:, None, None]

    def planes(self):
        """The table under each candidate: the `SupportPlane` for one object, a `PlaneBatch` for
        several, None when the objects have no table (analytic test objects)."""
        planes = [support_plane_of(o) for o in self.objects]
        if all(p is None for p in planes):
            return None
        if any(p is None for p in planes):
            raise UserError(
                "objects with a table and objects without one cannot share a batch: "
                + ", ".join(o.id for o, p in zip(self.objects, planes, strict=True) if p is None)
                + " declare no support plane."
            )
        if len(planes) == 1:
            return planes[0]
        return PlaneBatch(
            np.stack([p.normal for p in planes])[self.owner.numpy()],
            np.array([p.offset for p in planes])[self.owner.numpy()],
        )


class PlaneBatch:
    """One support plane per candidate (object frame); `tensors` broadcast over primitives."""

    def __init__(self, normals: np.ndarray, offsets: np.ndarray):
        self.normals = np.asarray(normals, dtype=np.float64)  # (B, 3)
        self.offsets = np.asarray(offsets, dtype=np.float64)  # (B,)

    def tensors(self, dtype: torch.dtype, device=None) -> tuple[torch.Tensor, torch.Tensor]:
        """(normal (B, 1, 3), offset (B, 1)), shaped like `SupportPlane.tensors` per candidate."""
        return (
            torch.as_tensor(self.normals, dtype=dtype, device=device)[:, None],
            torch.as_tensor(self.offsets, dtype=dtype, device=device)[:, None],
        )
