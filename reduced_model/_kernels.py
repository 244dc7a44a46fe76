"""Compiled right-hand sides and analytic Jacobians of the chain-link models.

Bhalla, Griffith & Patankar (2013), Eqs. 1-10 (nonlinear penalty-method
chain, "PM") and Eqs. 12-20 with 35-37 and 42-44 (leading-order chain).

State layout (both models): links are 0-based, link 0 is the head. The state
vector is interleaved per link, ``s[6 i + (0..5)] = (x_i, y_i, phi_i, u_i,
v_i, omega_i)`` (COM position (m), angle of the link's axis with +x (rad),
COM velocity (m/s), angular velocity (rad/s)), so the Jacobian is block
tri-diagonal with 6x6 blocks (each link couples only to its neighbours).
The axis of link i points from its head-side end to its tail-side end, i.e.
toward link i+1.

Joint j (0 .. N-2) joins the tail-side end of link j and the head-side end of
link j+1 with the penalty spring of Eqs. 4-5,
``F_j = K (r_{j+1} - r_j - h/2 t_{j+1} - h/2 t_j)``; the spring force acts
with ``+F_j`` on link j and ``-F_j`` on link j+1; the free ends carry none
(``F_{-1} = F_{N-1} = 0``). The muscle moment of Eq. 6 acts with ``+M_j`` on
link j and ``-M_j`` on link j+1, ``M_{-1} = M_{N-1} = 0``.

Drag (``law``): 0 = Taylor (Eqs. 7-8), a force per unit length multiplied by
the link length h to give the force on the link (``p0 = h a rho_f C_N``,
``p1 = h sqrt(8 rho_f a mu)``); 1 = Lighthill (Eq. 10) with ``p0 = b_perp``,
``p1 = b_par`` already the force coefficients of a link (N s/m). The
external flow enters as the per-link transverse velocity ``Vavg`` (Eq. 36)
through the relative velocity (Eq. 35) and the moment ``tauf`` (Eq. 37);
``dVavg``/``dtauf`` are their derivatives with respect to x_i.

Jacobian blocks: ``jb[i, r, d, c] = d f_{6i+r} / d s_{6(i+d-1)+c}``
(d = 0, 1, 2 for links i-1, i, i+1), shape (N, 6, 3, 6).
"""

from __future__ import annotations

import math

import numba
import numpy as np

TAYLOR = 0
LIGHTHILL = 1
PM = 0
LEADING_ORDER = 1

_SQRT_FLOOR = 1e-14  # |v_perp| floor (m/s) in d sqrt|v_perp| / d v_perp (Jacobian only)


