"""``sandy repl``: the interactive console (shared/spec/cli.md).

Utterances go to the robot as a person would say them; lines starting with ``:`` are
console commands (``:help`` lists them). A clarification question is answered on the next
line. History and tab completion of the robot's vocabulary (known names, classes, words,
console commands) come from prompt_toolkit; tables from rich. No input line crashes the
console: every error is one message. Ctrl-C interrupts a running plan, Ctrl-D exits. The
KB persists between sessions in a journal folder (``--kb-dir``, default ``~/.sandy/kb``).
"""

from __future__ import annotations

import shlex
import sys
import threading
from collections.abc import Iterable
from pathlib import Path
from typing import Any

from rich.console import Console
from rich.table import Table

from kbengine.errors import KBError

__all__ = ["Console_", "run_repl", "COMMANDS"]

#: The console commands and their one-line help.
COMMANDS = {
    ":help": "this list",
    ":point": ":point TARGET UTTERANCE -- label what you point at (TARGET: a name or x,y)",
    ":observe": "the robot looks around and recognises what it knows",
    ":kb": ":kb [PATTERN] -- what the robot believes (instances, facts matching PATTERN)",
    ":ask": ":ask GOAL -- run a read-only Prolog goal on the KB",
    ":world": "the simulated world's ground truth",
    ":plan": "the last plan",
    ":pnp": ":pnp [FILE] -- the last Petri Net Plan (places/transitions; FILE: write PNML)",
    ":explain": "why the last command was grounded as it was",
    ":save": ":save DIR -- write world.png, PDDL, PNML, DOT and the semantic map folder into DIR",
    ":load": ":load SCENARIO_OR_WORLD -- start again from a file",
    ":wait": ":wait SECONDS -- let simulated time pass",
    ":quit": "leave (Ctrl-D too)",
}

