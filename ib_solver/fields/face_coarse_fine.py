"""Coarse–fine ghost values of face-centred (MAC) data: the velocity on a fine level.

Component ``d`` of a face field on a fine patch holds the faces ``lo..hi+1`` along ``d`` (both
end faces, :meth:`~ib_solver.mesh.box.Box.faces`).  :class:`FaceCoarseFine` fills the
ghosts beyond every side of a fine patch that lies inside the domain from the coarse level
and the fine values next to the side (ghosts another fine patch owns are overwritten
afterwards by the same-level copies, as for cell data in
:mod:`ib_solver.fields.coarse_fine`).  Two kinds of side, as in IBAMR's coarse–fine
interpolation of side-centred data:

* **tangential sides** (normal ``a != d``): along ``a`` the component is cell-centred, so the
  ghost ``k`` layers out (at ``-(k - 1/2)`` fine spacings from the side) is the quadratic
  through the coarse value just outside (``-r/2``) and the first two fine values inside
  (``1/2``, ``3/2``) -- the rule of :class:`~ib_solver.fields.coarse_fine.CellCoarseFine`;
* **normal sides** (``a == d``): the patch's end face lies on the interface and is a fine
  unknown; the ghost ``k`` layers out (at ``-k``) is the quadratic through the coarse face
  one coarse spacing out (``-r``), the interface face (``0``) and the next fine face (``1``).

The coarse values are first interpolated to the ghosts' tangential positions by quadratics
through three coarse values per axis (cell-centred axes as in the cell rule; along ``d``,
where fine face ``j = J r + m`` lies at ``t = m / r`` of the way from coarse face ``J`` to
``J + 1``, through faces ``J - 1, J, J + 1``).  Every weight set sums to one, so a uniform
field is interpolated exactly (free-stream preservation) and a smooth one to third order,
which keeps the composite operators second order.

Only the side ghosts are filled, over the patch's own extent along the other axes: the
five/seven-point Laplacian, the advection fluxes of :mod:`ib_solver.fluid.advection`, the
divergence and the gradient read no corner ghost.  The restriction of face data (coarse
faces under the fine level take the mean of the fine faces on them) is
:func:`ib_solver.fluid.composite_mac.synchronise`.
"""

from __future__ import annotations

import numpy as np

from ib_solver.fields.coarse_fine import gather_box, refinement_ratio
from ib_solver.mesh import Box
from kinematics.validation import ParameterError


def _weights(t: np.ndarray):
    """Quadratic Lagrange weights on nodes ``-1, 0, 1`` at ``t``."""
    return 0.5 * t * (t - 1.0), 1.0 - t * t, 0.5 * t * (t + 1.0)


def interpolate_axis(values: np.ndarray, axis: int, j: np.ndarray, r: int, start: int,
                     centred: bool) -> np.ndarray:
    """Interpolate coarse ``values`` (entry 0 = coarse index ``start`` along ``axis``) to the
    fine indices ``j`` along ``axis``, quadratic in three coarse values; ``centred``: the axis
    is cell-centred for this data (else face-centred)."""
    J = np.floor_divide(j, r)
    m = j - J * r
    t = (m + 0.5) / r - 0.5 if centred else m / r
    shape = [1] * values.ndim
    shape[axis] = j.size
    wm, w0, wp = (w.reshape(shape) for w in _weights(t))
    i = J - start
    return (wm * np.take(values, i - 1, axis=axis) + w0 * np.take(values, i, axis=axis)
            + wp * np.take(values, i + 1, axis=axis))


def _cell_normal_weights(r: int, k: int):
    """Weights of (coarse at -r/2, fine at 1/2, fine at 3/2) at -(k - 1/2)."""
    return _lagrange3((-0.5 * r, 0.5, 1.5), -(k - 0.5))


def _face_normal_weights(r: int, k: int):
    """Weights of (coarse face at -r, interface face at 0, fine face at 1) at -k."""
    return _lagrange3((-float(r), 0.0, 1.0), -float(k))


def _lagrange3(nodes, x):
    a, b, c = nodes
    return ((x - b) * (x - c) / ((a - b) * (a - c)), (x - a) * (x - c) / ((b - a) * (b - c)),
            (x - a) * (x - b) / ((c - a) * (c - b)))


def _layer(idx, a, i):
    s = list(idx)
    s[a] = slice(i, i + 1)
    return tuple(s)


class FaceCoarseFine:
    """Coarse–fine ghost interpolation of face data between two consecutive levels.

    Parameters
    ----------
    fine, coarse : Level
        ``fine.ratio`` an integer multiple >= 2 of ``coarse.ratio``; fine boxes aligned with
        coarse cells and properly nested (one coarse cell of coarse data around them).
    """

    def __init__(self, fine, coarse):
        self.fine, self.coarse = fine, coarse
        self.r = r = refinement_ratio(fine, coarse)
        for p in fine.patches:
            if p.box.refine(1) != p.box.coarsen(r).refine(r):
                raise ParameterError(f"fine patch {p.box} is not aligned with the coarse cells "
                                     f"(ratio {r})")
        self.sides = []   # (patch number, axis, upper) of the sides inside the domain
        for p in fine.patches:
            for a in range(fine.dim):
                for upper in (False, True):
                    edge = p.box.hi[a] == fine.n[a] - 1 if upper else p.box.lo[a] == 0
                    if edge and not fine.periodic[a]:
                        continue
                    self.sides.append((p.number, a, upper))

    def interpolate(self, fine_comp, coarse_comp) -> None:
        """Fill the ghosts of the fine component ``fine_comp`` (a
        :class:`~ib_solver.fields.data.PatchArrays` of face component ``d``) beyond every
        side inside the domain, from ``coarse_comp`` (the same component on the coarse level,
        ghost-filled, covered faces synchronised) and the fine values inside."""
        d, g, dim, r = fine_comp.d, fine_comp.ghosts, self.fine.dim, self.r
        if d is None or coarse_comp.d != d:
            raise ParameterError("FaceCoarseFine.interpolate needs the same face component on "
                                 "both levels")
        for k, a, upper in self.sides:
            box = self.fine.patches[k].box
            fb = box.faces(d)
            arr, origin = fine_comp.arrays[k], fine_comp.origins[k]
            cbox = box.coarsen(r)
            lo = [cbox.lo[b] - 1 for b in range(dim)]
            hi = [cbox.hi[b] + 1 for b in range(dim)]
            if a != d:
                hi[d] += 1                              # faces along d: lo-1 .. hi+2
                lo[a] = hi[a] = cbox.hi[a] + 1 if upper else cbox.lo[a] - 1
            else:
                lo[a] = hi[a] = cbox.hi[a] + 2 if upper else cbox.lo[a] - 1
            slab = Box(tuple(lo), tuple(hi))
            v = gather_box(coarse_comp, slab)
            for b in range(dim):
                if b != a:
                    j = np.arange(fb.lo[b], fb.hi[b] + 1)
                    v = interpolate_axis(v, b, j, r, slab.lo[b], centred=b != d)
            idx = [slice(fb.lo[b] - origin[b], fb.hi[b] - origin[b] + 1) for b in range(dim)]
            first = fb.hi[a] if upper else fb.lo[a]
            step = -1 if upper else 1
            f1 = arr[_layer(idx, a, first - origin[a])]
            f2 = arr[_layer(idx, a, first + step - origin[a])]
            for kk in range(1, g + 1):
                wc, w1, w2 = (_face_normal_weights(r, kk) if a == d
                              else _cell_normal_weights(r, kk))
                arr[_layer(idx, a, first - step * kk - origin[a])] = wc * v + w1 * f1 + w2 * f2
