"""The axial–torsional wave solver (``[dynamics] axial = true`` with ``method = "characteristics"``).

The axial wave ``ρA v_t = F_x + w cos θ − (sources)``, ``F_t = EA v_x`` (F the tension, v the
speed down the hole) has the invariants ``F − Z_a v`` (down, at ``c_a = √(E/ρ)``) and ``F + Z_a v``
(up), ``Z_a = A√(Eρ)``. It runs on its own grid, each axial cell crossed in the common step Δt, so
both waves move one cell per step exactly. The solver carries the tension as its deviation from the
hanging (static) tension, so gravity — a constant source — is balanced exactly and a string at rest
stays at rest to the last bit.

An axial node j between cells ``Z_u`` (above) and ``Z_l`` (below) receives ``A`` from above and
``B`` from below; with ``F_above = A + Z_u v``, ``F_below = B − Z_l v`` its balance is

    (Z_u + Z_l + d_a) v + F_wall,a = B − A,

and it emits ``B − 2 Z_l v`` down and ``A + 2 Z_u v`` up. The wall contact lives at the torsional
nodes (the finer grid): each interior torsional node i is a guest of its nearest axial node j (its
host), and the host's axial balance is split evenly among its guests (``s = 1/count``): guest i
solves the exact 2-D set-valued Coulomb law on its sliding velocity ``(v_i, ω_i r_i)``,

    s M_a v_i + F_a ∋ s (B − A),   (M_t/r²) u_i + F_u ∋ (A_t − B_t)/r,   F = (F_a, F_u),
    |F| ≤ μ_s F_N (stuck: v_i = u_i = 0),   F = μ_k F_N (v_i, u_i)/|(v_i, u_i)| (slipping),

(:func:`contact2d`), and the host moves at ``v = Σ s v_i``, which satisfies its balance with the sum
of its guests' forces exactly. ``F_N`` is the soft-string normal force at the node's live tension.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from . import multi_section as ms
from . import top_drive as td
from .waves import M_TD, _record, bit_step, bit_trapezoid, top_node
from .waves_regen import H_DN, regen_step

TWO_PI = 2.0 * math.pi
NSC = 7  # scalars per output row: bit torque, surface torque, stuck, bit axial speed, WOB, hook load, depth of cut


@njit(cache=True, inline="always", error_model="numpy")
def _contact_start(ra, Ma, ru, Mu, Fs, Fk, mode, s):
    """:func:`contact2d` up to its root search: ``(kind, v, u, s)`` with kind 0 stuck, 1 a closed
    form (v, u), 2 sliding, the root search to run from s."""
    r2 = ra * ra + ru * ru
    lim = Fk if mode != 0 else Fs
    if r2 <= lim * lim:
        return 0, 0.0, 0.0, 0.0
    if Fk <= 0.0:
        return 1, ra / Ma, ru / Mu, 0.0
    if ra == 0.0 or ru == 0.0:  # sliding along one axis: the 1-D closed form
        if ra == 0.0:
            return 1, 0.0, math.copysign(math.sqrt(r2) - Fk, ru) / Mu, 0.0
        return 1, math.copysign(math.sqrt(r2) - Fk, ra) / Ma, 0.0, 0.0
    if not s > 0.0:
        s = (math.sqrt(r2) - Fk) * r2 / (ra * ra * Ma + ru * ru * Mu)
    return 2, 0.0, 0.0, s


@njit(cache=True, inline="always", error_model="numpy")
def _newton_step(ra2, Ma, ru2, Mu, Fk, s):
    """Newton's step on ``Q^(−1/2) − 1 = D/√N − 1`` (``N = r_a² d_u² + r_u² d_a²``, ``D = d_a d_u``,
    ``d_k = M_k s + F_k``): ``(D − √N) N/(D' N − ½ D N')``, one square root and one division, at
    most half of s."""
    da, du = Ma * s + Fk, Mu * s + Fk
    N = ra2 * du * du + ru2 * da * da
    D = da * du
    dN = 2.0 * (ra2 * du * Mu + ru2 * da * Ma)
    dD = Ma * du + Mu * da
    step = (D - math.sqrt(N)) * N / (dD * N - 0.5 * D * dN)
    return 0.5 * s if step >= s else step


@njit(cache=True, inline="always", error_model="numpy")
def _newton(ra2, Ma, ru2, Mu, Fk, s):
    """Newton from s until its step is under 1e-7 s (quadratic: what is left is ~1e-14 s)."""
    for _ in range(40):
        step = _newton_step(ra2, Ma, ru2, Mu, Fk, s)
        s -= step
        if abs(step) <= 1e-7 * s:
            break
    return s


@njit(cache=True, inline="always", error_model="numpy")
def _sliding(ra, Ma, ru, Mu, Fk, s):
    """The sliding velocity ``u_k = r_k s/(M_k s + F_k)`` at the slip speed s."""
    da, du = Ma * s + Fk, Mu * s + Fk
    q = s / (da * du)
    return ra * du * q, ru * da * q


@njit(cache=True, inline="always", error_model="numpy")
def contact2d(ra, Ma, ru, Mu, Fs, Fk, mode, s):
    """The 2-D set-valued contact ``diag(Ma, Mu) u + F ∋ r`` (u = (v, ω r)): stuck while
    ``|r| ≤ F_s`` (``F_k`` once slipping), else ``F = F_k u/|u|``, i.e. ``u_k = r_k s/(M_k s + F_k)``
    with the slip speed ``s = |u|`` the root of ``Q(s) = Σ r_k²/(M_k s + F_k)² = 1``, found by Newton
    on ``Q^(−1/2) − 1`` (linear in s for equal masses: the closed form ``s = (|r| − F_k)/M``), from the
    last step's s or the closed form with the mean mass. Returns ``(v, u, mode, s)``. The march runs
    the same steps batched over a step's sliding nodes (:func:`_slide`)."""
    kind, v, u, s = _contact_start(ra, Ma, ru, Mu, Fs, Fk, mode, s)
    if kind == 0:
        return 0.0, 0.0, 0, 0.0
    if kind == 1:
        return v, u, 1, 0.0
    s = _newton(ra * ra, Ma, ru * ru, Mu, Fk, s)
    v, u = _sliding(ra, Ma, ru, Mu, Fk, s)
    return v, u, 1, s


