"""Test-session settings: headless plotting and a private Numba cache."""

import os
import tempfile

os.environ.setdefault("MPLBACKEND", "Agg")
os.environ.setdefault("NUMBA_CACHE_DIR", os.path.join(tempfile.gettempdir(), "undulate-numba-cache"))
os.environ.setdefault("NUMBA_THREADING_LAYER", "workqueue")
