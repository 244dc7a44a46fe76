"""The composite MAC projection on a fixed two-level grid: divergence-free to the solver's
tolerance, idempotent, and the synchronisation of coarse faces under the fine level."""

import numpy as np
import pytest

from ib_solver.fields import FaceField, G
from ib_solver.fluid.composite_mac import CompositeProjection, synchronise
from ib_solver.mesh import Box, Domain, Hierarchy, Level


def _hierarchy(dim, bc, r, n=16):
    dom = Domain((n,) * dim, (0.0,) * dim, (1.0,) * dim, (bc,) * dim)
    boxes = [Box((n // 4,) * dim, (n // 2 - 1,) * dim).refine(r),
             Box((n // 2,) + (n // 4,) * (dim - 1), (3 * n // 4 - 1,) + (n // 2 - 1,) * (dim - 1))
             .refine(r)]
    return Hierarchy(dom, [Level(dom), Level(dom, boxes, ratio=r, number=1)])


def _random_velocity(h, seed):
    rng = np.random.default_rng(seed)
    u = [FaceField(lev, G) for lev in h.levels]
    for f in u:
        for comp in f:
            for a in comp.arrays:
                a[...] = rng.standard_normal(a.shape)
        f.fill_ghosts()
    return u


@pytest.mark.parametrize("dim, r", [(2, 2), (2, 4), (3, 2)])
@pytest.mark.parametrize("bc", ["periodic", "wall"])
def test_projection_is_divergence_free_and_idempotent(dim, r, bc):
    h = _hierarchy(dim, bc, r, n=16 if dim == 2 else 8)
    P = CompositeProjection(h, tol=1e-13)
    u = _random_velocity(h, 1)
    if bc == "wall":   # no flux through the walls (the projection keeps boundary faces)
        for f in u:
            for d, comp in enumerate(f):
                for k, p in enumerate(f.level.patches):
                    arr = comp.arrays[k]
                    for end, face in ((p.box.lo[d], 0), (p.box.hi[d] + 1, f.level.n[d])):
                        if end == face:
                            sl = [slice(None)] * dim
                            sl[d] = end - comp.origins[k][d]
                            arr[tuple(sl)] = 0.0
    d0 = P.max_divergence(u)
    assert d0 > 1.0
    _, info = P.project(u)
    d1 = P.max_divergence(u)
    assert d1 <= 1e-10 * d0, (d0, d1, info)
    before = [[c.copy() for c in f] for f in u]
    P.project(u)
    change = max(float(np.abs(a.arrays[k] - b.arrays[k]).max())
                 for f, g in zip(u, before, strict=True) for a, b in zip(f, g, strict=True)
                 for k in range(len(a.arrays)))
    scale = max(float(np.abs(a).max()) for f in u for c in f for a in c.arrays)
    assert change <= 1e-10 * scale


def test_synchronisation_averages_the_fine_faces_onto_the_coarse_ones():
    h = _hierarchy(2, "periodic", 2)
    coarse, fine = (FaceField(lev, G) for lev in h.levels)
    # fine u_x = x + 2 y (linear): the mean of the fine faces on a coarse face is its value
    for d, comp in enumerate(fine):
        for k, _p in enumerate(h.levels[1].patches):
            arr, o = comp.arrays[k], comp.origins[k]
            idx = np.meshgrid(*[np.arange(arr.shape[a]) + o[a] for a in range(2)], indexing="ij")
            hf = h.levels[1].dx
            x = [(idx[a] + (0.0 if a == d else 0.5)) * hf for a in range(2)]
            arr[...] = x[0] + 2.0 * x[1]
    synchronise(fine, coarse)
    c = coarse[0]
    hc = h.levels[0].dx
    for p in h.levels[1].patches:
        cb = p.box.coarsen(2).faces(0)
        vals = c.arrays[0][cb.slices(c.origins[0])]
        I, J = np.meshgrid(np.arange(cb.lo[0], cb.hi[0] + 1), np.arange(cb.lo[1], cb.hi[1] + 1),
                           indexing="ij")
        np.testing.assert_allclose(vals, I * hc + 2.0 * (J + 0.5) * hc, rtol=0, atol=1e-14)
    # faces not under the fine level untouched
    assert c.arrays[0][0, 0] == 0.0
