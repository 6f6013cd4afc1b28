"""Uncertainty of an output-error fit (:mod:`.oefit`) by the bootstrap (the covariance and the
profile check are :mod:`.fitting`'s).

* :func:`bootstrap` — parametric bootstrap: refits on records resimulated from the fitted model
  through the measurement chain, each replicate checked against the record (:func:`_faithfulness`:
  does it still stick-slip like the record?); too many that do not make the result not valid.
"""

from __future__ import annotations

import math

import numpy as np

from .cycles import measured_cycles

__all__ = ["bootstrap"]

#: sub-sample phases of a replicate's sampling instants (see :func:`bootstrap`)
PHASES = 8
ANGLE_CHANNELS = ("bit_angle", "top_angle")
#: a replicate is faithful to the record (:func:`_faithfulness`) when it keeps this share of the
#: record's whole cycles (and never needs more than all but one: the replicate's cycles fall at
#: another phase in the window), its period within PERIOD_TOL (relative) of the record's and its
#: stick fraction within STICK_TOL (absolute) — the σ of the fit's feature terms, 1 % and 0.01. On
#: the synthetic tests' replicates (96 of them, 9 records) the largest differences are 0.15 % and
#: 0.0031: 7 and 3 times inside.
KEEP_CYCLES = 0.8
PERIOD_TOL = 0.01
STICK_TOL = 0.01
#: more than this share of unfaithful replicates and the bootstrap is not valid on the record
MAX_UNFAITHFUL = 0.10


def bootstrap(result, n=20, *, seed=0, max_nfev=None) -> dict:
    """Parametric bootstrap: repeat the whole fit ``n`` times on records resimulated from the fit.

    Each replicate (:func:`_replicate`) is made the way the record was: the fitted model, simulated
    from rest, read by the measurement chain of :func:`~.synthetic.synthesize` at sampling instants
    that fall anywhere between the model's (a random sub-sample phase: the rig's clock is not the
    model's), with a random encoder zero, quantised at the record's resolution, with the speed,
    torque and current noise estimated from the record, the record's own invalid stretches, and —
    for a signal the model could not follow (reweighted to its misfit, model error) — the fit's
    residual of that signal added back by a moving-block bootstrap (its autocorrelation kept). It
    is then fitted as the record was (the problem's ``fit``: same start, breakaways, stick tolerance,
    operating point — the replicate's mean brake force — and feature targets measured again, signal
    weights re-estimated). The encoder quantisation repeats nearly identically from cycle to cycle,
    so it does not average out over cycles: its spread comes from the zero and the phase.

    Each replicate is checked against the record before it is refitted (:func:`_faithfulness`): a
    replicate that loses whole cycles, or whose period or stick fraction differs from the record's,
    does not stick-slip like the record — typically because the resampled model error, added
    anywhere in the cycle, exceeds the stick tolerance in the stick phases — and its refit chases
    features the record does not have. With more than :data:`MAX_UNFAITHFUL` of them the result is
    not valid (``valid`` False, ``reason`` says why): quote the spread over several windows instead.

    Returns (and stores in ``result.bootstrap``) ``{"n", "failed", "samples": {key: array},
    "interval": {key: (lo, hi)}, "basic", "percentile", "bias", "std", "valid", "reason",
    "faithful", "unfaithful", "lost", "replicates", "record"}``: ``interval`` is the 95 %
    Student-t prediction interval of :func:`_summary` (the refits' mean offset from the estimate,
    ``bias``, taken out); ``basic`` (reverse-percentile) and ``percentile`` need many more refits
    than are affordable to reach 95 %; ``std`` the refits' standard deviation (SI); the rest from
    :func:`_validity` (``faithful`` one flag per replicate, in order).
    """
    from ..errors import ConfigError, DataError

    if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < 2:
        raise ConfigError("bootstrap", f"needs a whole number of at least 2 refits, got {n!r}")
    prob, diff_step = result._problem
    x_hat = np.array([math.log(result.fitted[k] / prob.p0[k]) for k in prob.shared]
                     + [math.log(result.local[k][w] / prob.p0[k][w]) for w in range(len(prob.cycles))
                        for k in prob.local])
    rng = np.random.default_rng(seed)
    errors = _model_errors(prob, x_hat)
    record = _record_features(prob, result.measured)
    draws, failed, checks = _refits(prob, x_hat, result.measured, int(n), rng, errors, record,
                                    int(max_nfev or prob.max_nfev), diff_step)
    if len(draws) < 2:
        raise DataError("bootstrap", f"{failed} of {n} refits failed: no bootstrap interval")
    out = _summary(prob, x_hat, np.array(draws), result)
    out["failed"] = failed
    out.update(_validity(checks, record, prob, errors))
    result.bootstrap = out
    return out


