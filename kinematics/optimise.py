"""Maximisation of α over the five gait parameters (Bhalla et al. 2013, §3.3.2).

Problem: maximise α(K0, K1, K2, K3, τ_tail) (:mod:`kinematics.alpha`) with
``K_i ∈ [0, 2π]`` (units of 1/L) and ``τ_tail ∈ [1.4, 1.73]``, subject to the
body not touching itself: ``min_self_distance - clearance >= 0`` over the
period (infeasible bodies are rejected).

* Local search (the paper used MATLAB's ``fmincon`` from G0):
  :func:`scipy.optimize.minimize` with bounds and the inequality constraint,
  SLSQP by default (``trust-constr`` selectable), gradients by finite
  differences. Its result from G0 is the gait ``G2``.
* Global search: :func:`scipy.optimize.differential_evolution` (seeded, with
  the constraint as a ``NonlinearConstraint``, no built-in polish), then a
  local polish of every distinct start: the DE optimum, the members of DE's
  final population, ``n_starts`` scrambled-Sobol points (seeded), G0, G1 and
  the local optimum. Polished feasible points are clustered (distance of the
  parameters scaled by the bound widths below ``cluster_tol``); each cluster
  is one local maximum, reported with its best α and the number of starts
  that reached it. The best is the gait ``Gglobal``. Same seed, same result.

The objective's frame (default ``head``, the frame in which the paper's
unit-speed curve is built: our reading) is a setting.
"""

from __future__ import annotations

import math
import time
from dataclasses import asdict, dataclass, field

import numpy as np
from scipy.optimize import NonlinearConstraint, differential_evolution, minimize
from scipy.stats import qmc
from tqdm import tqdm

from kinematics.alpha import AlphaSettings, Evaluator, alpha_all_frames
from kinematics.curvature_law import K_BOUNDS, PARAM_NAMES, TAU_BOUNDS, CurvatureLaw, Gait
from kinematics.frames import FRAMES
from kinematics.gaits import GAITS, GLOBAL_OPTIMUM, LOCAL_OPTIMUM
from undulate_shared.validation import (
    ParameterError,
    reject_unknown_keys,
    require_choice,
    require_int,
    require_positive,
)

BOUNDS = [K_BOUNDS] * 4 + [TAU_BOUNDS]
LOCAL_METHODS = ("SLSQP", "trust-constr")


@dataclass(frozen=True)
class OptimiseSettings:
    """Settings of the local and global searches.

    Attributes
    ----------
    frame : frame of α (``head``, ``com``, ``momentum-free``).
    L, f : body length (m) and frequency (Hz); α is in units of L f.
    ramp : use the tanh ramp of Eq. 55 (α is then averaged after 5 periods).
    alpha : :class:`AlphaSettings` (quadrature and self-contact).
    method : local optimiser, ``SLSQP`` or ``trust-constr``.
    maxiter : iterations of each local search (≥ 1).
    ftol : SLSQP tolerance on the objective (> 0).
    seed : seed of DE and of the Sobol starts.
    de_maxiter, de_popsize : DE generations (≥ 1) and population multiplier (≥ 5).
    de_tol : DE relative convergence tolerance (> 0).
    n_starts : extra Sobol starts for the polish (≥ 0).
    max_population_starts : at most this many members of DE's final
        population are polished (the best ones) (≥ 0).
    cluster_tol : scaled parameter distance below which two maxima are the
        same (> 0).
    """

    frame: str = "head"
    L: float = 1.0
    f: float = 1.0
    ramp: bool = True
    alpha: AlphaSettings = field(default_factory=AlphaSettings)
    method: str = "SLSQP"
    maxiter: int = 200
    ftol: float = 1e-10
    seed: int = 20130611
    de_maxiter: int = 60
    de_popsize: int = 10
    de_tol: float = 1e-6
    n_starts: int = 16
    max_population_starts: int = 10
    cluster_tol: float = 0.02

    def __post_init__(self):
        require_choice("frame", self.frame, FRAMES)
        require_positive("L", self.L)
        require_positive("f", self.f)
        if not isinstance(self.alpha, AlphaSettings):
            raise ParameterError("alpha must be an AlphaSettings")
        require_choice("method", self.method, LOCAL_METHODS)
        require_int("maxiter", self.maxiter, 1)
        require_positive("ftol", self.ftol)
        require_int("seed", self.seed, 0)
        require_int("de_maxiter", self.de_maxiter, 1)
        require_int("de_popsize", self.de_popsize, 5)
        require_positive("de_tol", self.de_tol)
        require_int("n_starts", self.n_starts, 0)
        require_int("max_population_starts", self.max_population_starts, 0)
        require_positive("cluster_tol", self.cluster_tol)

    @classmethod
    def from_dict(cls, d: dict) -> OptimiseSettings:
        """Build from a config mapping (unknown keys are errors)."""
        d = dict(d or {})
        names = {f.name for f in cls.__dataclass_fields__.values()}
        reject_unknown_keys("kinematics optimise settings", d, names)
        if "alpha" in d and isinstance(d["alpha"], dict):
            a = d["alpha"]
            reject_unknown_keys("kinematics alpha settings", a, AlphaSettings.__dataclass_fields__)
            d["alpha"] = AlphaSettings(**a)
        return cls(**d)

    def as_dict(self) -> dict:
        return asdict(self)


