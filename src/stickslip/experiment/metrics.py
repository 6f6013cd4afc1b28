"""Metrics of measured runs, with the simulator's definitions (:mod:`stickslip.metrics`).

:func:`measured_metrics` returns the same keys as :func:`stickslip.metrics` — regime, period,
bit speed max/min/mean, stick fraction, severity — computed by the same function,
:func:`stickslip.metrics.sampled_metrics`, on the measured samples. What is specific to measured
data happens before that call and is the same for any signal (measured or simulated) passed in:

1. **Invalid samples** (NaN, or ``bit_speed_valid`` False) are dropped; the time means bridge
   them (trapezoidal rule over the remaining samples).
2. **Optional low-pass** (``cutoff`` in Hz): a zero-phase Butterworth filter (order 4, forward and
   backward, :func:`scipy.signal.sosfiltfilt`) on the whole record, short invalid gaps bridged by
   linear interpolation for the filter only.
3. **Stuck samples**: ``|bit speed| ≤ stick_tolerance``. The default is noise-aware:
   ``max(4 rpm, 5 σ)`` with σ the robust (1.4826 × MAD) standard deviation of the bit speed's
   high-frequency residual (the signal minus its 21-sample Savitzky–Golay smooth) in the window.
   The 4 rpm floor comes from the real rig run (``175_completo.mat``): in its fully stuck
   stretches the encoder speed reads −0.3 to +1.5 rpm, and it rings to −3.4 rpm on arrival at
   stick, while the short stick phases of its cycles dip to about −2 rpm; white noise there is
   only 0.014 rpm, so the floor is what matters for it. With 4 rpm (or 3–6 rpm) every cycle of
   the calibration window 37–41 s shows exactly one stick phase; with 2 rpm some split in two.
4. **Debouncing**: slip gaps shorter than ``min_slip`` (default 10 ms) between stuck samples are
   filled (a noise spike does not make a breakaway), and stick phases shorter than ``min_stick``
   (default 10 ms) are not breakaways (``sampled_metrics(..., min_stick=...)``).

The same preprocessing gives :func:`cycle_features` (per-cycle values and the mean cycle
waveform, used by identification), :func:`stuck_stretches` (long, "fully stuck" stretches) and
:func:`friction_curve` (binned torque against slip speed plus the stuck-torque distribution).
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass

import numpy as np

from ..errors import ConfigError, DataError
from ..metrics import METRIC_KEYS, _runs, sampled_metrics
from ..models import normal_force as _nf
from ..units import RAD_S_PER_RPM as RPM  # rad/s per rpm

__all__ = [
    "MIN_SLIP",
    "MIN_STICK",
    "STICK_TOLERANCE_FLOOR",
    "cycle_features",
    "data_quality",
    "describe_quality",
    "friction_curve",
    "lowpass",
    "measured_metrics",
    "stick_tolerance",
    "stuck_stretches",
]

#: floor of the default stick tolerance, rad/s (4 rpm; see the module docstring)
STICK_TOLERANCE_FLOOR = 4.0 * RPM
#: noise multiple in the default stick tolerance
NOISE_FACTOR = 5.0
#: default shortest stick phase counted as a breakaway, s
MIN_STICK = 0.010
#: default longest slip gap filled between stuck samples, s
MIN_SLIP = 0.010
#: longest stretch of invalid samples bridged inside a cycle, s (kept with the normal-force series,
#: which bridges the same, :mod:`stickslip.models.normal_force`); a longer one could hide a stick
#: phase or a breakaway, so the cycle holding it is not used
MAX_GAP = _nf.MAX_GAP
FILTER_ORDER = 4
_SMOOTH_SAMPLES = 21


# ---------------------------------------------------------------------------------------------
# preprocessing shared by every function here


@dataclass
class Prepared:
    """Samples of one window after preprocessing (only valid bit-speed samples kept).

    Attributes
    ----------
    t, w : numpy.ndarray
        Time (s) and bit speed (rad/s, filtered when a cutoff is given).
    stuck : numpy.ndarray of bool
        Debounced stuck mask.
    torque : numpy.ndarray or None
        Bit torque (N·m, filtered alike) at the same samples, when the dataset has one.
    tolerance : float
        Stick tolerance used, rad/s.
    window : tuple of float
        The window, s.
    sample_rate : float
        Hz.
    min_stick : float
        s.
    gaps : numpy.ndarray of int
        Indices ``i`` (into ``t``) after which a stretch of invalid samples longer than
        ``max_gap`` was dropped: samples ``i`` and ``i + 1`` are not neighbours in time.
    """

    t: np.ndarray
    w: np.ndarray
    stuck: np.ndarray
    torque: np.ndarray | None
    tolerance: float
    window: tuple
    sample_rate: float
    min_stick: float
    gaps: np.ndarray = None

    def whole(self, a, b) -> bool:
        """True when no dropped stretch lies between samples ``a - 1`` and ``b`` (a whole cycle)."""
        if self.gaps is None or self.gaps.size == 0:
            return True
        return not bool(np.any((self.gaps >= a - 1) & (self.gaps < b)))


def lowpass(t, x, cutoff):
    """Zero-phase Butterworth low-pass (order 4, :func:`scipy.signal.sosfiltfilt`) of ``x(t)``.

    NaN samples are bridged by linear interpolation for the filter and are NaN again in the
    result. ``cutoff`` in Hz; ``None`` returns ``x`` unchanged.
    """
    x = np.asarray(x, dtype=float)
    if cutoff is None:
        return x
    from scipy.signal import butter, sosfiltfilt

    t = np.asarray(t, dtype=float)
    fs = 1.0 / float(np.median(np.diff(t)))
    cutoff = _positive_number(cutoff, "cutoff", "Hz")
    if cutoff >= 0.5 * fs:
        raise ConfigError("cutoff", f"must be below the Nyquist frequency {0.5 * fs:g} Hz, got {cutoff:g} Hz")
    ok = np.isfinite(x)
    if ok.sum() < 2:
        return x
    filled = np.interp(t, t[ok], x[ok]) if not ok.all() else x
    sos = butter(FILTER_ORDER, cutoff, fs=fs, output="sos")
    padlen = min(3 * (2 * len(sos) + 1), filled.size - 1)
    y = sosfiltfilt(sos, filled, padlen=padlen)
    y[~ok] = np.nan
    return y


def stick_tolerance(ds, window=None, *, cutoff=None) -> float:
    """The default stick tolerance of a record, rad/s: ``max(4 rpm, 5 σ)`` (see module doc)."""
    t, w, _ = _signals(ds, cutoff, need_torque=False)
    sel = _window_mask(t, _check_window(window, t))
    return _default_tolerance(w[sel])


def _default_tolerance(w) -> float:
    from scipy.signal import savgol_filter

    w = w[np.isfinite(w)]
    if w.size <= _SMOOTH_SAMPLES:
        return STICK_TOLERANCE_FLOOR
    r = w - savgol_filter(w, _SMOOTH_SAMPLES, 2)
    sigma = 1.4826 * float(np.median(np.abs(r - np.median(r))))
    return max(STICK_TOLERANCE_FLOOR, NOISE_FACTOR * sigma)


def _positive_number(value, field, unit_hint):
    if isinstance(value, bool) or not isinstance(value, (int, float, np.floating)) or not math.isfinite(value) \
            or value <= 0:
        raise ConfigError(field, f"expected a positive number ({unit_hint}), got {value!r}")
    return float(value)


def _tolerance_value(value):
    """A stick tolerance given as a number (rad/s) or a unit string ("4 rpm")."""
    if isinstance(value, str):
        from ..units import to_si

        try:
            value = float(value)  # a bare number is SI (rad/s), as everywhere in the package
        except ValueError:
            value = to_si(value, "angular_speed", "stick_tolerance")
    return _positive_number(value, "stick_tolerance", "rad/s, or a string such as '4 rpm'")


def _signals(ds, cutoff, need_torque):
    """time, bit speed (NaN where invalid), torque (or None), all filtered with ``cutoff``."""
    if "time" not in ds.coords and "time" not in ds:
        raise DataError("time", "the dataset needs a 'time' coordinate (s)")
    if "bit_speed" not in ds:
        have = ", ".join(str(v) for v in ds.data_vars)
        raise DataError("bit_speed", f"the dataset has no bit speed (variables: {have})")
    t = np.asarray(ds["time"].values, dtype=float)
    if t.ndim != 1 or t.size < 3 or np.any(np.diff(t) <= 0):
        raise DataError("time", "must be a strictly increasing vector of at least 3 samples")
    w = _valid_values(ds, "bit_speed")
    torque = None
    if "bit_torque" in ds:
        torque = _valid_values(ds, "bit_torque")
    elif need_torque:
        have = ", ".join(str(v) for v in ds.data_vars)
        raise DataError("bit_torque", f"the torque-speed curve needs a bit torque (variables: {have})")
    if cutoff is not None:
        w = lowpass(t, w, cutoff)
        if torque is not None:
            torque = lowpass(t, torque, cutoff)
    return t, w, torque


def _valid_values(ds, name):
    v = np.array(ds[name].values, dtype=float)
    flag = f"{name}_valid"
    if flag in ds:
        v[~np.asarray(ds[flag].values, dtype=bool)] = np.nan
    return v


def _check_window(window, t):
    if window is None:
        return float(t[0]), float(t[-1])
    try:
        t0, t1 = (float(x) for x in window)
    except (TypeError, ValueError):
        raise ConfigError("window", f"expected (t0, t1) in seconds, got {window!r}") from None
    if not (math.isfinite(t0) and math.isfinite(t1) and t1 > t0):
        raise ConfigError("window", f"expected t0 < t1 (s), got ({t0:g}, {t1:g})")
    if t1 <= t[0] or t0 >= t[-1]:
        raise DataError("window", f"{t0:g}–{t1:g} s lies outside the record ({t[0]:g}–{t[-1]:g} s)")
    step = float(t[1] - t[0]) if len(t) > 1 else 0.0  # a window may reach half a sample past an end
    if t0 < t[0] - 0.5 * step or t1 > t[-1] + 0.5 * step:
        end = f"starts before the record ({t[0]:g} s)" if t0 < t[0] - 0.5 * step else f"ends after the record ({t[-1]:g} s)"
        raise DataError("window", f"{t0:g}–{t1:g} s {end}: give a window inside {t[0]:g}–{t[-1]:g} s")
    return t0, t1


def _window_mask(t, window):
    return (t >= window[0]) & (t <= window[1])


def _debounce(t, stuck, min_slip):
    """Fill slip gaps shorter than ``min_slip`` (s) that lie between stuck samples."""
    stuck = stuck.copy()
    starts, stops = _runs(~stuck)
    for a, b in zip(starts, stops):
        if a == 0 or b >= stuck.size:
            continue  # a gap must lie between stuck samples
        if t[b] - t[a - 1] <= min_slip + 1e-12:
            stuck[a:b] = True
    return stuck


def prepare(ds, window=None, *, stick_tolerance=None, cutoff=None, min_stick=MIN_STICK, min_slip=MIN_SLIP,
            need_torque=False) -> Prepared:
    """Preprocess the samples of one window (see the module docstring); returns :class:`Prepared`."""
    t, w, torque = _signals(ds, cutoff, need_torque)
    window = _check_window(window, t)
    sel = _window_mask(t, window) & np.isfinite(w)
    if sel.sum() < 3:
        raise DataError("window", f"fewer than 3 valid bit-speed samples in {window[0]:g}–{window[1]:g} s")
    tol = _default_tolerance(w[sel]) if stick_tolerance is None else _tolerance_value(stick_tolerance)
    min_stick = 0.0 if min_stick is None else float(min_stick)
    min_slip = 0.0 if min_slip is None else float(min_slip)
    if min_stick < 0 or min_slip < 0:
        raise ConfigError("min_stick" if min_stick < 0 else "min_slip", "must not be negative")
    tt, ww = t[sel], w[sel]
    stuck = _debounce(tt, np.abs(ww) <= tol, min_slip)
    fs = float(1.0 / np.median(np.diff(t)))
    gaps = np.flatnonzero(np.diff(tt) > MAX_GAP + 1.5 / fs)
    return Prepared(tt, ww, stuck, None if torque is None else torque[sel], tol, window, fs, min_stick, gaps)


# ---------------------------------------------------------------------------------------------
# metrics


def measured_metrics(ds, window=None, *, stick_tolerance=None, cutoff=None, min_stick=MIN_STICK,
                     min_slip=MIN_SLIP) -> dict:
    """Metrics of a measured (or any sampled) run over a time window.

    Parameters
    ----------
    ds : xarray.Dataset
        ``time`` (s) and ``bit_speed`` (rad/s), optionally ``bit_speed_valid``; e.g. from
        :func:`stickslip.read_measurement` (or a simulation, to treat it the same way).
    window : (float, float), optional
        ``(t0, t1)`` in s; default the whole record.
    stick_tolerance : float or str, optional
        A sample is stuck when ``|bit speed| ≤ stick_tolerance`` (rad/s, or ``"4 rpm"``).
        Default ``max(4 rpm, 5 σ_noise)``, see the module docstring.
    cutoff : float, optional
        Zero-phase low-pass of the bit speed first, Hz (the original authors used 10 Hz).
    min_stick, min_slip : float
        Debouncing, s (default 10 ms each): shorter stick phases are not breakaways; shorter
        slip gaps between stuck samples are filled.

    Returns
    -------
    dict
        The keys of :data:`stickslip.metrics.METRIC_KEYS` (same definitions as
        :func:`stickslip.metrics`): ``regime``, ``period`` (s), ``bit_speed_max``,
        ``bit_speed_min``, ``bit_speed_mean`` (rad/s), ``stick_fraction``, ``severity``; and
        ``stick_interval`` (s): the mean time from one breakaway to the next (NaN unless
        stick-slip). Where the bit sticks only on some of the oscillation's cycles (the stick
        interval is more than 1.5 of them), ``period`` is the oscillation's fundamental period
        (:func:`oscillation_period`), not the stick interval: 0.357 s on the real run at 12–16 s,
        whose stick interval is 1.208 s.
    """
    p = prepare(ds, window, stick_tolerance=stick_tolerance, cutoff=cutoff, min_stick=min_stick, min_slip=min_slip)
    out = sampled_metrics(p.t, p.w, p.stuck, p.window, min_stick=p.min_stick)
    if p.gaps.size and out["regime"] == "stick-slip":
        out.update(_whole_cycle_metrics(p))
    res = {k: out[k] for k in METRIC_KEYS}
    res["stick_interval"] = math.nan
    if out["regime"] == "stick-slip":
        res["stick_interval"] = out["period"]
        osc = oscillation_period(p)
        if math.isfinite(osc) and out["period"] > PARTIAL_STICK * osc:
            res["period"] = osc
    return res


#: a stick interval longer than this many oscillation periods: the bit sticks on some cycles only
PARTIAL_STICK = 1.5
#: least prominence of a speed maximum counted as an oscillation cycle, of the speed's 1–99 % range
PEAK_PROMINENCE = 0.25


def oscillation_period(p: Prepared) -> float:
    """The bit speed's fundamental period (s): the median time between its maxima of prominence at
    least :data:`PEAK_PROMINENCE` of its range, over stretches without dropped samples (NaN with
    fewer than 3 maxima)."""
    from scipy.signal import find_peaks

    w = p.w
    span = float(np.percentile(w, 99) - np.percentile(w, 1)) if w.size else 0.0
    if not span > 0:
        return math.nan
    peaks, _ = find_peaks(w, prominence=PEAK_PROMINENCE * span)
    if peaks.size < 3:
        return math.nan
    gaps = np.diff(p.t[peaks])
    whole = np.array([p.whole(a + 1, b) for a, b in zip(peaks[:-1], peaks[1:])], bool)
    return float(np.median(gaps[whole])) if whole.any() else math.nan


def _whole_cycles(p: Prepared) -> list:
    """``(a, b)`` index pairs of consecutive breakaways with no dropped stretch in between."""
    breaks, _, _ = _breakaways(p)
    return [(a, b) for a, b in itertools.pairwise(breaks) if p.whole(a, b)]


def _whole_cycle_metrics(p: Prepared) -> dict:
    """Stick-slip metrics from whole valid cycles only (the record has dropped stretches).

    Same definitions as :func:`stickslip.metrics.sampled_metrics` on contiguous cycles: the period
    is the mean cycle length, the peak the mean of the cycles' maxima, the mean speed and stick
    fraction time means over the cycles. No cycle is whole: all NaN.
    """
    cycles = _whole_cycles(p)
    if not cycles:
        return dict.fromkeys(("period", "bit_speed_max", "bit_speed_min", "bit_speed_mean", "stick_fraction",
                              "severity"), math.nan)
    span = sum(p.t[b] - p.t[a] for a, b in cycles)
    mean = sum(np.trapezoid(p.w[a:b + 1], p.t[a:b + 1]) for a, b in cycles) / span
    stick = sum(np.trapezoid(p.stuck[a:b + 1].astype(float), p.t[a:b + 1]) for a, b in cycles) / span
    wmax = float(np.mean([np.max(p.w[a:b]) for a, b in cycles]))
    wmin = float(min(0.0, np.mean([np.min(p.w[a:b]) for a, b in cycles])))
    from ..metrics import severity

    return {"period": float(span / len(cycles)), "bit_speed_max": wmax, "bit_speed_min": wmin,
            "bit_speed_mean": float(mean), "stick_fraction": float(stick),
            "severity": severity("stick-slip", wmax, wmin, float(mean))}


def data_quality(ds, window=None, *, stick_tolerance=None, cutoff=None, min_stick=MIN_STICK,
                 min_slip=MIN_SLIP, channels=None) -> dict:
    """What is missing in a window, and what the metrics use.

    Returns
    -------
    dict
        ``samples`` (in the window), ``invalid`` ({channel: count of NaN or flagged samples}),
        ``stretches`` ({channel: [(t0, t1, n), ...] runs of invalid samples}), ``cycles`` (complete
        stick-slip cycles of the bit speed), ``whole_cycles`` (those without a dropped stretch
        longer than :data:`MAX_GAP`: the only ones the metrics and the fit use), ``max_gap`` (s).
    """
    t = np.asarray(ds["time"].values, dtype=float)
    window = _check_window(window, t)
    sel = _window_mask(t, window)
    names = channels or [str(v) for v in ds.data_vars if not str(v).endswith("_valid")
                         and ds[v].dims == ("time",)]
    invalid, stretches = {}, {}
    for name in names:
        bad = ~np.isfinite(_valid_values(ds, name)[sel])
        invalid[name] = int(bad.sum())
        starts, stops = _runs(bad)
        tt = t[sel]
        stretches[name] = [(float(tt[a]), float(tt[b - 1]), int(b - a)) for a, b in zip(starts, stops)]
    out = {"samples": int(sel.sum()), "invalid": invalid, "stretches": stretches, "max_gap": MAX_GAP,
           "cycles": 0, "whole_cycles": 0}
    try:
        p = prepare(ds, window, stick_tolerance=stick_tolerance, cutoff=cutoff, min_stick=min_stick,
                    min_slip=min_slip)
    except DataError:
        return out
    breaks, _, _ = _breakaways(p)
    out["cycles"] = max(breaks.size - 1, 0)
    out["whole_cycles"] = len(_whole_cycles(p))
    return out


def describe_quality(q: dict, limit: int = 6) -> list:
    """Readable lines for :func:`data_quality` (one per channel with invalid samples)."""
    lines = []
    n = max(q["samples"], 1)
    for name, count in q["invalid"].items():
        if not count:
            continue
        runs = q["stretches"][name]
        shown = ", ".join(f"{a:.3f}–{b:.3f} s" if k > 1 else f"{a:.3f} s" for a, b, k in runs[:limit])
        more = f", … ({len(runs) - limit} more)" if len(runs) > limit else ""
        lines.append(f"{name}: {count} of {q['samples']} samples invalid ({100 * count / n:.1f} %), "
                     f"in {len(runs)} run(s): {shown}{more}")
    if q["cycles"]:
        lines.append(f"cycles: {q['whole_cycles']} of {q['cycles']} whole (no invalid stretch longer than "
                     f"{1000 * q['max_gap']:g} ms); metrics use the whole cycles only")
    return lines


def _breakaways(p: Prepared):
    """Indices of the breakaways (first slip sample after a kept stick phase), as sampled_metrics."""
    starts, stops = _runs(p.stuck)
    keep = (p.t[np.minimum(stops, p.t.size - 1)] - p.t[starts]) >= p.min_stick
    stops = stops[keep]
    return stops[stops < p.t.size], starts[keep], stops


def cycle_features(ds, window=None, *, stick_tolerance=None, cutoff=None, min_stick=MIN_STICK,
                   min_slip=MIN_SLIP, phase_points=100) -> dict:
    """Per-cycle features and the mean cycle of the window (cycles: breakaway to breakaway).

    Returns
    -------
    dict
        ``start`` (s, breakaway times), ``period`` (s), ``bit_speed_max``, ``bit_speed_min``,
        ``bit_speed_mean`` (rad/s), ``stick_fraction`` — arrays over the complete cycles —, and
        ``phase`` (0…1, ``phase_points`` values), ``waveform`` (the cycles' bit speed resampled
        over the normalised cycle and averaged, rad/s; phase 0 = breakaway), ``waveform_std``
        (its cycle-to-cycle standard deviation; cycles holding a stretch of invalid samples
        longer than :data:`MAX_GAP` are left out), ``torque_waveform`` (the same for the bit
        torque, NaN without one), ``tolerance`` (rad/s), ``n_cycles``.
    """
    p = prepare(ds, window, stick_tolerance=stick_tolerance, cutoff=cutoff, min_stick=min_stick, min_slip=min_slip)
    cycles = _whole_cycles(p)  # cycles holding a dropped stretch are left out
    phase = np.linspace(0.0, 1.0, int(phase_points), endpoint=False)
    n = len(cycles)
    feats = {k: np.full(n, np.nan) for k in ("start", "period", "bit_speed_max", "bit_speed_min",
                                              "bit_speed_mean", "stick_fraction")}
    waves = np.full((n, phase.size), np.nan)
    twaves = np.full((n, phase.size), np.nan)
    for i, (a, b) in enumerate(cycles):
        t, w, s = p.t[a:b + 1], p.w[a:b + 1], p.stuck[a:b + 1].astype(float)
        span = t[-1] - t[0]
        feats["start"][i] = t[0]
        feats["period"][i] = span
        feats["bit_speed_max"][i] = np.max(w[:-1])
        feats["bit_speed_min"][i] = np.min(w[:-1])
        feats["bit_speed_mean"][i] = np.trapezoid(w, t) / span
        feats["stick_fraction"][i] = np.trapezoid(s, t) / span
        x = (t - t[0]) / span
        waves[i] = np.interp(phase, x, w)
        if p.torque is not None:
            twaves[i] = np.interp(phase, x, p.torque[a:b + 1])
    out = dict(feats)
    with np.errstate(invalid="ignore"):
        out["waveform"] = np.nanmean(waves, axis=0) if n else np.full(phase.size, np.nan)
        out["waveform_std"] = np.nanstd(waves, axis=0) if n else np.full(phase.size, np.nan)
        out["torque_waveform"] = np.nanmean(twaves, axis=0) if n else np.full(phase.size, np.nan)
    out.update(phase=phase, tolerance=p.tolerance, n_cycles=n)
    return out


def stuck_stretches(ds, min_duration=0.5, *, window=None, stick_tolerance=None, cutoff=None,
                    min_slip=MIN_SLIP) -> list:
    """Long stretches where the bit stays stuck ("fully stuck"), as ``[(t0, t1), ...]`` in s.

    A stretch is a run of (debounced) stuck samples lasting at least ``min_duration`` (s); the
    stuck test and the debouncing are those of :func:`measured_metrics`.
    """
    min_duration = _positive_number(min_duration, "min_duration", "s")
    p = prepare(ds, window, stick_tolerance=stick_tolerance, cutoff=cutoff, min_stick=0.0, min_slip=min_slip)
    starts, stops = _runs(p.stuck)
    out = []
    for a, b in zip(starts, stops):
        t0, t1 = float(p.t[a]), float(p.t[b - 1])
        if t1 - t0 >= min_duration:
            out.append((t0, t1))
    return out


def friction_curve(ds, window=None, *, bins=20, stick_tolerance=None, cutoff=None, min_stick=MIN_STICK,
                   min_slip=MIN_SLIP, torque_bins=30):
    """The measured torque–speed (friction) curve of a window.

    Slip samples (not stuck, finite torque) are binned by bit speed; stuck samples give the
    stuck-torque distribution and, per stick phase, the largest torque (the breakaway torque).

    Parameters
    ----------
    ds : xarray.Dataset
        ``time``, ``bit_speed`` (rad/s) and ``bit_torque`` (N·m).
    window : (float, float), optional
        s; default the whole record.
    bins : int or sequence of float
        Number of equal speed bins from the stick tolerance to the largest slip speed, or the
        bin edges (rad/s).
    stick_tolerance, cutoff, min_stick, min_slip
        As in :func:`measured_metrics` (the cutoff filters the torque too).
    torque_bins : int
        Bins of the stuck-torque histogram.

    Returns
    -------
    xarray.Dataset
        Dimension ``speed`` (bin centres, rad/s) with ``torque_mean``, ``torque_std`` (N·m) and
        ``count``; dimension ``stuck_torque`` (histogram bin centres, N·m) with ``stuck_count``;
        dimension ``stick_phase`` with ``breakaway_torque`` (N·m, the largest torque of each
        stick phase of at least ``min_stick``), ``stick_start`` and ``stick_end`` (s).
        Attributes (N·m unless noted): ``slip_torque_mean`` (time mean over slip samples),
        ``slip_torque_dissipation`` (``Σ T|Ω| / Σ |Ω|``, the constant torque dissipating the same
        power), ``stuck_torque_mean``, ``stuck_torque_std``, ``breakaway_torque_median``,
        ``stick_tolerance`` (rad/s), ``window_start``, ``window_end`` (s).
    """
    import xarray as xr

    p = prepare(ds, window, stick_tolerance=stick_tolerance, cutoff=cutoff, min_stick=min_stick,
                min_slip=min_slip, need_torque=True)
    T = p.torque
    okT = np.isfinite(T)
    slip = ~p.stuck & okT
    stuckT = p.stuck & okT
    speed = p.w[slip]
    if isinstance(bins, (int, np.integer)) and not isinstance(bins, bool):
        if bins < 1:
            raise ConfigError("bins", f"must be a positive integer or a list of edges, got {bins}")
        hi = float(np.max(speed)) if speed.size else p.tolerance * 2
        edges = np.linspace(p.tolerance, max(hi, p.tolerance * 2), int(bins) + 1)
    else:
        edges = np.asarray(bins, dtype=float)
        if edges.ndim != 1 or edges.size < 2 or np.any(np.diff(edges) <= 0):
            raise ConfigError("bins", "edges must be an increasing list of at least two speeds (rad/s)")
    idx = np.digitize(speed, edges) - 1
    nb = edges.size - 1
    mean = np.full(nb, np.nan)
    std = np.full(nb, np.nan)
    count = np.zeros(nb, dtype=np.int64)
    Ts = T[slip]
    for i in range(nb):
        m = idx == i
        count[i] = int(m.sum())
        if count[i]:
            mean[i] = float(np.mean(Ts[m]))
            std[i] = float(np.std(Ts[m]))
    # stuck torque: histogram and breakaway torque per stick phase
    st = T[stuckT]
    if st.size:
        hist, hedges = np.histogram(st, bins=int(torque_bins))
    else:
        hist, hedges = np.zeros(int(torque_bins), dtype=np.int64), np.linspace(0, 1, int(torque_bins) + 1)
    starts, stops = _runs(p.stuck)
    peaks, t0s, t1s = [], [], []
    for a, b in zip(starts, stops):
        if p.t[min(b, p.t.size - 1)] - p.t[a] < p.min_stick or a == 0 or b >= p.t.size or not p.whole(a, b):
            continue  # short, cut by the window edge or by a dropped stretch (breakaway torque unknown)
        seg = T[a:b]
        if np.isfinite(seg).any():
            peaks.append(float(np.nanmax(seg)))
            t0s.append(float(p.t[a]))
            t1s.append(float(p.t[b - 1]))
    absw = np.abs(speed)
    attrs = {
        "slip_torque_mean": float(_tmean(p.t, T, slip)),
        "slip_torque_dissipation": float(np.sum(Ts * absw) / np.sum(absw)) if absw.sum() > 0 else math.nan,
        "stuck_torque_mean": float(np.mean(st)) if st.size else math.nan,
        "stuck_torque_std": float(np.std(st)) if st.size else math.nan,
        "breakaway_torque_median": float(np.median(peaks)) if peaks else math.nan,
        "stick_tolerance": float(p.tolerance),
        "window_start": float(p.window[0]),
        "window_end": float(p.window[1]),
    }
    return xr.Dataset(
        {
            "torque_mean": ("speed", mean, {"units": "N*m", "long_name": "mean bit torque while slipping"}),
            "torque_std": ("speed", std, {"units": "N*m", "long_name": "standard deviation of the bit torque"}),
            "count": ("speed", count, {"long_name": "slip samples in the bin"}),
            "speed_low": ("speed", edges[:-1], {"units": "rad/s"}),
            "speed_high": ("speed", edges[1:], {"units": "rad/s"}),
            "stuck_count": ("stuck_torque", hist.astype(np.int64), {"long_name": "stuck samples in the bin"}),
            "breakaway_torque": ("stick_phase", np.asarray(peaks, float),
                                 {"units": "N*m", "long_name": "largest torque of the stick phase"}),
            "stick_start": ("stick_phase", np.asarray(t0s, float), {"units": "s"}),
            "stick_end": ("stick_phase", np.asarray(t1s, float), {"units": "s"}),
        },
        coords={
            "speed": ("speed", 0.5 * (edges[:-1] + edges[1:]), {"units": "rad/s", "long_name": "bit speed (bin centre)"}),
            "stuck_torque": ("stuck_torque", 0.5 * (hedges[:-1] + hedges[1:]),
                             {"units": "N*m", "long_name": "bit torque while stuck (bin centre)"}),
        },
        attrs=attrs,
    )


def _tmean(t, v, mask):
    """Mean of ``v`` over the samples in ``mask``, each weighted by its share of time."""
    if not mask.any():
        return math.nan
    dt = np.gradient(t)
    return np.sum(v[mask] * dt[mask]) / np.sum(dt[mask])
