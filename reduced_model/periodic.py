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
so it promised no saving and no multipliers (for the stiff chains below the variational
monodromy fails and an Arnoldi iteration on joint-closed perturbations, which leave the
spring modes out, replaces it).  Because the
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

Where the variational monodromy fails (issue 30, measured): the chain of
:mod:`comparison.reduced` (K = 1e5 N/m, EJ = 10 N m^2, Taylor drag, tail links floored at
radius 0.004 L: 3e-5 kg at N = 40, ``omega_s`` = 8.2e4 rad/s, so ``max_phase`` asks for
274 steps).  Gait G0, N = 10, at its orbit: the exponential midpoint rule gives leading
|multipliers| 14.2, 7.42, 0.909, 34.9, 58.1, 0.909, 7.20, 15.5, 34.8, 1.82, 4.14, 4.97 with
20, 40, 60, 80, 100, 120, 140, 160, 200, 240, 320, 640 steps; 7.33 at 1000, 0.9208 at 4000
and only at 16000 steps (``omega_s dt`` = 2.6 rad) 0.9282, 0.9091, 0.517 -- the accurate
map's 0.9287, 0.9092, 0.519 (central differences of ``G o P``, all 57 columns, rtol 1e-8,
steps 1e-4 and 1e-5 agreeing to 1e-5; and a march from the orbit perturbed, 0.928 per
period).  N = 40: 2.487 with 274 steps (0.9067, 0.849 next), the accurate map 0.9219,
0.9065, 0.508.  Not the cause: the Taylor drag's ``sqrt|v_perp|`` (its unbounded
cross-derivative ``dD_T/dv_perp`` removed from the Jacobian: 14.5, 7.59, 0.905, 35.7 at
20-80 steps; the same chain with Lighthill's linear drag: 8.46, 39.5, 13.4, 17.5, 4.78 at
40-320 steps), nor the exponential (every step's ``expm(dt J)`` has spectral radius below
1.001; the Jacobian agrees with differences of the right-hand side to 1e-8).  The cause is
the frozen Jacobian with hundreds of cycles of the weakly damped tail spring oscillations
per step: the slow change of ``J`` within a step (the links' rotation turns the spring
directions) pumps those modes at every step boundary, a step-size resonance of
exponential integrators; averaging ``J`` over each step (4 or 16 Gauss points) removes most
of the spurious values (not 0.9646 at 120 steps) but still misses the 0.9287 mode.  The
eigenvector of the spurious multiplier sits on the tail link's velocity; the map repeats
only ~2 % of it after a period (:meth:`_Shooter.pair_residual` ~1).

