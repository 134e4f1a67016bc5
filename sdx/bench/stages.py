"""The stages a bench work unit can run after synthesis; each writes records into the batch.

Every stage is `stage(hand, obj, batch, config) -> None`. Verdict records are bools with a
`<name>_reason` column beside them ("" on success).
"""

from __future__ import annotations

import numpy as np
import torch

HUMAN_REFERENCE_SAMPLES = 32
"""Prior samples a grasp without a human seed is compared against (the best match counts)."""
GENERATOR_VERDICT = "filter_passed"
"""Record a generator sets False on candidates its own filters rejected (e.g. dexonomy): they
are output only to fill the fixed budget per object, so every verdict counts them as failures."""


CLOSING_MEASUREMENTS = (
    ("closing_push_m", "closing_push_mm", 1000.0),
    ("bodies_in_contact", "bodies_in_contact", 1.0),
)
"""(simulator measurement, record suffix, scale): how far the object moved between the pregrasp
and the end of the squeeze (mm) and how many hand bodies touch it then."""


def apply_generator_verdict(batch, record: str, reason: str | None = None) -> None:
    """Make verdict `record` False (and its `reason` record "generator_rejected") where the
    generator rejected the candidate; the metric values themselves are left as measured."""
    if GENERATOR_VERDICT not in batch.records or record not in batch.records:
        return
    rejected = ~np.asarray(batch.records[GENERATOR_VERDICT]).astype(bool)
    batch.records[record] = np.asarray(batch.records[record]).astype(bool) & ~rejected
    if reason is not None and reason in batch.records:
        why = np.asarray(batch.records[reason]).astype(object)
        why[rejected] = "generator_rejected"
        batch.records[reason] = why.astype(str)


def metrics(hand, obj, batch, config) -> None:
    from sdx.metrics.evaluate import evaluate_batch

    evaluate_batch(hand, obj, batch)
    apply_generator_verdict(batch, "fc_success", "fc_reason")
    apply_generator_verdict(batch, "contact_success")


def _human_axes(keypoints: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
    """Approach and fingers axes (M, 3) of human hands from keypoints (M, 21, 3), MANO order."""
    fingers = torch.nn.functional.normalize(keypoints[:, 9] - keypoints[:, 0], dim=-1)
    radial = keypoints[:, 5] - keypoints[:, 17]  # little MCP -> index MCP, toward the thumb
    # Right hand: fingers × radial points out of the back of the hand; the palm faces the other way.
    return -torch.nn.functional.normalize(
        torch.linalg.cross(fingers, radial, dim=-1), dim=-1
    ), fingers


def human_likeness(hand, obj, batch, config) -> None:
    from sdx.metrics.human_likeness import grasp_human_likeness

    if not hand.keypoint_names:
        batch.set_record("human_likeness", np.full(len(batch), np.nan))
        return
    if batch.human_keypoints is not None:
        reference = batch.human_keypoints
        batch.meta["human_likeness_reference"] = "the candidate's own human seed"
    else:
        from sdx.generation import derive_seed
        from sdx.human.prior import load_default_prior

        sample = load_default_prior().sample(
            obj, HUMAN_REFERENCE_SAMPLES, derive_seed(config.seed, "human_likeness", obj.id) % 2**31
        )
        reference = sample.keypoints
        batch.meta["human_likeness_reference"] = (
            f"best of {HUMAN_REFERENCE_SAMPLES} prior samples (synthetic prior)"
        )
    approach, fingers = _human_axes(reference.to(hand.dtype))
    scores = grasp_human_likeness(hand, batch, reference, approach, fingers)
    batch.set_record("human_likeness", scores.detach().cpu().numpy())


def disturbance_test(hand, obj, batch, simulator: str, protocol: str, record: str) -> None:
    """Run a disturbance `protocol` on `simulator` and store its verdicts as `record`, with the
    reasons and what closing alone did (the DexGraspBench and MultiDex columns)."""
    from sdx.admission import keyframes_of
    from sdx.simulation import SimHand, SimObject, load_simulator

    sim = load_simulator(simulator)
    results = sim.run(
        protocol, SimHand.from_hand(hand), SimObject.from_grasp_object(obj), keyframes_of(batch)
    )
    batch.set_record(record, np.array([r.success for r in results], dtype=bool))
    batch.set_record(f"{record}_reason", np.array([r.reason for r in results], dtype=str))
    # What the closing motion alone did (simulators that measure it; NaN where not simulated).
    for key, name, scale in CLOSING_MEASUREMENTS:
        values = np.array([r.measurements.get(key, np.nan) for r in results], dtype=float)
        if np.isfinite(values).any():
            batch.set_record(f"{record}_{name}", scale * values)
    apply_generator_verdict(batch, record, f"{record}_reason")
    batch.meta[f"{record}_settings"] = sim.settings()


def bench(hand, obj, batch, config) -> None:
    """Floating-hand DexGraspBench disturbance test (MuJoCo by default)."""
    disturbance_test(hand, obj, batch, config.bench_sim, "dexgraspbench", "bench_success")


def multidex(hand, obj, batch, config) -> None:
    """GenDexGrasp / MultiDex 6-axis disturbance test."""
    disturbance_test(hand, obj, batch, config.sim, "multidex", "multidex_success")


def admit(hand, obj, batch, config) -> None:
    """A = A_coll ∧ A_FC ∧ A_IK ∧ A_lift: UR5e IK and a simulated lift."""
    from sdx.admission import admit_batch
    from sdx.simulation import load_simulator

    admit_batch(hand, obj, batch, load_simulator(config.sim))
