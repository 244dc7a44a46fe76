"""Grid-convergence measures of a scalar computed at several resolutions.

With values ``f_1, f_2, f_3`` on the three finest grids (``1`` finest) of
spacings ``h_1 < h_2 < h_3``, ratios ``r_21 = h_2/h_1``, ``r_32 = h_3/h_2``
and differences ``e_21 = f_2 - f_1``, ``e_32 = f_3 - f_2``, the observed
order ``p`` is the exponent for which ``f = f* + C h^p`` passes through the
three values, ``(h_3^p - h_2^p)/(h_2^p - h_1^p) = |e_32/e_21|`` (the GCI
procedure of Celik et al. 2008, J. Fluids Eng. 130, 078001; it reduces to
``ln(e_32/e_21)/ln r`` for a constant ratio ``r``), solved by Brent's method. Richardson's extrapolation is
``f_ext = f_1 + (f_1 - f_2)/(r_21^p - 1)`` and the fine-grid convergence index
``GCI = 1.25 |(f_1 - f_2)/f_1| / (r_21^p - 1)``. Oscillatory convergence
(``s < 0``) is flagged. The *tolerance test* used by the comparison (our
choice) bounds the error of the finest grid, not the change, and assumes
convergence no faster than first order, ``q = min(p, 1)`` (``q = 1`` when ``p``
is undefined): the immersed interface is first order, so a faster observed
order from a few coarse grids is not trusted (the resolved eel's 64/96/128
grids gave p = 1.88 for G2; a 192 grid then showed first order).  Each of the
two finest changes implies an error of the finest grid,

    E_21 = |f_1 - f_2| / (r_21^q - 1),
    E_32 = |f_2 - f_3| / (r_32^q - 1) / r_21^q     (grid 2's error carried to grid 1),

and ``error_estimate = max(E_21, E_32) / |f_1|`` (``E_21`` alone with two
grids).  The two agree for an exactly first-order sequence; the maximum guards
against a spuriously small last change, which a single change cannot reveal:
the Gglobal eel's 96 -> 128 change (2.2 %, so ``E_21`` = 6.6 %) was followed by
7.1 % from 128 to 192, while ``E_32`` from 64 -> 96 gave 26 %.  For
``r_21 = 1.5`` ``E_21`` is twice the change.

With four or more grids the comparison's test is instead the *least-squares
uncertainty* of :func:`grid_uncertainty` (after Eça & Hoekstra 2014, J. Comput.
Phys. 262, 104, adapted to a first-order method): a power law fitted to every
grid, with a safety factor of 1.25 when its order is near the expected one and
the fit is good, and 3 otherwise, plus the fit's scatter.  It uses every grid,
and it does not degenerate when the observed order of the three finest grids
does: on G0's 128-512 grids a 0.3 % change of the finest speed moved the
estimate above from 5 % to 3000 % and the uncertainty from 5.2 % to 6.8 %
(``VALIDATION.md``).
"""

from __future__ import annotations

import math

import numpy as np

from undulate_shared.validation import ParameterError, require_range


def observed_order(h, f) -> float:
    """Observed order from the three finest of ``(h_k, f_k)`` (NaN if undefined).

    Solves ``(h_3^p - h_2^p) / (h_2^p - h_1^p) = |e_32 / e_21|`` for ``p`` in
    ``[1e-3, 30]`` (Brent's method) -- the exact order of ``f = f* + C h^p``
    for any ratios, equivalent to the fixed point of Celik et al. (2008).
    """
    from scipy.optimize import brentq

    h = np.asarray(h, float)
    f = np.asarray(f, float)
    if h.size < 3 or h.shape != f.shape:
        raise ParameterError("observed_order needs at least three (h, f) pairs of equal length")
    o = np.argsort(h)[:3]
    (h1, h2, h3), (f1, f2, f3) = h[o] / h[o][0], f[o]
    e21, e32 = f2 - f1, f3 - f2
    if not np.all(np.isfinite([e21, e32])) or e21 == 0 or e32 == 0:
        return float("nan")
    R = abs(e32 / e21)

    def g(p):
        return math.log((h3**p - h2**p) / (h2**p - h1**p)) - math.log(R)

    lo, hi = 1e-3, 30.0
    glo, ghi = g(lo), g(hi)
    if glo * ghi > 0:
        return float("nan")
    return float(brentq(g, lo, hi, xtol=1e-14, rtol=1e-14))


def _trusted_order(order: float) -> float:
    return min(order, 1.0) if np.isfinite(order) and order > 0 else 1.0


