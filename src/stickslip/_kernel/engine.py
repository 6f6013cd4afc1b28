"""The engine: event-driven Dormand–Prince 5(4) with contacts and their modes, written once for every model.

This file is a template. :mod:`.build` compiles one copy of it per model, with the model's kernel
functions bound as the globals below (``NS``, ``rhs``, ``hold``, ``limits``, ``CONTACT_KIND``, ... —
the contract in :mod:`stickslip.models.base`); it is never imported as it is.

Contacts. A model declares ``NC`` contacts, each in a mode (the array ``M``). A friction contact
slips forwards or backwards, or is stuck (its speed ≡ 0, holding what the model's ``hold`` says
within ``limits``); a gap contact is in contact or lifted. Mode switches happen at located events:

* slipping → (stuck | reversed): the contact's speed crosses zero; it sticks if what it must hold
  is within its limits, otherwise it slips on towards the side it exceeds;
* stuck → slipping: what it must hold leaves its limits;
* in contact ↔ lifted: the gap function crosses zero.

An event is located on the step's quartic dense output by the Illinois method, then the state at the
event is recomputed by a Runge–Kutta step of exactly the event's length, so no step ever straddles a
switch and the result does not depend on any smoothing or on the output step. Contacts switching
at the same instant switch together; an accumulation of switches (Zeno) stops the run with its
status. Contact 0 is the observed one: its speed (``SPEED``) is what the summaries describe.

The same loop detects the steady state on the fly (the sweep engine stops there):

* a periodic cycle: the state (all but the cyclic state) at successive maxima of the observed
  speed — a Poincaré section — repeats after 1…6 returns to within ``sstol`` of the scales; a cycle
  whose amplitude is within tolerance is the equilibrium it circles, reported steady only if that
  equilibrium is stable (:func:`_classify_cycle`);
* an equilibrium: all rates below ``sstol`` for ``settle`` seconds, and in slip the Jacobian's
  eigenvalues all in the left half plane (an unstable equilibrium is not "steady");
* a geometric decay of the oscillation towards an equilibrium, recognised on the section (Aitken's
  Δ² limit) and then solved exactly by Newton (verified: converged, stable, still slipping);
* stuck for good: the same stationarity test while stuck, or a Lyapunov proof on the stuck dynamics.

Structure: one stepper (:func:`_attempt`: steps until one is accepted, or a failure status) shared
by a run (:func:`_run`) and a flow to a section (:func:`flow_steps`); small detectors, each returning
a flag or an action (:func:`_first_event`, :func:`_graze`, :func:`_extremum`, :func:`_zeno`,
:func:`_rates_below`, :func:`_section_return`, :func:`stuck_for_good`, ...); and
:func:`_accepted`, called for every piece of trajectory kept (the memory's hook).

Layouts. The summary vector ``R`` of a run (``NR = NRH + NS + NC``; indices in :mod:`.layout`):
``R_STATUS`` status code, ``R_REGIME`` regime code, ``R_T`` end time, ``R_PERIOD`` cycle period (NaN
when steady or stuck), ``R_MAX`` / ``R_MIN`` / ``R_MEAN`` the observed speed's greatest, least and
mean values, ``R_STICK`` contact 0's stuck fraction, ``R_NSTEPS`` accepted steps, ``R_TSTEADY`` start of
the steady state or described cycle, ``R_MODE`` contact 0's final mode; then the final state at
``R_Y`` (NS entries) and every contact's final mode at ``R_MODES = NRH + NS`` (NC entries).
The flow summary ``out`` of :func:`flow` (``NFL = NS + 7``): the final state, then ``FL_T`` its time,
``FL_MODE`` contact 0's mode, ``FL_STUCK`` its time stuck, ``FL_MIN`` / ``FL_MAX`` the least and greatest
observed speed, ``FL_NEV`` the number of events, ``FL_STATUS`` (FL_REACHED, FL_FAILED, FL_NO_RETURN,
FL_ZENO: :mod:`.codes`).
"""

import math

import numpy as np
from numba import njit

from stickslip._kernel.codes import (
    AUTO, FL_FAILED, FL_NO_RETURN, FL_REACHED, FL_ZENO, FRICTION, GAP, RG_OSCILLATING, RG_STEADY,
    RG_STICK_SLIP, RG_STUCK, RG_UNKNOWN, ST_CONVERGED, ST_FAIL_NONFINITE, ST_FAIL_STEP, ST_FAIL_STEPS,
    ST_FAIL_HISTORY, ST_NO_EQUILIBRIUM, ST_NOT_CONVERGED, ST_RUNAWAY, ST_ZENO, STUCK,
)
from stickslip._kernel.linalg import solve_in_place as _solve_in_place
from stickslip._kernel.layout import (
    G_INIT, G_MAXSTEPS, G_RTOL, G_SSTOL, G_STOP, G_TEND, INIT_EQUILIBRIUM, INIT_GIVEN, INIT_REST,
    INIT_STABLE, NRH, R_MAX, R_MEAN, R_MIN, R_MODE, R_NSTEPS, R_PERIOD, R_REGIME, R_STATUS, R_STICK, R_T,
    R_TSTEADY, R_Y,
)

from stickslip._kernel.dp5 import DP, E1, E3, E4, E5, E6, E7, TABLEAU  # Dormand–Prince 5(4)
from stickslip._kernel.history import CAP as HIST_CAP, CAP_BP as HIST_CAP_BP, CAP_LOG as HIST_CAP_LOG
from stickslip._kernel.history import (
    HM_IBP, HM_LAG, HM_LAGMIN, HM_NBP, HM_STATUS, HR_META, HS_OK, bp_next, bp_push, hist_eval, hist_push,
    hist_solve, last_end, log_event, new_history,
)

NB = 16  # Poincaré section ring buffer
MAXLAG = 6  # longest period (in returns to the section) recognised
# The functions of the integrator's inner loop allocate nothing, and are compiled without numba's
# reference counting (``_nrt=False``): with it, every array argument a function passes on to a
# callee costs an atomic increment and decrement on each call (shared across threads: contended),
# which was most of the cost of a step.
# Integers passed as arguments are int64 *values* (np.int64), not Python ints: numba compiles a
# callee once per distinct literal argument (a Literal[int] type each), which multiplies the compile
# time; the branches they select are folded by LLVM all the same.
AUTO, STUCK = np.int64(AUTO), np.int64(STUCK)
RG_OSCILLATING, RG_STEADY, RG_STICK_SLIP = np.int64(RG_OSCILLATING), np.int64(RG_STEADY), np.int64(RG_STICK_SLIP)
RG_STUCK, RG_UNKNOWN = np.int64(RG_STUCK), np.int64(RG_UNKNOWN)
ZERO, ONE = np.int64(0), np.int64(1)  # counters start at ZERO
EV_ZERO = np.int64(0)  # a slipping friction contact: s·v reaches zero
EV_BREAK = np.int64(1)  # a stuck friction contact: the excess of its hold over its limits reaches zero
EV_ACCEL = np.int64(2)  # the observed speed's rate changes sign (its extrema: the Poincaré section)
EV_GAP = np.int64(3)  # a gap contact: s·g reaches zero (contact lost, s = +1, or made, s = −1)
ROW0, ROW1, ROW6 = np.int64(0), np.int64(1), np.int64(6)  # rows of the stage array K, or of a derivative array
FRICTION, GAP = np.int64(FRICTION), np.int64(GAP)
SPEED = CONTACT_VAR[0]  # the observed speed: contact 0's variable (sections, extremes, stick fraction)
NO_MEMORY = np.empty((0, 0))  # the memory H of a model that keeps none (and of the equilibrium analyses)
ZENO_EVENTS = 32  # an accumulation of switches: this many events ...
ZENO_SPAN = 1e-6  # ... within this fraction of the slowest time scale τ
SIMULTANEOUS = 1e-12  # contacts whose switches lie within this fraction of a step switch together
NR = NRH + NS + NC  # summary vector: header, final state, final modes of the contacts
R_MODES = NRH + NS
RESOLVED = 10.0  # an amplitude below RESOLVED·rtol (of its scale) is the integration's noise
RUNAWAY = 10.0  # a speed beyond RUNAWAY times its scale, still growing, grows without bound
NSCAN = 512  # grid of the scan for the fastest steady speed


# ------------------------------------------------------------------ one step
NODES = np.array([0.0, 0.2, 0.3, 0.8, 8.0 / 9.0, 1.0, 1.0])  # the stages' times, fractions of the step


@njit(cache=True, inline="always", error_model="numpy", _nrt=False)
def _stages(P, tw, tT, M, H, t, y, h, K, yt, ynew):
    """One DP5 step of size h from y at time t; K[0] = f(y) on entry, K[1..6] and ynew on exit (FSAL).

    The model's ``rhs`` is called from these two sites (numba inlines it here when the model declares
    it ``inline="always"``); everywhere else the engine calls it through :func:`_rhs`. Inlined into
    the stepper (:func:`_attempt`, the hot path: a call there passes ~70 words of array
    descriptors per step); every other caller goes through :func:`_step`."""
    for s in range(1, 6):
        for i in range(NS):
            acc = 0.0
            for r in range(s):
                acc += TABLEAU[s, r] * K[r, i]
            yt[i] = y[i] + h * acc
        if NHIST > 0:
            _mem(P, H, t + NODES[s] * h, yt)
        rhs(P, tw, tT, M, H, t + NODES[s] * h, yt, K, s)
    for i in range(NS):
        acc = 0.0
        for r in range(6):
            acc += TABLEAU[6, r] * K[r, i]
        ynew[i] = y[i] + h * acc
    if NHIST > 0:
        _mem(P, H, t + h, ynew)
    rhs(P, tw, tT, M, H, t + h, ynew, K, ROW6)


@njit(cache=True, error_model="numpy", _nrt=False)
def _step(P, tw, tT, M, H, t, y, h, K, yt, ynew):
    """One DP5 step (:func:`_stages`), for the steps recomputed to an event or a section."""
    _stages(P, tw, tT, M, H, t, y, h, K, yt, ynew)


@njit(cache=True, error_model="numpy", _nrt=False)
def _rhs(P, tw, tT, M, H, t, y, D, j):
    """The model's right-hand side, for every call but the integrator's stages (one compiled copy)."""
    if NHIST > 0:
        _mem(P, H, t, y)
    rhs(P, tw, tT, M, H, t, y, D, j)


@njit(cache=True, inline="always", error_model="numpy", _nrt=False)
def _error_norm(y, ynew, K, h, rtol, sc):
    s = 0.0
    for i in range(NS):
        e = h * (E1 * K[0, i] + E3 * K[2, i] + E4 * K[3, i] + E5 * K[4, i] + E6 * K[5, i] + E7 * K[6, i])
        if ABSOLUTE_ERROR > 0:
            d = rtol * sc[i]  # against the scale alone (states that grow: positions, angles)
        else:
            d = rtol * max(abs(y[i]), abs(ynew[i]), sc[i])
        s += (e / d) ** 2
    return math.sqrt(s / NORM_STATES)


@njit(cache=True, error_model="numpy", _nrt=False)
def _dense(y, K, h, th, out):
    """State at fraction θ of the step (quartic interpolant, 4th order)."""
    t2 = th * th
    t3 = t2 * th
    t4 = t3 * th
    b0 = h * (DP[0, 0] * th + DP[0, 1] * t2 + DP[0, 2] * t3 + DP[0, 3] * t4)
    b2 = h * (DP[2, 1] * t2 + DP[2, 2] * t3 + DP[2, 3] * t4)
    b3 = h * (DP[3, 1] * t2 + DP[3, 2] * t3 + DP[3, 3] * t4)
    b4 = h * (DP[4, 1] * t2 + DP[4, 2] * t3 + DP[4, 3] * t4)
    b5 = h * (DP[5, 1] * t2 + DP[5, 2] * t3 + DP[5, 3] * t4)
    b6 = h * (DP[6, 1] * t2 + DP[6, 2] * t3 + DP[6, 3] * t4)
    for i in range(NS):  # (row 1 of DP is zero; only row 0 has a linear term)
        out[i] = y[i] + (b0 * K[0, i] + b2 * K[2, i] + b3 * K[3, i] + b4 * K[4, i] + b5 * K[5, i]
                         + b6 * K[6, i])


