"""Time-step control and the variable-step Adams–Bashforth coefficients.

* Convective limit (CFL): ``dt_adv = cfl * h / sum_d max|u_d|`` (the sum over components is
  the multi-dimensional CFL of an explicit upwind-biased scheme; default ``cfl = 0.3``).
* Viscous limit: ``dt_visc = viscous_number * rho h^2 / (2 dim mu)``, the explicit-diffusion
  limit.  Crank–Nicolson does not need it for stability; at ``viscous_number = 1`` its
  amplification factor of the grid-scale mode, ``(1 - z)/(1 + z)`` with
  ``z = dt nu 2 dim / h^2 = 1``, is 0 (the mode is damped completely); beyond it that mode
  keeps oscillating in sign (undamped as ``z`` grows).  It is the setting
  ``fluid.viscous_number`` (default 1, the behaviour of every validated run; ``null`` drops
  the limit); ``VALIDATION.md`` ("The viscous time-step limit") shows what dropping it does.
* AB2 with variable steps (``r = dt / dt_prev``):
  ``N^{n+1/2} = (1 + r/2) N^n - (r/2) N^{n-1}``; the first step (no history) is forward
  Euler ``N^{n+1/2} = N^n``.
"""

from __future__ import annotations

import numpy as np

from ib_solver.fluid.operators import max_abs
from undulate_shared.validation import ParameterError


def ab2_weights(dt: float, dt_prev: float, has_prev: bool) -> tuple[float, float]:
    """Weights ``(w_now, w_old)`` of ``N^n`` and ``N^{n-1}`` in ``N^{n+1/2}``."""
    if not has_prev:
        return 1.0, 0.0
    r = dt / dt_prev
    return 1.0 + 0.5 * r, -0.5 * r


def convective_dt(u, h: float, cfl: float, extra_speed: float = 0.0, speeds=None) -> float:
    """``cfl * h / (sum_d max|u_d|)`` [s]; ``inf`` for a fluid at rest.

    ``extra_speed`` [m/s] is a lower bound of the speed sum (e.g. the inflow speed);
    ``speeds`` the ``max|u_d|`` of the components if already known (then ``u`` may be
    None), else computed from the arrays ``u``.
    """
    if speeds is None:
        speeds = [max_abs(a) for a in u]
    elif u is not None and len(speeds) != len(u):
        raise ParameterError(f"speeds must have {len(u)} entries (one per component), "
                             f"got {len(speeds)}")
    s = max(sum(speeds), abs(extra_speed))
    return cfl * h / s if s > 0.0 else np.inf


def viscous_dt(rho: float, mu: float, h: float, dim: int, viscous_number: float) -> float:
    """``viscous_number * rho h^2 / (2 dim mu)`` [s]; ``inf`` when ``mu == 0``."""
    return viscous_number * rho * h * h / (2 * dim * mu) if mu > 0.0 else np.inf


class SimulationBlowUp(RuntimeError):
    """The run became unstable (NaN or CFL above the hard limit); the message says when/where."""
