"""Geometric multigrid: manufactured solutions (order asserted) and V-cycle convergence factor."""

import numpy as np
import pytest

from ib_solver.fluid.multigrid import Multigrid
from undulate_shared.validation import ParameterError


def coords(m, centring, n):
    """Unknown positions on [0, 1] for ``n`` intervals."""
    h = 1.0 / n
    return (np.arange(m) + 0.5) * h if centring == "cell" else np.arange(1, n) * h


def manufactured_error(n, dim, centring, kind, alpha):
    """Solve (alpha - L) u = f for u = prod sin(pi x) (dirichlet) / prod cos(pi x) (neumann)."""
    shape = tuple(n if c == "cell" else n - 1 for c in centring)
    X = np.meshgrid(*[coords(shape[a], centring[a], n) for a in range(dim)], indexing="ij")
    fn = np.sin if kind == "dirichlet" else np.cos
    u = np.ones(shape)
    for a in range(dim):
        u = u * fn(np.pi * X[a])
    f = (alpha + dim * np.pi**2) * u
    mg = Multigrid(shape, 1.0 / n, centring, (kind,) * dim, (kind,) * dim, alpha, 1.0, tol=1e-11)
    sol, info = mg.solve(f)
    assert info["cycles"] <= 16
    if kind == "neumann" and alpha == 0.0:
        sol = sol - sol.mean() + u.mean()
    return float(np.max(np.abs(sol - u)))


@pytest.mark.parametrize("dim, centring, kind, alpha", [
    (2, ("cell", "cell"), "dirichlet", 0.0),
    (2, ("cell", "cell"), "neumann", 0.0),
    (2, ("node", "cell"), "dirichlet", 10.0),
    (2, ("node", "node"), "dirichlet", 0.0),
    (3, ("cell", "node", "cell"), "dirichlet", 0.0),
    (3, ("cell", "cell", "cell"), "neumann", 5.0),
])
def test_multigrid_manufactured_second_order(dim, centring, kind, alpha):
    ns = (32, 64) if dim == 2 else (16, 32)
    e = [manufactured_error(n, dim, centring, kind, alpha) for n in ns]
    order = np.log2(e[0] / e[1])
    assert e[1] < 5e-3
    assert abs(order - 2.0) < 0.15, (e, order)


@pytest.mark.parametrize("shape, centring, lo, hi, alpha", [
    ((64, 64), ("cell", "cell"), ("dirichlet",) * 2, ("dirichlet",) * 2, 0.0),
    ((64, 64), ("cell", "cell"), ("neumann",) * 2, ("neumann",) * 2, 0.0),
    ((128, 64), ("cell", "cell"), ("periodic", "neumann"), ("periodic", "neumann"), 0.0),
    ((64, 32), ("cell", "cell"), ("neumann", "neumann"), ("dirichlet", "neumann"), 0.0),
    ((63, 64), ("node", "cell"), ("dirichlet",) * 2, ("dirichlet", "neumann"), 0.0),
    ((64, 64), ("cell", "cell"), ("periodic",) * 2, ("periodic",) * 2, 0.0),
    ((32, 31, 16), ("cell", "node", "cell"), ("periodic", "dirichlet", "neumann"),
     ("periodic", "dirichlet", "neumann"), 0.0),
    ((32, 32, 32), ("cell",) * 3, ("neumann",) * 3, ("neumann",) * 3, 0.0),
    ((64, 64), ("cell", "cell"), ("dirichlet",) * 2, ("dirichlet",) * 2, 4096.0),
    # awkward size: coarsest level 50 x 25 > 1024 unknowns, solved by conjugate gradients
    ((100, 50), ("cell", "cell"), ("neumann",) * 2, ("neumann",) * 2, 0.0),
])
def test_vcycle_convergence_factor(shape, centring, lo, hi, alpha):
    """Residual reduction per V(2,2) cycle from a random guess, geometric mean of cycles 3-12."""
    rng = np.random.default_rng(3)
    h = 1.0 / shape[0]
    mg = Multigrid(shape, h, centring, lo, hi, alpha, 1.0)
    assert mg.n_levels >= (2 if shape == (100, 50) else 4)
    mg.set_problem(rng.standard_normal(shape) if alpha else np.zeros(shape),
                   rng.standard_normal(shape))
    r = [mg.residual_norm()]
    for _ in range(12):
        mg.cycle()
        r.append(mg.residual_norm())
    rho = (r[12] / r[2]) ** (1.0 / 10.0) if r[12] > 1e-13 * r[0] else 0.0
    worst = max(r[k + 1] / r[k] for k in range(2, 12) if r[k] > 1e-12 * r[0])
    assert rho <= 0.2, (rho, r)
    assert worst <= 0.25


def test_multigrid_rejects_bad_setup():
    with pytest.raises(ParameterError, match="centring"):
        Multigrid((8, 8), 0.1, ("cell", "edge"), ("dirichlet",) * 2, ("dirichlet",) * 2)
    with pytest.raises(ParameterError, match="bc_lo"):
        Multigrid((8, 7), 0.1, ("cell", "node"), ("dirichlet", "neumann"), ("dirichlet",) * 2)
    with pytest.raises(ParameterError, match="periodic"):
        Multigrid((8, 8), 0.1, ("cell",) * 2, ("periodic", "neumann"), ("neumann",) * 2)
    with pytest.raises(ParameterError, match="beta"):
        Multigrid((8, 8), 0.1, ("cell",) * 2, ("neumann",) * 2, ("neumann",) * 2, 0.0, 0.0)
    mg = Multigrid((8, 8), 0.1, ("cell",) * 2, ("neumann",) * 2, ("neumann",) * 2)
    with pytest.raises(ParameterError, match="shape"):
        mg.solve(np.zeros((8, 4)))


def test_set_coefficients_matches_fresh_solver():
    rng = np.random.default_rng(5)
    f = rng.standard_normal((32, 31))
    args = ((32, 31), 1.0 / 32, ("cell", "node"), ("neumann", "dirichlet"),
            ("dirichlet", "dirichlet"))
    mg = Multigrid(*args, alpha=1.0, beta=1.0)
    mg.solve(f)
    mg.set_coefficients(250.0, 0.5)
    a, _ = mg.solve(f)
    b, _ = Multigrid(*args, alpha=250.0, beta=0.5).solve(f)
    assert np.max(np.abs(a - b)) < 1e-10 * np.max(np.abs(b))
