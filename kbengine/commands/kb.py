"""``sandy kb export|import`` -- a semantic map's knowledge as RDF (spec/cli.md; thesis 4.1).

Until the scenario loader exists, the scenario file is read here with :mod:`tomllib`,
using only its ``[knowledge]`` section and the ``[world]`` entities, people and named walls.
"""

from __future__ import annotations

import argparse
import json
import sys
import tomllib
from pathlib import Path
from typing import Any

from kbengine.errors import KBError, KBInputError


def register(sub: Any) -> None:
    """Add ``sandy kb export`` and ``sandy kb import`` to the ``sandy`` parser."""
    p = sub.add_parser("kb", help="export or import the knowledge base as RDF")
    kb_sub = p.add_subparsers(dest="kb_command", metavar="ACTION", required=True)

    ex = kb_sub.add_parser("export", help="a scenario's initial knowledge as Turtle or RDF/XML")
    ex.add_argument("scenario", type=Path, help="a scenario TOML file")
    ex.add_argument("--format", choices=["turtle", "rdfxml"], default="turtle")
    ex.add_argument("-o", "--output", type=Path, required=True, help="the RDF file to write")
    ex.add_argument("--json", action="store_true", help="print a JSON summary")
    ex.set_defaults(func=export_command)

    im = kb_sub.add_parser("import", help="read an RDF file into a KB directory (journal)")
    im.add_argument("file", type=Path, help="a Turtle or RDF/XML file")
    im.add_argument("--into", type=Path, required=True, help="the KB directory")
    im.add_argument("--format", choices=["turtle", "rdfxml"], default=None)
    im.add_argument("--json", action="store_true", help="print a JSON summary")
    im.set_defaults(func=import_command)


def read_scenario_knowledge(path: Path) -> tuple[dict, list[dict], list[dict]]:
    """The ``[knowledge]`` table, the world entities (named walls included) and people."""
    try:
        data = tomllib.loads(path.read_text(encoding="utf-8"))
    except OSError as exc:
        raise KBInputError(f"{path}: cannot read: {exc.strerror}") from None
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as exc:
        raise KBInputError(f"{path}: not valid TOML: {exc}") from None
    world = data.get("world", {})
    knowledge = data.get("knowledge", {})
    if not isinstance(world, dict) or not isinstance(knowledge, dict):
        raise KBInputError(f"{path}: [world] and [knowledge] must be tables")
    entities = [dict(e) for e in world.get("entities", []) if isinstance(e, dict)]
    for wall in world.get("walls", []):
        if isinstance(wall, dict) and "name" in wall:
            entities.append({"name": wall["name"], "class": "wall"})
    people = [dict(p) for p in world.get("people", []) if isinstance(p, dict)]
    return knowledge, entities, people


def export_command(args: argparse.Namespace) -> int:
    """Load the scenario's knowledge into a fresh KB and write it as RDF."""
    from kbengine.kb import KnowledgeBase

    try:
        knowledge, entities, people = read_scenario_knowledge(args.scenario)
        with KnowledgeBase() as kb:
            kb.load_knowledge(knowledge, entities=entities, people=people)
            kb.export_rdf(args.output, args.format)
            summary = {"file": str(args.output), "format": args.format,
                       "classes": len(kb.classes()), "instances": len(kb.instances()),
                       "facts": len(kb.facts())}
    except KBError as exc:
        print(f"sandy kb export: {exc}", file=sys.stderr)
        return 2
    _report(args, summary, f"wrote {summary['facts']} facts to {args.output}")
    return 0


def import_command(args: argparse.Namespace) -> int:
    """Read an RDF file into the KB journalled in ``--into``."""
    from kbengine.kb import KnowledgeBase

    try:
        with KnowledgeBase(args.into) as kb:
            result = kb.import_rdf(args.file) if args.format is None else \
                _import_with_format(kb, args.file, args.format)
            summary = {"file": str(args.file), "into": str(args.into),
                       "changes": len(result.changes), "instances": len(kb.instances())}
    except KBError as exc:
        print(f"sandy kb import: {exc}", file=sys.stderr)
        return 2
    _report(args, summary, f"imported {summary['changes']} new facts into {args.into}")
    return 0


def _import_with_format(kb: Any, path: Path, fmt: str) -> Any:
    from kbengine.rdf import import_rdf

    return import_rdf(kb, path, fmt)


def _report(args: argparse.Namespace, summary: dict, line: str) -> None:
    if args.json:
        print(json.dumps(summary))
    else:
        print(line)