@njit(cache=True, error_model="numpy", _nrt=False)
def _attempt(P, tw, tT, M, H, t, y, h, t_end, K, yt, ynew, rtol, sc, nsteps, maxsteps):
    """The stepper: DP5 steps from (t, y), shrinking h until one is accepted (error norm ≤ 1).

    Returns ``(status, h, hh, err)``: ``ST_CONVERGED`` (0, here: a step of size ``hh`` accepted, its
    stages in ``K`` and its end state in ``ynew``; ``h`` the size it was tried with) or the failure — ``ST_FAIL_STEPS`` (``nsteps``
    reached ``maxsteps``), ``ST_FAIL_STEP`` (h below rounding) or ``ST_FAIL_NONFINITE`` (the state
    stays NaN or infinite as h shrinks). Shared by :func:`_run` and :func:`flow`."""
    while True:
        if nsteps >= maxsteps:
            return ST_FAIL_STEPS, h, h, 0.0
        if h <= 1e-14 * max(1.0, t):
            return ST_FAIL_STEP, h, h, 0.0
        hh = min(h, t_end - t)
        if NHIST > 0:  # a step at most half the lag: every delayed argument lies in the stored past
            hh = min(hh, 0.5 * H[HR_META, HM_LAG])
        _stages(P, tw, tT, M, H, t, y, hh, K, yt, ynew)
        err = _error_norm(y, ynew, K, hh, rtol, sc)
        if not math.isfinite(err):
            h = 0.25 * hh
            if h <= 1e-14 * max(1.0, t):
                return ST_FAIL_NONFINITE, h, h, err
            continue
        if err > 1.0:
            h = hh * max(0.2, 0.9 * err ** -0.2)
            continue
        return ST_CONVERGED, h, hh, err


@njit(cache=True, error_model="numpy", _nrt=False)
def _next_h(hh, err):
    """The step size after an accepted step of size ``hh`` and error norm ``err``."""
    if err == 0.0:
        return 10.0 * hh
    return hh * min(10.0, max(0.2, 0.9 * err ** -0.2))


@njit(cache=True, error_model="numpy", _nrt=False)
def _accepted(P, H, t, h, y, K):
    """Every piece of trajectory the run keeps passes here before the state moves on: the step from
    (t, y) of size h, its stages K (full steps and the steps recomputed to an event alike): a model
    with memory stores the step's interpolant, and the lag at its end (a model without compiles
    nothing here)."""
    if NHIST > 0:
        if h > 0.0:
            hist_push(H, t, h, y, K)
            _lag_update(P, H, t + h, last_end(H, NS, LAG_STATE) if LAG_STATE >= 0 else 0.0)


# ------------------------------------------------------------------ the memory (models with NHIST > 0)
# Called only behind ``if NHIST > 0`` — a compile-time constant, so numba prunes the branch before
# typing: the engine of a model without memory compiles none of this and does no extra work.
EV_BP = np.int64(4)  # an "event": the delayed argument reaches the next breaking point
MAXLEVEL = 5  # breaking points are followed up to this order (DP5: smooth enough beyond)


@njit(cache=True, error_model="numpy", _nrt=False)
def _delayed_time(P, H, t, ylag):
    """The delayed argument s at time t: ``t − lag_value(P)`` (a constant delay, ``LAG_STATE < 0``),
    or the latest past time at which the state ``LAG_STATE`` was ``ylag − lag_value(P)`` (``ylag``
    its value now: a drag bit's angle one blade angle back)."""
    if LAG_STATE < 0:
        return t - lag_value(P)
    return hist_solve(H, NS, LAG_STATE, ylag - lag_value(P))


@njit(cache=True, error_model="numpy", _nrt=False)
def _mem(P, H, t, y):
    """The delayed state ``y(s)`` at the point (t, y) into row 0 of the memory, where the model's
    functions read it."""
    hist_eval(H, NS, _delayed_time(P, H, t, y[LAG_STATE] if LAG_STATE >= 0 else 0.0))


@njit(cache=True, error_model="numpy", _nrt=False)
def _lag_update(P, H, t, ylag):
    """After an accepted step ending at time t: the lag there (the step limit), the least lag, and
    the breaking points the delayed argument has passed (at once, e.g. a lag that jumped over a
    stick)."""
    s = _delayed_time(P, H, t, ylag)
    H[HR_META, HM_LAG] = t - s
    H[HR_META, HM_LAGMIN] = min(H[HR_META, HM_LAGMIN], t - s)
    while True:
        tb, lv = bp_next(H)
        if not tb < s:
            break
        H[HR_META, HM_IBP] += 1


@njit(cache=True, error_model="numpy", _nrt=False)
def _bp_gap(P, H, t, y):
    """The next breaking point minus the delayed argument at (t, y): > 0 until it is reached."""
    tb, lv = bp_next(H)
    return tb - _delayed_time(P, H, t, y[LAG_STATE] if LAG_STATE >= 0 else 0.0)


@njit(cache=True, error_model="numpy", _nrt=False)
def _bp_event(P, tw, tT, M, H, t, y, ynew, K, hh, ytmp, dtmp):
    """θ in (0, 1] where the delayed argument reaches the next breaking point within the step
    (exactly ``(t_b + τ − t)/h`` for a constant delay; located on the dense output, the lag solved
    at each trial, for a state-dependent one), or 2."""
    tb, lv = bp_next(H)
    if not tb < np.inf:
        return 2.0
    if LAG_STATE < 0:
        th = (tb + lag_value(P) - t) / hh
        return th if 0.0 < th <= 1.0 else 2.0
    g0 = _bp_gap(P, H, t, y)
    g1 = _bp_gap(P, H, t + hh, ynew)
    if g0 > 0.0 and g1 <= 0.0:
        return _locate(EV_BP, ZERO, P, tw, tT, M, H, t, y, K, hh, 0.0, g0, 1.0, g1, ytmp, dtmp)
    return 2.0


@njit(cache=True, error_model="numpy", _nrt=False)
def _bp_reached(H, t):
    """The delayed argument reached the next breaking point at time t: t is one of the next order."""
    tb, lv = bp_next(H)
    if lv + 1 < MAXLEVEL:
        bp_push(H, t, lv + 1)
    H[HR_META, HM_IBP] += 1


@njit(cache=True, error_model="numpy")
def _memory_start(P, H, y):
    """A fresh memory: the model's pre-history through the initial state (rows 2–3), the start as a
    breaking point of order 0 (the pre-history's derivatives jump there), the lag at t = 0."""
    if H[HR_META, 0] == 0.0 and H[HR_META, HM_NBP] == 0.0:
        prehistory(P, y, H[2:4])
        bp_push(H, 0.0, 0)
    s = _delayed_time(P, H, 0.0, y[LAG_STATE] if LAG_STATE >= 0 else 0.0)
    H[HR_META, HM_LAG] = -s
    H[HR_META, HM_LAGMIN] = min(H[HR_META, HM_LAGMIN], -s)


# ------------------------------------------------------------------ contacts and their events
@njit(cache=True, error_model="numpy", _nrt=False)
def _excess(h, lo, hi):
    """How far a held force ``h`` lies outside the stuck interval [lo, hi] (≤ 0 inside)."""
    return max(h - hi, lo - h)


@njit(cache=True, error_model="numpy", _nrt=False)
def _hold(P, tw, tT, M, H, t, y, c):
    """What friction contact ``c`` must hold to stay stuck at state y (the others in their modes)."""
    m = M[c]
    M[c] = STUCK
    if NHIST > 0:
        _mem(P, H, t, y)
    q = hold(P, tw, tT, M, H, t, y, c)
    M[c] = m
    return q


@njit(cache=True, error_model="numpy", _nrt=False)
def _guard(kind, c, P, tw, tT, M, H, t, y):
    """The switching function of contact c in its mode at (t, y): the mode holds while it is ≥ 0
    (slip: s·v; stuck: −excess, negated to 'excess' for EV_BREAK, which crosses up; gap: s·g)."""
    if NHIST > 0:
        _mem(P, H, t, y)
    if kind == EV_ZERO:
        return (1.0 if M[c] > 0 else -1.0) * y[CONTACT_VAR[c]]
    if kind == EV_BREAK:
        lo, hi = limits(P, c)
        return _excess(hold(P, tw, tT, M, H, t, y, c), lo, hi)
    return (1.0 if M[c] > 0 else -1.0) * gap(P, tw, tT, M, H, t, y, c)


@njit(cache=True, error_model="numpy", _nrt=False)
def _event(kind, c, P, tw, tT, M, H, t, y, K, h, th, ytmp, dtmp):
    """An event function at fraction θ of the step (on the dense output): a contact's switching
    function (EV_ZERO, EV_BREAK, EV_GAP) or the observed speed's rate (EV_ACCEL)."""
    _dense(y, K, h, th, ytmp)
    if NHIST > 0:
        if kind == EV_BP:
            return _bp_gap(P, H, t + th * h, ytmp)
    if kind == EV_ACCEL:
        _rhs(P, tw, tT, M, H, t + th * h, ytmp, dtmp, ROW0)
        return dtmp[0, SPEED]
    return _guard(kind, c, P, tw, tT, M, H, t + th * h, ytmp)


@njit(cache=True, error_model="numpy", _nrt=False)
def _locate(kind, c, P, tw, tT, M, H, t, y, K, h, a, ga, b, gb, ytmp, dtmp):
    """Illinois (modified regula falsi) root of an event function on θ ∈ [a, b]; returns θ."""
    side = 0
    cc = b
    for _ in range(80):
        cc = (a * gb - b * ga) / (gb - ga)
        gc = _event(kind, c, P, tw, tT, M, H, t, y, K, h, cc, ytmp, dtmp)
        if gc == 0.0:
            return cc
        if (gc > 0.0) == (gb > 0.0):
            b, gb = cc, gc
            if side == -1:
                ga *= 0.5
            side = -1
        else:
            a, ga = cc, gc
            if side == 1:
                gb *= 0.5
            side = 1
        if b - a <= 1e-14:
            break
    if NHIST > 0:
        # the last point where the mode still holds: where the function jumps (a delayed argument
        # passing over a stick, a touch-down on the step a stuck blade left), the switch is taken
        # just before the jump, not just after it
        return a
    return cc


@njit(cache=True, error_model="numpy", _nrt=False)
def _contact_event(c, P, tw, tT, M, H, t, y, ynew, K, hh, ytmp, dtmp):
    """Fraction θ ≤ 1 of the step at which contact c's switching function crosses zero, or 2.

    The function is also checked at mid-step, so that a crossing and return inside one step — a
    brief breakaway or a grazing stop — is not stepped over.
    """
    if CONTACT_KIND[c] == FRICTION and M[c] == STUCK:
        g1 = _guard(EV_BREAK, c, P, tw, tT, M, H, t + hh, ynew)
        gm = _event(EV_BREAK, c, P, tw, tT, M, H, t, y, K, hh, 0.5, ytmp, dtmp)
        g0 = min(_guard(EV_BREAK, c, P, tw, tT, M, H, t, y), 0.0)
        if gm > 0.0:
            return _locate(EV_BREAK, c, P, tw, tT, M, H, t, y, K, hh, 0.0, g0, 0.5, gm, ytmp, dtmp)
        if g1 > 0.0:
            return _locate(EV_BREAK, c, P, tw, tT, M, H, t, y, K, hh, 0.5, gm, 1.0, g1, ytmp, dtmp)
        return 2.0
    kind = EV_ZERO if CONTACT_KIND[c] == FRICTION else EV_GAP
    g1 = _guard(kind, c, P, tw, tT, M, H, t + hh, ynew)
    gm = _event(kind, c, P, tw, tT, M, H, t, y, K, hh, 0.5, ytmp, dtmp)
    g0 = max(_guard(kind, c, P, tw, tT, M, H, t, y), 0.0)
    if kind == EV_GAP and g0 == 0.0 and (gm < 0.0 or g1 < 0.0):
        # a gap that has just switched starts on its boundary: its next crossing is the first
        # after the function has left it (θ = 0 only if it never does: an immediate return)
        a = 0.0
        b, gb = (0.5, gm) if gm < 0.0 else (1.0, g1)
        for _ in range(40):
            a = 0.5 * (a if a > 0.0 else b)
            ga = _event(kind, c, P, tw, tT, M, H, t, y, K, hh, a, ytmp, dtmp)
            if ga > 0.0:
                return _locate(kind, c, P, tw, tT, M, H, t, y, K, hh, a, ga, b, gb, ytmp, dtmp)
            if ga < 0.0:
                b, gb = a, ga
        return 0.0
    if gm < 0.0:
        return _locate(kind, c, P, tw, tT, M, H, t, y, K, hh, 0.0, g0, 0.5, gm, ytmp, dtmp)
    if g1 < 0.0:
        return _locate(kind, c, P, tw, tT, M, H, t, y, K, hh, 0.5, gm, 1.0, g1, ytmp, dtmp)
    return 2.0