class Console_:
    """The console's state: one robot, its last results, and how to print them.

    Separate from the prompt loop so that it can be driven line by line in tests.
    """

    def __init__(self, target: str | None, *, out: Console | None = None,
                 kb_dir: Path | None = None) -> None:
        self.out = out or Console(stderr=False, highlight=False)
        self.kb_dir = kb_dir
        self.robot: Any = None
        self.last: Any = None
        self.busy = threading.Event()
        self.load(target)

    # -- loading ---------------------------------------------------------------------
    def load(self, target: str | None) -> None:
        """Start from a scenario or world file (or the Sandy scenario's world)."""
        from kbengine.agent.robot import Robot
        from kbengine.kb.engine import KnowledgeBase
        from kbengine.scenario.bundled import bundled_scenario
        from kbengine.scenario.format import load_scenario

        # without a file: the world of the Sandy scenario (its steps are not played)
        scenario = load_scenario(target or bundled_scenario("sandy.toml"))
        kb = None
        resumed = False
        if self.kb_dir is not None:
            self.kb_dir.mkdir(parents=True, exist_ok=True)
            kb = KnowledgeBase(journal_dir=self.kb_dir)
            resumed = bool(kb.instances())
        old = self.robot
        self.robot = Robot(scenario, kb=kb, narrate=self._narrate, skip_knowledge=resumed)
        if old is not None and old.kb is not self.robot.kb:
            old.kb.close()
        self.out.print(f"[bold]{scenario.name}[/bold] -- {len(self.robot.kb.instances())} known things"
                       + (" (knowledge resumed from the journal)" if resumed else ""))

    def _narrate(self, line: str) -> None:
        self.out.print(f"[dim]{line}[/dim]", markup=True, highlight=False)

    # -- vocabulary for completion ---------------------------------------------------------
    def vocabulary(self) -> list[str]:
        """Words to complete: console commands, known names, classes, lexical references."""
        words = set(COMMANDS)
        try:
            kb = self.robot.kb
            words |= set(kb.instances())
            words |= {c.replace("_", " ") for c in kb.classes()}
            words |= set(self.robot.lexicon.words()) if hasattr(self.robot.lexicon, "words") else set()
        except Exception:  # completion must never break the prompt
            pass
        words |= {"go to", "bring me", "take", "put", "follow me", "find", "this is", "there is"}
        return sorted(words)

    # -- one line ------------------------------------------------------------------------
    def handle(self, line: str) -> bool:
        """Handle one input line; return False when the console should exit."""
        line = line.strip()
        if not line:
            return True
        try:
            if line.startswith(":"):
                return self._command(line)
            if self.robot.pending is not None:
                outcome = self.robot.answer(line)
            else:
                outcome = self.robot.hear(line, speaker=self.robot.scenario.first_person)
            self.last = outcome
            self._show_outcome(outcome)
        except KeyboardInterrupt:
            self.out.print("[yellow]interrupted: the plan was stopped[/yellow]")
        except (KBError, ValueError, TypeError, KeyError, IndexError, OSError) as exc:
            self.out.print(f"[red]error:[/red] {exc}")
        except Exception as exc:  # the console never crashes on an input line
            self.out.print(f"[red]internal error:[/red] {type(exc).__name__}: {exc}")
        return True

    def _show_outcome(self, outcome: Any) -> None:
        colour = {"done": "green", "learned": "green", "asked": "yellow"}.get(outcome.status, "red")
        self.out.print(f"[{colour}]{outcome.status}[/{colour}]: {outcome.reply}")
        if outcome.plan:
            self._plan_table(outcome.plan)

    def _plan_table(self, plan: Iterable[str]) -> None:
        table = Table(title="plan")
        table.add_column("#", justify="right")
        table.add_column("action")
        for i, action in enumerate(plan, 1):
            table.add_row(str(i), action)
        self.out.print(table)

    def _command(self, line: str) -> bool:
        try:
            parts = shlex.split(line)
        except ValueError as exc:
            self.out.print(f"[red]error:[/red] {exc}")
            return True
        name, args = parts[0], parts[1:]
        robot = self.robot
        if name in (":quit", ":q", ":exit"):
            return False
        if name == ":help":
            table = Table(title="console commands (anything else is said to the robot)")
            table.add_column("command")
            table.add_column("what it does")
            for cmd, text in COMMANDS.items():
                table.add_row(cmd, text)
            self.out.print(table)
        elif name == ":point":
            if len(args) < 2:
                self.out.print("usage: :point TARGET UTTERANCE")
                return True
            target: Any = args[0]
            if "," in target:
                x, y = target.split(",", 1)
                target = (float(x), float(y))
            outcome = robot.label(" ".join(args[1:]), target, speaker=robot.scenario.first_person)
            self._show_outcome(outcome)
        elif name == ":observe":
            self._show_outcome(robot.observe())
        elif name == ":kb":
            self._kb_table(args[0] if args else None)
        elif name == ":ask":
            rows = robot.kb.ask_text(" ".join(args))
            self.out.print(f"{len(rows)} answer(s)")
            for row in rows[:50]:
                self.out.print("  " + (", ".join(f"{k} = {v}" for k, v in row.items()) or "true"))
        elif name == ":world":
            self._world_table()
        elif name == ":plan":
            if robot.plans:
                self._plan_table(robot.plans[-1])
            else:
                self.out.print("no plan yet")
        elif name == ":pnp":
            net = robot.last_net
            if net is None:
                self.out.print("no Petri Net Plan yet")
            else:
                import planner.pnp as pnp

                report = pnp.check(net)
                self.out.print(f"{report.places} places, {report.transitions} transitions, "
                               f"safe={report.safe}, goal reachable={report.goal_reachable}")
                if args:
                    pnp.write_pnml(net, Path(args[0]))
                    self.out.print(f"wrote {args[0]}")
        elif name == ":explain":
            self._explain()
        elif name == ":save":
            if not args:
                self.out.print("usage: :save DIR")
                return True
            for path in robot.write_artifacts(Path(args[0])):
                self.out.print(f"wrote {path}")
            folder = Path(args[0]) / "semantic_map"
            robot._semantic_map().save(folder)  # SM = (R, M, P) as one folder
            self.out.print(f"wrote {folder}/")
        elif name == ":load":
            self.load(args[0] if args else None)
        elif name == ":wait":
            robot.wait(float(args[0]) if args else 1.0)
            self.out.print(f"t = {robot.world.time:.1f} s")
        else:
            self.out.print(f"unknown command {name}; :help lists them")
        return True

    def _kb_table(self, pattern: str | None) -> None:
        from kbengine.kb.engine import Var

        kb = self.robot.kb
        table = Table(title="what Sandy believes")
        table.add_column("entity")
        table.add_column("class")
        table.add_column("facts")
        for name in sorted(kb.instances()):
            if pattern and pattern not in name:
                continue
            row = kb.ask_one("instance_of", name, Var("C"))
            facts = []
            for pred in ("on", "in", "held_by", "not_on", "not_in", "usually_stores", "color"):
                for r in kb.ask(pred, name, Var("V")):
                    facts.append(f"{pred}({name}, {r['V']})")
            table.add_row(name, str(row["C"]) if row else "", "; ".join(facts))
        self.out.print(table)

    def _world_table(self) -> None:
        world = self.robot.world
        table = Table(title=f"the world at t = {world.time:.1f} s")
        table.add_column("thing")
        table.add_column("class")
        table.add_column("where")
        for name, ent in sorted(world.entities.items()):
            where = next((f"{k} {getattr(ent, k)}" for k in ("on", "in_", "held_by") if getattr(ent, k, None)),
                         f"({ent.center[0]:.2f}, {ent.center[1]:.2f})")
            table.add_row(name, ent.cls, where.replace("in_", "in"))
        for name, person in sorted(world.people.items()):
            x, y, h = person.pose
            table.add_row(name, "person", f"({x:.2f}, {y:.2f}) facing {h:.0f}°, attention={person.attention}")
        x, y, h = world.robot.pose
        table.add_row("robot", "robot", f"({x:.2f}, {y:.2f}) facing {h:.0f}°")
        self.out.print(table)

    def _explain(self) -> None:
        result = getattr(self.robot, "last_grounding", None)
        if result is None:
            self.out.print("nothing grounded yet")
            return
        table = Table(title=f"grounding: {getattr(result.status, 'value', result.status)}")
        table.add_column("role")
        table.add_column("candidates considered")
        for role, lines in (result.explanations or {}).items():
            table.add_row(role, "\n".join(lines))
        self.out.print(table)


