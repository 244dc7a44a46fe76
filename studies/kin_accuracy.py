"""Accuracy study of the kinematics package (prints the numbers quoted in reports).

* backbone: max error of (θ, x, y, θ_t, x_t, y_t) at t = 5.21 for G0 against an
  adaptive DOP853 reference (rtol 1e-12), n_fine = 16 ... 1024, observed order;
* α(G0) in each frame vs n_s and n_t (reference n_s = 1024, n_t = 128);
* chain mean over N link midpoints vs the continuum;
* lattice area/volume error vs h.

    python studies/kin_accuracy.py [--json]    # ~1 min
"""

import argparse
import math

import numpy as np
from scipy.integrate import quad, solve_ivp

from kinematics.alpha import alpha
from kinematics.backbone import midline
from kinematics.body import ibamr_eel_halfheight, ibamr_eel_halfwidth, lattice
from kinematics.curvature_law import CurvatureLaw
from kinematics.frames import FRAMES
from kinematics.gaits import GAITS
from undulate_shared.cli import emit


def reference(law, t, s_eval):
    def rhs(s, y):
        th, _, _, tht, _, _ = y
        k, kt = float(law.kappa(s, t)), float(law.kappa_t(s, t))
        return [k, math.cos(th), math.sin(th), kt, -math.sin(th) * tht, math.cos(th) * tht]

    return solve_ivp(rhs, (0, law.L), [0.0] * 6, method="DOP853", t_eval=s_eval,
                     rtol=1e-12, atol=1e-13).y


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--json", action="store_true", help="print one JSON object")
    a = ap.parse_args(argv)
    out, lines = {}, []
    law = CurvatureLaw(GAITS["G0"])
    s = np.linspace(0, 1, 9)
    ref = reference(law, 5.21, s)
    prev = None
    lines.append("backbone vs DOP853 reference (t = 5.21, G0)")
    out["backbone"] = []
    for n in (16, 32, 64, 128, 256, 512, 1024):
        m = midline(law, s, 5.21, n_fine=n)
        e = float(np.abs(np.array([m.theta, m.x, m.y, m.theta_t, m.x_t, m.y_t]) - ref).max())
        order = math.log2(prev / e) if prev else None
        out["backbone"].append({"n_fine": n, "max_error": e, "order": order})
        lines.append(f"  n_fine={n:5d} max err {e:.3e}" + (f"  order {order:.2f}" if prev else ""))
        prev = e
    lines.append("alpha(G0) vs resolution (relative to n_s=1024, n_t=128)")
    out["alpha"] = {}
    for fr in FRAMES:
        a_ref = alpha(GAITS["G0"], fr, n_s=1024, n_t=128)
        errs = {(ns, nt): abs(alpha(GAITS["G0"], fr, n_s=ns, n_t=nt) / a_ref - 1)
                for ns, nt in ((32, 16), (64, 16), (128, 32), (256, 64), (512, 64))}
        out["alpha"][fr] = {"reference": a_ref,
                            "rel_error": [{"n_s": k[0], "n_t": k[1], "rel_error": v}
                                          for k, v in errs.items()]}
        lines.append(f"  {fr:14s} alpha={a_ref:.8f} "
                     + " ".join(f"{k}:{v:.1e}" for k, v in errs.items()))
    cont = alpha(GAITS["G0"], "head", n_s=512, n_t=64)
    chain = {n: abs(alpha(GAITS["G0"], "head", n_s=512, n_t=64, n_body=n) / cont - 1)
             for n in (10, 20, 40, 80, 160)}
    out["chain_vs_continuum"] = [{"N": n, "rel_error": v} for n, v in chain.items()]
    lines.append("chain mean vs continuum (head frame): "
                 + " ".join(f"N={n}:{v:.2e}" for n, v in chain.items()))
    A = quad(lambda x: 2 * ibamr_eel_halfwidth(x, 1.0), 0, 1, points=[0.04], limit=200)[0]
    V = quad(lambda x: math.pi * ibamr_eel_halfwidth(x, 1.0) * ibamr_eel_halfheight(x, 1.0), 0, 1,
             points=[0.04], limit=200)[0]
    out["eel_area"], out["eel_volume"], out["lattice"] = A, V, []
    lines.append(f"IBAMR eel area {A:.6f} L^2, volume {V:.6e} L^3; lattice relative errors:")
    for h in (0.01, 0.005, 0.0025, 0.00125):
        a2 = abs(lattice(1.0, h, 2).n_pts * h**2 / A - 1)
        v3 = abs(lattice(1.0, h, 3).n_pts * h**3 / V - 1) if h >= 0.0025 else float("nan")
        out["lattice"].append({"h": h, "area_rel_error": a2, "volume_rel_error": v3})
        lines.append(f"  h={h:.5f}: 2D {a2:.2e}   3D {v3:.2e}")
    emit(out, a.json, text="\n".join(lines))


if __name__ == "__main__":
    main()