@njit(cache=True, error_model="numpy", _nrt=False)
def _first_event(P, tw, tT, M, H, t, y, ynew, K, hh, skip, th, ytmp, dtmp):
    """The detector of switches: θ of every contact's switch in the step into ``th`` (2: none; a
    contact flagged in ``skip`` is not looked at), and the earliest ``(θ, contact)``."""
    first = 2.0
    cf = ZERO
    for c in range(NC):
        if skip[c] or not active(P, M, c):
            th[c] = 2.0
        else:
            th[c] = _contact_event(c, P, tw, tT, M, H, t, y, ynew, K, hh, ytmp, dtmp)
        if th[c] < first:
            first = th[c]
            cf = c
    if NHIST > 0:  # the delayed argument reaching a breaking point: "contact" NC
        tb = _bp_event(P, tw, tT, M, H, t, y, ynew, K, hh, ytmp, dtmp)
        if tb < first:
            first = tb
            cf = NC
    return first, cf


@njit(cache=True, error_model="numpy", _nrt=False)
def _friction_switch(P, tw, tT, M, H, t, y, c, D):
    """Mode of friction contact c after its switching event at state y, by its set-valued law (its
    variable is set to zero at a stop): stuck while what it must hold lies in its limits, else
    slipping towards the side the hold leaves them.

    A located breakaway is one if the hold still moves out at the recomputed event state (it then
    leaves the limits at once, even if rounding left it a hair inside); where it does not — a graze
    of the limit within the interpolant's error — the contact stays stuck.
    """
    lo, hi = limits(P, c)
    if M[c] == STUCK:
        if NHIST > 0:
            _mem(P, H, t, y)
        tq = hold(P, tw, tT, M, H, t, y, c)
        if _excess(tq, lo, hi) <= 0.0:
            _rhs(P, tw, tT, M, H, t, y, D, ROW0)
            eps = 1e-6
            for i in range(NS):
                D[0, i] = y[i] + eps * D[0, i]
            if NHIST > 0:
                _mem(P, H, t + eps, D[0])
            tn = hold(P, tw, tT, M, H, t + eps, D[0], c)
            if lo == -hi:
                grows = abs(tn) > abs(tq)
            else:
                # one-sided limits: moving out at either end, and towards the end it leaves by — the
                # hold may jump across the far end (the wear flats of a drag bit whose depth of cut
                # jumps to 0 where the lag passes over a stick)
                grows = _excess(tn, lo, hi) > _excess(tq, lo, hi)
                tq = tn
            if not grows:
                return STUCK
        return 1 if tq > 0.5 * (lo + hi) else -1
    y[CONTACT_VAR[c]] = 0.0
    tq = _hold(P, tw, tT, M, H, t, y, c)
    if _excess(tq, lo, hi) <= 0.0:
        return STUCK
    return 1 if tq > 0.5 * (lo + hi) else -1


@njit(cache=True, error_model="numpy", _nrt=False)
def _switch(P, tw, tT, M, H, t, y, c, D):
    """New mode of contact c at its event: the friction law, or a gap's contact made or lost."""
    if CONTACT_KIND[c] == FRICTION:
        return _friction_switch(P, tw, tT, M, H, t, y, c, D)
    return -M[c]


@njit(cache=True, error_model="numpy", _nrt=False)
def _contact_mode(P, tw, tT, M, H, t, y, c):
    """Mode of contact c at a state (the others in their modes in ``M``): a friction contact by the
    sign of its variable, or at zero stuck if its law holds; a gap in contact while it is ≥ 0."""
    if CONTACT_KIND[c] == GAP:
        if NHIST > 0:
            _mem(P, H, t, y)
        return 1 if gap(P, tw, tT, M, H, t, y, c) >= 0.0 else -1
    v = y[CONTACT_VAR[c]]
    if v > 0.0:
        return 1
    if v < 0.0:
        return -1
    lo, hi = limits(P, c)
    tq = _hold(P, tw, tT, M, H, t, y, c)
    if _excess(tq, lo, hi) <= 0.0:
        return STUCK
    return 1 if tq > 0.5 * (lo + hi) else -1


@njit(cache=True, error_model="numpy", _nrt=False)
def _initial_modes(P, tw, tT, H, t, y, m0, M):
    """Modes of all contacts at a state into M: contact 0 as ``m0`` says (or, AUTO, from the state),
    the others from the state. A stuck friction contact's variable is set to zero."""
    for c in range(NC):  # first guess for the others' modes: by their variables' signs
        if CONTACT_KIND[c] == FRICTION:
            v = y[CONTACT_VAR[c]]
            M[c] = 1 if v > 0.0 else (-1 if v < 0.0 else STUCK)
        else:
            M[c] = 1
    for c in range(NC):
        M[c] = m0 if c == 0 and m0 != AUTO else _contact_mode(P, tw, tT, M, H, t, y, c)
        if CONTACT_KIND[c] == FRICTION and M[c] == STUCK:
            y[CONTACT_VAR[c]] = 0.0


@njit(cache=True, error_model="numpy")
def initial_mode(P, tw, tT, y):
    """Mode of contact 0 at a state: the sign of its speed, or at zero stuck if the law holds."""
    M = np.empty(NC, dtype=np.int64)
    yy = y.copy()
    _initial_modes(P, tw, tT, NO_MEMORY, 0.0, yy, AUTO, M)
    return M[0]


@njit(cache=True, error_model="numpy")
def modes_of(P, tw, tT, y, m0):
    """All contacts' modes (int64[NC]) at state y, contact 0's given (or AUTO)."""
    M = np.empty(NC, dtype=np.int64)
    yy = y.copy()
    _initial_modes(P, tw, tT, NO_MEMORY, 0.0, yy, m0, M)
    return M


@njit(cache=True, error_model="numpy")
def rhs_in_mode(P, tw, tT, mode, y, D, j):
    """The right-hand side with contact 0 in ``mode`` (the others in their modes at y): for Python
    callers (orbits), who speak of one mode."""
    _rhs(P, tw, tT, modes_of(P, tw, tT, y, mode), NO_MEMORY, 0.0, y, D, j)


@njit(cache=True, error_model="numpy")
def held(P, tw, tT, y):
    """What contact 0 must hold to stay stuck at state y (for Python callers)."""
    M = modes_of(P, tw, tT, y, STUCK)
    return _hold(P, tw, tT, M, NO_MEMORY, 0.0, y, 0)


@njit(cache=True, error_model="numpy")
def contact_limits(P, c):
    """The stuck interval (lo, hi) of friction contact c (for Python callers)."""
    return limits(P, c)


# ------------------------------------------------------------------ equilibria and their stability
@njit(cache=True, error_model="numpy")
def _jacobian(P, tw, tT, M, y, sc, idx, n, J, F):
    """Central-difference Jacobian of the slip-mode right-hand side over the dynamic states."""
    yp = y.copy()
    ym = y.copy()
    for c in range(n):
        j = idx[c]
        d = 1e-7 * max(abs(y[j]), sc[j])
        yp[:] = y
        ym[:] = y
        yp[j] += d
        ym[j] -= d
        _rhs(P, tw, tT, M, NO_MEMORY, 0.0, yp, F, ROW0)
        _rhs(P, tw, tT, M, NO_MEMORY, 0.0, ym, F, ROW1)
        for r in range(n):
            J[r, c] = (F[0, idx[r]] - F[1, idx[r]]) / (2.0 * d)


@njit(cache=True, error_model="numpy")
def jacobian_eigenvalues(P, tw, tT, mode, y, sc):
    """Eigenvalues (1/s) of the slip-mode Jacobian at y over the dynamic states (linear stability);
    contact 0 in ``mode``, the others in their modes at y."""
    M = modes_of(P, tw, tT, y, mode)
    idx = np.empty(NS, dtype=np.int64)
    n = dynamic_states(P, idx)
    J = np.empty((n, n))
    F = np.empty((2, NS))
    _jacobian(P, tw, tT, M, y, sc, idx, n, J, F)
    return np.linalg.eigvals(J.astype(np.complex128))


@njit(cache=True, error_model="numpy")
def _newton(P, tw, tT, M, y, sc, tau, idx, n):
    """Newton solve of f(y) = 0 over the states ``idx[:n]`` in modes ``M``; returns (ok, yeq, J)."""
    J = np.empty((n, n))
    F = np.empty((2, NS))
    f = np.empty(n)
    yeq = y.copy()
    for _ in range(30):
        _rhs(P, tw, tT, M, NO_MEMORY, 0.0, yeq, F, ROW0)
        small = True
        for r in range(n):
            f[r] = F[0, idx[r]]
            if not math.isfinite(f[r]):
                return False, yeq, J
            if abs(f[r]) * tau > 1e-13 * sc[idx[r]]:
                small = False
        if small:
            _jacobian(P, tw, tT, M, yeq, sc, idx, n, J, F)
            return True, yeq, J
        _jacobian(P, tw, tT, M, yeq, sc, idx, n, J, F)
        if not _solve_in_place(J, f, n):
            return False, yeq, J  # singular: no isolated equilibrium (e.g. free rotation)
        for r in range(n):
            yeq[idx[r]] -= f[r]
    return False, yeq, J


@njit(cache=True, error_model="numpy")
def _hurwitz(J):
    for v in np.linalg.eigvals(J.astype(np.complex128)):
        if not v.real < 0.0:
            return False
    return True


@njit(cache=True, error_model="numpy")
def steady_equilibrium(P, tw, tT, mode, y, sc, tau):
    """Newton solve of f(y) = 0 with contact 0 slipping in ``mode`` (the others in their modes at y)
    from a nearby state; stability of the solution. Returns (ok, stable, yeq): ``ok`` if Newton
    converged to an equilibrium that still slips in ``mode``, ``stable`` if all eigenvalues of the
    Jacobian there lie in the left half-plane."""
    return _steady(P, tw, tT, modes_of(P, tw, tT, y, mode), y, sc, tau)


@njit(cache=True, error_model="numpy")
def _steady(P, tw, tT, M, y, sc, tau):
    """:func:`steady_equilibrium` in the contacts' modes ``M`` (contact 0 slipping)."""
    idx = np.empty(NS, dtype=np.int64)
    n = dynamic_states(P, idx)
    ok, yeq, J = _newton(P, tw, tT, M, y, sc, tau, idx, n)
    s = 1.0 if M[0] > 0 else -1.0
    if not ok or s * yeq[SPEED] <= 0.0:
        return False, False, yeq
    return True, _hurwitz(J), yeq


@njit(cache=True, error_model="numpy")
def _lyapunov(A, n):
    """X solving Aᵀ X + X A = −I (Kronecker form; n small), or an empty array if singular."""
    m = n * n
    M = np.zeros((m, m))
    b = np.zeros(m)
    for i in range(n):
        for j in range(n):
            r = i * n + j
            for k in range(n):
                M[r, k * n + j] += A[k, i]
                M[r, i * n + k] += A[k, j]
            if i == j:
                b[r] = -1.0
    if not _solve_in_place(M, b, m):
        return np.empty((0, 0))
    X = np.empty((n, n))
    for i in range(n):
        for j in range(n):
            X[i, j] = 0.5 * (b[i * n + j] + b[j * n + i])
    return X


