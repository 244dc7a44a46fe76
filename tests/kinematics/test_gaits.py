"""The gait registry kinematics.gaits: names, resolution, optimised and user gaits."""

import subprocess
import sys

import pytest

from kinematics import gaits
from kinematics.config import KinematicsConfig
from kinematics.curvature_law import PARAM_NAMES, Gait
from undulate_shared.validation import ParameterError

G0 = Gait(1.29, 0.52, 5.43, 4.28, 1.52)
G1 = Gait(1.51, 0.48, 5.74, 2.73, 1.44)
RESULTS = {"named_gaits": {"G2": {"params": dict(zip(PARAM_NAMES, (1.0, 2.0, 3.0, 4.0, 1.5),
                                                     strict=True)), "alpha": 0.2},
                           "Gglobal": {"params": dict(zip(PARAM_NAMES, (2.0, 1.0, 3.0, 4.0, 1.6),
                                                          strict=True)), "alpha": 0.3}}}


def test_names_are_the_named_gaits_in_canonical_order_then_the_extra_ones():
    assert gaits.names() == ["G0", "G1", "G2", "Gglobal"]
    assert list(gaits.NAMED_GAITS) == gaits.names()
    extra = {"Gz": [1, 1, 1, 1, 1.5], "Ga": [2, 2, 2, 2, 1.5]}
    assert gaits.names(extra) == ["G0", "G1", "G2", "Gglobal", "Gz", "Ga"]   # their order
    assert gaits.names(["Gz"]) == ["G0", "G1", "G2", "Gglobal", "Gz"]


def test_fixed_and_optimised_gaits():
    assert gaits.GAITS == {"G0": G0, "G1": G1}
    assert gaits.OPTIMISED_GAITS == ("G2", "Gglobal")
    assert [gaits.needs_optimisation(n) for n in gaits.names()] == [False, False, True, True]
    assert gaits.needs_optimisation("Gx", {"Gx": [1, 1, 1, 1, 1.5]}) is False
    assert gaits.is_named("Gglobal") and not gaits.is_named("Gx") and not gaits.is_named(None)


def test_needs_optimisation_refuses_an_unknown_name_listing_the_known_ones():
    with pytest.raises(ParameterError, match=r"gait must be one of G0, G1, G2, Gglobal; got 'G7'"):
        gaits.needs_optimisation("G7")


def test_resolve_by_name():
    assert gaits.resolve("G0") == G0
    assert gaits.resolve("G1") is gaits.GAITS["G1"]
    assert gaits.resolve("G2", RESULTS).params == (1.0, 2.0, 3.0, 4.0, 1.5)
    assert gaits.resolve("Gglobal", results=RESULTS).params == (2.0, 1.0, 3.0, 4.0, 1.6)


def test_resolve_by_five_numbers_mapping_or_gait():
    assert gaits.resolve([1.51, 0.48, 5.74, 2.73, 1.44]) == G1
    assert gaits.resolve((1, 2, 3, 4, 1.5)) == Gait(1, 2, 3, 4, 1.5)
    assert gaits.resolve(dict(zip(PARAM_NAMES, G0.params, strict=True))) == G0
    g = Gait(1, 1, 1, 1, 1.5)
    assert gaits.resolve(g) is g


@pytest.mark.parametrize("bad, match", [
    ([1, 2, 3, 4], "5 parameters"),
    ({"K0": 1, "K1": 1}, "missing: K2, K3, tau_tail"),
    ([1, 1, 1, 1, 1.9], "tau_tail"),
    (3.0, "five numbers"),
])
def test_resolve_refuses_bad_parameters_by_name(bad, match):
    with pytest.raises(ParameterError, match=match):
        gaits.resolve(bad)


def test_optimised_gait_without_results_names_results():
    for name in ("G2", "Gglobal"):
        with pytest.raises(ParameterError, match=f"{name}.*results="):
            gaits.resolve(name)
        with pytest.raises(ParameterError, match="results"):
            gaits.get_gait(name)


def test_optimised_gait_missing_from_the_results():
    local_only = {"named_gaits": {"G2": RESULTS["named_gaits"]["G2"]}}
    with pytest.raises(ParameterError, match="'Gglobal' not in the optimisation results"):
        gaits.resolve("Gglobal", local_only)
    with pytest.raises(ParameterError, match="one of G2, Gglobal"):
        gaits.optimised_gait("G0", RESULTS)


