"""Composite-grid solves on a fixed two-level grid: manufactured Poisson and Helmholtz
problems, second order in the maximum norm (2D and 3D; ratios 2 and 4; periodic, Neumann and
Dirichlet sides), the coarse–fine interpolation and averaging down."""

import numpy as np
import pytest

from ib_solver.fields import CellField
from ib_solver.fields.coarse_fine import CellCoarseFine
from ib_solver.fluid.composite import CompositeSolver
from ib_solver.mesh import Box, Domain, Hierarchy, Level
from undulate_shared.validation import ParameterError

K = {"periodic": 2.0 * np.pi, "neumann": np.pi, "dirichlet": np.pi}


def _exact(kind, X):
    """sin(2 pi x)... (periodic), cos(pi x)... (zero normal derivative), sin(pi x)... (zero)."""
    fn = np.cos if kind == "neumann" else np.sin
    return np.prod([fn(K[kind] * x) for x in X], axis=0)


def _cells(lev, p):
    return np.meshgrid(*[lev.lower[a] + (np.arange(p.box.lo[a], p.box.hi[a] + 1) + 0.5) * lev.dx
                         for a in range(lev.dim)], indexing="ij")


def _hierarchy(n, r, dim, kind, fine_boxes):
    bc = ("periodic" if kind == "periodic" else "wall",) * dim
    dom = Domain((n,) * dim, (0.0,) * dim, (1.0,) * dim, bc)
    boxes = [Box(tuple(int(v * n) for v in lo), tuple(int(v * n) - 1 for v in hi)).refine(r)
             for lo, hi in fine_boxes]
    return Hierarchy(dom, [Level(dom), Level(dom, boxes, ratio=r, number=1)])


def _solve(n, r, dim, kind, alpha, fine_boxes, direct_limit=0, assemble=True):
    h = _hierarchy(n, r, dim, kind, fine_boxes)
    side = [kind if kind != "periodic" else "neumann"] * dim
    s = CompositeSolver(h, bc_lo=side, bc_hi=side, alpha=alpha, beta=1.0, tol=1e-11,
                        direct_limit=direct_limit, assemble=assemble)
    lam = -dim * K[kind] ** 2
    f = [CellField(lev, 1) for lev in h.levels]
    for l, lev in enumerate(h.levels):
        for k, p in enumerate(lev.patches):
            f[l].arrays[k][p.box.slices(f[l].origins[k])] = (alpha - lam) * _exact(kind,
                                                                                    _cells(lev, p))
    q, info = s.solve(f)
    got, want, vol = [], [], []
    for l, lev in enumerate(h.levels):
        for k, p in enumerate(lev.patches):
            m = s.masks[l][k]
            got.append(q[l].arrays[k][p.box.slices(q[l].origins[k])][m])
            want.append(_exact(kind, _cells(lev, p))[m])
            vol.append(np.full(int(m.sum()), lev.cell_volume))
    got, want, vol = (np.concatenate(v) for v in (got, want, vol))
    if s.singular:  # defined up to a constant: both with zero volume mean
        want = want - np.dot(want, vol) / vol.sum()
    return float(np.abs(got - want).max()), info


# a fine box in the middle; and two fine patches, one touching the domain's lower sides (a
# physical or periodic boundary), meeting each other along an edge
CENTRE = [((0.25,) * 3, (0.75,) * 3)]
EDGE = [((0.0, 0.25, 0.0), (0.5, 0.75, 0.5)), ((0.5, 0.25, 0.0), (0.75, 0.5, 0.5))]


@pytest.mark.parametrize("dim", [2, 3])
@pytest.mark.parametrize("kind", ["periodic", "neumann", "dirichlet"])
@pytest.mark.parametrize("ratio", [2, 4])
@pytest.mark.parametrize("alpha", [0.0, 40.0])
@pytest.mark.parametrize("boxes", [CENTRE, EDGE], ids=["centre", "edge"])
def test_manufactured_solution_second_order_in_max_norm(dim, kind, ratio, alpha, boxes):
    boxes = [(lo[:dim], hi[:dim]) for lo, hi in boxes]
    ns = (16, 32) if dim == 2 else (12, 24)
    res = [_solve(n, ratio, dim, kind, alpha, boxes) for n in ns]
    e = [x[0] for x in res]
    order = np.log2(e[0] / e[1])
    assert order > 1.85, (e, order)
    # the FAC-preconditioned GMRES converges in a number of iterations that does not grow
    assert all(x[1]["rel_residual"] <= 1e-11 for x in res)
    assert res[1][1]["iterations"] <= res[0][1]["iterations"] + 3 <= 40


