"""The ``sandy`` subcommands: each module exposes ``register(subparsers)``."""

__all__ = ["experiment", "kb", "map", "plan", "pnp", "qsr", "robot", "understand"]