@njit(cache=True, error_model="numpy")
def _slide(bra, bMa, bru, bMu, bFk, bs, bstep, nb):
    """Two Newton steps (:func:`_newton_step`) for each of a step's ``nb`` sliding nodes, written
    without branches so that the loop runs on the vector units (several nodes per instruction):
    ``bs`` the slip speeds after them, ``bstep`` the last step (the caller goes on where it is over
    1e-7 s)."""
    for k in range(nb):
        ra2, ru2, Ma, Mu, Fk = bra[k] * bra[k], bru[k] * bru[k], bMa[k], bMu[k], bFk[k]
        s = bs[k]
        s -= _newton_step(ra2, Ma, ru2, Mu, Fk, s)
        step = _newton_step(ra2, Ma, ru2, Mu, Fk, s)
        bs[k] = s - step
        bstep[k] = step


@njit(cache=True, error_model="numpy")
def cut_step(cut, Za, Aa, Jb, K, dt, A0, A1, w, mode, ws, wd):
    """One step of the cutting bit (Detournay–Defourny), axially massless on the last axial cell
    (``Z_a``, arriving invariant ``Aa``), torsionally the bit node ``J_b ω' = A − K ω − T``.

    With ``R = −Aa`` the force the string presses the still bit with: lifted (R ≤ 0: W = T = 0), held
    by the wear flats (R ≤ a l σ: v = 0, W = R), or cutting, where the instantaneous depth of cut
    ``d_n = 2π v/(n ω)`` and ``W = W_f + n a ζ ε d_n`` with ``R − Z_a v = W`` give
    ``d_n = (2π/n)(R − W_f)/(Z_a ω + 2π a ζ ε)`` and ``T = ½ n a² ε d_n + ½ γ μ a W_f``: a torque
    ``c₁/(Z_a ω + K_w) + T_f`` falling with ω; the torsional step (trapezoidal, set-valued at the
    new speed) is then a quadratic in ω. Returns ``(ω, mode, v, W, T)``."""
    a, n, eps, zeta, sigma, l, mu, gamma = cut[0], cut[1], cut[2], cut[3], cut[4], cut[5], cut[6], cut[7]
    R = -Aa
    Kw = TWO_PI * a * zeta * eps
    wfm = a * l * sigma
    if R <= 0.0:
        Wf, c1 = 0.0, 0.0
    elif R <= wfm:
        Wf, c1 = R, 0.0
    else:
        Wf, c1 = wfm, math.pi * a * a * eps * (R - wfm)
    Tf = 0.5 * gamma * mu * a * Wf
    T0 = c1 / Kw + Tf
    M, r = bit_trapezoid(Jb, K, dt, A0, A1, w)
    om = 0.0
    if r > T0 + ws or (mode > 0 and r > Tf + wd):
        a2, a1, a0 = M * Za, M * Kw + (Tf + wd - r) * Za, (Tf + wd - r) * Kw + c1
        disc = a1 * a1 - 4.0 * a2 * a0
        if disc >= 0.0:
            q = -0.5 * (a1 + math.copysign(math.sqrt(disc), a1))
            x1, x2 = q / a2, (a0 / q if q != 0.0 else 0.0)
            big = max(x1, x2)
            if a0 < 0.0 or (mode > 0 and a1 < 0.0 and big > 0.0):
                om = big
        if om > 0.0:
            mode = 1
    elif r < -(Tf + ws) or (mode < 0 and r < -(Tf + wd)):
        om = (r + Tf + wd) / M
        mode = -1 if om < 0.0 else 0
        om = min(om, 0.0)
    if om == 0.0:
        mode = 0
    if om > 0.0 and R > wfm:
        v = om * (R - wfm) / (Za * om + Kw)
        T = c1 / (Za * om + Kw) + Tf
    elif R <= 0.0:
        v, T = R / Za, 0.0
    else:
        v = 0.0
        T = (c1 / Kw + Tf) if om > 0.0 else (min(max(r, -T0), T0) if mode == 0 else -Tf)
    W = R - Za * v
    return om, mode, v, W, T


