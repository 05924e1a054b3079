"""Subcommands: parse ground plan (placeholder until implemented)."""

from kbengine.cli import not_yet


def register(sub) -> None:
    """Add the subcommands of this module to the ``sandy`` parser."""
    p = sub.add_parser("parse", help="parse (not implemented yet)")
    p.add_argument("rest", nargs="*")
    p.set_defaults(func=not_yet("parse"))
    p = sub.add_parser("ground", help="ground (not implemented yet)")
    p.add_argument("rest", nargs="*")
    p.set_defaults(func=not_yet("ground"))
    p = sub.add_parser("plan", help="plan (not implemented yet)")
    p.add_argument("rest", nargs="*")
    p.set_defaults(func=not_yet("plan"))
