"""``python -m rigidkit``: the ``rigidkit`` command line (see :mod:`rigidkit.cli`)."""

import sys

from .cli import main

sys.exit(main())
