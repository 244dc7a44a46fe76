"""The time step at a fixed grid: one case run with successively smaller ``time.dt_max``.

A grid study with the step tied to the grid (CFL) cannot tell what the step does to the
results from what the grid does; this compares runs that differ in the step only.
:func:`run_measuring_slip` steps a :class:`~ib_solver.run.simulation.Simulation` as
:meth:`~ib_solver.run.simulation.Simulation.run` does (without files) and measures the
slip the one constraint correction a step leaves; :func:`differences` takes the changes
of the summary numbers and of the final velocity field between successive runs, with the
observed order of each (:func:`observed_order`).  Driven by ``studies/ib_timestep.py``
(``VALIDATION.md``, "The time step at a fixed grid").
"""

from __future__ import annotations

import math

import numpy as np
from scipy.optimize import brentq

from ib_solver.run.simulation import Simulation

#: the summary numbers compared between runs
KEYS = ("slip_rms", "Cd", "Cl_amplitude", "St", "Cd_morison", "Ci_morison", "U_over_Uw",
        "Cl_mean")


def observed_order(d_prev: float, d: float, a: float, b: float, c: float) -> float | None:
    """Order ``p`` for which an error ``C dt^p`` changes by ``d_prev`` from step ``a`` to ``b``
    and by ``d`` from ``b`` to ``c`` (``a > b > c``), or None when no ``p`` in [-10, 20] fits.

    ``(a^p - b^p) / (b^p - c^p) = d_prev / d``; for equal ratios ``a/b = b/c = r`` this is
    ``p = log(d_prev / d) / log r``.
    """
    if not (d_prev > 0 and d > 0 and a > b > c > 0):
        return None
    r1, r2, target = a / b, b / c, math.log(d_prev / d)

    def g(p):
        if abs(p) < 1e-12:
            return math.log(math.log(r1) / math.log(r2)) - target
        return p * math.log(r2) + math.log((r1**p - 1.0) / (r2**p - 1.0)) - target

    lo, hi = -10.0, 20.0
    if g(lo) * g(hi) > 0:
        return None
    return float(brentq(g, lo, hi, xtol=1e-12))


def run_measuring_slip(sim: Simulation) -> float:
    """Step ``sim`` to ``time.t_end`` (as :meth:`Simulation.run`, without files) and return
    the body's slip after the constraint correction, ``rms |J u^{n+1} - U_b|`` over its points
    and over the steps with ``t >= analysis.t_avg``, divided by ``analysis.U_ref``: the part of
    the prescribed velocity that the one correction a step leaves unimposed (body 0; NaN
    without bodies)."""
    ib, cfg = sim.ib, sim.cfg
    t_end, t_avg = float(cfg["time"]["t_end"]), float(cfg["analysis"]["t_avg"])
    sim.record()
    sq = []
    while ib.t < t_end * (1 - 1e-12):
        ib.step(sim.choose_dt())
        sim.record()
        if sim.bodies and ib.t >= t_avg:
            X, res = ib.last_constraint[0]
            sq.append(float(((ib.transfer.interpolate(sim.fluid.velocity, X) - res.U_b) ** 2)
                            .sum(axis=1).mean()))
    return math.sqrt(np.mean(sq)) / float(cfg["analysis"]["U_ref"]) if sq else math.nan


def differences(rows: list[dict], fields: list[list[np.ndarray]]) -> list[dict]:
    """Changes between successive runs and their observed orders.

    Parameters
    ----------
    rows : list of dict
        One per run, largest step first: ``dt_mean`` [s] and the numbers of :data:`KEYS`
        it has.
    fields : list of list of ndarray
        One per run: the final velocity components [m/s] (lab frame), equal shapes.

    Returns
    -------
    list of dict
        One per pair of successive runs: ``from_dt``, ``to_dt``, the absolute change of each
        number (those zero by symmetry, below 1e-10 in both runs, skipped), ``u_rms`` and
        ``u_max`` of the field's change, and from the second pair on ``order``: quantity ->
        :func:`observed_order` of this change and the one before (None where none fits).
    """
    out = []
    for k in range(1, len(rows)):
        a, b = rows[k - 1], rows[k]
        d = {"from_dt": a["dt_mean"], "to_dt": b["dt_mean"]}
        for key in KEYS:
            va, vb = a.get(key), b.get(key)
            # skip numbers that are zero by symmetry (round-off, e.g. an in-line body's lift)
            if isinstance(va, float) and isinstance(vb, float) and max(abs(va), abs(vb)) > 1e-10:
                d[key] = abs(vb - va)
        fa, fb = fields[k - 1], fields[k]
        d["u_rms"] = float(np.sqrt(sum(((x - y) ** 2).sum() for x, y in zip(fa, fb, strict=True))
                                   / sum(x.size for x in fa)))
        d["u_max"] = float(max(np.abs(x - y).max() for x, y in zip(fa, fb, strict=True)))
        if out:
            # change k-1 is over (dt_{k-2}, dt_{k-1}), change k over (dt_{k-1}, dt_k)
            p = out[-1]
            d["order"] = {q: observed_order(p[q], d[q], p["from_dt"], p["to_dt"], d["to_dt"])
                          for q in d if q not in ("from_dt", "to_dt") and q in p}
        out.append(d)
    return out