def _refits(prob, x_hat, runs, n, rng, errors, record, max_nfev, diff_step):
    """``n`` replicates made, each checked (:func:`_faithfulness`) and refitted: the refits'
    shared log-parameters, how many failed, and each replicate's check, in order."""
    from ..errors import StickSlipError

    draws, failed, checks = [], 0, []
    for _ in range(n):
        try:
            made = _replicate_records(prob, x_hat, runs, rng, errors)
        except StickSlipError:  # e.g. a replicate whose noise hides the stick phases: no cycles
            failed += 1
            checks.append(_unmeasurable(len(prob.cycles)))
            continue
        checks.append(_faithfulness(prob, made, record))
        try:
            x = _refit(_problem_on(prob, made), x_hat, max_nfev, diff_step)
        except StickSlipError:
            failed += 1
            continue
        draws.append(x[: len(prob.shared)])
    return draws, failed, checks


def _refit(p, x_hat, max_nfev, diff_step):
    """The fit repeated on a replicate: from the fit's own start (not from the estimate, where
    the refit would stay: the residual is rough on scales finer than its uncertainty), weights
    re-estimated. Should it end above the cost of the parameters the replicate was made with (a
    local minimum: that point is known to be better), it is polished from there instead."""
    res, _ = p.fit(max_nfev, diff_step, p.reweight)
    if 2 * res.cost > float(np.sum(p.residual(x_hat) ** 2)):
        other, _ = p.solve(x_hat, max_nfev, diff_step)
        if other.cost < res.cost:
            res = other
    return res.x


def _summary(prob, x_hat, draws, result) -> dict:
    """Intervals from the refits' offsets ``d = x_b − x̂`` (log-parameters): ``interval`` the
    Student-t prediction interval of the estimate's error, ``x̂ − mean(d) ± t₀.₉₇₅,ₙ₋₁ s √(1 + 1/n)``
    (``s`` the offsets' standard deviation: the error of the estimate is one more draw of ``d``,
    and with n refits the spread is itself estimated); ``basic`` the reverse-percentile one,
    ``percentile`` the plain one — with n refits those two reach only about (n − 1)/(n + 1) of the
    draws (85 % for 12), whatever their nominal 95 %."""
    from scipy.stats import t as student

    samples = {k: prob.p0[k] * np.exp(draws[:, i]) for i, k in enumerate(prob.shared)}
    n = draws.shape[0]
    half = float(student.ppf(0.975, n - 1)) * math.sqrt(1.0 + 1.0 / n)
    interval, basic, bias = {}, {}, {}
    for i, k in enumerate(prob.shared):
        d = draws[:, i] - x_hat[i]
        centre, sd = x_hat[i] - float(np.mean(d)), float(np.std(d, ddof=1))
        interval[k] = (prob.p0[k] * math.exp(centre - half * sd), prob.p0[k] * math.exp(centre + half * sd))
        lo, hi = np.percentile(d, [2.5, 97.5])
        basic[k] = (prob.p0[k] * math.exp(x_hat[i] - hi), prob.p0[k] * math.exp(x_hat[i] - lo))
        bias[k] = float(result.fitted[k] * (math.exp(float(np.mean(d))) - 1.0))
    return {"n": int(n), "samples": samples, "interval": interval, "basic": basic, "bias": bias,
            "percentile": {k: (float(np.percentile(v, 2.5)), float(np.percentile(v, 97.5))) for k, v in samples.items()},
            "std": {k: float(np.std(v, ddof=1)) for k, v in samples.items()}}


