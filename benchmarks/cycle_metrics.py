"""Stick-slip cycle metrics of a sampled bit speed, the same for every integrator (benchmarks/multi_section.py).

A drilling engineer judges a stick-slip run by its cycles, not by the phase of its trajectory:
the time of the first breakaway from rest, and per completed cycle (breakaway to breakaway) its
period, peak bit speed and stick fraction; a breakaway whose slip stays below MAJOR_PEAK (1 rad/s)
before the bit stops again is a micro-slip, inside a cycle, not the start of one. "Stuck" is ``|ω_bit| < STUCK_SPEED`` (0.01 rad/s, about
0.1 rpm): the engine's stuck bit is exactly still, a smoothed integration's creeps below it.
Crossings of the threshold are interpolated linearly between samples, peaks by a parabola
through the largest sample and its neighbours. A run from rest whose cycles differ from one
another is sensitive to small errors (a near-graze of zero speed sticks or not), so a run may follow
the reference for a while and then drift away from it: :func:`tracking_time` says for how long it
follows (its bit speed within TRACK of the reference's peak).
"""

from __future__ import annotations

import numpy as np

STUCK_SPEED = 0.01  # rad/s
TRACK = 0.05  # of the reference's peak bit speed
MAJOR_PEAK = 1.0  # rad/s (about 10 rpm): a slip phase below it is a micro-slip, not a cycle


def _crossings(t, v, rising):
    """Times where ``v`` (|ω|, no NaN) crosses STUCK_SPEED upwards (rising) or downwards."""
    above = v >= STUCK_SPEED
    i = np.flatnonzero(~above[:-1] & above[1:]) if rising else np.flatnonzero(above[:-1] & ~above[1:])
    return t[i] + (STUCK_SPEED - v[i]) / (v[i + 1] - v[i]) * (t[i + 1] - t[i])


def _peak(v, lo, hi):
    """The largest value of v[lo:hi], refined by a parabola through its neighbours."""
    j = lo + int(np.argmax(v[lo:hi]))
    if j == 0 or j == v.size - 1:
        return float(v[j])
    a, b, c = v[j - 1], v[j], v[j + 1]
    den = a - 2 * b + c
    return float(b - 0.125 * (a - c) ** 2 / den) if den < 0 else float(b)


def _major(t, v, up, down):
    """The breakaways whose slip reaches MAJOR_PEAK before the bit stops again (no micro-slips)."""
    keep = []
    for a in up:
        stops = down[down > a]
        hi = np.searchsorted(t, stops[0]) if stops.size else t.size
        if v[np.searchsorted(t, a):hi].max(initial=0.0) >= MAJOR_PEAK:
            keep.append(a)
    return np.array(keep)


def cycles(t, w):
    """``{first_breakaway (s), periods, peaks (rad/s), stick_fractions}`` of the completed cycles of a
    bit speed sampled at times ``t`` (arrays per cycle; NaN where the run has no breakaway). A cycle
    runs from a major breakaway to the next; its stick fraction is the share of it spent stuck."""
    ok = np.isfinite(w)
    t, v = t[ok], np.abs(w[ok])
    up, down = _crossings(t, v, True), _crossings(t, v, False)
    out = {"first_breakaway": float(up[0]) if up.size else np.nan}
    periods, peaks, sticks = [], [], []
    major = _major(t, v, up, down)
    for a, b in zip(major[:-1], major[1:]):
        starts = up[(up > a) & (up <= b)]
        stops = down[(down > a) & (down < b)]
        stuck = sum(starts[starts > d][0] - d for d in stops)  # each stop lasts to the next breakaway
        periods.append(b - a)
        peaks.append(_peak(v, np.searchsorted(t, a), np.searchsorted(t, b)))
        sticks.append(stuck / (b - a))
    out.update(periods=np.array(periods), peaks=np.array(peaks), stick_fractions=np.array(sticks))
    return out


def errors(run, ref):
    """Errors of a run's cycle metrics against a reference's, over their common completed cycles:
    relative for the first breakaway, the mean period and the mean peak; absolute for the mean stick
    fraction; and the cycle counts ``(run, reference)``."""
    m = min(run["periods"].size, ref["periods"].size)
    out = {"cycles": (int(run["periods"].size), int(ref["periods"].size))}
    out["first_breakaway"] = abs(run["first_breakaway"] / ref["first_breakaway"] - 1)
    if m == 0:
        return {**out, "period": np.nan, "peak": np.nan, "stick_fraction": np.nan}
    for key, name in (("period", "periods"), ("peak", "peaks")):
        out[key] = abs(run[name][:m].mean() / ref[name][:m].mean() - 1)
    out["stick_fraction"] = abs(run["stick_fractions"][:m].mean() - ref["stick_fractions"][:m].mean())
    return out


def summary(c):
    """Mean period, peak and stick fraction and the first breakaway of one run's cycles."""
    return {"first_breakaway": c["first_breakaway"], "cycles": int(c["periods"].size),
            "period": float(c["periods"].mean()) if c["periods"].size else np.nan,
            "peak": float(c["peaks"].mean()) if c["peaks"].size else np.nan,
            "stick_fraction": float(c["stick_fractions"].mean()) if c["periods"].size else np.nan}


def tracking_time(t, w, ref):
    """The time (s) until which the bit speed ``w`` stays within TRACK of the peak of ``ref`` (the
    whole run's end if it never leaves)."""
    off = np.flatnonzero(~(np.abs(w - ref) <= TRACK * np.nanmax(np.abs(ref))))
    return float(t[off[0]]) if off.size else float(t[-1])
