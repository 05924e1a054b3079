"""The ``sandy`` command (shared/spec/cli.md).

Every subcommand lives in a module of :mod:`kbengine.app.commands` exposing
``register(subparsers)``; the handler it sets returns an exit code: 0 success, 1 the work
ran and its checks failed, 2 invalid input or usage.
"""

from __future__ import annotations

import argparse
import importlib
import sys
from collections.abc import Sequence

from kbengine.errors import KBError

#: The command modules, in the order ``sandy --help`` lists them.
COMMAND_MODULES = (
    "kbengine.app.commands.robot",  # demo, run, repl
    "kbengine.app.commands.understand",  # parse, ground
    "kbengine.app.commands.plan",  # plan
    "kbengine.app.commands.qsr",  # qsr
    "kbengine.app.commands.pnp",  # pnp check|run|compile
    "kbengine.app.commands.map",  # map info|abstract|compare
    "kbengine.app.commands.kb",  # kb export|import
    "kbengine.app.commands.experiment",  # experiment NAME
)


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> None:  # one clear line, exit 2
        self.print_usage(sys.stderr)
        print(f"{self.prog}: error: {message}", file=sys.stderr)
        raise SystemExit(2)


def build_parser() -> argparse.ArgumentParser:
    """The argument parser with every registered subcommand."""
    parser = _Parser(prog="sandy", description="Sandy: a knowledge engine for service robots.")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    for name in COMMAND_MODULES:
        importlib.import_module(name).register(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the console script; returns the exit code."""
    parser = build_parser()
    args = parser.parse_args(list(argv) if argv is not None else None)
    if not getattr(args, "func", None):
        parser.print_help(sys.stderr)
        return 2
    try:
        return int(args.func(args) or 0)
    except KBError as exc:
        print(f"sandy: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("sandy: interrupted", file=sys.stderr)
        return 130


def not_yet(name: str):
    """A handler for a subcommand that does not exist yet: one line, exit 2."""

    def handler(args: argparse.Namespace) -> int:
        print(f"sandy {name}: not implemented yet", file=sys.stderr)
        return 2

    return handler