@njit(cache=True, error_model="numpy")
def _guests_in(M, A0, Aa0, a, b, aa, ba, Za, swh, sMh, first, count, fs, fk, k2, k1, k0, ig0, S_t, lo, frac, Fd, ir, Mu,
               mode, mus, kind, gv, gu, bra, bMa, bru, bMu, bFk, bs):
    """The first half of a step's interior nodes, read before anything is written (``A0``, ``Aa0``:
    the top cells' down-going invariants of the step's start): each torsional guest's contact
    (:func:`_contact_start`) at its normal force, ``kind[i]``: 0 stuck, 1 closed form (``gv``,
    ``gu``), 2 sliding (batched for :func:`_slide`), 3 no contact, 4 its tension needs this step's
    value at a host above across an impedance jump (solved in :func:`_guests_out`). Returns the
    sliding count."""
    nb = 0
    Fup = Fd[0]  # this step's tension at the host above, where it does not wait for that host's speed
    up_known = True
    for j in range(1, M):
        Aa = Aa0 if j == 1 else aa[j - 1]
        Ba = ba[j]
        cnt = count[j]
        if cnt > 0:
            sa, sM = swh[j] * (Ba - Aa), sMh[j]
            for i in range(first[j], first[j] + cnt):
                if not (fk[i] > 0.0 or fs[i] > 0.0):
                    kind[i] = 3
                    continue
                g = 1.0
                if k2[i] != 0.0 or k1[i] != 0.0:  # F_N at the live tension (curved hole)
                    q, f = lo[i], frac[i]
                    if q == j - 1:
                        if not up_known:
                            kind[i] = 4
                            continue
                        T = S_t[i] + (1.0 - f) * Fup + f * Fd[j]
                    else:
                        T = S_t[i] + (1.0 - f) * Fd[q] + f * Fd[q + 1]
                    g = math.sqrt(max(k2[i] * T * T + 2.0 * k1[i] * T + k0[i], 0.0)) * ig0[i]
                A = A0 if i == 1 else a[i - 1]
                ru, Fs, Fk = (A - b[i]) * ir[i], fs[i] * g, fk[i] * g
                c, v, u, sl = _contact_start(sa, sM, ru, Mu[i], Fs, Fk, mode[i], mus[i])
                kind[i], gv[i], gu[i] = c, v, u
                mode[i] = 0 if c == 0 else 1
                mus[i] = sl if c == 2 else 0.0
                if c == 2:
                    bra[nb], bMa[nb], bru[nb], bMu[nb], bFk[nb], bs[nb] = sa, sM, ru, Mu[i], Fk, sl
                    nb += 1
        up_known = Za[j - 1] == Za[j]  # then this step's tension at j is ½(Aa + Ba) whatever its speed
        Fup = 0.5 * (Aa + Ba)
    return nb