@numba.njit(cache=True)
def drag_link(law, p0, p1, ur, vr, c, s):
    """Drag force on one link and its partial derivatives.

    Parameters
    ----------
    law : 0 Taylor (Eqs. 7-8), 1 Lighthill (Eq. 10).
    p0, p1 : drag coefficients of the link (see module docstring).
    ur, vr : velocity of the link relative to the fluid (m/s).
    c, s : cos(phi), sin(phi) of the link.

    Returns
    -------
    Wx, Wy, dWx_du, dWx_dv, dWx_dphi, dWy_du, dWy_dv, dWy_dphi
        Force (N) and its derivatives with respect to the relative velocity
        components and the angle.
    """
    vpar = ur * c + vr * s
    vperp = -ur * s + vr * c
    if law == 0:
        av = abs(vperp)
        sq = math.sqrt(av)
        DN = p0 * av * vperp + p1 * sq * vperp
        DT = 2.7 * p1 * sq * vpar
        dDN_dperp = 2.0 * p0 * av + 1.5 * p1 * sq
        sgn = 1.0 if vperp >= 0.0 else -1.0
        dDT_dperp = 2.7 * p1 * 0.5 * sgn / math.sqrt(max(av, _SQRT_FLOOR)) * vpar
        dDN_dpar = 0.0
        dDT_dpar = 2.7 * p1 * sq
    else:
        DN = p0 * vperp
        DT = p1 * vpar
        dDN_dperp = p0
        dDT_dperp = 0.0
        dDN_dpar = 0.0
        dDT_dpar = p1
    # W = -DN n - DT t, n = (-s, c), t = (c, s)
    Wx = DN * s - DT * c
    Wy = -DN * c - DT * s
    # d(vpar)/d(u, v, phi) = (c, s, vperp); d(vperp)/d(u, v, phi) = (-s, c, -vpar)
    dDN_du = dDN_dperp * (-s) + dDN_dpar * c
    dDN_dv = dDN_dperp * c + dDN_dpar * s
    dDN_dp = dDN_dperp * (-vpar) + dDN_dpar * vperp
    dDT_du = dDT_dperp * (-s) + dDT_dpar * c
    dDT_dv = dDT_dperp * c + dDT_dpar * s
    dDT_dp = dDT_dperp * (-vpar) + dDT_dpar * vperp
    dWx_du = dDN_du * s - dDT_du * c
    dWx_dv = dDN_dv * s - dDT_dv * c
    dWx_dp = dDN_dp * s + DN * c - dDT_dp * c + DT * s
    dWy_du = -dDN_du * c - dDT_du * s
    dWy_dv = -dDN_dv * c - dDT_dv * s
    dWy_dp = -dDN_dp * c + DN * s - dDT_dp * s - DT * c
    return Wx, Wy, dWx_du, dWx_dv, dWx_dp, dWy_du, dWy_dv, dWy_dp


@numba.njit(cache=True)
def link_drag(model, law, p0, p1, u, v_rel, phi):
    """Drag on one link: ``(cos phi, sin phi, W_x, W_y)``.

    ``model`` 0 uses the full drag law (Eqs. 7-10, via :func:`drag_link`);
    model 1 its leading-order form (Eqs. 16-17): W_x = -b_par u + db v_rel phi,
    W_y = -b_perp v_rel, with cos phi = 1, sin phi = 0. ``v_rel`` is the
    transverse velocity relative to the external flow (Eq. 35).
    """
    if model == 0:
        c = math.cos(phi)
        s = math.sin(phi)
        res = drag_link(law, p0, p1, u, v_rel, c, s)
        return c, s, res[0], res[1]
    return 1.0, 0.0, -p1 * u + (p0 - p1) * v_rel * phi, -p0 * v_rel


@numba.njit(cache=True)
def joint_forces(state, model, EJ, delta, K, h, kappa, Fx, Fy, Mj):
    """Joint spring forces (Eqs. 4-5, or their leading-order forms) and muscle moments (Eq. 6).

    ``Fx, Fy, Mj`` are (N+1,) buffers filled so that entry ``j + 1`` holds joint
    ``j`` (between links j and j+1); entries 0 and N are the free ends and stay
    zero. ``model`` 0 is the nonlinear PM chain, 1 the leading-order one (the
    axial spring keeps Eq. 12's 1/2: cos(phi) ~ 1 - phi^2/2).
    """
    n = Fx.shape[0] - 1
    h2 = 0.5 * h
    for j in range(n - 1):
        a = 6 * j
        b = 6 * (j + 1)
        pa = state[a + 2]
        pb = state[b + 2]
        if model == 0:
            Fx[j + 1] = K * (state[b] - state[a] - h2 * (math.cos(pb) + math.cos(pa)))
            Fy[j + 1] = K * (state[b + 1] - state[a + 1] - h2 * (math.sin(pb) + math.sin(pa)))
        else:
            Fx[j + 1] = K * (state[b] - state[a] - h + 0.25 * h * (pb * pb + pa * pa))
            Fy[j + 1] = K * (state[b + 1] - state[a + 1] - h2 * (pb + pa))
        Mj[j + 1] = EJ[j] * ((pb - pa) / h - kappa[j]) + delta[j] * (state[b + 5] - state[a + 5]) / h


