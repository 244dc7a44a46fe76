"""Physical boundary conditions: the last stage of a ghost fill, one rule per side kind.

A padded patch array has ``g`` ghost layers on each side of every axis.  Where the patch
touches a non-periodic side of the domain, the ghosts beyond that side are set from the
patch's own values by the rules below (all second order at the boundary).  Along an axis
``a`` the normal velocity component ``u_a`` holds the boundary face itself (padded index
``g`` at the lower side, the last interior index at the upper side); tangential components
and cell scalars are cell-centred along ``a``, with the boundary half-way between padded
``g - 1`` and ``g``.

Velocity (:class:`VelocityBC`):

=================  ====================================  =====================================
side kind          normal component ``u_a``              tangential components
=================  ====================================  =====================================
wall               face = 0, ghosts odd about the face   ghost = -mirror (no slip, u = 0)
slip               face = 0, ghosts odd about the face   ghost = +mirror (zero shear stress)
inflow (x lower)   face = U, ghosts ``2U - mirror``      ghost = -mirror (tangential u = 0)
outflow (x upper)  ghosts = boundary face value          ghost = last interior value
=================  ====================================  =====================================

The outflow boundary-face value itself is an unknown of the solver (convective / zero-gradient
outflow, see :mod:`ib_solver.fluid.bounded`); this module only extends it into the ghosts.

Cell scalars (:class:`ScalarBC`, e.g. a pressure or its increment): ``"neumann"`` (zero
normal derivative, ghost = +mirror) or ``"dirichlet"`` (zero on the side, ghost = -mirror).

Sides are filled axis after axis, each over the full padded extent of the other axes, after
the same-level copies (:mod:`ib_solver.fields.ghosts`), so edge and corner ghosts are
consistent.  Periodic sides are not touched here: their ghosts are copies.
"""

from __future__ import annotations

import numpy as np

from undulate_shared.validation import require_choice

SCALAR_KINDS = ("neumann", "dirichlet")


def _sl(ndim, axis, s):
    idx = [slice(None)] * ndim
    idx[axis] = s
    return tuple(idx)


def fill_side(a: np.ndarray, axis: int, kind: str, normal: bool, upper: bool, g: int,
              inflow=0.0) -> None:
    """Fill the ghosts of the padded component ``a`` beyond one side of ``axis`` in place.

    Parameters
    ----------
    a : ndarray
        Padded array whose interior (``g`` from each end) touches the side.
    axis : int
    kind : str
        ``"wall"``, ``"slip"``, ``"inflow"``, ``"outflow"`` (velocity) or ``"neumann"``,
        ``"dirichlet"`` (cell scalars, ``normal`` False).
    normal : bool
        Whether ``a`` is the velocity component normal to ``axis``.
    upper : bool
        The upper side (else the lower).
    g : int
        Ghost layers.
    inflow : float or ndarray
        Inflow speed [m/s] over one padded face slab (``"inflow"`` only).
    """
    nd = a.ndim
    m = a.shape[axis] - 2 * g
    lo, hi = g, g + m - 1  # first and last interior index
    if normal:
        if kind in ("wall", "slip"):
            b = hi if upper else lo
            a[_sl(nd, axis, b)] = 0.0
            for s in range(1, g + 1):
                if upper:
                    a[_sl(nd, axis, hi + s)] = -a[_sl(nd, axis, hi - s)]
                else:
                    a[_sl(nd, axis, lo - s)] = -a[_sl(nd, axis, lo + s)]
        elif kind == "inflow":
            a[_sl(nd, axis, lo)] = inflow
            for s in range(1, g + 1):
                a[_sl(nd, axis, lo - s)] = 2.0 * inflow - a[_sl(nd, axis, lo + s)]
        elif kind == "outflow":
            for s in range(1, g + 1):
                a[_sl(nd, axis, hi + s)] = a[_sl(nd, axis, hi)]
        else:  # pragma: no cover - sides are validated by Domain
            raise ValueError(kind)
        return
    if kind == "outflow":
        for s in range(1, g + 1):
            a[_sl(nd, axis, hi + s)] = a[_sl(nd, axis, hi)]
        return
    sign = {"wall": -1.0, "slip": 1.0, "inflow": -1.0, "neumann": 1.0, "dirichlet": -1.0}[kind]
    for s in range(1, g + 1):
        if upper:
            a[_sl(nd, axis, hi + s)] = sign * a[_sl(nd, axis, hi - s + 1)]
        else:
            a[_sl(nd, axis, lo - s)] = sign * a[_sl(nd, axis, lo + s - 1)]


