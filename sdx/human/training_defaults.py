"""The default training set of the shipped prior, in a module the CLI reads without torch."""

DEFAULT_HELD_OUT_CLASSES = ("pitcher", "flashlight", "remote")
"""sdx-312 classes the shipped prior never sees, kept for evaluation: a handled vessel, an elongated
cylinder and a flat bar, each with relatives in training (teapot/mug, bottle/flute, phone)."""

DEFAULT_PER_OBJECT = 32
"""Synthetic pre-grasps per object in the default training set."""
