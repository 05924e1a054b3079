"""``python -m kbengine`` runs the ``sandy`` command."""

from kbengine.app.cli import main

raise SystemExit(main())
