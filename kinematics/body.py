"""Eel body profiles and volume-filling Lagrangian lattices.

Profiles (half-width ``w(s)``, half-height ``b(s)``, metres; ``s`` from the head):

* IBAMR's eel (``examples/ConstraintIB/eel2d``/``eel3d``, Bhalla et al. 2013):
  a circular head of radius ``r_h = 0.04 L``, ``w = sqrt(2 r_h s - s²)`` for
  ``s < r_h``, then the linear taper ``w = 0.04 L (1 - s/L)/0.96``; in 3D
  elliptical sections of half-height ``b = 0.08 L sqrt(1 - ((s - 0.51 L)/0.51 L)²)``.
* Kern & Koumoutsakos (2006): the same circular head (``w_h = s_b = 0.04 L``),
  a quadratic mid-body ``w = w_h - (w_h - w_t)((s - s_b)/(s_t - s_b))²`` up to
  ``s_t = 0.95 L`` and a linear tail ``w = w_t (L - s)/(L - s_t)`` with
  ``w_t = 0.01 L``. *Source*: we could not read K&K 2006 itself; these
  constants are those of the Koumoutsakos group's CubismUP codes (whose
  comment marks the quadratic mid-body as the 3D K&K variant). Its half-height
  is taken equal to IBAMR's (K&K's 3D eel, from which IBAMR's was built).

Lattice: body coordinates ``(s, n[, z])`` on a regular lattice of spacing
``h``: sections at ``s_k = (k + 1/2) h`` (k = 0, 1, ... while ``s_k < L``),
normal offsets ``n = j h`` with ``|n| <= w(s_k)`` (2D), and in 3D offsets
``(n, z) = (j h, l h)`` inside the ellipse ``(n/w)² + (z/b)² <= 1``. Each point
carries the position and velocity of its section (rigid cross-sections):
``X = r(s) + n N(s) [+ z e_z]``, ``V = r_t + n N_t`` with the normal
``N = (-sin θ, cos θ)`` and ``N_t = -θ_t (cos θ, sin θ)``. Count times ``h^dim``
approaches the area (2D) or volume (3D) as ``h → 0`` (first order, tested).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from undulate_shared.validation import ParameterError, require_choice, require_int, require_positive

PROFILES = ("ibamr", "kk")


def ibamr_eel_halfwidth(s, L):
    """IBAMR eel half-width ``w(s)`` (m); zero outside ``[0, L]``."""
    L = require_positive("L", L)
    s = np.asarray(s, dtype=float)
    rh = 0.04 * L
    head = np.sqrt(np.clip(2 * rh * s - s * s, 0.0, None))
    taper = 0.04 * L * (1.0 - s / L) / 0.96
    w = np.where(s < rh, head, taper)
    return np.where((s < 0) | (s > L), 0.0, w)


def ibamr_eel_halfheight(s, L):
    """IBAMR (and K&K) 3D eel half-height ``b(s) = 0.08 L sqrt(1 - ((s - 0.51L)/0.51L)²)`` (m)."""
    L = require_positive("L", L)
    s = np.asarray(s, dtype=float)
    a = 0.51 * L
    b = 0.08 * L * np.sqrt(np.clip(1.0 - ((s - a) / a) ** 2, 0.0, None))
    return np.where((s < 0) | (s > L), 0.0, b)


def kk_eel_halfwidth(s, L):
    """Kern & Koumoutsakos (2006) eel half-width (m), see the module docstring."""
    L = require_positive("L", L)
    s = np.asarray(s, dtype=float)
    wh = sb = 0.04 * L
    st, wt = 0.95 * L, 0.01 * L
    head = np.sqrt(np.clip(2 * wh * s - s * s, 0.0, None))
    mid = wh - (wh - wt) * ((s - sb) / (st - sb)) ** 2
    tail = wt * (L - s) / (L - st)
    w = np.where(s < sb, head, np.where(s < st, mid, tail))
    return np.where((s < 0) | (s > L), 0.0, w)


kk_eel_halfheight = ibamr_eel_halfheight


def halfwidth(s, L, profile="ibamr"):
    """Half-width of the named profile (m)."""
    require_choice("profile", profile, PROFILES)
    return ibamr_eel_halfwidth(s, L) if profile == "ibamr" else kk_eel_halfwidth(s, L)


def halfheight(s, L, profile="ibamr"):
    """Half-height of the named profile (m)."""
    require_choice("profile", profile, PROFILES)
    return ibamr_eel_halfheight(s, L)


def line_density(s, L, profile="ibamr", dim=2):
    """Cross-section measure per unit length: ``2 w(s)`` (2D, m) or ``π w b`` (3D, m²)."""
    dim = require_int("dim", dim, 2, 3)
    w = halfwidth(s, L, profile)
    return 2.0 * w if dim == 2 else np.pi * w * halfheight(s, L, profile)


@dataclass(frozen=True)
class BodyLattice:
    """Lagrangian points filling the body, in body coordinates.

    Attributes
    ----------
    s : (n_pts,) arclength of each point's section (m).
    offset : (n_pts, dim-1) normal offset n (and, in 3D, the z offset) (m).
    sections : (n_sec,) the distinct section arclengths (sorted) (m).
    section_index : (n_pts,) index into ``sections`` of each point.
    h : lattice spacing (m).   dim : 2 or 3.   L : body length (m).
    profile : ``"ibamr"`` or ``"kk"``.
    """

    s: np.ndarray
    offset: np.ndarray
    sections: np.ndarray
    section_index: np.ndarray
    h: float
    dim: int
    L: float
    profile: str

    @property
    def volume_element(self) -> float:
        """``h**dim`` (m² in 2D, m³ in 3D)."""
        return self.h**self.dim

    @property
    def n_pts(self) -> int:
        return int(self.s.size)


def lattice(L: float, h: float, dim: int, profile: str = "ibamr") -> BodyLattice:
    """Volume-filling lattice of spacing ``h`` (see the module docstring).

    Parameters
    ----------
    L : body length (m).   h : spacing (m), ``0 < h <= L/4``.
    dim : 2 or 3.   profile : ``"ibamr"`` or ``"kk"``.
    """
    L = require_positive("L", L)
    h = require_positive("h", h)
    if h > L / 4:
        raise ParameterError(f"h must be in (0, L/4 = {L / 4:g}], got {h!r}")
    dim = require_int("dim", dim, 2, 3)
    require_choice("profile", profile, PROFILES)
    n_sec = int(np.floor(L / h - 0.5)) + 1
    sections = (np.arange(n_sec) + 0.5) * h
    sections = sections[sections < L]
    w = halfwidth(sections, L, profile)
    ss, offs, idx = [], [], []
    for k, (sk, wk) in enumerate(zip(sections, w, strict=True)):
        jmax = int(np.floor(wk / h + 1e-12))
        n = np.arange(-jmax, jmax + 1) * h
        if dim == 2:
            o = n[:, None]
        else:
            bk = halfheight(sk, L, profile)
            lmax = int(np.floor(bk / h + 1e-12))
            z = np.arange(-lmax, lmax + 1) * h
            N, Z = np.meshgrid(n, z, indexing="ij")
            N, Z = N.ravel(), Z.ravel()
            inside = (N / max(wk, 1e-300)) ** 2 + (Z / max(bk, 1e-300)) ** 2 <= 1.0 + 1e-12
            if wk == 0 or bk == 0:
                inside = (N == 0) & (Z == 0)
            o = np.stack([N[inside], Z[inside]], 1)
        ss.append(np.full(len(o), sk))
        offs.append(o)
        idx.append(np.full(len(o), k))
    return BodyLattice(np.concatenate(ss), np.concatenate(offs), sections,
                       np.concatenate(idx).astype(np.int64), h, dim, L, profile)


def place(lat: BodyLattice, state):
    """Positions and velocities of the lattice points for one midline state.

    Parameters
    ----------
    lat : :class:`BodyLattice`.
    state : :class:`kinematics.backbone.MidlineState` at one time (arrays
        ``(n_s,)``), in any frame. If ``state.s`` are not the lattice sections,
        fields are linearly interpolated along s (second order; evaluate the
        midline at ``lat.sections`` plus the ends for exact values).

    Returns
    -------
    X, V : (n_pts, dim) positions (m) and velocities (m/s).
    """
    if np.ndim(state.x) != 1:
        raise ParameterError("place expects a state at one time (arrays of shape (n_s,))")
    if state.s.shape == lat.sections.shape and np.allclose(state.s, lat.sections):
        fields = [getattr(state, n) for n in ("x", "y", "theta", "x_t", "y_t", "theta_t")]
    else:
        fields = [np.interp(lat.sections, state.s, getattr(state, n))
                  for n in ("x", "y", "theta", "x_t", "y_t", "theta_t")]
    x, y, th, xt, yt, tht = (f[lat.section_index] for f in fields)
    n = lat.offset[:, 0]
    c, sn = np.cos(th), np.sin(th)
    X = np.stack([x - n * sn, y + n * c], 1)
    V = np.stack([xt - n * tht * c, yt - n * tht * sn], 1)
    if lat.dim == 3:
        X = np.concatenate([X, lat.offset[:, 1:2]], 1)
        V = np.concatenate([V, np.zeros((lat.n_pts, 1))], 1)
    return X, V
