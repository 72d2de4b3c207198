"""``python -m mecanum_adrc``: the command-line interface (see ``mecanum_adrc.cli``)."""

from .cli import main

raise SystemExit(main())
