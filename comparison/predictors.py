"""Cheap predictors of a gait's swimming speed (the ranking study, issue 27).

Every predictor is computed from the gait's curvature law (Eq. 55) alone, in seconds; a
larger value predicts a faster swimmer.  Speeds are in units of ``L f``, lengths of ``L``.

Kinematic (:func:`kinematic_predictors`, one midline evaluation):

* ``alpha_head``, ``alpha_com``, ``alpha_mf`` -- α of Eq. 24 in the head, centre-of-mass and
  momentum-free frames (:func:`kinematics.alpha.alpha_all_frames`), the frames' mass the 2D
  eel's (``ibamr2d``) unless ``ranking.alpha_mass`` says otherwise.
* ``eq24_mf`` -- Eq. 24 with Lighthill's coefficients (Eq. 9) of the 40 links of the matched
  chain (:func:`comparison.reduced.eel_chain`) on the momentum-free kinematics,
  ``U = sum(db_i <v_i phi_i>) / sum(b_par,i)`` (*ours*: the frame of a free body).
* ``tail_amplitude`` -- half the peak-to-peak lateral excursion of the tail in the
  momentum-free frame; ``tail_speed`` -- the rms lateral velocity of the tail there.
* ``U_strouhal`` -- ``2 A f / St*`` (``St* = ranking.strouhal``, 0.3 by default): the speed
  at which the tail's Strouhal number would be that of cruising swimmers; it orders the
  gaits as ``tail_amplitude`` does.
* ``wave_speed`` -- the backward wave's speed relative to the body, ``V_body`` of
  :func:`kinematics.wave.wave_speed` (the lateral-displacement crossings) on the
  momentum-free midline; without that module the curvature wave's ``L f / tau_tail``.  The slip ratio
  ``U / c`` needs the speed, so the table reports it for the resolved speed; as a predictor
  the wave speed stands for "the same slip on every gait".
* ``U0_ebt``, ``U_ebt`` -- Lighthill's large-amplitude elongated-body theory with recoil
  (:mod:`comparison.elongated_body`): the zero-thrust speed, and the speed where the
  reactive thrust balances Taylor's resistive axial force.

Chain-link model (:func:`chain_predictors`, one march per variant, ~5-20 CPU-s):
``U_chain_<variant>`` (the chain's own speed) and ``U24_chain_<variant>`` (Eq. 24 from the
chain's own motion with Lighthill's coefficients) for the variants

* ``taylor`` -- :func:`comparison.reduced.eel_chain` (cylinder links of radius ``w(s)``,
  masses ``~ a_i^2`` scaled to the 2D eel's total), Taylor's drag;
* ``lighthill`` -- the same chain with Lighthill's drag (Eq. 9);
* ``taylor2d`` -- Taylor's drag, links with the 2D body's mass and inertia distribution
  (``m_i = 2 rho w_i h``, ``I_i = m_i (h^2 + 4 w_i^2)/12``, a rectangle of width ``2 w_i``).
"""

from __future__ import annotations

import dataclasses
import logging
import time
from dataclasses import dataclass

import numpy as np

from kinematics.alpha import AlphaSettings, alpha_all_frames
from kinematics.curvature_law import CurvatureLaw, Gait
from reduced_model.params import ChainParams

from .config import ReducedSettings
from .elongated_body import ElongatedBodySettings, elongated_body, recoil_state

log = logging.getLogger("comparison")

CHAIN_VARIANTS = ("taylor", "lighthill", "taylor2d")


@dataclass(frozen=True)
class ChainParams2D(ChainParams):
    """A chain whose links carry the 2D body's mass: ``m_i = rho_f 2 a_i h`` (neutrally
    buoyant per unit span) and the inertia of a ``h x 2 a_i`` rectangle."""

    @property
    def m(self) -> np.ndarray:
        return self.rho_f * 2.0 * self.a * self.h

    @property
    def I(self) -> np.ndarray:  # noqa: E743
        return self.m * (self.h**2 + 4.0 * self.a**2) / 12.0


def wave_speed(law: CurvatureLaw, mass: str = "ibamr2d", n_s: int = 256,
               samples_per_period: int = 64) -> tuple[float, str]:
    """The backward wave's speed relative to the body (units of L f) and its source.

    With :mod:`kinematics.wave`: ``V_body`` of its crossing tracker on the momentum-free
    midline (recoil included; ``mass`` of the frame) over two periods after the ramp;
    without it the curvature wave's arclength speed ``L f / tau_tail``.
    """
    try:
        from kinematics import wave as _wave  # the crossing tracker (another helper's)
    except ImportError:
        return 1.0 / law.gait.tau_tail, "curvature"
    from kinematics.alpha import mass_density
    from kinematics.backbone import integrate_fine, quadrature_weights
    from kinematics.frames import to_frame

    t = (5.0 + np.arange(2 * samples_per_period + 1) / samples_per_period) / law.f
    fine = integrate_fine(law, t, n_s)
    m = quadrature_weights(fine.s) * mass_density(fine.s, law.L, mass)
    st = to_frame(fine, "momentum-free", m)
    wm = _wave.wave_speed(t, st.x, st.y, law.f, s=fine.s)
    return float(wm.V_body) / (law.L * law.f), "kinematics.wave"


