"""The multi-section string's torsional wave solver (``[dynamics] method = "characteristics"``).

Each uniform section carries the torsional wave equation, written with the torque ``τ`` (twist
positive when the top leads) and the speed ``ω``::

    ρ I ω_t = −τ_x − (sources),     τ_t = −G I ω_x

whose Riemann invariants ``R± = τ ± Z ω`` (``Z = I √(Gρ)``) run down (+) and up (−) at
``c = √(G/ρ)`` unchanged. On a grid whose every cell is crossed in one time step Δt
(``_multi_section_build.wave_cells``) the invariants are carried from node to node exactly: no
numerical dispersion, no diffusion, and an impedance jump between sections is an exact reflection.
The nodes carry the lumped sources — the mud damping ``d_i`` and the Coulomb wall contact of the
half-cells beside them (as the lumped chain lumps them), the bit at the bottom, the top drive at the
top. A node between cells ``Z_a`` (above) and ``Z_b`` (below) receives ``A = R+`` from above and
``B = R−`` from below; with ``τ_above = A − Z_a ω``, ``τ_below = B + Z_b ω`` its balance
``τ_above − τ_below = d ω + T_wall`` is the set-valued equation

    (Z_a + Z_b + d) ω + T_wall ∋ A − B,   T_wall ∈ T_s·Sign(ω) stuck, = T_k·sign(ω) slipping,

solved exactly at every node and every step (:func:`coulomb`): no regularised band. It emits
``B + 2 Z_b ω`` down and ``A − 2 Z_a ω`` up. The bit node (inertia ``J_b``, the bit's friction law
and the bit node's wall contact) takes the same set-valued step on its trapezoidal update
(:func:`bit_step`); the top node is the shared top drive (:mod:`.top_drive`, every mode), its
inertia and controller integrated by RK4 over each step, the string's incoming invariant
interpolated linearly (:func:`top_step`).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from .._kernel.friction import dynamic_torque
from .._kernel.friction import static_torque as _static
from . import multi_section as ms
from . import top_drive as td

M_TD = td.NSTATES  # the top drive's states (the full variant: it holds every mode)


@njit(cache=True, inline="always", error_model="numpy")
def coulomb(r, iM, fs, fk, mode):
    """The set-valued node equation ``M ω + T ∋ r`` (``T ∈ fs·Sign(ω)`` stuck, ``fk·sign(ω)``
    slipping; ``iM = 1/M``), from the node's mode (0 stuck, ±1 slipping): ``(ω, mode)``. A stuck
    node stays stuck while ``|r| ≤ fs``; a slipping one slips on with ``fk`` until its speed would
    change sign, then sticks if ``|r| ≤ fs``."""
    if mode != 0:
        q = r - mode * fk
        if q * mode > 0.0:
            return q * iM, mode
    if abs(r) <= fs:
        return 0.0, 0
    s = 1 if r > 0.0 else -1
    return (r - s * fk) * iM, s


@njit(cache=True, inline="always", error_model="numpy")
def bit_law(P, tw, tT, v):
    """The bit node's sliding torque at speed v ≥ 0 (N·m): the bit's law and its wall contact."""
    return dynamic_torque(P, ms.F0, tw, tT, v) + P[ms.WD_BIT]


@njit(cache=True, inline="always", error_model="numpy")
def bit_trapezoid(Jb, K, dt, A0, A1, w):
    """``(M, r)`` of the bit node's step ``M ω_new = r − T_f``: the trapezoid of
    ``J_b ω' = A − K ω − T_f`` (``J_b = 0``: the algebraic ``K ω = A1 − T_f``). Shared by every bit law."""
    if Jb > 0.0:
        return Jb / dt + 0.5 * K, (Jb / dt - 0.5 * K) * w + 0.5 * (A0 + A1)
    return K, A1


