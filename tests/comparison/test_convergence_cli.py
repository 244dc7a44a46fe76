"""Planning aids of the convergence study and ``python -m comparison convergence``."""

import json
import subprocess
import sys

import numpy as np
import pytest

from comparison import cli, convergence
from undulate_shared.validation import ParameterError

RES = [128, 192, 256, 384, 512]


def _first_order(res, limit=0.8, C=20.0):
    return [limit - C / n for n in res]


def test_pair_constants_of_a_first_order_sequence_are_its_constant():
    assert convergence.pair_constants(RES, _first_order(RES)) == pytest.approx([20.0] * 4,
                                                                                rel=1e-10)
    # the order of the input does not matter; a second-order sequence has shrinking constants
    assert convergence.pair_constants(RES[::-1], _first_order(RES)[::-1]) == pytest.approx(
        [20.0] * 4, rel=1e-10)
    c2 = convergence.pair_constants(RES, [0.8 - 2e3 / n**2 for n in RES])
    assert all(a > b for a, b in zip(c2[:-1], c2[1:], strict=True))


def test_perturbed_uncertainty_moves_one_value_at_a_time():
    val = [0.5953, 0.6344, 0.6574, 0.6734, 0.6876]
    base = convergence.grid_uncertainty(RES, val)["uncertainty"]
    zero = convergence.perturbed_uncertainty(RES, val, 0.0)
    assert [r["resolution"] for r in zero] == RES
    assert all(r["uncertainty_minus"] == r["uncertainty_plus"] == base for r in zero)
    rows = convergence.perturbed_uncertainty(RES, val, 0.003)
    for k, r in enumerate(rows):
        for sign, key in ((-1, "uncertainty_minus"), (1, "uncertainty_plus")):
            moved = list(val)
            moved[k] *= 1 + sign * 0.003
            assert r[key] == convergence.grid_uncertainty(RES, moved)["uncertainty"]
    # raising the finest value of a sequence that rises toward its limit lowers its error
    assert rows[-1]["uncertainty_plus"] != rows[-1]["uncertainty_minus"]
    with pytest.raises(ParameterError, match="rel"):
        convergence.perturbed_uncertainty(RES, val, -0.1)


def test_pass_band_holds_the_first_order_continuation_and_its_edges_are_edges():
    noise = np.array([1.0, -1.0, 1.0, -1.0, 1.0]) * 1e-4
    val = np.array(_first_order(RES)) + noise
    tol = 0.05
    bands = convergence.pass_band(RES, val, 768, tol, step=2e-3, xtol=1e-6)
    assert len(bands) == 1
    lo, hi = bands[0]
    f1 = val[-1]
    cont = 0.8 - 20.0 / 768                    # where the sequence goes next
    assert lo < cont / f1 - 1 < hi
    # just inside passes and just outside fails, by the study itself
    res6 = RES + [768]

    def passes(x):
        return convergence.study(res6, np.append(val, f1 * (1 + x)), tol)["converged"]

    for edge, inward in ((lo, 1), (hi, -1)):
        assert passes(edge + inward * 1e-5) and not passes(edge - inward * 1e-5)
    # a looser tolerance does not narrow the band (an edge set by the order leaving the
    # criterion's band, where the safety factor jumps, stays put to the bisection's xtol)
    wide = convergence.pass_band(RES, val, 768, 0.08, step=2e-3, xtol=1e-6)
    assert wide[0][0] <= lo + 2e-6 and wide[0][1] >= hi - 2e-6
    assert (wide[0][1] - wide[0][0]) > (hi - lo) + 1e-4


def test_pass_band_refuses_a_grid_that_is_not_finer():
    with pytest.raises(ParameterError, match="next_resolution"):
        convergence.pass_band(RES, _first_order(RES), 512, 0.05)
    with pytest.raises(ParameterError, match="tolerance"):
        convergence.pass_band(RES, _first_order(RES), 768, 0.0)


def _cli(*args):
    return subprocess.run([sys.executable, "-m", "comparison", *args], capture_output=True,
                          text=True, timeout=300)


