"""Subcommands: pnp (placeholder until implemented)."""

from kbengine.cli import not_yet


def register(sub) -> None:
    """Add the subcommands of this module to the ``sandy`` parser."""
    p = sub.add_parser("pnp", help="pnp (not implemented yet)")
    p.add_argument("rest", nargs="*")
    p.set_defaults(func=not_yet("pnp"))
