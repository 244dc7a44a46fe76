"""Accuracy study of the kinematics package (prints the numbers quoted in reports).

* backbone: max error of (θ, x, y, θ_t, x_t, y_t) at t = 5.21 for G0 against an
  adaptive DOP853 reference (rtol 1e-12), n_fine = 16 ... 1024, observed order;
* α(G0) in each frame vs n_s and n_t (reference n_s = 1024, n_t = 128);
* chain mean over N link midpoints vs the continuum;
* lattice area/volume error vs h.

    python benchmarks/kin_accuracy.py     # ~1 min
"""

import math

import numpy as np
from scipy.integrate import quad, solve_ivp

from kinematics.alpha import alpha
from kinematics.backbone import midline
from kinematics.body import ibamr_eel_halfheight, ibamr_eel_halfwidth, lattice
from kinematics.curvature_law import GAITS, CurvatureLaw
from kinematics.frames import FRAMES


def reference(law, t, s_eval):
    def rhs(s, y):
        th, _, _, tht, _, _ = y
        k, kt = float(law.kappa(s, t)), float(law.kappa_t(s, t))
        return [k, math.cos(th), math.sin(th), kt, -math.sin(th) * tht, math.cos(th) * tht]

    return solve_ivp(rhs, (0, law.L), [0.0] * 6, method="DOP853", t_eval=s_eval,
                     rtol=1e-12, atol=1e-13).y


if __name__ == "__main__":
    law = CurvatureLaw(GAITS["G0"])
    s = np.linspace(0, 1, 9)
    ref = reference(law, 5.21, s)
    prev = None
    print("backbone vs DOP853 reference (t = 5.21, G0)")
    for n in (16, 32, 64, 128, 256, 512, 1024):
        m = midline(law, s, 5.21, n_fine=n)
        e = np.abs(np.array([m.theta, m.x, m.y, m.theta_t, m.x_t, m.y_t]) - ref).max()
        print(f"  n_fine={n:5d} max err {e:.3e}" + (f"  order {math.log2(prev / e):.2f}" if prev else ""))
        prev = e
    print("alpha(G0) vs resolution (relative to n_s=1024, n_t=128)")
    for fr in FRAMES:
        a_ref = alpha(GAITS["G0"], fr, n_s=1024, n_t=128)
        errs = {(ns, nt): abs(alpha(GAITS["G0"], fr, n_s=ns, n_t=nt) / a_ref - 1)
                for ns, nt in ((32, 16), (64, 16), (128, 32), (256, 64), (512, 64))}
        print(f"  {fr:14s} alpha={a_ref:.8f} " + " ".join(f"{k}:{v:.1e}" for k, v in errs.items()))
    cont = alpha(GAITS["G0"], "head", n_s=512, n_t=64)
    print("chain mean vs continuum (head frame): " + " ".join(
        f"N={n}:{abs(alpha(GAITS['G0'], 'head', n_s=512, n_t=64, n_body=n) / cont - 1):.2e}"
        for n in (10, 20, 40, 80, 160)))
    A = quad(lambda x: 2 * ibamr_eel_halfwidth(x, 1.0), 0, 1, points=[0.04], limit=200)[0]
    V = quad(lambda x: math.pi * ibamr_eel_halfwidth(x, 1.0) * ibamr_eel_halfheight(x, 1.0), 0, 1,
             points=[0.04], limit=200)[0]
    print(f"IBAMR eel area {A:.6f} L^2, volume {V:.6e} L^3; lattice relative errors:")
    for h in (0.01, 0.005, 0.0025, 0.00125):
        a2 = lattice(1.0, h, 2).n_pts * h**2
        v3 = lattice(1.0, h, 3).n_pts * h**3 if h >= 0.0025 else float("nan")
        print(f"  h={h:.5f}: 2D {abs(a2 / A - 1):.2e}   3D {abs(v3 / V - 1):.2e}")
