"""``python -m reduced_model``: see :mod:`reduced_model.cli`."""

import sys

from .cli import main

sys.exit(main())
