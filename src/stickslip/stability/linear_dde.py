"""Simulate a linear constant-delay equation ``x' = A0 x + A1 x(t − τ)`` (d ≤ 2) on the engine.

The companion of :func:`~stickslip.stability.dde.characteristic_roots`: the same equation in time,
by the method of steps on the engine's dense output (its memory, :mod:`stickslip._kernel.history`),
from a constant pre-history ``x(s) = x0`` for s ≤ 0. This module is also the smallest kernel with
memory (the contract of :mod:`stickslip.models.base`): two states, a constant delay, and — the
contract asks for a contact 0 — a friction contact on a third state held at 1, which never stops.
"""

import numpy as np
from numba import njit

from .._kernel.codes import FRICTION

NS = 3  # x (2), and the constant speed of the contact that never switches
NORM_STATES = 2  # (which the error norm leaves out: it never changes)
NOUT = 1
CYCLIC = -1
CONTACT_KIND = (FRICTION,)
CONTACT_VAR = (2,)
NHIST = NS
LAG_STATE = -1  # a constant delay
P_TAU, P_A0, P_A1, P_X0 = 0, 1, 5, 9
NP = 11


@njit(cache=True, error_model="numpy", inline="always")
def lag_value(P):
    return P[P_TAU]


@njit(cache=True, error_model="numpy", inline="always")
def rhs(P, tw, tT, M, H, t, y, D, j):
    """x' = A0 x + A1 x(t − τ) (the delayed state in ``H[0]``)."""
    for i in range(2):
        D[j, i] = (P[P_A0 + 2 * i] * y[0] + P[P_A0 + 2 * i + 1] * y[1]
                   + P[P_A1 + 2 * i] * H[0, 0] + P[P_A1 + 2 * i + 1] * H[0, 1])
    D[j, 2] = 0.0


@njit(cache=True, error_model="numpy", inline="always")
def hold(P, tw, tT, M, H, t, y, c):
    return 0.0


@njit(cache=True, error_model="numpy", inline="always")
def limits(P, c):
    return -1.0, 1.0


@njit(cache=True, error_model="numpy")
def outputs(P, tw, tT, M, H, t, y, O, io):
    O[io, 0] = H[0, 0]  # the delayed first component


@njit(cache=True, error_model="numpy")
def scales(P, tw, tT, w, sc):
    for i in range(2):
        sc[i] = 1e-6 * max(abs(P[P_X0]), abs(P[P_X0 + 1]), 1e-300)
    sc[2] = 1.0
    return P[P_TAU]


@njit(cache=True, error_model="numpy")
def speed_range(P, tw, tT):
    return 1.0, 1.0


@njit(cache=True, error_model="numpy")
def speed_balance(P, tw, tT, w):
    return 0.0


@njit(cache=True, error_model="numpy")
def impose(P, y):
    """The initial state x0 (and the contact's speed 1)."""
    y[0], y[1], y[2] = P[P_X0], P[P_X0 + 1], 1.0


@njit(cache=True, error_model="numpy")
def fill_steady(P, tw, tT, w, y):
    impose(P, y)


@njit(cache=True, error_model="numpy")
def dynamic_states(P, idx):
    idx[0], idx[1] = 0, 1
    return 2


@njit(cache=True, error_model="numpy")
def prehistory(P, y, PRE):
    """x(s) = x0 for s ≤ 0."""
    for i in range(NS):
        PRE[0, i] = y[i]
        PRE[1, i] = 0.0


# ------------------------------------------------------------------ declaration

def simulate_linear(A0, A1, tau, x0, t, *, rtol=1e-10, max_steps=2_000_000):
    """``x(t)`` of ``x' = A0 x + A1 x(t − τ)``, ``x = x0`` for t ≤ 0, at the times ``t`` (s, ascending).

    ``A0, A1``: scalars or 2 × 2 (1/s); ``tau`` > 0 (s); ``x0``: scalar or 2-vector. Returns
    ``(x, info)``: x of shape (len(t), d) and a dict with the run's ``status`` (0: ok), ``steps``
    and ``breaking_points`` (the instants the integrator stepped on: k·τ).
    """
    import sys

    from .._kernel import layout as L
    from .._kernel.build import engine
    from .._kernel.history import HM_NBP, HR_META
    from ..models.delay_base import _status_map, run_memory

    A0, A1 = np.atleast_2d(np.asarray(A0, float)), np.atleast_2d(np.asarray(A1, float))
    d = A0.shape[0]
    x0 = np.atleast_1d(np.asarray(x0, float))
    P = np.zeros(NP)
    P[P_TAU] = float(tau)
    P[P_A0:P_A0 + 4] = np.pad(A0, ((0, 2 - d), (0, 2 - d))).ravel()
    P[P_A1:P_A1 + 4] = np.pad(A1, ((0, 2 - d), (0, 2 - d))).ravel()
    P[P_X0:P_X0 + d] = x0
    t = np.asarray(t, float)
    eng = engine(sys.modules[__name__])
    Y, O = np.full((t.size, NS), np.nan), np.full((t.size, NOUT), np.nan)
    R, _, H = run_memory(eng, P, rtol, t[-1], max_steps, L.INIT_REST, t, Y, O)
    return Y[:, :d], {"status": _status_map().get(int(R[L.R_STATUS]), 2), "steps": int(R[L.R_NSTEPS]),
                      "breaking_points": int(H[HR_META, HM_NBP])}
