"""``python -m fuzzy_l1`` runs the command-line interface."""

from .cli import main

raise SystemExit(main())