@njit(cache=True, error_model="numpy")
def stuck_for_good(P, tw, tT, y, sc, tau):
    """1 if a stuck contact 0 provably never breaks away from state y; 0 if not (yet); −1 if it
    never can be at these parameters (no stable stuck equilibrium within the limits), or the model
    has other contacts (whose modes may change: the proof is made for one contact only).

    While stuck the model is linear in the other states (the friction only holds the contact). If
    that system is stable, with equilibrium y*, the quadratic form V(e) = eᵀXe of the Lyapunov
    solution (AᵀX + XA = −I) never grows along e = y − y*, so what the contact must hold stays
    within T(y*) ± √(V(e0) · cᵀX⁻¹c) (c its gradient). Within the limits, it is stuck for good.
    """
    if NC != 1:
        return -1
    M = np.zeros(NC, dtype=np.int64)  # STUCK
    lo, hi = limits(P, ZERO)
    idx = np.empty(NS, dtype=np.int64)
    nd = dynamic_states(P, idx)
    n = ZERO
    for r in range(nd):
        if idx[r] != SPEED:
            idx[n] = idx[r]
            n += 1
    if n == 0:
        return 1 if _excess(hold(P, tw, tT, M, NO_MEMORY, 0.0, y, ZERO), lo, hi) <= 0.0 else -1
    if n > 8:
        return -1
    ok, yeq, A = _newton(P, tw, tT, M, y, sc, tau, idx, n)
    t0 = hold(P, tw, tT, M, NO_MEMORY, 0.0, yeq, ZERO)
    if not ok or not _excess(t0, lo, hi) < 0.0 or not _hurwitz(A):
        return -1
    X = _lyapunov(A, n)
    if X.shape[0] != n:
        return -1
    e = np.empty(n)
    c = np.empty(n)
    yp = yeq.copy()
    for r in range(n):
        e[r] = y[idx[r]] - yeq[idx[r]]
        d = max(abs(yeq[idx[r]]), sc[idx[r]])
        yp[:] = yeq
        yp[idx[r]] += d
        c[r] = (hold(P, tw, tT, M, NO_MEMORY, 0.0, yp, ZERO) - t0) / d  # exact: the hold is linear
    V = 0.0
    for i in range(n):
        for j in range(n):
            V += e[i] * X[i, j] * e[j]
    z = c.copy()
    Xc = X.copy()
    if not _solve_in_place(Xc, z, n):
        return -1
    q = 0.0
    for i in range(n):
        q += c[i] * z[i]
    r = math.sqrt(max(V * q, 0.0))
    return 1 if t0 + r <= hi * (1.0 - 1e-9) and t0 - r >= lo * (1.0 - 1e-9) else 0


@njit(cache=True, error_model="numpy")
def steady_speed(P, tw, tT, nscan):
    """The fastest root of the model's steady speed balance (rad/s), NaN if there is none.

    The model's ``speed_range`` brackets it (equal ends: the speed is imposed); the balance is
    scanned from the top down on ``nscan`` cells and the first sign change bisected to rounding.
    """
    lo, hi = speed_range(P, tw, tT)
    if lo == hi:
        return lo
    if not (hi > lo and math.isfinite(lo) and math.isfinite(hi)):
        return np.nan
    fb = speed_balance(P, tw, tT, hi)
    if fb == 0.0:
        return hi
    b = hi
    for q in range(nscan - 1, -1, -1):
        a = lo + (hi - lo) * q / nscan
        fa = speed_balance(P, tw, tT, a)
        if fa == 0.0:
            return a if q > 0 else np.nan  # a root at the bottom of the range only is no rotation
        if (fa < 0.0) != (fb < 0.0):
            for _ in range(2000):
                m = 0.5 * (a + b)
                if m <= a or m >= b or b - a <= 1e-15 * max(abs(b), 1e-300):
                    break
                fm = speed_balance(P, tw, tT, m)
                if fm == 0.0:
                    return m
                if (fm < 0.0) == (fa < 0.0):
                    a, fa = m, fm
                else:
                    b, fb = m, fm
            return a if abs(fa) < abs(fb) else b
        b, fb = a, fa
    return np.nan


@njit(cache=True, error_model="numpy")
def steady_rotation(P, tw, tT, y):
    """State of steady rotation at the operating point into y; returns False if none exists."""
    w = steady_speed(P, tw, tT, 4 * NSCAN)
    if not math.isfinite(w):
        return False
    fill_steady(P, tw, tT, w, y)
    return True