def test_cli_json_reports_the_study_the_constants_and_the_plan():
    val = [f"{v:.6f}" for v in _first_order(RES)]
    p = _cli("convergence", "--resolutions", *map(str, RES), "--values", *val,
             "--perturb", "0.003", "--next", "768", "--json")
    assert p.returncode == 0, p.stderr
    out = json.loads(p.stdout)                      # exactly one JSON object
    vals = [float(v) for v in val]
    st = convergence.study(RES, vals, 0.05)
    assert out["study"]["uncertainty"] == pytest.approx(st["uncertainty"], rel=1e-12)
    assert out["study"]["converged"] == st["converged"]
    assert out["uncertainty_fit"]["uncertainty"] == pytest.approx(st["uncertainty"], rel=1e-12)
    assert out["uncertainty_fit"]["limit"] == pytest.approx(0.8, rel=1e-3)
    assert out["pair_constants"] == pytest.approx([20.0] * 4, rel=1e-4)
    assert len(out["perturbed"]) == 5
    nx = out["next"]
    assert nx["resolution"] == 768 and len(nx["pass_values"]) == len(nx["pass_relative"]) >= 1
    f1 = vals[-1]
    for (a, b), (p_, q) in zip(nx["pass_values"], nx["pass_relative"], strict=True):
        assert a == pytest.approx(f1 * (1 + p_)) and b == pytest.approx(f1 * (1 + q))


@pytest.mark.parametrize("args, name", [
    (["--resolutions", "128", "192", "--values", "1.0"], "--values"),
    (["--resolutions", "128", "128", "--values", "1.0", "1.1"], "--resolutions"),
    (["--resolutions", "128.5", "192", "--values", "1.0", "1.1"], "--resolutions"),
    (["--resolutions", "128", "192", "--values", "1.0", "1.1", "--tolerance", "1.5"],
     "--tolerance"),
    (["--resolutions", "128", "192", "--values", "1.0", "1.1", "--perturb", "-0.1"],
     "--perturb"),
    (["--resolutions", "128", "192", "--values", "1.0", "1.1", "--next", "100"], "--next"),
    (["--resolutions", "128", "192", "--values", "1.0", "1.1", "--next", "256",
      "--scan", "0.1", "0.05"], "--scan HI"),
])
def test_cli_refuses_bad_input_naming_the_parameter(args, name, capsys):
    assert cli.main(["convergence", *args, "--json"]) == 2
    err = json.loads(capsys.readouterr().out)["error"]
    assert name in err


def test_cli_text_says_what_a_finer_run_must_give(capsys):
    val = [f"{v:.6f}" for v in _first_order(RES)]
    assert cli.main(["convergence", "--resolutions", *map(str, RES), "--values", *val,
                     "--next", "768"]) == 0
    text = capsys.readouterr().out
    assert "least-squares uncertainty" in text and "a run at 768 meets the tolerance" in text
    # three grids: no least-squares uncertainty, the two finest changes decide
    assert cli.main(["convergence", "--resolutions", *map(str, RES[:3]), "--values", *val[:3]]) == 0
    text = capsys.readouterr().out
    assert "needs four grids" in text and "criterion: two finest changes" in text


def test_every_function_reads_the_grids_in_any_order():
    """The grids sorted once, in ``_fit_data``: a shuffled input gives the same results."""
    val = list(np.array(_first_order(RES)) * (1 + 1e-3 * np.array([1, -2, 0, 3, -1])))
    perm = [3, 0, 4, 1, 2]
    res_s, val_s = [RES[i] for i in perm], [val[i] for i in perm]
    a, b = convergence.study(RES, val, 0.05), convergence.study(res_s, val_s, 0.05)
    assert a["resolutions"] == b["resolutions"] == sorted(RES)
    for k in ("uncertainty", "fit_limit", "lsq_order", "error_estimate", "converged"):
        assert a[k] == pytest.approx(b[k], rel=1e-12), k
    assert (convergence.perturbed_uncertainty(RES, val, 0.003)
            == convergence.perturbed_uncertainty(res_s, val_s, 0.003))
    assert convergence.grid_uncertainty(RES, val) == convergence.grid_uncertainty(res_s, val_s)
