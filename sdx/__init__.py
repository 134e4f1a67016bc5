"""sdx: dexterous grasp synthesis, grounding and admission for any robot hand.

The package is organised by the stages of one data flow (see docs/ and docs/design.md):
hands and objects are the inputs, metrics judge grasps, generators make them, simulators
admit them, and `sdx bench` compares methods. Plugins (hands, simulators, generators) are
found through entry points by `sdx.registry`.
"""

__version__ = "0.1.0"