@numba.njit(cache=True)
def chain_rhs(state, model, law, m, I, EJ, delta, K, h, p0, p1, kappa, Vavg, tauf, out):
    """Time derivative of the chain state (Eqs. 1-6 for PM, 18-20/42-44 leading order).

    Parameters
    ----------
    state : (6N,) interleaved state (see module docstring).
    model : 0 nonlinear PM (Eqs. 1-10), 1 leading order (Eqs. 12, 18, 19 with
        the consistent 1/2 of Eq. 12, 16, 17; with flow Eqs. 42-44).
    law : drag law code (leading order requires 1, Lighthill).
    m, I : (N,) link mass (kg) and rotational inertia (kg m^2).
    EJ, delta : (N,) bending stiffness (N m^2) and damping (N m^2 s); joint j
        uses entry j.
    K : penalty spring stiffness (N/m). h : link length (m).
    p0, p1 : (N,) drag coefficients (module docstring).
    kappa : (N-1,) preferred curvature at the joints (1/m).
    Vavg, tauf : (N,) external-flow transverse velocity averaged over each link
        (m/s, Eq. 36) and flow moment (N m, Eq. 37); zeros without flow.
    out : (6N,) output buffer.
    """
    n = m.shape[0]
    h2 = 0.5 * h
    Fx = np.zeros(n + 1)  # Fx[j + 1] = F_j, Fx[0] = F_{-1} = 0, Fx[n] = F_{N-1} = 0
    Fy = np.zeros(n + 1)
    Mj = np.zeros(n + 1)
    joint_forces(state, model, EJ, delta, K, h, kappa, Fx, Fy, Mj)
    for i in range(n):
        k = 6 * i
        phi = state[k + 2]
        u = state[k + 3]
        v = state[k + 4]
        w = state[k + 5]
        c, s, Wx, Wy = link_drag(model, law, p0[i], p1[i], u, v - Vavg[i], phi)
        out[k] = u
        out[k + 1] = v
        out[k + 2] = w
        out[k + 3] = (Wx + Fx[i + 1] - Fx[i]) / m[i]
        out[k + 4] = (Wy + Fy[i + 1] - Fy[i]) / m[i]
        out[k + 5] = (
            Mj[i + 1] - Mj[i] + h2 * c * (Fy[i + 1] + Fy[i]) - h2 * s * (Fx[i + 1] + Fx[i]) + tauf[i]
        ) / I[i]
    return out