def run_repl(target: str | None, *, kb_dir: Path | None = None) -> int:
    """Run the console until :quit or Ctrl-D; return the exit code."""
    from prompt_toolkit import PromptSession
    from prompt_toolkit.completion import Completer, Completion
    from prompt_toolkit.history import FileHistory, InMemoryHistory

    home = Path.home() / ".sandy"
    kb_dir = kb_dir or home / "kb"
    try:
        console = Console_(target, kb_dir=kb_dir)
    except KBError as exc:
        print(f"sandy repl: error: {exc}", file=sys.stderr)
        return 2

    class VocabularyCompleter(Completer):
        def get_completions(self, document, complete_event):  # type: ignore[no-untyped-def]
            word = document.get_word_before_cursor(WORD=True)
            for candidate in console.vocabulary():
                if candidate.startswith(word) and candidate != word:
                    yield Completion(candidate, start_position=-len(word))

    try:
        home.mkdir(parents=True, exist_ok=True)
        history: Any = FileHistory(str(home / "history"))
    except OSError:
        history = InMemoryHistory()
    session: PromptSession[str] = PromptSession(history=history, completer=VocabularyCompleter())
    console.out.print("Talk to Sandy, or type :help. Ctrl-D leaves.")
    while True:
        prompt = "answer> " if console.robot.pending is not None else "sandy> "
        try:
            line = session.prompt(prompt)
        except KeyboardInterrupt:
            continue
        except EOFError:
            break
        if not console.handle(line):
            break
    console.out.print("bye")
    return 0
