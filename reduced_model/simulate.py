"""Time integration of the chain-link swimmer: PM, leading-order and constrained models.

Bhalla, Griffith & Patankar (2013):

* ``model="pm"``: the nonlinear penalty-method chain, Eqs. 1-6, with Taylor's
  drag (Eqs. 7-8, force per unit length times h) or Lighthill's (Eqs. 9-10);
* ``model="leading-order"``: Eqs. 18-20 (small angles; the axial spring
  source term with the 1/2 of Eq. 12, which Eq. 20 as printed drops), with
  the linear Lighthill drag of Eqs. 16-17 (required); with a flow Eqs. 42-44;
* ``model="constrained"``: the same chain with the joints enforced exactly
  (McMillen & Holmes' approach, the paper's reference in Figs. 2-3):
  generalised coordinates = the free end of the head link + all N angles,
  Lagrange's equations, no penalty springs.

Conventions: link 0 is the head; the chain starts straight along +x with its
head end at the origin and at rest (ours); the travelling wave runs toward
+x, so the body swims toward -x and :meth:`ChainResult.U_over_Uw` is
``-mean(u_com) / (L f)`` (positive head-first). Samples are written at
``t_k = k / (f * samples_per_period)``.

Integration (``method="auto"``, the default): the compiled Radau IIA integrator of
:mod:`reduced_model._radau` (the same method as SciPy's ``Radau``, our implementation
with no Python per step: the analytic block-tridiagonal Jacobian, the Newton systems
reduced to the velocities and solved by a banded LU; the constrained model with a
forward-difference dense Jacobian; the external flow of Eqs. 34-37 included) whenever
the actuation allows it (the travelling wave of Eq. 11 with ``exact=False``, a
Fourier-series curvature, the curvature law of Eq. 55 with its tanh start, or no
actuation).  Measured (Table 1, N = 40, rtol 1e-6, benchmarks/bench_reduced_periodic.py):
5-10x faster than SciPy's Radau on the PM chain; U/(L f) agrees with it to ~1e-7-1e-6
relative (tests/reduced_model/test_radau.py).  Otherwise, or with ``method="Radau"``:
SciPy's implicit Radau with the same compiled right-hand side and sparse analytic
Jacobian (CSR, 6x6 blocks), run period by period (progress bar, NaN check); the
constrained model with a finite-difference dense Jacobian (2N + 4 unknowns).
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import scipy.sparse as sp
from scipy.integrate import solve_ivp

from undulate_shared.validation import ParameterError, require_choice, require_int, require_positive

from . import _kernels as kern
from .actuation import TravellingWave
from .flow import ExternalFlow
from .params import ChainParams

MODELS = ("pm", "leading-order", "constrained")


class SimulationError(RuntimeError):
    """The integration failed or produced a non-finite state."""


# --------------------------------------------------------------------------- setup
def drag_coefficients(params: ChainParams) -> tuple[int, np.ndarray, np.ndarray]:
    """Drag law code and per-link coefficients (p0, p1) for the kernels.

    Taylor (Eq. 7 times h): ``p0 = h a rho_f C_N`` (kg/m), ``p1 = h sqrt(8 rho_f a mu)``
    (N s^{1/2} m^{-1/2}). Lighthill (Eqs. 9-10): ``p0 = b_perp``, ``p1 = b_par`` (N s/m),
    the force coefficients of one link; Eq. 9 as printed multiplies by the body
    length L (``lighthill_length="body"``) or, as an option, by h.
    """
    if params.drag == "taylor":
        a = params.a
        p0 = params.h * a * params.rho_f * params.C_N
        p1 = params.h * np.sqrt(8.0 * params.rho_f * a * params.mu)
        return kern.TAYLOR, np.ascontiguousarray(p0, float), np.ascontiguousarray(p1, float)
    bp, bl = params.lighthill_coefficients()
    return kern.LIGHTHILL, np.ascontiguousarray(bp, float), np.ascontiguousarray(bl, float)


def straight_state(params: ChainParams) -> np.ndarray:
    """Straight chain at rest along +x, head end at the origin, shape (N, 6)."""
    s = np.zeros((params.N, 6))
    s[:, 0] = (np.arange(params.N) + 0.5) * params.h
    return s


def bent_state(params: ChainParams, curvature: float | np.ndarray) -> np.ndarray:
    """A chain at rest bent to joint curvatures ``curvature`` ((N-1,) or scalar, 1/m).

    The joints coincide exactly (no spring stretch); head end at the origin.
    Returns shape (N, 6) = (x, y, phi, u, v, omega) per link.
    """
    kap = np.broadcast_to(np.asarray(curvature, float), (params.N - 1,))
    phi = np.concatenate([[0.0], np.cumsum(kap * params.h)])
    q = np.zeros(2 * params.N + 4)
    q[2 : params.N + 2] = phi
    return kern.constrained_links(q, params.h, np.zeros((params.N, 6)))


def _validate(params, model, periods, samples_per_period, rtol, external_flow):
    if not isinstance(params, ChainParams):
        raise ParameterError(f"params must be a ChainParams, got {type(params).__name__}")
    require_choice("model", model, MODELS)
    require_positive("periods", periods)
    require_int("samples_per_period", samples_per_period, 4, None)
    rtol = require_positive("rtol", rtol)
    if rtol >= 0.1:
        raise ParameterError(f"rtol must be in (0, 0.1), got {rtol!r}")
    if model == "leading-order" and params.drag != "lighthill":
        raise ParameterError(
            "model 'leading-order' needs the linear Lighthill drag (Eqs. 16-17): set drag='lighthill'"
        )
    if external_flow is not None:
        if not isinstance(external_flow, ExternalFlow):
            raise ParameterError("external_flow must be an ExternalFlow or None")
        if params.drag != "lighthill":
            raise ParameterError(
                "external_flow needs drag='lighthill' (the flow moment of Eq. 37 uses b_perp)"
            )


# --------------------------------------------------------------------------- results
@dataclass
class ChainResult:
    """Sampled motion of a chain.

    Attributes
    ----------
    t : (n_t,) sample times (s).
    x, y, phi, u, v, omega : (n_t, N) link COM positions (m), angles (rad),
        COM velocities (m/s), angular velocities (rad/s).
    params, model, actuation, external_flow : what was simulated.
    stats : integrator statistics (nfev, njev, nlu, wall_s).
    warnings : the model's range checks that failed, ``(category, message)`` pairs
        (:mod:`reduced_model.validity`; also issued as Python warnings by :func:`simulate`).
    """

    t: np.ndarray
    x: np.ndarray
    y: np.ndarray
    phi: np.ndarray
    u: np.ndarray
    v: np.ndarray
    omega: np.ndarray
    params: ChainParams
    model: str
    actuation: Any
    external_flow: ExternalFlow | None = None
    samples_per_period: int = 100
    stats: dict[str, Any] = field(default_factory=dict)
    warnings: list = field(default_factory=list)

    # ---- centre of mass
    @property
    def _w(self) -> np.ndarray:
        m = self.params.m
        return m / m.sum()

    @property
    def com_x(self) -> np.ndarray:
        """(n_t,) COM x (m)."""
        return self.x @ self._w

    @property
    def com_y(self) -> np.ndarray:
        """(n_t,) COM y (m)."""
        return self.y @ self._w

    @property
    def com_u(self) -> np.ndarray:
        """(n_t,) COM axial velocity (m/s), signed (+x)."""
        return self.u @ self._w

    @property
    def com_v(self) -> np.ndarray:
        """(n_t,) COM transverse velocity (m/s)."""
        return self.v @ self._w

    # ---- steady cycle
    def last_period(self) -> slice:
        """Sample indices of the last full period [t_end - 1/f, t_end] (both ends)."""
        n = self.samples_per_period
        if self.t.size < n + 1:
            raise ValueError("the run is shorter than one period")
        return slice(self.t.size - n - 1, self.t.size)

    def period_mean(self, a: np.ndarray) -> np.ndarray:
        """Mean over the last period of samples ``a`` (n_t, ...) (rectangle rule, periodic)."""
        sl = self.last_period()
        return np.mean(a[sl][:-1], axis=0)

    def steady_speed(self) -> float:
        """Mean COM axial velocity over the last full period (m/s, signed +x).

        Exact for the sampled positions: ``f (x_com(t_end) - x_com(t_end - 1/f))``.
        """
        sl = self.last_period()
        xc = self.com_x[sl]
        return float((xc[-1] - xc[0]) * self.params.f)

    def steady_lateral_speed(self) -> float:
        """Mean COM transverse velocity over the last period (m/s)."""
        sl = self.last_period()
        yc = self.com_y[sl]
        return float((yc[-1] - yc[0]) * self.params.f)

    def U_over_Uw(self) -> float:
        """Steady forward speed over L f, positive head-first (toward -x)."""
        return -self.steady_speed() / self.params.U_w

    def flow_vavg(self) -> np.ndarray:
        """(n_t, N) Eq. 36 flow velocity averaged over each link (zeros without flow)."""
        if self.external_flow is None:
            return np.zeros_like(self.x)
        fl = self.external_flow
        return fl.A_f * fl.sinc_factor(self.params.h) * np.sin(fl.k * self.x - fl.omega * self.t[:, None])

    def alpha(self) -> float:
        """alpha = sum_i <v_i phi_i> / N over the last period (m/s), signed."""
        return float(np.sum(self.period_mean(self.v * self.phi)) / self.params.N)

    def alpha_eq24(self) -> float:
        """Eq. 24 (Eq. 45 with a flow) speed estimate from the run's own v_i, phi_i (m/s, signed +x).

        ``U = sum_i db_i <(v_i - Vavg_i) phi_i> / sum_i b_par,i`` with db = b_perp - b_par,
        which reduces to Eq. 24 for uniform links. Needs the Lighthill drag.
        """
        if self.params.drag != "lighthill":
            raise ParameterError("alpha_eq24 needs drag='lighthill' (Eq. 24 uses b_perp, b_par)")
        bp, bl = self.params.lighthill_coefficients()
        vp = self.period_mean((self.v - self.flow_vavg()) * self.phi)
        return float(np.sum((bp - bl) * vp) / np.sum(bl))

    def state(self, k: int) -> np.ndarray:
        """(N, 6) state of sample k."""
        return np.stack([a[k] for a in (self.x, self.y, self.phi, self.u, self.v, self.omega)], axis=1)


# --------------------------------------------------------------------------- the chain ODE
class ChainODE:
    """Right-hand side and sparse Jacobian of the PM or leading-order chain.

    The state is the interleaved (6N,) vector of :mod:`reduced_model._kernels`.
    """

    def __init__(self, params: ChainParams, model: str = "pm", actuation=None,
                 external_flow: ExternalFlow | None = None):
        self.params = params
        self.model = model
        self.code = kern.PM if model == "pm" else kern.LEADING_ORDER
        self.actuation = TravellingWave() if actuation is None else actuation
        self.flow = external_flow
        self.law, self.p0, self.p1 = drag_coefficients(params)
        n = params.N
        self.n = n
        self.m = np.ascontiguousarray(params.m, float)
        self.I = np.ascontiguousarray(params.I, float)
        self.EJ = np.ascontiguousarray(params.EJ, float)
        self.delta = np.ascontiguousarray(params.delta_arr, float)
        self.zeros = np.zeros(n)
        self._out = np.zeros(6 * n)
        self._jb = np.zeros((n, 6, 3, 6))
        # CSR pattern of the block-tridiagonal Jacobian
        valid = np.ones((n, 6, 3, 6), dtype=bool)
        valid[0, :, 0, :] = False
        valid[n - 1, :, 2, :] = False
        self._mask = valid.reshape(-1)
        rows, cols = [], []
        for i in range(n):
            for r in range(6):
                for d in range(3):
                    j = i + d - 1
                    if 0 <= j < n:
                        for c in range(6):
                            rows.append(6 * i + r)
                            cols.append(6 * j + c)
        rows = np.asarray(rows)
        cols = np.asarray(cols)
        self._indices = cols
        self._indptr = np.concatenate([[0], np.cumsum(np.bincount(rows, minlength=6 * n))])
        self.sparsity = sp.csr_matrix((np.ones(rows.size), cols, self._indptr), shape=(6 * n, 6 * n))
        # the Jacobian is returned in CSC form (what Radau's sparse LU works on, so it is not
        # converted again): _perm maps the CSR-ordered block values to CSC order
        order = sp.csr_matrix((np.arange(1, rows.size + 1, dtype=float), cols, self._indptr),
                              shape=(6 * n, 6 * n)).tocsc()
        order.sort_indices()
        self._perm = (order.data - 1).astype(np.int64)
        self._J = order.copy()
        self._J.data[:] = 0.0

    def flow_terms(self, state, t):
        if self.flow is None:
            z = self.zeros
            return z, z, z, z
        return self.flow.link_terms(state[0::6], t, self.params.h, self.p0)

    def rhs(self, t, state):
        kap = np.ascontiguousarray(self.actuation.kappa(self.params, t), float)
        Va, _, tf, _ = self.flow_terms(state, t)
        return kern.chain_rhs(state, self.code, self.law, self.m, self.I, self.EJ, self.delta,
                              self.params.K, self.params.h, self.p0, self.p1, kap, Va, tf,
                              np.empty(6 * self.n))

    def jac(self, t, state):
        kap = np.ascontiguousarray(self.actuation.kappa(self.params, t), float)
        Va, dV, tf, dtf = self.flow_terms(state, t)
        jb = kern.chain_jac(state, self.code, self.law, self.m, self.I, self.EJ, self.delta,
                            self.params.K, self.params.h, self.p0, self.p1, kap, Va, tf, dV, dtf,
                            self._jb)
        # one CSC matrix whose values are overwritten: Radau replaces its Jacobian by the
        # returned one at every call, so the previous values are never needed again
        self._J.data[:] = jb.reshape(-1)[self._mask][self._perm]
        return self._J


class ConstrainedODE:
    """Right-hand side of the constrained chain in generalised coordinates (2N + 4,)."""

    def __init__(self, params: ChainParams, actuation=None, external_flow=None):
        self.params = params
        self.actuation = TravellingWave() if actuation is None else actuation
        self.flow = external_flow
        self.law, self.p0, self.p1 = drag_coefficients(params)
        self.m = np.ascontiguousarray(params.m, float)
        self.I = np.ascontiguousarray(params.I, float)
        self.EJ = np.ascontiguousarray(params.EJ, float)
        self.delta = np.ascontiguousarray(params.delta_arr, float)
        h = params.h
        if external_flow is None:
            self.fA, self.fk, self.fw, self.fs, self.fm = 0.0, 1.0, 0.0, 1.0, 0.0
        else:
            fl = external_flow
            self.fA, self.fk, self.fw = fl.A_f, fl.k, fl.omega
            self.fs, self.fm = fl.sinc_factor(h), fl.moment_factor(h)

    def rhs(self, t, q):
        kap = np.ascontiguousarray(self.actuation.kappa(self.params, t), float)
        return kern.constrained_rhs(q, self.law, self.m, self.I, self.EJ, self.delta, self.params.h,
                                    self.p0, self.p1, kap, self.fA, self.fk, self.fw, float(t),
                                    self.fs, self.fm, np.empty(q.size))

    @staticmethod
    def q_from_links(params: ChainParams, links: np.ndarray) -> np.ndarray:
        """Generalised state from a (N, 6) link state that satisfies the constraints."""
        n, h = params.N, params.h
        q = np.zeros(2 * n + 4)
        x0, y0, p0, u0, v0, w0 = links[0]
        q[0] = x0 - 0.5 * h * np.cos(p0)
        q[1] = y0 - 0.5 * h * np.sin(p0)
        q[2 : n + 2] = links[:, 2]
        q[n + 2] = u0 + 0.5 * h * w0 * np.sin(p0)
        q[n + 3] = v0 - 0.5 * h * w0 * np.cos(p0)
        q[n + 4 :] = links[:, 5]
        return q

    def links(self, qs: np.ndarray) -> np.ndarray:
        """(n_t, N, 6) link states from (n_t, 2N+4) generalised states."""
        out = np.empty((qs.shape[0], self.params.N, 6))
        for k in range(qs.shape[0]):
            kern.constrained_links(qs[k], self.params.h, out[k])
        return out


# --------------------------------------------------------------------------- compiled path
def compiled_tables(params: ChainParams, model: str, actuation, external_flow=None):
    """Arguments of :func:`reduced_model._radau.radau_run` for a chain, or None.

    None when the compiled integrator cannot run it (an actuation without a Fourier
    representation, :func:`reduced_model._radau.fourier_tables`).
    """
    from . import _radau

    tab = _radau.fourier_tables(actuation, params)
    if tab is None:
        return None
    kc, ks, ramp = tab
    law, p0, p1 = drag_coefficients(params)
    if external_flow is None:
        flow = np.array([0.0, 1.0, 0.0, 1.0, 0.0])
    else:
        fl = external_flow
        flow = np.array([fl.A_f, fl.k, fl.omega, fl.sinc_factor(params.h),
                         fl.moment_factor(params.h)])
    # positions and their velocities (the rows dx/dt = v), for the half-size Newton systems
    if model == "constrained":
        kind, nd = _radau.KIND_CONSTRAINED, params.N + 2
        pos = np.arange(nd)
        vel = pos + nd
        kl = nd - 1
        code = kern.PM
    else:
        kind, kl = _radau.KIND_CHAIN, 5  # 3 unknowns per link, neighbours only
        pos = (6 * np.arange(params.N)[:, None] + np.arange(3)).reshape(-1)
        vel = pos + 3
        code = kern.PM if model == "pm" else kern.LEADING_ORDER
    return (kind, pos.astype(np.int64), vel.astype(np.int64), kl, code, law, np.ascontiguousarray(params.m, float),
            np.ascontiguousarray(params.I, float), np.ascontiguousarray(params.EJ, float),
            np.ascontiguousarray(params.delta_arr, float), float(params.K), float(params.h),
            p0, p1, np.ascontiguousarray(kc, float), np.ascontiguousarray(ks, float),
            float(params.f), int(ramp), flow)


def integrate_compiled(tables, t_eval: np.ndarray, y0: np.ndarray, rtol: float,
                       atol: np.ndarray, max_steps: int = 10_000_000,
                       h_first: float = 0.0) -> tuple[np.ndarray, dict[str, int]]:
    """Samples (n_eval, n) at ``t_eval`` of the compiled Radau IIA integration from ``y0``.

    ``tables`` from :func:`compiled_tables`.  Raises :class:`SimulationError` on failure.
    """
    from . import _radau as R

    kind, pos, vel, kl, code, law, m, I, EJ, dl, K, h, p0, p1, kc, ks, f, ramp, flow = tables
    t_eval = np.ascontiguousarray(t_eval, float)
    y0 = np.ascontiguousarray(y0, float)
    atol = np.ascontiguousarray(np.broadcast_to(atol, y0.shape), float)
    out = np.empty((t_eval.size, y0.size))
    st = np.zeros(6, dtype=np.int64)
    status = R.radau_run(kind, t_eval, y0, float(rtol), atol, float(h_first), int(max_steps),
                         pos, vel, kl, code, law, m, I, EJ, dl, K, h, p0, p1, kc, ks, f, ramp,
                         flow,
                         R.C, R.T, R.TI, R.MU_REAL, R.MU_COMPLEX, R.E, R.VINV, out, st)
    if status != R.OK:
        why = {R.FAILED_STEP: "step size underflow or singular Newton matrix",
               R.NONFINITE: "non-finite state", R.TOO_MANY_STEPS: "too many steps"}[status]
        raise SimulationError(f"compiled Radau integration failed between t = {t_eval[0]:.6g} s "
                              f"and {t_eval[-1]:.6g} s: {why}")
    stats = {"nfev": int(st[0]), "njev": int(st[1]), "nlu": int(st[2]), "nsteps": int(st[3]),
             "nreject": int(st[4]), "nnewton_fail": int(st[5])}
    return out, stats


# --------------------------------------------------------------------------- simulate
def _atol(params: ChainParams, rtol: float, n_dof_per_link: int = 6) -> np.ndarray:
    L, f = params.L, params.f
    scale = np.array([L, L, 1.0, L * f, L * f, 2 * np.pi * f]) * 1e-2
    return rtol * np.tile(scale, params.N)


def simulate(
    params: ChainParams,
    model: str = "pm",
    actuation=None,
    periods: float = 5,
    external_flow: ExternalFlow | None = None,
    samples_per_period: int = 100,
    rtol: float = 1e-6,
    progress: bool = False,
    initial: np.ndarray | None = None,
    method: str = "auto",
    atol: float | np.ndarray | None = None,
    t0: float = 0.0,
) -> ChainResult:
    """Simulate a chain-link swimmer from rest.

    Parameters
    ----------
    params : the body and fluid.
    model : ``"pm"``, ``"leading-order"`` or ``"constrained"``.
    actuation : an object with ``kappa(params, t) -> (N-1,)``
        (:class:`~reduced_model.actuation.TravellingWave`,
        :class:`~reduced_model.actuation.CurvatureLawActuation`,
        :class:`~reduced_model.actuation.NoActuation`); ``None`` means the
        travelling wave of Eq. 11 with amplitude ``params.B`` and the smooth start.
    periods : duration in periods 1/f (the run has ``round(periods * samples_per_period)`` steps).
    external_flow : optional :class:`~reduced_model.flow.ExternalFlow` (Eq. 34).
    samples_per_period : output samples per period (>= 4).
    rtol : relative tolerance of the integrator; ``atol`` defaults to
        ``rtol * 0.01 * (L, L, 1, L f, L f, 2 pi f)`` per link.
    progress : show a tqdm progress bar (stderr) over the periods.
    initial : optional (N, 6) initial link state (x, y, phi, u, v, omega);
        default straight and at rest (:func:`straight_state`). For the
        constrained model it must satisfy the joint constraints.
    method : ``"auto"`` (default): the compiled Radau IIA integrator of
        :mod:`reduced_model._radau` when it can run the case (no external flow; the
        travelling wave with ``exact=False``, a ``FourierCurvature``, the curvature law
        ``CurvatureLawActuation`` or no actuation),
        SciPy's ``"Radau"`` otherwise; ``"compiled"`` (that integrator or an error);
        or a SciPy integrator (``"Radau"``, ``"BDF"``, or an explicit one).
    t0 : time (s) of the first sample, for a run continued from ``initial`` at a later
        time: the run covers ``[t0, t0 + periods / f]``, the actuation and the external flow
        are evaluated there and ``result.t`` starts at ``t0`` (default 0: from rest).

    Returns
    -------
    ChainResult
    """
    _validate(params, model, periods, samples_per_period, rtol, external_flow)
    act = TravellingWave() if actuation is None else actuation
    if not hasattr(act, "kappa"):
        raise ParameterError("actuation must provide kappa(params, t)")
    n = params.N
    n_steps = int(round(periods * samples_per_period))
    if n_steps < 1:
        raise ParameterError("periods * samples_per_period must be >= 1")
    t0 = float(t0)
    if not (np.isfinite(t0) and t0 >= 0.0):
        raise ParameterError(f"t0 must be a finite time >= 0 s, got {t0!r}")
    t_eval = t0 + np.arange(n_steps + 1) / (params.f * samples_per_period)
    links0 = straight_state(params) if initial is None else np.asarray(initial, float)
    if links0.shape != (n, 6):
        raise ParameterError(f"initial must have shape ({n}, 6), got {links0.shape}")

    tables = None
    if method in ("auto", "compiled"):
        tables = compiled_tables(params, model, act, external_flow)
        if tables is None and method == "compiled":
            raise ParameterError("method 'compiled' needs an actuation with a Fourier form "
                                 "(travelling wave, FourierCurvature, curvature law, none)")
        method = "compiled" if tables is not None else "Radau"
    if model == "constrained":
        ode = ConstrainedODE(params, act, external_flow)
        y0 = ode.q_from_links(params, links0)
        L, f = params.L, params.f
        sc = np.concatenate([[L, L], np.ones(n), [L * f, L * f], 2 * np.pi * f * np.ones(n)]) * 1e-2
        atol_v = rtol * sc if atol is None else atol
        kw: dict[str, Any] = {}
        fun = ode.rhs
    else:
        ode = ChainODE(params, model, act, external_flow)
        y0 = links0.reshape(-1).copy()
        atol_v = _atol(params, rtol) if atol is None else atol
        kw = {"jac": ode.jac} if method in ("Radau", "BDF", "LSODA") else {}
        fun = ode.rhs

    # integrate period by period: progress and an early stop on a blow-up
    chunk = samples_per_period
    ys = np.empty((t_eval.size, y0.size))
    ys[0] = y0
    stats = {"nfev": 0, "njev": 0, "nlu": 0}
    wall = time.perf_counter()
    from tqdm import tqdm

    bar = tqdm(total=n_steps, disable=(not progress) or None, unit="sample", leave=False,
               desc=f"{model} N={n}")
    y_cur = y0
    k0 = 0
    try:
        if tables is not None:  # one compiled call, no Python per step
            ys[:], cst = integrate_compiled(tables, t_eval, y0, rtol, atol_v)
            for key in stats:
                stats[key] += cst[key]
            stats["nsteps"] = cst["nsteps"]
            bar.update(n_steps)
            k0 = n_steps
        while k0 < n_steps:
            k1 = min(k0 + chunk, n_steps)
            te = t_eval[k0 : k1 + 1]
            sol = solve_ivp(fun, (te[0], te[-1]), y_cur, method=method, t_eval=te, rtol=rtol,
                            atol=atol_v, **kw)
            if sol.status != 0 or sol.y.shape[1] != te.size:
                raise SimulationError(
                    f"{model} integration failed between t = {te[0]:.6g} s and {te[-1]:.6g} s "
                    f"(period {te[0] * params.f:.2f}): {sol.message}"
                )
            block = sol.y.T
            if not np.all(np.isfinite(block)):
                bad = np.argwhere(~np.isfinite(block))[0]
                raise SimulationError(
                    f"{model} state became non-finite at t = {te[bad[0]]:.6g} s "
                    f"(period {te[bad[0]] * params.f:.2f}), component {bad[1]}"
                )
            ys[k0 + 1 : k1 + 1] = block[1:]
            for key in stats:
                stats[key] += int(getattr(sol, key, 0))
            y_cur = block[-1]
            bar.update(k1 - k0)
            k0 = k1
    finally:
        bar.close()
    stats["wall_s"] = time.perf_counter() - wall

    if model == "constrained":
        lk = ode.links(ys)
    else:
        lk = ys.reshape(t_eval.size, n, 6)
    res = ChainResult(
        t=t_eval, x=lk[:, :, 0].copy(), y=lk[:, :, 1].copy(), phi=lk[:, :, 2].copy(),
        u=lk[:, :, 3].copy(), v=lk[:, :, 4].copy(), omega=lk[:, :, 5].copy(),
        params=params, model=model, actuation=act, external_flow=external_flow,
        samples_per_period=samples_per_period, stats=stats,
    )
    # the model's own range: small angles (leading order), a body that does not cross itself
    from .validity import warn

    res.warnings = warn(res)
    return res