@numba.njit(cache=True)
def chain_jac(state, model, law, m, I, EJ, delta, K, h, p0, p1, kappa, Vavg, tauf, dVavg, dtauf, jb):
    """Analytic Jacobian blocks of :func:`chain_rhs` (same arguments).

    ``dVavg``, ``dtauf`` : (N,) derivatives of Vavg and tauf with respect to
    x_i (1/s and N). ``jb`` : (N, 6, 3, 6) output, zeroed here.
    """
    n = m.shape[0]
    h2 = 0.5 * h
    jb[:] = 0.0
    Fx = np.zeros(n + 1)
    Fy = np.zeros(n + 1)
    for i in range(n):
        jb[i, 0, 1, 3] = 1.0
        jb[i, 1, 1, 4] = 1.0
        jb[i, 2, 1, 5] = 1.0
    # joint springs
    for j in range(n - 1):
        a = 6 * j
        b = 6 * (j + 1)
        pa = state[a + 2]
        pb = state[b + 2]
        if model == 0:
            ca = math.cos(pa)
            sa = math.sin(pa)
            cb = math.cos(pb)
            sb = math.sin(pb)
            Fx[j + 1] = K * (state[b] - state[a] - h2 * (cb + ca))
            Fy[j + 1] = K * (state[b + 1] - state[a + 1] - h2 * (sb + sa))
            # dF/d(phi_a), dF/d(phi_b)
            dFx_pa = K * h2 * sa
            dFx_pb = K * h2 * sb
            dFy_pa = -K * h2 * ca
            dFy_pb = -K * h2 * cb
        else:
            Fx[j + 1] = K * (state[b] - state[a] - h + 0.25 * h * (pb * pb + pa * pa))
            Fy[j + 1] = K * (state[b + 1] - state[a + 1] - h2 * (pb + pa))
            dFx_pa = K * h2 * pa
            dFx_pb = K * h2 * pb
            dFy_pa = -K * h2
            dFy_pb = -K * h2
        for side in range(2):
            i = j + side
            sign = 1.0 if side == 0 else -1.0
            da = 1 - side  # block index of link j in row i
            dbk = 2 - side  # block index of link j+1 in row i
            mi = m[i]
            # u-dot row: sign * Fx_j / m_i
            jb[i, 3, da, 0] += sign * (-K) / mi
            jb[i, 3, dbk, 0] += sign * K / mi
            jb[i, 3, da, 2] += sign * dFx_pa / mi
            jb[i, 3, dbk, 2] += sign * dFx_pb / mi
            # v-dot row
            jb[i, 4, da, 1] += sign * (-K) / mi
            jb[i, 4, dbk, 1] += sign * K / mi
            jb[i, 4, da, 2] += sign * dFy_pa / mi
            jb[i, 4, dbk, 2] += sign * dFy_pb / mi
            # omega-dot row: (h/2 c_i Fy_j - h/2 s_i Fx_j) / I_i for both sides
            if model == 0:
                ci = math.cos(state[6 * i + 2])
                si = math.sin(state[6 * i + 2])
            else:
                ci = 1.0
                si = 0.0
            Ii = I[i]
            wx = -h2 * si / Ii
            wy = h2 * ci / Ii
            jb[i, 5, da, 0] += wx * (-K)
            jb[i, 5, dbk, 0] += wx * K
            jb[i, 5, da, 1] += wy * (-K)
            jb[i, 5, dbk, 1] += wy * K
            jb[i, 5, da, 2] += wx * dFx_pa + wy * dFy_pa
            jb[i, 5, dbk, 2] += wx * dFx_pb + wy * dFy_pb
        # muscle moment M_j: +M_j on link j, -M_j on link j+1
        for side in range(2):
            i = j + side
            sign = 1.0 if side == 0 else -1.0
            da = 1 - side
            dbk = 2 - side
            Ii = I[i]
            jb[i, 5, da, 2] += sign * (-EJ[j] / h) / Ii
            jb[i, 5, dbk, 2] += sign * (EJ[j] / h) / Ii
            jb[i, 5, da, 5] += sign * (-delta[j] / h) / Ii
            jb[i, 5, dbk, 5] += sign * (delta[j] / h) / Ii
    # per-link terms: d(c_i, s_i)/d phi_i in the torque, drag, flow
    for i in range(n):
        k = 6 * i
        phi = state[k + 2]
        u = state[k + 3]
        v = state[k + 4]
        if model == 0:
            c = math.cos(phi)
            s = math.sin(phi)
            Sy = Fy[i + 1] + Fy[i]
            Sx = Fx[i + 1] + Fx[i]
            jb[i, 5, 1, 2] += (-h2 * s * Sy - h2 * c * Sx) / I[i]
            Wx, Wy, dWx_du, dWx_dv, dWx_dp, dWy_du, dWy_dv, dWy_dp = drag_link(
                law, p0[i], p1[i], u, v - Vavg[i], c, s
            )
        else:
            db = p0[i] - p1[i]
            dWx_du = -p1[i]
            dWx_dv = db * phi
            dWx_dp = db * (v - Vavg[i])
            dWy_du = 0.0
            dWy_dv = -p0[i]
            dWy_dp = 0.0
        mi = m[i]
        jb[i, 3, 1, 3] += dWx_du / mi
        jb[i, 3, 1, 4] += dWx_dv / mi
        jb[i, 3, 1, 2] += dWx_dp / mi
        jb[i, 4, 1, 3] += dWy_du / mi
        jb[i, 4, 1, 4] += dWy_dv / mi
        jb[i, 4, 1, 2] += dWy_dp / mi
        # flow: W depends on v - Vavg(x_i); tauf depends on x_i
        jb[i, 3, 1, 0] += -dWx_dv * dVavg[i] / mi
        jb[i, 4, 1, 0] += -dWy_dv * dVavg[i] / mi
        jb[i, 5, 1, 0] += dtauf[i] / I[i]
    return jb


