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
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ib_solver.fluid.composite_ns import CompositeINSSolver
from ib_solver.fluid.composite_regrid import regrid_solver
from ib_solver.fluid.measures import Curl
from ib_solver.mesh import Hierarchy
from ib_solver.mesh.gridding import GriddingParameters, make_levels
from kinematics.validation import ParameterError, require_nonnegative, require_positive


@dataclass(frozen=True)
class AMRParameters:
    """The adaptive grid's settings (the ``amr`` block of a run configuration)."""

    gridding: GriddingParameters
    regrid_interval: float = 0.5
    vorticity_thresholds: tuple[float, ...] | None = None
    regrid_projection: bool = True
    tag_bodies: bool = True

    def __post_init__(self):
        require_positive("amr.regrid_interval", self.regrid_interval)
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

    @property
    def max_levels(self) -> int:
        return len(self.params.gridding.ratios) + 1

    def hierarchy(self, domain, points, fluid=None) -> Hierarchy:
        """The hierarchy for the Lagrangian ``points`` (list of (n, dim) arrays) and, with
        ``fluid`` and vorticity thresholds, the vorticity of its velocity."""
        p = self.params
        total = 1
        tags = []
        from ib_solver.mesh import Level

        for l, r in enumerate(p.gridding.ratios):
            lev = Level(domain, ratio=total, number=l)
            t = point_tags(points if p.tag_bodies else [], lev)
            if (p.vorticity_thresholds is not None and fluid is not None
                    and l < fluid.hierarchy.n_levels):
                t |= vorticity_tags(fluid, l, p.vorticity_thresholds[l])
            tags.append(t)
            total *= r
        previous = None if fluid is None else fluid.hierarchy.levels
        return Hierarchy(domain, make_levels(domain, p.gridding, tags, previous))

    def advance(self, dt: float, speed: float, h_finest: float) -> bool:
        """Add a step's CFL number; True when a regrid is due."""
        self.accumulated += dt * speed / h_finest
        return self.accumulated >= self.params.regrid_interval

    def regrid(self, ib) -> None:
        """Regrid the integrator's fluid for its bodies' current points and its vorticity."""
        fluid = ib.fluid
        points = [ib.points(b, st, ib.t) for b, st in zip(ib.bodies, ib.states, strict=True)]
        h = self.hierarchy(fluid.hierarchy.domain, points, fluid)
        self.accumulated = 0.0
        old = fluid.hierarchy
        if h.n_levels == old.n_levels and all(
                list(a.boxes) == list(b.boxes) for a, b in zip(h.levels, old.levels, strict=True)):
            return                     # the same patches: nothing to move
        new = regrid_solver(fluid, h, project=self.params.regrid_projection)
        ib.replace_fluid(new)
        self.regrids += 1
