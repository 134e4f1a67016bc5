"""Simulated execution of grasps: the Simulator protocol, phases, verdicts and shared data types.

>>> from sdx.simulation import GraspKeyframes, SimHand, SimObject, load_simulator
>>> sim = load_simulator("sapien")
>>> results = sim.run("lift", SimHand.from_hand(hand), SimObject.from_mesh("box", mesh), keyframes)
"""

from __future__ import annotations

from sdx.simulation.phases import PHASES, LiftPlan, PhaseSchedule, lift_plan
from sdx.simulation.protocol import Simulator, check_protocol, load_simulator, missing_requirements
from sdx.simulation.types import (
    KEYFRAMES,
    MASS_CAP,
    ArmPlan,
    GraspKeyframes,
    SimHand,
    SimObject,
    SimResult,
    Trajectory,
)
from sdx.simulation.verdicts import (
    DEXGRASPBENCH,
    DEXGRASPNET,
    DISTURBANCE_PROTOCOLS,
    MULTIDEX,
    DisturbanceProtocol,
    disturbance_verdict,
    lift_verdict,
    pose_change,
)

__all__ = [
    "DEXGRASPBENCH",
    "DEXGRASPNET",
    "DISTURBANCE_PROTOCOLS",
    "KEYFRAMES",
    "MASS_CAP",
    "MULTIDEX",
    "PHASES",
    "ArmPlan",
    "DisturbanceProtocol",
    "GraspKeyframes",
    "LiftPlan",
    "PhaseSchedule",
    "SimHand",
    "SimObject",
    "SimResult",
    "Simulator",
    "Trajectory",
    "check_protocol",
    "disturbance_verdict",
    "lift_plan",
    "lift_verdict",
    "load_simulator",
    "missing_requirements",
    "pose_change",
]
