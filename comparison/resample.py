"""A patch hierarchy's cell data resampled onto a uniform box (the 3D Fig. 11).

The hierarchy is the one :func:`comparison.io.read_hierarchy_frame` returns: levels
coarsest first, each with its spacing ``h_l`` and patches of cell-centred arrays, every
level's cell ``(i, j, k)`` spanning ``origin + h_l [i, i+1) x [j, j+1) x [k, k+1)``.

:func:`composite_sample` gives at each sample point the value of the *finest* level whose
patch cells contain it (the composite field), trilinear in that patch's cell centres; within
half a cell of a patch's edge, where the patch has no centre beyond the point, the nearest
two centres are extrapolated linearly (so a field linear in space is reproduced exactly
everywhere; no ghost data of the neighbouring patch or level is used).  A point outside
every patch is NaN.

:func:`sample_box` chooses the box: the body points and the cells where a scalar
reaches a level, padded and clipped to the domain, on a lattice of cell centres of the
finest level (with the default spacing the finest data are then sampled without
interpolation).
"""

from __future__ import annotations

import math

import numpy as np

from undulate_shared.validation import ParameterError


def _axis_weights(xs: np.ndarray, x0: float, h: float, n: int) -> tuple[np.ndarray, np.ndarray]:
    """Lower cell index ``i0`` (into ``0..n-1``) and weight ``w`` of the samples ``xs`` between
    the centres ``x0 + (i + 1/2) h`` of a patch's ``n`` cells along one axis: the value is
    ``(1 - w) a[i0] + w a[i0 + 1]``; ``w`` outside ``[0, 1]`` near the ends extrapolates
    linearly. One cell: ``i0 = 0``, ``w = 0`` (constant)."""
    if n == 1:
        return np.zeros(xs.size, int), np.zeros(xs.size)
    u = (xs - x0) / h - 0.5
    i0 = np.clip(np.floor(u).astype(int), 0, n - 2)
    return i0, u - i0


def _interp_axis(a: np.ndarray, axis: int, i0: np.ndarray, w: np.ndarray) -> np.ndarray:
    """``a`` interpolated along ``axis`` at the indices and weights of :func:`_axis_weights`."""
    lo = np.take(a, i0, axis=axis)
    if not np.any(w):
        return lo
    hi = np.take(a, np.minimum(i0 + 1, a.shape[axis] - 1), axis=axis)
    shape = [1] * a.ndim
    shape[axis] = w.size
    w = w.reshape(shape)
    return lo + w * (hi - lo)


def composite_sample(hierarchy: dict, axes, names) -> dict:
    """Sample ``names`` of ``hierarchy`` at the points of the lattice ``axes``.

    Parameters
    ----------
    hierarchy : ``{"origin": (3,), "levels": [{"spacing", "patches": [{"lo", "hi", name:
        (nx, ny, nz[, c])}]}]}``, coarsest level first (:func:`comparison.io.read_hierarchy_frame`).
    axes : three ascending 1D arrays ``x (mx,)``, ``y (my,)``, ``z (mz,)`` (m).
    names : the arrays to sample.

    Returns
    -------
    dict of ``(mx, my, mz[, c])`` arrays per name (NaN outside every patch), and ``"level"``
    ``(mx, my, mz)`` int: the level each sample came from (-1 outside).
    """
    axes = [np.asarray(a, float) for a in axes]
    if len(axes) != 3 or any(a.ndim != 1 or a.size == 0 or np.any(np.diff(a) <= 0)
                             for a in axes):
        raise ParameterError("axes must be three non-empty ascending 1D arrays (x, y, z)")
    origin = np.asarray(hierarchy["origin"], float)
    shape = tuple(a.size for a in axes)
    first = hierarchy["levels"][0]["patches"][0]
    out = {name: np.full(shape + np.shape(first[name])[3:], np.nan) for name in names}
    level = np.full(shape, -1, int)
    for l, lev in enumerate(hierarchy["levels"]):
        h = float(lev["spacing"])
        for p in lev["patches"]:
            lo, hi = np.asarray(p["lo"], int), np.asarray(p["hi"], int)
            x0 = origin + lo * h                      # the patch's lower corner
            x1 = origin + (hi + 1) * h
            sel = []
            for a in range(3):
                k = np.nonzero((axes[a] >= x0[a]) & (axes[a] < x1[a]))[0]
                sel.append(slice(k[0], k[-1] + 1) if k.size else None)
            if any(s is None for s in sel):
                continue
            level[tuple(sel)] = l
            for name in names:
                v = np.asarray(p[name], float)
                for a in range(3):
                    i0, w = _axis_weights(axes[a][sel[a]], x0[a], h, v.shape[a])
                    v = _interp_axis(v, a, i0, w)
                out[name][tuple(sel)] = v
    out["level"] = level
    return out


