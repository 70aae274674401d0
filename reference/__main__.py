"""``python -m reference render ...`` (see :mod:`reference.cli`)."""
import sys

from .cli import main

sys.exit(main())
