"""Test helpers: small self-propelled eels (a following frame, the lab box, the adaptive grid;
fast enough for unit tests), and one-patch padded fields on a level."""

import numpy as np

from ib_solver.fields import FaceField, G, VelocityBC
from ib_solver.fluid.advection import advection_term
from ib_solver.run.config import DEFAULTS, apply_overrides, merge


def small_eel_config(**over) -> dict:
    """G1 at 24 cells per L in the periodic 5 L x 2 L following-frame box, t_end = 0.3 s,
    dt <= 0.01 s, a checkpoint every 0.1 s; ``over`` is merged on top."""
    base = {
        "domain": {"lower": [0.0, 0.0], "upper": [5.0, 2.0], "bc": ["periodic", "periodic"]},
        "resolution": 24.0,
        "fluid": {"rho": 1.0, "mu": 0.785 / 5609.0, "U_inf": [0.0, 0.0], "workers": 1},
        "fringe": {"enabled": True, "x0": 4.0, "x1": 5.0, "sigma_max": 10.0},
        "frame": {"enabled": True, "tau": 1.0},
        "body": {"type": "eel", "centre": [1.5, 1.0], "gait": "G1", "ramp": True},
        "time": {"t_end": 0.3, "dt_max": 0.01},
        "output": {"checkpoint_interval": 0.1},
        "analysis": {"t_avg": 0.0},
    }
    return merge(merge(DEFAULTS, base), over)


def lab_eel_config(**over) -> dict:
    """G1 at 16 cells per L in a periodic 4 L x 2 L lab box, t_end = 0.4 s, dt <= 0.01 s,
    fields every 0.1 s, points every 0.05 s, a checkpoint every 0.15 s; ``over`` merged on top."""
    base = {
        "domain": {"lower": [0.0, 0.0], "upper": [4.0, 2.0], "bc": ["periodic", "periodic"]},
        "resolution": 16.0,
        "fluid": {"rho": 1.0, "mu": 0.785 / 5609.0, "U_inf": [0.0, 0.0]},
        "fringe": {"enabled": False},
        "body": {"type": "eel", "centre": [2.2, 1.0], "gait": "G1"},
        "time": {"t_end": 0.4, "dt_max": 0.01},
        "output": {"field_interval": 0.1, "points_interval": 0.05, "checkpoint_interval": 0.15},
        "analysis": {"t_avg": 0.0},
    }
    return merge(merge(DEFAULTS, base), over)


def amr_eel_config(**over) -> dict:
    """G0 on a three-level adaptive grid (ratios 2, 2, finest 32 cells per L, |omega| > 0.5, 1)
    in the periodic 8 L x 4 L box, t_end = 0.05 s; ``over`` (nested or dotted keys) on top."""
    cfg = merge(DEFAULTS, {"dim": 2, "case": "amr-test",
                           "domain": {"lower": [0.0, 0.0], "upper": [8.0, 4.0],
                                      "bc": ["periodic", "periodic"]},
                           "resolution": 32.0,
                           "fluid": {"rho": 1.0, "mu": 0.785 / 5609.0, "U_inf": [0.0, 0.0]},
                           "fringe": {"enabled": False},
                           "body": {"type": "eel", "centre": [5.0, 2.0], "gait": "G0"},
                           "time": {"t_end": 0.05, "dt_max": 0.01},
                           "amr": {"levels": 3, "ratios": [2, 2],
                                   "vorticity_thresholds": [0.5, 1.0]}})
    return apply_overrides(cfg, over)


def velocity_field(level, u) -> FaceField:
    """The owned-layout arrays ``u`` as a ghost-filled velocity FaceField on ``level``."""
    f = FaceField(level, G, VelocityBC(level.domain))
    f.scatter(u)
    return f


def padded(level, u) -> list[np.ndarray]:
    """The padded, ghost-filled arrays of a one-patch level's velocity ``u``."""
    return velocity_field(level, u).patch(0)


def advect(level, u, scheme, **kw) -> list[np.ndarray]:
    """The advection terms of ``u`` on a one-patch level, in the owned layout."""
    out = [np.empty(level.face_shape(d)) for d in range(level.dim)]
    return advection_term(padded(level, u), scheme, level.dx, out=out, **kw)


def advance(s, u, p, dt, force=None, pressure=True):
    """One step of the solver ``s`` from the owned-layout velocity ``u`` and pressure ``p``
    (None: keep the solver's); returns the new velocity and pressure (None when
    ``pressure=False`` on a periodic domain, as the solver leaves it in Fourier space)."""
    s.set_velocity(u)
    if p is not None:
        s.set_pressure(p)
    s.advance(dt, force=force, pressure=pressure)
    lazy = not pressure and s.level.all_periodic
    return s.velocity_arrays(), (None if lazy else s.pressure)


def project(s, u):
    """The solver's projection of the owned-layout velocity ``u``: ``(P u, phi)``."""
    s.set_velocity(u)
    phi = s.project()
    return s.velocity_arrays(), phi


def stable_dt(s, u):
    """The solver's stable step for the owned-layout velocity ``u``."""
    s.set_velocity(u)
    return s.stable_dt()


def plain_field(level, u) -> FaceField:
    """The owned-layout arrays ``u`` as a FaceField without physical boundary rules (ghosts
    beyond walls stay zero, boundary faces keep their values): the space ``J`` and ``S`` act
    on."""
    f = FaceField(level, G)
    f.scatter(u)
    return f


def check_whole_domain_refinement(dom, fine, velocity, steps: int = 4, dt: float = 0.004,
                                  **uniform_kw) -> None:
    """Test 1 of the adaptive grid on ``dom``: a level 1 covering it (four patches, ratio 2;
    ``fine`` its Domain) under level 0 gives the uniform solver's velocity (to 1e-10 of the
    largest speed) and pressure (1e-9 of its largest value) step after step, and a composite
    divergence <= 1e-10 of the largest speed per fine cell.  ``velocity(d, x)`` the initial
    field (projected first); ``uniform_kw`` passed to the uniform INSSolver."""
    from ib_solver.fluid.composite_ns import CompositeINSSolver
    from ib_solver.fluid.navier_stokes import INSSolver
    from ib_solver.mesh import Box, Hierarchy, Level

    dim = dom.dim
    full = Box((0,) * dim, tuple(2 * m - 1 for m in dom.n))
    h = Hierarchy(dom, [Level(dom), Level(dom, full.split((2, 2) + (1,) * (dim - 2)),
                                          ratio=2, number=1)])
    C = CompositeINSSolver(h, 1.0, 0.01, tol=1e-13)
    C.set_velocity(velocity)
    C.project()
    U = INSSolver(Level(fine), 1.0, 0.01, **uniform_kw)
    U.set_velocity([C.velocities[1][d].gather() for d in range(dim)])
    scale = max(C.speeds())
    for _ in range(steps):
        C.advance(dt)
        U.advance(dt)
        du = max(float(np.abs(C.velocities[1][d].gather() - U.velocity[d].gather()).max())
                 for d in range(dim))
        dp = float(np.abs(C.pressures[1].gather() - U.pressure).max())
        assert du <= 1e-10 * scale, du
        assert dp <= 1e-9 * float(np.abs(U.pressure).max()), dp
    assert C.max_divergence() <= 1e-10 * scale * fine.n[0]
