"""The ``sandy`` subcommands: each module exposes ``register(subparsers)``."""

__all__ = ["experiment", "kb", "map", "plan", "pnp", "qsr", "robot", "understand"]


def fail(args: object, prefix: str, message: str, problems: list[str] | None = None) -> int:
    """Report invalid input: ``message`` on stderr and, under ``--json``, the JSON document
    ``{"error": "invalid input", "problems": [...]}`` on stdout; returns exit code 2."""
    import json
    import sys

    print(f"{prefix}: {message}", file=sys.stderr)
    if getattr(args, "json", False):
        print(json.dumps({"error": "invalid input", "problems": problems or [message]}, indent=2))
    return 2
