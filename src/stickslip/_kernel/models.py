"""Equations of motion of both models, written once (numba).

Drill string (paper eq. 1 with the damping matrix in its physical form, see docs/physics.md)::

    J1 Ω1' = k (φ2 − φ1) + Cs (Ω2 − Ω1) − C1 Ω1 − T_bit
    J2 Ω2' = T_top − C2 Ω2 − k (φ2 − φ1) − Cs (Ω2 − Ω1)

with ``T_top`` = STOR (torque mode), ``kp (Ω_ref − Ω2) + ki ∫(Ω_ref − Ω2)dt`` (PI mode), or Ω2
imposed (speed mode; the surface torque is then the reaction ``C2 Ω2 + k(φ2 − φ1) + Cs(Ω2 − Ω1)``).

Test rig (paper eq. 8–9)::

    J1 Ω1' = k (φ2 − φ1) + cs (Ω2 − Ω1) − C1 Ω1 − T_1
    Jm Ω2' = kT i − Cm Ω2 − Tf − k (φ2 − φ1) − cs (Ω2 − Ω1)
    L i'   = V − R i − ke Ω2
"""

from numba import njit

from .friction import dynamic_torque
from .layout import (
    I_C1, I_C2, I_CS, I_J1, I_J2, I_K, I_KE, I_KI, I_KP, I_KT, I_L, I_R, I_T2, I_TF, I_TOP, I_V,
    I_W, S_E, S_PHI, S_W1, S_W2, S_X, STUCK, TOP_MOTOR, TOP_PI, TOP_SPEED, TOP_TORQUE,
)


@njit(cache=True, inline="always")
def string_torque(P, y):
    """Torque the string transmits to the bit (N·m): ``k (φ2 − φ1) + Cs (Ω2 − Ω1)``."""
    return P[I_K] * y[S_X] + P[I_CS] * (y[S_W2] - y[S_W1])


@njit(cache=True, inline="always")
def stuck_torque(P, y):
    """Torque a stuck bit (Ω1 = 0) must hold (N·m); compared with the static limit."""
    return P[I_K] * y[S_X] + P[I_CS] * y[S_W2]


@njit(cache=True, inline="always")
def top_torque(P, y):
    """Driving torque at the top (N·m): STOR, PI output, motor torque kT·i, or the speed-mode reaction."""
    top = int(P[I_TOP])
    if top == TOP_TORQUE:
        return P[I_T2]
    if top == TOP_PI:
        return P[I_KP] * (P[I_W] - y[S_W2]) + P[I_KI] * y[S_E]
    if top == TOP_MOTOR:
        return P[I_KT] * y[S_E]
    return P[I_C2] * y[S_W2] + string_torque(P, y)


@njit(cache=True, inline="always")
def bit_torque(P, tw, tT, mode, y):
    """Friction torque on the bit (N·m) in ``mode`` (stuck: it balances the string)."""
    if mode == STUCK:
        return stuck_torque(P, y)
    s = 1.0 if mode > 0 else -1.0
    return s * dynamic_torque(P, tw, tT, max(s * y[S_W1], 0.0))


@njit(cache=True, inline="always")
def rhs(P, tw, tT, mode, y, D, j):
    """Right-hand side ``D[j] = f(y)`` of the model in ``mode`` (the system is autonomous).

    Writing into row ``j`` of a 2-D array (the Runge–Kutta stages) avoids creating a view per call.
    """
    ts = string_torque(P, y)
    if mode == STUCK:
        D[j, S_PHI] = 0.0
        D[j, S_W1] = 0.0
    else:
        D[j, S_PHI] = y[S_W1]
        D[j, S_W1] = (ts - P[I_C1] * y[S_W1] - bit_torque(P, tw, tT, mode, y)) / P[I_J1]
    D[j, S_X] = y[S_W2] - y[S_W1]
    top = int(P[I_TOP])
    if top == TOP_SPEED:
        D[j, S_W2] = 0.0
        D[j, S_E] = 0.0
        return
    D[j, S_W2] = (top_torque(P, y) - P[I_C2] * y[S_W2] - ts - P[I_TF]) / P[I_J2]
    if top == TOP_PI:
        D[j, S_E] = P[I_W] - y[S_W2]
    elif top == TOP_MOTOR:
        D[j, S_E] = (P[I_V] - P[I_R] * y[S_E] - P[I_KE] * y[S_W2]) / P[I_L]
    else:
        D[j, S_E] = 0.0
