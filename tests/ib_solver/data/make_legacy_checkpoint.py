"""Write ``legacy_checkpoint.h5``: a format-1 checkpoint (the uniform-grid layout of undulate
up to commit dcd3033), read by ``tests/ib_solver/test_checkpoint_format.py``.

Regenerate it with that commit's code, from a checkout of it (``git worktree add /tmp/old
dcd3033``)::

    cd /tmp/old && PYTHONPATH=/tmp/old python /path/to/tests/ib_solver/data/make_legacy_checkpoint.py

The run is the test's: the small G1 eel of ``tests/ib_solver/helpers.py`` at 12 cells per L,
stopped after its first checkpoint (t = 0.1 s).
"""

import shutil
import tempfile
from pathlib import Path

from ib_solver.config import DEFAULTS, merge  # the format-1 code's modules
from ib_solver.simulation import Simulation

CONFIG = {
    "domain": {"lower": [0.0, 0.0], "upper": [5.0, 2.0], "bc": ["periodic", "periodic"]},
    "resolution": 12.0,
    "fluid": {"rho": 1.0, "mu": 0.785 / 5609.0, "U_inf": [0.0, 0.0], "workers": 1},
    "fringe": {"enabled": True, "x0": 4.0, "x1": 5.0, "sigma_max": 10.0},
    "frame": {"enabled": True, "tau": 1.0},
    "body": {"type": "eel", "centre": [1.5, 1.0], "gait": "G1", "ramp": True},
    "time": {"t_end": 0.3, "dt_max": 0.01},
    "output": {"checkpoint_interval": 0.1},
    "analysis": {"t_avg": 0.0},
}

if __name__ == "__main__":
    out = Path(tempfile.mkdtemp())
    sim = Simulation(merge(DEFAULTS, CONFIG), outdir=out)
    assert sim.run(progress=False, max_steps=12) is None
    shutil.copy(out / "checkpoint.h5", Path(__file__).with_name("legacy_checkpoint.h5"))
    print(f"checkpoint at t = {sim.ib.t} after {sim.ib.step_index} steps")