# ---------------------------------------------------------------------------------------------
# is each replicate like the record?


def _features(prob, ds, mc) -> tuple:
    """``(whole cycles, period, stick fraction)`` of a window measured as the fit measures it
    (:func:`~.metrics.measured_metrics` at its cycles' stick tolerance); NaN where it fails."""
    from ..errors import StickSlipError
    from .metrics import measured_metrics

    try:
        m = measured_metrics(ds, mc.window, stick_tolerance=mc.tolerance, cutoff=prob.cutoff, **prob.opts)
    except StickSlipError:
        return int(mc.n_cycles), math.nan, math.nan
    return int(mc.n_cycles), float(m["period"]), float(m["stick_fraction"])


def _record_features(prob, runs) -> list:
    """Per window: :func:`_features` of the record."""
    return [_features(prob, runs[w], mc) for w, mc in enumerate(prob.cycles)]


def _faithfulness(prob, made, record) -> dict:
    """Does a replicate stick-slip like the record? Per window its whole cycles (at least
    :data:`KEEP_CYCLES` of the record's, or all but one), period (within :data:`PERIOD_TOL`) and
    stick fraction (within :data:`STICK_TOL`): ``{"n_cycles", "period", "stick_fraction"}`` (per
    window), ``lost`` (which of the three failed in some window) and ``faithful``."""
    got = [_features(prob, syn, mc) for syn, mc in made]
    lost = set()
    for (n, period, stick), (n0, period0, stick0) in zip(got, record):
        if n < min(n0 - 1, math.ceil(KEEP_CYCLES * n0)):
            lost.add("cycles")
        if math.isfinite(period0) and not abs(period / period0 - 1.0) <= PERIOD_TOL:  # NaN: not measured
            lost.add("period")
        if math.isfinite(stick0) and not abs(stick - stick0) <= STICK_TOL:
            lost.add("stick_fraction")
    return {"n_cycles": [g[0] for g in got], "period": [g[1] for g in got], "stick_fraction": [g[2] for g in got],
            "lost": sorted(lost), "faithful": not lost}


def _unmeasurable(n_windows) -> dict:
    """The :func:`_faithfulness` entry of a replicate whose cycles could not be cut at all."""
    return {"n_cycles": [0] * n_windows, "period": [math.nan] * n_windows,
            "stick_fraction": [math.nan] * n_windows, "lost": ["cycles", "period", "stick_fraction"],
            "faithful": False}


def _validity(checks, record, prob, errors) -> dict:
    """The bootstrap's verdict from its replicates' :func:`_faithfulness`: ``valid`` unless more
    than :data:`MAX_UNFAITHFUL` of them are unfaithful; ``reason`` the line saying why (None when
    valid); ``faithful`` the flag per replicate, ``unfaithful`` their count, ``lost`` how many
    replicates lost each of cycles, period and stick fraction, ``replicates`` the checks,
    ``record`` the record's ``(whole cycles, period, stick fraction)`` per window."""
    n = len(checks)
    bad = sum(not c["faithful"] for c in checks)
    lost = {k: sum(k in c["lost"] for c in checks) for k in ("cycles", "period", "stick_fraction")}
    valid = bad <= MAX_UNFAITHFUL * n
    reason = None
    if not valid:
        what = ", ".join(f"{v} {label}" for v, label in zip(lost.values(), (
            "lost cycles", f"period off by more than {100 * PERIOD_TOL:g} %",
            f"stick fraction off by more than {STICK_TOL:g}")) if v)
        reason = (f"bootstrap not valid on this record: {bad} of {n} replicates do not stick-slip like it "
                  f"({what}; {_cause(prob, errors)}); quote the spread over several windows")
    return {"valid": bool(valid), "reason": reason, "faithful": [c["faithful"] for c in checks],
            "unfaithful": int(bad), "lost": lost, "replicates": checks, "record": record}


