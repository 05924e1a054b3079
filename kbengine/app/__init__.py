"""The user interfaces: the ``sandy`` command (:mod:`~kbengine.app.cli`, one module per
subcommand group in :mod:`~kbengine.app.commands`), the REPL and the demo."""

__all__ = ["cli", "commands", "demo", "repl"]