Floquet multipliers and Newton matrices from the accurate map (``floquet_method``;
Arnoldi, after Saad, *Numerical methods for large eigenvalue problems*, 2011, and, for
the Newton step on the leading invariant subspace with the plain iteration on the rest,
the recursive projection method of Shroff & Keller, SIAM J. Numer. Anal. 30, 1993): an
Arnoldi iteration on ``x -> Q^T D(G o P)(z) C Q x``, the directional derivative by central
differences of two one-period maps at ``fd_rtol`` (1e-7) with the step
``fd_step |z|_s`` (1e-5): measured (G0 of the comparison, N = 40) a product's relative
error 8e-4 against rtol 1e-9 with the step 1e-6 (1.6e-4 with the step 1e-4, 1.3e-2
with 1e-6: noise ~ rtol / step), the leading three multipliers within 1e-4 of those
of rtol 1e-8, step 1e-6 (:class:`PeriodicSettings`).  ``C``
(:meth:`_Shooter.close_joints`) projects a perturbation onto those that keep the joints
closed (the angles and angular velocities and the COM motion kept, the link positions and
velocities following from the joints): a perturbation that stretches the springs excites
the tail's spring oscillation (~1.2e4 rad/s, decaying by ~0.25 per period at N = 40),
which the integrator then follows for the whole period (35000 steps per period instead of
1200 at N = 40, rtol 1e-7); with ``C`` and the smooth random start of
:meth:`_Shooter.smooth_start` a product costs about two periods of marching.  Its nonzero
eigenvalues are those of ``C A C``: the multipliers of the joint-closed (swimming) modes;
the penalty-spring modes -- an artefact of the penalty method -- are left out (at N = 10
the full spectrum of the accurate map has nothing else above 0.03; at rest with
Lighthill drag they decay by 0.988 per period against the swimming modes' 0.977).  The
leading Ritz pair is then tested with the full map (``floquet_check``); above
``krylov_check`` (weakly damped spring modes, e.g. Table 1 at 10 Hz: 0.95) the iteration is
repeated without ``C`` (Table 1 at 10 Hz: 0.6539 against the variational 0.6527, 24
vectors, 78 periods).  The iteration stops when the Ritz values above
``krylov_min_modulus`` have Ritz residuals below ``krylov_tol`` (1e-6: with 1e-3 it
stopped at 4 vectors for G0, N = 40, with the 0.9065 mode missing); 5-7 vectors for the
comparison's gaits.  The Newton matrix is ``V T V^T W`` on the real Schur vectors of
those Ritz values, so the chord step is Newton's on the leading invariant subspace and the
plain iteration on the rest, which contracts by the next multiplier (< 0.03 at N = 10).
``floquet_method="auto"`` takes these matrices from the start when the spring-phase bound
asks for more than ``max_var_steps`` variational steps (the comparison's chain at N >=
20; a monodromy of 274 exponentials of those Jacobians cost 130 s, 2000 periods of
marching), and otherwise the variational ones, testing every variational multiplier above
``1 + unstable_margin`` with the accurate map (:meth:`_Shooter.pair_residual`, residual
above ``refute_residual``: refuted); when all are refuted the solve goes on with Arnoldi
matrices (``refuted``).  Table 1's sweeps keep the variational path (40 steps suffice).

Accepting an orbit: a start that meets ``tol`` before any Newton matrix (the end of a
settled march) is accepted only after the matrix (needed for the multipliers anyway) has
tightened the tolerance by ``conditioning_reference``: the distance to the orbit is ~
``residual / (1 - |mu|max)``, and otherwise the orbit inherited the march's settling error
(G0, N = 40: U/(L f) 0.011657 at the march's end, 0.011753 on the orbit, the march's
geometric limit 0.011758).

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
from scipy.linalg import expm, null_space, schur

from undulate_shared.validation import (
    ParameterError,
    require_choice,
    require_int,
    require_positive,
    require_range,
)

from .params import ChainParams
from .simulate import (
    ChainODE,
    SimulationError,
    _atol,
    compiled_tables,
    integrate_compiled,
    simulate,
)

__all__ = ["FLOQUET_METHODS", "KrylovFloquet", "NewtonMatrix", "PeriodicResult",
           "PeriodicSettings", "gauge_reduce", "periodic_orbit", "steady_actuation"]

FLOQUET_METHODS = ("auto", "variational", "arnoldi")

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
        over its last 200 periods).  A start that meets ``tol`` before any Newton matrix
        is accepted only after one has been computed and has tightened ``tol``.
    floquet_method : the Newton matrices and the multipliers (module docstring):
        ``"variational"`` (the exponential midpoint monodromy, an apparent instability
        confirmed with twice the steps, as before issue 30), ``"arnoldi"``
        (Arnoldi iteration on the finite-difference one-period map, joint-closed
        perturbations) or ``"auto"`` (Arnoldi's when the ``max_phase`` bound asks for more
        than ``max_var_steps`` variational steps, the variational ones otherwise with every
        multiplier above ``1 + unstable_margin`` tested with the accurate map, and
        Arnoldi's once all are refuted).
    krylov_vectors : most Krylov vectors of one Arnoldi iteration (>= 3; two one-period maps
        each).
    krylov_tol : the iteration stops when the Ritz values of modulus >= ``krylov_min_modulus``
        (and the leading one) have Ritz residuals below this (in (0, 1)).
    krylov_min_modulus : the multipliers that must converge and that the Newton matrix keeps
        (in [0, 1)); the rest is left to the plain iteration.
    fd_rtol, fd_step : rtol of the one-period maps of a finite-difference product and its
        step relative to ``|z|_s`` (both in (0, 0.1)).  Measured (G0 of the comparison,
        N = 40, leading three multipliers against rtol 1e-8, step 1e-6): 1e-7/1e-5 within
        1e-4 (2.9e-4 with 1e-7/1e-4, 5e-4 with 1e-6/1e-4, 4e-3 with 1e-6/1e-5).
    refute_residual : a variational multiplier above 1 whose eigenvector's relative
        residual with the accurate map exceeds this is refuted (> 0; spurious ones: ~1,
        the 40 Hz straight-swimming instability of Table 1, |mu| 1.015: 0.022).
    krylov_check : the Arnoldi iteration is repeated without the joint projection when its
        leading Ritz pair's residual with the full map exceeds this (> 0).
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
    floquet_method: str = "auto"
    krylov_vectors: int = 24
    krylov_tol: float = 1e-6
    krylov_min_modulus: float = 0.1
    fd_rtol: float = 1e-7
    fd_step: float = 1e-5
    refute_residual: float = 0.5
    krylov_check: float = 0.05

    def __post_init__(self) -> None:
        require_choice("floquet_method", self.floquet_method, FLOQUET_METHODS)
        require_int("krylov_vectors", self.krylov_vectors, 3, None)
        require_range("krylov_tol", self.krylov_tol, 0.0, 1.0, lo_open=True, hi_open=True)
        require_range("krylov_min_modulus", self.krylov_min_modulus, 0.0, 1.0, hi_open=True)
        require_range("fd_rtol", self.fd_rtol, 0.0, 0.1, lo_open=True, hi_open=True)
        require_range("fd_step", self.fd_step, 0.0, 0.1, lo_open=True, hi_open=True)
        require_positive("refute_residual", self.refute_residual)
        require_positive("krylov_check", self.krylov_check)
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
class KrylovFloquet:
    """Leading Floquet multipliers from the Arnoldi iteration on the one-period map.

    Attributes
    ----------
    values : (k,) Ritz values of the last Krylov space, by decreasing modulus.
    residuals : (k,) their Ritz residual estimates ``|h_{k+1,k}| |e_k^T s|`` (scaled
        norm of ``A y - theta y`` for a unit Ritz vector ``y``; the finite-difference
        operator's, see :meth:`_Shooter.arnoldi`).
    vectors : Krylov vectors (matrix-vector products, two one-period maps each).
    periods : one-period maps integrated (the products and the check).
    check_residual : a posteriori test of the leading pair ``(theta, y)`` with the full
        map (no joint projection): ``|A y - theta y|_s / (|theta| |y|_s)``.
    kept : Schur vectors (``|theta| >= krylov_min_modulus``) in the Newton matrix.
    projected : the products were taken on joint-closed perturbations
        (:meth:`_Shooter.close_joints`); False: on the full state (the repeat when the
        check failed).
    """

    values: np.ndarray
    residuals: np.ndarray
    vectors: int
    periods: int
    check_residual: float
    kept: int
    projected: bool = True


@dataclass
class NewtonMatrix:
    """A chord Newton matrix of :func:`periodic_orbit`, reusable at a neighbouring point.

    ``A``: the monodromy restricted to the gauge-free subspace ((6N-3) x (6N-3)) --
    the variational one, or (``method="arnoldi"``) its rank-``krylov.kept`` Krylov
    approximation ``V T V^T W`` on the leading invariant subspace (zero on the rest);
    ``inverse``: ``(A - I)^-1``; ``var_steps``: the variational steps it was computed with;
    ``krylov``: the Arnoldi computation (``method="arnoldi"``).
    """

    A: np.ndarray
    inverse: np.ndarray
    var_steps: int
    method: str = "variational"
    krylov: KrylovFloquet | None = None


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
    multipliers : Floquet multipliers by decreasing modulus: all 6N - 3 (variational) or the
        Ritz values of the last Krylov space (Arnoldi, ``floquet_method``).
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
    floquet_method : how ``multipliers`` were obtained: ``"variational"`` (eigenvalues of
        the variational monodromy, all 6N - 3) or ``"arnoldi"`` (the Ritz values of an
        Arnoldi iteration on the finite-difference one-period map, the leading ones only;
        module docstring); ``""`` without multipliers.
    krylov_vectors : Krylov vectors of the reported Arnoldi multipliers (0: variational).
    ritz_residual : largest Ritz residual estimate of the reported Arnoldi multipliers with
        modulus ``>= krylov_min_modulus`` (NaN: variational).
    floquet_check : relative residual ``|A y - mu y| / (|mu| |y|)`` of the leading pair
        with the full one-period map (by central differences): for Arnoldi multipliers the
        leading Ritz pair; NaN when not tested.
    variational_max_multiplier : the largest |multiplier| of a variational monodromy that
        the accurate map refuted (``floquet_method="auto"``; NaN when none was refuted).
    refuted : a variational multiplier above ``1 + unstable_margin`` was refuted (its
        eigenvector's residual with the accurate map above ``refute_residual``) and the
        solve went on with Arnoldi matrices.
    krylov_periods : one-period maps integrated by all finite-difference products of the
        solve (Arnoldi iterations and checks; at ``settings.fd_rtol``).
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
    floquet_method: str = ""
    krylov_vectors: int = 0
    ritz_residual: float = float("nan")
    floquet_check: float = float("nan")
    variational_max_multiplier: float = float("nan")
    refuted: bool = False
    krylov_periods: int = 0

    @property
    def periods_equivalent(self) -> float:
        """Periods integrated by the solve (warm-up + one-period maps + the Arnoldi
        iterations' finite-difference maps; the variational monodromies not counted)."""
        return float(self.warmup_periods + self.n_periods + self.krylov_periods)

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
                "tol_used": float(self.tol_used), "rtol_used": float(self.rtol_used),
                "floquet_method": str(self.floquet_method),
                "krylov_vectors": int(self.krylov_vectors),
                "ritz_residual": float(self.ritz_residual),
                "floquet_check": float(self.floquet_check),
                "variational_max_multiplier": float(self.variational_max_multiplier),
                "refuted": bool(self.refuted), "krylov_periods": int(self.krylov_periods)}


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
        self.phase_steps = int(np.ceil(omega_s / params.f / max_phase))
        self.var_steps = max(var_steps, self.phase_steps)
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
        # Gram matrix of the scaled inner product in the basis Q: x^T W x = |Q x|_s^2
        self.W = self.Q.T @ (self.Q / (self.scale[:, None] ** 2 * n6))
        self.fd_periods = 0  # one-period maps integrated by finite-difference products

    def norm(self, v: np.ndarray) -> float:
        return float(np.sqrt(np.mean((v / self.scale) ** 2)))

    def end_state(self, z0: np.ndarray, rtol: float) -> np.ndarray:
        """The one-period map ``P(z0)`` integrated with relative tolerance ``rtol``."""
        atol = _atol(self.params, rtol)
        if self.tables is not None:
            ys, _ = integrate_compiled(self.tables, np.array([0.0, self.T]), z0, rtol, atol)
            y_end = ys[-1]
        else:
            sol = solve_ivp(self.ode.rhs, (0.0, self.T), z0, method="Radau", jac=self.ode.jac,
                            rtol=rtol, atol=atol)
            if sol.status != 0:
                raise SimulationError(f"one-period map failed: {sol.message}")
            y_end = sol.y[:, -1]
        if not np.all(np.isfinite(y_end)):
            raise SimulationError("one-period map: non-finite state")
        return y_end

    def fd(self, z: np.ndarray, v: np.ndarray, rtol: float, step: float) -> np.ndarray:
        """``D(G o P)(z) v`` by central differences (two one-period maps at ``rtol``).

        ``v`` (6N,) in S; the step is ``h = step |z|_s / |v|_s``.
        """
        nv = self.norm(v)
        if nv == 0.0:
            return np.zeros_like(v)
        h = step * max(self.norm(z), 1.0) / nv
        self.fd_periods += 2
        zp = gauge_reduce(self.end_state(z + h * v, rtol), self.w)[0]
        zm = gauge_reduce(self.end_state(z - h * v, rtol), self.w)[0]
        return (zp - zm) / (2.0 * h)

    def close_joints(self, z: np.ndarray, x: np.ndarray) -> np.ndarray:
        """Projection of a perturbation ``x`` (6N,) in S at the state ``z`` onto the
        perturbations that keep the joints closed to first order.

        Keeps the link angles and angular velocities of ``x`` and its mass-weighted mean
        position and velocity; the link positions and velocities follow from the joints,
        ``d r_{i+1} - d r_i = h/2 (d t_i + d t_{i+1})`` (``t = (cos phi, sin phi)``) and
        its time derivative, so the penalty springs are not stretched (no fast spring
        oscillation is excited).  Linear, idempotent, image in S.
        """
        n, hh = self.params.N, 0.5 * self.params.h
        zs, xs = z.reshape(n, 6), x.reshape(n, 6)
        c, s, om = np.cos(zs[:, 2]), np.sin(zs[:, 2]), zs[:, 5]
        dp, dw = xs[:, 2], xs[:, 5]
        dt = np.stack([-s * dp, c * dp], axis=1)  # d t_i
        dwn = np.stack([-s * dw - om * c * dp, c * dw - om * s * dp], axis=1)  # d(omega_i n_i)
        out = np.zeros((n, 6))
        out[1:, 0:2] = np.cumsum(hh * (dt[1:] + dt[:-1]), axis=0)
        out[1:, 3:5] = np.cumsum(hh * (dwn[1:] + dwn[:-1]), axis=0)
        out[:, 0:2] += self.w @ xs[:, 0:2] - self.w @ out[:, 0:2]
        out[:, 3:5] += self.w @ xs[:, 3:5] - self.w @ out[:, 3:5]
        out[:, 2], out[:, 5] = dp, dw
        return out.reshape(-1)

    def smooth_start(self, z: np.ndarray) -> np.ndarray:
        """A reproducible random start vector (Q coordinates) of the Arnoldi iteration:
        smooth random link angles and angular velocities (the first 8 cosine modes along
        the body, amplitudes falling as 1/(k+1)) and a random COM velocity, joints closed.
        Random link-to-link angles would cost 30x more steps per map (measured, N = 40)."""
        n, p = self.params.N, self.params
        rng = np.random.default_rng(20130611)
        sm = (np.arange(n) + 0.5) / n
        k = np.arange(min(n, 8))
        B = np.cos(np.pi * k[None, :] * sm[:, None]) / (1.0 + k[None, :])
        x = np.zeros((n, 6))
        x[:, 2] = B @ rng.normal(size=k.size)
        x[:, 2] -= self.w @ x[:, 2]
        x[:, 5] = B @ rng.normal(size=k.size) * 2.0 * np.pi * p.f
        x[:, 3:5] = rng.normal(size=2) * p.L * p.f
        return self.Q.T @ self.close_joints(z, x.reshape(-1))

    def wnorm(self, x: np.ndarray) -> float:
        return float(np.sqrt(abs(np.vdot(x, self.W @ x))))

    def pair_residual(self, z: np.ndarray, mu: complex, y: np.ndarray, rtol: float,
                      step: float) -> float:
        """``|A y - mu y|_s / (|mu| |y|_s)`` for an approximate eigenpair ``(mu, y)`` (``y``
        in Q coordinates, complex for a complex ``mu``) of the accurate map's derivative
        ``A`` (central differences, no joint projection; 2 or 4 one-period maps)."""
        Ay = self.Q.T @ self.fd(z, self.Q @ y.real, rtol, step)
        if np.iscomplexobj(y) and np.any(y.imag != 0.0):
            Ay = Ay + 1j * (self.Q.T @ self.fd(z, self.Q @ y.imag, rtol, step))
        return self.wnorm(Ay - mu * y) / max(abs(mu) * self.wnorm(y), 1e-300)

    def arnoldi(self, z: np.ndarray, st: PeriodicSettings, project: bool = True
                ) -> tuple[np.ndarray, np.ndarray, KrylovFloquet]:
        """Leading multipliers and a Krylov Newton matrix at ``z`` (module docstring).

        Arnoldi iteration (modified Gram-Schmidt, twice, in the scaled inner product W) on
        ``x -> Q^T D(G o P)(z) close_joints(Q x)`` with central differences at
        ``st.fd_rtol``, ``st.fd_step``, from :meth:`smooth_start`; stops when the Ritz
        values of modulus ``>= st.krylov_min_modulus`` (and the leading one) have Ritz
        residuals ``<= st.krylov_tol``, at ``st.krylov_vectors`` vectors, or on an
        invariant subspace.  Returns ``A = V T V^T W`` (the ordered real Schur form ``T``
        of the Hessenberg matrix on its Ritz values of modulus ``>= st.krylov_min_modulus``,
        ``V`` their Schur vectors), ``(A - I)^-1`` and the :class:`KrylovFloquet`.

        When the check of the leading pair with the full map exceeds ``st.krylov_check``
        (weakly damped penalty-spring modes that the joint projection leaves out, e.g.
        Table 1 at 10 Hz), the iteration is repeated with ``project=False``: no projection
        and a start vector with a random part in every component (each map then resolves
        the spring oscillations the perturbation excites: ~30x the steps, N = 40).
        """
        Q, n = self.Q, self.Q.shape[1]
        m = min(st.krylov_vectors, n)
        p0 = self.fd_periods
        V = np.zeros((n, m + 1))
        H = np.zeros((m + 1, m))
        v = self.smooth_start(z)
        if not project:
            rng = np.random.default_rng(20130612)
            r = self.Q.T @ (rng.normal(size=self.scale.size) * self.scale)
            v = v / self.wnorm(v) + r / self.wnorm(r)
        proj = (lambda x: self.close_joints(z, x)) if project else (lambda x: x)
        V[:, 0] = v / self.wnorm(v)
        k = 0
        theta = np.zeros(0, complex)
        res = np.zeros(0)
        for j in range(m):
            wv = Q.T @ self.fd(z, proj(Q @ V[:, j]), st.fd_rtol, st.fd_step)
            for _ in range(2):
                cj = V[:, :j + 1].T @ (self.W @ wv)
                H[:j + 1, j] += cj
                wv = wv - V[:, :j + 1] @ cj
            H[j + 1, j] = self.wnorm(wv)
            k = j + 1
            theta, S = np.linalg.eig(H[:k, :k])
            order = np.argsort(-np.abs(theta))
            theta, S = theta[order], S[:, order]
            res = np.abs(H[k, k - 1] * S[-1, :]) / np.linalg.norm(S, axis=0)
            need = np.abs(theta) >= st.krylov_min_modulus
            need[0] = True
            invariant = H[k, k - 1] <= 1e-12 * max(1.0, float(np.abs(H[:k, :k]).max()))
            if invariant or (k >= min(3, n) and np.all(res[need] <= st.krylov_tol)):
                break
            V[:, k] = wv / H[k, k - 1]
        Hk = H[:k, :k]
        lim2 = st.krylov_min_modulus ** 2
        R, U, kept = schur(Hk, output="real", sort=lambda x, y: x * x + y * y >= lim2)
        Vp = V[:, :k] @ U[:, :kept]
        A = Vp @ R[:kept, :kept] @ (Vp.T @ self.W)
        inverse = np.linalg.inv(A - np.eye(n))
        y = V[:, :k] @ S[:, 0]
        check = self.pair_residual(z, theta[0], y, st.fd_rtol, st.fd_step)
        if project and not check <= st.krylov_check:
            A, inverse, info = self.arnoldi(z, st, project=False)
            info.periods = self.fd_periods - p0
            return A, inverse, info
        info = KrylovFloquet(values=theta, residuals=res, vectors=k,
                             periods=self.fd_periods - p0, check_residual=float(check),
                             kept=int(kept), projected=project)
        return A, inverse, info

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
        pr2.krylov_periods += pr.krylov_periods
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
    krylov = newton.krylov if newton is not None else None  # Arnoldi data of the matrix A
    # the chord matrices: variational monodromies, or Arnoldi's (module docstring); "auto"
    # takes Arnoldi's when the spring-phase bound asks for more than max_var_steps steps
    method = st.floquet_method
    if method == "auto":
        method = "arnoldi" if sh.phase_steps > st.max_var_steps else "variational"
    var_refuted = float("nan")  # largest |multiplier| of a refuted variational monodromy
    var_check = float("nan")  # residual of the variational pair tested with the accurate map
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
    z_A = None  # that iterate
    tol = st.tol

    def condition(A_):
        """Tighten the tolerance (and P's rtol) for a slowly contracting gait: the distance
        to the orbit is about residual / (1 - |mu|max)."""
        nonlocal tol
        mu_ = float(np.max(np.abs(np.linalg.eigvals(A_)))) if A_.size else 0.0
        fac = min(1.0, max(1.0 - mu_, 0.01) / st.conditioning_reference)
        tol = st.tol * fac
        rtol_new = max(st.rtol * fac, 1e-9)
        if rtol_new != sh.rtol:
            sh.rtol = rtol_new
            sh.atol = _atol(params, rtol_new)

    def newton_matrix(per_, z_):
        """(A, (A - I)^-1, KrylovFloquet or None) at the iterate ``z_`` (``per_ = P(z_)``).

        With ``floquet_method="auto"`` a variational multiplier above 1 + unstable_margin
        is tested with the accurate map (:meth:`_Shooter.pair_residual`); when every such
        one is refuted, this and every later matrix of the solve are Arnoldi's."""
        nonlocal method, var_refuted, var_check
        if method == "arnoldi":
            return sh.arnoldi(z_, st)
        M = sh.monodromy(per_)
        A_ = Q.T @ sh.reduce_jacobian(per_.y_end) @ M @ Q
        var_check = float("nan")
        if st.floquet_method == "auto":
            lam, Y = np.linalg.eig(A_)
            bad = np.nonzero((np.abs(lam) > 1.0 + st.unstable_margin) & (lam.imag >= 0.0))[0]
            if bad.size:
                r = [sh.pair_residual(z_, lam[i], Y[:, i], st.fd_rtol, st.fd_step) for i in bad]
                var_check = float(max(r))
                if min(r) > st.refute_residual:  # every one refuted
                    var_refuted = float(np.max(np.abs(lam)))
                    method = "arnoldi"
                    return sh.arnoldi(z_, st)
        return A_, np.linalg.inv(A_ - np.eye(A_.shape[0])), None

    def dense():
        return method == "variational"

    while True:
        new_matrix = False
        try:
            n_periods += 1
            per = sh.period(z, dense=dense())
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
        if (res_new <= tol and A is None and st.floquet and st.conditioning_reference > 0):
            # met the tolerance before any matrix (a start close to the orbit, e.g. a
            # settled march): the matrix is needed for the multipliers anyway, and its
            # leading multiplier may tighten the tolerance (the distance to the orbit is
            # ~ residual / (1 - |mu|max), the march's settling error otherwise)
            try:
                A, newton_inv, krylov = newton_matrix(per, z)
            except (SimulationError, np.linalg.LinAlgError):
                failed = True
                res = res_new
                history.append(res)
                break
            n_mono += 1
            fresh, new_matrix = True, True
            res_A, z_A = res_new, z
            condition(A)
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
                        per = sh.period(z, dense=dense())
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
        refine = (fresh and method == "variational" and res_new > st.refine_contraction * res
                  and res_new > 10.0 * tol and sh.var_steps < st.max_var_steps)
        if new_matrix:
            pass  # computed above at this iterate
        elif A is None or (poor and not fresh) or refine:
            if refine:
                sh.var_steps = min(2 * sh.var_steps, st.max_var_steps)
                per = sh.period(z, dense=True)
                n_periods += 1
            try:
                A, newton_inv, krylov = newton_matrix(per, z)
            except (SimulationError, np.linalg.LinAlgError):
                failed = True
                res = res_new
                history.append(res)
                break
            n_mono += 1
            fresh = True
            res_A, z_A = res_new, z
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
    floquet_exact = bool(converged and z_A is not None and z_A is z)
    if floquet_exact:
        res_A = 0.0

    def exact_monodromy(per_):
        """The Newton matrix (and so the multipliers) at the orbit itself, if it can be made."""
        nonlocal A, newton_inv, floquet_exact, n_mono, res_A, krylov
        try:
            A, newton_inv, krylov = newton_matrix(per_, z)
        except (SimulationError, np.linalg.LinAlgError):
            return
        floquet_exact = True
        n_mono += 1
        res_A = 0.0

    if (converged and st.floquet and per is not None and not floquet_exact
            and (A is None or not res_A <= st.floquet_reuse_residual)):
        if dense() and per.mids is None:
            per = sh.period(z, dense=True)
            n_periods += 1
        exact_monodromy(per)
    if (converged and per is not None and A is not None and st.unstable_margin > 0
            and krylov is None and st.floquet_method == "variational"):
        # confirm an apparent instability with twice the variational steps
        if np.max(np.abs(np.linalg.eigvals(A))) > 1.0 + st.unstable_margin \
                and sh.var_steps < st.max_var_steps:
            sh.var_steps = min(2 * sh.var_steps, st.max_var_steps)
            per = sh.period(z, dense=True)
            n_periods += 1
            exact_monodromy(per)
    if krylov is not None:
        mult = np.asarray(krylov.values, complex)
        fl_method = "arnoldi"
    elif A is not None:
        mult = np.linalg.eigvals(A)
        fl_method = "variational"
    else:
        mult, fl_method = np.zeros(0, complex), ""
    mult = mult[np.argsort(-np.abs(mult), kind="stable")]
    if krylov is not None:
        need = np.abs(krylov.values) >= st.krylov_min_modulus
        need[0] = True
        ritz_res = float(np.max(krylov.residuals[need]))
        fl_check = float(krylov.check_residual)
    else:
        ritz_res, fl_check = float("nan"), var_check
    # head-first sign: displacement against the body axis (the body axis points head -> tail
    # along +x at zero mean heading)
    sign = 1.0 if d[0] <= 0 else -1.0
    U = sign * float(np.hypot(*d)) * params.f / params.U_w
    nm = (NewtonMatrix(A=A, inverse=newton_inv, var_steps=sh.var_steps,
                       method="arnoldi" if krylov is not None else "variational",
                       krylov=krylov)
          if A is not None and newton_inv is not None else None)
    return PeriodicResult(
        converged=bool(converged and not failed), residual=float(res), iterations=it,
        n_monodromy=n_mono, n_periods=n_periods,
        warmup_periods=st.warmup_periods if initial is None else 0,
        wall_s=time.perf_counter() - wall,
        state0=z.reshape(params.N, 6), displacement=d, rotation=rot, U_over_Uw=U,
        multipliers=mult, floquet_exact=floquet_exact, params=params, actuation=steady,
        history=history, newton=nm, var_steps=sh.var_steps, picard_periods=n_picard,
        floquet_residual=float(res_A), tol_used=float(tol), rtol_used=float(sh.rtol),
        floquet_method=fl_method, krylov_vectors=krylov.vectors if krylov is not None else 0,
        ritz_residual=ritz_res, floquet_check=fl_check,
        variational_max_multiplier=var_refuted, refuted=bool(np.isfinite(var_refuted)),
        krylov_periods=int(sh.fd_periods))