@njit(cache=True, error_model="numpy")
def _guests_out(M, dt, carry, carry_a, a, b, w, th, aa, ba, va, Fd, Z, Za, Mah, swh, sMh, first, count, fs, fk, k2, k1, k0,
                ig0, S_t, lo, frac, ir, Mu, iMt, mode, mus, kind, gv, gu, bra, bMa, bru, bMu, bFk, bs, bstep):
    """The second half: each guest's speeds (the batched ones finished where their last step was over
    1e-7 s), the hosts' speeds ``v = Σ s v_i`` and tensions, the invariants emitted, in order (the
    carries passed on). Returns the carries into the bit: ``(carry, carry_a)``."""
    k = 0
    for j in range(1, M):
        Aa = carry_a
        Ba = ba[j]
        ra = Ba - Aa
        cnt = count[j]
        if cnt == 0:
            vj = ra / Mah[j]
        else:
            sw = swh[j]
            sa, sM = sw * ra, sMh[j]
            vj = 0.0
            for i in range(first[j], first[j] + cnt):
                A = carry
                B = b[i]
                wo = w[i]
                c = kind[i]
                if c == 3:
                    vi = ra / Mah[j]
                    wi = (A - B) * iMt[i]
                else:
                    if c == 2:
                        sl = bs[k]
                        if not abs(bstep[k]) <= 1e-7 * sl:
                            sl = _newton(bra[k] * bra[k], bMa[k], bru[k] * bru[k], bMu[k], bFk[k], sl)
                        vi, ui = _sliding(bra[k], bMa[k], bru[k], bMu[k], bFk[k], sl)
                        mus[i] = sl
                        k += 1
                    elif c == 4:  # the host above is solved: its tension is this step's
                        vi, ui = _late_guest(i, j, sa, sM, (A - B) * ir[i], Mu, fs, fk, k2, k1, k0, ig0, S_t, lo,
                                             frac, Fd, mode, mus)
                    else:
                        vi, ui = gv[i], gu[i]
                    wi = ui * ir[i]
                vj += sw * vi
                w[i] = wi
                th[i] += 0.5 * dt * (wo + wi)
                carry = a[i]
                a[i] = B + 2.0 * Z[i] * wi
                b[i - 1] = A - 2.0 * Z[i - 1] * wi
        va[j] = vj
        Fd[j] = 0.5 * (Aa + Za[j - 1] * vj + Ba - Za[j] * vj)
        carry_a = aa[j]
        aa[j] = Ba - 2.0 * Za[j] * vj
        ba[j - 1] = Aa + 2.0 * Za[j - 1] * vj
    return carry, carry_a


@njit(cache=True, inline="always", error_model="numpy")
def _late_guest(i, j, sa, sM, ru, Mu, fs, fk, k2, k1, k0, ig0, S_t, lo, frac, Fd, mode, mus):
    """A guest whose normal force waits for this step's tension at the host above (kind 4)."""
    f = frac[i]
    T = S_t[i] + (1.0 - f) * Fd[j - 1] + f * Fd[j]
    g = math.sqrt(max(k2[i] * T * T + 2.0 * k1[i] * T + k0[i], 0.0)) * ig0[i]
    vi, ui, mi, sl = contact2d(sa, sM, ru, Mu[i], fs[i] * g, fk[i] * g, mode[i], mus[i])
    mode[i] = mi
    mus[i] = sl
    return vi, ui


@njit(cache=True, error_model="numpy")
def _row(P, tw, tT, a, b, Z, w, th, yt, mode, speed_mode, d0, fs0, fk0, Abit, va, Fd, S_t, lo, frac, bitT, cutting,
         W, hook, dn, buf, sc):
    """The state at a step as one output row: the torsional fields (``waves._record``) and the
    axial speed and tension at the torsional nodes, the scalars."""
    _record(P, tw, tT, a, b, Z, w, th, yt, mode, speed_mode, d0, fs0, fk0, Abit, buf[0:1], buf[1:2], buf[2:3], sc, 0)
    n = Z.size
    for i in range(n + 1):
        j, f = lo[i], frac[i]
        buf[3, i] = (1.0 - f) * va[j] + f * va[j + 1]
        buf[4, i] = S_t[i] + (1.0 - f) * Fd[j] + f * Fd[j + 1]
    if cutting:
        sc[0, 0] = bitT
    sc[0, 3] = va[va.size - 1]
    sc[0, 4] = W
    sc[0, 5] = hook
    sc[0, 6] = dn


