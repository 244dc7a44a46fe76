"""3D wake measures against a Gaussian-core vortex ring (impulse pi Gamma (R^2 + a^2/2))."""

import numpy as np
import pytest

from comparison import wake3d
from undulate_shared.validation import ParameterError


def ring(axes, centre, R, a, gamma):
    """Vorticity of a ring in the plane z = centre[2], axis +z, Gaussian core (1/s)."""
    X, Y, Z = np.meshgrid(*axes, indexing="ij")
    x, y, z = X - centre[0], Y - centre[1], Z - centre[2]
    r = np.hypot(x, y)
    d2 = (r - R) ** 2 + z ** 2
    w = gamma / (np.pi * a * a) * np.exp(-d2 / (a * a))
    th = np.arctan2(y, x)
    return np.stack([-np.sin(th) * w, np.cos(th) * w, np.zeros_like(w)], axis=-1)


def lattice(h, lo, hi):
    return [np.arange(l + h / 2, u, h) for l, u in zip(lo, hi, strict=True)]


def test_ring_impulse_and_enstrophy():
    R, a, gamma, h = 0.4, 0.06, 1.3, 0.015
    axes = lattice(h, (-0.7, -0.7, -0.35), (0.7, 0.7, 0.35))
    om = ring(axes, (0.03, -0.02, 0.01), R, a, gamma)
    peak = gamma / (np.pi * a * a)
    st = wake3d.structures(om, axes, threshold=1e-4 * peak)
    assert len(st) == 1
    exact = np.pi * gamma * (R * R + a * a / 2)
    Ix, Iy, Iz = st[0]["impulse"]
    assert Iz == pytest.approx(exact, rel=2e-3)
    assert abs(Ix) < 1e-6 * exact and abs(Iy) < 1e-6 * exact
    # enstrophy of the ring: 1/2 * 2 pi R * int w^2 dA = pi R gamma^2 / (2 pi a^2) (a << R)
    z_exact = np.pi * R * gamma ** 2 / (2 * np.pi * a * a)
    assert wake3d.enstrophy(om, h) == pytest.approx(z_exact, rel=2e-2)


def test_two_rings_counted_and_summed():
    R, a, gamma, h = 0.2, 0.04, 1.0, 0.02
    axes = lattice(h, (-1.0, -0.4, -0.4), (1.0, 0.4, 0.4))
    om = ring(axes, (-0.5, 0, 0), R, a, gamma) + ring(axes, (0.5, 0, 0), R, a, -2 * gamma)
    lev = 1e-3 * gamma / (np.pi * a * a)   # cores cut at 2.6 a: 0.1 % of each ring lost
    m = wake3d.wake_measures_3d(om, axes, threshold=lev)
    assert m["n_structures"] == 2
    one = np.pi * gamma * (R * R + a * a / 2)
    assert m["impulse_z"] == pytest.approx(-one, rel=1e-2)   # +1 and -2 rings
    assert m["impulse_max"] == pytest.approx(2 * one, rel=1e-2)
    # excluding the points near one ring's centre removes it
    pts = np.array([[0.5 + R * np.cos(t), R * np.sin(t), 0.0] for t in np.linspace(0, 6.3, 64)])
    m2 = wake3d.wake_measures_3d(om, axes, lev, points=pts,
                                 exclusion=0.2)
    assert m2["n_structures"] == 1
    assert m2["impulse_z"] == pytest.approx(one, rel=1e-2)
    assert m2["enstrophy_wake"] < m2["enstrophy"]


def test_bad_input_named():
    axes = lattice(0.1, (0, 0, 0), (1, 1, 1))
    with pytest.raises(ParameterError, match="omega"):
        wake3d.structures(np.zeros((10, 10, 10)), axes, 1.0)
    with pytest.raises(ParameterError, match="threshold"):
        wake3d.structures(np.zeros((10, 10, 10, 3)), axes, 0.0)
