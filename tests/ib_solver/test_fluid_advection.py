"""Advection operator: observed order on a smooth field, boundedness of the limited scheme."""

import numpy as np
import pytest

from ib_solver.mesh import uniform_level

from .helpers import advect

L = 2.0 * np.pi


def smooth_errors(n, scheme, dim):
    """N_0 vs the exact (u . grad) u_x for a divergence-free field with a mean flow."""
    g = uniform_level((n,) * dim, (0.0,) * dim, (L,) * dim, ("periodic",) * dim)
    if dim == 2:
        X, Y = g.face_mesh(0)
        X1, Y1 = g.face_mesh(1)
        U = [np.sin(X) * np.cos(Y) + 0.5, -np.cos(X1) * np.sin(Y1) + 0.3]
        u, v = U[0], -np.cos(X) * np.sin(Y) + 0.3
        ex = u * np.cos(X) * np.cos(Y) - v * np.sin(X) * np.sin(Y)
    else:
        # ABC flow (A, B, C) = (1, 0.7, 0.5): (u . grad) u = grad |u|^2 / 2 since curl u = u
        X, Y, Z = g.face_mesh(0)
        U = []
        for d in range(3):
            X, Y, Z = g.face_mesh(d)
            U.append([np.sin(Z) + 0.5 * np.cos(Y), 0.7 * np.sin(X) + np.cos(Z),
                      0.5 * np.sin(Y) + 0.7 * np.cos(X)][d])
        X, Y, Z = g.face_mesh(0)
        u = np.sin(Z) + 0.5 * np.cos(Y)
        v = 0.7 * np.sin(X) + np.cos(Z)
        w = 0.5 * np.sin(Y) + 0.7 * np.cos(X)
        ex = -v * 0.5 * np.sin(Y) + w * np.cos(Z)
    N = advect(g, U, scheme)
    e = N[0] - ex
    return float(np.max(np.abs(e))), float(np.mean(np.abs(e)))


@pytest.mark.parametrize("scheme", ["centered", "upwind3"])
@pytest.mark.parametrize("dim", [2, 3])
def test_smooth_order_two_max_norm(scheme, dim):
    ns = (64, 128) if dim == 2 else (16, 32)
    e = [smooth_errors(n, scheme, dim)[0] for n in ns]
    assert np.log2(e[0] / e[1]) > 1.9, e


def test_koren_orders():
    """TVD limiting clips smooth extrema: first order in max norm, second in L1."""
    e = [smooth_errors(n, "koren", 2) for n in (64, 128)]
    assert np.log2(e[0][0] / e[1][0]) > 0.9
    assert np.log2(e[0][1] / e[1][1]) > 1.85


def pulse_run(scheme, steps=200, cfl=0.4, n=64):
    """Linear advection of a square pulse: u_y = f(x) carried by u_x = 1, forward Euler."""
    g = uniform_level((n, 8), (0.0, 0.0), (1.0, 8.0 / n), ("periodic",) * 2)
    u0 = np.ones(g.face_shape(0))
    X1, _ = g.face_mesh(1)
    q = ((X1 > 0.2) & (X1 < 0.45)).astype(float)
    dt = cfl * g.dx
    for _ in range(steps):
        N = advect(g, [u0, q], scheme)
        q = q - dt * N[1]
    return q


def test_koren_bounded_no_new_extrema():
    q = pulse_run("koren")
    assert q.min() >= -1e-12 and q.max() <= 1.0 + 1e-12
    # the pulse is still there (not smeared flat) and mass is conserved
    assert q.max() > 0.9
    assert q.sum() == pytest.approx(16.0 * 8, rel=1e-12)


def test_unlimited_schemes_overshoot():
    """The same test fails for the unlimited reconstructions (the test can discriminate)."""
    for scheme in ("upwind3", "centered"):
        q = pulse_run(scheme, steps=60)
        assert q.max() > 1.01 or q.min() < -0.01


def _reference_term(U, d, scheme, h):
    """N_d transcribed from the module docstring with NumPy (periodic arrays, np.roll)."""
    dim = len(U)

    def at(a, shift):  # a[P + shift]
        return np.roll(a, [-s for s in shift], axis=tuple(range(dim)))

    def e(j, k=1):
        return [k if i == j else 0 for i in range(dim)]

    N = np.zeros_like(U[d])
    for j in range(dim):
        q = [at(U[d], e(j, k)) for k in (-1, 0, 1, 2)]
        if j == d:
            a = 0.5 * (q[1] + q[2])
        else:
            a = 0.5 * (at(U[j], [x - y for x, y in zip(e(j), e(d), strict=True)]) + at(U[j], e(j)))
        if scheme == "centered":
            face = 0.5 * (q[1] + q[2])
        else:
            pos = a >= 0.0
            c = np.where(pos, q[1], q[2])
            d1 = np.where(pos, q[1] - q[0], q[2] - q[3])
            d2 = np.where(pos, q[2] - q[1], q[1] - q[2])
            if scheme == "upwind3":
                face = c + d1 / 6.0 + d2 / 3.0
            else:  # Koren: c + 0.5 psi(r) d1, psi(r) = max(0, min(2r, (1 + 2r)/3, 2)), r = d2/d1
                with np.errstate(divide="ignore", invalid="ignore"):
                    r = np.where(d1 != 0.0, d2 / d1, 0.0)
                psi = np.maximum(0.0, np.minimum(np.minimum(2.0 * r, (1.0 + 2.0 * r) / 3.0), 2.0))
                face = c + 0.5 * psi * d1
        F = a * face
        N += (F - at(F, e(j, -1))) / h
    return N


@pytest.mark.parametrize("scheme", ["centered", "upwind3", "koren"])
@pytest.mark.parametrize("n", [(12, 8), (6, 5, 4)])
def test_kernels_match_numpy_transcription(scheme, n):
    """The row-wise kernels against an independent NumPy transcription of the formulas, on a
    random field (both signs of every advecting velocity, limiter active and inactive)."""
    dim = len(n)
    g = uniform_level(n, (0.0,) * dim, tuple(0.1 * m for m in n), ("periodic",) * dim)
    rng = np.random.default_rng(7)
    U = [rng.standard_normal(g.face_shape(d)) for d in range(dim)]
    N = advect(g, U, scheme)
    for d in range(dim):
        ref = _reference_term(U, d, scheme, g.dx)
        np.testing.assert_allclose(N[d], ref, rtol=0, atol=1e-12 * np.abs(ref).max())


def test_threaded_build_equals_serial():
    g = uniform_level((16, 12, 8), (0.0,) * 3, (1.6, 1.2, 0.8), ("periodic",) * 3)
    rng = np.random.default_rng(1)
    U = [rng.standard_normal(g.face_shape(d)) for d in range(3)]
    serial = advect(g, U, "koren")
    threaded = advect(g, U, "koren", parallel=True)
    assert all(np.array_equal(a, b) for a, b in zip(serial, threaded, strict=True))
