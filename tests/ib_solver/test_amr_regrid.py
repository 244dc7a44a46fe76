"""Adaptive refinement: gridding, prolongation, regridding, immersed bodies on the finest
level and adaptive runs through the configuration (issue 25, tests 7 and 8)."""

import numpy as np
import pytest

from ib_solver.fields import FaceField
from ib_solver.fluid.composite_mac import CompositeProjection
from ib_solver.fluid.composite_ns import CompositeINSSolver, face_coordinates
from ib_solver.fluid.composite_regrid import regrid_solver
from ib_solver.fluid.prolongation import prolong_velocity
from ib_solver.ib.adaptive import AdaptiveGrid, AMRParameters
from ib_solver.ib.bodies import OscillatingCylinder
from ib_solver.ib.integrator import IBIntegrator
from ib_solver.ib.transfer import RegridNeeded, Transfer
from ib_solver.mesh import Box, Domain, Hierarchy, Level
from ib_solver.mesh.cluster import nested_boxes
from ib_solver.mesh.gridding import GriddingParameters, make_levels
from ib_solver.run.config import DEFAULTS, apply_overrides, merge, validate
from ib_solver.run.simulation import Simulation
from undulate_shared.validation import ParameterError

from .helpers import amr_eel_config

K = 2.0 * np.pi


def _periodic(n, dim=2):
    return Domain((n,) * dim, (0.0,) * dim, (1.0,) * dim, ("periodic",) * dim)


@pytest.mark.parametrize("ratios", [(2, 4), (4, 2), (4, 4)])
def test_gridding_covers_the_tags_and_nests_every_level(ratios):
    rng = np.random.default_rng(3)
    dom = Domain((16, 8), (0.0, 0.0), (2.0, 1.0), ("periodic", "periodic"))
    P = GriddingParameters(ratios=ratios, tag_buffer=1, min_size=4)
    tags, total = [], 1
    for r in ratios:
        t = np.zeros((16 * total, 8 * total), dtype=bool)
        # a short curve of tagged cells (a body) crossing the periodic boundary in x
        s = rng.uniform(0, 1, 200)
        x = ((0.9 + 0.4 * s) % 1.0) * 2.0
        y = 0.5 + 0.1 * np.sin(K * s)
        t[(x / (2.0 / (16 * total))).astype(int), (y / (1.0 / (8 * total))).astype(int)] = True
        tags.append(t)
        total *= r
    levels = make_levels(dom, P, tags)
    assert len(levels) == len(ratios) + 1
    for l in range(1, len(levels)):
        lev, coarse = levels[l], levels[l - 1]
        r = ratios[l - 1]
        covered = np.zeros(coarse.n, dtype=bool)
        for b in lev.boxes:
            covered[b.coarsen(r).slices((0, 0))] = True
            assert all(m >= 4 for m in b.shape)
        assert covered[tags[l - 1]].all()
        if l > 1:
            assert all(nested_boxes(lev.boxes, coarse.boxes, r, P.nesting_buffer,
                                    coarse.index_box, dom.periodic))


def _swirl(d, x):
    if d == 0:
        return np.sin(K * x[0]) * np.cos(K * x[1]) + 0.3 * np.sin(2 * K * x[1])
    if d == 1:
        return -np.cos(K * x[0]) * np.sin(K * x[1])
    return 0.2 * np.cos(K * x[0])


