"""Periodic swimming state of the PM chain by shooting (issue 30).

The nonlinear penalty-method chain (Eqs. 1-10, Taylor or Lighthill drag) driven by a
T-periodic preferred curvature (``T = 1/f``; the actuation without its smooth start) is
invariant under the rigid motions of the plane (drag, springs and muscle moments depend
only on relative positions and on angles relative to the links).  Its steady gait is
therefore a *relative* periodic orbit: after one period the state returns to itself up to
a rigid motion ``g = (d, dtheta)`` of the plane,

    y(t0 + T) = g . y(t0),   g . (r_i, phi_i, v_i, omega_i)
                             = (R(dtheta) r_i + d, phi_i + dtheta, R(dtheta) v_i, omega_i)

(in the gauge frame below, ``d`` is the COM displacement per period and ``dtheta`` the
rotation of the mean heading per period).

Rotation must be allowed, not only translation (measured with the marching code,
``sweeps.settle``, Table 1 body, N = 40, B = 2.5 cm): at f = 10 Hz the mean heading at the
period starts is constant (0.03101 rad, changes < 1e-5 rad per period) but the chain swims
at 4.2 deg to the x axis (a lateral drift ``dY/dX = -0.073`` set by the start-up
transient); at f = 40 Hz the heading turns by +0.012 rad every period after 38 periods
(the swimmer starts to circle), which is why the per-period x-speed of the 40-period
march never settles there.  Marched on to 300 periods, the 40 Hz chain ends on a circling
gait, 0.0643 rad per period and U/(L f) = |d| f / U_w = 0.02533 (0.02523 extrapolated
geometrically) -- the orbit this solver finds (0.06444 rad, 0.025217, leading multiplier
0.965: stable but slow, the march's approach ratio per period was 0.964).

Co-moving (gauge-reduced) description (ours): the reduction ``G`` moves the COM to the
origin and rotates by minus the mass-weighted mean link angle ``Theta = sum_i w_i phi_i``
(``w = m / sum m``).  Its image is the linear subspace
``S = {sum w x = 0, sum w y = 0, sum w phi = 0}`` of dimension 6N - 3.  The shooting
residual is ``F(z) = G(P(z)) - z`` for ``z`` in ``S``, where ``P`` is the one-period map
(``solve_ivp``, Radau, :class:`~reduced_model.simulate.ChainODE` right-hand side and its
analytic Jacobian).  The three gauge directions (two translations, one rotation; neutral
directions of the monodromy, multiplier 1) are thereby removed: Newton works in an
orthonormal basis ``Q`` of ``S`` and the Newton matrix ``Q^T DG M Q - I`` is nonsingular
for an isolated (hyperbolic) relative periodic orbit.

Newton matrix (our choice): the monodromy ``M = dP/dy0`` is integrated from the
variational equations ``dPhi/dt = J(t, y(t)) Phi`` with the analytic Jacobian ``J`` (the
base state at the step midpoints from the Radau dense output), by the exponential
midpoint rule ``Phi <- expm(dt J(t + dt/2)) Phi`` on ``var_steps`` equal steps per period
(default 40, refined by doubling when a fresh matrix contracts poorly, see
:class:`PeriodicSettings`): the exponential propagates the stiff
drag modes and the weakly damped penalty-spring oscillations (about 400 Hz for Table 1,
K = 5000 N/m) exactly for a frozen Jacobian, so few steps suffice.  Measured (N = 40,
Taylor): at 10 Hz the leading |multipliers| 0.655, 0.576, 0.533 with 80 steps against
0.6534, 0.5742, 0.5326 from Radau IIA on the integrator's own 913 steps; at 2 Hz,
E = 10^4.2 Pa, 0.7707 against 0.7728 from a fourth-order Magnus integrator on 640
steps.  Radau IIA on 80 equal steps damps the spring modes (|mu|max 0.31 at 10 Hz,
wrong); fourth-order Magnus on 80 steps gave a spurious multiplier 1.19 for a 10-link
Lighthill chain at 4 Hz (0.9566 with 320 steps and with the midpoint rule).
With the compiled one-period map (:mod:`reduced_model._radau`) one monodromy (40
exponentials of the 6N x 6N Jacobian) costs 5-20 periods of marching, so the iteration
marches first (Picard, ``z <- G(P(z))``) while that contracts fast and reuses one chord
matrix as long as it contracts; a Newton-Krylov iteration with finite-difference
directional derivatives costs one period per Krylov vector, and at 10 Hz 50 multipliers
exceed 0.3 (the weakly damped penalty-spring modes), which GMRES would have to resolve,
so it promised no saving and no multipliers.  Because the
Taylor drag has a ``sqrt|v_perp|`` term whose derivative is unbounded where ``v_perp``
changes sign, the variational integration is only approximate; the iteration is a
*chord* Newton: the monodromy is reused while the residual drops by at least
``contraction`` per step and recomputed otherwise, with step halving when a step
increases the residual.  The convergence test is on the true residual of the accurate
map ``P``, so an approximate Jacobian can slow the iteration, never falsify its result.

Floquet multipliers: the eigenvalues of ``A = Q^T DG(P(z)) M Q`` at the converged
orbit, i.e. of the monodromy restricted to the non-gauge directions (6N - 3 of them); the
gait is linearly stable when the largest modulus is below 1.  ``DG`` (the Jacobian of the
algebraic reduction) is taken by central differences.

Relative residual: ``|F(z)|_s / |z|_s`` with the scaled norm of the integrator's absolute
tolerances, per link ``(L, L, 1, L f, L f, 2 pi f)``.

Speed: ``U_over_Uw`` is the forward speed along the swimming direction,
``|d| f / U_w`` (positive head-first, i.e. ``d`` against the body axis), the chord of
one period when the swimmer circles.  :meth:`PeriodicResult.U_over_Uw_x` gives the
x-component that :meth:`ChainResult.U_over_Uw <reduced_model.simulate.ChainResult.U_over_Uw>`
and :func:`~reduced_model.sweeps.settle` measure in a lab frame where the chain's mean
heading at the start of the period is ``heading``: the two differ by the cosine of the
swimming direction's angle to the x axis (0.26 % at 10 Hz from rest).
"""