@njit(cache=True, error_model="numpy")
def bit_step(P, tw, tT, Jb, K, dt, A0, A1, w, mode):
    """One step of the bit node, ``J_b ω' = A − K ω − T_f``, ``K = Z + C_bit + d_N``: trapezoidal in
    the linear part, the friction set-valued at the new speed (its sliding value at the step's mean
    speed, one correction). ``J_b = 0``: the algebraic ``K ω + T_f ∋ A1``. Returns ``(ω, mode)``."""
    ts = max(_static(P, ms.F0) + P[ms.WS_BIT], P[ms.TSMIN])
    M, r = bit_trapezoid(Jb, K, dt, A0, A1, w)
    v0 = abs(w)
    if mode != 0:
        q = r - mode * bit_law(P, tw, tT, v0)
        if q * mode > 0.0:
            q2 = r - mode * bit_law(P, tw, tT, 0.5 * (v0 + abs(q / M)))
            return (q2 / M if q2 * mode > 0.0 else q / M), mode
    if abs(r) <= ts:
        return 0.0, 0
    s = 1 if r > 0.0 else -1
    q = r - s * bit_law(P, tw, tT, 0.0)
    q2 = r - s * bit_law(P, tw, tT, 0.5 * abs(q / M))
    return (q2 if q2 * s > 0.0 else q) / M, s


@njit(cache=True, inline="always", error_model="numpy")
def _top_rhs(P, yt, B, Z0, d0, Jt, D, j):
    """The top node and its drive: ``J ω_0' = T − (C_top + d_0) ω_0 − τ_0``, ``τ_0 = B + Z_0 ω_0``."""
    w = yt[0]
    ts = B + Z0 * w
    td.derivatives(P, ms.TD0, yt, 1, w, ts, D, j, M_TD)
    T = td.drive_torque(P, ms.TD0, yt, 1, w, ts, M_TD)
    D[j, 0] = (T - (P[ms.C_TOP] + d0) * w - ts) / Jt


@njit(cache=True, error_model="numpy")
def top_step(P, yt, B0, B1, Z0, d0, Jt, dt, fs, fk, mode, D, ys):
    """RK4 over one step of the top node and its drive (``B`` linear from B0 to B1), then the top
    node's wall contact as a set-valued impulse on ω_0 (``coulomb`` with ``M = J/Δt``). Returns the
    top node's mode; ``yt`` is updated in place."""
    m = yt.size
    Bm = 0.5 * (B0 + B1)
    _top_rhs(P, yt, B0, Z0, d0, Jt, D, 0)
    for i in range(m):
        ys[i] = yt[i] + 0.5 * dt * D[0, i]
    _top_rhs(P, ys, Bm, Z0, d0, Jt, D, 1)
    for i in range(m):
        ys[i] = yt[i] + 0.5 * dt * D[1, i]
    _top_rhs(P, ys, Bm, Z0, d0, Jt, D, 2)
    for i in range(m):
        ys[i] = yt[i] + dt * D[2, i]
    _top_rhs(P, ys, B1, Z0, d0, Jt, D, 3)
    for i in range(m):
        yt[i] += dt / 6.0 * (D[0, i] + 2.0 * D[1, i] + 2.0 * D[2, i] + D[3, i])
    if fs > 0.0 or fk > 0.0:
        w, mode = coulomb(Jt * yt[0] / dt, dt / Jt, fs, fk, mode)
        yt[0] = w
    return mode


