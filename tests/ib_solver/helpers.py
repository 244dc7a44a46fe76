"""Test helpers: a small self-propelled eel in a following frame (fast enough for unit tests)."""

from ib_solver.config import DEFAULTS, merge


def small_eel_config(**over) -> dict:
    """G1 at 24 cells per L in the periodic 5 L x 2 L following-frame box, t_end = 0.3 s,
    dt <= 0.01 s, a checkpoint every 0.1 s; ``over`` is merged on top."""
    base = {
        "domain": {"lower": [0.0, 0.0], "upper": [5.0, 2.0], "bc": ["periodic", "periodic"]},
        "resolution": 24.0,
        "fluid": {"rho": 1.0, "mu": 0.785 / 5609.0, "U_inf": [0.0, 0.0], "workers": 1},
        "fringe": {"enabled": True, "x0": 4.0, "x1": 5.0, "sigma_max": 10.0},
        "frame": {"enabled": True, "tau": 1.0},
        "body": {"type": "eel", "centre": [1.5, 1.0], "gait": "G1", "ramp": True},
        "time": {"t_end": 0.3, "dt_max": 0.01},
        "output": {"checkpoint_interval": 0.1},
        "analysis": {"t_avg": 0.0},
    }
    return merge(merge(DEFAULTS, base), over)