from __future__ import annotations

import dataclasses
import time
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from scipy.integrate import solve_ivp
from scipy.linalg import expm, null_space

from kinematics.validation import ParameterError, require_int, require_positive

from .params import ChainParams
from .simulate import (
    ChainODE,
    SimulationError,
    _atol,
    compiled_tables,
    integrate_compiled,
    simulate,
)

__all__ = ["NewtonMatrix", "PeriodicResult", "PeriodicSettings", "gauge_reduce", "periodic_orbit",
           "steady_actuation"]

@dataclass(frozen=True)
class PeriodicSettings:
    """Settings of :func:`periodic_orbit`.

    Attributes
    ----------
    warmup_periods : periods marched from rest (with the smooth start) for the first
        guess (>= 1).
    tol : convergence: relative periodicity residual ``|F|_s / |z|_s`` below ``tol``
        (in (0, 0.1)); it must sit above the integration noise of ``P`` (about ``rtol``).
    maxiter : most Newton iterations (>= 1).
    rtol : relative tolerance of the Radau integration of ``P`` (in (0, 0.1)); the
        default 1e-6 is the sweeps' own: at 2, 10 and 40 Hz it gives the U/(L f) of
        rtol 1e-7 to 1e-6 relative, residuals down to ~5e-6, in 0.6-0.7x the time.
    contraction : the chord monodromy is recomputed when the residual drops by less than
        this factor in one step (in (0, 1)).
    var_steps : fewest equal steps per period of the variational integration (>= 4).
        Measured (Table 1, N = 40, exponential midpoint rule): 20 steps reproduce the
        leading |multipliers| of 80 steps within 3 % at 1, 2 (E = 10^4.2 Pa) and 10 Hz;
        but at 2 Hz, E = 10^7 Pa, 24 and 32 steps gave spurious leading multipliers
        (1.124, 0.927; 40 steps 0.730, 96 steps 0.736) and at E = 10^5 Pa 24 steps a
        first Newton step that increased the residual; 40 steps converged there with one
        monodromy.  At 40 Hz (multipliers up to 0.965, a nearly singular ``A - I``) 20
        steps gave a spurious 1.007 and no convergence -- hence the refinement below.
    max_var_steps : most variational steps: a monodromy computed at the previous iterate
        that contracted the residual by less than ``refine_contraction`` (while the
        residual is above 10 x ``tol``) is recomputed with twice the steps, up to this
        many (>= ``var_steps``).
    refine_contraction : see ``max_var_steps`` (in (0, 1)); a fresh matrix contracting by
        between ``contraction`` and this is kept for the next step.
    max_phase : most phase (rad, > 0) of the fastest penalty-spring oscillation,
        ``omega_s = sqrt(2 K / min m)``, per variational step (sets the steps at low f).
        The exponential of the frozen Jacobian propagates that oscillation exactly, so the
        bound is loose: at 1 Hz (omega_s = 2.5e3 rad/s) 10 steps (250 rad each) gave the
        multipliers of 40 steps within 1 %.
    max_stall : stop (not converged) after this many iterations without the residual
        dropping below 0.9 x its best (>= 1).
    max_backtracks : halvings of a Newton step that increased the residual (>= 0).
    floquet : recompute the monodromy at the converged orbit for the Floquet multipliers
        (otherwise those of the last Newton matrix, one iterate earlier, flagged
        ``floquet_exact=False``).
    escape_periods : an orbit found unstable (largest |multiplier| above
        ``1 + unstable_margin``) is not the state a march reaches; the solve is then
        repeated once from ``escape_periods`` periods marched from rest (0: not
        repeated), with twice the variational steps (at most ``max_var_steps``) and twice
        the patience (``maxiter``, ``max_stall``).  Measured at 40 Hz (Table 1, N = 40): Newton from 6
        or 40 periods lands on the straight-swimming orbit (|mu|max 1.016, U/(L f) =
        0.0512, unstable); from 120 periods it finds the stable circling gait (0.02522,
        0.0644 rad per period) that the 300-period march ends on; from 80 it stalls.
    unstable_margin : tolerance of the stability test above (> 0); a multiplier above it
        is first confirmed with a monodromy of twice the variational steps.
    picard_residual, picard_ratio, max_picard : before the first monodromy the iteration
        marches (the Picard iteration ``z <- G(P(z))``, one period each) while the
        residual is above ``picard_residual`` and drops by at least ``picard_ratio`` per
        period, at most ``max_picard`` periods: a period costs 1/5-1/10 of a monodromy, so
        marching is the cheaper way down to the Newton basin while it contracts fast
        (``max_picard=0``: Newton from the warm-up).
    floquet_reuse_residual : with ``floquet``, the multipliers of the last chord matrix are
        reported instead of recomputing the monodromy when that matrix was computed at an
        iterate whose relative residual was at most this (the base state then differs
        from the orbit by about that much, far less than the variational discretisation
        error of the multipliers, a few per cent); flagged ``floquet_exact=False`` with
        ``floquet_residual``.  0: always recompute.
    conditioning_reference : the distance to the orbit is about ``residual / (1 -
        |mu|max)``, so once a chord matrix is known ``tol`` and ``rtol`` are multiplied by
        ``min(1, max(1 - |mu|max, 0.01) / conditioning_reference)`` (0: never).  Measured
        at 60 Hz (|mu|max 0.9725): with the plain ``tol`` = 3e-5 the orbit's U/(L f) was
        0.030327, 1.7e-4 above a 400-period march from rest (0.0303217, changing < 1e-6
        over its last 200 periods).
    """

    warmup_periods: int = 6
    tol: float = 3e-5
    maxiter: int = 12
    rtol: float = 1e-6
    contraction: float = 0.5
    refine_contraction: float = 0.8
    var_steps: int = 40
    max_var_steps: int = 160
    max_phase: float = 300.0
    max_stall: int = 3
    max_backtracks: int = 4
    floquet: bool = True
    escape_periods: int = 120
    unstable_margin: float = 1e-3
    picard_residual: float = 2e-3
    picard_ratio: float = 0.8
    max_picard: int = 40
    floquet_reuse_residual: float = 2e-3
    conditioning_reference: float = 0.3

    def __post_init__(self) -> None:
        require_int("warmup_periods", self.warmup_periods, 1, None)
        require_int("maxiter", self.maxiter, 1, None)
        require_int("var_steps", self.var_steps, 4, None)
        require_int("max_var_steps", self.max_var_steps, self.var_steps, None)
        require_int("max_backtracks", self.max_backtracks, 0, None)
        require_int("max_stall", self.max_stall, 1, None)
        require_positive("max_phase", self.max_phase)
        require_int("escape_periods", self.escape_periods, 0, None)
        require_positive("unstable_margin", self.unstable_margin)
        require_int("max_picard", self.max_picard, 0, None)
        if not 0.0 <= self.conditioning_reference < 1.0:
            raise ParameterError("conditioning_reference must be in [0, 1), got "
                                 f"{self.conditioning_reference!r}")
        for name in ("picard_residual", "picard_ratio"):
            require_positive(name, getattr(self, name))
        if not 0.0 <= self.floquet_reuse_residual < 0.1:
            raise ParameterError("floquet_reuse_residual must be in [0, 0.1), got "
                                 f"{self.floquet_reuse_residual!r}")
        for name in ("tol", "rtol"):
            v = require_positive(name, getattr(self, name))
            if v >= 0.1:
                raise ParameterError(f"{name} must be in (0, 0.1), got {v!r}")
        for name in ("contraction", "refine_contraction"):
            c = require_positive(name, getattr(self, name))
            if c >= 1:
                raise ParameterError(f"{name} must be in (0, 1), got {c!r}")


