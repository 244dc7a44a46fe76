"""Advection kernels: the row-wise, select-based kernels of ``ib_solver.fluid.advection`` vs
the index-per-element, branching kernels they replaced (the baseline, kept here).

Both compute all ``dim**2`` flux sweeps of one advection term on the same random padded
velocity field in this process, through :func:`ib_solver.fluid.advection.advection_term`
(the baseline with the module's serial kernels swapped for the ones kept here,
:func:`baseline_kernels`); the script checks that the two give bit-identical terms for
every scheme, then times them interleaved in ``--repeats`` rounds (the order rotated,
``timing.interleaved``) and prints the medians, the fastest rounds and their ratios for
the default Koren scheme, serial builds.

    python benchmarks/bench_advection_kernel.py [--dim 3 --n 128] [--repeats 21] [--json]
"""

import argparse
import contextlib

import numba
import numpy as np
from timing import fastest, interleaved, medians

import ib_solver.fluid.advection as advection
from ib_solver.fields import G
from ib_solver.fluid.advection import SCHEMES, advection_term
from undulate_shared.cli import emit


# ---- baseline: the kernels before the row-wise rewrite ---------------------------
@numba.njit(cache=True, inline="always")
def _reconstruct_branching(qm, q0, qp, qpp, a, scheme):
    if scheme == 0:
        return 0.5 * (q0 + qp)
    if a >= 0.0:
        c, d1, d2 = q0, q0 - qm, qp - q0
    else:
        c, d1, d2 = qp, qp - qpp, q0 - qp
    if scheme == 1:
        return c + d1 / 6.0 + d2 / 3.0
    if d1 * d2 <= 0.0:
        return c
    s = abs(d1)
    t = abs(d2)
    if t < s:
        s = t
    t = abs(d1 + 2.0 * d2) / 6.0
    if t < s:
        s = t
    return c + s if d1 > 0.0 else c - s


@numba.njit(cache=True)
def _face_flux_indexed(q, uj, F, ax, d, scheme, g0, g):
    n0, n1, n2 = F.shape
    e0, e1, e2 = int(ax == 0), int(ax == 1), int(ax == 2)
    d0, d1, d2 = int(d == 0), int(d == 1), int(d == 2)
    for ij in range(n0 * n1):
        i = ij // n1
        j = ij - i * n1
        I = i + g0 - e0
        J = j + g - e1
        for k in range(n2):
            K = k + g - e2
            qm = q[I - e0, J - e1, K - e2]
            q0 = q[I, J, K]
            qp = q[I + e0, J + e1, K + e2]
            qpp = q[I + 2 * e0, J + 2 * e1, K + 2 * e2]
            if ax == d:
                a = 0.5 * (q0 + qp)
            else:
                a = 0.5 * (uj[I + e0 - d0, J + e1 - d1, K + e2 - d2] + uj[I + e0, J + e1, K + e2])
            F[i, j, k] = a * _reconstruct_branching(qm, q0, qp, qpp, a, scheme)


@numba.njit(cache=True)
def _add_flux_difference_indexed(F, out, ax, inv_h, assign):
    n0, n1, n2 = out.shape
    e0, e1, e2 = int(ax == 0), int(ax == 1), int(ax == 2)
    for ij in range(n0 * n1):
        i = ij // n1
        j = ij - i * n1
        for k in range(n2):
            v = (F[i + e0, j + e1, k + e2] - F[i, j, k]) * inv_h
            out[i, j, k] = v if assign else out[i, j, k] + v


BASELINE = (_face_flux_indexed, _add_flux_difference_indexed)


@contextlib.contextmanager
def baseline_kernels():
    """Within the block, :func:`ib_solver.fluid.advection.advection_term` (serial builds) and
    everything that calls it (an IB step: ``bench_ib_step.py``) run the baseline kernels: the
    module's ``face_flux`` and ``add_flux_difference`` are swapped for :data:`BASELINE` and
    restored on exit."""
    saved = advection.face_flux, advection.add_flux_difference
    advection.face_flux, advection.add_flux_difference = BASELINE
    try:
        yield
    finally:
        advection.face_flux, advection.add_flux_difference = saved


def advection_baseline(u_padded, scheme, h, out, work):
    """The advection term through the baseline kernels."""
    with baseline_kernels():
        return advection_term(u_padded, scheme, h, out=out, work=work)


# ------------------------------------------------------------------------------------


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--dim", type=int, choices=(2, 3), default=3)
    ap.add_argument("--n", type=int, nargs="+", default=None,
                    help="interior cells per axis (default 128^3 in 3D, 1024 x 512 in 2D)")
    ap.add_argument("--repeats", type=int, default=21, help="timed rounds (>= 1)")
    ap.add_argument("--json", action="store_true", help="print one JSON object")
    a = ap.parse_args(argv)
    n = a.n or ([128] * 3 if a.dim == 3 else [1024, 512])
    if len(n) != a.dim or min(n) < 4:
        ap.error(f"--n needs {a.dim} sizes, each >= 4 (got {n})")
    if a.repeats < 1:
        ap.error(f"--repeats must be >= 1 (got {a.repeats})")
    rng = np.random.default_rng(0)
    u = []
    for d in range(a.dim):
        shp = [m + 2 * G for m in n]
        shp[d] += 1
        u.append(rng.standard_normal(shp))
    out_b = [np.empty(tuple(m - 2 * G for m in c.shape)) for c in u]
    out_c = [np.empty_like(o) for o in out_b]
    work = np.empty(int(np.prod([m + 2 for m in n])))
    h = 1.0 / n[0]
    for scheme in SCHEMES:
        advection_baseline(u, scheme, h, out_b, work)
        advection_term(u, scheme, h, out=out_c, work=work)
        if not all(np.array_equal(x, y) for x, y in zip(out_b, out_c, strict=True)):
            raise SystemExit(f"advection kernels differ for scheme {scheme!r}")
    times = interleaved({"baseline": lambda: advection_baseline(u, "koren", h, out_b, work),
                         "rowwise": lambda: advection_term(u, "koren", h, out=out_c, work=work)},
                        a.repeats)
    med, best = medians(times), fastest(times)
    base, cand = med["baseline"], med["rowwise"]
    grid = "x".join(map(str, n))
    emit({"grid": n, "scheme": "koren", "bit_identical": True, "rounds": a.repeats,
          "baseline_s": base, "rowwise_s": cand, "ratio": base / cand,
          "baseline_fastest_s": best["baseline"], "rowwise_fastest_s": best["rowwise"],
          "ratio_fastest": best["baseline"] / best["rowwise"]},
         a.json, text=f"{grid} koren advection term, medians of {a.repeats} interleaved rounds: "
                      f"indexed/branching {base * 1e3:.1f} ms, row-wise/select {cand * 1e3:.1f} "
                      f"ms, ratio {base / cand:.2f} (fastest rounds: ratio "
                      f"{best['baseline'] / best['rowwise']:.2f}; bit-identical for "
                      f"{', '.join(SCHEMES)})")


if __name__ == "__main__":
    main()
