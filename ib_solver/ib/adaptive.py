"""The adaptive grid of an immersed-body run: tagging, when to regrid, and the regrid itself.

Tagging (IBAMR's ``IBHierarchyIntegrator`` with the constraint IB method, and the paper):

* **bodies**: on every level that may be refined, the cells holding a Lagrangian point; the
  gridding (:mod:`ib_solver.mesh.gridding`) grows them by ``tag_buffer`` cells of that level
  and makes each coarser level hold the finer ones, so the finest level covers every point
  with ``tag_buffer * r - (w/2 + 1)`` fine cells to spare beyond its kernel stencil (``r`` the
  last ratio, ``w`` the kernel width: 5 fine cells for IB_4, ratio 4, buffer 2);
* **vorticity**: on level ``l`` the cells where ``|omega| > vorticity_thresholds[l]`` (1/s;
  the paper's ``2 f``), from the current velocity; off when no thresholds are given.

Both are switchable (``tag_bodies``, ``vorticity_thresholds``); bodies on an adaptive grid need
their tags (the transfer stops a run whose points leave the finest level).

Regridding happens when the CFL number accumulated since the last regrid,
``sum dt max(|u|, |U_body|) / h_finest``, reaches ``regrid_interval`` (IBAMR: 0.3--0.5), so a
point moves less than that many finest cells between regrids; if one leaves the finest level
anyway the transfer stops the run (:class:`~ib_solver.ib.transfer.RegridNeeded`).  The fluid
state moves to the new hierarchy by :func:`~ib_solver.fluid.composite_regrid.regrid_solver`
(divergence-preserving prolongation, optional regrid projection).

**Reuse** (``reuse_tolerance``; None, the default, takes every new hierarchy, as IBAMR does):
moving the state and rebuilding the solvers (the factorisation of the composite Poisson
operator above all) costs tens of time steps, while the tags move by about
``regrid_interval`` finest cells between regrids.  With a reuse tolerance a regrid keeps the current hierarchy when it is still valid
for the new tags -- every tag of level ``l`` grown by ``reuse_buffer`` cells lies under level
``l + 1``, and every Lagrangian point's stencil grown by ``regrid_interval + 1`` finest cells
lies in the finest level, so no point can leave it before the next regrid -- and holds at most
``1 + reuse_tolerance`` times the cells of the hierarchy the new tags would give.  A kept
hierarchy therefore covers everything a new one would refine (with ``reuse_buffer`` instead of
``tag_buffer`` cells around the tags) and is not much larger.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ib_solver.fluid.composite_ns import CompositeINSSolver
from ib_solver.fluid.composite_regrid import regrid_solver
from ib_solver.fluid.measures import Curl
from ib_solver.mesh import Hierarchy, Level
from ib_solver.mesh.cluster import buffer_tags
from ib_solver.mesh.gridding import GriddingParameters, make_levels
from undulate_shared.validation import (
    ParameterError,
    require_int,
    require_nonnegative,
    require_positive,
)


@dataclass(frozen=True)
class AMRParameters:
    """The adaptive grid's settings (the ``amr`` block of a run configuration)."""

    gridding: GriddingParameters
    regrid_interval: float = 0.5
    vorticity_thresholds: tuple[float, ...] | None = None
    regrid_projection: bool = True
    tag_bodies: bool = True
    reuse_tolerance: float | None = None
    reuse_buffer: int = 1

    def __post_init__(self):
        require_positive("amr.regrid_interval", self.regrid_interval)
        if self.reuse_tolerance is not None:
            require_nonnegative("amr.reuse_tolerance", self.reuse_tolerance)
        require_int("amr.reuse_buffer", self.reuse_buffer, 0, self.gridding.tag_buffer)
        th = self.vorticity_thresholds
        if th is not None:
            if len(th) != len(self.gridding.ratios):
                raise ParameterError(f"amr.vorticity_thresholds must have one entry per level "
                                     f"that can be refined ({len(self.gridding.ratios)}), got "
                                     f"{len(th)}")
            for k, v in enumerate(th):
                require_nonnegative(f"amr.vorticity_thresholds[{k}]", v)


def point_tags(points, level) -> np.ndarray:
    """Mask over ``level``'s index box: the cells holding a point (periodic images wrapped;
    points outside a bounded axis ignored)."""
    n = np.array(level.n)
    mask = np.zeros(level.n, dtype=bool)
    if len(points) == 0:
        return mask
    X = np.concatenate(points)
    c = np.floor((X - np.array(level.lower)) / level.dx).astype(np.int64)
    keep = np.ones(len(c), dtype=bool)
    for a in range(level.dim):
        if level.periodic[a]:
            c[:, a] %= n[a]
        else:
            keep &= (c[:, a] >= 0) & (c[:, a] < n[a])
    c = c[keep]
    mask[tuple(c.T)] = True
    return mask


def vorticity_tags(fluid: CompositeINSSolver, l: int, threshold: float) -> np.ndarray:
    """Mask over level ``l``'s index box: its patches' cells with ``|omega| > threshold``."""
    lev = fluid.levels[l]
    mask = np.zeros(lev.n, dtype=bool)
    curl = Curl()
    for k, p in enumerate(lev.patches):
        mask[p.box.slices((0,) * lev.dim)] = curl.patch_magnitude(fluid.velocities[l], k) > \
            threshold
    return mask


