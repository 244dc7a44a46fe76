"""Reference frames for a prescribed backbone deformation.

Three frames, each a rigid motion of the head-anchored backbone of
:mod:`kinematics.backbone` (so shapes, curvature and self-distances agree):

``"head"``
    Head at the origin, head tangent along +x at every instant (the frame in
    which Eq. 55 is integrated). The body lies along +x and swims towards −x.
``"com"``
    The head frame translated so that the (mass-weighted) centre of mass is at
    the origin; positions minus the COM, velocities minus the COM velocity.
    The orientation is the head frame's (head tangent along +x).
``"momentum-free"``
    The rigid translation *and* rotation removed: the centre of mass is at the
    origin and the deformation carries zero net linear and angular momentum,
    as in the constraint immersed-body method with a prescribed deformation.
    With ``q = r - r_com`` and point masses ``m_i`` the rigid rotation rate is
    ``ω = Σ m q × q_t / Σ m |q|²``; velocities become
    ``Rot(-ψ)(q_t - ω e_z × q)`` and positions ``Rot(-ψ) q``, with
    ``dψ/dt = ω`` and ``θ → θ - ψ``, ``θ_t → θ_t - ω``.

    *Our choice* for the free constant of ψ: the mass-weighted mean tangent
    angle, averaged over the time samples of the state, is zero (the body's
    mean heading is +x, the head towards −x). For one instant, its mean
    tangent angle is zero. ψ(t) up to that constant comes from ``psi=`` (as
    :func:`kinematics.backbone.backbone` integrates it with ``solve_ivp``) or,
    if not given, from cumulative Simpson integration of ω over the state's
    times.

Mass weighting: ``weights`` are point masses (any positive scale); the default
is the quadrature weight of each arclength sample (uniform line density along
s). A body's width profile enters as ``weights = quadrature_weights(s) *
kinematics.body.line_density(s, L, ...)``. The weighted sums are exact
discrete sums, so the momentum-free state has zero linear and angular momentum
to round-off with the same weights.
"""

from __future__ import annotations

import numpy as np

from kinematics.backbone import MidlineState, quadrature_weights
from undulate_shared.validation import ParameterError, require_choice

FRAMES = ("head", "com", "momentum-free")


def _masses(state: MidlineState, weights) -> np.ndarray:
    if weights is None:
        return quadrature_weights(state.s)
    w = np.asarray(weights, dtype=float)
    if w.shape != state.s.shape:
        raise ParameterError(f"weights must have shape {state.s.shape}, got {w.shape}")
    if np.any(w < 0) or not np.any(w > 0):
        raise ParameterError("weights must be non-negative and not all zero")
    return w


def centre_of_mass(state: MidlineState, weights=None):
    """COM position and velocity, each ``(..., 2)`` (m, m/s)."""
    m = _masses(state, weights)
    M = m.sum()
    pos = np.stack([(state.x * m).sum(-1), (state.y * m).sum(-1)], -1) / M
    vel = np.stack([(state.x_t * m).sum(-1), (state.y_t * m).sum(-1)], -1) / M
    return pos, vel


def momenta(state: MidlineState, weights=None):
    """Linear momentum ``(..., 2)`` and angular momentum about the origin ``(...)``.

    Units: mass units of ``weights`` times m/s (and times m for the angular one).
    """
    m = _masses(state, weights)
    P = np.stack([(state.x_t * m).sum(-1), (state.y_t * m).sum(-1)], -1)
    H = (m * (state.x * state.y_t - state.y * state.x_t)).sum(-1)
    return P, H


def rotation_rate(state: MidlineState, weights=None) -> np.ndarray:
    """Rigid rotation rate ω (rad/s) about the COM, shape ``(n_t,)``."""
    m = _masses(state, weights)
    (cx, cy), (cu, cv) = (np.moveaxis(a, -1, 0) for a in centre_of_mass(state, weights))
    qx = np.atleast_2d(state.x - np.asarray(cx)[..., None])
    qy = np.atleast_2d(state.y - np.asarray(cy)[..., None])
    qu = np.atleast_2d(state.x_t - np.asarray(cu)[..., None])
    qv = np.atleast_2d(state.y_t - np.asarray(cv)[..., None])
    H = (m * (qx * qv - qy * qu)).sum(-1)
    inertia = (m * (qx * qx + qy * qy)).sum(-1)
    return H / inertia