def _clip(p):
    lo = np.array([b[0] for b in BOUNDS])
    hi = np.array([b[1] for b in BOUNDS])
    return np.clip(np.asarray(p, float), lo, hi)


class _Problem:
    def __init__(self, settings: OptimiseSettings):
        self.settings = settings
        self.ev = Evaluator(settings.alpha, settings.frame, settings.L, settings.f, settings.ramp)

    def objective(self, p):
        return -self.ev.alpha(_clip(p))

    def margin(self, p):
        return self.ev.margin(_clip(p))


def _snap(p, tol=1e-9):
    """Clip to the bounds and snap values within ``tol`` of a bound onto it."""
    p = _clip(p)
    for i, (lo, hi) in enumerate(BOUNDS):
        if p[i] - lo < tol * (hi - lo):
            p[i] = lo
        elif hi - p[i] < tol * (hi - lo):
            p[i] = hi
    return p


def _describe(problem: _Problem, p, extra=None) -> dict:
    s = problem.settings
    p = _snap(p)
    law = CurvatureLaw(Gait(*p), s.L, s.f, s.ramp)
    out = {
        "params": dict(zip(PARAM_NAMES, (float(v) for v in p), strict=True)),
        "alpha": float(problem.ev.alpha(p)),
        "alpha_by_frame": alpha_all_frames(law, s.alpha),
        "min_distance": float(problem.ev.min_distance(p)),
        "feasible": bool(problem.ev.feasible(p)),
        "at_bounds": [n for n, v, (lo, hi) in zip(PARAM_NAMES, p, BOUNDS, strict=True)
                      if min(v - lo, hi - v) < 1e-6],
        "contact_active": bool(abs(problem.ev.margin(p)) < 1e-5),
    }
    out.update(extra or {})
    return out


def _local(problem: _Problem, x0) -> tuple[np.ndarray, dict]:
    s = problem.settings
    x0 = _clip(x0)
    cons_fun = problem.margin
    if s.method == "SLSQP":
        res = minimize(problem.objective, x0, method="SLSQP", bounds=BOUNDS,
                       constraints=[{"type": "ineq", "fun": cons_fun}],
                       options={"maxiter": s.maxiter, "ftol": s.ftol})
    else:
        res = minimize(problem.objective, x0, method="trust-constr", bounds=BOUNDS,
                       constraints=[NonlinearConstraint(cons_fun, 0.0, np.inf)],
                       options={"maxiter": s.maxiter, "gtol": s.ftol, "xtol": s.ftol})
    info = {"success": bool(res.success), "message": str(res.message),
            "n_iter": int(getattr(res, "nit", -1)), "n_fev": int(res.nfev)}
    return _clip(res.x), info


def local_optimise(settings: OptimiseSettings | None = None, start: Gait | str = "G0") -> dict:
    """Bounded, constrained local maximisation of α from ``start`` (default G0).

    Returns
    -------
    dict with ``params`` (name → value), ``alpha`` (units L f, in
    ``settings.frame``), ``alpha_by_frame``, ``min_distance`` (units of L),
    ``feasible``, ``at_bounds``, ``contact_active``, ``start``, ``start_params``,
    ``success``, ``message``, ``n_iter``, ``n_fev``, ``wall_time_s``.
    """
    settings = settings or OptimiseSettings()
    g0 = GAITS[start] if isinstance(start, str) else start
    problem = _Problem(settings)
    t0 = time.perf_counter()
    x, info = _local(problem, g0.params)
    info["wall_time_s"] = time.perf_counter() - t0
    info["start"] = start if isinstance(start, str) else "custom"
    info["start_params"] = g0.as_dict()
    info["start_alpha"] = float(problem.ev.alpha(g0.params))
    return _describe(problem, x, info)


def cluster_maxima(points: np.ndarray, values: np.ndarray, tol: float) -> list[list[int]]:
    """Group parameter vectors (rows, scaled by the bound widths) closer than ``tol``.

    Greedy, best value first: each point joins the first cluster whose
    representative (its best member) is within ``tol``. Returns lists of
    indices, best cluster first.
    """
    width = np.array([b[1] - b[0] for b in BOUNDS])
    z = np.asarray(points, float) / width
    order = np.argsort(-np.asarray(values, float), kind="stable")
    reps: list[int] = []
    groups: list[list[int]] = []
    for i in order:
        for g, r in zip(groups, reps, strict=True):
            if np.linalg.norm(z[i] - z[r]) < tol:
                g.append(int(i))
                break
        else:
            reps.append(int(i))
            groups.append([int(i)])
    return groups


