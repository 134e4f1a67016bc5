"""The human side of SynManDex: a human hand model, human pre-grasp data and the diffusion prior.

    >>> from sdx.human import HumanHand, load_default_prior
    >>> prior = load_default_prior()
    >>> pregrasp = prior.sample(obj, n=16, seed=0)       # obj from sdx.objects
    >>> pregrasp.keypoints.shape                          # (16, 21, 3), object frame
    >>> HumanHand().approach(pregrasp.wrist)              # (16, 3) palm normals

Modules: `hand` (the 21-keypoint hand model), `synthetic` (sdx's synthetic pre-grasp source),
`datasets` (GRAB and ContactPose loaders), `prior` (the DDPM), `training` (data sets and the
training loop), `evaluation` (how a prior is scored). See docs/human-prior.md.
"""

from __future__ import annotations

from sdx._lazy import lazy_exports

_EXPORTS = {
    **dict.fromkeys(
        (
            "FINGERS",
            "GRASP_TYPES",
            "JOINT_LIMITS",
            "JOINT_NAMES",
            "KEYPOINT_NAMES",
            "NUM_JOINTS",
            "HandPlausibility",
            "HumanHand",
            "human_keypoints",
        ),
        "sdx.human.hand",
    ),
    **dict.fromkeys(("HumanPregrasp", "PriorModel", "load_default_prior"), "sdx.human.prior"),
    **dict.fromkeys(
        ("SYNTHETIC_SOURCE", "SyntheticPregrasps", "synthesize_pregrasps"), "sdx.human.synthetic"
    ),
}
__all__ = sorted(_EXPORTS)
__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