def to_frame(state: MidlineState, frame: str, weights=None, psi=None) -> MidlineState:
    """Express a head-frame state in another frame.

    Parameters
    ----------
    state : head-frame :class:`MidlineState`, arrays ``(n_s,)`` or ``(n_t, n_s)``.
    frame : ``"head"``, ``"com"`` or ``"momentum-free"``.
    weights : ``(n_s,)`` point masses (default: uniform line density).
    psi : ``(n_t,)`` rigid rotation angle (rad) up to a constant, for
        ``"momentum-free"`` (default: integrated from the state's samples).

    Returns
    -------
    MidlineState in ``frame`` (same shapes).
    """
    require_choice("frame", frame, FRAMES)
    if state.frame != "head":
        raise ParameterError(f"to_frame expects a head-frame state, got frame={state.frame!r}")
    if frame == "head":
        return state
    m = _masses(state, weights)
    pos, vel = centre_of_mass(state, m)
    qx = state.x - pos[..., 0, None]
    qy = state.y - pos[..., 1, None]
    qu = state.x_t - vel[..., 0, None]
    qv = state.y_t - vel[..., 1, None]
    if frame == "com":
        return state.with_fields(x=qx, y=qy, x_t=qu, y_t=qv, frame="com")

    series = np.ndim(state.t) > 0
    qx2, qy2, qu2, qv2 = (np.atleast_2d(a) for a in (qx, qy, qu, qv))
    th2, tht2 = np.atleast_2d(state.theta), np.atleast_2d(state.theta_t)
    inertia = (m * (qx2 * qx2 + qy2 * qy2)).sum(-1)
    omega = (m * (qx2 * qv2 - qy2 * qu2)).sum(-1) / inertia
    tt = np.atleast_1d(state.t)
    if psi is None:
        if tt.size >= 3:
            from scipy.integrate import cumulative_simpson

            psi = cumulative_simpson(omega, x=tt, initial=0.0)
        elif tt.size == 2:
            psi = np.array([0.0, 0.5 * (omega[0] + omega[1]) * (tt[1] - tt[0])])
        else:
            psi = np.zeros(1)
    psi = np.atleast_1d(np.asarray(psi, dtype=float))
    if psi.shape != omega.shape:
        raise ParameterError(f"psi must have shape {omega.shape}, got {psi.shape}")
    # Our heading convention: zero mean (over samples) of the mass-weighted tangent angle.
    heading = (m * th2).sum(-1) / m.sum()
    psi = psi + np.mean(heading - psi)
    c, sn = np.cos(psi)[:, None], np.sin(psi)[:, None]
    uu = qu2 + omega[:, None] * qy2
    vv = qv2 - omega[:, None] * qx2
    out = {
        "x": c * qx2 + sn * qy2,
        "y": -sn * qx2 + c * qy2,
        "x_t": c * uu + sn * vv,
        "y_t": -sn * uu + c * vv,
        "theta": th2 - psi[:, None],
        "theta_t": tht2 - omega[:, None],
    }
    if not series:
        out = {k: v[0] for k, v in out.items()}
    return state.with_fields(frame="momentum-free", **out)


def remove_rigid_motion(X: np.ndarray, V: np.ndarray, masses=None) -> np.ndarray:
    """Velocities of a 2D point cloud with its rigid translation and rotation removed.

    Parameters
    ----------
    X, V : (n_pts, 2) positions (m) and velocities (m/s).
    masses : (n_pts,) point masses (default: equal).

    Returns
    -------
    (n_pts, 2) velocities with zero total linear and angular momentum.
    """
    X = np.asarray(X, dtype=float)
    V = np.asarray(V, dtype=float)
    if X.ndim != 2 or X.shape[1] != 2 or V.shape != X.shape:
        raise ParameterError("X and V must both have shape (n_pts, 2)")
    m = np.ones(len(X)) if masses is None else np.asarray(masses, dtype=float)
    M = m.sum()
    q = X - (m[:, None] * X).sum(0) / M
    u = V - (m[:, None] * V).sum(0) / M
    omega = (m * (q[:, 0] * u[:, 1] - q[:, 1] * u[:, 0])).sum() / (m * (q * q).sum(1)).sum()
    return u - omega * np.stack([-q[:, 1], q[:, 0]], 1)
