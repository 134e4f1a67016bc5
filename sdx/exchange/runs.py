"""The grasps of a run folder an exporter writes: every result file, filtered by a verdict."""

from __future__ import annotations

import json
from collections.abc import Iterator
from pathlib import Path

import numpy as np
import torch

from sdx.errors import UserError
from sdx.grasp import GraspBatch

SELECTIONS = {"admitted": "admitted", "fc": "fc_success", "all": None}
"""`--select` value -> the boolean record a grasp must have set (None: every grasp)."""


def result_files(run: Path) -> list[tuple[str, Path]]:
    """(hand, result file) for a synth run folder or a bench folder (one run store per hand)."""
    found = []
    stores = (
        [run]
        if (run / "results").is_dir()
        else [p for p in sorted(run.iterdir()) if (p / "results").is_dir()]
        if run.is_dir()
        else []
    )
    for store in stores:
        config = (
            json.loads((store / "config.json").read_text())
            if (store / "config.json").exists()
            else {}
        )
        hand = (
            config.get("hand", {}).get("name")
            if isinstance(config.get("hand"), dict)
            else config.get("hand")
        )
        for path in sorted((store / "results").glob("*/*.npz")):
            found.append((hand or GraspBatch.load(path).hand, path))
    if not found:
        raise UserError(
            f"{run} has no result files; point at a folder written by `sdx synth` or `sdx bench`."
        )
    return found


def selected_batches(run: Path, select: str) -> Iterator[tuple[str, GraspBatch, GraspBatch]]:
    """(hand, result, the chosen grasps of it) in float64 for every result of `run` that has
    grasps passing `select` ("admitted", "fc" or "all")."""
    if select not in SELECTIONS:
        raise UserError(f"--select must be one of {', '.join(SELECTIONS)}, got {select!r}.")
    record = SELECTIONS[select]
    for hand_name, path in result_files(run):
        batch = GraspBatch.load(path, dtype=torch.float64)
        if record is not None and record not in batch.records:
            raise UserError(
                f"{path} has no `{record}` records; run `sdx admit` first or pass --select all."
            )
        keep = (
            np.ones(len(batch), bool) if record is None else np.asarray(batch.records[record], bool)
        )
        if keep.any():
            yield hand_name, batch, batch.select(keep)
