"""Runs of the axial–torsional wave solver (:mod:`.waves_axial`): the state, the march, the
axial run variables (``bit_axial_speed``, ``wob``, ``hookload``; ``axial_speed``, ``tension`` on
``depth``)."""

from __future__ import annotations

import math

import numpy as np

from ..errors import ConfigError
from . import multi_section as ms
from . import top_drive as td
from .waves_axial import NSC, run_axial

__all__ = ["axial_arrays", "initial_axial", "march_axial", "AXIAL_VARIABLES"]

#: name, units, long name
AXIAL_VARIABLES = (("bit_axial_speed", "m/s", "bit speed down the hole"), ("wob", "N", "weight on bit"),
                   ("hookload", "N", "hook load (string only)"), ("axial_speed", "m/s", "axial speed along the string"),
                   ("tension", "N", "tension along the string (compression < 0)"))


def axial_arrays(p):
    """The kernel's per-node arrays of the axial record (ig0 = 1/F_N-scale at the hanging tension)."""
    ax = p.axial
    T = ax.static_t
    g0 = np.sqrt(np.maximum(ax.k2 * T * T + 2.0 * ax.k1 * T + ax.k0, 0.0))
    ig0 = np.where(g0 > 0, 1.0 / np.where(g0 > 0, g0, 1.0), 0.0)
    fs = np.array(ax.force_static, float)
    fk = np.array(ax.force_dynamic, float)
    fs[0] = fs[-1] = fk[0] = fk[-1] = 0.0  # the ends' contacts are the drive's and the bit's (1-D)
    cut = np.array(ax.cutting, float) if ax.cutting else np.zeros(0)
    return fs, fk, ig0, cut


def _bit_steady(p, P, tw, tT, W_speed, V):
    """(WOB (N), bit torque (N·m)) of steady drilling at Ω, V: the cutting closed forms or the
    torsional law with the given WOB."""
    ax = p.axial
    if ax.cutting:
        a, n, eps, zeta, sigma, l, mu, gamma = ax.cutting
        if V < 0:
            raise ConfigError("hoist.rate", "'equilibrium' with the cutting bit needs the bit moving down (rate ≥ 0)")
        dn = 2 * math.pi * V / (n * W_speed)
        return a * l * sigma + n * a * zeta * eps * dn, 0.5 * n * a * a * eps * dn + 0.5 * gamma * mu * a * a * l * sigma
    return ax.wob, ms.dynamic_torque(P, ms.F0, tw, tT, abs(W_speed))


def initial_axial(cfg, p, P, tw, tT):
    """The torsional state (as ``waves_run.initial_state``) and the axial one: hanging at rest, or
    steady drilling at the drive's speed and the block speed (``simulation.initial =
    "equilibrium"``: rate mode, a drive imposing its speed, and no axial wall friction — block speed
    0 or no wall contact; the sub-node split of a host's balance has no uniform-speed equilibrium
    with unequal axial wall forces)."""
    from .waves import wave_arrays as _arrays

    ax = p.axial
    Z, d, _, _ = _arrays(p)
    fs, fk, ig0, cut = axial_arrays(p)
    n, M = Z.size, ax.cells
    a, b, w, th = np.zeros(n), np.zeros(n), np.zeros(n + 1), np.zeros(n + 1)
    mode = np.zeros(n + 1, dtype=np.int64)
    yt = np.zeros(1 + M_TD())
    aa, ba, va, Fd, mus = np.zeros(M), np.zeros(M), np.zeros(M + 1), np.zeros(M + 1), np.zeros(n + 1)
    if p.top_mode == "speed":
        w[0] = float(P[ms.TD0 + td.T_W])
        a[0] = 2.0 * Z[0] * w[0]
    if ax.hoist == "rate":  # the block speed imposed from t = 0, as the drive's speed
        va[0] = ax.rate
        Fd[0] = -ax.impedance[0] * ax.rate
        aa[0] = 2.0 * Fd[0]
    else:  # the hook load held from t = 0
        Fd[0] = ax.load - float(ax.static[0])
        va[0] = -Fd[0] / ax.impedance[0]
        aa[0] = 2.0 * Fd[0]
    T0 = 0.0
    steady = cfg.get("simulation.initial") == "equilibrium"
    if steady:
        T0 = _equilibrium(cfg, p, P, tw, tT, Z, d, fk, ig0, (a, b, w, mode, yt, aa, ba, va, Fd, mus))
    return (a, b, w, th, mode, yt, aa, ba, va, Fd, mus, T0) + _record(p, P, w[n], va[M], steady)