class AdaptiveGrid:
    """Tags, builds hierarchies and regrids an :class:`~ib_solver.ib.integrator.IBIntegrator`
    whose fluid is a :class:`~ib_solver.fluid.composite_ns.CompositeINSSolver`."""

    def __init__(self, params: AMRParameters):
        self.params = params
        self.accumulated = 0.0
        self.regrids = 0
        self.reused = 0

    @property
    def max_levels(self) -> int:
        return len(self.params.gridding.ratios) + 1

    def tags(self, domain, points, fluid=None) -> list[np.ndarray]:
        """Per level that may be refined, the mask of its tagged cells (over its whole index
        box): the cells holding a Lagrangian point of ``points`` (list of (n, dim) arrays)
        and, with ``fluid`` and vorticity thresholds, where its vorticity exceeds them."""
        p = self.params
        total = 1
        tags = []
        for l, r in enumerate(p.gridding.ratios):
            lev = Level(domain, ratio=total, number=l)
            t = point_tags(points if p.tag_bodies else [], lev)
            if (p.vorticity_thresholds is not None and fluid is not None
                    and l < fluid.hierarchy.n_levels):
                t |= vorticity_tags(fluid, l, p.vorticity_thresholds[l])
            tags.append(t)
            total *= r
        return tags

    def hierarchy(self, domain, points, fluid=None, tags=None) -> Hierarchy:
        """The hierarchy for the Lagrangian ``points`` (list of (n, dim) arrays) and, with
        ``fluid`` and vorticity thresholds, the vorticity of its velocity (or for the
        masks ``tags`` of :meth:`tags`, if given)."""
        if tags is None:
            tags = self.tags(domain, points, fluid)
        previous = None if fluid is None else fluid.hierarchy.levels
        return Hierarchy(domain, make_levels(domain, self.params.gridding, tags, previous))

    def holds(self, old: Hierarchy, tags, points, transfer) -> bool:
        """Whether ``old`` still holds the tags (the module doc, "Reuse"): every tag of level
        ``l`` grown by ``reuse_buffer`` under level ``l + 1`` of ``old``, and every point's
        stencil grown by ``regrid_interval + 1`` finest cells in ``old``'s finest level
        (``transfer``: its :class:`~ib_solver.ib.transfer.Transfer`)."""
        p = self.params
        periodic = old.domain.periodic
        for l, t in enumerate(tags):
            if not t.any():
                continue
            if l + 1 >= old.n_levels:
                return False              # tags where old has no finer level
            r = p.gridding.ratios[l]
            under = np.zeros(old.levels[l].n, dtype=bool)
            for b in old.levels[l + 1].boxes:
                under[b.coarsen(r).slices((0,) * old.domain.dim)] = True
            if np.any(buffer_tags(t, p.reuse_buffer, periodic) & ~under):
                return False
        if points and p.tag_bodies:
            extra = int(np.ceil(p.regrid_interval)) + 1
            if not transfer.stencils_inside(np.concatenate(points), extra):
                return False
        return True

    def reusable(self, old: Hierarchy, new: Hierarchy, tags, points, transfer) -> bool:
        """Whether a regrid may keep ``old`` instead of ``new``: a reuse tolerance is set,
        both have the same depth, ``old`` :meth:`holds` the tags and has at most
        ``1 + reuse_tolerance`` times ``new``'s cells."""
        return (self.params.reuse_tolerance is not None and self._not_too_large(old, new)
                and self.holds(old, tags, points, transfer))

    def _not_too_large(self, old: Hierarchy, new: Hierarchy) -> bool:
        return old.n_levels == new.n_levels and sum(old.cells_per_level()) <= (
            1.0 + self.params.reuse_tolerance) * sum(new.cells_per_level())

    def advance(self, dt: float, speed: float, h_finest: float) -> bool:
        """Add a step's CFL number; True when a regrid is due."""
        self.accumulated += dt * speed / h_finest
        return self.accumulated >= self.params.regrid_interval

    def regrid(self, ib) -> None:
        """Regrid the integrator's fluid for its bodies' current points and its vorticity."""
        fluid = ib.fluid
        points = [ib.points(b, st, ib.t) for b, st in zip(ib.bodies, ib.states, strict=True)]
        tags = self.tags(fluid.hierarchy.domain, points, fluid)
        self.accumulated = 0.0
        old = fluid.hierarchy
        h = self.hierarchy(fluid.hierarchy.domain, points, fluid, tags=tags)
        if h.n_levels == old.n_levels and all(
                list(a.boxes) == list(b.boxes) for a, b in zip(h.levels, old.levels, strict=True)):
            return                     # the same patches: nothing to move
        if self.reusable(old, h, tags, points, ib.transfer):
            self.reused += 1
            return
        new = regrid_solver(fluid, h, project=self.params.regrid_projection)
        ib.replace_fluid(new)
        self.regrids += 1