@numba.njit(cache=True)
def constrained_rhs(q, law, m, I, EJ, delta, h, p0, p1, kappa, flow_A, flow_k, flow_w, t,
                    flow_sinc, flow_mom, out):
    """Constrained chain (joints exact), generalised coordinates, Lagrange's equations.

    ``q = (X, Y, phi_0..phi_{N-1}, Xdot, Ydot, omega_0..omega_{N-1})``, shape
    (2N+4,), with (X, Y) the free end of the head link (link 0). Link COMs are
    ``r_i = P + h sum_{k<i} t_k + h/2 t_i``. The generalised mass matrix and
    forces (drag Eqs. 7-10, muscle moments Eq. 6, centripetal terms) are
    assembled in O(N^2) and solved densely. The external flow (Eq. 34) is
    passed by its parameters (A (m/s), k (1/m), omega (rad/s)) and the
    per-link factors ``flow_sinc`` (Eq. 36) and ``flow_mom`` (Eq. 37,
    multiplied by b_perp); A = 0 switches it off.
    """
    n = m.shape[0]
    h2 = 0.5 * h
    nd = n + 2
    c = np.cos(q[2:nd])
    s = np.sin(q[2:nd])
    w = q[nd + 2 :]
    # tail sums of masses: T[k] = sum_{i > k} m_i
    T = np.zeros(n)
    acc = 0.0
    for k in range(n - 1, -1, -1):
        T[k] = acc
        acc += m[k]
    mtot = acc
    # positions and velocities of link COMs
    X = q[0]
    Y = q[1]
    Xd = q[nd]
    Yd = q[nd + 1]
    px = X
    py = Y
    vx = Xd
    vy = Yd
    rx = np.empty(n)
    ry = np.empty(n)
    ux = np.empty(n)
    uy = np.empty(n)
    for i in range(n):
        rx[i] = px + h2 * c[i]
        ry[i] = py + h2 * s[i]
        ux[i] = vx - h2 * w[i] * s[i]
        uy[i] = vy + h2 * w[i] * c[i]
        px += h * c[i]
        py += h * s[i]
        vx += -h * w[i] * s[i]
        vy += h * w[i] * c[i]
    # drag and flow on each link
    Wx = np.empty(n)
    Wy = np.empty(n)
    tf = np.zeros(n)
    for i in range(n):
        Va = 0.0
        if flow_A != 0.0:
            arg = flow_k * rx[i] - flow_w * t
            Va = flow_A * flow_sinc * math.sin(arg)
            tf[i] = flow_A * flow_mom * p0[i] * math.cos(arg)
        res = drag_link(law, p0[i], p1[i], ux[i], uy[i] - Va, c[i], s[i])
        Wx[i] = res[0]
        Wy[i] = res[1]
    # muscle moments
    Mj = np.zeros(n + 1)
    for j in range(n - 1):
        Mj[j + 1] = EJ[j] * ((q[3 + j] - q[2 + j]) / h - kappa[j]) + delta[j] * (w[j + 1] - w[j]) / h
    # S_k = sum_{i >= k} m_i c_ik = m_k h/2 + h T_k
    S = np.empty(n)
    for k in range(n):
        S[k] = m[k] * h2 + h * T[k]
    # G_kl = sum_{i >= max(k,l)} m_i c_ik c_il
    G = np.empty((n, n))
    for k in range(n):
        for l in range(n):
            if k == l:
                G[k, l] = m[k] * h2 * h2 + h * h * T[k]
            else:
                j = max(k, l)
                G[k, l] = h * (m[j] * h2 + h * T[j])
    A = np.zeros((nd, nd))
    rhs = np.zeros(nd)
    A[0, 0] = mtot
    A[1, 1] = mtot
    # tail sums of drag forces
    WxT = np.zeros(n)
    WyT = np.zeros(n)
    ax = 0.0
    ay = 0.0
    for k in range(n - 1, -1, -1):
        WxT[k] = ax
        WyT[k] = ay
        ax += Wx[k]
        ay += Wy[k]
    rhs[0] = ax
    rhs[1] = ay
    for k in range(n):
        A[0, 2 + k] = -s[k] * S[k]
        A[2 + k, 0] = A[0, 2 + k]
        A[1, 2 + k] = c[k] * S[k]
        A[2 + k, 1] = A[1, 2 + k]
        rhs[0] += S[k] * w[k] * w[k] * c[k]
        rhs[1] += S[k] * w[k] * w[k] * s[k]
        for l in range(n):
            A[2 + k, 2 + l] = G[k, l] * math.cos(q[2 + k] - q[2 + l])
        A[2 + k, 2 + k] += I[k]
        # generalised drag force on phi_k: n_k . (h/2 W_k + h sum_{i>k} W_i)
        gx = h2 * Wx[k] + h * WxT[k]
        gy = h2 * Wy[k] + h * WyT[k]
        val = -s[k] * gx + c[k] * gy
        cen = 0.0
        for l in range(n):
            cen += G[k, l] * w[l] * w[l] * math.sin(q[2 + l] - q[2 + k])
        rhs[2 + k] = val + cen + Mj[k + 1] - Mj[k] + tf[k]
    acc_q = np.linalg.solve(A, rhs)
    out[:nd] = q[nd:]
    out[nd:] = acc_q
    return out