@dataclass
class NewtonMatrix:
    """A chord Newton matrix of :func:`periodic_orbit`, reusable at a neighbouring point.

    ``A``: the monodromy restricted to the gauge-free subspace ((6N-3) x (6N-3)),
    ``inverse``: ``(A - I)^-1``, ``var_steps``: the variational steps it was computed with.
    """

    A: np.ndarray
    inverse: np.ndarray
    var_steps: int


@dataclass
class PeriodicResult:
    """A relative periodic orbit of the PM chain (or a failed attempt).

    Attributes
    ----------
    converged : the relative residual met ``settings.tol``.
    residual : final relative periodicity residual.
    iterations : Newton iterations done; ``n_monodromy`` : monodromies integrated;
    n_periods : one-period maps integrated (backtracking included), ``warmup_periods`` the
        periods marched for the first guess.
    wall_s : wall time of the whole solve (s), warm-up included.
    state0 : (N, 6) gauged state at phase 0 (COM at the origin, mean heading 0).
    displacement : (2,) COM displacement over one period in the gauge frame (m).
    rotation : rotation of the mean heading over one period (rad).
    U_over_Uw : forward speed ``|d| f / U_w`` along the swimming direction, head-first
        positive.
    multipliers : (6N - 3,) Floquet multipliers, by decreasing modulus.
    floquet_exact : the multipliers are those of the converged orbit.
    history : relative residual after each iteration (the first entry: the warm-up).
    params, actuation : what was solved (the actuation without its smooth start).
    newton : the last chord matrix (at the converged orbit if ``floquet_exact``), to start
        a neighbouring point with (:func:`periodic_orbit`'s ``newton``).
    var_steps : variational steps per period of the last monodromy.
    escaped : the first orbit found was unstable and this one was solved again from a
        longer march (``settings.escape_periods``); the counts include both solves.
    warm_started : started from a neighbouring sweep point's orbit (``sweeps.settle``).
    picard_periods : periods marched (Picard iterations) before the first monodromy, or
        after a chord iteration that stalled within 30 x ``tol`` of convergence on a
        contracting gait (|mu|max < 0.95) (counted in ``n_periods``).
    floquet_residual : relative residual of the iterate at which the multipliers' monodromy
        was computed (0 for the converged orbit's, ``floquet_exact``).
    tol_used, rtol_used : the residual tolerance and the one-period map's rtol at the end
        (tightened for slowly contracting gaits, ``conditioning_reference``).
    """

    converged: bool
    residual: float
    iterations: int
    n_monodromy: int
    n_periods: int
    warmup_periods: int
    wall_s: float
    state0: np.ndarray
    displacement: np.ndarray
    rotation: float
    U_over_Uw: float
    multipliers: np.ndarray
    floquet_exact: bool
    params: ChainParams
    actuation: Any
    history: list[float] = field(default_factory=list)
    newton: NewtonMatrix | None = None
    var_steps: int = 0
    escaped: bool = False
    warm_started: bool = False
    picard_periods: int = 0
    floquet_residual: float = float("nan")
    tol_used: float = float("nan")
    rtol_used: float = float("nan")

    @property
    def periods_equivalent(self) -> float:
        """Periods integrated by the solve (warm-up + one-period maps; the monodromies not
        counted)."""
        return float(self.warmup_periods + self.n_periods)

    @property
    def max_multiplier(self) -> float:
        """Largest |Floquet multiplier| (< 1: linearly stable gait); NaN if none."""
        return float(np.abs(self.multipliers[0])) if self.multipliers.size else float("nan")

    @property
    def stable(self) -> bool:
        """Linearly stable (largest |multiplier| <= 1 + 1e-3); False without multipliers."""
        return bool(self.multipliers.size) and self.max_multiplier <= 1.0 + 1e-3

    def U_over_Uw_x(self, heading: float) -> float:
        """-x component of the per-period COM displacement times f / U_w, for a lab frame
        in which the chain's mean heading at the start of the period is ``heading`` (rad):
        the quantity :meth:`ChainResult.U_over_Uw` measures."""
        c, s = np.cos(heading), np.sin(heading)
        dx = c * self.displacement[0] - s * self.displacement[1]
        return float(-dx * self.params.f / self.params.U_w)

    def summary(self) -> dict[str, Any]:
        """Scalars for logs and tables."""
        return {"converged": bool(self.converged), "residual": float(self.residual),
                "iterations": int(self.iterations), "n_monodromy": int(self.n_monodromy),
                "n_periods": int(self.n_periods), "warmup_periods": int(self.warmup_periods),
                "wall_s": float(self.wall_s), "U_over_Uw": float(self.U_over_Uw),
                "rotation_rad": float(self.rotation),
                "max_multiplier": self.max_multiplier,
                "floquet_exact": bool(self.floquet_exact), "var_steps": int(self.var_steps),
                "stable": self.stable, "escaped": bool(self.escaped),
                "warm_started": bool(self.warm_started),
                "picard_periods": int(self.picard_periods),
                "floquet_residual": float(self.floquet_residual),
                "tol_used": float(self.tol_used), "rtol_used": float(self.rtol_used)}