def _cause(prob, errors) -> str:
    """The likely cause of unfaithful replicates, for :func:`_validity`'s line."""
    speed = [e["bit_speed"] for e in errors if "bit_speed" in e]
    if speed:
        rms = float(np.sqrt(np.mean(np.concatenate(speed) ** 2)))
        tol = max(mc.tolerance for mc in prob.cycles)
        return (f"the resampled model error, {rms:.2g} rad/s RMS on the bit speed, exceeds the stick tolerance "
                f"{tol:.2g} rad/s")
    if any(errors):
        return "the resampled model error exceeds the stick tolerance"
    return "the record's noise, resimulated, changes its stick phases"


def _replicate_records(prob, x, runs, rng, errors):
    """A replicate of every window (:func:`_replicate`): ``[(record, MeasuredCycles)]``."""
    return [_replicate(prob, x, w, runs[w], rng, errors[w]) for w in range(len(prob.cycles))]


def _problem_on(prob, made):
    """The fit's problem on the replicate records ``made``, set up as :func:`~.oefit._setup` did."""
    import copy

    from .compare import _point_changes
    from .metrics import measured_metrics

    p = copy.copy(prob)
    p.cycles = [mc for _syn, mc in made]
    p.tolerances = [mc.tolerance for mc in p.cycles]
    p.weights = [dict.fromkeys(mc.signals, 1.0) for mc in p.cycles]
    if prob.use_wob:  # the operating point: the replicate's own mean brake force
        p.base = [cfg.replace(_point_changes(cfg, "bit.wob", mc.wob, True)) for cfg, mc in zip(prob.base, p.cycles)]
        if prob.factors is not None:
            p.factors = [mc.wob / p.cycles[0].wob for mc in p.cycles]
    if prob.features:
        p.targets = [measured_metrics(syn, mc.window, stick_tolerance=mc.tolerance, cutoff=prob.cutoff, **prob.opts)
                     for syn, mc in made]
    p.sizes = [sum(v.size for s in mc.signals for v in mc.values[s]) + mc.n_cycles + len(prob.features)
               for mc in p.cycles]
    return p


def _replicate(prob, x, w, ds, rng, errors):
    """Window ``w`` resimulated with parameters ``x`` and measured again (see :func:`bootstrap`):
    the synthetic record and its :class:`~.cycles.MeasuredCycles`."""
    from ..simulate import simulate
    from .synthetic import synthesize

    mc = prob.cycles[w]
    t0, t1 = mc.window
    t = np.asarray(ds["time"].values, float)
    dt = float(np.median(np.diff(t)))
    cfg = prob.base[w].replace({**prob.changes(x, w), "simulation.duration": prob.settle + (t1 - t0) + 2 * dt,
                                "simulation.output_step": dt / PHASES})
    drive, start = None, t0 - prob.settle
    if prob.drives:  # the measured force drives the replicate too, on the fit's aligned clock
        from .drive import record_drive

        start = prob.offsets[w]
        drive = record_drive(prob.drives[w], start, cfg.get("simulation.duration"))
    sim = simulate(cfg, normal_force=drive).isel(time=slice(int(rng.integers(PHASES)), None, PHASES))  # sub-sample phase
    sim = sim.assign_coords(time=start + dt * np.arange(sim.sizes["time"]))
    noise, extra = _record_noise(ds, mc.window)
    cpr = next((ds[a].attrs.get("counts_per_rev") for a in ANGLE_CHANNELS if a in ds), None)
    if cpr:  # the encoders' zero is arbitrary
        q = 2 * math.pi / float(cpr)
        sim = sim.assign({a: sim[a] + rng.uniform(0.0, q) for a in ANGLE_CHANNELS if a in sim})
    syn = synthesize(sim, sample_rate=1.0 / dt, counts_per_rev=int(cpr) if cpr else None,
                     wob=mc.wob if math.isfinite(mc.wob) and drive is None else None, seed=int(rng.integers(2**31)), **noise)
    syn = syn.assign({k: syn[k] + rng.normal(0.0, s, syn.sizes["time"]) for k, s in extra.items() if k in syn})
    syn = _add_model_error(syn, mc.window, errors, rng)
    syn = _invalid_as_in(syn, ds)
    from .cycles import measured_cycles

    return syn, measured_cycles(syn, mc.window, mc.signals, stick_tolerance=prob.stick_tolerance, cutoff=prob.cutoff,
                                **prob.opts)


