"""What a reader of the comparison's figures relies on: labels, scales, crops (synthetic data)."""

import numpy as np
import pytest

from comparison import plots


def _series(t_end, U, n=200):
    tf = np.linspace(0.0, t_end, n)
    return {"tf": tf, "U": U * (1 - np.exp(-tf)), "V": 0.1 * U * np.sin(2 * np.pi * tf)}


def test_fig10_gives_each_model_its_own_axes():
    resolved = {"G0": _series(10.0, 0.5), "G1": _series(10.0, 0.7)}
    reduced = {"G0": _series(50.0, 0.01), "G1": _series(50.0, 0.05)}
    fig = plots.fig10(resolved, reduced, 64)
    ax = np.array(fig.axes).reshape(2, 2)
    assert ax[0, 0].get_xlim()[1] == pytest.approx(10.0, rel=0.1)
    assert ax[0, 1].get_xlim()[1] == pytest.approx(50.0, rel=0.1)
    # the chain's speeds fill its own axis instead of lying flat on the resolved one
    assert ax[0, 1].get_ylim()[1] < 0.1 < ax[0, 0].get_ylim()[1]
    assert "64 cells per L" in ax[0, 0].get_title()
    labels = [t.get_text() for t in fig.legends[0].get_texts()]
    assert labels == ["G0", "G1", "time span of the resolved runs"]


def test_fig10_without_reduced_runs_has_one_column():
    fig = plots.fig10({"G0": _series(10.0, 0.5)}, {}, 64)
    assert len(fig.axes) == 2


def _snapshot(vortex_x, strength, time=5.00039):
    """A periodic 8 L x 4 L box at 32 cells per L, a body at x = 1-2, one vortex."""
    h = 1.0 / 32
    x = h * (np.arange(256) + 0.5)
    y = h * (np.arange(128) + 0.5)
    X, Y = np.meshgrid(x, y, indexing="ij")
    xc, yc = x[np.argmin(abs(x - vortex_x))], y[np.argmin(abs(y - 2.0))]  # peak on a cell
    w = strength * np.exp(-((X - xc) ** 2 + (Y - yc) ** 2) / 0.05**2)
    pts = np.stack([np.linspace(1.0, 2.0, 20), np.full(20, 2.0), np.zeros(20)], axis=1)
    return {"data": w, "origin": np.array([x[0], y[0]]), "spacing": h, "time": time,
            "points": pts}


def test_fig11_is_cropped_scaled_to_the_data_and_labelled():
    snaps = {"G0": _snapshot(3.0, 20.0), "G1": _snapshot(2.5, 30.0)}
    fig = plots.fig11(snaps, 1.0, level=4.0)
    panels = [a for a in fig.axes if a.get_label() != "<colorbar>"]
    assert len(panels) == 2
    x0, x1 = panels[0].get_xlim()
    y0, y1 = panels[0].get_ylim()
    # body (x 1-2) and vortices (x 2.5, 3) inside, most of the 8 L x 4 L box out
    assert x0 <= 1.0 and x1 >= 3.0 and x1 - x0 < 4.0 and y1 - y0 < 2.0
    assert [a.get_title() for a in panels] == [
        "G0: t f = 5.00, largest |ω|/f = 20", "G1: t f = 5.00, largest |ω|/f = 30"]
    cbar = [a for a in fig.axes if a.get_label() == "<colorbar>"]
    assert len(cbar) == 1
    label = cbar[0].get_ylabel()
    assert label.startswith("ω / f") and "omega" not in label
    # scaled to the data (95th percentile of the strong cells, rounded up), not a fixed 10,
    # and the label says that the strongest cells saturate
    assert label.endswith("(colour limit ±25, largest 30)")


def test_fig11_with_a_fixed_limit_states_it():
    fig = plots.fig11({"G0": _snapshot(3.0, 20.0)}, 1.0, level=4.0, vmax=10.0)
    label = [a for a in fig.axes if a.get_label() == "<colorbar>"][0].get_ylabel()
    assert "±10" in label and "largest 20" in label


def test_crop_window_without_anything_to_show_is_the_domain():
    s = _snapshot(3.0, 0.0)
    s["points"] = np.empty((0, 3))
    x0, x1, y0, y1 = plots.crop_window({"G0": s}, 1.0, 4.0)
    assert x0 == pytest.approx(1 / 64) and x1 == pytest.approx(8 - 1 / 64)
    assert y0 == pytest.approx(1 / 64) and y1 == pytest.approx(4 - 1 / 64)


@pytest.mark.parametrize(("peak", "limit"), [(20.0, 20.0), (23.6, 25.0), (0.41, 0.5), (0.0, 1.0)])
def test_colour_limit_is_a_round_number_at_or_above_the_data(peak, limit):
    assert plots.colour_limit(np.array([peak, -peak, 0.0])) == pytest.approx(limit)


def test_convergence_figure_labels_grids_and_tolerance():
    conv = {"G0": ([64, 96, 128], [0.40, 0.44, 0.45]), "G1": ([64, 96, 128], [0.5, 0.55, 0.56])}
    fig = plots.convergence_figure(conv, 0.05, {"G0": 0.031, "G1": float("nan")})
    ax = fig.axes[0]
    assert [t.get_text() for t in ax.get_xticklabels()] == ["64", "96", "128"]
    assert ax.get_xticklabels(minor=True) == []
    assert "5 % convergence tolerance" in ax.get_title()
    assert [t.get_text() for t in ax.get_legend().get_texts()] == [
        "G0 (estimated error 3.1 %)", "G1"]
