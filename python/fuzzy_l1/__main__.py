"""``python -m fuzzy_l1``: the ``fuzzy-l1`` command."""

from ._app.cli import main

raise SystemExit(main())