@njit(cache=True, error_model="numpy")
def point_scales(P, tw, tT, sc):
    """Per-state scales into sc (rtol floor, periodicity and stationarity tests); returns τ (s)."""
    w = steady_speed(P, tw, tT, NSCAN // 8)
    return scales(P, tw, tT, abs(w) if math.isfinite(w) else 0.0, sc)


# ------------------------------------------------------------------ output and summaries
@njit(cache=True, error_model="numpy", _nrt=False)
def _record(P, tw, tT, M, H, t, st, io, out_y, out_o, out_mode):
    """Output row ``io``: the state, the model's outputs and the contacts' modes at time t."""
    for i in range(NS):
        out_y[io, i] = st[i]
    if NHIST > 0:
        _mem(P, H, t, st)
    outputs(P, tw, tT, M, H, t, st, out_o, io)
    for c in range(NC):
        out_mode[io, c] = M[c]


@njit(cache=True, error_model="numpy")
def _set_steady(res, w, t_from, regime):
    """Summary of a steady state: constant bit speed w (rad/s), from time t_from (s)."""
    res[R_REGIME] = regime
    res[R_PERIOD] = np.nan
    res[R_MAX] = w
    res[R_MIN] = w
    res[R_MEAN] = w
    res[R_STICK] = 1.0 if regime == RG_STUCK else 0.0
    res[R_TSTEADY] = t_from


@njit(cache=True, error_model="numpy")
def _cycle_summary(sec_t, sec_y, sec_aux, nsec, m, cycles, res):
    """Metrics over the last ``m`` returns to the section, which span ``cycles`` cycles.

    Extremes over those returns; mean speed Δφ1/Δt and stick fraction from the exact event data;
    the period is the time between breakaways (a cycle may hold several, e.g. a period-doubled
    orbit), or the cycle time when the bit never sticks.
    """
    cur = (nsec - 1) % NB
    old = (nsec - 1 - m) % NB
    span = sec_t[cur] - sec_t[old]
    mx = -np.inf
    mn = np.inf
    for q in range(m):
        rr = (nsec - 1 - q) % NB
        mx = max(mx, sec_y[rr, SPEED])
        mn = min(mn, sec_aux[rr, 1])
    stick = (sec_aux[cur, 0] - sec_aux[old, 0]) / span
    nb = sec_aux[cur, 2] - sec_aux[old, 2]
    res[R_PERIOD] = span / nb if nb > 0 else span / cycles
    res[R_MAX] = mx
    res[R_MIN] = mn
    res[R_MEAN] = (sec_y[cur, CYCLIC] - sec_y[old, CYCLIC]) / span if CYCLIC >= 0 else np.nan
    res[R_STICK] = stick
    res[R_TSTEADY] = sec_t[old]
    res[R_REGIME] = RG_STICK_SLIP if (stick > 0.0 or mn <= 0.0) else RG_OSCILLATING


@njit(cache=True, error_model="numpy")
def _classify_cycle(P, tw, tT, M, ysec, sc, tau, sstol, rtol, res):
    """The one classification of a recognised cycle (single runs and sweeps alike).

    A slip cycle whose amplitude is within ``max(sstol, RESOLVED·rtol)`` of the speed scale is no
    cycle: it is the equilibrium it circles (an integration to rtol cannot tell a smaller amplitude
    from its own noise), steady if that equilibrium is stable (the bit speed is then its exact
    value), unknown otherwise. Returns False if the cycle is not accepted as a steady state.
    """
    if res[R_REGIME] != RG_OSCILLATING or res[R_MAX] - res[R_MIN] > max(sstol, RESOLVED * rtol) * sc[SPEED]:
        return True
    ok, stable, yeq = _steady(P, tw, tT, M, ysec, sc, tau)
    if ok and stable:
        _set_steady(res, yeq[SPEED], res[R_TSTEADY], RG_STEADY)
        return True
    res[R_REGIME] = RG_UNKNOWN
    return False


@njit(cache=True, error_model="numpy")
def _decays_to_rest(sec_y, sec_aux, nsec):
    """True if the last four peak-to-trough amplitudes of Ω1 shrink geometrically towards zero.

    Amplitudes a_k = peak − preceding trough (no stick in between). With two consistent ratios
    r = Δa_{k+1}/Δa_k in (0, 1), Aitken's Δ² limit of the sequence must vanish (< 1 % of the last
    amplitude): a decaying oscillation about a stable equilibrium, not the approach to a limit cycle.
    """
    a = np.empty(4)
    for q in range(4):
        rr = (nsec - 4 + q) % NB
        if not math.isfinite(sec_aux[rr, 1]):
            return False
        a[q] = sec_y[rr, SPEED] - sec_aux[rr, 1]
    r0 = (nsec - 4) % NB
    r3 = (nsec - 1) % NB
    if sec_aux[r3, 0] != sec_aux[r0, 0]:
        return False
    d1 = a[1] - a[0]
    d2 = a[2] - a[1]
    d3 = a[3] - a[2]
    if not (d1 < 0.0 and d2 < 0.0 and d3 < 0.0):
        return False
    q1 = d2 / d1
    q2 = d3 / d2
    if not (0.0 < q1 < 1.0 and 0.0 < q2 < 1.0 and abs(q1 - q2) <= 0.05 * q2):
        return False
    a_inf = a[3] - d3 * d3 / (d3 - d2)
    return abs(a_inf) <= 0.01 * a[3]


@njit(cache=True, error_model="numpy")
def _repeat_lag(sec_y, nsec, sc, sstol, maxlag):
    """Smallest lag m ≤ maxlag (returns to the section) after which the section state repeats, or 0."""
    cur = (nsec - 1) % NB
    for m in range(1, min(maxlag, MAXLAG) + 1):
        prv = (nsec - 1 - m) % NB
        same = True
        for i in range(NS):
            if i != CYCLIC and abs(sec_y[cur, i] - sec_y[prv, i]) > sstol * sc[i]:
                same = False
                break
        if same:
            return m
    return 0


@njit(cache=True, error_model="numpy")
def _extrapolate(sec_y, sec_aux, nsec, sc, sstol, out):  # noqa: C901
    """Aitken's Δ² limit of the last section states, along their common direction.

    The section states x_k of a run converging to a limit cycle approach its fixed point
    geometrically, x_k − x* ≈ λ^k v, along the slowest direction of the return map (a stick phase
    collapses the others). Only in that asymptotic regime is the limit extrapolated: the last three
    differences must be parallel (to 2 %), with one ratio λ (to 2 %), |λ| ≤ 0.95, the same number of
    breakaways in each cycle, and the remaining distance below 1 % of the scales. Then
    ``out`` = x_k + λ/(1 − λ)(x_k − x_{k−1}) and True is returned. This is only a new starting
    point: a cycle is reported only once a computed return from it repeats it. Returns λ (0 if
    the run is not in that regime).
    """
    r = np.empty(4, dtype=np.int64)
    for q in range(4):
        r[q] = (nsec - 4 + q) % NB
    nb = sec_aux[r[1], 2] - sec_aux[r[0], 2]
    for q in range(1, 3):
        if sec_aux[r[q + 1], 2] - sec_aux[r[q], 2] != nb:
            return 0.0
    dot = np.zeros((3, 3))
    big = 0.0
    for i in range(NS):
        if i == CYCLIC:
            continue
        d0 = (sec_y[r[1], i] - sec_y[r[0], i]) / sc[i]
        d1 = (sec_y[r[2], i] - sec_y[r[1], i]) / sc[i]
        d2 = (sec_y[r[3], i] - sec_y[r[2], i]) / sc[i]
        dot[0, 0] += d0 * d0
        dot[1, 0] += d1 * d0
        dot[1, 1] += d1 * d1
        dot[2, 1] += d2 * d1
        dot[2, 2] += d2 * d2
        big = max(big, abs(d2))
    if dot[0, 0] == 0.0 or dot[1, 1] == 0.0 or big <= sstol:
        return 0.0
    lam1 = dot[1, 0] / dot[0, 0]
    lam = dot[2, 1] / dot[1, 1]
    if not (-0.95 <= lam <= 0.95) or lam == 0.0 or abs(lam - lam1) > 0.02 * abs(lam):
        return 0.0
    for q in range(2):  # |Δ_{q+1} − λ Δ_q|² small against |Δ_{q+1}|²
        res = dot[q + 1, q + 1] - 2.0 * lam * dot[q + 1, q] + lam * lam * dot[q, q]
        if res > 4e-4 * dot[q + 1, q + 1]:
            return 0.0
    if abs(lam / (1.0 - lam)) * big > 1e-2:
        return 0.0
    _jump(sec_y, r[3], r[2], lam, out)
    return lam


@njit(cache=True, error_model="numpy")
def _jump(sec_y, c, b, lam, out):
    """The fixed point of a return map of slope λ along x_c − x_b: x_c + λ/(1 − λ)(x_c − x_b)."""
    g = lam / (1.0 - lam)
    for i in range(NS):
        out[i] = sec_y[c, i] + (0.0 if i == CYCLIC else g * (sec_y[c, i] - sec_y[b, i]))


@njit(cache=True, error_model="numpy")
def _distance(sec_y, c, b, sc):
    """Largest scaled difference between two section states (bit angle excluded)."""
    d = 0.0
    for i in range(NS):
        if i != CYCLIC:
            d = max(d, abs(sec_y[c, i] - sec_y[b, i]) / sc[i])
    return d


@njit(cache=True, error_model="numpy")
def _basin(P, tw, tT, M, y, ye, J, sc, idx, n):
    """``(V, ρ)``: y is in a certified basin of the stable equilibrium ``ye`` if ``V < ρ``.

    In scale units z (``z_i = (y − ye)_i / sc_i`` over the dynamic states), ż = Âz + g(z) with Â
    the Jacobian ``J`` and, by the model's ``slip_curvature`` (the bit's friction its only
    nonlinearity in slip), g nonzero only in the bit speed's equation, ``|g_b| ≤ L z_b²`` while
    ``|z_b| ≤ r``. With X solving ÂᵀX + XÂ = −I and V = zᵀXz, using |(Xz)_b| ≤ √(X_bb V),
    z_b² ≤ (X⁻¹)_bb V and ‖z‖² ≥ V / λmax(X):
    V̇ ≤ −‖z‖² (1 − 2λmax‖ΔÂ‖) + 2 L √X_bb (X⁻¹)_bb V^{3/2}, ΔÂ the differencing error of Â (taken
    ≤ 1e-6 ‖Â‖; required 4 λmax ‖ΔÂ‖ ≤ 1). So V decreases on the level set V < ρ with
    ρ = 0.9 min(1 / (4 λmax √X_bb (X⁻¹)_bb L)², r² / (X⁻¹)_bb) (the second keeps |z_b| < r): it is
    invariant, and every trajectory in it tends to ye. ``ρ = 0`` when there is no bound (a model
    without ``slip_curvature``, a limited drive, a table law)."""
    L, r = slip_curvature(P, tw, tT, M, ye, sc)
    if not (L < np.inf and r > 0.0) or n > 12:
        return np.inf, 0.0
    A = np.empty((n, n))
    na = 0.0
    pb = -1
    for i in range(n):
        if idx[i] == SPEED:
            pb = i
        for j in range(n):
            A[i, j] = J[i, j] * sc[idx[j]] / sc[idx[i]]
            na += A[i, j] * A[i, j]
    X = _lyapunov(A, n)
    if pb < 0 or X.shape[0] != n:
        return np.inf, 0.0
    hi = np.linalg.eigvalsh(X)[n - 1]
    u = np.zeros(n)
    u[pb] = 1.0
    Xc = X.copy()
    if not (4.0 * hi * 1e-6 * math.sqrt(na) <= 1.0 and _solve_in_place(Xc, u, n) and u[pb] > 0.0):
        return np.inf, 0.0
    rho = r * r / u[pb]
    if L > 0.0:
        rho = min(rho, 1.0 / (4.0 * hi * math.sqrt(X[pb, pb]) * u[pb] * L) ** 2)
    V = 0.0
    for i in range(n):
        zi = (y[idx[i]] - ye[idx[i]]) / sc[idx[i]]
        for j in range(n):
            V += zi * X[i, j] * (y[idx[j]] - ye[idx[j]]) / sc[idx[j]]
    return V, 0.9 * rho


@njit(cache=True, error_model="numpy")
def _near_equilibrium(P, tw, tT, M, y, sc, tau, yeq):
    """−1 if y lies in a certified basin of a linearly stable equilibrium that still slips
    (:func:`_basin`: the run converges to it), 0 if within 1e-3 of its scales (deep in its linear
    region, for models that give no bound: to be verified stationary); the equilibrium is written
    into yeq. Otherwise the time (s) to wait before looking
    again: the decay time to the nearer of the two predicted by the slowest eigenvalue, or a quarter
    of the settling time when there is no stable equilibrium."""
    idx = np.empty(NS, dtype=np.int64)
    n = dynamic_states(P, idx)
    ok, ye, J = _newton(P, tw, tT, M, y, sc, tau, idx, n)
    s = 1.0 if M[0] > 0 else -1.0
    if not ok or s * ye[SPEED] <= 0.0:
        return math.pi * tau
    slow = -np.inf
    for v in np.linalg.eigvals(J.astype(np.complex128)):
        slow = max(slow, v.real)
    if not slow < 0.0:
        return math.pi * tau
    dev = 0.0
    for i in range(NS):
        if i != CYCLIC:
            dev = max(dev, abs(y[i] - ye[i]) / sc[i])
    V, rho = _basin(P, tw, tT, M, y, ye, J, sc, idx, n)
    if dev <= 1e-3 or V < rho:
        yeq[:] = ye
        if CYCLIC >= 0:
            yeq[CYCLIC] = y[CYCLIC]
        return -1.0 if V < rho else 0.0
    wait = 0.9 * math.log(dev / 1e-3) / -slow
    if rho > 0.0:  # whichever comes first (V decays like the deviation squared)
        wait = min(wait, 0.45 * math.log(V / rho) / -slow)
    return max(wait, tau)


@njit(cache=True, error_model="numpy")
def _runs_away(sec_t, sec_y, nsec, y, dy, t, sc):
    """True if the bit speed grows without bound: accelerating at 10 × its scale, with no return to
    the section for two cycles or a mean speed per cycle that grew over the last four cycles."""
    if not (y[SPEED] * dy > 0.0 and abs(y[SPEED]) > RUNAWAY * sc[SPEED]):
        return False
    if nsec < 2:
        return True
    last = sec_t[(nsec - 1) % NB]
    if t - last > 2.0 * (last - sec_t[(nsec - 2) % NB]):
        return True
    if nsec < 5 or CYCLIC < 0:
        return False
    prev = -np.inf
    for q in range(4):
        a = (nsec - 5 + q) % NB
        b = (nsec - 4 + q) % NB
        w = abs(sec_y[b, CYCLIC] - sec_y[a, CYCLIC]) / (sec_t[b] - sec_t[a])
        if not w > prev:
            return False
        prev = w
    return True


@njit(cache=True, error_model="numpy")
def _grows_geometrically(a0, a1, a2, scale):
    """True if three successive amplitudes grow without bound: each step larger than the one before
    (Δa_2/Δa_1 > 1: geometric growth, where the approach to a limit cycle has steps that shrink) and
    the last beyond RUNAWAY times the speed scale, which no bounded cycle reaches."""
    d1 = a1 - a0
    d2 = a2 - a1
    return d1 > 0.0 and d2 > d1 and a2 > RUNAWAY * scale


@njit(cache=True, error_model="numpy")
def _oscillation_grows(sec_y, sec_aux, nsec, ba, nbreak, t, sc):
    """True if the oscillation grows without bound (:func:`_grows_geometrically`): the amplitudes
    (peak − preceding trough) of the last three returns to the section, or those (maximum − minimum)
    of the last three slip phases while the bit still sticks (its last breakaway within two of their
    mean periods: the section may then hold the ripples of one slip phase)."""
    if nsec >= 3:
        a = np.empty(3)
        for q in range(3):
            rr = (nsec - 3 + q) % NB
            a[q] = sec_y[rr, SPEED] - sec_aux[rr, 1]
        if np.all(np.isfinite(a)) and _grows_geometrically(a[0], a[1], a[2], sc[SPEED]):
            return True
    if nbreak < 4:  # the first breakaway, from rest, ends no slip phase
        return False
    cur = (nbreak - 1) % NB
    if not t - ba[cur, 0] <= ba[cur, 0] - ba[(nbreak - 3) % NB, 0]:
        return False
    a = np.empty(3)
    for q in range(3):
        rr = (nbreak - 3 + q) % NB
        a[q] = ba[rr, 3] - ba[rr, 4]
    return bool(np.all(np.isfinite(a))) and _grows_geometrically(a[0], a[1], a[2], sc[SPEED])


@njit(cache=True, error_model="numpy")
def _stick_cycles(ba, nbreak, t, res):
    """Metrics over the last whole stick-slip cycles, breakaway to breakaway (up to ``NB // 2`` of
    them, the first breakaway from rest left out), if the bit is still sticking at ``t``: its last
    breakaway within two mean periods. Returns False (``res`` untouched) otherwise.

    For a run still in irregular stick-slip at its end: the Poincaré ring then may hold only the
    last ripples of one slip phase (a long string's higher modes put many maxima into each cycle).
    """
    m = min(nbreak - 2, NB // 2)
    if m < 2:
        return False
    cur = (nbreak - 1) % NB
    old = (nbreak - 1 - m) % NB
    span = ba[cur, 0] - ba[old, 0]
    if not (span > 0.0 and t - ba[cur, 0] <= 2.0 * span / m):
        return False
    _breakaway_cycles(ba, nbreak, m, res)
    return True


@njit(cache=True, error_model="numpy")
def _breakaway_cycles(ba, nbreak, m, res):
    """The metrics of the last ``m`` cycles, breakaway to breakaway, into ``res``: extremes of their
    slip phases (located), period, mean speed and stick fraction from the event data."""
    cur = (nbreak - 1) % NB
    old = (nbreak - 1 - m) % NB
    span = ba[cur, 0] - ba[old, 0]
    mx = -np.inf
    mn = np.inf
    for q in range(m):
        mx = max(mx, ba[(nbreak - 1 - q) % NB, 3])
        mn = min(mn, ba[(nbreak - 1 - q) % NB, 4])
    res[R_REGIME] = RG_STICK_SLIP
    res[R_PERIOD] = span / m
    res[R_MAX] = mx
    res[R_MIN] = mn
    res[R_MEAN] = (ba[cur, 1] - ba[old, 1]) / span
    res[R_STICK] = (ba[cur, 2] - ba[old, 2]) / span
    res[R_TSTEADY] = ba[old, 0]


@njit(cache=True, error_model="numpy")
def _breakaway_repeats(ba, ba_y, nbreak, sc, sstol, res):
    """True (and the cycle's metrics in ``res``) if the last breakaway repeats the one before it
    within ``sstol`` of the scales (bit angle excluded): a stick-slip cycle of one breakaway per
    period, recognised at its breakaway — the second section, a quarter of a cycle or more before
    the next maximum of the bit speed. A stick erases most of the state (the bit speed is 0, the
    twist at the static limit), so the first breakaway after any stick often lies on the cycle."""
    cur = (nbreak - 1) % NB
    old = (nbreak - 2) % NB
    span = ba[cur, 0] - ba[old, 0]
    if not (span > 0.0 and ba[cur, 3] > 0.0):
        return False
    for i in range(NS):
        if i != CYCLIC and abs(ba_y[cur, i] - ba_y[old, i]) > sstol * sc[i]:
            return False
    _breakaway_cycles(ba, nbreak, ONE, res)
    return True


@njit(cache=True, error_model="numpy")
def _summary_unconverged(P, tw, tT, sc, tau, sec_t, sec_y, sec_aux, nsec, ba, nbreak, M, y, dy, t, res):
    """Best estimate when no steady state was recognised: a runaway if the bit speed grows without
    bound (:func:`_runs_away`, :func:`_oscillation_grows`), else over the last whole stick-slip
    cycles while the bit still sticks (:func:`_stick_cycles`), else over the last returns to the section.

    With fewer than two returns the run is still in its transient, runs away, or sits at an
    equilibrium: a stable one it has not settled on for long enough is reported steady; an unstable
    one (e.g. an "equilibrium" start inside the stick-slip range, never left for want of a
    perturbation) is reported with regime unknown. Returns the status.
    """
    if M[0] != STUCK and _runs_away(sec_t, sec_y, nsec, y, dy, t, sc):
        ok, stable, yeq = _steady(P, tw, tT, M, y, sc, tau)
        if not stable:
            _set_steady(res, y[SPEED], t, RG_UNKNOWN)
            return ST_RUNAWAY
    if _oscillation_grows(sec_y, sec_aux, nsec, ba, nbreak, t, sc):
        _set_steady(res, y[SPEED], t, RG_UNKNOWN)
        return ST_RUNAWAY
    if _stick_cycles(ba, nbreak, t, res):
        return ST_NOT_CONVERGED
    if nsec >= 2:
        m = min(nsec, NB // 2) - 1
        _cycle_summary(sec_t, sec_y, sec_aux, nsec, m, m, res)
        return ST_NOT_CONVERGED
    if M[0] == STUCK:
        _set_steady(res, 0.0, t, RG_STUCK)
        return ST_NOT_CONVERGED
    ok, stable, yeq = _steady(P, tw, tT, M, y, sc, tau)
    _set_steady(res, y[SPEED], t, RG_STEADY if (stable or not ok) else RG_UNKNOWN)
    return ST_NOT_CONVERGED


# ------------------------------------------------------------------ the integrator
@njit(cache=True, error_model="numpy")
def integrate(P, tw, tT, y0, mode0, G, out_t, out_y, out_o, out_mode, res):
    """Integrate one run from ``y0`` at t = 0 to ``G[G_TEND]`` (or to its steady state, if G[G_STOP]);
    :func:`integrate_memory` with a fresh memory (none for a model without: ``NHIST = 0``)."""
    if NHIST > 0:
        integrate_memory(P, tw, tT, y0, mode0, G, out_t, out_y, out_o, out_mode, res,
                         new_history(NS, NC, HIST_CAP, HIST_CAP_BP, HIST_CAP_LOG))
    else:
        integrate_memory(P, tw, tT, y0, mode0, G, out_t, out_y, out_o, out_mode, res, NO_MEMORY)


@njit(cache=True, error_model="numpy")
def new_memory():
    """A fresh memory for this model (:mod:`.history`; an empty array for a model without)."""
    if NHIST > 0:
        return new_history(NS, NC, HIST_CAP, HIST_CAP_BP, HIST_CAP_LOG)
    return np.zeros((0, 0))


@njit(cache=True, error_model="numpy")
def integrate_memory(P, tw, tT, y0, mode0, G, out_t, out_y, out_o, out_mode, res, H):
    """Integrate one run from ``y0`` at t = 0 to ``G[G_TEND]`` (or to its steady state, if G[G_STOP]).

    Parameters
    ----------
    P : float64[NP]  the model's parameter vector
    tw, tT : float64[:]  friction table speeds (rad/s) and torques (N·m), used by the table law
    y0 : float64[NS]  initial state (used as given with ``G[G_INIT] = INIT_GIVEN``);
    mode0 : int  contact 0's initial mode, or AUTO (the other contacts' follow from the state)
    G : float64[NG]  integrator settings (see :mod:`.layout`)
    out_t : float64[n]  output times (may be empty); out_y (n, NS), out_o (n, NOUT) and out_mode
        (n, NC: each contact's mode) are filled at those times (left untouched beyond an early stop)
    res : float64[NR]  summary, filled on return (the R layout: :mod:`.layout` and this module)
    H : float64[:, :]  the memory of a model with ``NHIST > 0`` (a fresh :func:`new_memory`); the
        caller reads the history and the event log from it afterwards. Ignored for a model without
        memory.
    """
    for i in range(NR):
        res[i] = np.nan
    sc = np.empty(NS)
    tau = point_scales(P, tw, tT, sc)
    y = y0.copy()
    mode = mode0
    init = int(G[G_INIT])
    if init != INIT_GIVEN:
        mode = AUTO
        ok = False
        if init != INIT_REST:
            ok = steady_rotation(P, tw, tT, y)
            if NHIST == 0 and ok and init == INIT_STABLE:  # (an ODE equilibrium's stability)
                ok, stable, yeq = steady_equilibrium(P, tw, tT, 1 if y[SPEED] > 0 else -1, y, sc, tau)
                ok = ok and stable
                if ok:
                    y[:] = yeq
            if not ok and init == INIT_EQUILIBRIUM:
                res[R_STATUS] = ST_NO_EQUILIBRIUM
                res[R_REGIME] = RG_UNKNOWN
                res[R_T] = 0.0
                res[R_NSTEPS] = 0
                return
        if not ok:
            for i in range(NS):
                y[i] = 0.0
            impose(P, y)
    if NHIST > 0:
        _run(P, tw, tT, y, mode, G, sc, tau, out_t, out_y, out_o, out_mode, res, H)
    else:
        _run(P, tw, tT, y, mode, G, sc, tau, out_t, out_y, out_o, out_mode, res, NO_MEMORY)


@njit(cache=True, error_model="numpy", _nrt=False)
def _rates_below(K, sc, tau, tol):
    """The stationarity detector: every rate (but the cyclic state's) below ``tol`` of its scale per τ."""
    for i in range(NS):
        if i != CYCLIC and abs(K[0, i]) * tau > tol * sc[i]:
            return False
    return True


@njit(cache=True, error_model="numpy", _nrt=False)
def _may_turn(a0, a1, th_ev):
    """Whether :func:`_extremum` can find anything in the step (the observed speed's rate ``a0`` at
    its start and ``a1`` at its end): the step ends at an event (θ ≤ 1, where the rate is evaluated
    anew), or the rate changes sign over it. Checked before the call: most steps have neither."""
    return th_ev <= 1.0 or (a0 > 0.0 and a1 < 0.0) or (a0 < 0.0 and a1 > 0.0)


@njit(cache=True, error_model="numpy", _nrt=False)
def _extremum(P, tw, tT, M, H, t, y, K, hh, th_ev, ytmp, dtmp):
    """The extremum detector of the observed speed (contact 0 slipping), before the step's event or
    end: ``(θ, kind)``, kind +1 a maximum, −1 a minimum (the state there in ``ytmp``), 0 none."""
    a0 = K[0, SPEED]
    if th_ev <= 1.0:
        th_end = th_ev
        a1 = _event(EV_ACCEL, ZERO, P, tw, tT, M, H, t, y, K, hh, th_end, ytmp, dtmp)
    else:
        th_end = 1.0
        a1 = K[6, SPEED]
    if (a0 > 0.0 and a1 < 0.0) or (a0 < 0.0 and a1 > 0.0):
        th_x = _locate(EV_ACCEL, ZERO, P, tw, tT, M, H, t, y, K, hh, 0.0, a0, th_end, a1, ytmp, dtmp)
        _dense(y, K, hh, th_x, ytmp)
        return th_x, (1 if a0 > 0.0 else -1)
    return 2.0, 0


@njit(cache=True, error_model="numpy", _nrt=False)
def _graze(M, y, th_ev, ce, skip):
    """The graze detector: a friction contact that broke away at its limit turning back at once (its
    located stop at θ = 0 with its speed exactly 0: its acceleration is rounding) has not broken away.
    It is then stuck again, and not looked at for the next step (flagged in ``skip``)."""
    if th_ev == 0.0 and (NHIST == 0 or ce < NC) and CONTACT_KIND[ce] == FRICTION and M[ce] != STUCK and y[CONTACT_VAR[ce]] == 0.0:
        M[ce] = STUCK
        skip[ce] = 1
        return True
    return False


@njit(cache=True, error_model="numpy", _nrt=False)
def _switch_all(P, tw, tT, M, H, t, y, th, th_ev, D):
    """Switch every contact whose switch lies at the event (within SIMULTANEOUS of the step), in
    their order, each deciding by its law with the modes of those before it already switched, then by
    the model's ``after_switch`` (a switch may set the modes of others, or a state exactly). Returns
    how many switched (a model with memory logs each switch)."""
    n = 0
    for c in range(NC):
        if th[c] <= th_ev + SIMULTANEOUS:
            M[c] = _switch(P, tw, tT, M, H, t, y, c, D)
            if NHIST > 0:
                _mem(P, H, t, y)
            after_switch(P, tw, tT, M, H, t, y, c)
            n += 1
            if NHIST > 0:
                log_event(H, t, c, M)
    return n


@njit(cache=True, error_model="numpy", _nrt=False)
def _zeno(zt, nev, t, tau):
    """The accumulation detector: the event at time t (the ``nev``-th, from 1) and the ZENO_EVENTS − 1
    before it, logged in the ring ``zt``, lie within ZENO_SPAN·τ: switches accumulating."""
    zt[(nev - 1) % ZENO_EVENTS] = t
    return nev >= ZENO_EVENTS and t - zt[nev % ZENO_EVENTS] <= ZENO_SPAN * tau


# section actions (what a return to the Poincaré section decided)
SA_NONE, SA_CONVERGED, SA_STOP_DECAYED, SA_STOP_CYCLE, SA_JUMP = range(5)
# the section's counters: returns, first comparable row, extrapolations; and its floats
SN_N, SN_BASE, SN_JUMPS = 0, 1, 2
SF_LAM, SF_DIST = 0, 1


@njit(cache=True, error_model="numpy")
def _section_return(P, tw, tT, M, tx, yx, sc, tau, sstol, rtol, stop, converged, sec_t, sec_y, sec_aux, sn,
                    sf, stuck_cum, run_min, nbreak, res, ystar):  # noqa: C901
    """A maximum of the observed speed at time ``tx``, state ``yx``: a return to the section (a row
    of ``sec_*``). Tests it for a geometric decay to a stable equilibrium (solved by Newton; its
    state into ``ystar``), a repeating cycle (its metrics into ``res``), or, in stop mode, an
    approach to one (the extrapolated fixed point of the return map into ``ystar``). Returns the
    action (SA_*)."""
    row = sn[SN_N] % NB
    sec_t[row] = tx
    sec_y[row, :] = yx
    sec_aux[row, 0] = stuck_cum
    sec_aux[row, 1] = run_min
    sec_aux[row, 2] = nbreak
    sn[SN_N] += 1
    nsec = sn[SN_N]
    base = sn[SN_BASE]
    if nsec - base >= 4 and _decays_to_rest(sec_y, sec_aux, nsec):
        # a geometric decay towards steady rotation: solve for that equilibrium
        ok, stable, yeq = _steady(P, tw, tT, M, yx, sc, tau)
        if ok and stable:
            _set_steady(res, yeq[SPEED], sec_t[(nsec - 1) % NB], RG_STEADY)
            ystar[:] = yeq
            if CYCLIC >= 0:
                ystar[CYCLIC] = yx[CYCLIC]
            return SA_STOP_DECAYED if stop else SA_CONVERGED
    if nsec - base < 2 or (converged and res[R_REGIME] == RG_STEADY):
        return SA_NONE
    action = SA_NONE
    m = _repeat_lag(sec_y, nsec, sc, sstol, nsec - 1 - base)
    if m > 0:
        _cycle_summary(sec_t, sec_y, sec_aux, nsec, m, ONE, res)
        if _classify_cycle(P, tw, tT, M, yx, sc, tau, sstol, rtol, res):
            if stop:
                return SA_STOP_CYCLE
            action = SA_CONVERGED
    if not stop or converged or action == SA_CONVERGED or sn[SN_JUMPS] >= 8:
        return action
    jumped = False
    if sn[SN_JUMPS] > 0 and nsec - base == 2:
        # one return from the last start: a Newton step on the return map along the fitted slope,
        # while it makes progress
        d = _distance(sec_y, (nsec - 1) % NB, base % NB, sc)
        if d < 0.5 * sf[SF_DIST]:
            _jump(sec_y, (nsec - 1) % NB, base % NB, sf[SF_LAM], ystar)
            sf[SF_DIST] = d
            jumped = True
    elif nsec - base >= 4:
        lam = _extrapolate(sec_y, sec_aux, nsec, sc, sstol, ystar)
        if lam != 0.0:
            sf[SF_LAM] = lam
            sf[SF_DIST] = _distance(sec_y, (nsec - 1) % NB, (nsec - 2) % NB, sc)
            jumped = True
    if jumped and (1.0 if M[0] > 0 else -1.0) * ystar[SPEED] > 0.0:
        # restart from the extrapolated fixed point of the return map, itself a section point: the
        # cycle is accepted only if a return from it repeats it
        sec_y[(nsec - 1) % NB, :] = ystar
        sn[SN_BASE] = nsec - 1
        sn[SN_JUMPS] += 1
        return SA_JUMP
    return SA_NONE


@njit(cache=True, error_model="numpy")
def _run(P, tw, tT, y, mode, G, sc, tau, out_t, out_y, out_o, out_mode, res, H):  # noqa: C901
    """The run loop: the stepper (:func:`_attempt`), the detectors (switches, grazes, extrema and
    returns to the section, breakaways, stuck for good, a nearby equilibrium, stationarity,
    accumulation), the mode switches at located events, the output, and the summary.

    ``H`` is the memory (a model with ``NHIST > 0``; see :mod:`.history`): its history is extended
    step by step, the breaking points are located as events, and the steady-state detectors are
    not compiled — the steady state of a delay equation is a history, and its stability the
    characteristic roots (:mod:`stickslip.stability`), not the eigenvalues of an ODE Jacobian: the
    run goes to its end (status ``not converged``, regime ``unknown``), classified by the model
    from its event log."""
    rtol = G[G_RTOL]
    t_end = G[G_TEND]
    settle = 4.0 * math.pi * tau
    sstol = G[G_SSTOL]
    stop = G[G_STOP] > 0.5
    maxsteps = int(G[G_MAXSTEPS])

    if NHIST > 0:
        _memory_start(P, H, y)
    M = np.empty(NC, dtype=np.int64)
    _initial_modes(P, tw, tT, H, 0.0, y, mode, M)
    if NHIST > 0:
        log_event(H, 0.0, -1, M)
    K = np.empty((7, NS))
    yt = np.empty(NS)
    ynew = np.empty(NS)
    ytmp = np.empty(NS)
    dtmp = np.empty((1, NS))
    th = np.empty(NC)
    skip = np.zeros(NC, dtype=np.int64)
    zt = np.zeros(ZENO_EVENTS)
    _rhs(P, tw, tT, M, H, 0.0, y, K, ROW0)

    nout = out_t.shape[0]
    io = ZERO
    while io < nout and out_t[io] <= 0.0:
        _record(P, tw, tT, M, H, 0.0, y, io, out_y, out_o, out_mode)
        io += 1

    # section: time, state, and (cumulative stuck time, min speed since last, cumulative breakaways)
    sec_t = np.zeros(NB)
    sec_y = np.zeros((NB, NS))
    sec_aux = np.zeros((NB, 3))
    sn = np.zeros(3, dtype=np.int64)  # returns, first row a repeat may be compared with, extrapolations
    sf = np.array([0.0, np.inf])  # slope of the return map along the approach; distance at the last jump
    # breakaways: time, cyclic state, cumulative stuck time, peak speed of the slip phase before it
    ba = np.zeros((NB, 5))  # (and the least speed of that cycle)
    ba_y = np.zeros((NB, NS))  # the state at each breakaway
    ba_base = ZERO  # first breakaway a repeat may be compared with (the last restart's)
    slip_max = -np.inf
    slip_min = np.inf
    nbreak = ZERO  # (counters start at ZERO, an int64: a literal 0 compiles the callees they reach twice)
    nev = ZERO
    stuck_cum = 0.0
    run_min = np.inf
    stat_since = -1.0
    stat_checked = False
    status = ST_NOT_CONVERGED
    converged = False
    t = 0.0
    h = min(1e-3 * tau, t_end) if t_end > 0.0 else 0.0
    nsteps = ZERO
    eq_next = 0.0  # next time to look for a nearby stable equilibrium (stop mode)
    stuck_next = 0.0  # next time to try to prove contact 0 stuck for good
    stuck_wait = tau
    stick_t0 = 0.0  # start of the current stick phase, and the longest one finished so far: a stick
    stick_max = 0.0  # phase that outlasts every earlier one is tried at once (it may be stuck for
    phase_tried = False  # good after a decaying stick-slip), whatever the wait has grown to
    ystar = np.empty(NS)

    while t < t_end:
        st, h, hh, err = _attempt(P, tw, tT, M, H, t, y, h, t_end, K, yt, ynew, rtol, sc, nsteps, maxsteps)
        if st != ST_CONVERGED:
            status = st
            break
        last = hh == t_end - t
        nsteps += 1

        # ---- switches inside the accepted step
        th_ev, ce = _first_event(P, tw, tT, M, H, t, y, ynew, K, hh, skip, th, ytmp, dtmp)
        for c in range(NC):
            skip[c] = 0
        if _graze(M, y, th_ev, ce, skip):  # take this step again, stuck, not looking for a breakaway
            _rhs(P, tw, tT, M, H, t, y, K, ROW0)
            continue
        if NHIST == 0 and M[0] != STUCK and _may_turn(K[0, SPEED], K[6, SPEED], th_ev):
            th_x, ext = _extremum(P, tw, tT, M, H, t, y, K, hh, th_ev, ytmp, dtmp)
            if ext > 0:
                slip_max = max(slip_max, ytmp[SPEED])
            if ext < 0:  # minimum (a value within rounding of zero is the zero it touches)
                wmin = ytmp[SPEED] if abs(ytmp[SPEED]) > 1e-12 * sc[SPEED] else 0.0
                run_min = min(run_min, wmin)
                slip_min = min(slip_min, wmin)
            elif ext > 0 and run_min < np.inf:  # maximum: a return to the Poincaré section
                # (a maximum with no minimum or stop since the last is the same hump, e.g. just
                # after a restart at an extrapolated section point: not a return)
                act = _section_return(P, tw, tT, M, t + th_x * hh, ytmp, sc, tau, sstol, rtol, stop, converged,
                                      sec_t, sec_y, sec_aux, sn, sf, stuck_cum, run_min, nbreak, res, ystar)
                run_min = np.inf
                if act != SA_NONE:
                    converged = converged or act != SA_JUMP
                    if converged:
                        status = ST_CONVERGED
                if act == SA_STOP_DECAYED:
                    t = t + th_x * hh
                    y[:] = ystar
                    break
                if act == SA_STOP_CYCLE:  # finish the step at the section point and leave
                    _dense(y, K, hh, th_x, ytmp)
                    while io < nout and out_t[io] <= t + th_x * hh:
                        _dense(y, K, hh, (out_t[io] - t) / hh, ynew)
                        _record(P, tw, tT, M, H, out_t[io], ynew, io, out_y, out_o, out_mode)
                        io += 1
                    t = t + th_x * hh
                    y[:] = ytmp
                    break
                if act == SA_JUMP:
                    _accepted(P, H, t, th_x * hh, y, K)
                    t = t + th_x * hh
                    y[:] = ystar
                    ba_base = nbreak
                    _rhs(P, tw, tT, M, H, t, y, K, ROW0)
                    stat_since = -1.0
                    stat_checked = False
                    h = hh
                    continue

        # ---- dense output up to the event or the step end
        th_lim = th_ev if th_ev <= 1.0 else 1.0
        t_lim = t + th_lim * hh
        while io < nout and (out_t[io] <= t_lim or (last and th_ev > 1.0)):
            _dense(y, K, hh, min((out_t[io] - t) / hh, 1.0), ytmp)
            _record(P, tw, tT, M, H, out_t[io], ytmp, io, out_y, out_o, out_mode)
            io += 1

        if th_ev <= 1.0:
            # recompute the state at the event by a step of exactly that length, then switch modes
            hev = th_ev * hh
            _step(P, tw, tT, M, H, t, y, hev, K, yt, ynew)
            if NHIST > 0 and ce == NC:
                _bp_reached(H, t + hev)
            _accepted(P, H, t, hev, y, K)
            if M[0] == STUCK:
                stuck_cum += hev
            elif NHIST == 0 or ce < NC:
                run_min = min(run_min, 0.0)
                slip_min = min(slip_min, 0.0)
            t += hev
            y[:] = ynew
            m0 = M[0]
            nsw = _switch_all(P, tw, tT, M, H, t, y, th, th_ev, dtmp)
            if NHIST > 0:
                if nsw > 0:  # a switch: a breaking point of order 0 (the derivatives jump)
                    bp_push(H, t, 0)
                if H[HR_META, HM_STATUS] != HS_OK:
                    status = ST_FAIL_HISTORY
                    break
            if NHIST == 0 or nsw > 0:
                nev += 1
            if m0 == STUCK and M[0] != STUCK:
                row = nbreak % NB
                ba[row, 0] = t
                ba[row, 1] = y[CYCLIC] if CYCLIC >= 0 else np.nan
                ba[row, 2] = stuck_cum
                ba[row, 3] = slip_max
                ba[row, 4] = slip_min
                ba_y[row, :] = y
                slip_max = -np.inf
                slip_min = np.inf
                nbreak += 1
                stick_max = max(stick_max, t - stick_t0)
                if NHIST == 0 and stop and not converged and nbreak - ba_base >= 2 and _breakaway_repeats(ba, ba_y, nbreak, sc, sstol, res):
                    converged = True
                    status = ST_CONVERGED
            elif m0 != STUCK and M[0] == STUCK:
                stick_t0 = t
                phase_tried = False
            _rhs(P, tw, tT, M, H, t, y, K, ROW0)
            if converged and stop:
                break
            if (NHIST == 0 or nsw > 0) and _zeno(zt, nev, t, tau):
                status = ST_ZENO
                break
            stat_since = -1.0
            stat_checked = False
            h = hh
            continue

        if M[0] == STUCK:
            stuck_cum += hh
        _accepted(P, H, t, hh, y, K)
        t += hh
        for i in range(NS):
            y[i] = ynew[i]
            K[0, i] = K[6, i]
        h = _next_h(hh, err)
        if NHIST > 0:
            if H[HR_META, HM_STATUS] != HS_OK:
                status = ST_FAIL_HISTORY
                break
            continue  # no steady-state detectors for a delay equation (see above)

        # ---- stuck for good, proven on the (linear) stuck dynamics
        long_phase = not phase_tried and t - stick_t0 > 1.5 * stick_max + tau
        if M[0] == STUCK and (t >= stuck_next or long_phase) and not converged:
            phase_tried = True
            proof = stuck_for_good(P, tw, tT, y, sc, tau)
            if proof > 0:
                _set_steady(res, 0.0, t, RG_STUCK)
                converged = True
                status = ST_CONVERGED
                if stop:
                    break
            # (−1, no stable stuck equilibrium at these parameters, holds for good in a linear stuck
            # system, but not once a saturated drive leaves its linear region: look again, far less
            # often)
            stuck_next = t + stuck_wait
            stuck_wait *= 2.0 if proof == 0 else 8.0
        # ---- near a stable equilibrium (stop mode): go there, then verify it is stationary
        if stop and M[0] != STUCK and t >= eq_next and _rates_below(K, sc, tau, 1e-2):
            wait = _near_equilibrium(P, tw, tT, M, y, sc, tau, ystar)
            if wait < 0.0:
                # in a certified basin: the run tends to this equilibrium, an exact one (Newton
                # to 1e-13); integrating on from it would only test the integrator's stability at
                # large steps (at loose rtol its step control circles the stability boundary,
                # an oscillation of rtol's order)
                y[:] = ystar
                _set_steady(res, ystar[SPEED], t, RG_STEADY)
                converged = True
                status = ST_CONVERGED
                break
            if wait == 0.0:
                y[:] = ystar
                _rhs(P, tw, tT, M, H, t, y, K, ROW0)
                eq_next = np.inf
            else:
                eq_next = t + wait
        # ---- stationarity: equilibrium in slip, or stuck for good
        if _rates_below(K, sc, tau, sstol):
            if stat_since < 0.0:
                stat_since = t
            elif t - stat_since >= settle and not stat_checked:
                stat_checked = True
                if M[0] == STUCK:
                    _set_steady(res, 0.0, stat_since, RG_STUCK)
                    converged = True
                else:
                    ok, stable, yeq = _steady(P, tw, tT, M, y, sc, tau)
                    if ok and stable:
                        _set_steady(res, yeq[SPEED], stat_since, RG_STEADY)
                        converged = True
                        if stop:
                            if CYCLIC >= 0:
                                yeq[CYCLIC] = y[CYCLIC]
                            y[:] = yeq
                if converged:
                    status = ST_CONVERGED
                    if stop:
                        break
        else:
            stat_since = -1.0
            stat_checked = False

    # outputs at t_end lost to rounding
    while not (converged and stop) and io < nout and out_t[io] <= t_end * (1.0 + 1e-12) and t >= t_end:
        _record(P, tw, tT, M, H, t, y, io, out_y, out_o, out_mode)
        io += 1

    if NHIST > 0:
        res[R_REGIME] = RG_UNKNOWN  # the model classifies the run from its event log
    elif status == ST_NOT_CONVERGED:
        status = _summary_unconverged(P, tw, tT, sc, tau, sec_t, sec_y, sec_aux, sn[SN_N], ba, nbreak, M, y,
                                      K[0, SPEED], t, res)
    res[R_STATUS] = status
    res[R_T] = t
    res[R_NSTEPS] = nsteps
    res[R_MODE] = M[0]
    for i in range(NS):
        res[R_Y + i] = y[i]
    for c in range(NC):
        res[R_MODES + c] = M[c]


# ------------------------------------------------------------------ batch entry points
@njit(cache=True, nogil=True, error_model="numpy")
def run_batch(Pm, tw, tT, Y0, M0, Gm, R):
    """Independent runs: point i from its initial state (Y0[i] / M0[i], or as ``Gm[i, G_INIT]``
    says) up to ``Gm[i, G_TEND]`` (or its steady state); summaries in R[i]. Releases the GIL: the
    caller runs chunks of points on threads (:mod:`stickslip.sweep.threads`)."""
    e1 = np.empty(0)
    e2 = np.empty((0, NS))
    e3 = np.empty((0, NOUT))
    e4 = np.empty((0, NC))
    for i in range(Pm.shape[0]):
        integrate(Pm[i], tw, tT, Y0[i], M0[i], Gm[i], e1, e2, e3, e4, R[i])


@njit(cache=True, error_model="numpy")
def continuation_start(P, state, mode, y0):
    """The continuation rule: a point starts from its predecessor's final ``state`` and ``mode``.

    Writes the initial state into ``y0`` and returns contact 0's initial mode: the cyclic state
    restarts at zero, imposed values (e.g. a top speed) take the new point's values, and a stuck
    predecessor lets the kernel decide the mode from the state.
    """
    for i in range(NS):
        y0[i] = state[i]
    if CYCLIC >= 0:
        y0[CYCLIC] = 0.0
    impose(P, y0)
    return AUTO if mode == STUCK else mode


@njit(cache=True, nogil=True, error_model="numpy")
def run_chains(Pm, tw, tT, Y0, M0, Gm, R):
    """Continuation: chains c one after the other (threads run chunks of chains); along a chain,
    point j starts from point j−1's final state.

    Pm (nc, nj, NP), Y0 (nc, nj, NS), M0 (nc, nj), Gm (nc, nj, NG), R (nc, nj, NR). The first point of
    a chain, and any point after a failed one, starts from its own Y0/M0 (or as its G_INIT says).
    """
    e1 = np.empty(0)
    e2 = np.empty((0, NS))
    e3 = np.empty((0, NOUT))
    e4 = np.empty((0, NC))
    for c in range(Pm.shape[0]):
        y0 = np.empty(NS)
        g = np.empty(Gm.shape[2])
        for j in range(Pm.shape[1]):
            m0 = M0[c, j]
            y0[:] = Y0[c, j]
            g[:] = Gm[c, j]
            if j > 0 and R[c, j - 1, R_STATUS] <= ST_NOT_CONVERGED:
                m0 = continuation_start(Pm[c, j], R[c, j - 1, R_Y:R_Y + NS], int(R[c, j - 1, R_MODE]), y0)
                g[G_INIT] = INIT_GIVEN
            integrate(Pm[c, j], tw, tT, y0, m0, g, e1, e2, e3, e4, R[c, j])


# ------------------------------------------------------------------ flows to a section (periodic orbits)
SEC_TIME = 0  # integrate to t_stop, switching modes at events
SEC_MAX = 1  # stop at the n-th maximum of the observed speed (the Poincaré section of the cycle tests)
SEC_BREAK = 2  # stop at the n-th breakaway of contact 0 (stuck → slipping)
SEC_FROZEN = 3  # integrate to t_stop in the initial modes, no events (one smooth mode segment)
SEC_MAX_SLIP = 4  # as SEC_MAX, but in the initial slip mode throughout (the smooth slip flow)
# flow summary (the FL layout, NFL entries): the final state (NS entries), then
FL_T, FL_MODE, FL_STUCK, FL_MIN, FL_MAX, FL_NEV, FL_STATUS = range(NS, NS + 7)
NFL = NS + 7
FLOW_MAXSTEPS = 20_000_000  # the step budget of a flow (as G_MAXSTEPS for a run)


@njit(cache=True, error_model="numpy")
def flow(P, tw, tT, y0, mode0, sec, nret, t_stop, rtol, out, ev):
    """Integrate from ``y0`` with contact 0 in ``mode0`` (or AUTO) until the ``nret``-th return to a
    section; :func:`flow_steps` with the default step budget."""
    flow_steps(P, tw, tT, y0, mode0, sec, nret, t_stop, rtol, FLOW_MAXSTEPS, out, ev)


@njit(cache=True, error_model="numpy")
def flow_steps(P, tw, tT, y0, mode0, sec, nret, t_stop, rtol, maxsteps, out, ev):  # noqa: C901
    """Integrate from ``y0`` with contact 0 in ``mode0`` (or AUTO; the other contacts' modes follow
    from the state) until the ``nret``-th return to a section, within ``maxsteps`` steps.

    ``sec``: SEC_MAX (a maximum of the observed speed preceded by a minimum or a stop since the
    start or the last return), SEC_MAX_SLIP (the same in the initial slip mode, events ignored: the
    smooth slip flow, whose orbits are true orbits while their least speed is positive), SEC_BREAK
    (a breakaway of contact 0), SEC_TIME / SEC_FROZEN (the time ``t_stop``, with or without mode
    switches). ``t_stop`` also bounds the sections' search. The final point of a section is
    recomputed by a Runge–Kutta step of exactly its length, like every event, so it depends smoothly
    on ``y0``. The same stepper, detectors and switches as a run (:func:`_run`).

    ``out`` (the FL layout, NFL): the final state, its time, contact 0's mode, the time it spent
    stuck, the least and greatest observed speed (section states and located extrema included), the
    number of events, and a status: FL_REACHED, FL_FAILED (the stepper failed: step size, step
    budget, non-finite state), FL_NO_RETURN (no return before ``t_stop``) or FL_ZENO (the switches
    accumulate). ``ev`` (m, NS + 3) logs the first m events: time, contact 0's mode before and
    after, the state at the switch.
    """
    if NHIST > 0:  # a flow carries an ODE state; the state of a delay model is its history
        out[:] = np.nan
        out[FL_STATUS] = FL_FAILED
        return
    sc = np.empty(NS)
    tau = point_scales(P, tw, tT, sc)
    H = NO_MEMORY
    y = y0.copy()
    M = np.empty(NC, dtype=np.int64)
    _initial_modes(P, tw, tT, H, 0.0, y, mode0, M)
    K = np.empty((7, NS))
    yt = np.empty(NS)
    ynew = np.empty(NS)
    ytmp = np.empty(NS)
    dtmp = np.empty((1, NS))
    th = np.empty(NC)
    skip = np.zeros(NC, dtype=np.int64)
    zt = np.zeros(ZENO_EVENTS)
    _rhs(P, tw, tT, M, H, 0.0, y, K, ROW0)
    t = 0.0
    h = min(1e-3 * tau, t_stop)
    nev, nr, nsteps, status = ZERO, ZERO, ZERO, FL_NO_RETURN
    stuck = 0.0
    wmin = y[SPEED]
    wmax = y[SPEED]
    dipped = False
    timed = sec == SEC_TIME or sec == SEC_FROZEN
    frozen = sec == SEC_FROZEN or sec == SEC_MAX_SLIP
    while t < t_stop:
        st, h, hh, err = _attempt(P, tw, tT, M, H, t, y, h, t_stop, K, yt, ynew, rtol, sc, nsteps, maxsteps)
        if st != ST_CONVERGED:
            status = FL_FAILED
            break
        nsteps += 1
        th_ev, ce = 2.0, ZERO
        if not frozen:
            th_ev, ce = _first_event(P, tw, tT, M, H, t, y, ynew, K, hh, skip, th, ytmp, dtmp)
            for c in range(NC):
                skip[c] = 0
            if _graze(M, y, th_ev, ce, skip):
                _rhs(P, tw, tT, M, H, t, y, K, ROW0)
                continue
        if M[0] != STUCK and _may_turn(K[0, SPEED], K[6, SPEED], th_ev):
            th_x, ext = _extremum(P, tw, tT, M, H, t, y, K, hh, th_ev, ytmp, dtmp)
            if ext < 0:
                wmin = min(wmin, ytmp[SPEED])
                dipped = True
            elif ext > 0:
                wmax = max(wmax, ytmp[SPEED])
                if (sec == SEC_MAX or sec == SEC_MAX_SLIP) and dipped:
                    nr += 1
                    dipped = False
                    if nr == nret:
                        _step(P, tw, tT, M, H, t, y, th_x * hh, K, yt, ynew)
                        _accepted(P, H, t, th_x * hh, y, K)
                        t += th_x * hh
                        y[:] = ynew
                        status = FL_REACHED
                        break
        if th_ev <= 1.0:
            hev = th_ev * hh
            _step(P, tw, tT, M, H, t, y, hev, K, yt, ynew)
            _accepted(P, H, t, hev, y, K)
            if M[0] == STUCK:
                stuck += hev
            t += hev
            y[:] = ynew
            m_old = M[0]
            _switch_all(P, tw, tT, M, H, t, y, th, th_ev, dtmp)
            if nev < ev.shape[0]:
                ev[nev, 0] = t
                ev[nev, 1] = m_old
                ev[nev, 2] = M[0]
                ev[nev, 3:] = y
            nev += 1
            if m_old != STUCK:
                wmin = min(wmin, 0.0)
                dipped = True
            _rhs(P, tw, tT, M, H, t, y, K, ROW0)
            h = hh
            if _zeno(zt, nev, t, tau):
                status = FL_ZENO
                break
            if sec == SEC_BREAK and m_old == STUCK and th[0] <= th_ev + SIMULTANEOUS:
                nr += 1
                if nr == nret:
                    status = FL_REACHED
                    break
            continue
        if M[0] == STUCK:
            stuck += hh
        _accepted(P, H, t, hh, y, K)
        t += hh
        for i in range(NS):
            y[i] = ynew[i]
            K[0, i] = K[6, i]
        if M[0] != STUCK:
            wmin = min(wmin, y[SPEED])
            wmax = max(wmax, y[SPEED])
        h = _next_h(hh, err)
    if timed and status == FL_NO_RETURN and t >= t_stop:
        status = FL_REACHED
    out[:NS] = y
    out[FL_T] = t
    out[FL_MODE] = M[0]
    out[FL_STUCK] = stuck
    out[FL_MIN] = wmin
    out[FL_MAX] = wmax
    out[FL_NEV] = nev
    out[FL_STATUS] = status
