"""Persistence: the journal replays committed transactions (thesis 6.3.2)."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import textwrap

import pytest

from kbengine.errors import KBJournalError
from kbengine.kb import Change, KnowledgeBase, Text
from kbengine.kb.journal import JOURNAL_FILE


def test_tbox_and_abox_changes_survive_a_restart(tmp_path):
    kb = KnowledgeBase(tmp_path)
    kb.add_class("shop", "location")
    kb.add_class("advertisement", "abstract_thing")
    kb.declare_relation("has_advertisement", "shop", "advertisement")
    kb.add_instance("shop_1", "shop")
    kb.add_instance("ad_1", "advertisement")
    kb.tell("has_advertisement", "shop_1", "ad_1")
    kb.set_property("shop_1", "name", Text("Bob's"))
    kb.set_property("shop_1", "name", Text("Alice's"))
    facts = kb.facts()
    kb.close()
    again = KnowledgeBase(tmp_path)
    assert again.facts() == facts
    assert again.properties("shop_1") == {"name": Text("Alice's")}
    again.close()


def test_rolled_back_transactions_are_not_journalled(tmp_path):
    kb = KnowledgeBase(tmp_path)
    kb.add_instance("a", "object")
    assert not kb.apply([]).changes
    result = kb.apply([Change.tell("on", "a", "nowhere")])
    assert not result.committed
    kb.close()
    lines = (tmp_path / JOURNAL_FILE).read_text().splitlines()
    assert len(lines) == 1


@pytest.mark.parametrize("tail", [b"3f00ec2f {\"seq\":2,\"chan", b"zz"])
def test_a_torn_last_record_is_set_aside_and_cut(tmp_path, tail):
    kb = KnowledgeBase(tmp_path)
    kb.add_instance("a", "object")
    kb.close()
    with open(tmp_path / JOURNAL_FILE, "ab") as f:
        f.write(tail)
    original = (tmp_path / JOURNAL_FILE).read_bytes()
    kb = KnowledgeBase(tmp_path)
    assert kb.instances() == ["a"]
    assert (tmp_path / f"{JOURNAL_FILE}.torn-1").read_bytes() == original  # kept aside
    kb.add_instance("b", "object")
    kb.close()
    kb = KnowledgeBase(tmp_path)
    assert kb.instances() == ["a", "b"]
    kb.close()


def test_damage_before_the_last_record_is_an_error(tmp_path):
    kb = KnowledgeBase(tmp_path)
    kb.add_instance("a", "object")
    kb.add_instance("b", "object")
    kb.close()
    path = tmp_path / JOURNAL_FILE
    lines = path.read_bytes().split(b"\n")
    lines[0] = lines[0].replace(b"\"a\"", b"\"x\"")
    path.write_bytes(b"\n".join(lines))
    with pytest.raises(KBJournalError, match="record 1"):
        KnowledgeBase(tmp_path)


WRITER = textwrap.dedent("""
    import sys
    from kbengine.kb import KnowledgeBase
    kb = KnowledgeBase(sys.argv[1])
    kb.add_class("crate", "object")
    i = 0
    while True:
        with kb.transaction() as tx:
            tx.add_instance(f"c{i}", "crate")
            tx.set_property(f"c{i}", "index", i)
            tx.set_property(f"c{i}", "padding", "x" * (i % 7) * 100)
        assert tx.result.committed
        print(i, flush=True)
        i += 1