def _record(p, P, Om, V, steady):
    """The regenerative bit's record and scalars (:mod:`.waves_regen`; one empty column otherwise)."""
    from . import waves_regen as wr

    ax = p.axial
    if not ax.regenerative:
        return np.zeros((2, 1)), np.zeros(wr.NH)
    dt, nb = float(p.time_step), ax.cutting[1]
    size = wr.record_size(2 * math.pi / (nb * abs(float(P[ms.TD0 + td.T_W]))), dt)
    hist, hs = wr.new_record(size, 0.0, 0.0, V, Om, dt, steady)
    hs[wr.H_DN] = 2 * math.pi * V / (nb * Om) if steady and Om > 0 else 0.0
    return hist, hs


def M_TD():
    from .waves import M_TD as m

    return m


def _equilibrium(cfg, p, P, tw, tT, Z, d, fk, ig0, state):
    a, b, w, mode, yt, aa, ba, va, Fd, mus = state
    ax = p.axial
    blk = P[ms.TD0:ms.TD0 + td.NTD]
    if p.top_mode != "speed" and int(blk[td.T_KIND]) != td.STEADY_IMPOSED:
        raise ConfigError("simulation.initial", "'equilibrium' with dynamics.method = 'characteristics' needs "
                                                "a drive that imposes its speed (speed, pi, soft_torque, z_torque)")
    V = ax.rate
    if ax.hoist != "rate":
        raise ConfigError("simulation.initial", "'equilibrium' with dynamics.axial needs hoist.mode = 'rate'")
    if V != 0.0 and np.any(np.asarray(ax.force_dynamic)[1:-1] > 0):
        raise ConfigError("simulation.initial", "'equilibrium' with dynamics.axial and wall contact needs "
                                                "hoist.rate = 0 (start from rest to reach steady tripping)")
    Om = float(blk[td.T_W])
    Wb, Tb = _bit_steady(p, P, tw, tT, Om, V)
    Za, n, M = ax.impedance, Z.size, ax.cells
    F = -Wb  # the cell's deviation tension, from the bit up
    va[:] = V
    Fd[M] = F
    for j in range(M - 1, -1, -1):
        aa[j], ba[j] = F - Za[j] * V, F + Za[j] * V
        Fabove = F - ax.damping[j] * V if j > 0 else F
        Fd[j] = 0.5 * (F + Fabove) if j > 0 else F
        F = Fabove
    s = 1 if Om > 0 else (-1 if Om < 0 else 0)
    w[:] = Om
    mode[:] = s
    mode[1:n] = 1
    tau = s * (Tb + P[ms.WD_BIT]) + (P[ms.C_BIT] + d[n]) * Om
    lo, fr = ax.lo, ax.frac
    for e in range(n - 1, -1, -1):
        a[e], b[e] = tau + Z[e] * Om, tau - Z[e] * Om
        T = ax.static_t[e] + (1 - fr[e]) * Fd[lo[e]] + fr[e] * Fd[lo[e] + 1]
        g = math.sqrt(max(ax.k2[e] * T * T + 2 * ax.k1[e] * T + ax.k0[e], 0.0)) * ig0[e]
        tau += d[e] * Om + s * (fk[e] * g * ax.radius[e] if e > 0 else float(np.ravel(p.wall_dynamic)[0]))
    yt[0] = Om
    top = tau + P[ms.C_TOP] * Om
    td.fill_steady(P, ms.TD0, yt, 1, Om, a[0] - Z[0] * Om, top, M_TD())
    return Tb


def march_axial(p, P, tw, tT, state, t_out, t_end):
    """Run from ``state`` to ``t_end`` (s), outputs at ``t_out``: ((speed, torque, angle, axial
    speed, tension) rows (m, 5, N + 1), scalars (m, 6))."""
    from .waves import wave_arrays as _arrays

    ax = p.axial
    Z, d, _, _ = _arrays(p)
    fs, fk, ig0, cut = axial_arrays(p)
    a, b, w, th, mode, yt, aa, ba, va, Fd, mus, T0, hist, hs = state
    n = Z.size
    dt = float(p.time_step)
    nsteps = int(math.ceil(t_end / dt * (1 - 1e-12)))
    m = t_out.size
    out, osc = np.full((m, 5, n + 1), np.nan), np.full((m, NSC), np.nan)
    Jt = float(p.top_inertia) if p.top_mode != "speed" else 1.0
    hook0 = float(ax.static[0])
    Ftop = (ax.load - hook0) if ax.hoist == "load" else 0.0
    run_axial(P, tw, tT, Z, d, fs, fk, Jt, float(p.bit_inertia), dt, nsteps, p.top_mode == "speed", a, b, w, th, mode,
              yt, ax.impedance, ax.damping, aa, ba, va, Fd, ax.static_t, ax.first, ax.count, ax.lo, ax.frac,
              ax.radius, ax.k2, ax.k1, ax.k0, ig0, mus, ax.hoist == "rate", float(ax.rate), Ftop, float(ax.wob), cut,
              hook0, float(T0), np.ascontiguousarray(t_out, dtype=float), out, osc, hist, hs)
    return out, osc