def steady_actuation(actuation):
    """The actuation without its smooth start (periodic in time with period 1/f)."""
    if not hasattr(actuation, "kappa"):
        raise ParameterError("actuation must provide kappa(params, t)")
    if dataclasses.is_dataclass(actuation) and hasattr(actuation, "ramp"):
        return dataclasses.replace(actuation, ramp=False)
    return actuation  # no smooth start (NoActuation, or a periodic actuation of the caller)


def gauge_reduce(y: np.ndarray, w: np.ndarray) -> tuple[np.ndarray, float, float, float]:
    """Move a (..., 6N) state to the gauge frame: COM at 0, mean heading 0.

    Returns ``(z, X, Y, Theta)``: the reduced state and the COM and mean heading removed.
    ``z = g^{-1} y`` with ``g`` the rigid motion (rotation by Theta, then translation by
    (X, Y)).
    """
    y = np.asarray(y, float)
    s = y.reshape(y.shape[:-1] + (-1, 6))
    X = s[..., 0] @ w
    Y = s[..., 1] @ w
    th = s[..., 2] @ w
    c, sn = np.cos(th)[..., None], np.sin(th)[..., None]
    dx, dy = s[..., 0] - X[..., None], s[..., 1] - Y[..., None]
    z = np.empty_like(s)
    z[..., 0] = c * dx + sn * dy
    z[..., 1] = -sn * dx + c * dy
    z[..., 2] = s[..., 2] - th[..., None]
    z[..., 3] = c * s[..., 3] + sn * s[..., 4]
    z[..., 4] = -sn * s[..., 3] + c * s[..., 4]
    z[..., 5] = s[..., 5]
    return z.reshape(y.shape), X, Y, th