@njit(cache=True, inline="always", error_model="numpy")
def top_node(P, a, b, w, th, yt, mode, Z0, d0, Jt, dt, fs0, fk0, speed_mode, wset, B_top, D, ys):
    """One step of torsional node 0: the set speed imposed (speed mode) or the drive's step
    (:func:`top_step`, ``B`` from the last step's ``B_top`` to the arriving ``b[0]``), its angle, and
    the invariant it emits down. Returns ``(carry, B_top)``: cell 0's down-going invariant of the
    step's start (arriving at node 1) and the arrived ``b[0]``."""
    B1 = b[0]
    wo = w[0]
    if speed_mode:
        w[0] = wset
    else:
        yt[0] = w[0]
        mode[0] = top_step(P, yt, B_top, B1, Z0, d0, Jt, dt, fs0, fk0, mode[0], D, ys)
        w[0] = yt[0]
    th[0] += 0.5 * dt * (wo + w[0])
    carry = a[0]
    a[0] = B1 + 2.0 * Z0 * w[0]
    return carry, B1


@njit(cache=True, error_model="numpy")
def _record(P, tw, tT, a, b, Z, w, th, yt, mode, speed_mode, d0, fs0, fk0, Abit, out_w, out_t, out_th, sc, j):
    """Write the state at a step into output row j: node speeds, torques and angles, and the
    scalars (bit torque, surface torque, bit mode)."""
    n = Z.size
    for i in range(n + 1):
        out_w[j, i] = w[i]
        out_th[j, i] = th[i]
        if i == 0:
            out_t[j, i] = a[0] - Z[0] * w[0]
        elif i == n:
            out_t[j, i] = b[n - 1] + Z[n - 1] * w[n]
        else:
            out_t[j, i] = 0.5 * (b[i - 1] + Z[i - 1] * w[i] + a[i] - Z[i] * w[i])
    mb = mode[n]
    if mb == 0:
        s = _static(P, ms.F0)
        sc[j, 0] = Abit * s / (s + P[ms.WS_BIT]) if P[ms.WS_BIT] > 0.0 else Abit
    else:
        sc[j, 0] = mb * dynamic_torque(P, ms.F0, tw, tT, abs(w[n]))
    tau0 = out_t[j, 0]
    if speed_mode:
        wall = math.copysign(fk0, w[0]) if w[0] != 0.0 else 0.0
        sc[j, 1] = tau0 + (d0 + P[ms.C_TOP]) * w[0] + wall
    else:
        sc[j, 1] = td.drive_torque(P, ms.TD0, yt, 1, w[0], tau0, M_TD)
    sc[j, 2] = 1.0 if mb == 0 else 0.0


