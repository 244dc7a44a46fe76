"""Speed of the body's travelling wave and the slip ratio, measured from midline samples.

Definitions
-----------
The *body wave speed* ``V`` is the speed at which the lateral undulation runs
backward (head to tail) **relative to the body**, measured along the swimming
axis. This is the ``V`` of Gray (1933), of Lighthill's elongated-body theory
(Lighthill 1960, J. Fluid Mech. 9:305; 1971, Proc. R. Soc. B 179:125), whose
mean thrust is proportional to ``V**2 - U**2`` (no thrust unless ``V > U``),
and of the fish-kinematics literature (Videler 1993, *Fish Swimming*, ch. 5;
Webb 1975), which calls

.. math::  \\text{slip ratio} = U / V

the ratio of the swimming speed ``U`` to that wave speed (below 1 for any
swimmer that makes net thrust by undulation). The wave's backward speed **in
the lab frame** (relative to the water at rest) is ``V_lab = V - U``; it is
positive exactly when the slip ratio is below 1. The speed along the body's
*arclength* ``V_s`` is also given: the curvature law's wave runs at
``V_s = L f / tau_tail`` in arclength, and for a body that is not straight the
axial ``V`` is the smaller (for a travelling tangent-angle wave of amplitude
``theta_0``, ``V = J_0(theta_0) V_s``; :func:`wave_speed`'s tests use it).

Measurement
-----------
Samples are the midline's lab-frame positions ``(x, y)`` at times ``t``,
arrays of shape ``(n_t, n_points)`` ordered head to tail, and the tail-beat
frequency ``f``. Over a window of whole periods (the last ``periods`` of the
record):

1. the swimming speed: ``U_vec`` the mean velocity of the midline points'
   centroid over the window, ``(C(t_1) - C(t_0)) / (t_1 - t_0)`` (``C``
   linearly interpolated to the window's ends; for periodic swimming every
   body point has this mean velocity);
2. the swimming axis: the unit vector ``e`` of the mean heading (the time mean,
   trapezoid rule over the window's samples, of the unit tail-to-head chord), ``n`` the normal to
   its left; the axis passes through the time-mean centroid ``C_bar`` and moves
   with ``U_vec``: ``C_ref(t) = C_bar + U_vec (t - t_bar)``;
3. at each sample the axial and lateral coordinates ``xi = (X - C_ref) . e``
   (body-relative, drift removed) and ``eta = (X - C_ref) . n`` (the lateral
   displacement about the swimming axis, recoil included);
4. the zero crossings of ``eta`` between neighbouring points (sign change,
   positions ``xi`` and arclength ``s`` linearly interpolated), restricted to
   the arclength range ``body_range`` (fractions of the body length);
5. each crossing at one sample is matched to the crossing of the same sense
   (``eta`` rising or falling from head to tail) nearest in ``s`` at the next
   sample if the two are each other's nearest and less than ``max_shift`` apart
   (tracks: a crossing appears at the head and leaves at the tail);
6. ``V = -sum(d xi) / sum(d t)`` over every matched pair (the tracked
   crossings' mean backward speed; for a periodic wave over whole periods it
   is the axial distance a crossing travels over the body divided by its
   transit time), ``V_s = sum(d s) / sum(d t)``, ``U = U_vec . e``,
   ``V_lab = V - U`` and ``slip_ratio = U / V``.

References
----------
Gray, J. (1933). Studies in animal locomotion I. J. Exp. Biol. 10:88-104.
Lighthill, M. J. (1960). Note on the swimming of slender fish. J. Fluid Mech. 9:305-317.
Videler, J. J. (1993). Fish Swimming. Chapman & Hall (slip = U/V).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from undulate_shared.validation import ParameterError, require_int, require_positive, require_range


@dataclass(frozen=True)
class WaveMeasure:
    """The body wave and the swimming speed over a window of whole periods.

    Attributes
    ----------
    U : swimming speed along the mean heading (m/s; positive head first).
    V_body : backward speed of the wave relative to the body along the axis (m/s).
    V_lab : backward speed of the wave in the lab frame, ``V_body - U`` (m/s).
    V_arclength : backward speed of the crossings along the body's arclength (m/s).
    slip_ratio : ``U / V_body`` (Gray; Lighthill; Videler).
    wavelength : body-frame wavelength along the axis ``V_body / f`` (m).
    heading : (2,) unit vector of the mean heading (tail to head).
    U_vec : (2,) mean velocity of the midline's centroid (m/s).
    t0, t1 : the window (s).   n_periods : whole periods in it.   frequency : f (Hz).
    n_tracks : crossing tracks seen.   n_steps : matched crossing steps summed over.
    """

    U: float
    V_body: float
    V_lab: float
    V_arclength: float
    slip_ratio: float
    wavelength: float
    heading: np.ndarray
    U_vec: np.ndarray
    t0: float
    t1: float
    n_periods: int
    frequency: float
    n_tracks: int
    n_steps: int

    def as_dict(self) -> dict:
        """JSON-ready mapping of every field."""
        return {k: (v.tolist() if isinstance(v, np.ndarray) else v)
                for k, v in self.__dict__.items()}


def _check(t, x, y):
    t = np.asarray(t, dtype=float)
    x = np.asarray(x, dtype=float)
    y = np.asarray(y, dtype=float)
    if t.ndim != 1 or t.size < 3:
        raise ParameterError(f"t must be a 1-D array of at least 3 times, got shape {t.shape}")
    if np.any(np.diff(t) <= 0):
        raise ParameterError("t must be strictly increasing")
    if x.ndim != 2 or x.shape != y.shape or x.shape[0] != t.size:
        raise ParameterError(f"x and y must have shape (n_t, n_points) = ({t.size}, n_points), "
                             f"got {x.shape} and {y.shape}")
    if x.shape[1] < 3:
        raise ParameterError(f"x: the midline needs at least 3 points, got {x.shape[1]}")
    if not (np.all(np.isfinite(t)) and np.all(np.isfinite(x)) and np.all(np.isfinite(y))):
        raise ParameterError("t, x and y must be finite")
    return t, x, y


def _window(t, frequency, periods):
    T = 1.0 / frequency
    span = t[-1] - t[0]
    n_max = int(np.floor(span / T + 1e-9))
    if n_max < 1:
        raise ParameterError(f"t: the samples span {span:.4g} s, less than one period "
                             f"1/f = {T:.4g} s")
    if periods is None:
        n = n_max
    else:
        n = require_int("periods", periods, 1, n_max)
    return t[-1] - n * T, t[-1], n


def _interp_rows(t, a, tq):
    """Rows of ``a`` (n_t, ...) linearly interpolated to time ``tq``."""
    k = int(np.clip(np.searchsorted(t, tq) - 1, 0, t.size - 2))
    w = (tq - t[k]) / (t[k + 1] - t[k])
    return (1 - w) * a[k] + w * a[k + 1]


def _trapezoid_weights(t):
    """Weights of the trapezoid rule on the samples ``t`` (s): time means over the window are
    exact for a periodic signal sampled uniformly over whole periods (up to aliasing)."""
    if t.size < 2:
        return np.ones(1)
    d = np.diff(t)
    w = np.zeros(t.size)
    w[:-1] += 0.5 * d
    w[1:] += 0.5 * d
    return w


def swimming_axis(t, x, y, frequency, periods=None):
    """The window, mean velocity and swimming axis of steps 1-2 of the module docstring.

    Returns
    -------
    dict with ``t0, t1, n_periods``, ``U_vec`` (2,), ``heading`` ``e`` (2,), ``normal`` ``n``
    (2,), ``C_bar`` (2,) and ``t_bar`` (s).
    """
    t, x, y = _check(t, x, y)
    frequency = require_positive("frequency", frequency)
    t0, t1, n = _window(t, frequency, periods)
    C = np.stack([x.mean(axis=1), y.mean(axis=1)], axis=1)          # (n_t, 2)
    U_vec = (_interp_rows(t, C, t1) - _interp_rows(t, C, t0)) / (t1 - t0)
    m = t >= t0 - 1e-12 * max(1.0, abs(t0))
    chord = np.stack([x[m, 0] - x[m, -1], y[m, 0] - y[m, -1]], axis=1)
    norm = np.linalg.norm(chord, axis=1)
    if np.any(norm == 0):
        raise ParameterError("x, y: the head and the tail coincide at some sample")
    tm = t[m]
    wts = _trapezoid_weights(tm)
    e = ((chord / norm[:, None]) * wts[:, None]).sum(axis=0)
    if np.linalg.norm(e) < 1e-6 * wts.sum():
        raise ParameterError("x, y: the mean heading is undefined (the chord turns round)")
    e = e / np.linalg.norm(e)
    C_bar = (C[m] * wts[:, None]).sum(axis=0) / wts.sum()
    t_bar = float((tm * wts).sum() / wts.sum())
    return {"t0": float(t0), "t1": float(t1), "n_periods": n, "U_vec": U_vec, "heading": e,
            "normal": np.array([-e[1], e[0]]), "C_bar": C_bar, "t_bar": t_bar,
            "mask": m}


def lateral_displacement(t, x, y, frequency, periods=None):
    """Axial ``xi`` and lateral ``eta`` coordinates (m) about the swimming axis (step 3).

    Parameters as :func:`wave_speed`. Returns ``(t_w, xi, eta, axis)`` for the samples in
    the window: ``t_w`` (n_w,), ``xi`` and ``eta`` (n_w, n_points), and the dict of
    :func:`swimming_axis`.
    """
    t, x, y = _check(t, x, y)
    ax = swimming_axis(t, x, y, frequency, periods)
    m = ax["mask"]
    tw = t[m]
    ref = ax["C_bar"][None, :] + ax["U_vec"][None, :] * (tw - ax["t_bar"])[:, None]
    dx = x[m] - ref[:, 0:1]
    dy = y[m] - ref[:, 1:2]
    e, nrm = ax["heading"], ax["normal"]
    return tw, dx * e[0] + dy * e[1], dx * nrm[0] + dy * nrm[1], ax


def crossings(xi, eta, s):
    """Zero crossings of ``eta`` along one midline sample (step 4).

    Parameters
    ----------
    xi, eta, s : (n_points,) axial coordinate, lateral displacement and arclength (m).

    Returns
    -------
    (xi_c, s_c, sense) arrays: interpolated positions and ``+1`` (eta rising from head to
    tail) or ``-1``; a sample exactly zero counts as non-negative.
    """
    pos = eta >= 0                       # a sample exactly zero counts as non-negative
    i = np.nonzero(pos[:-1] != pos[1:])[0]
    a, b = eta[i], eta[i + 1]
    w = a / (a - b)
    return (xi[i] + w * (xi[i + 1] - xi[i]), s[i] + w * (s[i + 1] - s[i]),
            np.where(pos[i + 1], 1, -1))


def _match(sa, ka, sb, kb, max_shift):
    """Mutual-nearest pairs (i, j) of same sense with ``|sa[i] - sb[j]| < max_shift``."""
    pairs = []
    if sa.size == 0 or sb.size == 0:
        return pairs
    d = np.abs(sa[:, None] - sb[None, :])
    d[ka[:, None] != kb[None, :]] = np.inf
    ja = np.argmin(d, axis=1)
    ib = np.argmin(d, axis=0)
    for i, j in enumerate(ja):
        if ib[j] == i and d[i, j] < max_shift:
            pairs.append((i, int(j)))
    return pairs


def wave_speed(t, x, y, frequency, periods=None, s=None, body_range=(0.0, 1.0),
               max_shift=None, min_periods_tracked=0.5) -> WaveMeasure:
    """Measure the body wave's speed and the slip ratio (module docstring, steps 1-6).

    Parameters
    ----------
    t : (n_t,) increasing sample times (s); at least one whole period.
    x, y : (n_t, n_points) lab-frame midline positions (m), ordered head to tail.
    frequency : tail-beat frequency f (Hz).
    periods : whole periods at the end of the record to use (default: all that fit).
    s : (n_points,) arclength of the points from the head (m); default the cumulative
        chord length of each sample.
    body_range : ``(lo, hi)`` fractions of the body length; crossings outside are ignored.
    max_shift : largest arclength (m) a crossing may move between two samples (default
        a tenth of the body length); samples must be dense enough for this.
    min_periods_tracked : the tracked crossings' total time must be at least this many
        periods, else :class:`ParameterError` (too few crossings).

    Returns
    -------
    :class:`WaveMeasure`.
    """
    tw, xi, eta, ax = lateral_displacement(t, x, y, frequency, periods)
    x = np.asarray(x, float)
    y = np.asarray(y, float)
    m = ax["mask"]
    if s is None:
        seg = np.hypot(np.diff(x[m], axis=1), np.diff(y[m], axis=1))
        S = np.concatenate([np.zeros((tw.size, 1)), np.cumsum(seg, axis=1)], axis=1)
    else:
        s = np.asarray(s, float)
        if s.shape != (x.shape[1],) or np.any(np.diff(s) <= 0):
            raise ParameterError(f"s must be a strictly increasing array of shape "
                                 f"({x.shape[1]},), got shape {s.shape}")
        S = np.broadcast_to(s, xi.shape)
    Lb = float(np.median(S[:, -1] - S[:, 0]))
    if not (isinstance(body_range, list | tuple) and len(body_range) == 2):
        raise ParameterError(f"body_range must be (lo, hi) fractions of the body length, "
                             f"got {body_range!r}")
    lo = require_range("body_range[0]", body_range[0], 0.0, 1.0)
    hi = require_range("body_range[1]", body_range[1], lo, 1.0, lo_open=True)
    max_shift = 0.1 * Lb if max_shift is None else require_positive("max_shift", max_shift)
    require_range("min_periods_tracked", min_periods_tracked, 0.0, None)
    lists = []
    for k in range(tw.size):
        xc, sc, kc = crossings(xi[k], eta[k], S[k])
        keep = (sc >= S[k, 0] + lo * Lb) & (sc <= S[k, 0] + hi * Lb)
        lists.append((xc[keep], sc[keep], kc[keep]))
    d_xi = d_s = d_t = 0.0
    n_steps = 0
    n_tracks = len(lists[0][0])
    for k in range(tw.size - 1):
        (xa, sa, ka), (xb, sb, kb) = lists[k], lists[k + 1]
        pairs = _match(sa, ka, sb, kb, max_shift)
        n_tracks += len(sb) - len(pairs)
        dt = tw[k + 1] - tw[k]
        for i, j in pairs:
            d_xi += xb[j] - xa[i]
            d_s += sb[j] - sa[i]
            d_t += dt
            n_steps += 1
    T = 1.0 / float(frequency)
    if n_steps < 2 or d_t < max(min_periods_tracked * T, 1e-300):
        raise ParameterError(
            f"x, y: too few zero crossings of the lateral displacement to measure the wave "
            f"({n_steps} matched steps, tracked for {d_t:.3g} s; need at least "
            f"{min_periods_tracked:g} period(s) = {min_periods_tracked * T:.3g} s): sample "
            f"more often, over more periods, or widen body_range")
    V = -d_xi / d_t
    e = ax["heading"]
    U = float(ax["U_vec"] @ e)
    return WaveMeasure(U=U, V_body=float(V), V_lab=float(V - U), V_arclength=float(d_s / d_t),
                       slip_ratio=float(U / V) if V != 0 else float("nan"),
                       wavelength=float(V / float(frequency)), heading=e,
                       U_vec=np.asarray(ax["U_vec"], float), t0=ax["t0"], t1=ax["t1"],
                       n_periods=int(ax["n_periods"]), frequency=float(frequency),
                       n_tracks=int(n_tracks), n_steps=int(n_steps))
