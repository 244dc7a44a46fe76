"""The midline figure says what its colours mean."""

import pytest

from kinematics.curvature_law import CurvatureLaw
from kinematics.gaits import get_gait
from kinematics.plots import midline_figure


@pytest.mark.parametrize("n_lines", [1, 4, 8])
def test_midline_colours_have_a_labelled_colour_bar(n_lines):
    law = CurvatureLaw(get_gait("G0"), 1.0, 1.0, ramp=True)
    fig = midline_figure(law, "G0", ("head", "momentum-free"), n_lines)
    cbar = [a for a in fig.axes if a.get_label() == "<colorbar>"]
    assert len(cbar) == 1 and cbar[0].get_ylabel().startswith("t f")
    ticks = [float(t.get_text()) for t in cbar[0].get_yticklabels()]
    # ticks at the midlines' times, from t f = 5 (the ramp's default start) on
    assert ticks[0] == 5.0 and all(5.0 <= t < 6.0 for t in ticks) and len(ticks) <= 5