def finest_error(resolutions, values, order: float = float("nan")) -> float:
    """``max(E_21, E_32) / |f_1|`` of the module docstring (``E_21`` alone with two grids).

    ``resolutions`` ascending with at least two entries; ``order`` the observed order
    (``q = min(order, 1)``, 1 if undefined).  NaN if ``f_1 = 0`` or a ratio is not > 1.
    """
    res = np.asarray(resolutions, float)
    val = np.asarray(values, float)
    if res.size < 2 or res.shape != val.shape:
        raise ParameterError("finest_error needs at least two (resolution, value) pairs")
    f1 = val[-1]
    r21 = res[-1] / res[-2]
    if f1 == 0 or not r21 > 1.0:
        return float("nan")
    q = _trusted_order(order)
    err = abs(f1 - val[-2]) / (r21**q - 1.0)
    if res.size >= 3:
        r32 = res[-2] / res[-3]
        if not r32 > 1.0:
            return float("nan")
        err = max(err, abs(val[-2] - val[-3]) / (r32**q - 1.0) / r21**q)
    return float(err / abs(f1))


def _fit_data(name: str, resolutions, values) -> tuple[np.ndarray, np.ndarray]:
    """Checked ``(resolutions, values)`` as float arrays, in ascending resolution."""
    res = np.asarray(resolutions, float)
    val = np.asarray(values, float)
    if res.shape != val.shape or res.ndim != 1 or np.any(res <= 0):
        raise ParameterError(f"{name} needs resolutions > 0 and one value per resolution")
    o = np.argsort(res, kind="stable")
    return res[o], val[o]


def _fit_summary(keys, res, val, limit, fitted, **extra) -> dict:
    """``limit``, ``error`` and ``residual`` of a fit, with ``extra``; every one of
    ``keys`` NaN if the limit is 0 or not finite."""
    if limit == 0 or not np.isfinite(limit):
        return dict.fromkeys(keys, float("nan"))
    finest = val[np.argmax(res)]
    return {**extra, "limit": float(limit), "error": float(abs(limit - finest) / abs(limit)),
            "residual": float(np.max(np.abs(val - fitted)) / abs(limit))}


def first_order_fit(resolutions, values) -> dict:
    """Least-squares fit of ``f = f* - C / N`` (first order in ``h = 1/N``) to every grid.

    The immersed interface is first order; where the observed order of three
    grids is swamped by small irregularities (the eel's per-period speeds wander
    by about 0.1 %, and a 0.2 % irregularity in a 2 % change moves the observed
    order far from 1), fitting the known order to all grids and reporting how
    well it fits is the more robust estimate.  Returns ``limit`` (``f*``), ``C``,
    ``error`` (``|f* - f_1| / |f*|``, the finest grid's error if the sequence is
    first order) and ``residual`` (the largest ``|f_k - fit_k| / |f*|``: how far
    the data are from first order); all NaN with fewer than three grids (two
    grids determine the fit exactly and test nothing).
    """
    keys = ("limit", "C", "error", "residual")
    res, val = _fit_data("first_order_fit", resolutions, values)
    if res.size < 3:
        return dict.fromkeys(keys, float("nan"))
    _, limit, fitted = _power_law(res, val, np.ones_like(res), order=1.0)
    C = (limit - fitted[0]) * res[0]          # fitted = limit - C / N
    return _fit_summary(keys, res, val, limit, fitted, C=float(C))


ORDER_RANGE = (0.05, 8.0)


def power_law_fit(resolutions, values) -> dict:
    """Least-squares fit of ``f = f* + C h^p`` with ``h = 1/N`` to every grid, ``p`` free.

    A check of :func:`first_order_fit`'s assumption: with four or more grids the
    observed order comes from all of them, not from the three finest alone (it is
    still sensitive to irregular grids: ``0.79 - 13.8/N`` at N = 128, 192, 256,
    384 with misfits +0.0015, -0.0010, -0.0015, +0.0012 gives 0.71, the three
    finest 0.51).  For each ``p`` the fit is linear in ``(f*, C)``; ``p``
    minimises the sum of squared misfits on ``ORDER_RANGE`` (a scan of 97 orders,
    then Brent's method in the best bracket; a ``p`` at a bound means the best fit
    lies outside the range).  Returns ``order``, ``limit``, ``error`` (``|f* - f_1| / |f*|``) and
    ``residual`` (the largest misfit relative to ``|f*|``); all NaN with fewer
    than four distinct grids (three determine the fit exactly).
    """
    keys = ("order", "limit", "error", "residual")
    res, val = _fit_data("power_law_fit", resolutions, values)
    if np.unique(res).size < 4:
        return dict.fromkeys(keys, float("nan"))
    p, limit, fitted = _power_law(res, val, np.ones_like(res))
    return _fit_summary(keys, res, val, limit, fitted, order=p)