def physical_sides(domain, level, patch):
    """The sides of the domain that ``patch`` (on ``level``) touches: ``(axis, upper, kind)``
    for every non-periodic axis, ``kind`` as :meth:`Domain.side` names it."""
    box = patch.box
    for axis in range(domain.dim):
        if domain.periodic[axis]:
            continue
        for upper in (False, True):
            if (box.hi[axis] == level.n[axis] - 1) if upper else (box.lo[axis] == 0):
                yield axis, upper, domain.side(axis, upper)


class VelocityBC:
    """The velocity rules of the domain's sides (table in the module docstring)."""

    def __init__(self, domain):
        self.domain = domain

    def fill(self, level, patch, d: int, a: np.ndarray, g: int) -> None:
        """Fill the physical ghosts of component ``d`` of ``patch`` (padded array ``a``)."""
        dom = self.domain
        for axis, upper, kind in physical_sides(dom, level, patch):
            inflow = 0.0
            if kind == "inflow" and d == 0:
                start = tuple(lo - g for lo in patch.box.lo)
                inflow = dom.inflow_values(level.n, start, a.shape)
            fill_side(a, axis, kind, normal=(axis == d), upper=upper, g=g, inflow=inflow)


class HomogeneousVelocityBC:
    """The linear part of :class:`VelocityBC`: the rules with every prescribed boundary value
    zero (the ghost rules of a velocity *correction*, e.g. the unknowns of a defect-correction
    solve, :class:`~ib_solver.fluid.composite_face.CompositeFaceHelmholtz`).

    Walls and slip walls are :class:`VelocityBC`'s (already homogeneous); the inflow side is
    a wall (the correction of the inflow face is zero, its tangential value zero); on the
    outflow side the normal component's boundary face is zero (it is prescribed by the
    convective update, not solved for) and its ghosts copy it, and tangential components keep
    the zero-gradient rule.
    """

    def __init__(self, domain):
        self.domain = domain

    def fill(self, level, patch, d: int, a: np.ndarray, g: int) -> None:
        """Fill the physical ghosts of component ``d`` of ``patch`` (padded array ``a``)."""
        for axis, upper, kind in physical_sides(self.domain, level, patch):
            if kind == "inflow":
                kind = "wall"
            elif kind == "outflow" and axis == d:
                # the face (prescribed, never an unknown) and its ghosts: zero
                a[_sl(a.ndim, axis, a.shape[axis] - g - 1)] = 0.0
            fill_side(a, axis, kind, normal=(axis == d), upper=upper, g=g)


class ScalarBC:
    """Zero-Neumann or zero-Dirichlet rules per side for a cell scalar.

    Parameters
    ----------
    domain : Domain
    lo, hi : sequence of str
        Per axis, the rule on the lower and upper side (``"neumann"`` or ``"dirichlet"``;
        ignored on periodic axes).
    """

    def __init__(self, domain, lo, hi):
        self.domain = domain
        self.lo = tuple(lo)
        self.hi = tuple(hi)
        for a in range(domain.dim):
            if not domain.periodic[a]:
                require_choice(f"lo[{a}]", self.lo[a], SCALAR_KINDS)
                require_choice(f"hi[{a}]", self.hi[a], SCALAR_KINDS)

    def fill(self, level, patch, d, a: np.ndarray, g: int) -> None:
        """Fill the physical ghosts of ``patch``'s padded scalar ``a`` (``d`` is None)."""
        for axis, upper, _ in physical_sides(self.domain, level, patch):
            kind = self.hi[axis] if upper else self.lo[axis]
            fill_side(a, axis, kind, normal=False, upper=upper, g=g)