@dataclass
class _Period:
    y_end: np.ndarray
    mids: np.ndarray | None


class _Shooter:
    """One-period map, its monodromy and the gauge reduction for one chain."""

    def __init__(self, params: ChainParams, actuation, rtol: float, var_steps: int,
                 max_phase: float):
        self.params = params
        # variational steps: at least var_steps, and at most max_phase rad of the fastest
        # penalty-spring oscillation, omega_s = sqrt(2 K / min m), per step
        omega_s = float(np.sqrt(2.0 * params.K / np.min(params.m)))
        self.var_steps = max(var_steps, int(np.ceil(omega_s / params.f / max_phase)))
        self.ode = ChainODE(params, "pm", actuation)
        self.tables = compiled_tables(params, "pm", actuation)
        self.T = 1.0 / params.f
        self.rtol = rtol
        self.atol = _atol(params, rtol)
        self.scale = self.atol / rtol  # per-component scale of the residual norm
        self.w = params.m / params.m.sum()
        n6 = 6 * params.N
        C = np.zeros((3, n6))
        for k in range(3):
            C[k, k::6] = self.w
        self.Q = null_space(C)  # (6N, 6N - 3) orthonormal basis of S

    def norm(self, v: np.ndarray) -> float:
        return float(np.sqrt(np.mean((v / self.scale) ** 2)))

    def period(self, z0: np.ndarray, dense: bool = False) -> _Period:
        """One-period map from ``z0``: the end state and, if ``dense``, the states at the
        midpoints of the variational steps (compiled Radau IIA when the actuation allows
        it, SciPy's otherwise)."""
        if dense:
            ts = np.linspace(0.0, self.T, self.var_steps + 1)
            te = np.sort(np.concatenate([ts, 0.5 * (ts[1:] + ts[:-1])]))
        else:
            te = np.array([0.0, self.T])
        if self.tables is not None:
            ys, _ = integrate_compiled(self.tables, te, z0, self.rtol, self.atol)
            y_end = ys[-1]
            mids = ys[1:-1:2] if dense else None
        else:
            sol = solve_ivp(self.ode.rhs, (0.0, self.T), z0, method="Radau", jac=self.ode.jac,
                            rtol=self.rtol, atol=self.atol, t_eval=te)
            if sol.status != 0 or sol.y.shape[1] != te.size:
                raise SimulationError(f"one-period map failed: {sol.message}")
            y_end = sol.y[:, -1]
            mids = sol.y[:, 1:-1:2].T if dense else None
        if not np.all(np.isfinite(y_end)):
            raise SimulationError("one-period map: non-finite state")
        return _Period(y_end, mids)

    def monodromy(self, per: _Period) -> np.ndarray:
        """dP/dy0 from the variational equations ``dPhi/dt = J(t, y(t)) Phi``.

        Exponential midpoint rule on ``var_steps`` equal steps:
        ``Phi_{n+1} = expm(dt J(t_n + dt/2)) Phi_n`` (second order; exact for a frozen
        Jacobian, so the stiff drag and penalty-spring modes need not be resolved), with
        the analytic Jacobian at the base state at the step midpoints.
        """
        n6 = per.y_end.size
        phi = np.eye(n6)
        dt = self.T / self.var_steps
        for k in range(self.var_steps):
            tm = (k + 0.5) * dt
            phi = expm(dt * self.ode.jac(tm, per.mids[k]).toarray()) @ phi
        if not np.all(np.isfinite(phi)):
            raise SimulationError("non-finite monodromy")
        return phi

    def reduce_jacobian(self, y1: np.ndarray) -> np.ndarray:
        """DG(y1) by central differences (6N x 6N)."""
        n6 = y1.size
        eps = 1e-7 * self.scale
        E = np.diag(eps)
        zp = gauge_reduce(y1[None, :] + E, self.w)[0]
        zm = gauge_reduce(y1[None, :] - E, self.w)[0]
        return ((zp - zm) / (2 * eps[:, None])).T.reshape(n6, n6)


