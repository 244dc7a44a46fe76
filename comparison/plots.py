"""Figures of the comparison (matplotlib; returned, saved by :mod:`comparison.io`).

* :func:`fig10` -- the paper's Fig. 10: axial ``U`` and lateral ``V`` COM
  velocity over ``L f`` against ``t f`` per gait, resolved (solid) and
  reduced (dashed).
* :func:`fig11` -- the paper's Fig. 11 in 2D: vorticity ``omega / f``
  contours at ``t = 5/f`` per gait, body points overlaid.
* :func:`convergence_figure` -- ``U/(L f)`` of each gait against the resolution.
"""

from __future__ import annotations

import numpy as np


def _plt():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def fig10(resolved: dict, reduced: dict, resolution: int, title: str = ""):
    """``resolved``/``reduced``: {gait: {"tf", "U", "V"}} (arrays)."""
    plt = _plt()
    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(7, 6), sharex=True)
    for k, g in enumerate(resolved):
        c = f"C{k}"
        rs, rd = resolved[g], reduced.get(g)
        ax1.plot(rs["tf"], rs["U"], color=c, label=f"{g} resolved (n={resolution}/L)")
        ax2.plot(rs["tf"], rs["V"], color=c)
        if rd is not None:
            ax1.plot(rd["tf"], rd["U"], "--", color=c, label=f"{g} chain-link")
            ax2.plot(rd["tf"], rd["V"], "--", color=c)
    ax1.set_ylabel("U / (L f)")
    ax2.set_ylabel("V / (L f)")
    ax2.set_xlabel("t f")
    ax1.legend(fontsize=7, ncol=2)
    ax1.set_title(title or "COM velocity: resolved 2D eel vs chain-link model (Fig. 10)")
    for a in (ax1, ax2):
        a.grid(alpha=0.3)
    fig.tight_layout()
    return fig


def fig11(snapshots: dict, f: float, vmax: float = 10.0, level: float = 4.0):
    """``snapshots``: {gait: {"data" (nx, ny), "origin", "spacing", "time", "points"}}."""
    plt = _plt()
    n = len(snapshots)
    fig, axes = plt.subplots(n, 1, figsize=(7.5, 2.5 * n + 0.6), squeeze=False,
                             layout="constrained")
    im = None
    for ax, (g, s) in zip(axes[:, 0], snapshots.items(), strict=True):
        w = np.asarray(s["data"], float) / f
        nx, ny = w.shape
        x = s["origin"][0] + s["spacing"] * np.arange(nx)
        y = s["origin"][1] + s["spacing"] * np.arange(ny)
        levels = np.linspace(-vmax, vmax, 41)
        im = ax.contourf(x, y, np.clip(w, -vmax, vmax).T, levels=levels, cmap="RdBu_r")
        ax.contour(x, y, w.T, levels=[-level, level], colors="k", linewidths=0.4)
        p = s.get("points")
        if p is not None and len(p):
            ax.plot(p[:, 0], p[:, 1], ",", color="0.2")
        ax.set_aspect("equal")
        ax.set_title(f"{g}: vorticity / f at t f = {s['time'] * f:g} (black: |omega|/f = {level:g})",
                     fontsize=9)
        ax.set_ylabel("y / L")
    axes[-1, 0].set_xlabel("x / L")
    if im is not None:
        fig.colorbar(im, ax=axes[:, 0].tolist(), shrink=0.9, label="omega / f")
    return fig


def convergence_figure(conv: dict, tolerance: float):
    """``conv``: {gait: (resolutions, U values)}."""
    plt = _plt()
    fig, ax = plt.subplots(figsize=(6, 4))
    for k, (g, (res, U)) in enumerate(conv.items()):
        ax.plot(res, U, "o-", color=f"C{k}", label=g)
    ax.set_xscale("log", base=2)
    ax.set_xlabel("resolution (cells per L)")
    ax.set_ylabel("U / (L f), mean over the last period")
    ax.set_title(f"Grid convergence of the resolved speed (tolerance {tolerance:g})")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    return fig
