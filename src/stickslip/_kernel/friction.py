"""Friction laws, written once (numba). Torques are magnitudes for a speed magnitude ≥ 0.

Every model keeps its friction law in a block of :data:`NF` entries of its parameter vector,
starting at an offset ``o`` of its choosing (the laws read ``P[o + F_*]``), and shares the batch's
speed–torque table ``(tw, tT)`` for the table law.

While the bit slips in direction ``s = ±1`` the friction torque on it is ``s · T_dyn(|Ω1|)``;
while it is stuck the friction balances the applied torque up to the static limit ``T_static``.

* ``coulomb`` (the paper's modified Coulomb law, eq. 12 with its cases in the physical order):
  ``T_dyn = T_d``, ``T_static = T_s ≥ T_d``.
* ``pavone`` (Pavone & Desplans 1994): ``T_dyn = WOB·R·(μc + (μs − μc)·exp(−γ|Ω1|))``,
  ``T_static = WOB·R·μs``.
* ``table``: ``T_dyn`` linearly interpolated in a speed–torque table (constant beyond its ends),
  ``T_static`` given or the table's value at zero speed.
"""

import math

import numpy as np
from numba import njit

LAW_COULOMB = 0
LAW_PAVONE = 1
LAW_TABLE = 2
LAWS = {"coulomb": LAW_COULOMB, "pavone": LAW_PAVONE, "table": LAW_TABLE}

# entries of the friction block (relative to its offset)
F_LAW = 0
F_TS = 1  # static friction limit (N m)
F_TD = 2  # Coulomb dynamic torque (N m)
F_WR = 3  # WOB * bit radius (N m), Pavone
F_MUS = 4  # static friction coefficient
F_MUC = 5  # dynamic (Coulomb) friction coefficient
F_GAMMA = 6  # Pavone decay (s/rad)
NF = 7


@njit(cache=True, inline="always", error_model="numpy")
def dynamic_torque(P, o, tw, tT, speed):
    """Sliding friction torque magnitude (N·m) at speed magnitude ``speed`` (rad/s)."""
    law = int(P[o + F_LAW])
    if law == LAW_COULOMB:
        return P[o + F_TD]
    if law == LAW_PAVONE:
        mus = P[o + F_MUS]
        muc = P[o + F_MUC]
        return P[o + F_WR] * (muc + (mus - muc) * math.exp(-P[o + F_GAMMA] * speed))
    return _interp(speed, tw, tT)


@njit(cache=True, error_model="numpy")
def curvature_bound(P, o, w_lo):
    """A bound on ``|T_dyn''(ω)|`` (N·m·s²/rad²) over all speeds ``ω ≥ w_lo > 0``: 0 for Coulomb,
    ``WOB·R·|μs − μc|·γ²·exp(−γ·w_lo)`` for Pavone (its curvature decreases with speed), inf for
    the table (its kinks have none)."""
    law = int(P[o + F_LAW])
    if law == LAW_COULOMB:
        return 0.0
    if law == LAW_PAVONE:
        g = P[o + F_GAMMA]
        return abs(P[o + F_WR] * (P[o + F_MUS] - P[o + F_MUC])) * g * g * math.exp(-g * w_lo)
    return math.inf


@njit(cache=True, inline="always", error_model="numpy")
def _interp(x, xp, fp):
    """Linear interpolation in an ascending table, constant beyond its ends (as ``np.interp``)."""
    n = xp.shape[0]
    if x <= xp[0]:
        return fp[0]
    if x >= xp[n - 1]:
        return fp[n - 1]
    lo = 0
    hi = n - 1
    while hi - lo > 1:
        mid = (lo + hi) // 2
        if xp[mid] <= x:
            lo = mid
        else:
            hi = mid
    return fp[lo] + (fp[hi] - fp[lo]) * (x - xp[lo]) / (xp[hi] - xp[lo])


@njit(cache=True, inline="always", error_model="numpy")
def contact_torque(P, o, tw, tT, mode, speed, held):
    """Friction torque (N·m) on a contact in ``mode``: stuck (0), it is ``held``, the torque the
    contact must hold; slipping in direction ``s = ±1``, it is ``s · T_dyn(max(s·speed, 0))``."""
    if mode == 0:
        return held
    s = 1.0 if mode > 0 else -1.0
    return s * dynamic_torque(P, o, tw, tT, max(s * speed, 0.0))


@njit(cache=True, inline="always", error_model="numpy")
def static_torque(P, o):
    """Static friction limit (N·m): the largest torque a stuck contact holds."""
    return P[o + F_TS]


@njit(cache=True, error_model="numpy")
def dynamic_torque_array(P, o, tw, tT, speeds):
    """:func:`dynamic_torque` over an array of speed magnitudes (rad/s)."""
    out = np.empty(speeds.shape[0])
    for i in range(speeds.shape[0]):
        out[i] = dynamic_torque(P, o, tw, tT, abs(speeds[i]))
    return out


def pack_friction(f, n):
    """``(block (n, NF), tw, tT)``: a friction record (:class:`~stickslip.params.Coulomb`,
    ``Pavone`` or ``Table``, each naming its ``law``; fields scalars or arrays over n points)."""
    B = np.zeros((n, NF))
    B[:, F_TS] = f.static_torque
    tw, tT = np.zeros(2), np.zeros(2)
    law = LAWS[f.law]
    if law == LAW_COULOMB:
        B[:, F_LAW] = LAW_COULOMB
        B[:, F_TD] = f.dynamic_torque
    elif law == LAW_PAVONE:
        B[:, F_LAW] = LAW_PAVONE
        B[:, F_WR] = np.asarray(f.wob) * np.asarray(f.radius)
        B[:, F_MUS] = f.static_coefficient
        B[:, F_MUC] = f.dynamic_coefficient
        B[:, F_GAMMA] = f.decay
    else:
        B[:, F_LAW] = LAW_TABLE
        tw, tT = np.asarray(f.speeds, float), np.asarray(f.torques, float)
    return B, tw, tT


def sliding_torque(friction, speed):
    """Sliding friction torque magnitude (N·m) of a law's record at speeds (rad/s), by the compiled law."""
    B, tw, tT = pack_friction(friction, 1)
    w = np.asarray(speed, dtype=float)
    return dynamic_torque_array(B[0], 0, tw, tT, np.atleast_1d(w).ravel()).reshape(w.shape)
