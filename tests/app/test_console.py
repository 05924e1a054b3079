"""The console as a conversation (issue 17), through a real pseudo-terminal (pexpect).

Sessions never go stale (one KB folder per scenario under ``~/.sandy/sessions``, the world
saved beside the journal), a pending question can be dropped, anyone in the world can
speak, the world's changes can be played, pointing is checked like every statement, and
user text is printed as typed. Every test runs with HOME and the working directory in
``tmp_path``, so it writes only there.
"""

from __future__ import annotations

import io
import os
import re
import sys
import time
from pathlib import Path

import pexpect
import pytest

from sim2d.affordance.library import CACHE_ENV

ROOT = Path(__file__).resolve().parents[2]
HOME = str(ROOT / "scenarios" / "home.toml")
SPATIAL = str(ROOT / "scenarios" / "spatial.toml")

#: The prompts: idle (the speaker talks to Sandy) and while a question is pending.
_STYLE = r"(?:\x1b\[[0-9;?]*[A-Za-z])*"  # a terminal that takes colours gets them around the prompt
IDLE = r"sandy>" + _STYLE + " "
ANSWER = r"answer \(or: never mind\)>" + _STYLE + " "
PROMPT = [IDLE, ANSWER]

pytestmark = pytest.mark.slow


def _env(tmp_path: Path, term: str = "dumb") -> dict[str, str]:
    """HOME in tmp_path; the test session's affordance cache (tests/conftest.py) shared."""
    env = {"HOME": str(tmp_path), "PATH": "/usr/bin:/bin", "TERM": term}
    if os.environ.get(CACHE_ENV):
        env[CACHE_ENV] = os.environ[CACHE_ENV]
    return env


class Session:
    """One ``sandy repl`` in a pseudo-terminal; ``said`` is everything it printed."""

    def __init__(self, tmp_path: Path, *args: str, term: str = "dumb") -> None:
        env = _env(tmp_path, term)
        self.log = io.StringIO()
        self.child = pexpect.spawn(sys.executable, ["-m", "kbengine", "repl", *args], cwd=str(tmp_path),
                                   env=env, encoding="utf-8", timeout=60, dimensions=(50, 160))
        self.child.logfile_read = self.log
        self.child.expect("sandy>")

    def say(self, line: str, *expected: str, prompt: str | list[str] = IDLE) -> str:
        """Send a line; wait for each expected pattern in turn, then the prompt; return the output."""
        start = len(self.log.getvalue())
        self.child.sendline(line)
        for pattern in expected:
            self.child.expect(pattern)
        self.child.expect(prompt)
        return self.log.getvalue()[start:]

    @property
    def said(self) -> str:
        return self.log.getvalue()

    def quit(self) -> None:
        self.child.sendline(":quit")
        self.child.expect("bye")
        self.child.expect(pexpect.EOF)
        self.child.close()
        assert self.child.exitstatus == 0


def test_a_restart_of_the_same_world_resumes_the_world_with_the_knowledge(tmp_path: Path) -> None:
    s = Session(tmp_path, HOME)
    assert re.search(r"KB .*\.sandy/sessions/home-[0-9a-f]+", s.said)  # the banner says which KB
    assert "the scenario's knowledge" in s.said  # and that nothing was resumed
    s.say("get the book", r"done: Done\.")
    s.quit()
    s = Session(tmp_path, HOME)  # the same world again: beliefs and world resumed together
    assert "resumed" in s.said
    s.say(":ask held_by(book_1, robot)", r"1 answer\(s\)")
    s.say("put the book on the bed", r"done: Done\.")  # acts on the book it really holds
    s.say(":ask on(book_1, bed_1)", r"1 answer\(s\)")
    s.say(":world", r"book_1 +│ book +│ on bed_1")
    s.say(":reset", "the scenario's knowledge")  # start over: the book is back on the table
    s.say(":ask on(book_1, table_1)", r"1 answer\(s\)")
    s.say(":world", r"book_1 +│ book +│ on table_1")
    s.quit()
    s = Session(tmp_path, HOME, "--fresh")
    assert "resumed" not in s.said and "the scenario's knowledge" in s.said
    s.say(":ask held_by(book_1, robot)", r"0 answer\(s\)")
    s.quit()


