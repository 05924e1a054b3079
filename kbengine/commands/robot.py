"""Subcommands: demo run repl (placeholder until implemented)."""

from kbengine.cli import not_yet


def register(sub) -> None:
    """Add the subcommands of this module to the ``sandy`` parser."""
    p = sub.add_parser("demo", help="demo (not implemented yet)")
    p.add_argument("rest", nargs="*")
    p.set_defaults(func=not_yet("demo"))
    p = sub.add_parser("run", help="run (not implemented yet)")
    p.add_argument("rest", nargs="*")
    p.set_defaults(func=not_yet("run"))
    p = sub.add_parser("repl", help="repl (not implemented yet)")
    p.add_argument("rest", nargs="*")
    p.set_defaults(func=not_yet("repl"))
