"""The engine's memory: its own dense output, kept step by step, in one array ``H``.

A model that declares ``NHIST > 0`` (:mod:`stickslip.models.base`) runs with a memory: every
accepted Dormand–Prince step ``[t, t + h]`` stores the coefficients of its quartic interpolant (the
same as the engine's ``_dense``: Shampine 1986)

    y(t + θ h) = Σ_{k=0..4} C[k] θ^k,   θ ∈ [0, 1],

in a ring buffer. Before the first step the history is a given straight line, the *pre-history*
``y(s) = PRE0 + s · PRE1`` (a constant, steady drilling, or a bit at rest with a virtual rotation
that makes the hole bottom flat). :func:`hist_eval` reads ``y(s)`` at any past time (a cursor makes
the lookups of a run amortised O(1): a delayed argument moves forward with time);
:func:`hist_solve` finds the time at which one state (e.g. the bit angle) had a given value: the
state-dependent delay ``Φ(t) − Φ(t − t_n) = 2π/n`` of a drag bit.

A lookup beyond the last stored step (a trial stage of a step too long for the delay: the engine
keeps steps below half the lag) reads the last step's interpolant extrapolated, or its end; the
step's error estimate then rejects it. Only a lookup older than the buffer fails (``HM_STATUS``).

Layout of ``H`` (float64, ``HROWS(...)`` × ``width(ns, nc)``; plain rows, so that numba caches
every function, and one array is all the engine passes to the model):

======================  ======================================================================
row ``HR_Z`` (0)        the delayed state ``z = y(s)`` at the point last evaluated (what a
                        model's ``rhs`` reads: ``H[0, i]``)
row ``HR_META`` (1)     counters (below)
rows 2, 3               the pre-history's value at s = 0 and its slope
``HR_BP`` …             breaking points: (time, order), ``cap_bp`` rows
then                    the event log: (time, contact, modes after …), ``cap_log`` rows
then                    the steps: (start time, size, C[0..4] for each state), ``cap`` rows
======================  ======================================================================

Counters (row 1): ``HM_COUNT`` steps pushed (absolute index of the next), ``HM_CURSOR`` the step
last looked up, ``HM_STATUS`` (``HS_*``, sticky), ``HM_NBP`` breaking points pushed, ``HM_IBP`` the
next one the delayed argument has not reached, ``HM_LAG`` the lag at the last accepted point,
``HM_LAGMIN`` the least lag, ``HM_NLOG`` events logged (beyond ``cap_log``: counted, not kept),
``HM_CAPBP``, ``HM_CAPLOG``, ``HM_CAP`` the capacities, ``HM_T0`` (reserved: 0).
"""

import numpy as np
from numba import njit

from stickslip._kernel.dp5 import DP

HS_OK = 0
HS_TOO_OLD = 1  # a lookup reached further back than the buffer holds
CAP = 1 << 15  # steps kept
CAP_BP = 4096  # breaking points kept
CAP_LOG = 1 << 15  # events logged
HR_Z, HR_META, HR_PRE0, HR_PRE1, HR_BP = 0, 1, 2, 3, 4
HM_COUNT, HM_CURSOR, HM_STATUS, HM_NBP, HM_IBP, HM_LAG, HM_LAGMIN, HM_NLOG = 0, 1, 2, 3, 4, 5, 6, 7
HM_CAPBP, HM_CAPLOG, HM_CAP, HM_T0 = 8, 9, 10, 11
NMETA = 12


def width(ns, nc):
    """Columns of ``H`` for ``ns`` states and ``nc`` contacts."""
    return max(2 + 5 * ns, 2 + nc, NMETA)


@njit(cache=True, error_model="numpy")
def new_history(ns, nc, cap, cap_bp, cap_log):
    """An empty memory for ``ns`` states, ``nc`` contacts: ``cap`` steps, ``cap_bp`` breaking points,
    ``cap_log`` logged events."""
    H = np.zeros((HR_BP + cap_bp + cap_log + cap, max(2 + 5 * ns, 2 + nc, NMETA)))
    H[HR_META, HM_CAPBP] = cap_bp
    H[HR_META, HM_CAPLOG] = cap_log
    H[HR_META, HM_CAP] = cap
    H[HR_META, HM_LAG] = np.inf
    H[HR_META, HM_LAGMIN] = np.inf
    return H


