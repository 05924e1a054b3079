"""Scenarios (docs/scenario.md): the file format, the ``[knowledge]`` loader and the bundled
scenarios. The runner that plays a scenario with the robot is
:mod:`kbengine.scenario.runner` (it stands above the agent, so this face does not import it)."""

from kbengine.scenario.bundled import bundled_scenario
from kbengine.scenario.format import Scenario, Step, load_scenario, loads_scenario
from kbengine.scenario.knowledge import load_knowledge

__all__ = ["Scenario", "Step", "bundled_scenario", "load_knowledge", "load_scenario", "loads_scenario"]