@numba.njit(cache=True)
def constrained_links(q, h, out):
    """Link COM states (N, 6) = (x, y, phi, u, v, omega) of a constrained configuration."""
    n = out.shape[0]
    nd = n + 2
    px = q[0]
    py = q[1]
    vx = q[nd]
    vy = q[nd + 1]
    h2 = 0.5 * h
    for i in range(n):
        p = q[2 + i]
        w = q[nd + 2 + i]
        c = math.cos(p)
        s = math.sin(p)
        out[i, 0] = px + h2 * c
        out[i, 1] = py + h2 * s
        out[i, 2] = p
        out[i, 3] = vx - h2 * w * s
        out[i, 4] = vy + h2 * w * c
        out[i, 5] = w
        px += h * c
        py += h * s
        vx += -h * w * s
        vy += h * w * c
    return out


@numba.njit(cache=True)
def chain_power(state, model, law, m, I, EJ, delta, K, h, p0, p1, kappa, Vavg, tauf, out):
    """Instantaneous power terms of Eqs. 46-48 (W), same arguments as :func:`chain_rhs`.

    ``out`` (7,) receives ``(P_m, P_e_omega, P_d_y, P_e_y, P_d_x, P_e_x, P_f_omega)``:
    muscle (incl. the damping delta), rotational spring, transverse drag and
    spring, axial drag and spring, and the flow moment (Eq. 37) power.
    """
    n = m.shape[0]
    h2 = 0.5 * h
    Fx = np.zeros(n + 1)  # Fx[j + 1] = F_j, Fx[0] = F_{-1} = 0, Fx[n] = F_{N-1} = 0
    Fy = np.zeros(n + 1)
    Mj = np.zeros(n + 1)
    joint_forces(state, model, EJ, delta, K, h, kappa, Fx, Fy, Mj)
    out[:] = 0.0
    for i in range(n):
        k = 6 * i
        phi = state[k + 2]
        u = state[k + 3]
        v = state[k + 4]
        w = state[k + 5]
        c, s, Wx, Wy = link_drag(model, law, p0[i], p1[i], u, v - Vavg[i], phi)
        out[0] += (Mj[i + 1] - Mj[i]) * w
        out[1] += (h2 * c * (Fy[i + 1] + Fy[i]) - h2 * s * (Fx[i + 1] + Fx[i])) * w
        out[2] += Wy * v
        out[3] += (Fy[i + 1] - Fy[i]) * v
        out[4] += Wx * u
        out[5] += (Fx[i + 1] - Fx[i]) * u
        out[6] += tauf[i] * w
    return out
