"""α of named gaits in every frame (the ``alpha_table`` artefact)."""

from __future__ import annotations

from kinematics.alpha import AlphaSettings, alpha_all_frames
from kinematics.curvature_law import PARAM_NAMES, CurvatureLaw, Gait
from kinematics.frames import FRAMES


def alpha_table(gaits: dict[str, Gait], L: float = 1.0, f: float = 1.0, ramp: bool = True,
                n_s: int = 512, n_t: int = 64, n_chain: int = 40,
                mass: str = "uniform") -> list[dict]:
    """One row per (gait, frame): the parameters, ``alpha`` (continuum body mean)
    and ``alpha_chain`` (mean over ``n_chain`` link midpoints), units L f;
    ``mass`` is the mass model of the frames (:class:`AlphaSettings`)."""
    rows = []
    cont = AlphaSettings(n_s=n_s, n_t=n_t, n_contact=n_s, mass=mass)
    chain = AlphaSettings(n_s=n_s, n_t=n_t, n_body=n_chain, n_contact=n_s, mass=mass)
    for name, g in gaits.items():
        law = CurvatureLaw(g, L, f, ramp)
        a = alpha_all_frames(law, cont)
        ac = alpha_all_frames(law, chain)
        for fr in FRAMES:
            row = {"gait": name, **dict(zip(PARAM_NAMES, g.params, strict=True))}
            row.update(frame=fr, alpha=a[fr], alpha_chain=ac[fr], n_chain=n_chain)
            rows.append(row)
    return rows