def periodic_orbit(params: ChainParams, actuation, settings: PeriodicSettings | None = None,
                   initial: np.ndarray | None = None, newton: NewtonMatrix | None = None
                   ) -> PeriodicResult:
    """Relative periodic orbit of the PM chain by shooting with a chord Newton iteration.

    Parameters
    ----------
    params : the body and fluid (Taylor or Lighthill drag; no external flow).
    actuation : the preferred curvature (``kappa(params, t)``; its smooth start is used in
        the warm-up march only, the orbit is solved for :func:`steady_actuation`).
    settings : :class:`PeriodicSettings` (defaults if ``None``).
    initial : optional (N, 6) first guess at phase 0 (a whole number of periods into a
        run, or the :attr:`PeriodicResult.state0` of a neighbouring sweep point); default:
        ``settings.warmup_periods`` marched from rest.
    newton : optional chord matrix to start with (:attr:`PeriodicResult.newton` of a
        neighbouring sweep point, same N); replaced by a fresh monodromy as soon as it
        contracts the residual by less than ``settings.contraction``.

    Returns
    -------
    PeriodicResult; ``converged=False`` when the residual did not meet ``settings.tol``
    within ``settings.maxiter`` iterations, stalled for ``settings.max_stall`` iterations,
    or the map failed -- never raised, the caller
    decides (``sweeps.settle`` falls back to marching).
    """
    if not isinstance(params, ChainParams):
        raise ParameterError(f"params must be a ChainParams, got {type(params).__name__}")
    st = PeriodicSettings() if settings is None else settings
    if not isinstance(st, PeriodicSettings):
        raise ParameterError("settings must be a PeriodicSettings or None")
    pr = _solve(params, actuation, st, initial, newton)
    if (pr.converged and pr.multipliers.size and st.escape_periods > 0
            and pr.max_multiplier > 1.0 + st.unstable_margin):
        run = simulate(params, model="pm", actuation=actuation, periods=st.escape_periods,
                       samples_per_period=4, rtol=min(1e-6, 100 * st.rtol))
        careful = dataclasses.replace(st, var_steps=min(2 * st.var_steps, st.max_var_steps),
                                      maxiter=2 * st.maxiter, max_stall=2 * st.max_stall)
        pr2 = _solve(params, actuation, careful, run.state(-1), None)
        pr2.escaped = True
        pr2.wall_s += pr.wall_s
        pr2.iterations += pr.iterations
        pr2.n_monodromy += pr.n_monodromy
        pr2.n_periods += pr.n_periods + pr.warmup_periods
        pr2.warmup_periods = st.escape_periods
        pr2.history = pr.history + pr2.history
        return pr2
    return pr


