"""Power budget of a steady swimming cycle (Bhalla et al. 2013, Eqs. 46-48).

Multiplying the rotational, transverse and axial momentum equations
(Eqs. 1-3) by omega_i, v_i, u_i and summing over the links gives

* Eq. 46: ``d/dt sum I w^2/2 = P_m + P_e_omega`` with the muscle power
  ``P_m = sum (M_i - M_{i-1}) w_i`` (Eq. 6, including the viscoelastic
  damping delta) and the rotational spring power
  ``P_e_omega = sum (h/2 cos(phi_i)(F_iy + F_{i-1,y}) - h/2 sin(phi_i)(F_ix + F_{i-1,x})) w_i``;
* Eq. 47: ``d/dt sum m v^2/2 = P_d_y + P_e_y``, ``P_d_y = sum W_iy v_i``,
  ``P_e_y = sum (F_iy - F_{i-1,y}) v_i``;
* Eq. 48: the same along x with ``P_d_x``, ``P_e_x``.

Averaged over a steady cycle the left-hand sides vanish, so
``P_m = -P_e_omega``, ``P_d_y = -P_e_y``, ``P_d_x = -P_e_x``. The averages
are rectangle-rule means over the ``samples_per_period`` samples of the
last period of a run (spectrally accurate for periodic signals); the
residuals ``(KE(t_end) - KE(t_end - 1/f)) f`` of each kinetic energy are
reported beside them. With an external flow the flow moment adds
``P_f_omega = sum tauf_i w_i`` to Eq. 46.
"""

from __future__ import annotations

import numpy as np

from undulate_shared.validation import ParameterError

from . import _kernels as kern
from .params import ChainParams
from .simulate import ChainResult, drag_coefficients

TERMS = ("P_m", "P_e_omega", "P_d_y", "P_e_y", "P_d_x", "P_e_x")


def power_series(result: ChainResult, params: ChainParams | None = None) -> dict[str, np.ndarray]:
    """Instantaneous power terms (W) at every sample: name -> (n_t,) array."""
    p = result.params if params is None else params
    if result.model == "constrained":
        raise ParameterError("power_budget needs the PM or leading-order model (joint forces)")
    code = kern.PM if result.model == "pm" else kern.LEADING_ORDER
    law, p0, p1 = drag_coefficients(p)
    m, I = np.ascontiguousarray(p.m), np.ascontiguousarray(p.I)
    EJ, dl = np.ascontiguousarray(p.EJ), np.ascontiguousarray(p.delta_arr)
    n_t = result.t.size
    out = np.zeros((n_t, 7))
    zeros = np.zeros(p.N)
    buf = np.zeros(7)
    for k in range(n_t):
        st = np.ascontiguousarray(result.state(k).reshape(-1))
        kap = np.ascontiguousarray(result.actuation.kappa(p, result.t[k]), float)
        if result.external_flow is not None:
            Va, _, tf, _ = result.external_flow.link_terms(st[0::6], result.t[k], p.h, p0)
        else:
            Va, tf = zeros, zeros
        out[k] = kern.chain_power(st, code, law, m, I, EJ, dl, p.K, p.h, p0, p1, kap, Va, tf, buf)
    names = TERMS + ("P_f_omega",)
    return {name: out[:, j] for j, name in enumerate(names)}


def power_budget(result: ChainResult, params: ChainParams | None = None) -> dict[str, float]:
    """The six cycle-averaged power terms of Eqs. 46-48 over the last period (W).

    Returns a dict with ``P_m, P_e_omega, P_d_y, P_e_y, P_d_x, P_e_x`` (W),
    ``P_f_omega`` (flow moment, 0 without a flow) and the kinetic-energy
    residuals ``dKE_omega, dKE_y, dKE_x`` (W) of the same period.
    """
    p = result.params if params is None else params
    ser = power_series(result, p)
    sl = result.last_period()
    out = {k: float(np.mean(v[sl][:-1])) for k, v in ser.items()}
    f = p.f
    for name, ke in (
        ("dKE_omega", 0.5 * (p.I * result.omega**2).sum(axis=1)),
        ("dKE_y", 0.5 * (p.m * result.v**2).sum(axis=1)),
        ("dKE_x", 0.5 * (p.m * result.u**2).sum(axis=1)),
    ):
        k = ke[sl]
        out[name] = float((k[-1] - k[0]) * f)
    return out
