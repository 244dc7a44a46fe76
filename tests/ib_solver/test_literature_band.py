"""A shipped validation case run against its literature band at a grid that fits the default
suite (the full-resolution comparisons are in VALIDATION.md and rule ``ib_validation``)."""

import pytest

from ib_solver.run.cases import REFERENCE, compare, get_case
from ib_solver.run.config import DEFAULTS, apply_overrides, merge
from ib_solver.run.simulation import Simulation

# Cd of channel-cylinder-re20 at the coarsest grid the case allows, D/10 (VALIDATION.md,
# "Schäfer & Turek (1996) 2D-1"): 6.218, 11.2 % above the band; 5.694 (+1.9 %) at D/20. The
# excess is the diffuse interface's first-order error, so at D/10 the band is widened upward.
D10_BAND_ERROR = (-0.05, 0.15)   # allowed (band_error): the 5 % below, 15 % above


def test_channel_cylinder_drag_at_d10_is_in_the_widened_schafer_turek_band():
    """Schäfer & Turek (1996) benchmark 2D-1, the shipped ``channel-cylinder-re20`` (cylinder
    D = 0.1 at (0.2, 0.2) in the 2.2 x 0.41 channel, no-slip walls, parabolic inflow of mean
    0.2, Re 20, steady; the bounded multigrid path with a body) at D/10 (220 x 41 cells) to
    t = 3 instead of 15, mean over t >= 2 (6.224; by t = 5 it has moved to 6.217, -0.1 %).

    Band (``REFERENCE``): Cd 5.57-5.59 (Schäfer & Turek 1996). Accepted: ``band_error`` in
    -5 % ... +15 %, i.e. Cd in [5.29, 6.43]; this grid gives 6.22 (+11 %, its known
    discretisation error, see ``D10_BAND_ERROR``). The lift is not settled by t = 3 (its
    half-unit means swing between 0.006 and 0.017 from t = 2 to 5); only its sign and size are
    checked: Cl in [0.5, 2] x its band 0.0104-0.0110, i.e. [0.0052, 0.022] (0.012 here; the
    cylinder sits 0.005 below the channel's centre line: Cl > 0).

    Detects errors of the case or of the solver that move the drag by more than ~4 % up or
    ~16 % down: a wrong viscosity or Reynolds number (Re 10 or 40 move Cd by tens of %), the
    inflow profile or mean, slip instead of no-slip walls, a lost or doubled IB force, a wrong
    force normalisation (U_ref, D), a wrong lift sign. Cannot detect: errors of a few per cent,
    the convergence with the grid (first order here), unsteady behaviour, the recirculation
    length (+15 % at D/10). Cost: ~600 steps, 29 CPU-s on this project's 2-core machine (52 s
    wall while it was shared with two other runs); the multigrid's bottom solve is most of it."""
    cfg = merge(DEFAULTS, get_case("channel-cylinder-re20"))
    cfg = apply_overrides(cfg, {"resolution": 100, "time.t_end": 3.0, "analysis.t_avg": 2.0})
    summary = Simulation(cfg).run(progress=False)
    assert summary["grid"] == [220, 41]
    rows = {r["quantity"]: r for r in compare(summary)}
    cd = rows["Cd"]
    assert cd["band_low"] == REFERENCE["channel-cylinder-re20"]["Cd"].low == 5.57
    lo, hi = D10_BAND_ERROR
    assert lo <= cd["band_error"] <= hi, (cd["value"], cd["band_error"])
    ref = REFERENCE["channel-cylinder-re20"]["Cl_mean"]
    assert 0.5 * ref.low <= summary["Cl_mean"] <= 2.0 * ref.high, summary["Cl_mean"]
    assert summary["Cd"] == pytest.approx(cd["value"])