def test_a_second_world_under_one_home_has_its_own_knowledge(tmp_path: Path) -> None:
    s = Session(tmp_path, HOME)
    s.say("get the book", r"done: Done\.")
    s.say(":load " + SPATIAL, r"KB .*spatial-[0-9a-f]+")  # :load starts the new world's session
    s.say(":kb book", "nothing known matches 'book'")
    s.say("go to the yellow platform next to the wall", r"goto\(platform_a\)", r"done: Done\.")
    s.quit()
    s = Session(tmp_path, SPATIAL)  # resumes the spatial world, not the flat
    assert "resumed" in s.said
    s.say(":kb bed", "nothing known matches 'bed'")
    s.say(":load " + HOME, "resumed")
    s.say(":ask held_by(book_1, robot)", r"1 answer\(s\)")
    s.say("go to the bed", r"goto\(bed_1\)", r"done: Done\.")
    s.quit()
    folders = sorted(p.name for p in (tmp_path / ".sandy" / "sessions").iterdir())
    assert [f.split("-")[0] for f in folders] == ["home", "spatial"]


def test_kb_dir_chooses_the_folder_and_belongs_to_one_world(tmp_path: Path) -> None:
    kb_dir = tmp_path / "mine"
    s = Session(tmp_path, HOME, "--kb-dir", str(kb_dir))
    assert str(kb_dir) in s.said
    s.say("get the book", r"done: Done\.")
    s.say(":load " + SPATIAL, r"KB .*\.sandy/sessions/spatial-")  # another world: its own folder
    s.say(":load " + HOME, re.escape(str(kb_dir)) + " -- resumed")  # back: the chosen folder
    s.quit()
    assert (kb_dir / "journal.jsonl").is_file()
    child = pexpect.spawn(sys.executable, ["-m", "kbengine", "repl", SPATIAL, "--kb-dir", str(kb_dir)],
                          cwd=str(tmp_path), env=_env(tmp_path),
                          encoding="utf-8", timeout=60)
    child.expect("holds the session of")  # another world's folder is never resumed
    child.expect(pexpect.EOF)
    child.close()
    assert child.exitstatus == 2


def test_a_new_command_while_a_question_is_pending_runs(tmp_path: Path) -> None:
    s = Session(tmp_path, HOME)
    s.say("bring me the mug", "asked: Which mug", prompt=ANSWER)
    out = s.say("go to the bed", "dropped", r"goto\(bed_1\)", r"done: Done\.")
    assert "answers: 'go to the bed'" not in out  # not taken for an answer
    s.say("bring me the mug", "asked: Which mug", prompt=ANSWER)
    s.say("anna: where is the book?", "dropped", "answered: ")  # a question of one's own
    s.say("bring me the mug", "asked: Which mug", prompt=ANSWER)
    s.say("no, the red one", r"done: Done\.")  # an answer is still an answer
    s.say(":ask held_by(mug_2, daniele)", r"1 answer\(s\)")
    s.quit()


def test_ctrl_c_and_never_mind_drop_a_question(tmp_path: Path) -> None:
    s = Session(tmp_path, HOME)
    s.say("bring me the mug", "asked: Which mug", prompt=ANSWER)
    time.sleep(0.5)  # let the prompt take the terminal (raw mode) before ^C
    s.child.sendintr()
    s.child.expect("dropped")
    s.child.expect(IDLE)
    for words in ("never mind", "cancel", "forget it", "stop", "no"):
        s.say("bring me the mug", "asked: Which mug", prompt=ANSWER)
        out = s.say(words, "dropped: ")
        assert "failed" not in out and "not_understood" not in out, (words, out)
    s.say(":ask held_by(X, daniele)", r"0 answer\(s\)")  # nothing was brought
    s.quit()


def test_stop_during_a_plan_stops_it(tmp_path: Path) -> None:
    s = Session(tmp_path)  # the default world: Daniele will never look up
    s.say(":wait 80", r"t = 80\.0 s")
    s.say(":change person=daniele attention=false", "daniele")
    s.child.sendline("bring the slotted screwdriver on the platform")
    s.child.expect("waits until daniele pays attention")
    s.child.sendline("stop")
    s.child.expect("stopped")
    s.child.expect(IDLE)
    s.say("go to platform a", r"done: Done\.")  # and the console goes on
    s.quit()


def test_as_and_name_colon_speak_as_another_person(tmp_path: Path) -> None:
    s = Session(tmp_path, HOME)
    assert "daniele to sandy> " in s.said  # the prompt shows the speaker
    s.say(":as anna", prompt="anna to sandy> ")
    s.say("bring me the mug", "anna says", "asked: Which mug", prompt="anna, " + ANSWER)
    s.say("the red one", r"done: Done\.", prompt="anna to sandy> ")
    s.say(":ask held_by(mug_2, anna)", r"1 answer\(s\)", prompt="anna to sandy> ")
    s.say("daniele: bring me the book", "daniele says: 'bring me the book'", r"done: Done\.",
          prompt="anna to sandy> ")  # once as Daniele; Anna still speaks next
    s.say(":ask held_by(book_1, daniele)", r"1 answer\(s\)", prompt="anna to sandy> ")
    s.say(":as nobody", "nobody is not a person of this world", prompt="anna to sandy> ")
    s.quit()