@njit(cache=True, error_model="numpy")
def _mix(pb, ps, nb, ns, out, osc, j, f):
    for k in range(pb.shape[0]):  # p + f (n − p): exactly p where nothing changed
        for i in range(pb.shape[1]):
            out[j, k, i] = pb[k, i] + f * (nb[k, i] - pb[k, i])
    for k in range(ps.shape[1]):
        osc[j, k] = ps[0, k] + f * (ns[0, k] - ps[0, k])
    osc[j, 2] = ps[0, 2] if f < 0.5 else ns[0, 2]


@njit(cache=True, nogil=True, error_model="numpy")
def run_axial(P, tw, tT, Z, d, fs, fk, Jt, Jb, dt, nsteps, speed_mode, a, b, w, th, mode, yt, Za, da, aa, ba, va, Fd,
              S_t, first, count, lo, frac, rad, k2, k1, k0, ig0, mus, rate_mode, V, Ftop, Wbit, cut, hook0, T0,
              t_out, out, osc, hist, hs):
    iMt, Mu, ir = np.zeros(Z.size + 1), np.zeros(Z.size + 1), np.zeros(Z.size + 1)
    for i in range(1, Z.size):
        Mt = Z[i - 1] + Z[i] + d[i]
        iMt[i], Mu[i], ir[i] = 1.0 / Mt, Mt / (rad[i] * rad[i]), 1.0 / rad[i]
    return _march(P, tw, tT, Z, d, fs, fk, Jt, Jb, dt, nsteps, speed_mode, a, b, w, th, mode, yt, Za, da, aa, ba, va,
                  Fd, S_t, first, count, lo, frac, iMt, Mu, ir, k2, k1, k0, ig0, mus, rate_mode, V, Ftop, Wbit, cut,
                  hook0, T0, t_out, out, osc, hist, hs)


