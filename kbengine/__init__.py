"""kbengine: the hub of Sandy -- knowledge, language, the agent and its interfaces.

The folders are the loop of ARCHITECTURE.md: :mod:`~kbengine.kb` (the only package that
talks to SWI-Prolog), :mod:`~kbengine.semantic_map` (SM = (R, M, P)),
:mod:`~kbengine.language` (parsing, grounding, dialogue), :mod:`~kbengine.agent` (the robot),
:mod:`~kbengine.scenario` (files, knowledge loader, runner), :mod:`~kbengine.app` (CLI,
REPL, demo) and :mod:`~kbengine.experiments`.
"""

__all__ = ["__version__"]


def __getattr__(name: str) -> str:
    """``__version__``, read from the installed package's metadata when first asked:
    importing importlib.metadata costs more than the rest of ``sandy --help``."""
    if name != "__version__":
        raise AttributeError(f"module 'kbengine' has no attribute {name!r}")
    from importlib.metadata import PackageNotFoundError, version

    try:
        found = version("sandy")
    except PackageNotFoundError:  # a source tree that was never installed
        found = "0.1.0"
    globals()["__version__"] = found
    return found