def _power_law(res, val, w, order: float | None = None) -> tuple[float, float, np.ndarray]:
    """Weighted least-squares fit of ``f* + C h^p`` (``h = 1/N``): ``(p, f*, fitted)``.

    ``w`` are the weights of the squared misfits; ``order`` fixes ``p``, else it
    minimises the weighted misfit on ``ORDER_RANGE`` (see :func:`power_law_fit`).
    """
    from scipy.optimize import minimize_scalar

    x = res.min() / res                       # h / h_max, in (0, 1]
    scale = max(float(np.max(np.abs(val))), 1e-300)
    sw = np.sqrt(w)

    def linear_fit(p):
        A = np.column_stack([np.ones_like(x), x**p])
        coef, *_ = np.linalg.lstsq(A * sw[:, None], val / scale * sw, rcond=None)
        return A @ coef * scale, coef[0] * scale

    def misfit(p):
        return float(np.sum(w * (linear_fit(p)[0] - val)**2))

    if order is None:
        # coarse scan (the misfit can have several minima in p), then Brent in the best bracket
        ps = np.geomspace(*ORDER_RANGE, 97)
        k = int(np.argmin([misfit(q) for q in ps]))
        lo, hi = ps[max(k - 1, 0)], ps[min(k + 1, ps.size - 1)]
        order = float(minimize_scalar(misfit, bounds=(lo, hi), method="bounded",
                                      options={"xatol": 1e-12}).x)
    fitted, limit = linear_fit(order)
    return float(order), float(limit), fitted


#: Orders trusted by :func:`grid_uncertainty`: ``ORDER_BAND[0] <= p < expected_order +
#: ORDER_BAND[1]`` (Eça & Hoekstra's 0.5 <= p < 2.1 for a second-order method).
ORDER_BAND = (0.5, 0.1)


def grid_uncertainty(resolutions, values, expected_order: float = 1.0) -> dict:
    """Numerical uncertainty of the finest grid's value from a fit to every grid.

    The procedure of Eça & Hoekstra (2014, J. Comput. Phys. 262, 104), with
    their fixed-order fallback fits reduced to the first-order one of a
    first-order method.  With ``n >= 4`` grids, ``h_i = 1/N_i``:

    1. Fit ``f* + C h^p`` with ``p`` free, once with equal weights and once with
       weights proportional to ``N_i``; keep the fit of the smaller standard
       deviation ``sigma = sqrt(n / (n - 3) sum_i w_i (f_i - fit_i)^2)``
       (weights summing to 1).
    2. If ``0.5 <= p < expected_order + 0.1`` the error is ``eps = |f_1 - f*|``
       of that fit.  Otherwise (slower than 0.5, or faster than the method's
       order, which is not trusted) it is that of the fit with ``p`` fixed at
       ``expected_order`` (the better weighted of the two, ``n - 2`` degrees of
       freedom).
    3. Data range ``Delta = (max f - min f) / (n - 1)``.  Safety factor
       ``Fs = 1.25`` if ``p`` was in the band of step 2 and ``sigma < Delta``,
       else 3.
    4. ``U = Fs eps + sigma + |f_1 - fit_1|`` if ``sigma < Delta``, else
       ``U = 3 sigma / Delta (eps + sigma + |f_1 - fit_1|)``.

    Returns ``uncertainty`` (``U / |f_1|``), ``error`` (``eps / |f_1|``),
    ``order`` (the free fit's ``p``), ``fit_order`` (the order used for ``eps``),
    ``limit`` (that fit's ``f*``), ``sigma`` and ``data_range`` (relative to
    ``|f_1|``), ``safety_factor`` and ``weighted``; all NaN (``weighted`` False)
    with fewer than four distinct grids or ``f_1 = 0``.  Equal values give 0.
    """
    keys = ("uncertainty", "error", "order", "fit_order", "limit", "sigma", "data_range",
            "safety_factor")
    res, val = _fit_data("grid_uncertainty", resolutions, values)
    if not expected_order > 0:
        raise ParameterError(f"expected_order must be > 0, got {expected_order}")
    n = res.size
    f1 = val[-1]
    nan = {**dict.fromkeys(keys, float("nan")), "weighted": False}
    if np.unique(res).size < 4 or f1 == 0 or not np.all(np.isfinite(val)):
        return nan
    delta = float(val.max() - val.min()) / (n - 1)
    if delta == 0.0:
        return {"uncertainty": 0.0, "error": 0.0, "order": float("nan"),
                "fit_order": float("nan"), "limit": float(f1), "sigma": 0.0, "data_range": 0.0,
                "safety_factor": 1.25, "weighted": False}
    weights = (np.full(n, 1.0 / n), res / res.sum())

    def best(order, n_params):
        fits = []
        for weighted, w in enumerate(weights):
            p, limit, fitted = _power_law(res, val, w, order)
            sigma = math.sqrt(n / (n - n_params) * float(np.sum(w * (val - fitted)**2)))
            fits.append((sigma, p, limit, fitted, bool(weighted)))
        return min(fits, key=lambda a: a[0])

    sigma, p, limit, fitted, weighted = best(None, 3)
    in_band = ORDER_BAND[0] <= p < expected_order + ORDER_BAND[1]
    fit_order = p
    if not in_band:
        sigma, fit_order, limit, fitted, weighted = best(expected_order, 2)
    eps = abs(f1 - limit)
    tail = abs(f1 - fitted[-1])
    if sigma < delta:
        fs = 1.25 if in_band else 3.0
        U = fs * eps + sigma + tail
    else:
        fs = 3.0
        U = 3.0 * sigma / delta * (eps + sigma + tail)
    a = abs(f1)
    return {"uncertainty": float(U / a), "error": float(eps / a), "order": p,
            "fit_order": fit_order, "limit": limit, "sigma": float(sigma / a),
            "data_range": float(delta / a), "safety_factor": fs, "weighted": weighted}