def _solve(params, actuation, st, initial, newton) -> PeriodicResult:
    """One chord Newton solve (:func:`periodic_orbit` without the stability retry)."""
    wall = time.perf_counter()
    steady = steady_actuation(actuation)
    if initial is None:
        run = simulate(params, model="pm", actuation=actuation, periods=st.warmup_periods,
                       samples_per_period=4, rtol=min(1e-6, 100 * st.rtol))
        y = run.state(-1).reshape(-1)
    else:
        y = np.asarray(initial, float)
        if y.shape != (params.N, 6):
            raise ParameterError(f"initial must have shape ({params.N}, 6), got {y.shape}")
        y = y.reshape(-1)
    n_red = 6 * params.N - 3
    if newton is not None and (not isinstance(newton, NewtonMatrix)
                               or newton.inverse.shape != (n_red, n_red)):
        newton = None
    var_steps = st.var_steps
    sh = _Shooter(params, steady, st.rtol, var_steps, st.max_phase)
    Q = sh.Q
    z = gauge_reduce(y, sh.w)[0]
    history: list[float] = []
    n_mono = 0
    A = newton.A if newton is not None else None
    newton_inv = newton.inverse if newton is not None else None
    fresh = False  # the chord matrix was computed at the previous iterate
    it = 0
    res = float("inf")
    converged = False
    failed = False
    d = np.zeros(2)
    rot = 0.0
    per = None
    z_prev = step = None
    n_back = 0
    n_periods = 0
    best, stall = float("inf"), 0
    n_picard = 0
    res_A = float("nan")  # residual of the iterate the chord matrix was computed at
    tol = st.tol

    def condition(A_):
        """Tighten the tolerance (and P's rtol) for a slowly contracting gait: the distance
        to the orbit is about residual / (1 - |mu|max)."""
        nonlocal tol
        mu_ = float(np.max(np.abs(np.linalg.eigvals(A_))))
        fac = min(1.0, max(1.0 - mu_, 0.01) / st.conditioning_reference)
        tol = st.tol * fac
        rtol_new = max(st.rtol * fac, 1e-9)
        if rtol_new != sh.rtol:
            sh.rtol = rtol_new
            sh.atol = _atol(params, rtol_new)

    def newton_matrix(per_):
        M = sh.monodromy(per_)
        A_ = Q.T @ sh.reduce_jacobian(per_.y_end) @ M @ Q
        return A_, np.linalg.inv(A_ - np.eye(A_.shape[0]))

    while True:
        try:
            n_periods += 1
            per = sh.period(z, dense=True)
            z1, X, Y, th = gauge_reduce(per.y_end, sh.w)
            F = z1 - z
            res_new = sh.norm(F) / max(sh.norm(z), 1e-300)
        except SimulationError:
            res_new = float("inf")
        if not np.isfinite(res_new) or (step is not None and res_new > res
                                         and n_back < st.max_backtracks):
            if step is None or n_back >= st.max_backtracks:  # the map itself failed
                failed = True
                break
            # backtracking: halve the last Newton step (one more period each)
            step = 0.5 * step
            z = z_prev + step
            n_back += 1
            continue
        n_back = 0
        d, rot = np.array([X, Y]), float(th)
        if res_new <= tol:
            res = res_new
            history.append(res)
            converged = True
            break
        if (A is None and n_picard < st.max_picard and res_new > st.picard_residual
                and res_new <= st.picard_ratio * res):
            # march on (Picard): cheaper than a monodromy while it contracts fast
            n_picard += 1
            res = res_new
            history.append(res)
            z = z1
            continue
        if res_new < 0.9 * best:
            best, stall = res_new, 0
        elif it > 0:
            stall += 1
        if it >= st.maxiter or stall >= st.max_stall:
            res = res_new
            history.append(res)
            # a chord iteration stalled just above the tolerance (the Taylor drag's
            # sqrt|v_perp| makes the linearisation inexact): finish by marching when the
            # gait is contracting, the residual falling by |mu|max per period
            mu = float(np.max(np.abs(np.linalg.eigvals(A)))) if A is not None else 1.0
            if mu < 0.95 and res < 30.0 * tol:
                k_max = int(np.ceil(np.log(tol / res) / np.log(mu))) + 3
                try:
                    for _ in range(min(k_max, 30)):
                        n_periods += 1
                        n_picard += 1
                        z = z1
                        per = sh.period(z, dense=True)
                        z1, X, Y, th = gauge_reduce(per.y_end, sh.w)
                        res = sh.norm(z1 - z) / max(sh.norm(z), 1e-300)
                        history.append(res)
                        d, rot = np.array([X, Y]), float(th)
                        if res <= tol:
                            converged = True
                            break
                except SimulationError:
                    failed = True
            break
        poor = res_new > st.contraction * res and res_new > 3.0 * tol
        # a fresh matrix (from the previous iterate) that contracted very poorly, far above
        # the tolerance (where the noise of P does not limit the contraction): the
        # variational steps are too coarse; one that contracted moderately is kept (a
        # chord step costs one period, a monodromy 5-20)
        refine = (fresh and res_new > st.refine_contraction * res and res_new > 10.0 * tol
                  and sh.var_steps < st.max_var_steps)
        if A is None or (poor and not fresh) or refine:
            if refine:
                sh.var_steps = min(2 * sh.var_steps, st.max_var_steps)
                per = sh.period(z, dense=True)
                n_periods += 1
            try:
                A, newton_inv = newton_matrix(per)
            except (SimulationError, np.linalg.LinAlgError):
                failed = True
                res = res_new
                history.append(res)
                break
            n_mono += 1
            fresh = True
            res_A = res_new
            if st.conditioning_reference > 0:
                condition(A)
        else:
            fresh = False
        res = res_new
        history.append(res)
        z_prev = z
        step = Q @ (newton_inv @ (-(Q.T @ F)))
        z = z + step
        it += 1
    floquet_exact = False

    def exact_monodromy(per_):
        """The Newton matrix (and so the multipliers) at the orbit itself, if it can be made."""
        nonlocal A, newton_inv, floquet_exact, n_mono, res_A
        try:
            A, newton_inv = newton_matrix(per_)
        except (SimulationError, np.linalg.LinAlgError):
            return
        floquet_exact = True
        n_mono += 1
        res_A = 0.0

    if (converged and st.floquet and per is not None
            and (A is None or not res_A <= st.floquet_reuse_residual)):
        exact_monodromy(per)
    if converged and per is not None and A is not None and st.unstable_margin > 0:
        # confirm an apparent instability with twice the variational steps
        if np.max(np.abs(np.linalg.eigvals(A))) > 1.0 + st.unstable_margin \
                and sh.var_steps < st.max_var_steps:
            sh.var_steps = min(2 * sh.var_steps, st.max_var_steps)
            per = sh.period(z, dense=True)
            n_periods += 1
            exact_monodromy(per)
    mult = np.linalg.eigvals(A) if A is not None else np.zeros(0, complex)
    mult = mult[np.argsort(-np.abs(mult))]
    # head-first sign: displacement against the body axis (the body axis points head -> tail
    # along +x at zero mean heading)
    sign = 1.0 if d[0] <= 0 else -1.0
    U = sign * float(np.hypot(*d)) * params.f / params.U_w
    nm = (NewtonMatrix(A=A, inverse=newton_inv, var_steps=sh.var_steps)
          if A is not None and newton_inv is not None else None)
    return PeriodicResult(
        converged=bool(converged and not failed), residual=float(res), iterations=it,
        n_monodromy=n_mono, n_periods=n_periods,
        warmup_periods=st.warmup_periods if initial is None else 0,
        wall_s=time.perf_counter() - wall,
        state0=z.reshape(params.N, 6), displacement=d, rotation=rot, U_over_Uw=U,
        multipliers=mult, floquet_exact=floquet_exact, params=params, actuation=steady,
        history=history, newton=nm, var_steps=sh.var_steps, picard_periods=n_picard,
        floquet_residual=float(res_A), tol_used=float(tol), rtol_used=float(sh.rtol))
