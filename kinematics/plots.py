"""Figures of the kinematics package (matplotlib; saving is in :mod:`kinematics.io`)."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg", force=False)
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from kinematics.alpha import alpha_all_frames  # noqa: E402
from kinematics.backbone import backbone  # noqa: E402

_TITLES = {"head": "head-anchored", "com": "centre of mass", "momentum-free": "momentum-free"}


def midline_figure(law, name: str, frames=("head", "momentum-free"), n_lines: int = 8,
                   t0_periods: float | None = None):
    """Midlines of one gait at ``n_lines`` instants of one period, one panel per frame.

    The period starts at ``t0_periods`` (default 5 with the ramp on, else 0);
    lengths in units of L. Returns the matplotlib Figure.
    """
    if t0_periods is None:
        t0_periods = 5.0 if law.ramp else 0.0
    t = (t0_periods + np.arange(n_lines) / n_lines) / law.f
    s = np.linspace(0.0, law.L, 201)
    a = alpha_all_frames(law)
    fig, axes = plt.subplots(1, len(frames), figsize=(4.2 * len(frames), 3.2), squeeze=False)
    cmap = plt.get_cmap("viridis")
    for ax, fr in zip(axes[0], frames, strict=True):
        st = backbone(law, s, t, frame=fr)
        for k in range(n_lines):
            ax.plot(st.x[k] / law.L, st.y[k] / law.L, color=cmap(k / max(n_lines - 1, 1)), lw=1.2)
            ax.plot(st.x[k, 0] / law.L, st.y[k, 0] / law.L, "o", ms=3, color=cmap(k / max(n_lines - 1, 1)))
        ax.set_aspect("equal")
        ax.set_xlabel("x / L")
        ax.set_ylabel("y / L")
        ax.set_title(f"{_TITLES[fr]}: α = {a[fr]:.4f} Lf", fontsize=9)
        ax.grid(alpha=0.3)
    p = law.gait.params
    fig.suptitle(f"{name}: K = ({p[0]:.3g}, {p[1]:.3g}, {p[2]:.3g}, {p[3]:.3g})/L, "
                 f"τ_tail = {p[4]:.3g}  (dots: head; colour: t f)", fontsize=10)
    fig.tight_layout()
    return fig
