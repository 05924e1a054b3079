"""The robot (thesis Alg. 1): perception into the semantic map, understanding commands,
planning from its beliefs, executing and monitoring Petri Net Plans, revising its beliefs."""

from kbengine.agent.robot import CommandOutcome, Robot, StepOutcome

__all__ = ["CommandOutcome", "Robot", "StepOutcome"]
