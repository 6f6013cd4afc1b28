"""Carrying a delay model's history from one run to the next: continuation sweeps and checkpoints.

The state of a delay equation is its history. A run that continues another (the next point of an
up/down sweep, a block of a chain resumed from its checkpoint, a longer run in segments) starts at
t = 0 from the predecessor's final state **and** from the part of its dense output the delay can
still reach: the *carried history*.

What is carried (:func:`carry`): the stored DP5 steps (their quartic interpolants, exactly as the
engine's memory holds them, :mod:`stickslip._kernel.history`) covering the last ``WINDOW`` delays
before the end — for a state-dependent delay, since the lag state was ``WINDOW`` lag values below
its final value (two blade angles for the drag bit) — and the breaking points the delayed argument
has not reached yet. Times are shifted so that the predecessor ends at t = 0, and the cyclic state
(the bit angle) by its final value, as the continuation rule restarts it at zero
(``continuation_start``). It is a small memory in the engine's own layout (rows ``HR_Z`` …, the
event log empty), so :func:`memory_from` only copies it into a fresh memory; t = 0 is added as a
breaking point of order 0 (the new point's parameters change the derivatives there).

A successor whose delay at its start reaches further back than the window (the delay more than
doubled from one point to the next) is not run on a made-up past: :func:`memory_from` refuses it
(``failed: start: …`` in a sweep). Before the window the carried pre-history is the window's
straight continuation (its mean slope), so that a trial stage of a step the error control
rejects may look there without failing the run (the engine's "too old" status is sticky); an
accepted step could reach it only by turning backwards by more than a blade angle. The shifted
steps stay contiguous as the engine makes them (a rounding gap between two would fail a lookup
that falls in it). When the window reaches the
predecessor's own start, its pre-history (a straight line) is carried instead, shifted.

The carried array is what a sweep stores per chain (``final_history``) and what a run dataset
holds (``final_history``, with ``final_state`` and ``final_mode``): ``simulate(cfg, start=ds)``
continues a run exactly as a sweep's next point would.
"""

from __future__ import annotations

import math

import numpy as np

from .._kernel import history as hs

__all__ = ["WINDOW", "carry", "memory_from", "start_state", "pack_ragged", "unpack_ragged"]

#: the carried history reaches this many delays back from the end
WINDOW = 2.0


def _step_rows(H, first, n):
    """Rows of the stored steps of absolute indices first … n−1."""
    m = H[hs.HR_META]
    base = hs.HR_BP + int(m[hs.HM_CAPBP]) + int(m[hs.HM_CAPLOG])
    return base + np.arange(first, n) % int(m[hs.HM_CAP])


def _earliest(kernel, P, H, y, t_end, window=WINDOW):
    """The past time ``window`` delays back from ``t_end`` (state ``y``); NaN: not held."""
    meta = H[hs.HR_META].copy()  # (a lookup moves the cursor; the caller's memory stays as it was)
    try:
        if kernel.LAG_STATE >= 0:
            return hs.hist_solve(H, y.shape[0], kernel.LAG_STATE, y[kernel.LAG_STATE] - window * kernel.lag_value(P))
        return t_end - window * kernel.lag_value(P)
    finally:
        H[hs.HR_META] = meta


def _shifted_steps(steps, t_end):
    """Stored steps with their start times shifted by ``-t_end`` and kept contiguous as the engine
    makes them (each start the float sum of the previous start and size: a lookup between two
    steps must find one of them), the last one ending at t = 0 or just after."""
    steps = steps.copy()
    h = steps[:, 1]
    starts = np.cumsum(np.concatenate([[steps[0, 0] - t_end], h[:-1]]))  # (sequential, as the engine adds)
    last = -starts[-1]
    while starts[-1] + last < 0.0:
        last = np.nextafter(last, np.inf)
    steps[:, 0] = starts
    steps[-1, 1] = last
    return steps


