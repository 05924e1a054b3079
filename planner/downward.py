"""Fast Downward without its driver: the translator in a fork of this interpreter, then
only the ``downward`` search binary (thesis 6.2.2: "a generic planner").

Fast Downward's command-line driver starts two Python interpreters and three processes per
plan; on the robot's small tasks that start-up is most of a plan call. Here the translator
(the Python package shipped in the up-fast-downward wheel) is imported once into this
process. A small task (at most :data:`IN_PROCESS_GROUNDINGS` candidate groundings: a few
milliseconds of translation, bounded by its size) is translated right here; a larger one in
a forked child (:func:`planner.process.run_forked`) that the timeout can stop. Either writes
``output.sas``; the search binary then reads it exactly as under the driver, with the
driver's own search options (its alias table is read from the wheel), so the plans are the
driver's plans (a test compares them). The search runs in its own session under the
caller's timeout.

>>> sorted(SEARCH)
['fast-downward', 'fast-downward-opt']
"""

from __future__ import annotations

import contextlib
import functools
import importlib.machinery
import importlib.util
import io
import sys
import threading
import time
from pathlib import Path
from types import ModuleType
from typing import TYPE_CHECKING

from planner.domain import ACTIONS
from planner.process import ProcessOutcome, run_forked, run_process

if TYPE_CHECKING:
    from planner.domain import PlanningTask

__all__ = ["IN_PROCESS_GROUNDINGS", "SEARCH", "groundings", "root", "run", "search_options",
           "unavailable"]

IN_PROCESS_GROUNDINGS = 400
"""Tasks with at most this many candidate groundings (:func:`groundings`) are translated in
this process; the translator takes well under 50 ms on them. Larger tasks are translated in
a forked child that the timeout can stop (the whole 50-place map: seconds)."""

_TRANSLATING = threading.Lock()
"""The translator keeps its options in a module global: one translation at a time."""

SEARCH: dict[str, tuple[str, ...]] = {
    "fast-downward": ("alias", "lama-first"),
    "fast-downward-opt": ("--search", "astar(lmcut())"),
}
"""Each Fast Downward engine's search: a driver alias (``("alias", NAME)``) or the search
binary's options themselves."""

TRANSLATE_INPUT_ERROR = 31
"""The translator's exit code for a PDDL file it cannot parse (driver/returncodes.py)."""

TRANSLATE_OUT_OF_MEMORY = 20
"""The translator's exit code when it runs out of memory."""


def root() -> Path | None:
    """The Fast Downward folder inside the up-fast-downward wheel, or ``None``."""
    spec = importlib.util.find_spec("up_fast_downward")
    if spec is None or not spec.submodule_search_locations:
        return None
    return Path(next(iter(spec.submodule_search_locations))) / "downward"


def _search_binary(folder: Path) -> Path:
    return folder / "builds" / "release" / "bin" / "downward"


def _translator_package(folder: Path) -> Path:
    return folder / "builds" / "release" / "bin" / "fast_downward"


def unavailable(folder: Path | None = None) -> str | None:
    """Why Fast Downward cannot run here, or ``None`` when it can."""
    folder = folder if folder is not None else root()
    if folder is None:
        return "the up-fast-downward package is not installed"
    if not (_translator_package(folder) / "translate" / "main.py").is_file():
        return f"Fast Downward's translator is missing under {_translator_package(folder)}"
    if not _search_binary(folder).is_file():
        return f"Fast Downward's search binary is missing under {folder / 'builds'}"
    return None


def _load_package(name: str, folder: Path) -> ModuleType:
    """Import the package in ``folder`` under ``name`` (without touching ``sys.path``)."""
    if name in sys.modules:
        return sys.modules[name]
    init = folder / "__init__.py"
    if init.is_file():
        spec = importlib.util.spec_from_file_location(
            name, init, submodule_search_locations=[str(folder)])
    else:  # a namespace package, as Fast Downward's bin/fast_downward is
        spec = importlib.machinery.ModuleSpec(name, None, is_package=True)
        spec.submodule_search_locations = [str(folder)]
    assert spec is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module
    if spec.loader is not None:
        spec.loader.exec_module(module)
    return module