def criterion_test(error_estimate: float, uncertainty: float, tolerance: float) -> dict:
    """``criterion`` and ``converged`` of :func:`study`: the least-squares
    ``uncertainty`` when it is defined (four or more grids), else ``error_estimate``."""
    if np.isfinite(uncertainty):
        return {"criterion": "least-squares uncertainty", "converged": bool(uncertainty <= tolerance)}
    return {"criterion": "two finest changes",
            "converged": bool(np.isfinite(error_estimate) and error_estimate <= tolerance)}


def study(resolutions, values, tolerance: float) -> dict:
    """Convergence summary of ``values`` computed at ``resolutions`` (cells per L).

    Returns
    -------
    dict with ``resolutions``, ``values`` (ascending resolution), ``finest``
    (value on the finest grid), ``rel_change`` (two finest), ``order``
    (observed, NaN with fewer than 3 grids), ``oscillatory``, ``extrapolated``,
    ``gci``, ``error_estimate`` (:func:`finest_error`), ``uncertainty``,
    ``uncertainty_order``, ``uncertainty_safety_factor`` (:func:`grid_uncertainty`,
    four or more grids), ``tolerance``, ``criterion`` and ``converged``:
    ``uncertainty <= tolerance`` with four or more grids (``criterion`` =
    ``"least-squares uncertainty"``), else ``error_estimate <= tolerance``
    (``"two finest changes"``); and the first-order fit to every grid,
    ``fit_limit``, ``fit_error``, ``fit_residual`` (:func:`first_order_fit`), and
    the free-order fit to every grid, ``lsq_order``, ``lsq_limit``, ``lsq_error``
    (:func:`power_law_fit`, four or more grids), both reported only.
    """
    res, val = _fit_data("study", resolutions, values)
    out = {"resolutions": res.tolist(), "values": val.tolist(), "finest": float(val[-1]),
           "tolerance": float(tolerance)}
    if res.size >= 2:
        rel = abs(val[-1] - val[-2]) / abs(val[-1]) if val[-1] != 0 else float("inf")
    else:
        rel = float("nan")
    out["rel_change"] = float(rel)
    p = observed_order(1.0 / res, val) if res.size >= 3 else float("nan")
    out["order"] = p
    out["oscillatory"] = bool(res.size >= 3 and (val[-1] - val[-2]) * (val[-2] - val[-3]) < 0)
    if np.isfinite(p) and p > 0:
        r21 = res[-1] / res[-2]
        out["extrapolated"] = float(val[-1] + (val[-1] - val[-2]) / (r21**p - 1))
        out["gci"] = float(1.25 * abs((val[-1] - val[-2]) / val[-1]) / (r21**p - 1))
    else:
        out["extrapolated"] = float("nan")
        out["gci"] = float("nan")
    err = finest_error(res, val, p) if res.size >= 2 else float("nan")
    out["error_estimate"] = err
    unc = grid_uncertainty(res, val)
    out.update(uncertainty=unc["uncertainty"], uncertainty_order=unc["fit_order"],
               uncertainty_safety_factor=unc["safety_factor"])
    out.update(criterion_test(err, unc["uncertainty"], tolerance))
    fit = first_order_fit(res, val)
    out.update(fit_limit=fit["limit"], fit_error=fit["error"], fit_residual=fit["residual"])
    lsq = power_law_fit(res, val)
    out.update(lsq_order=lsq["order"], lsq_limit=lsq["limit"], lsq_error=lsq["error"])
    return out