@pytest.mark.parametrize("dim, ratio", [(2, 2), (2, 4), (3, 2)])
@pytest.mark.parametrize("alpha", [0.0, 40.0])
def test_the_direct_solve_of_the_assembled_operator_matches_gmres(dim, ratio, alpha):
    """On a periodic domain the assembled operator is factorised (SuperLU): its solution is
    GMRES's (matrix-free, and on the assembled matrix) to the tolerance, and it is second
    order too."""
    boxes = [(lo[:dim], hi[:dim]) for lo, hi in EDGE]
    n = 16 if dim == 2 else 8
    e_it, _ = _solve(n, ratio, dim, "periodic", alpha, boxes, assemble=False)
    e_mat, info = _solve(n, ratio, dim, "periodic", alpha, boxes)
    assert "direct" not in info and abs(e_mat - e_it) <= 1e-9 * e_it
    e_dir, info = _solve(n, ratio, dim, "periodic", alpha, boxes, direct_limit=10**6)
    assert info["direct"] and info["rel_residual"] <= 1e-12
    assert abs(e_dir - e_it) <= 1e-9 * e_it
    e_fine, _ = _solve(2 * n, ratio, dim, "periodic", alpha, boxes, direct_limit=10**6)
    assert np.log2(e_dir / e_fine) > 1.8


def test_coarse_fine_interpolation_is_exact_for_quadratics_and_averaging_conserves():
    """A quadratic in every coordinate is reproduced exactly in the fine ghosts (the
    interpolation's order), and averaging down keeps the integral."""
    for dim, r in ((2, 2), (2, 4), (3, 2)):
        h = _hierarchy(8, r, dim, "dirichlet", [(lo[:dim], hi[:dim]) for lo, hi in CENTRE])
        coarse, fine = (CellField(lev, 2) for lev in h.levels)
        poly = [(1.0, 0.3, -2.0), (-0.5, 1.5, 0.7), (0.2, -0.4, 1.1)][:dim]

        def q(X, poly=poly):
            return sum(c0 + c1 * x + c2 * x * x for (c0, c1, c2), x in zip(poly, X, strict=True))

        for f, lev in ((coarse, h.levels[0]), (fine, h.levels[1])):
            for k, p in enumerate(lev.patches):
                pad = p.box.grow(f.ghosts)
                X = np.meshgrid(*[lev.lower[a] + (np.arange(pad.lo[a], pad.hi[a] + 1) + 0.5)
                                  * lev.dx for a in range(dim)], indexing="ij")
                f.arrays[k][...] = q(X)
        exact = fine.arrays[0].copy()
        for a in fine.arrays:
            a[...] = 0.0
        p = h.levels[1].patches[0]
        fine.arrays[0][p.box.slices(fine.origins[0])] = exact[p.box.slices(fine.origins[0])]
        cf = CellCoarseFine(h.levels[1], h.levels[0])
        cf.interpolate(fine, coarse)
        g = fine.ghosts
        for a in range(dim):   # the face-neighbour ghost slabs (corners are not filled)
            for side in (slice(0, g), slice(-g, None)):
                sl = [slice(g, -g)] * dim
                sl[a] = side
                np.testing.assert_allclose(fine.arrays[0][tuple(sl)], exact[tuple(sl)],
                                           rtol=0, atol=1e-12)
        before = coarse.arrays[0].copy()
        cf.average_down(fine, coarse)
        cb = p.box.coarsen(r)
        total_fine = fine.arrays[0][p.box.slices(fine.origins[0])].sum() * h.levels[1].cell_volume
        total_coarse = coarse.arrays[0][cb.slices(coarse.origins[0])].sum() * h.levels[0].cell_volume
        assert total_coarse == pytest.approx(total_fine, rel=1e-13)
        outside = np.ones(coarse.arrays[0].shape, dtype=bool)
        outside[cb.slices(coarse.origins[0])] = False
        assert np.array_equal(coarse.arrays[0][outside], before[outside])


def test_a_misaligned_or_unnested_fine_level_is_refused():
    dom = Domain((8, 8), (0.0, 0.0), (1.0, 1.0), ("periodic", "periodic"))
    coarse = Level(dom)
    with pytest.raises(ParameterError, match="not aligned"):
        CellCoarseFine(Level(dom, [Box((3, 4), (8, 9))], ratio=2, number=1), coarse)
    with pytest.raises(ParameterError, match="ratio must be an integer"):
        CellCoarseFine(Level(dom, [Box((4, 4), (9, 9))], ratio=3, number=1),
                       Level(dom, ratio=2))
