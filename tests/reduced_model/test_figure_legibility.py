"""Light checks of what a reader sees in the reduced-model Figs. 2, 8 and 12 (issue 29)."""

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402

from reduced_model import analyses as rma  # noqa: E402
from reduced_model import targets  # noqa: E402

SMALL = {"N": 10, "periods": 2, "samples_per_period": 20, "rtol": 1e-4}


def test_fig2_legend_is_figure_level_and_readable():
    c, runs = targets.fig2_data({**SMALL, "amplitudes": [0.025, 0.035], "steady": False})
    fig = targets.plot_fig2(c, runs)
    try:
        assert all(ax.get_legend() is None for ax in fig.axes), "no legend inside a panel"
        assert len(fig.legends) == 1
        leg = fig.legends[0]
        assert len(leg.get_texts()) == 4
        assert min(t.get_fontsize() for t in leg.get_texts()) >= 9
        # below every panel: the legend's top edge is under the lowest axes' bottom edge
        fig.canvas.draw()
        leg_box = leg.get_window_extent()
        assert all(leg_box.y1 <= ax.get_window_extent().y0 for ax in fig.axes)
    finally:
        plt.close(fig)


def test_fig8_mode_ticks_are_integers():
    _, fig = rma.fig8({**SMALL, "n_modes": 4})
    try:
        ticks = fig.axes[0].get_xticks()
        assert list(ticks) == [1, 2, 3, 4]
        assert [t.get_text() for t in fig.axes[0].get_xticklabels()] == ["1", "2", "3", "4"]
    finally:
        plt.close(fig)


def test_fig12_legend_explains_open_and_filled_markers():
    _, fig = rma.fig12({**SMALL, "n_E": 2, "max_periods": 2, "n_harmonics": 2,
                        "method": "march"})
    try:
        assert len(fig.legends) == 1
        texts = [t.get_text() for t in fig.legends[0].get_texts()]
        assert any("filled" in t and "U/U" in t for t in texts)
        assert any("open" in t and "alpha" in t for t in texts)
        lines = fig.legends[0].get_lines()
        assert [ln.get_markerfacecolor() == "none" for ln in lines] == [False, True]
    finally:
        plt.close(fig)