@njit(cache=True, error_model="numpy")
def _march(P, tw, tT, Z, d, fs, fk, Jt, Jb, dt, nsteps, speed_mode, a, b, w, th, mode, yt, Za, da, aa, ba, va, Fd,
           S_t, first, count, lo, frac, iMt, Mu, ir, k2, k1, k0, ig0, mus, rate_mode, V, Ftop, Wbit, cut, hook0, T0,
           t_out, out, osc, hist, hs):
    """March ``nsteps`` common steps of both waves from the state (torsional as :func:`waves.run`;
    axial: ``aa``/``ba`` the deviation invariants in flight, cell j's down-going one arriving at
    node j+1, its up-going one at node j; ``va`` the node speeds, ``Fd`` the node tensions' deviation
    from the hanging tension), writing output rows at ``t_out`` (linear between steps): ``out[j]``
    (5, N+1) = speed, torque, angle, axial speed, tension at the torsional nodes; ``osc[j]`` the
    scalars. ``rate_mode``: the top moves at ``V``; else its deviation tension is ``Ftop``. The bit
    carries ``Wbit`` (torsional laws) or cuts (``cut``, 8 values), regeneratively where ``hist`` (its
    record, :mod:`.waves_regen`) has more than one column. Returns the outputs written."""
    n = Z.size
    M = Za.size
    nout = t_out.size
    cutting = cut.size > 0
    regen = hist.shape[1] > 1
    ys = np.empty_like(yt)
    D = np.empty((4, yt.size))
    pb, nb = np.empty((5, n + 1)), np.empty((5, n + 1))
    ps, ns = np.empty((1, NSC)), np.empty((1, NSC))
    kind = np.zeros(n + 1, dtype=np.int64)
    # per host: its axial mass Z_u + Z_l + d_a, each guest's share s = 1/count, and of the mass
    Mah, swh, sMh = np.zeros(M), np.zeros(M), np.zeros(M)
    for j in range(1, M):
        Mah[j] = Za[j - 1] + Za[j] + da[j]
        if count[j] > 0:
            swh[j] = 1.0 / count[j]
            sMh[j] = swh[j] * Mah[j]
    gv, gu = np.zeros(n + 1), np.zeros(n + 1)
    bra, bMa, bru, bMu, bFk, bs, bstep = (np.zeros(n + 1), np.zeros(n + 1), np.zeros(n + 1), np.zeros(n + 1),
                                          np.zeros(n + 1), np.zeros(n + 1), np.zeros(n + 1))
    K = Z[n - 1] + P[ms.C_BIT] + d[n]
    A_bit = b[n - 1] + 2.0 * Z[n - 1] * w[n]
    B_top = a[0] - 2.0 * Z[0] * w[0]
    wset = td.speed(P, ms.TD0)
    ws_bit, wd_bit = P[ms.WS_BIT], P[ms.WD_BIT]
    W = Wbit if not cutting else -(aa[M - 1] + Za[M - 1] * va[M])
    T_bit = T0  # the cutting bit's torque at the start
    jo = 0
    while jo < nout and t_out[jo] <= 0.0:
        _row(P, tw, tT, a, b, Z, w, th, yt, mode, speed_mode, d[0], fs[0], fk[0], A_bit, va, Fd, S_t, lo, frac, T_bit,
             cutting, W, hook0 + Fd[0], hs[H_DN] if regen else math.nan, pb, ps)
        _mix(pb, ps, pb, ps, out, osc, jo, 0.0)
        jo += 1
    fresh = False
    for k in range(nsteps):
        t1 = (k + 1) * dt
        due = jo < nout and t_out[jo] <= t1 * (1.0 + 1e-13)
        if due and not fresh:
            _row(P, tw, tT, a, b, Z, w, th, yt, mode, speed_mode, d[0], fs[0], fk[0], A_bit, va, Fd, S_t, lo, frac,
                 T_bit, cutting, W, hook0 + Fd[0], hs[H_DN] if regen else math.nan, pb, ps)
        # the top: torsional node 0 (the drive), axial node 0 (the hoist)
        carry, B_top = top_node(P, a, b, w, th, yt, mode, Z[0], d[0], Jt, dt, fs[0], fk[0], speed_mode, wset, B_top,
                                D, ys)
        Ba = ba[0]
        if rate_mode:
            va[0] = V
            Fd[0] = Ba - Za[0] * V
        else:
            Fd[0] = Ftop
            va[0] = (Ba - Ftop) / Za[0]
        carry_a = aa[0]
        aa[0] = Fd[0] - Za[0] * va[0]
        # the interior axial nodes and their torsional guests: read, the sliding contacts batched, written
        nsl = _guests_in(M, carry, carry_a, a, b, aa, ba, Za, swh, sMh, first, count, fs, fk, k2, k1, k0, ig0, S_t, lo,
                         frac, Fd, ir, Mu, mode, mus, kind, gv, gu, bra, bMa, bru, bMu, bFk, bs)
        _slide(bra, bMa, bru, bMu, bFk, bs, bstep, nsl)
        carry, carry_a = _guests_out(M, dt, carry, carry_a, a, b, w, th, aa, ba, va, Fd, Z, Za, Mah, swh, sMh, first,
                                     count, fs, fk, k2, k1, k0, ig0, S_t, lo, frac, ir, Mu, iMt, mode, mus, kind, gv,
                                     gu, bra, bMa, bru, bMu, bFk, bs, bstep)
        # the bit
        wo = w[n]
        if regen:
            wn, mn, vb, W, T_bit = regen_step(cut, Za[M - 1], carry_a, Jb, K, dt, A_bit, carry, w[n], mode[n],
                                              ws_bit, wd_bit, va[M], hist, hs)
        elif cutting:
            wn, mn, vb, W, T_bit = cut_step(cut, Za[M - 1], carry_a, Jb, K, dt, A_bit, carry, w[n], mode[n],
                                            ws_bit, wd_bit)
        else:
            wn, mn = bit_step(P, tw, tT, Jb, K, dt, A_bit, carry, w[n], mode[n])
            vb = (-W - carry_a) / Za[M - 1]
        w[n] = wn
        mode[n] = mn
        th[n] += 0.5 * dt * (wo + wn)
        A_bit = carry
        b[n - 1] = carry - 2.0 * Z[n - 1] * wn
        va[M] = vb
        Fd[M] = -W
        ba[M - 1] = -W + Za[M - 1] * vb
        if due:
            _row(P, tw, tT, a, b, Z, w, th, yt, mode, speed_mode, d[0], fs[0], fk[0], A_bit, va, Fd, S_t, lo, frac,
                 T_bit, cutting, W, hook0 + Fd[0], hs[H_DN] if regen else math.nan, nb, ns)
            while jo < nout and t_out[jo] <= t1 * (1.0 + 1e-13):
                f = min(max((t_out[jo] - k * dt) / dt, 0.0), 1.0)
                _mix(pb, ps, nb, ns, out, osc, jo, f)
                jo += 1
            pb, nb = nb, pb
            ps, ns = ns, ps
        fresh = due
    return jo
