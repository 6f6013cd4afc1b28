"""The regenerative bit of the axial–torsional wave solver (``friction.law = "regenerative"``).

The depth of cut per blade is what the blade ahead left (the RGD model's state-dependent delay,
:mod:`.rgd`): ``d_n(t) = U(t) − U(t − t_n)`` with ``Φ(t) − Φ(t − t_n) = 2π/n``. The bit keeps its
own record of (angle Φ, axial position U) in a ring buffer: a new entry at every step where the
angle passes the newest recorded one, so the record is monotone in angle and a stuck or
back-turning bit does not use it up. ``U(t − t_n)`` is found by walking the record from the last
step's place (the lag moves by about one entry per step) and interpolating linearly in angle
between the two entries around ``Φ − 2π/n`` (before the oldest entry: the oldest entry's U, the
flat bottom the bit started on).

Per step, with ``R = −A_a`` the force the string presses the still (massless) bit with and
``U' = U + ½Δt(v₀ + v)`` the trapezoidal position, ``d_n = d₀ + ½Δt v`` is linear in the new speed
v, and the bit's force ``W(v)`` a monotone graph: ``K_w d_n + W_f`` while ``d_n > 0`` (wear flats
``W_f = a l σ`` moving down, ``∈ [0, a l σ]`` held at v = 0, ``0`` moving up), 0 while ``d_n ≤ 0``
(lifted: bit bounce; touching down at ``d_n = 0`` the flats hold within ``[0, a l σ]``). The
balance ``R − Z_a v ∈ W(v)`` has one root, found in closed form branch by branch. The torque
``T = ½ n a² ε d_n⁺ + ½ γ μ a W_f`` then does not depend on ω, and the torsional bit step is the
set-valued Coulomb one with that limit. The lag is evaluated at the predicted angle
``Φ + Δt ω₀`` and once more at the new angle (one fixed-point correction).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from .waves import bit_trapezoid

TWO_PI = 2.0 * math.pi
H_U, H_PHI, H_HEAD, H_COUNT, H_J, H_DN, H_BR, NH = 0, 1, 2, 3, 4, 5, 6, 7  # the bit's scalars (hs)
LIFTED, CUT, HELD, UP, TOUCH = 0, 1, 2, 3, 4  # the axial branches
LAG_FACTOR = 64  # the record holds this many steady lags at the drive's speed (at least MIN_RECORD entries)
MIN_RECORD = 1024


def record_size(lag, dt):
    """Entries of the ring buffer: LAG_FACTOR steady lags ``2π/(nΩ)`` of ``dt``, at least MIN_RECORD."""
    if not (math.isfinite(lag) and lag > 0):
        return 1 << 16
    return int(min(max(LAG_FACTOR * lag / dt, MIN_RECORD), 1 << 24))


def new_record(size, U0, phi0, V, Om, dt, steady):
    """``(hist, hs)``: the record and the bit's scalars. ``steady``: the bit drilled at (Ω, V) for
    ever (a full record ``Φ = Φ₀ + Ω t``, ``U = U₀ + V t`` at the steps t ≤ 0); else one entry, the
    bit at rest on a flat bottom."""
    hist = np.zeros((2, size))
    hs = np.zeros(NH)
    hs[H_U], hs[H_PHI] = U0, phi0
    if steady and Om > 0:
        t = -np.arange(size)[::-1] * dt
        hist[0], hist[1] = phi0 + Om * t, U0 + V * t
        hs[H_HEAD], hs[H_COUNT], hs[H_BR] = size - 1, size, CUT
    else:
        hist[0, 0], hist[1, 0] = phi0, U0
        hs[H_HEAD], hs[H_COUNT] = 0, 1
    return hist, hs


@njit(cache=True, error_model="numpy")
def delayed(hist, hs, phi):
    """U where the record's angle is ``phi`` (linear in angle), walking from the last place ``hs[H_J]``
    (entries back from the newest, kept there)."""
    L = hist.shape[1]
    head, cnt = int(hs[H_HEAD]), int(hs[H_COUNT])
    j = min(int(hs[H_J]), cnt - 1)
    while j > 0 and hist[0, (head - j + 1) % L] <= phi:
        j -= 1
    while j < cnt - 1 and hist[0, (head - j) % L] > phi:
        j += 1
    hs[H_J] = j
    e0 = (head - j) % L
    p0 = hist[0, e0]
    if j == 0 or p0 > phi:  # past the newest entry, or before the oldest one
        return hist[1, e0]
    e1 = (head - j + 1) % L
    p1 = hist[0, e1]
    return hist[1, e0] + (phi - p0) / (p1 - p0) * (hist[1, e1] - hist[1, e0])


@njit(cache=True, inline="always", error_model="numpy")
def axial(R, Za, Kw, wfm, d0, h):
    """The root of ``R − Z_a v ∈ W(v)``, ``d_n = d₀ + h v``: ``(v, W, d_n, W_f, branch)``."""
    vl = R / Za
    if d0 + h * vl <= 0.0:  # lifted: nothing under the bit
        return vl, 0.0, d0 + h * vl, 0.0, LIFTED
    v = (R - wfm - Kw * d0) / (Za + h * Kw)
    if d0 > 0.0:
        if v > 0.0:  # cutting, the wear flats sliding
            return v, wfm + Kw * (d0 + h * v), d0 + h * v, wfm, CUT
        if R - Kw * d0 >= 0.0:  # held: the flats carry what the cutters do not
            return 0.0, R, d0, R - Kw * d0, HELD
        v = (R - Kw * d0) / (Za + h * Kw)  # moving up, the flats off, the cutters still in the rock
        return v, Kw * (d0 + h * v), d0 + h * v, 0.0, UP
    vt = -d0 / h  # touching down (d_n = 0) at vt ≥ 0
    if v > vt:
        return v, wfm + Kw * (d0 + h * v), d0 + h * v, wfm, CUT
    return vt, R - Za * vt, 0.0, R - Za * vt, TOUCH


@njit(cache=True, inline="always", error_model="numpy")
def torsion(Tl, M, r, mode, ws, wd):
    """The bit's set-valued torsional step ``M ω + T ∋ r``, sliding torque ``Tl``: ``(ω, mode, T)``."""
    if r > Tl + ws or (mode > 0 and r > Tl + wd):
        om = (r - Tl - wd) / M
        if om > 0.0:
            return om, 1, Tl
    elif r < -(Tl + ws) or (mode < 0 and r < -(Tl + wd)):
        om = (r + Tl + wd) / M
        if om < 0.0:
            return om, -1, -Tl
    return 0.0, 0, min(max(r, -Tl), Tl)


