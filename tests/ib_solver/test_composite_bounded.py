"""The composite-grid fluid on bounded domains (walls, slip walls, inflow-outflow): the
uniform bounded solver reproduced by a whole-domain refinement, the viscous solve with
manufactured wall solutions, the projection, free streams and exact steady states across
coarse–fine interfaces with fine patches touching the boundary, regridding, and adaptive
runs through the configuration."""

import numpy as np
import pytest
import scipy.sparse.linalg as spla

from ib_solver.fields import FaceField, G, VelocityBC
from ib_solver.fields.data import PatchArrays
from ib_solver.fluid.composite_face import CompositeFaceHelmholtz
from ib_solver.fluid.composite_matrix import face_operator
from ib_solver.fluid.composite_ns import CompositeINSSolver, face_coordinates
from ib_solver.fluid.composite_regrid import regrid_solver
from ib_solver.mesh import Box, Domain, Hierarchy, Level
from ib_solver.run.cases import get_case
from ib_solver.run.config import DEFAULTS, apply_overrides, merge, validate
from ib_solver.run.simulation import Simulation
from undulate_shared.validation import ParameterError

from .helpers import amr_eel_config, check_whole_domain_refinement

K = 2.0 * np.pi


def _domain(dim, n, bc, inflow=0.0, profile="uniform"):
    """``2 x 1 (x 1)`` with ``2n x n (x n)`` coarsest cells."""
    return Domain((2 * n,) + (n,) * (dim - 1), (0.0,) * dim, (2.0,) + (1.0,) * (dim - 1), bc,
                  inflow=inflow, inflow_profile=profile)


