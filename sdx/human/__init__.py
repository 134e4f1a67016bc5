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

from sdx.human.hand import (
    FINGERS,
    GRASP_TYPES,
    JOINT_LIMITS,
    JOINT_NAMES,
    KEYPOINT_NAMES,
    NUM_JOINTS,
    HandPlausibility,
    HumanHand,
    human_keypoints,
)
from sdx.human.prior import HumanPregrasp, PriorModel, load_default_prior
from sdx.human.synthetic import SYNTHETIC_SOURCE, SyntheticPregrasps, synthesize_pregrasps

__all__ = [
    "FINGERS",
    "GRASP_TYPES",
    "JOINT_LIMITS",
    "JOINT_NAMES",
    "KEYPOINT_NAMES",
    "NUM_JOINTS",
    "SYNTHETIC_SOURCE",
    "HandPlausibility",
    "HumanHand",
    "HumanPregrasp",
    "PriorModel",
    "SyntheticPregrasps",
    "human_keypoints",
    "load_default_prior",
    "synthesize_pregrasps",
]