@njit(cache=True, error_model="numpy", _nrt=False)
def _row(H, c):
    """Row of the stored step of absolute index ``c``."""
    cap = int(H[HR_META, HM_CAP])
    return HR_BP + int(H[HR_META, HM_CAPBP]) + int(H[HR_META, HM_CAPLOG]) + c % cap


@njit(cache=True, error_model="numpy", _nrt=False)
def hist_push(H, t, h, y, K):
    """Store the step ``[t, t + h]`` from ``y`` with stages ``K`` (7 × NS, DP5, FSAL row 6)."""
    r = _row(H, int(H[HR_META, HM_COUNT]))
    ns = y.shape[0]
    H[r, 0] = t
    H[r, 1] = h
    for i in range(ns):
        H[r, 2 + i] = y[i]
        for k in range(4):
            acc = 0.0
            for j in range(7):
                acc += DP[j, k] * K[j, i]
            H[r, 2 + (k + 1) * ns + i] = h * acc
    H[HR_META, HM_COUNT] += 1


@njit(cache=True, error_model="numpy", _nrt=False)
def _poly(H, r, ns, i, th):
    return H[r, 2 + i] + th * (H[r, 2 + ns + i] + th * (H[r, 2 + 2 * ns + i] + th * (H[r, 2 + 3 * ns + i]
                                                                                      + th * H[r, 2 + 4 * ns + i])))


@njit(cache=True, error_model="numpy", _nrt=False)
def _find(H, s):
    """Absolute index of the stored step holding time ``s`` (-1: before the first; -2: lost)."""
    n = int(H[HR_META, HM_COUNT])
    cap = int(H[HR_META, HM_CAP])
    if n == 0 or (s < H[_row(H, 0), 0] and n <= cap):
        return -1
    oldest = n - cap if n > cap else 0
    c = min(max(int(H[HR_META, HM_CURSOR]), oldest), n - 1)
    while c > oldest and s < H[_row(H, c), 0]:
        c -= 1
    while c < n - 1 and s >= H[_row(H, c), 0] + H[_row(H, c), 1]:
        c += 1
    if s < H[_row(H, c), 0]:
        return -2
    H[HR_META, HM_CURSOR] = c
    return c  # (beyond the last step: its interpolant extrapolated, see hist_eval)


@njit(cache=True, error_model="numpy", _nrt=False)
def hist_eval(H, ns, s):
    """Write the state at past time ``s`` into row ``HR_Z``; False (and ``HM_STATUS`` set) if it is
    not held."""
    c = _find(H, s)
    if c == -1:
        for i in range(ns):
            H[HR_Z, i] = H[HR_PRE0, i] + s * H[HR_PRE1, i]
        return True
    if c < 0:
        H[HR_META, HM_STATUS] = HS_TOO_OLD
        for i in range(ns):
            H[HR_Z, i] = np.nan
        return False
    r = _row(H, c)
    th = (s - H[r, 0]) / H[r, 1]
    for i in range(ns):
        H[HR_Z, i] = _poly(H, r, ns, i, th)
    return True


@njit(cache=True, error_model="numpy", _nrt=False)
def _root_in_step(H, r, ns, j, target):
    """θ in [0, 1] where the quartic of state ``j`` in step row ``r`` equals ``target`` (bracketed)."""
    a, b = 0.0, 1.0
    fa = _poly(H, r, ns, j, 0.0) - target
    fb = _poly(H, r, ns, j, 1.0) - target
    if fa == fb:
        return 0.0
    th = min(max(fa / (fa - fb), 0.0), 1.0)  # secant start
    for _ in range(60):
        f = _poly(H, r, ns, j, th) - target
        if f == 0.0:
            return th
        if (f < 0.0) == (fa < 0.0):
            a, fa = th, f
        else:
            b = th
        d = H[r, 2 + ns + j] + th * (2.0 * H[r, 2 + 2 * ns + j] + th * (3.0 * H[r, 2 + 3 * ns + j]
                                                                         + th * 4.0 * H[r, 2 + 4 * ns + j]))
        nt = th - f / d if d != 0.0 else 0.5 * (a + b)
        if not a < nt < b:
            nt = 0.5 * (a + b)
        if abs(nt - th) <= 1e-16:
            return nt
        th = nt
    return th


