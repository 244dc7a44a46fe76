"""Ranks and Kendall's tau on inputs with known answers."""

import numpy as np
import pytest

from comparison import ranking


def test_ranks_one_is_largest():
    assert ranking.ranks([0.1, 0.5, 0.3]).tolist() == [3, 1, 2]
    assert ranking.ranks([1.0, np.nan, 2.0]).tolist() == [2, 0, 1]


@pytest.mark.parametrize(
    "a,b,tau",
    [
        ([1, 2, 3, 4], [10, 20, 30, 40], 1.0),
        ([1, 2, 3, 4], [4, 3, 2, 1], -1.0),
        ([1, 2, 3, 4], [1, 2, 4, 3], 1 - 4 * 1 / 12),  # one discordant pair of six
        ([1, 2, 3, 4, 5], [2, 1, 4, 3, 5], 1 - 4 * 2 / 20),  # two of ten
    ],
)
def test_kendall_tau_known_values(a, b, tau):
    assert ranking.kendall_tau(a, b) == pytest.approx(tau, abs=1e-12)


def test_kendall_tau_drops_nan_and_needs_two():
    assert ranking.kendall_tau([1, 2, np.nan], [1, 2, 3]) == pytest.approx(1.0)
    assert np.isnan(ranking.kendall_tau([1, np.nan], [1, 2]))


def test_discordant_pairs_and_beats():
    names = ["G0", "G1", "G2"]
    a = np.array([0.1, 0.2, 0.3])
    b = np.array([0.1, 0.3, 0.2])
    assert ranking.discordant_pairs(names, a, b) == [("G1", "G2")]
    assert ranking.beats(names, b, "G1", "G2") is True
    assert ranking.beats(names, a, "G1", "G2") is False
    assert ranking.beats(names, a, "G1", "Gx") is None
