"""``python -m kinematics``: see :mod:`kinematics.cli`."""

import sys

from kinematics.cli import main

sys.exit(main())