def global_search(settings: OptimiseSettings | None = None, local_result: dict | None = None) -> dict:
    """DE plus polished multi-start search for every local maximum of α.

    Returns
    -------
    dict with ``local_maxima`` (list, best first, each as in
    :func:`local_optimise` plus ``n_hits``), ``best`` (the first of them),
    ``de`` (DE's unpolished optimum), ``n_polished``, ``n_infeasible`` and
    ``wall_time_s``.
    """
    settings = settings or OptimiseSettings()
    problem = _Problem(settings)
    t0 = time.perf_counter()
    de = differential_evolution(
        problem.objective, BOUNDS, seed=settings.seed, maxiter=settings.de_maxiter,
        popsize=settings.de_popsize, tol=settings.de_tol, polish=False, init="sobol",
        constraints=NonlinearConstraint(problem.margin, 0.0, np.inf), updating="deferred",
    )
    starts = [np.asarray(de.x, float)]
    pop, energies = np.asarray(de.population), np.asarray(de.population_energies)
    feas = np.array([problem.margin(p) >= 0 for p in pop])
    best_members = [pop[i] for i in np.argsort(energies) if feas[i]][: settings.max_population_starts]
    starts += best_members
    if settings.n_starts:
        sob = qmc.Sobol(d=5, scramble=True, seed=settings.seed).random(settings.n_starts)
        lo = np.array([b[0] for b in BOUNDS])
        hi = np.array([b[1] for b in BOUNDS])
        starts += list(lo + sob * (hi - lo))
    starts += [np.array(GAITS["G0"].params), np.array(GAITS["G1"].params)]
    if local_result is not None:
        starts.append(np.array([local_result["params"][n] for n in PARAM_NAMES]))
    xs, vals, infos = [], [], []
    n_bad = 0
    for x0 in tqdm(starts, desc="polish", disable=None):
        x, info = _local(problem, x0)
        if not problem.ev.feasible(x, tol=1e-7):
            n_bad += 1
            continue
        xs.append(x)
        vals.append(problem.ev.alpha(x))
        infos.append(info)
    if not xs:
        raise RuntimeError("global search found no feasible local maximum")
    groups = cluster_maxima(np.array(xs), np.array(vals), settings.cluster_tol)
    maxima = []
    for g in groups:
        i = g[0]
        maxima.append(_describe(problem, xs[i], {
            "n_hits": len(g), "success": infos[i]["success"], "message": infos[i]["message"],
        }))
    de_desc = {"params": dict(zip(PARAM_NAMES, (float(v) for v in _clip(de.x)), strict=True)),
               "alpha": float(-de.fun), "nit": int(de.nit), "nfev": int(de.nfev),
               "message": str(de.message)}
    return {
        "local_maxima": maxima,
        "best": maxima[0],
        "de": de_desc,
        "n_polished": len(starts),
        "n_infeasible": n_bad,
        "wall_time_s": time.perf_counter() - t0,
    }


def run(settings: OptimiseSettings | None = None, do_global: bool = True) -> dict:
    """Local optimum from G0 (``G2``) and, optionally, the global search (``Gglobal``).

    Returns the results dict that :mod:`kinematics.io` saves (JSON + HDF5):
    ``settings``, ``local``, ``global`` (or None) and ``named_gaits``
    (``G2``, and ``Gglobal`` when the global search ran) each with
    ``params`` and ``alpha``.
    """
    settings = settings or OptimiseSettings()
    loc = local_optimise(settings, "G0")
    if not loc["feasible"]:
        raise RuntimeError("local optimisation from G0 ended at an infeasible point")
    named = {LOCAL_OPTIMUM: {"params": loc["params"], "alpha": loc["alpha"]}}
    glob = None
    if do_global:
        glob = global_search(settings, loc)
        best = glob["best"]
        if best["alpha"] < loc["alpha"]:  # cannot happen: the local optimum is a start
            best = loc
        named[GLOBAL_OPTIMUM] = {"params": best["params"], "alpha": best["alpha"]}
    for v in named.values():
        if not math.isfinite(v["alpha"]):
            raise FloatingPointError("non-finite alpha in the optimisation result")
    return {"settings": settings.as_dict(), "frame": settings.frame, "units": "L*f",
            "bounds": {n: list(b) for n, b in zip(PARAM_NAMES, BOUNDS, strict=True)},
            "local": loc, "global": glob, "named_gaits": named}