@njit(cache=True, error_model="numpy")
def regen_step(cut, Za, Aa, Jb, K, dt, A0, A1, w, mode, ws, wd, v0, hist, hs):
    """One step of the regenerative bit (arguments as :func:`.waves_axial.cut_step`, ``v0`` the bit's
    axial speed of the step's start, ``hist``/``hs`` its record): ``(ω, mode, v, W, T)``; the
    position, angle, record and ``hs[H_DN]`` (the depth of cut) advanced."""
    a, n, eps, zeta, sigma, l, mu, gamma = cut[0], cut[1], cut[2], cut[3], cut[4], cut[5], cut[6], cut[7]
    Kw, Kt, wfm, Tfr = n * a * zeta * eps, 0.5 * n * a * a * eps, a * l * sigma, 0.5 * gamma * mu * a
    lag = TWO_PI / n
    R, h = -Aa, 0.5 * dt
    U, phi = hs[H_U], hs[H_PHI]
    M, r = bit_trapezoid(Jb, K, dt, A0, A1, w)
    pn = phi + dt * w
    om, mo, v, W, T, dn, br, hu, u0 = 0.0, mode, 0.0, 0.0, 0.0, 0.0, 0, h, U + h * v0
    for _ in range(2):  # the lag at the predicted angle, then at the new one
        d0 = u0 - delayed(hist, hs, pn - lag)
        v, W, dn, Wf, br = axial(R, Za, Kw, wfm, d0, hu)
        if br != int(hs[H_BR]) and hu == h:  # a new branch: this step backward Euler (no trapezoid ringing)
            hu, u0 = dt, U
            d0 = u0 - delayed(hist, hs, pn - lag)
            v, W, dn, Wf, br = axial(R, Za, Kw, wfm, d0, hu)
        om, mo, T = torsion(Kt * max(dn, 0.0) + Tfr * Wf, M, r, mode, ws, wd)
        p1 = phi + h * (w + om)
        done = p1 == pn
        pn = p1
        if done:
            break
    hs[H_BR] = br
    hs[H_U] = u0 + hu * v
    hs[H_PHI] = pn
    hs[H_DN] = dn
    L = hist.shape[1]
    head = int(hs[H_HEAD])
    if pn > hist[0, head]:
        head = (head + 1) % L
        hist[0, head], hist[1, head] = pn, max(hs[H_U], u0 - d0)  # the bottom left: the deeper of bit and bottom
        hs[H_HEAD], hs[H_COUNT], hs[H_J] = head, min(hs[H_COUNT] + 1, L), hs[H_J] + 1
    return om, mo, v, W, T