def _record_noise(ds, window):
    """Noise σ of the record's channels in the window: synthesize's arguments, and other channels
    (the motor current) to add separately."""
    from .cycles import noise_sigma
    from .metrics import _valid_values, _window_mask

    sel = _window_mask(np.asarray(ds["time"].values, float), window)
    names = ("bit_speed", "bit_torque", "wob", "current")
    sig = {name: float(noise_sigma(_valid_values(ds, name)[sel])) for name in names if name in ds}
    sig = {k: v if math.isfinite(v) else 0.0 for k, v in sig.items()}
    noise = {"speed_noise": sig.get("bit_speed", 0.0), "torque_noise": sig.get("bit_torque", 0.0),
             "wob_noise": sig.get("wob", 0.0)}
    return noise, {k: v for k, v in sig.items() if k == "current" and v > 0}


def _invalid_as_in(syn, ds):
    """The record's invalid samples (NaN or flagged) made invalid in the replicate too."""
    from .metrics import _valid_values

    t = np.asarray(ds["time"].values, float)
    dt = float(np.median(np.diff(t)))
    idx = np.rint((np.asarray(syn["time"].values, float) - t[0]) / dt).astype(int)
    inside = (idx >= 0) & (idx < t.size)
    out = {}
    for name in syn.data_vars:
        if name in ds and np.issubdtype(syn[name].dtype, np.floating):
            bad = np.zeros(idx.size, bool)
            bad[inside] = ~np.isfinite(_valid_values(ds, name)[idx[inside]])
            if bad.any():
                out[name] = syn[name].where(~bad)
    return syn.assign(out) if out else syn


def _model_errors(prob, x):
    """Per window: the fit's residual (SI, in time order over the whole cycles) of each signal the
    model could not follow (weight < 1 after the reweighting: model error, not sensor noise)."""
    from .cycles import cycle_residuals, residual_layout

    out = []
    for w, mc in enumerate(prob.cycles):
        lacking = [s for s in mc.signals if prob.weights[w].get(s, 1.0) < 1.0]
        if not lacking:
            out.append({})
            continue
        sim, breaks = prob.simulate(x, w)
        r, lab = cycle_residuals(sim, breaks, mc), residual_layout(mc)
        out.append({s: r[lab == mc.signals.index(s)] * mc.sigma[s] for s in lacking})
    return out


def _add_model_error(syn, window, errors, rng):
    """Add to each signal in ``errors`` a moving-block bootstrap of its residual over the window:
    blocks of 4 correlation times, so the misfit keeps its autocorrelation."""
    from .cycles import correlation_time
    from .metrics import _window_mask

    if not errors:
        return syn
    sel = _window_mask(np.asarray(syn["time"].values, float), window)
    out = {}
    for name, e in errors.items():
        if name not in syn or e.size < 4:
            continue
        block = int(min(max(1, math.ceil(4 * correlation_time(e))), e.size // 2))
        starts = rng.integers(0, e.size - block + 1, size=-(-int(sel.sum()) // block))
        series = np.concatenate([e[a:a + block] for a in starts])[: int(sel.sum())]
        v = np.array(syn[name].values, float)
        v[sel] += series
        out[name] = (syn[name].dims, v, syn[name].attrs)
    return syn.assign(out)