""")


@pytest.mark.parametrize("kill_after", [5, 40])
def test_kill_9_loses_no_committed_transaction(tmp_path, kill_after):
    proc = subprocess.Popen([sys.executable, "-c", WRITER, str(tmp_path)],
                            stdout=subprocess.PIPE, text=True)
    last = -1
    try:
        assert proc.stdout is not None
        for line in proc.stdout:
            last = int(line)
            if last >= kill_after:
                os.kill(proc.pid, signal.SIGKILL)
                break
    finally:
        proc.kill()
        proc.wait()
    assert last >= kill_after
    kb = KnowledgeBase(tmp_path)
    crates = kb.instances("crate")
    committed = {f"c{i}" for i in range(last + 1)}
    assert committed <= set(crates)
    assert len(crates) <= last + 2  # at most one more, finished just before the kill
    for name in crates:
        index = int(name[1:])
        assert kb.properties(name)["index"] == index
    kb.add_instance("after", "object")  # the journal accepts appends after recovery
    kb.close()


def test_compacted_journal_replays_to_the_same_kb(tmp_path):
    kb = KnowledgeBase(tmp_path)
    kb.add_class("crate", "object")
    kb.add_instance("c1", "crate")
    for i in range(5):
        kb.set_property("c1", "count", i)
    kb.retract("is_a", "wall", "connecting_architecture")  # a basic fact removed
    kb.add_class("wall", "object")
    facts = kb.facts()
    lines_before = len((tmp_path / JOURNAL_FILE).read_text().splitlines())
    kb.compact_journal()
    kb.add_instance("c2", "crate")
    kb.close()
    assert len((tmp_path / JOURNAL_FILE).read_text().splitlines()) == 2 < lines_before
    again = KnowledgeBase(tmp_path)
    expected = facts + [("instance_of", ("c2", "crate"))]
    assert sorted(map(repr, again.facts())) == sorted(map(repr, expected))
    assert again.properties("c1") == {"count": 4}
    assert again.subclass_of("wall", "object") and not again.subclass_of("wall", "door")
    again.close()


def test_one_writing_process_per_journal(tmp_path):
    kb = KnowledgeBase(tmp_path)
    probe = ("import sys\nfrom kbengine.kb import KnowledgeBase\n"
             "try:\n    KnowledgeBase(sys.argv[1])\nexcept Exception as e:\n"
             "    print(type(e).__name__, e)\n")
    out = subprocess.run([sys.executable, "-c", probe, str(tmp_path)], capture_output=True,
                         text=True, timeout=60).stdout
    assert out.startswith("KBJournalError") and "in use by another process" in out
    kb.close()
    out = subprocess.run([sys.executable, "-c", probe, str(tmp_path)], capture_output=True,
                         text=True, timeout=60).stdout
    assert out == ""


def _two_records(tmp_path):
    kb = KnowledgeBase(tmp_path)
    kb.add_instance("a", "object")
    kb.add_instance("b", "object")
    kb.close()
    return tmp_path / JOURNAL_FILE


@pytest.mark.parametrize("damage", ["bit flip in the last record", "cut inside a record",
                                    "records swapped"])
def test_a_damaged_journal_is_refused_with_the_record_named_and_left_as_it_is(tmp_path, damage):
    path = _two_records(tmp_path)
    data = path.read_bytes()
    lines = data.split(b"\n")
    if damage == "bit flip in the last record":
        last = bytearray(lines[1])
        last[20] ^= 0x01
        data = lines[0] + b"\n" + bytes(last) + b"\n"
        record = "record 2"
    elif damage == "cut inside a record":  # the first record loses its end, the second stays
        data = lines[0][:30] + b"\n" + lines[1] + b"\n"
        record = "record 1"
    else:
        data = lines[1] + b"\n" + lines[0] + b"\n"
        record = "record 1"
    path.write_bytes(data)
    with pytest.raises(KBJournalError, match=f"{path}: {record}"):
        KnowledgeBase(tmp_path)
    assert path.read_bytes() == data  # never truncated on disk


def test_replay_rechecks_consistency(tmp_path):
    from kbengine.kb.journal import Journal

    journal = Journal(tmp_path)  # well-formed records that make a contradiction
    journal.append([Change.tell("instance_of", "ada", "person")])
    journal.append([Change.tell("instance_of", "ada", "robot")])
    journal.close()
    with pytest.raises(KBJournalError, match="inconsistent KB: ada cannot be both"):
        KnowledgeBase(tmp_path)


def test_a_record_the_kb_refuses_is_named(tmp_path):
    from kbengine.kb.journal import Journal

    journal = Journal(tmp_path)
    journal.append([Change.tell("instance_of", "a", "object")])
    journal.append([Change.tell("no_such_predicate", "a", "b", "c")])
    journal.close()
    with pytest.raises(KBJournalError, match=r"record 2 cannot be replayed"):
        KnowledgeBase(tmp_path)
