"""kbengine: the hub of Sandy -- knowledge, language, the agent and its interfaces.

The folders are the loop of ARCHITECTURE.md: :mod:`~kbengine.kb` (the only package that
talks to SWI-Prolog), :mod:`~kbengine.semantic_map` (SM = (R, M, P)),
:mod:`~kbengine.language` (parsing, grounding, dialogue), :mod:`~kbengine.agent` (the robot),
:mod:`~kbengine.scenario` (files, knowledge loader, runner), :mod:`~kbengine.app` (CLI,
REPL, demo) and :mod:`~kbengine.experiments`.
"""

from importlib.metadata import PackageNotFoundError, version

try:
    __version__ = version("sandy")
except PackageNotFoundError:  # a source tree that was never installed
    __version__ = "0.1.0"

__all__ = ["__version__"]