@pytest.mark.parametrize("dim, r", [(2, 2), (2, 4), (3, 2)])
def test_prolongation_preserves_the_divergence_and_is_second_order(dim, r):
    errs = []
    for n in (8, 16):
        dom = _periodic(n, dim)
        lev = Level(dom)
        u = FaceField(lev, 2)
        for d, comp in enumerate(u):
            comp.arrays[0][...] = _swirl(d, face_coordinates(lev, comp, 0))
        u.fill_ghosts()
        CompositeProjection(Hierarchy(dom, [lev]), tol=1e-13).project([u])
        box = Box((n // 4,) * dim, (n // 2 - 1,) * dim).refine(r)
        v = prolong_velocity(u, box, r, lev.dx / r)
        div = sum(np.diff(v[d], axis=d) for d in range(dim)) / (lev.dx / r)
        assert np.abs(div).max() <= 1e-11
        fine = FaceField(Level(dom, [box], ratio=r, number=1), 0)
        errs.append(max(float(np.abs(v[d] - _swirl(d, face_coordinates(fine.level, fine[d], 0)))
                              .max()) for d in range(dim)))
    assert np.log2(errs[0] / errs[1]) >= 1.7, errs


def _two_level(n, dim, r, lo, hi):
    dom = _periodic(n, dim)
    return Hierarchy(dom, [Level(dom), Level(dom, [Box(lo, hi).refine(r)], ratio=r, number=1)])


@pytest.mark.parametrize("dim, r", [(2, 2), (2, 4), (3, 2)])
def test_regridding_keeps_the_field_divergence_free_without_adding_energy(dim, r):
    """Test 7: regrid a divergence-free flow (after two steps, so that it has an advection
    history) to a hierarchy whose fine patch moved, and back: divergence-free after each, and
    the round trip does not raise the kinetic energy."""
    n = 16 if dim == 2 else 8
    q = n // 4
    A = _two_level(n, dim, r, (q,) * dim, (2 * q - 1,) * dim)
    B = _two_level(n, dim, r, (q + 2,) + (q,) * (dim - 1), (3 * q - 1,) + (2 * q - 1,) * (dim - 1))
    S = CompositeINSSolver(A, 1.0, 0.01)
    S.set_velocity(_swirl)
    S.project()
    S.advance(0.002)
    S.advance(0.002)
    e0 = S.kinetic_energy()
    for project in (False, True):
        T = regrid_solver(S, B, project=project)
        assert T.max_divergence() <= 1e-10
        U = regrid_solver(T, A, project=project)
        assert U.max_divergence() <= 1e-10
        assert U.kinetic_energy() <= e0 * (1 + 1e-12), (U.kinetic_energy(), e0)
    # the regridded solver steps on, close to the one that was not regridded
    T.advance(0.002)
    S.advance(0.002)
    assert abs(T.kinetic_energy() - S.kinetic_energy()) <= 0.02 * S.kinetic_energy()


def test_a_regrid_changes_the_momentum_only_at_second_order():
    """Test 6 across regrids, as the scheme allows: regridding a uniform flow keeps its
    momentum to round-off; regridding a swirl (carried by a uniform flow) changes it by a
    truncation error that falls at second order (measured 3.9e-4, 1.1e-4, 2.7e-5 at 16, 32,
    64 coarse cells): the face coarsening that keeps the divergence (the mean of the fine
    faces on a coarse face) is not the control-volume mean that would keep the momentum."""
    def change(n, values):
        q = n // 4
        A = _two_level(n, 2, 2, (q, q), (2 * q - 1, 2 * q - 1))
        B = _two_level(n, 2, 2, (q + n // 8, q), (3 * q - 1, 2 * q - 1))
        S = CompositeINSSolver(A, 1.0, 0.01)
        S.set_velocity(values)
        S.project()
        T = regrid_solver(S, B, project=True)
        return float(np.linalg.norm(np.array(T.momentum()) - np.array(S.momentum())))

    assert change(16, lambda d, x: np.full(x[0].shape, 0.7 if d == 0 else 0.3)) <= 1e-14
    c = [change(n, lambda d, x: _swirl(d, x) + (0.7 if d == 0 else 0.3)) for n in (16, 32)]
    assert c[0] > 1e-5
    assert np.log2(c[0] / c[1]) >= 1.8, c


def test_interpolation_and_spreading_are_adjoint_on_a_fine_level():
    """Test 8, first part: ``<J u, F>_L = <u, S F>_E`` on a level that does not cover the
    domain (the inner product over its unique faces)."""
    dom = _periodic(16)
    lev = Level(dom, [Box((6, 6), (19, 17)), Box((20, 6), (27, 25))], ratio=2, number=1)
    rng = np.random.default_rng(0)
    X = np.column_stack([rng.uniform(0.3, 0.75, 40), rng.uniform(0.3, 0.42, 40)])
    dV = rng.uniform(0.5, 1.5, 40) * lev.dx**2
    F = rng.standard_normal((40, 2))
    tr = Transfer(lev, "IB_4")
    u = FaceField(lev, 2)
    for comp in u:
        for a in comp.arrays:
            a[...] = rng.standard_normal(a.shape)
    u.fill_ghosts()
    JU = tr.interpolate(u, X)
    SF = tr.spread(F, X, dV)
    from ib_solver.fluid.composite_face import valid_face_masks
    h = Hierarchy(dom, [Level(dom), lev])
    lhs = float(np.sum(JU * F * dV[:, None]))
    rhs = 0.0
    for d in range(2):
        masks = valid_face_masks(h, d)[1]
        for k in range(len(lev.patches)):
            rhs += float(np.sum(u[d].interior(k)[masks[k]] * SF[d].interior(k)[masks[k]]))
    rhs *= lev.dx**2
    assert abs(lhs - rhs) <= 1e-12 * abs(lhs)
    with pytest.raises(RegridNeeded, match="leaves the finest level"):
        tr.interpolate(u, np.array([[0.24, 0.4]]))



def test_the_nesting_check_sees_neighbouring_patches_and_periodic_images():
    """The stencil check of the finest level against a brute-force coverage mask: stencils
    that span two touching patches, or a patch and the periodic image of another, are
    covered; any stencil cell outside every patch makes it fail."""
    dom = _periodic(16)
    # level 1 (32 x 32): a strip across x = 0 (two boxes meeting at the periodic edge)
    # and a box touching the first one in y
    boxes = [Box((24, 8), (31, 19)), Box((0, 8), (9, 19)), Box((0, 20), (9, 27))]
    lev = Level(dom, boxes, ratio=2, number=1)
    tr = Transfer(lev, "IB_4")
    cover = np.zeros(lev.n, dtype=bool)
    for b in boxes:
        cover[b.slices((0, 0))] = True
    reach = tr.width // 2 + 1
    rng = np.random.default_rng(5)
    X = np.column_stack([rng.uniform(-0.3, 0.35, 400), rng.uniform(0.25, 0.9, 400)])
    n_ok = n_bad = 0
    for x in X:
        c = np.floor(x / lev.dx).astype(int)
        ii = np.arange(c[0] - reach, c[0] + reach + 1) % 32
        jj = np.arange(c[1] - reach, c[1] + reach + 1) % 32
        inside = bool(cover[np.ix_(ii, jj)].all())
        owned = bool(cover[c[0] % 32, c[1] % 32])
        if not owned:
            continue
        if inside:
            tr.locate(x[None, :])
            n_ok += 1
        else:
            with pytest.raises(RegridNeeded, match="leaves the finest level"):
                tr.locate(x[None, :])
            n_bad += 1
    assert n_ok > 50 and n_bad > 50, (n_ok, n_bad)


def _oscillating_run(regrid_interval, t_end=2.5, reuse=None):
    dom = Domain((24, 24), (0.0, 0.0), (12.0, 12.0), ("periodic",) * 2)
    grid = AdaptiveGrid(AMRParameters(GriddingParameters(ratios=(4,), tag_buffer=2),
                                      regrid_interval=regrid_interval,
                                      reuse_tolerance=reuse))
    body = OscillatingCylinder([6.0, 6.0], 1.0, 0.5 / 4, 1.0, 0.25)
    c = body.prescribed(0.0)[0]
    ib = IBIntegrator(CompositeINSSolver(grid.hierarchy(dom, [body.shape(0.0)[0] + c]), 1.0,
                                         1.0 / 40), [body])
    ib.initialize(lambda d, x: np.zeros(x[0].shape))
    F, at = [], []
    while ib.t < t_end - 1e-9:
        dt = min(ib.stable_dt(), ib.body_dt(0.3), 0.05)
        speed = max(max(ib.fluid.speeds()), float(np.abs(ib.states[0].V).max()))
        if grid.advance(dt, speed, ib.level.dx):
            n = grid.regrids
            grid.regrid(ib)
            if grid.regrids > n:
                at.append(len(F))
        ib.step(dt)
        F.append(ib.states[0].F[0])
    return np.array(F), at, grid


def test_the_force_on_a_body_moving_through_regrids_has_no_jump():
    """Test 8, second part: a cylinder oscillating across the grid is followed by regrids;
    the step-to-step change of its force at a regrid is within the changes around it."""
    F, at, grid = _oscillating_run(0.5)
    assert grid.regrids >= 3
    dF = np.abs(np.diff(F))
    for i in at:
        if 5 <= i < len(dF) - 5:
            around = np.concatenate([dF[i - 5:i - 1], dF[i + 1:i + 5]])
            assert dF[i - 1] <= 1.5 * around.max(), (i, dF[i - 1], around)


def test_reusing_a_hierarchy_that_still_holds_the_tags_keeps_the_force():
    """A regrid with a reuse tolerance keeps the hierarchy while it still holds the moving
    cylinder (with its margins) and is not much larger than a new one: no more new
    hierarchies, and the force history of the run that takes every new one."""
    F, _, grid = _oscillating_run(0.5)
    G_, _, kept = _oscillating_run(0.5, reuse=0.25)
    assert kept.reused > 0 and 1 <= kept.regrids <= grid.regrids, (kept.regrids, kept.reused,
                                                                     grid.regrids)
    assert len(F) == len(G_)
    scale = np.abs(F).max()
    assert np.abs(F - G_).max() <= 0.01 * scale, np.abs(F - G_).max() / scale


def test_a_hierarchy_is_reused_only_while_it_holds_the_tags_and_is_not_too_large():
    dom = _periodic(16)
    grid = AdaptiveGrid(AMRParameters(GriddingParameters(ratios=(4,), tag_buffer=2),
                                      reuse_tolerance=0.25))
    X = np.column_stack([np.linspace(0.3, 0.5, 60), np.full(60, 0.5)])
    old = grid.hierarchy(dom, [X])
    tr = Transfer(old.finest, "IB_4")

    def verdict(Y):
        tags = grid.tags(dom, [Y])
        return grid.reusable(old, grid.hierarchy(dom, [Y], tags=tags), tags, [Y], tr)

    assert verdict(X)
    assert verdict(X + [0.0, 0.005])                # a third of a fine cell: still held
    assert not verdict(X + [0.0, 0.2])              # out of the finest level
    assert not verdict(X[:15])                      # held, but the old one is too large
    assert not AdaptiveGrid(AMRParameters(GriddingParameters(ratios=(4,)))).reusable(
        old, old, grid.tags(dom, [X]), [X], tr)     # no tolerance: never reused


_amr_config = amr_eel_config


def test_an_adaptive_eel_run_reports_its_hierarchy():
    sim = Simulation(_amr_config())
    s = sim.run(progress=False)
    assert s["levels"] == 3 and len(s["cells_per_level"]) == 3
    assert s["cells"] == sum(s["cells_per_level"])
    assert s["finest_h"] == pytest.approx(1 / 32)
    assert s["cells_per_level"][0] == 64 * 32          # 256 x 128 finest, ratios 2, 2
    assert np.isfinite(s["max_divergence"]) and "regrids" in s
    assert s["n_points"] > 0


@pytest.mark.parametrize("over, match", [
    ({"amr.ratios": [2]}, "amr.ratios must be null or a list of amr.levels - 1"),
    ({"amr.ratios": [3, 2]}, "amr.ratios\\[0\\] must be 2 or 4"),
    ({"resolution": 30.5}, "must be a multiple of prod\\(amr.ratios\\)"),
    ({"amr.vorticity_thresholds": [1.0]}, "amr.vorticity_thresholds must be null or a list"),
    ({"amr.regrid_interval": 0.0}, "amr.regrid_interval"),
    ({"amr.efficiency": 1.5}, "amr.efficiency"),
    ({"amr.reuse_tolerance": -0.1}, "amr.reuse_tolerance"),
    ({"amr.reuse_buffer": 3}, "amr.reuse_buffer"),
    ({"amr.point_values": 1}, "amr.point_values must be true or false"),
])
def test_bad_amr_settings_are_refused_before_any_step(over, match):
    with pytest.raises(ParameterError, match=match):
        Simulation(validate(_amr_config(**over)))


def _read_amr_steps(path):
    import vtk

    r = vtk.vtkHDFReader()
    r.SetFileName(str(path))
    r.UpdateInformation()
    n = r.GetNumberOfSteps()
    out = []
    for s in range(n):
        r.SetStep(s)
        r.Update()
        amr = r.GetOutputDataObject(0)
        blocks = []
        for lev in range(amr.GetNumberOfLevels()):
            for b in range(amr.GetNumberOfBlocks(lev)):
                ds = amr.GetDataSetAsImageData(lev, b)
                if ds is not None:
                    from vtk.util.numpy_support import vtk_to_numpy
                    blocks.append(vtk_to_numpy(ds.GetCellData().GetArray("velocity")).copy())
        out.append(blocks)
    return out


def test_an_adaptive_run_resumes_bit_for_bit_across_regrids(tmp_path):
    """A run killed after several regrids resumes from its checkpoint (on the hierarchy it
    had) and ends exactly where the uninterrupted run ends; its OverlappingAMR field series
    reads back in VTK step after step and equals the uninterrupted one."""
    over = {"time.t_end": 0.12, "output.checkpoint_interval": 0.04,
            "output.field_interval": 0.03}
    full = Simulation(_amr_config(**over), outdir=tmp_path / "full")
    full.run(progress=False)
    assert full.adaptive.regrids >= 2
    killed = Simulation(_amr_config(**over), outdir=tmp_path / "cut")
    steps = full.ib.step_index
    assert killed.run(progress=False, max_steps=steps - 3) is None
    resumed = Simulation(_amr_config(**over), outdir=tmp_path / "cut", restart=True)
    assert 0 < resumed.ib.step_index < steps - 3
    resumed.run(progress=False)
    assert resumed.ib.step_index == steps
    assert resumed.adaptive.regrids == full.adaptive.regrids
    assert resumed.adaptive.reused == full.adaptive.reused
    assert [list(a.boxes) for a in resumed.hierarchy.levels] == \
        [list(a.boxes) for a in full.hierarchy.levels]
    for a, b in zip(resumed.fluid.velocities, full.fluid.velocities, strict=True):
        for d in range(2):
            assert np.array_equal(a[d].buffer, b[d].buffer)
    for k in ("centre", "V", "F"):
        assert np.array_equal(getattr(resumed.ib.states[0], k), getattr(full.ib.states[0], k))
    A = _read_amr_steps(tmp_path / "full" / "fields.vtkhdf")
    B = _read_amr_steps(tmp_path / "cut" / "fields.vtkhdf")
    assert len(A) == len(B) == 5
    for x, y in zip(A, B, strict=True):
        assert len(x) == len(y) and all(np.array_equal(p, q) for p, q in zip(x, y, strict=True))


def test_without_a_terminal_a_run_logs_one_line_per_period(capsys):
    """Under a batch scheduler or a workflow rule (stderr not a terminal) the progress bar is
    off; the run logs time, steps, dt, cells per level and the body's speed instead."""
    sim = Simulation(_amr_config(**{"time.t_end": 0.04}))
    sim.log_period = lambda: 0.01
    sim.run(progress=True)
    lines = [x for x in capsys.readouterr().err.splitlines() if x.startswith("t = ")]
    assert len(lines) == 4
    assert "cells per level [" in lines[-1] and "|V| over the last" in lines[-1]


def test_a_body_on_a_fine_level_split_by_the_periodic_boundary_is_inside_it():
    """A fine region across the periodic boundary is two patches; a point whose stencil
    reaches across the boundary into the other one is inside the finest level."""
    dom = _periodic(16)
    lev = Level(dom, [Box((0, 8), (5, 19)), Box((26, 8), (31, 19))], ratio=2, number=1)
    tr = Transfer(lev, "IB_4")
    u = FaceField(lev, 2)
    for d, comp in enumerate(u):
        for k in range(len(comp.arrays)):
            comp.arrays[k][...] = 1.0 + d
    u.fill_ghosts()
    X = np.array([[0.01, 0.4], [0.99, 0.45], [-0.02, 0.42]])
    assert np.allclose(tr.interpolate(u, X), [[1.0, 2.0]] * 3)
    with pytest.raises(RegridNeeded):
        tr.interpolate(u, np.array([[0.5, 0.4]]))


def _cylinder_amr(**over):
    base = {"dim": 2, "case": "amr-seq-test",
            "domain": {"lower": [0.0, 0.0], "upper": [8.0, 4.0], "bc": ["periodic", "periodic"]},
            "resolution": 8.0,
            "fluid": {"rho": 1.0, "mu": 0.01, "U_inf": [1.0, 0.0], "perturbation": 0.1},
            "fringe": {"enabled": True, "x0": 7.0, "x1": 8.0, "sigma_max": 5.0},
            "body": {"type": "cylinder", "centre": [2.0, 2.0], "diameter": 1.0},
            "time": {"t_end": 0.3, "dt_max": 0.05}, "analysis": {"t_avg": 0.0},
            "amr": {"levels": 2, "ratios": [2], "vorticity_thresholds": [0.5]}}
    return apply_overrides(merge(DEFAULTS, base), over)


def test_an_adaptive_run_starts_from_a_coarser_adaptive_state_with_a_level_added(tmp_path):
    """``init_from`` on the adaptive grid: the source's hierarchy and state are restored as
    they were and the start's regrid adds the finer level (body and vorticity tags; the
    level below may grow to nest it), with a divergence-free composite velocity; the time
    and the body carry over; the coarsest level's velocity changes only by the regrid
    projection and the synchronisation under the new level (a few per cent here: 2.2 % of
    the largest speed, 2.18 % with ``amr.point_values`` off)."""
    src = Simulation(_cylinder_amr(**{"output.final_state": True}), outdir=tmp_path / "a")
    src.run(progress=False)
    u0 = [a.copy() for a in src.fluid.velocities[0][0].arrays]
    fine = {"resolution": 16.0, "amr.levels": 3, "amr.ratios": [2, 2],
            "amr.vorticity_thresholds": [0.5, 1.0], "time.t_end": 0.4}
    sim = Simulation(_cylinder_amr(**fine), outdir=tmp_path / "b",
                     init_from=tmp_path / "a" / "final_state.h5")
    assert sim.hierarchy.n_levels == 3 and sim.ib.t == pytest.approx(src.ib.t)
    assert sim.init_from["resolution"] == 8.0
    assert sim.grid.dx == pytest.approx(1 / 16)
    div = sim.fluid.max_divergence()       # of a copy: the state's covered faces unchanged
    umax = max(float(np.abs(a).max()) for a in u0)
    assert div <= 1e-9 * umax / sim.grid.dx
    du = max(float(np.abs(a - b).max()) for a, b in
             zip(sim.fluid.velocities[0][0].arrays, u0, strict=True))
    assert 0.0 < du <= 0.05 * umax
    s = sim.run(progress=False)
    assert s["levels"] == 3 and s["init_from"]["t"] == pytest.approx(0.3)


@pytest.mark.parametrize("over, match", [
    ({"resolution": 32.0, "amr.levels": 3, "amr.ratios": [4, 2],
      "amr.vorticity_thresholds": [0.5, 1.0]}, "amr.ratios \\[2\\] leading the new \\[4, 2\\]"),
    ({"resolution": 16.0, "amr.levels": 2, "amr.ratios": [2]},
     "the same coarsest level \\(source 4, new 8"),
    ({"resolution": 16.0, "amr.levels": 3, "amr.ratios": [2, 2],
      "amr.vorticity_thresholds": [0.5, 1.0], "fluid.mu": 0.02}, "differs in fluid.mu"),
])
def test_an_adaptive_init_from_that_cannot_add_levels_is_refused(tmp_path, over, match):
    Simulation(_cylinder_amr(**{"output.final_state": True, "time.t_end": 0.05}),
               outdir=tmp_path / "a").run(progress=False)
    with pytest.raises(ParameterError, match=match):
        Simulation(_cylinder_amr(**over), init_from=tmp_path / "a" / "final_state.h5")