def _touching(dom, r):
    """Two level-1 patches meeting along an edge, one on the lower x side and the upper y
    side of the domain, the other on its lower y (and z) side: an L-shaped fine region
    that touches four sides (two in 2D along x and y)."""
    n = dom.n[1]
    dim = dom.dim
    boxes = [Box((0,) + (n // 4,) * (dim - 1), (n // 2 - 1,) + (n - 1,) * (dim - 1)).refine(r),
             Box((n // 2,) + (0,) * (dim - 1), (n - 1,) + (n // 2 - 1,) * (dim - 1)).refine(r)]
    return Hierarchy(dom, [Level(dom), Level(dom, boxes, ratio=r, number=1)])


def _swirl(d, x):
    if d == 0:
        return np.sin(K * x[0]) * np.cos(K * x[1]) + 0.3 * np.cos(2 * K * x[1]) + 0.5
    if d == 1:
        return -np.cos(K * x[0]) * np.sin(K * x[1]) + 0.2 * np.sin(2 * K * x[0])
    return 0.1 * np.sin(K * x[0])


# ---------------------------------------------------------------------------- uniform path
@pytest.mark.parametrize("dim, bc, inflow, profile", [
    (2, ("wall", "slip"), 0.0, "uniform"),
    (2, ("periodic", "wall"), 0.0, "uniform"),
    (2, ("inflow-outflow", "wall"), 1.0, "parabolic"),
    (2, ("inflow-outflow", "slip"), 0.8, "uniform"),
    (3, ("inflow-outflow", "wall", "slip"), 1.0, "parabolic"),
])
def test_whole_domain_refinement_reproduces_the_uniform_bounded_solver(dim, bc, inflow,
                                                                       profile):
    """A level 1 covering the domain (four patches) under level 0: the velocity and the
    pressure of the uniform solver's multigrid path on that level, step after step."""
    n = 8 if dim == 2 else 4
    dom = _domain(dim, n, bc, inflow, profile)
    fine = Domain(tuple(2 * m for m in dom.n), dom.lower, dom.upper, bc, inflow=inflow,
                  inflow_profile=profile)
    check_whole_domain_refinement(dom, fine, _swirl, mg_tol=1e-13)


# ---------------------------------------------------------------------------- viscous solve
def _factor(kind, d, a):
    """The 1-D factor along axis ``a`` of the manufactured component ``d`` and its second
    derivative: zero at both walls (the normal component, or a no-slip wall), zero slope at
    both walls (a tangential component at a slip wall), periodic otherwise; none is odd or
    even about a wall, so the ghost rules are not exact for it."""
    if kind == "periodic":
        ph = 0.3 * a + 0.7 * d
        return (lambda x: np.sin(K * x + ph) + 0.5, lambda x: -K * K * np.sin(K * x + ph))
    if a == d or kind == "wall":
        return (lambda x: np.sin(np.pi * x) * (1 + x),
                lambda x: -np.pi**2 * np.sin(np.pi * x) * (1 + x) + 2 * np.pi * np.cos(np.pi * x))
    return (lambda x: x * x * (3 - 2 * x) + 0.2, lambda x: 6 - 12 * x)


def _manufactured(bc, d, x):
    f = [_factor(bc[a], d, a) for a in range(len(x))]
    u = np.prod([f[a][0](x[a]) for a in range(len(x))], axis=0)
    lap = sum(f[a][1](x[a]) * np.prod([f[b][0](x[b]) for b in range(len(x)) if b != a], axis=0)
              for a in range(len(x)))
    return u, lap


def _unit(dim, n, r, bc):
    """The unit box with ``n`` cells per axis and :func:`_touching`'s patches."""
    dom = Domain((n,) * dim, (0.0,) * dim, (1.0,) * dim, bc)
    boxes = [Box((0,) + (n // 4,) * (dim - 1), (n // 2 - 1,) + (n - 1,) * (dim - 1)).refine(r),
             Box((n // 2,) + (0,) * (dim - 1), (3 * n // 4 - 1,) + (n // 2 - 1,) * (dim - 1))
             .refine(r)]
    return Hierarchy(dom, [Level(dom), Level(dom, boxes, ratio=r, number=1)])


def _helmholtz_error(dim, n, r, bc, point_values, alpha=1.0, beta=0.05):
    h = _unit(dim, n, r, bc)
    S = CompositeFaceHelmholtz(h, alpha, beta, point_values=point_values)
    err = 0.0
    for d in range(dim):
        rhs, ex = [], []
        for lev in h.levels:
            comp = PatchArrays(lev, d, 0)
            vals = [_manufactured(bc, d, face_coordinates(lev, comp, k))
                    for k in range(len(lev.patches))]
            rhs.append([alpha * u - beta * lap for u, lap in vals])
            ex.append([u for u, _ in vals])
        # the assembled operator solved directly: GMRES-Jacobi would need thousands of
        # iterations at beta / (alpha h^2) ~ 3e3 (the viscous step's is below 1)
        M = (S._matrices[d] * beta).tolil()
        M.setdiag(M.diagonal() + alpha)
        x = spla.splu(M.tocsc(), permc_spec="MMD_AT_PLUS_A").solve(S.to_vector(d, rhs))
        err = max(err, float(np.abs(x - S.to_vector(d, ex)).max()))
    return err


@pytest.mark.parametrize("dim, r, bc, ns", [
    (2, 2, ("wall", "wall"), (16, 32, 64)),
    (2, 4, ("wall", "slip"), (16, 32, 64)),
    (2, 2, ("periodic", "slip"), (16, 32, 64)),
    (2, 4, ("periodic", "periodic"), (16, 32, 64)),
    (3, 2, ("wall", "slip", "wall"), (8, 16)),
])
def test_face_helmholtz_with_walls_is_second_order_in_the_maximum_norm(dim, r, bc, ns):
    """A manufactured solution meeting the wall conditions, fine patches touching the walls:
    second order in L-infinity with the covered coarse faces as point values.  Measured
    orders over 16, 32, 64 coarse cells (3D: 8, 16): 1.96, 1.98 (wall, wall, r = 2); 1.96,
    1.98 (wall, slip, r = 4); 1.99, 2.00 (periodic, slip); 2.04, 2.07 (the periodic box, for
    comparison); 1.99 (3D).  With the means (the default): 0.77, 0.95; 0.86, 0.99; 1.56,
    0.88; 1.41, 0.85; 1.12."""
    errs = [_helmholtz_error(dim, n, r, bc, True) for n in ns]
    orders = np.log2(np.array(errs[:-1]) / np.array(errs[1:]))
    assert orders[-1] >= 1.9, (errs, orders)


def test_the_default_face_helmholtz_is_first_order_next_to_the_fine_level():
    """What :attr:`point_values` is for: with the means of the fine faces on the covered
    coarse faces (the default, as on a periodic domain) the error is larger and falls at
    first order between 32 and 64 cells (measured 0.77, 0.95: 4.3e-3, 2.5e-3, 1.3e-3 at
    16, 32, 64 against 4.5e-3, 1.1e-3, 2.9e-4)."""
    e = [_helmholtz_error(2, n, 2, ("wall", "wall"), False) for n in (32, 64)]
    p = [_helmholtz_error(2, n, 2, ("wall", "wall"), True) for n in (32, 64)]
    assert 0.7 <= np.log2(e[0] / e[1]) <= 1.3, e
    assert e[1] >= 3.0 * p[1], (e, p)


def test_the_defect_correction_keeps_the_prescribed_boundary_values():
    """:meth:`CompositeFaceHelmholtz.correct` from a guess carrying inhomogeneous boundary
    values (a parabolic inflow, outflow faces, walls): the valid faces solve the equations
    with those values in the ghosts, and no other face changes."""
    dom = Domain((8, 8), (0.0, 0.0), (1.0, 1.0), ("inflow-outflow", "wall"), inflow=1.0,
                 inflow_profile="parabolic")
    boxes = [Box((0, 2), (3, 7)).refine(2), Box((4, 0), (7, 3)).refine(2)]
    h = Hierarchy(dom, [Level(dom), Level(dom, boxes, ratio=2, number=1)])
    S = CompositeFaceHelmholtz(h, 10.0, 0.05, tol=1e-12, point_values=True)
    rng = np.random.default_rng(4)
    for d in range(2):
        u = [PatchArrays(lev, d, G, VelocityBC(dom)) for lev in h.levels]
        rhs = [[rng.standard_normal(a.shape) for a in S.interiors(u)[l]]
               for l in range(len(u))]
        for f in u:
            for a in f.arrays:
                a[...] = rng.standard_normal(a.shape)
        if d == 0:   # the outflow faces: prescribed values the solve must keep
            for k, p in enumerate(h.levels[1].patches):
                if p.box.hi[0] == h.levels[1].n[0] - 1:
                    u[1].interior(k)[-1] = 0.3
        S.fill(u)
        kept = [[a.copy() for a in S.interiors(u)[l]] for l in range(len(u))]
        S.correct(d, u, rhs)
        assert S.last_info["rel_residual"] <= 1e-12
        # no face but the valid ones changed (the outflow faces kept their values) ...
        for l, (a, b) in enumerate(zip(S.interiors(u), kept, strict=True)):
            for k, (x, y) in enumerate(zip(a, b, strict=True)):
                m = ~S.masks[d][l][k]
                assert np.array_equal(x[m], y[m])
                if d == 0 and l == 1 and h.levels[1].patches[k].box.hi[0] == 15:
                    assert np.all(x[-1] == 0.3)
        # ... and the valid faces solve the equations with the boundary values in the ghosts
        S.fill(u)
        out = [[np.empty(a.shape) for a in S.interiors(u)[l]] for l in range(len(u))]
        S.apply(d, u, out)
        res = S.to_vector(d, rhs) - S.to_vector(d, out)
        assert np.abs(res).max() <= 1e-10 * np.abs(S.to_vector(d, rhs)).max()


# ---------------------------------------------------------------------------- projection
@pytest.mark.parametrize("dim, r, bc", [
    (2, 2, ("wall", "wall")), (2, 4, ("periodic", "slip")), (3, 2, ("slip", "wall", "wall")),
    (2, 2, ("inflow-outflow", "wall")), (3, 2, ("inflow-outflow", "slip", "wall")),
])
def test_projection_with_walls_is_divergence_free_and_idempotent(dim, r, bc):
    n = 8 if dim == 2 else 4
    dom = _domain(dim, n, bc, inflow=1.0 if bc[0] == "inflow-outflow" else 0.0)
    h = _touching(dom, r)
    S = CompositeINSSolver(h, 1.0, 0.01, tol=1e-13)
    rng = np.random.default_rng(1)
    S.set_velocity(lambda d, x: rng.standard_normal(x[0].shape))
    d0 = S.max_divergence()
    assert d0 > 1.0
    walls = [[c.copy() for c in f] for f in S.velocities]
    S.project()
    d1 = S.max_divergence()
    assert d1 <= 1e-10 * d0, (d0, d1)
    # no flux through walls, slip walls and the inflow; only the outflow faces change
    for f, g in zip(S.velocities, walls, strict=True):
        lev = f.level
        for d in range(dim):
            if dom.periodic[d]:
                continue
            for k, p in enumerate(lev.patches):
                for upper in (False, True):
                    if (p.box.hi[d] != lev.n[d] - 1) if upper else (p.box.lo[d] != 0):
                        continue
                    sl = [slice(None)] * dim
                    sl[d] = -1 if upper else 0
                    new, old = f[d].interior(k)[tuple(sl)], g[d].interior(k)[tuple(sl)]
                    if dom.side(d, upper) == "outflow":
                        continue
                    assert np.array_equal(new, old)
                    if dom.side(d, upper) != "inflow":
                        assert np.all(new == 0.0)
    before = [[c.copy() for c in f] for f in S.velocities]
    S.project()
    change = max(float(np.abs(a.interior(k) - b.interior(k)).max())
                 for f, g in zip(S.velocities, before, strict=True)
                 for a, b in zip(f, g, strict=True) for k in range(len(a.arrays)))
    assert change <= 1e-10 * max(S.speeds())


# ---------------------------------------------------------------------------- exact flows
@pytest.mark.parametrize("point_values", [False, True])
@pytest.mark.parametrize("dim, r, bc, U", [
    (2, 2, ("periodic", "slip"), (0.7, 0.0)),
    (2, 4, ("periodic", "slip"), (-0.4, 0.0)),
    (3, 2, ("periodic", "slip", "slip"), (0.7, 0.0, 0.0)),
    (3, 2, ("periodic", "periodic", "slip"), (0.7, -0.3, 0.0)),
    (2, 2, ("inflow-outflow", "slip"), (0.9, 0.0)),
    (3, 2, ("inflow-outflow", "slip", "slip"), (0.9, 0.0, 0.0)),
])
def test_a_uniform_flow_along_slip_walls_stays_uniform(dim, r, bc, U, point_values):
    """Free stream along slip walls (through the inflow and the outflow), crossing the
    coarse–fine interfaces, fine patches touching the walls: uniform to round-off."""
    n = 8 if dim == 2 else 4
    dom = _domain(dim, n, bc, inflow=U[0] if bc[0] == "inflow-outflow" else 0.0)
    C = CompositeINSSolver(_touching(dom, r), 1.0, 0.01, point_values=point_values)
    C.set_velocity(lambda d, x: np.full(x[0].shape, U[d]))
    for _ in range(3):
        C.advance(C.stable_dt())
    for f in C.velocities:
        for d, comp in enumerate(f):
            for k in range(len(comp.arrays)):
                assert np.abs(comp.interior(k) - U[d]).max() <= 1e-13
    for p in C.pressures:
        for k, pk in enumerate(p.level.patches):
            assert np.abs(p.arrays[k][pk.box.slices(p.origins[k])]).max() <= 1e-12


def _bands(dim, n, r, levels=2):
    """Periodic along x (and z), no-slip walls at y = 0, 1: fine bands along both walls
    over the whole period (two levels of them with ``levels`` 3)."""
    bc = ("periodic", "wall") + ("periodic",) * (dim - 2)
    dom = Domain((n,) * dim, (0.0,) * dim, (1.0,) * dim, bc)
    lev = [Level(dom)]
    total = 1
    for k in range(1, levels):
        total *= r
        m = n * total
        w = m // 4 if k == 1 else m // 8
        full = [(0, n * total - 1)] * dim
        boxes = []
        for lo, hi in ((0, w - 1), (m - w, m - 1)):
            b = list(full)
            b[1] = (lo, hi)
            boxes.append(Box(tuple(v[0] for v in b), tuple(v[1] for v in b)))
        lev.append(Level(dom, boxes, ratio=total, number=k))
    return Hierarchy(dom, lev)


def _poiseuille_state(C, mu, fx):
    """The composite steady state of the body-force-driven channel (set into ``C``) and its
    largest deviation from the parabola."""
    H = C.helmholtz
    u0 = spla.spsolve((mu * face_operator(H, 0)).tocsc(), np.full(H.sizes[0], fx))
    H.from_vector(0, u0, H.interiors([u[0] for u in C.velocities]))
    C.fill_velocity()
    y = np.concatenate([face_coordinates(lev, u[0], k)[1][u[0]._interior[k]][H.masks[0][l][k]]
                        for l, (lev, u) in enumerate(zip(C.levels, C.velocities, strict=True))
                        for k in range(len(lev.patches))])
    return u0, float(np.abs(u0 - fx * y * (1 - y) / (2 * mu)).max())


def test_the_poiseuille_steady_state_converges_at_second_order_with_point_values():
    """The composite steady state of the channel with fine bands on the walls against the
    parabola: second order with the covered faces as point values (deviation / (f h_0^2 /
    (8 mu)) measured 0.248 at 8, 16, 32 coarse cells), first order with the means (0.375,
    0.875, 1.875)."""
    dev = {pv: [_poiseuille_state(CompositeINSSolver(_bands(2, n, 2), 1.0, 0.05,
                                                     point_values=pv), 0.05, 2.0)[1]
                for n in (16, 32)] for pv in (False, True)}
    assert np.log2(dev[True][0] / dev[True][1]) >= 1.95, dev
    assert np.log2(dev[False][0] / dev[False][1]) <= 1.2, dev


@pytest.mark.parametrize("dim, r, levels, point_values", [
    (2, 2, 2, False), (2, 4, 2, True), (2, 2, 3, False), (3, 2, 2, True),
])
def test_plane_poiseuille_flow_with_fine_bands_on_the_walls_is_steady(dim, r, levels,
                                                                      point_values):
    """Plane Poiseuille flow driven by a body force, fine levels along both no-slip walls.

    The parabola ``u = f y (1 - y) / (2 mu)`` is not the discrete steady state: the wall
    ghost rule (``-mirror``, the uniform solver's) is exact for linear profiles only, and
    the uniform grid's steady state is the parabola plus ``f h^2 / (8 mu)``.  The composite
    steady state is the solution of ``-mu L^c u = f`` (a direct solve of the assembled
    operator); the flow started from it stays there to the solvers' tolerance (and it lies
    within ``f h_0^2 / (8 mu)`` of the parabola at this resolution)."""
    n = 8 if dim == 2 else 4
    h = _bands(dim, n, r, levels)
    mu, fx = 0.05, 2.0
    C = CompositeINSSolver(h, 1.0, mu, tol=1e-13, point_values=point_values)
    H = C.helmholtz
    u0, dev = _poiseuille_state(C, mu, fx)
    assert dev <= fx * h.levels[0].dx**2 / (8 * mu), dev
    force = [FaceField(lev, 0) for lev in h.levels]
    for f in force:
        for a in f[0].arrays:
            a[...] = fx
    dt = C.stable_dt()
    for _ in range(5):
        C.advance(dt, force=force)
    vals = H.to_vector(0, H.interiors([u[0] for u in C.velocities]))
    assert np.abs(vals - u0).max() <= 1e-10 * u0.max(), np.abs(vals - u0).max()
    for d in range(1, dim):
        assert max(u[d].max_abs() for u in C.velocities) <= 1e-10 * u0.max()


# ---------------------------------------------------------------------------- regridding
@pytest.mark.parametrize("dim, r, bc, profile, point_values", [
    (2, 2, ("wall", "wall"), None, False), (2, 4, ("periodic", "slip"), None, False),
    (2, 2, ("inflow-outflow", "wall"), "uniform", False),
    (3, 2, ("wall", "slip", "wall"), None, False),
    (2, 2, ("wall", "wall"), None, True), (2, 2, ("inflow-outflow", "wall"), "uniform", True),
    (2, 2, ("inflow-outflow", "wall"), "parabolic", False),
])
def test_regridding_a_flow_with_walls_keeps_it_divergence_free(dim, r, bc, profile,
                                                               point_values):
    """A divergence-free flow with an advection history, regridded to patches that touch
    other walls and back: divergence-free to round-off (divergence-preserving prolongation
    next to the walls; with and without the regrid projection), walls keep no flux.

    A parabolic inflow needs the regrid projection: each level samples the profile at its
    own faces, and the mean of the fine inflow faces on a coarse one differs from the coarse
    value by ``O(h^2)``, so a level appearing or vanishing at the inflow changes the flux
    through it (measured: divergence 0.42 after the round trip without the projection)."""
    n = 8
    dom = _domain(dim, n, bc, inflow=1.0 if profile else 0.0, profile=profile or "uniform")
    A = _touching(dom, r)
    m = dom.n
    boxes = [Box((m[0] // 4,) + (0,) * (dim - 1),
                 (3 * m[0] // 4 - 1,) + (m[1] // 2 - 1,) + (m[1] - 1,) * (dim - 2)).refine(r),
             Box((m[0] - 4,) + (m[1] // 2,) * (dim - 1), (m[0] - 1,) + (m[1] - 1,) * (dim - 1))
             .refine(r)]
    B = Hierarchy(dom, [A.levels[0], Level(dom, boxes, ratio=r, number=1)])
    S = CompositeINSSolver(A, 1.0, 0.01, point_values=point_values)
    S.set_velocity(_swirl)
    S.project()
    S.advance(0.004)
    S.advance(0.004)
    scale = max(S.speeds())
    for project in ((True,) if profile == "parabolic" else (False, True)):
        T = regrid_solver(S, B, project=project)
        assert T.max_divergence() <= 1e-10 * scale, T.max_divergence()
        W = regrid_solver(T, A, project=project)
        assert W.max_divergence() <= 1e-10 * scale
        for f in (*T.velocities, *W.velocities):
            for d in range(dim):
                if dom.side(d, False) in ("wall", "slip"):
                    for k, p in enumerate(f.level.patches):
                        if p.box.lo[d] == 0:
                            sl = [slice(None)] * dim
                            sl[d] = 0
                            assert np.all(f[d].interior(k)[tuple(sl)] == 0.0)
    T.advance(0.004)
    S.advance(0.004)
    assert abs(T.kinetic_energy() - S.kinetic_energy()) <= 0.02 * S.kinetic_energy()


# ---------------------------------------------------------------------------- configuration
def test_an_adaptive_run_between_walls_through_the_configuration():
    """``amr.levels > 1`` with walls: accepted, the eel's fine patches built and stepped
    (here with ``amr.point_values``, which reaches the solver)."""
    sim = Simulation(validate(amr_eel_config(**{"domain.bc": ["periodic", "wall"],
                                                "time.t_end": 0.02,
                                                "amr.point_values": True})))
    assert isinstance(sim.ib.fluid, CompositeINSSolver) and sim.ib.fluid.point_values
    s = sim.run(progress=False)
    assert s["levels"] == 3 and np.isfinite(s["max_divergence"])


def test_the_adaptive_channel_cylinder_starts_as_the_uniform_run():
    """The Schäfer–Turek channel (parabolic inflow, convective outflow, no-slip walls) on two
    levels, finest ``D/20`` round the cylinder: its drag over the first seven steps is the
    uniform ``D/20`` run's to 1 % (measured 75.55 against 76.03 at t = 0.02 s, -0.6 %;
    the coarse ``D/10`` wake barely matters yet)."""
    cd = []
    for levels in (1, 2):
        over = {"resolution": 200.0, "time.t_end": 0.02, "analysis.t_avg": 0.0,
                "amr.levels": levels}
        if levels == 2:
            over["amr.ratios"] = [2]
        cfg = apply_overrides(merge(DEFAULTS, get_case("channel-cylinder-re20")), over)
        sim = Simulation(validate(cfg))
        s = sim.run(progress=False)
        assert s["levels"] == levels
        cd.append(s["Cd"])
    assert abs(cd[1] - cd[0]) <= 0.01 * abs(cd[0]), cd


def test_a_following_frame_between_walls_is_refused_naming_domain_bc():
    """What a bounded adaptive run still cannot have: a following frame (lab-frame walls and
    inflow), refused before any step, naming ``domain.bc``."""
    with pytest.raises(ParameterError, match="domain.bc"):
        Simulation(validate(amr_eel_config(**{"domain.bc": ["periodic", "wall"],
                                              "frame.enabled": True})))


def test_an_adaptive_channel_run_resumes_bit_for_bit(tmp_path):
    """Inflow, outflow and walls on two levels, regridding on the vorticity: a run killed
    after a checkpoint resumes and ends exactly where the uninterrupted one ends (the
    outflow faces and the pressure, which keeps its level, are part of the state)."""
    over = {"resolution": 200.0, "time.t_end": 0.02, "analysis.t_avg": 0.0, "amr.levels": 2,
            "amr.ratios": [2], "amr.vorticity_thresholds": [3.5], "amr.regrid_interval": 0.5,
            "output.checkpoint_interval": 0.01}
    cfg = apply_overrides(merge(DEFAULTS, get_case("channel-cylinder-re20")), over)
    full = Simulation(cfg, outdir=tmp_path / "full")
    full.run(progress=False)
    assert full.adaptive.regrids >= 1
    steps = full.ib.step_index
    killed = Simulation(cfg, outdir=tmp_path / "cut")
    assert killed.run(progress=False, max_steps=steps - 3) is None
    resumed = Simulation(cfg, outdir=tmp_path / "cut", restart=True)
    assert 0 < resumed.ib.step_index < steps - 3
    resumed.run(progress=False)
    assert resumed.ib.step_index == steps
    for a, b in zip(resumed.fluid.velocities, full.fluid.velocities, strict=True):
        for d in range(2):
            assert np.array_equal(a[d].buffer, b[d].buffer)
    for a, b in zip(resumed.fluid.pressures, full.fluid.pressures, strict=True):
        assert np.array_equal(a.buffer, b.buffer)
    assert np.array_equal(resumed.ib.states[0].F, full.ib.states[0].F)