def test_a_handover_to_a_person_who_becomes_attentive_succeeds(tmp_path: Path) -> None:
    s = Session(tmp_path)  # the default world: Daniele looks up after 75 s, as the scenario says
    assert "daniele will pay attention in 75 s" in s.said
    s.say("bring the slotted screwdriver on the platform", r"done: Done\.")
    s.say(":ask held_by(S, daniele), instance_of(S, slotted_screwdriver)", r"1 answer\(s\)")
    s.quit()


def test_the_worlds_changes_in_the_console(tmp_path: Path) -> None:
    s = Session(tmp_path)
    s.say(":world", r"daniele +│ person +│ .*attention=False")
    s.say(":wait 80", "daniele now pays attention", r"t = 80\.0 s")  # the scheduled change
    s.say(":world", r"daniele +│ person +│ .*attention=True")
    s.say(":change person=daniele attention=false", "daniele will stop paying attention")
    s.say(":world", r"daniele +│ person +│ .*attention=False")
    s.say(":change person=daniele attention=true", "daniele will pay attention")
    s.say(":change move=sd1 to=platform_a", "sd1 is moved to platform_a")
    s.say(":world", r"sd1 +│ slotted_screwdriver +│ on platform_a")
    s.say(":change move=nothing to=platform_a", "'?nothing'? is not in the world")
    s.say(":change colour=red", "usage: :change")
    s.say("bring the slotted screwdriver on the platform", r"done: Done\.")  # found where it is now
    s.say(":ask held_by(S, daniele), instance_of(S, slotted_screwdriver)", r"1 answer\(s\)")
    s.quit()


def test_pointing_at_a_side_table_and_calling_it_a_radio_is_refused(tmp_path: Path) -> None:
    s = Session(tmp_path, HOME)
    out = s.say(":point side_table_1 this is a radio", "rejected")
    assert "Now I know" not in out
    s.say(":ask instance_of(side_table_1, radio)", r"0 answer\(s\)")
    s.say(":point mug_2 this is the red mug", "learned|I knew that")  # a true statement is kept
    s.say("this is a radio", "point at it", ":point")  # nothing pointed at: asks to point
    s.say(":ask instance_of(X, radio)", r"0 answer\(s\)")
    s.quit()


def test_markup_and_escape_sequences_are_echoed_as_typed(tmp_path: Path) -> None:
    # a terminal that takes colours and hyperlinks, where Rich markup would turn into escapes
    s = Session(tmp_path, HOME, term="xterm-256color")
    shown = {  # what is typed, and how the console shows it back (never only in the echo)
        "go to the [/x]": "says: 'go to the [/x]'",
        "[link=file:///etc/passwd]x[/link]": "says: '[link=file:///etc/passwd]x[/link]'",
        "[bold red]hello[/]": "says: '[bold red]hello[/]'",
        ":kb [/x]": "nothing known matches '[/x]'",
        ":point [/x] this is [b]": "unknown entity '[/x]'",
        "anna: [i]go[/i] to the bed": "anna says: '[i]go[/i] to the bed'",
        "go to the \x1b]8;;file:///etc/passwd\x07x\x1b]8;;\x07 now": "now",  # typed escapes
        ":help": ":change",  # and the console survives
    }
    for line, expected in shown.items():
        s.child.sendline(line)
        s.child.expect_exact(expected)
        s.child.expect("sandy>")  # the prompt, drawn with colours
    s.child.sendline(":quit")
    s.child.expect("bye")
    s.child.expect(pexpect.EOF)
    assert "\x1b]8;" not in s.said  # no hyperlink escape ever reached the terminal
    assert "Traceback" not in s.said and "MarkupError" not in s.said


def test_small_mistakes_get_clear_messages(tmp_path: Path) -> None:
    bad = tmp_path / "bad.toml"
    bad.write_text("name = 'bad'\n[world]\nsize = [6.0, -4.0]\n", encoding="utf-8")
    s = Session(tmp_path, HOME)
    s.say(":wait abc", r"usage: :wait SECONDS")
    s.say(":wait -5", "cannot wait a negative time")
    s.say(":ask", "usage: :ask GOAL")
    s.say(":kb zzz", "nothing known matches 'zzz'")
    out = s.say(":load " + str(bad), "error")
    assert "[6.0, -4.0]" in out  # the bracketed value is printed, not eaten as markup
    s.say(":as", "usage: :as NAME")
    s.say(":change", "usage: :change")
    s.say(":help", ":as", ":change", ":reset")
    s.quit()
