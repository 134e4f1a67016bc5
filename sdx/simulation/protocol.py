"""The `Simulator` protocol every simulator plugin implements, and how the core finds one by name.

A plugin's entry point (group `sdx.simulators`) is a `SimulatorSpec` whose `factory` builds an
object with this interface; the core never imports a plugin by name. Example::

    from sdx.simulation import load_simulator
    sim = load_simulator("sapien")
    results = sim.run("lift", hand, obj, keyframes)          # list[SimResult], one per candidate
"""

from __future__ import annotations

import importlib.util
from typing import Any, Protocol, runtime_checkable

from sdx.errors import PluginError, UserError
from sdx.simulation.types import ArmPlan, GraspKeyframes, SimHand, SimObject, SimResult


@runtime_checkable
class Simulator(Protocol):
    """Plays grasp keyframes in a physics engine and returns one `SimResult` per candidate."""

    name: str
    """The plugin name (`--sim NAME`)."""
    protocols: tuple[str, ...]
    """What `run` accepts: "lift" and/or disturbance tests ("multidex", "dexgraspnet", "dexgraspbench")."""

    def run(
        self,
        protocol: str,
        hand: SimHand,
        obj: SimObject,
        keyframes: GraspKeyframes,
        arm: ArmPlan | None = None,
        record: bool = False,
    ) -> list[SimResult]:
        """Simulate every candidate. `arm`: play the lift on the UR5e (candidates without A_IK are
        returned unsimulated with the IK reason). `record`: attach trajectories to the results.
        Bad candidates (NaN joints) come back as failed results with the reason; they never raise."""
        ...

    def settings(self) -> dict[str, Any]:
        """Engine, version, timestep, control rate, phase durations, friction rules: recorded with results."""
        ...


def check_protocol(simulator: Simulator, protocol: str) -> None:
    """Raise a UserError when `simulator` does not implement `protocol`."""
    if protocol not in simulator.protocols:
        raise UserError(
            f"simulator {simulator.name!r} has no protocol {protocol!r}; it has {', '.join(simulator.protocols)}."
        )


def missing_requirements(spec: Any) -> list[str]:
    """Modules in `spec.requires` that cannot be imported."""
    return [module for module in spec.requires if importlib.util.find_spec(module) is None]


def load_simulator(name: str, **options: Any) -> Simulator:
    """Build the simulator plugin `name` (entry point group `sdx.simulators`).

    A plugin whose engine is not installed raises a PluginError naming the package to install.
    """
    from sdx.registry import find_record, load_record

    record = find_record("sdx.simulators", name)
    spec = load_record(record)
    missing = missing_requirements(spec)
    if missing:
        raise PluginError(
            f"simulator {name!r} needs the Python package(s) {', '.join(missing)}, which are not installed; "
            f"install them (pip install {' '.join(PIP_NAMES.get(m, m) for m in missing)})."
        )
    simulator = spec.build(**options)
    if not isinstance(simulator, Simulator):
        raise PluginError(
            f"simulator plugin {name!r} from {record.distribution} built a {type(simulator).__name__}, "
            "which does not implement sdx.simulation.Simulator (name, protocols, run, settings)."
        )
    simulator.provenance = record.provenance
    return simulator


PIP_NAMES = {"sapien": "sapien", "mujoco": "mujoco", "mani_skill": "mani-skill"}
"""Import name -> pip distribution name, for the install hint."""