@njit(cache=True, nogil=True, error_model="numpy")
def run(P, tw, tT, Z, d, fs, fk, Jt, Jb, dt, nsteps, speed_mode, a, b, w, th, mode, yt, t_out,
        out_w, out_t, out_th, sc):
    """March ``nsteps`` steps of Δt from the state (a, b: the invariants in flight, cell e's
    down-going one arriving at node e+1, its up-going one at node e; w, th, mode per node; yt the
    top node's speed and drive states), writing the outputs at the times ``t_out`` (linear between
    steps). Returns the number of outputs written."""
    n = Z.size
    nout = t_out.size
    ys = np.empty_like(yt)
    D = np.empty((4, yt.size))
    pw, pt, pth, psc = np.empty((1, n + 1)), np.empty((1, n + 1)), np.empty((1, n + 1)), np.empty((1, 3))
    nw, nt, nth, nsc = np.empty((1, n + 1)), np.empty((1, n + 1)), np.empty((1, n + 1)), np.empty((1, 3))
    K = Z[n - 1] + P[ms.C_BIT] + d[n]
    A_bit = b[n - 1] + 2.0 * Z[n - 1] * w[n]  # the invariant that arrived at the bit last
    B_top = a[0] - 2.0 * Z[0] * w[0]
    wset = td.speed(P, ms.TD0)
    iM = np.empty(n + 1)  # 1/(Z_a + Z_b + d) per node along the string
    contact = np.empty(n + 1, dtype=np.bool_)
    for i in range(1, n):
        iM[i] = 1.0 / (Z[i - 1] + Z[i] + d[i])
        contact[i] = fs[i] > 0.0 or fk[i] > 0.0
    jo = 0
    while jo < nout and t_out[jo] <= 0.0:
        _record(P, tw, tT, a, b, Z, w, th, yt, mode, speed_mode, d[0], fs[0], fk[0], A_bit, out_w, out_t, out_th, sc, jo)
        jo += 1
    fresh = False  # the p buffers hold this step's start (the last due step's end)
    for k in range(nsteps):
        t1 = (k + 1) * dt
        due = jo < nout and t_out[jo] <= t1 * (1.0 + 1e-13)
        if due and not fresh:
            _record(P, tw, tT, a, b, Z, w, th, yt, mode, speed_mode, d[0], fs[0], fk[0], A_bit, pw, pt, pth, psc, 0)
        # the top node
        carry, B_top = top_node(P, a, b, w, th, yt, mode, Z[0], d[0], Jt, dt, fs[0], fk[0], speed_mode, wset, B_top,
                                D, ys)
        # the nodes along the string
        for i in range(1, n):
            A = carry
            B = b[i]
            wo = w[i]
            if contact[i]:
                wi, mi = coulomb(A - B, iM[i], fs[i], fk[i], mode[i])
                mode[i] = mi
            else:
                wi = (A - B) * iM[i]
            w[i] = wi
            th[i] += 0.5 * dt * (wo + wi)
            carry = a[i]
            a[i] = B + 2.0 * Z[i] * wi
            b[i - 1] = A - 2.0 * Z[i - 1] * wi
        # the bit
        wo = w[n]
        wn, mn = bit_step(P, tw, tT, Jb, K, dt, A_bit, carry, w[n], mode[n])
        w[n] = wn
        mode[n] = mn
        th[n] += 0.5 * dt * (wo + wn)
        A_bit = carry
        b[n - 1] = carry - 2.0 * Z[n - 1] * wn
        if due:
            _record(P, tw, tT, a, b, Z, w, th, yt, mode, speed_mode, d[0], fs[0], fk[0], A_bit, nw, nt, nth, nsc, 0)
            while jo < nout and t_out[jo] <= t1 * (1.0 + 1e-13):
                f = min(max((t_out[jo] - k * dt) / dt, 0.0), 1.0)
                _interp(pw, pt, pth, psc, nw, nt, nth, nsc, out_w, out_t, out_th, sc, jo, f)
                jo += 1
            pw, nw = nw, pw
            pt, nt = nt, pt
            pth, nth = nth, pth
            psc, nsc = nsc, psc
        fresh = due
    return jo


@njit(cache=True, error_model="numpy")
def _interp(pw, pt, pth, psc, nw, nt, nth, nsc, out_w, out_t, out_th, sc, j, f):
    """Output row j at the fraction f of a step between the rows p (before) and n (after)."""
    g = 1.0 - f
    for i in range(pw.shape[1]):
        out_w[j, i] = g * pw[0, i] + f * nw[0, i]
        out_t[j, i] = g * pt[0, i] + f * nt[0, i]
        out_th[j, i] = g * pth[0, i] + f * nth[0, i]
    sc[j, 0] = g * psc[0, 0] + f * nsc[0, 0]
    sc[j, 1] = g * psc[0, 1] + f * nsc[0, 1]
    sc[j, 2] = psc[0, 2] if f < 0.5 else nsc[0, 2]


def wave_arrays(p):
    """Per cell Z (N·m·s/rad), per node mud damping d, wall static and sliding torques (N·m)."""
    Z = np.ascontiguousarray(np.ravel(p.impedance), dtype=float)
    d = np.ascontiguousarray(np.ravel(p.mud_damping), dtype=float)
    fs = np.array(np.ravel(p.wall_static), dtype=float)
    fk = np.array(np.ravel(p.wall_dynamic), dtype=float)
    fs[-1] = fk[-1] = 0.0  # the bit node's contact is part of the bit's law (P[WS_BIT], P[WD_BIT])
    return Z, d, fs, fk
