"""Shipped cases and their literature references."""

import pytest

from ib_solver.run.cases import CASES, REFERENCE, Ref, band_error, compare, get_case
from ib_solver.run.config import DEFAULTS, merge, validate


def test_band_error_is_zero_inside_and_signed_outside():
    r = Ref(1.5, 1.4, 1.6, "test")
    assert band_error(1.45, r) == 0.0
    assert band_error(1.6, r) == 0.0
    assert band_error(1.68, r) == pytest.approx(0.05)
    assert band_error(1.33, r) == pytest.approx(-0.05)


def test_every_reference_band_contains_its_primary_value():
    for case, refs in REFERENCE.items():
        assert case in CASES
        for q, r in refs.items():
            assert r.low <= r.value <= r.high, (case, q)
            assert r.sources


def test_compare_flags_values_outside_the_band():
    rows = {r["quantity"]: r for r in compare({"case": "cylinder-re40", "Cd": 1.70,
                                                "recirculation_length": 2.30})}
    assert rows["Cd"]["within"] is False
    assert rows["Cd"]["band_error"] == pytest.approx(1.70 / 1.54 - 1)
    assert rows["Cd"]["rel_error"] == pytest.approx(1.70 / 1.522 - 1)
    assert rows["recirculation_length"]["within"] is True


@pytest.mark.parametrize("name", sorted(CASES))
def test_every_shipped_case_is_a_valid_configuration(name):
    validate(merge(DEFAULTS, get_case(name)))


def _eel_cfg(gait):
    cfg = merge(DEFAULTS, get_case("eel2d"))
    cfg["resolution"] = 16
    cfg["domain"]["upper"] = [4.0, 2.0]
    cfg["body"]["centre"] = [2.5, 1.0]
    cfg["body"]["gait"] = gait
    cfg["time"]["t_end"] = 0.05
    return cfg


def test_eel_gait_given_as_five_parameters_equals_the_named_gait():
    import numpy as np

    from ib_solver.run.simulation import Simulation
    from kinematics.gaits import GAITS

    named = Simulation(_eel_cfg("G1"))
    named.run(progress=False)
    params = Simulation(_eel_cfg([float(x) for x in GAITS["G1"].params]))
    params.run(progress=False)
    for a, b in zip(named.velocity(), params.velocity(), strict=True):
        np.testing.assert_array_equal(a, b)


@pytest.mark.parametrize("gait, name", [([1.0, 2.0, 3.0], "body.gait"),
                                        ([1.0, 2.0, 3.0, 4.0, float("nan")], "body.gait[4]"),
                                        ("G7", "body.gait")])
def test_bad_eel_gait_is_refused_by_name(gait, name):
    from undulate_shared.validation import ParameterError

    with pytest.raises(ParameterError, match=name.replace("[", r"\[").replace("]", r"\]")):
        validate(_eel_cfg(gait))