def kinematic_predictors(gait: Gait, L: float = 1.0, f: float = 1.0,
                         alpha_settings: AlphaSettings | None = None,
                         ebt_settings: ElongatedBodySettings | None = None,
                         strouhal: float = 0.3, n_links: int = 40,
                         min_radius: float = 0.004) -> tuple[dict, dict]:
    """The kinematic predictors of one gait (module docstring) and their CPU cost (s)."""
    law = CurvatureLaw(gait, L, f, True)
    cost: dict[str, float] = {}
    vals: dict[str, float] = {}
    a_st = alpha_settings or AlphaSettings(n_s=256, n_t=64, mass="ibamr2d")
    t0 = time.process_time()
    al = alpha_all_frames(law, a_st)
    vals.update(alpha_head=al["head"], alpha_com=al["com"], alpha_mf=al["momentum-free"])
    c = (time.process_time() - t0) / 3
    cost.update(alpha_head=c, alpha_com=c, alpha_mf=c)

    eb = ebt_settings or ElongatedBodySettings()
    t0 = time.process_time()
    st = recoil_state(law, eb.n_s, eb.n_t, eb.t0_periods, eb.mass)
    yt = st.y[:, -1]
    vals["tail_amplitude"] = float(0.5 * (yt.max() - yt.min()) / L)
    vals["tail_speed"] = float(np.sqrt(np.mean(st.y_t[:, -1] ** 2)) / (L * f))
    vals["U_strouhal"] = 2.0 * vals["tail_amplitude"] / strouhal
    c = time.process_time() - t0
    cost.update(tail_amplitude=c, tail_speed=c, U_strouhal=c)

    t0 = time.process_time()
    vals["wave_speed"], src = wave_speed(law, eb.mass, eb.n_s)
    cost["wave_speed"] = time.process_time() - t0

    t0 = time.process_time()
    vals["eq24_mf"] = eq24_kinematic(law, n_links, min_radius, eb)
    cost["eq24_mf"] = time.process_time() - t0

    t0 = time.process_time()
    e = elongated_body(law, eb)
    vals.update(U0_ebt=e["U0"], U_ebt=e["U_ebt"])
    c = time.process_time() - t0
    cost.update(U0_ebt=c, U_ebt=c)
    vals["wave_source"] = src
    return vals, cost


def eq24_kinematic(law: CurvatureLaw, n_links: int, min_radius: float,
                   eb: ElongatedBodySettings) -> float:
    """Eq. 24 with the matched chain's Lighthill coefficients on the momentum-free midline
    at the link midpoints (units of L f, positive head first)."""
    from .reduced import eel_chain

    prm = eel_chain(ReducedSettings(N=n_links, min_radius=min_radius, drag="lighthill"),
                    law.L, law.f)
    bp, bl = prm.lighthill_coefficients()
    st = recoil_state(law, eb.n_s, eb.n_t, eb.t0_periods, eb.mass)
    s_mid = (np.arange(n_links) + 0.5) * law.L / n_links
    # the framed state is a rigid motion of the head-frame one: resample it along s by
    # linear interpolation of v and theta (n_s >> n_links)
    v = np.array([np.interp(s_mid, st.s, row) for row in st.y_t])
    th = np.array([np.interp(s_mid, st.s, row) for row in st.theta])
    vp = (v * th).mean(axis=0)
    return float(-np.sum((bp - bl) * vp) / np.sum(bl) / (law.L * law.f))


def chain_params(settings: ReducedSettings, variant: str, L: float = 1.0,
                 f: float = 1.0) -> ChainParams:
    """The chain of a variant (module docstring)."""
    from .reduced import eel_chain

    if variant not in CHAIN_VARIANTS:
        from undulate_shared.validation import ParameterError

        raise ParameterError(f"ranking.chain_variants[] must be one of {', '.join(CHAIN_VARIANTS)}"
                             f", got {variant!r}")
    drag = "lighthill" if variant == "lighthill" else "taylor"
    p = eel_chain(dataclasses.replace(settings, drag=drag), L, f)
    if variant == "taylor2d":
        kw = {fl.name: getattr(p, fl.name) for fl in dataclasses.fields(ChainParams) if fl.init}
        p = ChainParams2D(**kw)
    return p


def chain_predictors(gait: Gait, settings: ReducedSettings, variants=CHAIN_VARIANTS,
                     L: float = 1.0, f: float = 1.0) -> tuple[dict, dict, dict]:
    """``U_chain_<v>``, ``U24_chain_<v>`` per variant, their CPU cost (s), and run info."""
    from . import reduced

    vals, cost, info = {}, {}, {}
    for v in variants:
        t0 = time.process_time()
        prm = chain_params(settings, v, L, f)
        run = reduced.run_reduced(gait, dataclasses.replace(settings, drag=prm.drag), L, f,
                                  progress=False, params=prm)
        c = time.process_time() - t0
        vals[f"U_chain_{v}"] = float(run["U_mean"])
        vals[f"U24_chain_{v}"] = float(run["U_eq24"])
        cost[f"U_chain_{v}"] = cost[f"U24_chain_{v}"] = c
        info[v] = {"periods_run": run["periods_run"], "settled": bool(run["settled"]),
                   "U_method": run["U_method"], "kappa_error": run["kappa_error"],
                   "rho_body": run["rho_body"], "mass": float(prm.m.sum())}
    return vals, cost, info
