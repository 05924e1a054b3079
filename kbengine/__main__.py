"""``python -m kbengine`` runs the ``sandy`` command."""

from kbengine.cli import main

raise SystemExit(main())
