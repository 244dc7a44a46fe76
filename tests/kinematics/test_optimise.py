import numpy as np
import pytest

from kinematics.alpha import AlphaSettings, Evaluator, alpha
from kinematics.curvature_law import PARAM_NAMES
from kinematics.gaits import GAITS
from kinematics.optimise import (
    BOUNDS,
    OptimiseSettings,
    cluster_maxima,
    global_search,
    local_optimise,
    run,
)
from undulate_shared.validation import ParameterError

SMALL = AlphaSettings(n_s=32, n_t=16, n_contact=32)
TINY = OptimiseSettings(alpha=SMALL, de_maxiter=3, de_popsize=5, n_starts=2,
                        max_population_starts=2, maxiter=60)


def _vec(p):
    return np.array([p[n] for n in PARAM_NAMES])


def _in_bounds(p):
    v = _vec(p)
    return all(lo - 1e-12 <= x <= hi + 1e-12 for x, (lo, hi) in zip(v, BOUNDS, strict=True))


def test_local_optimum_improves_g0_within_bounds_and_feasible():
    r = local_optimise(TINY)
    assert _in_bounds(r["params"]) and r["feasible"]
    assert r["alpha"] > r["start_alpha"] > 0
    ev = Evaluator(SMALL)
    assert ev.feasible(_vec(r["params"]))
    assert ev.alpha(_vec(r["params"])) == pytest.approx(r["alpha"], rel=1e-12)
    # the optimum beats small feasible perturbations inside the box
    rng = np.random.default_rng(3)
    x = _vec(r["params"])
    for _ in range(10):
        y = np.clip(x + rng.normal(scale=0.02, size=5), [b[0] for b in BOUNDS], [b[1] for b in BOUNDS])
        if ev.feasible(y):
            assert ev.alpha(y) <= r["alpha"] + 1e-9


def test_active_contact_constraint_is_respected():
    s = OptimiseSettings(alpha=AlphaSettings(n_s=32, n_t=16, n_contact=32, gap=0.3, clearance=0.29),
                         maxiter=80)
    ev = Evaluator(s.alpha)
    r = local_optimise(s, "G1")
    assert _in_bounds(r["params"])
    assert ev.margin(_vec(r["params"])) >= -1e-6
    assert r["contact_active"]
    # unconstrained, the same start goes to a body that violates this clearance
    free = local_optimise(OptimiseSettings(alpha=SMALL, maxiter=80), "G1")
    assert ev.margin(_vec(free["params"])) < 0


def test_global_search_reports_distinct_feasible_maxima_reproducibly():
    g1 = global_search(TINY)
    g2 = global_search(TINY)
    assert [m["alpha"] for m in g1["local_maxima"]] == [m["alpha"] for m in g2["local_maxima"]]
    alphas = [m["alpha"] for m in g1["local_maxima"]]
    assert alphas == sorted(alphas, reverse=True)
    assert g1["best"]["alpha"] >= alpha(GAITS["G1"], "head", n_s=32, n_t=16)
    pts = np.array([_vec(m["params"]) for m in g1["local_maxima"]])
    width = np.array([b[1] - b[0] for b in BOUNDS])
    for i in range(len(pts)):
        assert _in_bounds(g1["local_maxima"][i]["params"]) and g1["local_maxima"][i]["feasible"]
        for j in range(i):
            assert np.linalg.norm((pts[i] - pts[j]) / width) >= TINY.cluster_tol


def test_run_names_g2_and_gglobal():
    r = run(TINY)
    assert set(r["named_gaits"]) == {"G2", "Gglobal"}
    assert r["named_gaits"]["Gglobal"]["alpha"] >= r["named_gaits"]["G2"]["alpha"]


def test_cluster_maxima():
    pts = np.array([[1, 1, 1, 1, 1.5], [1.001, 1, 1, 1, 1.5], [3, 1, 1, 1, 1.5]])
    groups = cluster_maxima(pts, np.array([0.1, 0.2, 0.15]), 0.01)
    assert groups == [[1, 0], [2]]


def test_bad_settings():
    with pytest.raises(ParameterError, match="method"):
        OptimiseSettings(method="nelder")
    with pytest.raises(ParameterError, match="de_popsize"):
        OptimiseSettings(de_popsize=2)
    with pytest.raises(ParameterError, match="bogus"):
        OptimiseSettings.from_dict({"bogus": 1})
