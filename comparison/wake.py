"""Wake measures of a 2D vorticity field: enstrophy and circulation of shed vortices.

Conventions
-----------
* The field is the cell-centred vorticity ``omega[i, j]`` (1/s) of
  :mod:`ib_solver` on a uniform grid of spacing ``h`` (m), ``i`` along x,
  ``j`` along y, positive counter-clockwise. Integrals are midpoint sums
  ``sum(.) h^2`` (per unit span in 2D: m^2/s for circulation).
* Enstrophy (our definition, the usual one): ``Z = 1/2 \\int omega^2 dA`` (m^2/s^2).
* Shed vortices (our choice; the paper shows iso-vorticity surfaces at
  ``|omega| = 4 f``, Fig. 11, and gives no wake measure): the connected
  regions (4-connectivity, :func:`scipy.ndimage.label`) where
  ``|omega| >= threshold`` inside the wake mask (cells not within
  ``exclusion`` of a Lagrangian point of the body, which removes the
  attached boundary layer), each of at least ``min_cells`` cells and of one
  sign. The circulation of region ``k`` is ``Gamma_k = sum_k omega h^2``.

For a Lamb-Oseen (Gaussian) vortex ``omega = Gamma / (pi r_c^2) exp(-r^2/r_c^2)``
the total circulation is ``Gamma``, the enstrophy ``Gamma^2 / (4 pi r_c^2)``,
and the circulation inside the level ``omega_t`` is ``Gamma (1 - omega_t/omega_0)``
(the tests use these).
"""

from __future__ import annotations

import numpy as np
from scipy import ndimage

from undulate_shared.validation import (
    ParameterError,
    require_int,
    require_nonnegative,
    require_positive,
)


def enstrophy(omega: np.ndarray, h: float, mask: np.ndarray | None = None) -> float:
    """``1/2 sum(omega^2) h^2`` over the cells where ``mask`` is true (all by default).

    Parameters
    ----------
    omega : (nx, ny) vorticity (1/s).
    h : grid spacing (m).
    mask : optional (nx, ny) boolean mask.

    Returns
    -------
    float : enstrophy per unit span (m^2/s^2).
    """
    h = require_positive("h", h)
    w = np.asarray(omega, float)
    if mask is not None:
        w = np.where(mask, w, 0.0)
    return float(0.5 * np.sum(w * w) * h * h)


def circulation(omega: np.ndarray, h: float, mask: np.ndarray | None = None) -> float:
    """``sum(omega) h^2`` over ``mask`` (m^2/s)."""
    h = require_positive("h", h)
    w = np.asarray(omega, float)
    if mask is not None:
        w = np.where(mask, w, 0.0)
    return float(np.sum(w) * h * h)


def body_mask(shape, origin, h: float, points: np.ndarray, exclusion: float) -> np.ndarray:
    """Cells whose centre lies within ``exclusion`` (m) of any body point, (nx, ny) bool.

    Parameters
    ----------
    shape : (nx, ny) cells. origin : (2,) centre of cell (0, 0) (m). h : spacing (m).
    points : (n_points, 2 or 3) Lagrangian points (m); z ignored.
    exclusion : distance (m), >= 0.
    """
    from scipy.spatial import cKDTree

    require_nonnegative("exclusion", exclusion)
    nx, ny = (int(n) for n in shape)
    x = origin[0] + h * np.arange(nx)
    y = origin[1] + h * np.arange(ny)
    X, Y = np.meshgrid(x, y, indexing="ij")
    pts = np.asarray(points, float)[:, :2]
    if pts.size == 0 or exclusion == 0:
        return np.zeros((nx, ny), bool)
    d, _ = cKDTree(pts).query(np.stack([X.ravel(), Y.ravel()], axis=1), k=1)
    return (d <= exclusion).reshape(nx, ny)


def shed_vortices(omega: np.ndarray, h: float, threshold: float, min_cells: int = 4,
                  mask: np.ndarray | None = None) -> list[dict]:
    """Connected same-sign regions with ``|omega| >= threshold`` and their circulation.

    Parameters
    ----------
    omega : (nx, ny) vorticity (1/s).
    h : spacing (m).
    threshold : vorticity level (1/s), > 0.
    min_cells : smallest region kept (cells).
    mask : optional (nx, ny) boolean: where vortices may be (the wake).

    Returns
    -------
    list of ``{"gamma": m^2/s, "area": m^2, "cells": int, "x": m-index centroid i,
    "y": centroid j}`` (centroids in cell indices), sorted by decreasing ``|gamma|``.
    """
    threshold = require_positive("threshold", threshold)
    min_cells = require_int("min_cells", min_cells, 1, None)
    w = np.asarray(omega, float)
    if w.ndim != 2:
        raise ParameterError(f"omega must be a 2D field (nx, ny), got shape {w.shape}")
    allowed = np.ones(w.shape, bool) if mask is None else np.asarray(mask, bool)
    out = []
    for sign in (1.0, -1.0):
        lab, n = ndimage.label((sign * w >= threshold) & allowed)
        if n == 0:
            continue
        idx = np.arange(1, n + 1)
        cells = ndimage.sum_labels(np.ones_like(w), lab, idx)
        gam = ndimage.sum_labels(w, lab, idx) * h * h
        com = ndimage.center_of_mass(np.abs(w), lab, idx)
        for c, g, xy in zip(cells, gam, com, strict=True):
            if c >= min_cells:
                out.append({"gamma": float(g), "area": float(c * h * h), "cells": int(c),
                            "x": float(xy[0]), "y": float(xy[1])})
    out.sort(key=lambda r: -abs(r["gamma"]))
    return out


def wake_measures(omega: np.ndarray, h: float, threshold: float, min_cells: int = 4,
                  wake: np.ndarray | None = None) -> dict:
    """Summary of a vorticity snapshot.

    Returns
    -------
    dict with ``enstrophy`` (whole field), ``enstrophy_wake`` (inside ``wake``),
    ``n_vortices``, ``gamma_pos`` / ``gamma_neg`` (summed circulation of the
    positive / negative shed vortices, m^2/s), ``gamma_abs_max`` (strongest
    vortex), ``gamma_abs_mean``, and ``max_abs_vorticity`` (1/s).
    """
    vort = shed_vortices(omega, h, threshold, min_cells, wake)
    g = np.array([v["gamma"] for v in vort], float)
    return {
        "enstrophy": enstrophy(omega, h),
        "enstrophy_wake": enstrophy(omega, h, wake),
        "n_vortices": int(g.size),
        "gamma_pos": float(g[g > 0].sum()) if g.size else 0.0,
        "gamma_neg": float(g[g < 0].sum()) if g.size else 0.0,
        "gamma_abs_max": float(np.abs(g).max()) if g.size else 0.0,
        "gamma_abs_mean": float(np.abs(g).mean()) if g.size else 0.0,
        "max_abs_vorticity": float(np.abs(np.asarray(omega, float)).max()),
    }