def pair_constants(resolutions, values) -> list[float]:
    """``C = (f_{k+1} - f_k) / (1/N_k - 1/N_{k+1})`` of each pair of neighbouring grids
    (ascending ``N``): constant along a first-order sequence ``f = f* - C / N``."""
    res, val = _fit_data("pair_constants", resolutions, values)
    return [float((val[k + 1] - val[k]) / (1.0 / res[k] - 1.0 / res[k + 1]))
            for k in range(res.size - 1)]


def perturbed_uncertainty(resolutions, values, rel: float) -> list[dict]:
    """:func:`grid_uncertainty` with one value at a time moved by ``-rel`` and ``+rel``
    (relative): how far one value's own uncertainty (a per-period wander, a
    sequencing offset) carries into the finest grid's uncertainty.

    Rows ``{"resolution", "uncertainty_minus", "uncertainty_plus"}``, ascending ``N``.
    """
    rel = require_range("rel", rel, 0.0, 0.5, hi_open=True)
    res, val = _fit_data("perturbed_uncertainty", resolutions, values)
    rows = []
    for k in range(res.size):
        moved = []
        for sign in (-1.0, 1.0):
            v = val.copy()
            v[k] *= 1.0 + sign * rel
            moved.append(grid_uncertainty(res, v)["uncertainty"])
        rows.append({"resolution": float(res[k]), "uncertainty_minus": moved[0],
                     "uncertainty_plus": moved[1]})
    return rows


def pass_band(resolutions, values, next_resolution: float, tolerance: float,
              scan=(-0.05, 0.10), step: float = 1e-3, xtol: float = 1e-5) -> list[tuple[float, float]]:
    """Values of a run at ``next_resolution`` (finer than every grid) for which
    :func:`study` of all grids would call the finest grid converged to ``tolerance``.

    The candidate ``f_next = f_1 (1 + x)`` (``f_1`` the finest given value) is
    scanned over ``x`` in ``scan`` at ``step``, and each edge found is refined by
    bisection to ``xtol``.  Returns the intervals ``(x_lo, x_hi)`` that pass,
    relative to ``f_1``; an interval narrower than ``step`` can be missed, and an
    interval reaching an end of ``scan`` may extend beyond it.  Used to plan a
    fine run: what it must give for the study to pass.
    """
    res, val = _fit_data("pass_band", resolutions, values)
    if res.size < 1:
        raise ParameterError("pass_band needs at least one (resolution, value) pair")
    next_resolution = require_range("next_resolution", next_resolution, float(res.max()), None,
                                    lo_open=True)
    tolerance = require_range("tolerance", tolerance, 0.0, 1.0, lo_open=True, hi_open=True)
    lo = require_range("scan[0]", scan[0], -0.5, 0.5, lo_open=True, hi_open=True)
    hi = require_range("scan[1]", scan[1], lo, 0.5, lo_open=True, hi_open=True)
    step = require_range("step", step, 0.0, hi - lo, lo_open=True)
    xtol = require_range("xtol", xtol, 0.0, step, lo_open=True)
    f1 = float(val[np.argmax(res)])
    all_res = np.append(res, next_resolution)

    def passes(x: float) -> bool:
        return bool(study(all_res, np.append(val, f1 * (1.0 + x)), tolerance)["converged"])

    def edge(a: float, b: float, pa: bool) -> float:
        """The point between ``a`` (where ``passes`` is ``pa``) and ``b`` where it
        changes, to ``xtol``."""
        while b - a > xtol:
            m = 0.5 * (a + b)
            if passes(m) == pa:
                a = m
            else:
                b = m
        return 0.5 * (a + b)

    xs = np.linspace(lo, hi, int(round((hi - lo) / step)) + 1)
    ok = [passes(float(x)) for x in xs]
    bands, start = [], (float(xs[0]) if ok[0] else None)
    for k in range(1, xs.size):
        if ok[k] == ok[k - 1]:
            continue
        x = edge(float(xs[k - 1]), float(xs[k]), ok[k - 1])
        if ok[k]:
            start = x
        else:
            bands.append((start, x))
            start = None
    if start is not None:
        bands.append((start, float(xs[-1])))
    return bands
