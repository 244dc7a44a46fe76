"""FFT Poisson/Helmholtz solver against manufactured solutions, with observed order."""

import numpy as np
import pytest

from ib_solver.fluid.poisson_fft import FFTPoisson
from ib_solver.mesh import uniform_level
from undulate_shared.validation import ParameterError

L = 2.0 * np.pi


def manufactured(n, dim, alpha, beta):
    g = uniform_level((n,) * dim, (0.0,) * dim, (L,) * dim, ("periodic",) * dim)
    X = g.cell_mesh()
    q = np.sin(X[0]) * np.cos(2 * X[1])
    k2 = 5.0
    if dim == 3:
        q = q * np.cos(X[2])
        k2 = 6.0
    f = (alpha + beta * k2) * q  # (alpha - beta lap) q exactly
    s = FFTPoisson(g, workers=1)
    sol = s.solve(f, alpha, beta)
    return float(np.max(np.abs(sol - q)))


@pytest.mark.parametrize("dim", [2, 3])
@pytest.mark.parametrize("alpha, beta", [(0.0, 1.0), (10.0, 0.5)])
def test_fft_solver_second_order(dim, alpha, beta):
    ns = (32, 64) if dim == 2 else (32, 64)
    e = [manufactured(n, dim, alpha, beta) for n in ns]
    assert e[1] < 5e-3
    assert abs(np.log2(e[0] / e[1]) - 2.0) < 0.1, e


def test_fft_solver_exact_for_discrete_operator():
    """The residual of the discrete operator is round-off."""
    g = uniform_level((16, 8), (0.0, 0.0), (2.0, 1.0), ("periodic",) * 2)
    rng = np.random.default_rng(0)
    f = rng.standard_normal(g.n)
    q = FFTPoisson(g).solve_poisson(f)
    h = g.dx
    lap = sum(np.roll(q, 1, a) + np.roll(q, -1, a) - 2 * q for a in range(2)) / h**2
    assert np.max(np.abs(lap - (f - f.mean()))) < 1e-10
    assert abs(q.mean()) < 1e-14


def test_fft_rejects_bad_input():
    g = uniform_level((8, 8), (0.0, 0.0), (1.0, 1.0), ("periodic",) * 2)
    s = FFTPoisson(g)
    with pytest.raises(ParameterError, match="alpha"):
        s.solve(np.zeros((8, 8)), -1.0)
    with pytest.raises(ParameterError, match="shape"):
        s.solve(np.zeros((8, 4)))
    with pytest.raises(ParameterError, match="periodic"):
        FFTPoisson(uniform_level((8, 8), (0.0, 0.0), (1.0, 1.0), ("periodic", "wall")))