def domain_bounds(hierarchy: dict) -> tuple[np.ndarray, np.ndarray]:
    """Lower and upper corners (m) of the box that level 0's patches span."""
    origin = np.asarray(hierarchy["origin"], float)
    lev = hierarchy["levels"][0]
    h = float(lev["spacing"])
    lo = np.min([p["lo"] for p in lev["patches"]], axis=0)
    hi = np.max([p["hi"] for p in lev["patches"]], axis=0)
    return origin + lo * h, origin + (hi + 1) * h


def finest_spacing(hierarchy: dict) -> float:
    """The spacing (m) of the finest level with patches."""
    return float(hierarchy["levels"][-1]["spacing"])


def _magnitude(a: np.ndarray) -> np.ndarray:
    a = np.asarray(a, float)
    return np.sqrt(np.sum(a * a, axis=-1)) if a.ndim == 4 else np.abs(a)


def sample_box(hierarchy: dict, name: str, level: float, points=None, pad: float = 0.25,
               spacing: float | None = None) -> list[np.ndarray]:
    """The lattice (``x``, ``y``, ``z`` axes, m) around the body and its wake.

    The box bounds the ``points`` (n, 3) and the centres of the cells of every level where
    ``|name|`` (the magnitude of a vector) is at least ``level``, widened by ``pad`` (m) and
    clipped to the domain (:func:`domain_bounds`); the whole domain if neither exists.  Its
    samples are the centres of a lattice of ``spacing`` (default :func:`finest_spacing`)
    anchored at the domain's corner.
    """
    h = finest_spacing(hierarchy) if spacing is None else float(spacing)
    if not h > 0:
        raise ParameterError(f"spacing must be > 0, got {spacing!r}")
    dlo, dhi = domain_bounds(hierarchy)
    origin = np.asarray(hierarchy["origin"], float)
    lo, hi = np.full(3, np.inf), np.full(3, -np.inf)
    if points is not None and len(points):
        p = np.asarray(points, float)[:, :3]
        lo, hi = np.minimum(lo, p.min(axis=0)), np.maximum(hi, p.max(axis=0))
    for lev in hierarchy["levels"]:
        hl = float(lev["spacing"])
        for pt in lev["patches"]:
            idx = np.argwhere(_magnitude(pt[name]) >= level)
            if idx.size:
                c = origin + (np.asarray(pt["lo"]) + idx + 0.5) * hl
                lo, hi = np.minimum(lo, c.min(axis=0)), np.maximum(hi, c.max(axis=0))
    if not np.all(np.isfinite(lo)):
        lo, hi = dlo, dhi
    else:
        lo, hi = np.maximum(dlo, lo - pad), np.minimum(dhi, hi + pad)
    axes = []
    for a in range(3):
        i0 = math.floor((lo[a] - origin[a]) / h + 1e-9)
        i1 = max(i0 + 1, math.ceil((hi[a] - origin[a]) / h - 1e-9))
        axes.append(origin[a] + h * (np.arange(i0, i1) + 0.5))
    return axes
