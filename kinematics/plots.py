"""Figures of the kinematics package (matplotlib; saving is in :mod:`kinematics.io`)."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg", force=False)
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.cm import ScalarMappable  # noqa: E402
from matplotlib.colors import Normalize  # noqa: E402

from kinematics.alpha import alpha_all_frames  # noqa: E402
from kinematics.backbone import backbone  # noqa: E402

_TITLES = {"head": "head-anchored", "com": "centre of mass", "momentum-free": "momentum-free"}


def midline_figure(law, name: str, frames=("head", "momentum-free"), n_lines: int = 8,
                   t0_periods: float | None = None):
    """Midlines of one gait at ``n_lines`` instants of one period, one panel per frame.

    The period starts at ``t0_periods`` (default 5 with the ramp on, else 0);
    lengths in units of L; a line's colour is its time t f (colour bar). Returns the Figure.
    """
    if t0_periods is None:
        t0_periods = 5.0 if law.ramp else 0.0
    t = (t0_periods + np.arange(n_lines) / n_lines) / law.f
    s = np.linspace(0.0, law.L, 201)
    a = alpha_all_frames(law)
    fig, axes = plt.subplots(1, len(frames), figsize=(3.8 * len(frames) + 0.8, 3.4),
                             squeeze=False, layout="constrained")
    cmap = plt.get_cmap("viridis")
    tf = t * law.f
    norm = Normalize(tf[0], tf[-1] if n_lines > 1 else tf[0] + 1.0)   # line k: t f = tf[k]
    for ax, fr in zip(axes[0], frames, strict=True):
        st = backbone(law, s, t, frame=fr)
        for k in range(n_lines):
            c = cmap(norm(tf[k]))
            ax.plot(st.x[k] / law.L, st.y[k] / law.L, color=c, lw=1.2)
            ax.plot(st.x[k, 0] / law.L, st.y[k, 0] / law.L, "o", ms=3, color=c)
        ax.set_aspect("equal")
        ax.set_xlabel("x / L")
        ax.set_ylabel("y / L")
        ax.set_title(f"{_TITLES[fr]}: α = {a[fr]:.4f} Lf", fontsize=9)
        ax.grid(alpha=0.3)
    cb = fig.colorbar(ScalarMappable(norm, cmap), ax=axes[0].tolist(), shrink=0.8, pad=0.02,
                      label="t f (time of the midline)")
    step = -(-n_lines // 5)                     # at most ~5 ticks, each a line's time
    cb.set_ticks(tf[::step], labels=[f"{v:g}" for v in np.round(tf[::step], 3)])
    p = law.gait.params
    fig.suptitle(f"{name}: K = ({p[0]:.3g}, {p[1]:.3g}, {p[2]:.3g}, {p[3]:.3g})/L, "
                 f"τ_tail = {p[4]:.3g}  (dots: head)", fontsize=10)
    return fig
