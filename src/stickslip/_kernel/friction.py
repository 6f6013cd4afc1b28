"""Friction laws, written once (numba). Torques are magnitudes for a bit speed magnitude ≥ 0.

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

from .layout import I_GAMMA, I_LAW, I_MUC, I_MUS, I_TD, I_TS, I_WR, LAW_COULOMB, LAW_PAVONE


@njit(cache=True, inline="always")
def dynamic_torque(P, tw, tT, speed):
    """Sliding friction torque magnitude (N·m) at bit speed magnitude ``speed`` (rad/s)."""
    law = int(P[I_LAW])
    if law == LAW_COULOMB:
        return P[I_TD]
    if law == LAW_PAVONE:
        return P[I_WR] * (P[I_MUC] + (P[I_MUS] - P[I_MUC]) * math.exp(-P[I_GAMMA] * speed))
    return np.interp(speed, tw, tT)


@njit(cache=True, inline="always")
def static_torque(P):
    """Static friction limit (N·m): the largest torque a stuck bit holds."""
    return P[I_TS]


@njit(cache=True)
def dynamic_torque_array(P, tw, tT, speeds):
    """:func:`dynamic_torque` over an array of speed magnitudes (rad/s)."""
    out = np.empty(speeds.shape[0])
    for i in range(speeds.shape[0]):
        out[i] = dynamic_torque(P, tw, tT, abs(speeds[i]))
    return out