def test_optimised_gait_from_a_results_file(tmp_path):
    from kinematics.io import write_optimise_results

    res = {"frame": "head", "local": RESULTS["named_gaits"]["G2"], "global": None,
           "named_gaits": {"G2": RESULTS["named_gaits"]["G2"]}}
    write_optimise_results(res, tmp_path / "optimise.json", tmp_path / "optimise.h5")
    assert gaits.resolve("G2", tmp_path / "optimise.json") == Gait(1.0, 2.0, 3.0, 4.0, 1.5)
    assert gaits.get_gait("G2", str(tmp_path / "optimise.h5")) == Gait(1.0, 2.0, 3.0, 4.0, 1.5)


def test_extra_gait_resolution():
    extra = {"Gx": [1, 2, 3, 4, 1.5], "Gy": dict(zip(PARAM_NAMES, G1.params, strict=True))}
    assert gaits.resolve("Gx", extra=extra) == Gait(1, 2, 3, 4, 1.5)
    assert gaits.resolve("Gy", extra=extra) == G1
    assert gaits.user_gaits(extra) == {"Gx": Gait(1, 2, 3, 4, 1.5), "Gy": G1}
    assert list(gaits.user_gaits(extra)) == ["Gx", "Gy"]
    assert gaits.user_gaits(None) == {}
    everything = gaits.resolve_all(RESULTS, extra)
    assert list(everything) == gaits.names(extra)
    assert everything["G0"] == G0 and everything["Gx"] == Gait(1, 2, 3, 4, 1.5)


def test_unknown_name_lists_the_named_and_extra_gaits():
    with pytest.raises(ParameterError, match=r"one of G0, G1, G2, Gglobal, Gx or five numbers"):
        gaits.resolve("Gq", extra={"Gx": [1, 2, 3, 4, 1.5]})
    with pytest.raises(ParameterError, match=r"one of G0, G1, G2, Gglobal; got 'Gx'"):
        gaits.get_gait("Gx")     # named gaits only


@pytest.mark.parametrize("name", ["G0", "G1", "G2", "Gglobal"])
def test_reserved_extra_name_is_refused(name):
    extra = {name: [1, 1, 1, 1, 1.5]}
    pattern = rf"kinematics\.extra_gaits: '{name}' is a reserved gait name"
    with pytest.raises(ParameterError, match=pattern):
        gaits.user_gaits(extra)
    with pytest.raises(ParameterError, match=pattern):
        gaits.names(extra)
    with pytest.raises(ParameterError, match=pattern):
        KinematicsConfig.from_dict({"extra_gaits": extra})


def test_bad_extra_gaits_name_the_config_key_and_the_gait():
    with pytest.raises(ParameterError, match=r"kinematics\.extra_gaits\['Gx'\].*tau_tail"):
        gaits.user_gaits({"Gx": [1, 1, 1, 1, 1.9]})
    with pytest.raises(ParameterError, match=r"kinematics\.extra_gaits must be a mapping"):
        gaits.user_gaits([[1, 1, 1, 1, 1.5]])
    with pytest.raises(ParameterError, match=r"kinematics\.extra_gaits: gait names must be"):
        gaits.user_gaits({7: [1, 1, 1, 1, 1.5]})
    with pytest.raises(ParameterError, match=r"kinematics\.extra_gaits: gait 'Gx' is given twice"):
        gaits.names(["Gx", "Gx"])


def test_config_section_asks_the_registry():
    kc = KinematicsConfig.from_dict({"extra_gaits": {"Gx": [1, 2, 3, 4, 1.5]}})
    assert kc.gait_names() == ["G0", "G1", "G2", "Gglobal", "Gx"]
    assert kc.gaits_from(RESULTS) == gaits.resolve_all(RESULTS, {"Gx": [1, 2, 3, 4, 1.5]})


def test_curvature_law_no_longer_defines_the_gaits():
    from kinematics import curvature_law

    for name in ("GAITS", "OPTIMISED_GAITS", "get_gait"):
        assert not hasattr(curvature_law, name), name


def test_curvature_law_does_not_import_the_registry():
    code = ("import sys, kinematics.curvature_law; "
            "sys.exit('kinematics.gaits' in sys.modules)")
    assert subprocess.run([sys.executable, "-c", code]).returncode == 0
