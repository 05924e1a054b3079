"""The robot (thesis Alg. 1): perception into the semantic map, understanding commands,
planning from its beliefs, executing and monitoring Petri Net Plans, revising its beliefs."""

from kbengine.agent.outcomes import CommandOutcome, CommandStatus, StepOutcome
from kbengine.agent.robot import Robot

__all__ = ["CommandOutcome", "CommandStatus", "Robot", "StepOutcome"]