@njit(cache=True, error_model="numpy", _nrt=False)
def _end(H, r, ns, j):
    """State ``j`` at the end of the stored step in row ``r``."""
    return H[r, 2 + j] + H[r, 2 + ns + j] + H[r, 2 + 2 * ns + j] + H[r, 2 + 3 * ns + j] + H[r, 2 + 4 * ns + j]


@njit(cache=True, error_model="numpy", _nrt=False)
def hist_solve(H, ns, j, target):
    """The past time at which state ``j`` (non-decreasing over the history, e.g. the bit angle) was
    ``target``. NaN (and ``HM_STATUS`` set) if that is not held."""
    n = int(H[HR_META, HM_COUNT])
    cap = int(H[HR_META, HM_CAP])
    oldest = n - cap if n > cap else 0
    if n == 0 or (oldest == 0 and target < H[_row(H, 0), 2 + j]):
        if H[HR_PRE1, j] <= 0.0:
            H[HR_META, HM_STATUS] = HS_TOO_OLD
            return np.nan
        return (target - H[HR_PRE0, j]) / H[HR_PRE1, j]
    c = min(max(int(H[HR_META, HM_CURSOR]), oldest), n - 1)
    while c > oldest and H[_row(H, c), 2 + j] > target:
        c -= 1
    while c < n - 1 and H[_row(H, c + 1), 2 + j] <= target:
        c += 1
    r = _row(H, c)
    if H[r, 2 + j] > target:
        H[HR_META, HM_STATUS] = HS_TOO_OLD
        return np.nan
    H[HR_META, HM_CURSOR] = c
    if _end(H, r, ns, j) < target:  # not reached within the stored steps: the last one's end
        return H[r, 0] + H[r, 1]
    return H[r, 0] + H[r, 1] * _root_in_step(H, r, ns, j, target)


@njit(cache=True, error_model="numpy", _nrt=False)
def last_end(H, ns, j):
    """State ``j`` at the end of the last stored step."""
    return _end(H, _row(H, int(H[HR_META, HM_COUNT]) - 1), ns, j)


# ---- breaking points and the event log
@njit(cache=True, error_model="numpy", _nrt=False)
def bp_push(H, t, level):
    """A breaking point at time ``t`` of the given order (dropped beyond the capacity)."""
    n = int(H[HR_META, HM_NBP])
    if n < int(H[HR_META, HM_CAPBP]):
        H[HR_BP + n, 0] = t
        H[HR_BP + n, 1] = level
        H[HR_META, HM_NBP] = n + 1


@njit(cache=True, error_model="numpy", _nrt=False)
def bp_next(H):
    """``(time, order)`` of the next breaking point the delayed argument has not reached, or
    ``(inf, -1)``."""
    i = int(H[HR_META, HM_IBP])
    if i >= int(H[HR_META, HM_NBP]):
        return np.inf, -1
    return H[HR_BP + i, 0], int(H[HR_BP + i, 1])


@njit(cache=True, error_model="numpy", _nrt=False)
def log_event(H, t, c, M):
    """Log a switch of contact ``c`` at time ``t``, with every contact's mode after it (``c = -1``:
    the initial modes)."""
    n = int(H[HR_META, HM_NLOG])
    if n < int(H[HR_META, HM_CAPLOG]):
        r = HR_BP + int(H[HR_META, HM_CAPBP]) + n
        H[r, 0] = t
        H[r, 1] = c
        for k in range(M.shape[0]):
            H[r, 2 + k] = M[k]
    H[HR_META, HM_NLOG] = n + 1


def event_log(H, nc):
    """The logged events ``(times, contacts, modes after (k, nc))`` of a memory (Python side)."""
    n = min(int(H[HR_META, HM_NLOG]), int(H[HR_META, HM_CAPLOG]))
    r0 = HR_BP + int(H[HR_META, HM_CAPBP])
    rows = H[r0:r0 + n]
    return rows[:, 0].copy(), rows[:, 1].astype(np.int64), rows[:, 2:2 + nc].astype(np.int64)