def carry(kernel, P, H, y, t_end):
    """The history a successor starts from (see the module doc): a float array in the memory's
    layout, the steps since the earliest time within ``WINDOW`` delays of ``t_end``, times shifted
    by ``-t_end`` and the cyclic state by ``-y[CYCLIC]``.

    ``kernel`` is the model's kernel module (``LAG_STATE``, ``lag_value``, ``CYCLIC``), ``P`` the
    predecessor's parameter vector, ``H`` its memory after the run, ``y`` its final state."""
    y = np.asarray(y, float)
    ns = y.shape[0]
    meta = H[hs.HR_META]
    n, cap = int(meta[hs.HM_COUNT]), int(meta[hs.HM_CAP])
    oldest = max(0, n - cap)
    s = _earliest(kernel, P, H, y, t_end)
    first = oldest
    if math.isfinite(s) and n > oldest:
        starts = H[_step_rows(H, oldest, n), 0]
        first = oldest + max(0, int(np.searchsorted(starts, s, side="right")) - 1)
    rows = _step_rows(H, first, n)
    ibp, nbp = int(meta[hs.HM_IBP]), int(meta[hs.HM_NBP])
    bps = H[hs.HR_BP + ibp:hs.HR_BP + nbp, :2].copy()
    k, nb = rows.size, bps.shape[0]
    C = np.zeros((hs.HR_BP + nb + k, H.shape[1]))
    C[hs.HR_Z, 0] = -np.inf  # the earliest time held (row HR_Z is a run's scratch row)
    C[hs.HR_META, [hs.HM_COUNT, hs.HM_NBP, hs.HM_CAPBP, hs.HM_CAP]] = k, nb, nb, k
    C[hs.HR_META, [hs.HM_LAG, hs.HM_LAGMIN]] = np.inf
    cyc = int(kernel.CYCLIC)
    shift = y[cyc] if cyc >= 0 else 0.0
    steps = _shifted_steps(H[rows], t_end)
    if first == 0:  # the window reaches the predecessor's start: its pre-history line, shifted
        C[hs.HR_PRE0, :ns] = H[hs.HR_PRE0, :ns] + t_end * H[hs.HR_PRE1, :ns]
        C[hs.HR_PRE1, :ns] = H[hs.HR_PRE1, :ns]
        if cyc >= 0:
            C[hs.HR_PRE0, cyc] -= shift
    else:  # the window's straight continuation back (its mean slope): reached only by trial stages
        t_f = steps[0, 0]  # of rejected steps; a successor whose delay needs more fails (memory_from)
        y_f = H[rows[0], 2:2 + ns]
        C[hs.HR_PRE1, :ns] = (y - y_f) / (0.0 - t_f) if t_f < 0 else 0.0
        C[hs.HR_PRE0, :ns] = y_f - t_f * C[hs.HR_PRE1, :ns]
        if cyc >= 0:
            C[hs.HR_PRE0, cyc] -= shift
        C[hs.HR_Z, 0] = t_f  # the earliest time held
    C[hs.HR_BP:hs.HR_BP + nb, :2] = bps
    C[hs.HR_BP:hs.HR_BP + nb, 0] -= t_end
    if cyc >= 0:
        steps[:, 2 + cyc] -= shift
    C[hs.HR_BP + nb:] = steps
    return C


def memory_from(eng, C, kernel, P, y0):
    """A fresh memory of the engine ``eng`` holding the carried history ``C`` (:func:`carry`), with
    t = 0 a breaking point of order 0; the run from ``y0`` with parameters ``P`` continues the
    predecessor. Raises :class:`~stickslip.errors.ConfigError` (field ``start``) if this run's
    delay at its start reaches before the carried window (the delay more than doubled)."""
    from ..errors import ConfigError

    C = np.asarray(C, float)
    H = eng.new_memory()
    cm = C[hs.HR_META]
    k, nb = int(cm[hs.HM_COUNT]), int(cm[hs.HM_NBP])
    meta = H[hs.HR_META]
    if k < 1 or k > int(meta[hs.HM_CAP]) or nb + 1 > int(meta[hs.HM_CAPBP]) or C.shape[1] != H.shape[1]:
        raise ValueError(f"not a carried history of this model ({k} steps, {nb} breaking points, width {C.shape[1]})")
    H[hs.HR_PRE0] = C[hs.HR_PRE0]
    H[hs.HR_PRE1] = C[hs.HR_PRE1]
    H[hs.HR_BP:hs.HR_BP + nb, :2] = C[hs.HR_BP:hs.HR_BP + nb, :2]
    H[hs.HR_BP + nb, :2] = 0.0, 0.0
    H[_step_rows(H, 0, k)] = C[hs.HR_BP + nb:hs.HR_BP + nb + k]
    meta[hs.HM_COUNT], meta[hs.HM_NBP] = k, nb + 1
    held = C[hs.HR_Z, 0]
    if np.isfinite(held):
        s0 = _earliest(kernel, P, H, np.asarray(y0, float), 0.0, window=1.0)
        if not s0 >= held:
            raise ConfigError("start", f"the carried history holds {-held:.6g} s (two delays of the run it continues); "
                                       f"this run's delay at its start needs {-s0:.6g} s: the delay more than doubled")
    return H


def start_state(eng, P, state, mode):
    """``(y0, mode0)`` of a successor with parameters ``P``: the engine's continuation rule (the
    cyclic state restarts at zero, imposed values set, a stuck contact 0 decided from the state)."""
    y0 = np.empty(eng.NS)
    m0 = eng.continuation_start(P, np.asarray(state, dtype=float), int(mode), y0)
    return y0, int(m0)


def pack_ragged(arrays, width):
    """A list of carried histories (or None) → ``(rows (Σk, width), offsets (n + 1,))`` for storage."""
    sizes = [0 if a is None else a.shape[0] for a in arrays]
    off = np.concatenate([[0], np.cumsum(sizes)]).astype(np.int64)
    flat = np.concatenate([a for a in arrays if a is not None], axis=0) if off[-1] else np.zeros((0, width))
    return flat, off


def unpack_ragged(flat, off, i):
    """Entry ``i`` of :func:`pack_ragged`'s storage (None where none was kept)."""
    a, b = int(off[i]), int(off[i + 1])
    return None if b == a else np.asarray(flat[a:b])
