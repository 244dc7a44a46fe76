"""Wake measures of a 3D vorticity field: enstrophy and the impulse of shed vortex structures.

Conventions
-----------
* The field is the vorticity vector ``omega[i, j, k, :]`` (1/s) sampled on a uniform lattice
  of spacing ``h`` (m) with axes ``x[i], y[j], z[k]`` (:func:`comparison.pipeline.snapshot_3d`,
  the composite field of the adaptive grid resampled onto the finest spacing). Integrals are
  midpoint sums ``sum(.) h^3``.
* Enstrophy: ``Z = 1/2 \\int |omega|^2 dV`` (m^3/s^2), over the box and over the wake (the
  lattice points farther than ``exclusion`` from every Lagrangian point of the body, which
  removes the attached boundary layer).
* Shed structures (the 3D counterpart of :mod:`comparison.wake`'s vortices; the paper shows
  isosurfaces ``|omega| = 4 f`` and gives no wake measure): the connected regions
  (6-connectivity, :func:`scipy.ndimage.label`) of the wake where ``|omega| >= threshold``,
  each of at least ``min_cells`` lattice cells.
* Hydrodynamic impulse per unit density of a structure (Saffman, *Vortex Dynamics*, 1992,
  §3.2): ``I = 1/2 \\int x × omega dV`` (m^4/s), with ``x`` measured from the structure's own
  vorticity-weighted centroid (the impulse of a region of zero net vorticity does not depend on
  the origin; a truncated region has a small net vorticity, and this choice removes the origin
  from the result). For a vortex ring of circulation ``Gamma`` and radius ``R`` it is
  ``pi Gamma R^2`` along the ring's axis; with a Gaussian core of radius ``a``,
  ``omega_theta = Gamma / (pi a^2) exp(-d^2 / a^2)`` (``d`` the distance from the core
  circle), it is ``pi Gamma (R^2 + a^2 / 2)`` for ``a << R`` (the tests use it). Structures
  moving backwards (a jet pushed behind a swimmer heading in ``-x``) carry impulse ``I_x > 0``.
"""

from __future__ import annotations

import numpy as np
from scipy import ndimage
from scipy.spatial import cKDTree

from undulate_shared.validation import (
    ParameterError,
    require_int,
    require_nonnegative,
    require_positive,
)


def _check(omega: np.ndarray, axes) -> np.ndarray:
    w = np.asarray(omega, float)
    if w.ndim != 4 or w.shape[-1] != 3:
        raise ParameterError(f"omega must be a 3D vector field (nx, ny, nz, 3), got {w.shape}")
    if len(axes) != 3 or tuple(len(a) for a in axes) != w.shape[:3]:
        raise ParameterError(f"axes must be three arrays of lengths {w.shape[:3]}, got "
                             f"{tuple(len(a) for a in axes)}")
    if not np.isfinite(w).all():
        raise ParameterError("omega has non-finite values (a sample outside every patch?)")
    return w


def wake_mask(axes, points: np.ndarray | None, exclusion: float) -> np.ndarray:
    """Lattice points farther than ``exclusion`` (m) from every body point (all True without
    points or with ``exclusion = 0``)."""
    exclusion = require_nonnegative("exclusion", exclusion)
    shape = tuple(len(a) for a in axes)
    if points is None or len(points) == 0 or exclusion == 0:
        return np.ones(shape, bool)
    X = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, 3)
    d, _ = cKDTree(np.asarray(points, float)[:, :3]).query(X, distance_upper_bound=exclusion)
    return np.isinf(d).reshape(shape)


def enstrophy(omega: np.ndarray, h: float, mask: np.ndarray | None = None) -> float:
    """``1/2 sum |omega|^2 h^3`` over ``mask`` (all points if None), m^3/s^2."""
    w2 = np.sum(np.asarray(omega, float) ** 2, axis=-1)
    if mask is not None:
        w2 = np.where(mask, w2, 0.0)
    return 0.5 * float(w2.sum()) * require_positive("h", h) ** 3


def structures(omega: np.ndarray, axes, threshold: float, min_cells: int = 8,
               mask: np.ndarray | None = None) -> list[dict]:
    """The connected regions with ``|omega| >= threshold`` (inside ``mask``) and their impulse.

    Parameters
    ----------
    omega : (nx, ny, nz, 3) vorticity (1/s). axes : the lattice's x, y, z (m), uniform.
    threshold : level of ``|omega|`` (1/s), > 0. min_cells : smallest region kept.
    mask : optional (nx, ny, nz) boolean: where structures may be (the wake).

    Returns
    -------
    list of ``{"cells", "volume" (m^3), "centroid" (m, 3), "impulse" (m^4/s, 3),
    "enstrophy" (m^3/s^2)}``, sorted by decreasing ``|impulse|``.
    """
    w = _check(omega, axes)
    threshold = require_positive("threshold", threshold)
    min_cells = require_int("min_cells", min_cells, 1, None)
    h = float(axes[0][1] - axes[0][0])
    mag = np.linalg.norm(w, axis=-1)
    sel = mag >= threshold
    if mask is not None:
        sel &= np.asarray(mask, bool)
    lab, n = ndimage.label(sel)
    out = []
    if n == 0:
        return out
    X = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1)
    idx = ndimage.find_objects(lab)
    for k, sl in enumerate(idx, start=1):
        m = lab[sl] == k
        cells = int(m.sum())
        if cells < min_cells:
            continue
        x = X[sl][m]
        om = w[sl][m]
        wt = np.linalg.norm(om, axis=-1)
        c = (x * wt[:, None]).sum(0) / wt.sum()
        imp = 0.5 * np.cross(x - c, om).sum(0) * h ** 3
        out.append({"cells": cells, "volume": cells * h ** 3, "centroid": c.tolist(),
                    "impulse": imp.tolist(), "enstrophy": 0.5 * float((wt ** 2).sum()) * h ** 3})
    out.sort(key=lambda r: -float(np.linalg.norm(r["impulse"])))
    return out


def wake_measures_3d(omega: np.ndarray, axes, threshold: float, min_cells: int = 8,
                     points: np.ndarray | None = None, exclusion: float = 0.0) -> dict:
    """Summary of a 3D vorticity snapshot (see the module's conventions).

    Returns
    -------
    dict with ``enstrophy`` and ``enstrophy_wake`` (m^3/s^2), ``n_structures``,
    ``impulse_x/y/z`` (the sum over the structures, m^4/s), ``impulse_max`` (largest
    ``|I|`` of one structure), ``volume_structures`` (m^3), ``max_abs_vorticity`` (1/s).
    """
    w = _check(omega, axes)
    h = float(axes[0][1] - axes[0][0])
    wake = wake_mask(axes, points, exclusion)
    st = structures(w, axes, threshold, min_cells, wake)
    imp = np.array([s["impulse"] for s in st]).reshape(-1, 3)
    tot = imp.sum(0)
    return {"enstrophy": enstrophy(w, h), "enstrophy_wake": enstrophy(w, h, wake),
            "n_structures": len(st), "impulse_x": float(tot[0]), "impulse_y": float(tot[1]),
            "impulse_z": float(tot[2]),
            "impulse_max": float(np.linalg.norm(imp, axis=1).max()) if st else 0.0,
            "volume_structures": float(sum(s["volume"] for s in st)),
            "max_abs_vorticity": float(np.linalg.norm(w, axis=-1).max())}