@functools.cache
def _translator(folder: Path) -> tuple[ModuleType, ModuleType, ModuleType]:
    """Fast Downward's translator modules (main, options, pddl_parser), imported once.

    The translator's modules import each other as ``fast_downward.translate.*``.
    """
    _load_package("fast_downward", _translator_package(folder))
    from fast_downward.translate import main, options, pddl_parser

    return main, options, pddl_parser


@functools.cache
def search_options(engine: str, folder: Path | None = None) -> tuple[str, ...]:
    """The search binary's options for ``engine`` (an alias is read from the driver's own
    table, ``driver/aliases.py``, so they are exactly what the driver would pass)."""
    kind, *rest = SEARCH[engine]
    if kind != "alias":
        return SEARCH[engine]
    folder = folder if folder is not None else root()
    assert folder is not None
    driver = _load_package("sandy_fast_downward_driver", folder / "driver")
    aliases = importlib.import_module(f"{driver.__name__}.aliases")
    return tuple(aliases.ALIASES[rest[0]])


def _translate(folder: Path, domain: Path, problem: Path, sas: Path) -> int:
    """The translator's ``__main__`` without its interpreter: PDDL to ``sas``; its exit code."""
    main, options, pddl_parser = _translator(folder)
    options.set_options([str(domain), str(problem), "--sas-file", str(sas)])
    try:
        main.main()
    except pddl_parser.ParseError as error:
        print(error)
        return TRANSLATE_INPUT_ERROR
    except MemoryError:
        return TRANSLATE_OUT_OF_MEMORY
    return 0


def groundings(task: PlanningTask) -> int:
    """How many action groundings the translator starts from: for each operator, the product
    of the numbers of objects that fit its parameter types (the translator's work grows with
    it)."""
    total = 0
    for spec in ACTIONS.values():
        product = 1
        for _, expected in spec.parameters:
            product *= sum(1 for name in task.objects if task.snapshot.is_a(name, expected))
        total += product
    return total


def _translate_here(folder: Path, domain: Path, problem: Path, sas: Path) -> ProcessOutcome:
    """Translate in this process (its output captured), as :func:`run_forked` would report."""
    start = time.perf_counter()
    output = io.StringIO()
    with _TRANSLATING, contextlib.redirect_stdout(output):
        code = _translate(folder, domain, problem, sas)
    return ProcessOutcome(code, False, output.getvalue(), "", time.perf_counter() - start)


def run(engine: str, task: PlanningTask, domain: Path, problem: Path, plan: Path,
        timeout: float) -> ProcessOutcome:
    """Translate and search with Fast Downward ``engine`` under ``timeout`` (for both); the
    plan of ``task`` (written as ``domain`` and ``problem``), if any, is written to ``plan``.
    The outcome's exit code is Fast Downward's (driver/returncodes.py): the translator's when
    it failed, else the search's."""
    start = time.perf_counter()
    folder = root()
    assert folder is not None
    _translator(folder)  # imported here, once, so that a fork starts warm
    options = search_options(engine, folder)
    sas = plan.with_name("output.sas")
    sas.unlink(missing_ok=True)
    if groundings(task) <= IN_PROCESS_GROUNDINGS:
        translated = _translate_here(folder, domain, problem, sas)
    else:
        translated = run_forked(lambda: _translate(folder, domain, problem, sas), timeout)
    if translated.timed_out or translated.returncode != 0:
        return translated
    remaining = timeout - (time.perf_counter() - start)
    if remaining <= 0:
        return ProcessOutcome(None, True, translated.stdout, "", time.perf_counter() - start)
    searched = run_process(
        [str(_search_binary(folder)), *options, "--internal-plan-file", str(plan)],
        remaining, cwd=plan.parent, stdin=sas,
    )
    return ProcessOutcome(searched.returncode, searched.timed_out, searched.stdout,
                          searched.stderr, time.perf_counter() - start)
