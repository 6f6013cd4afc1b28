"""Output-error identification on the raw channels, one or several windows jointly.

:func:`identify_output` fits the chosen config keys — friction and structure together — so that
what the model's sensors would read matches what the rig's sensors did read, over every whole
cycle of every window:

* the **signals** are those of the record as read (:func:`~.cycles.default_signals`: encoder
  angles where there are encoders, compared as increments, so the counts are never
  differentiated; else the speeds; the bit torque; the motor current);
* each measured cycle is compared with the model **re-synchronised at its breakaway**
  (:func:`~.cycles.cycle_residuals`), so phase is not lost over many cycles; cycles cut by invalid
  samples are left out (never interpolated through);
* each signal is weighted by its **noise as estimated from the data**
  (:func:`~.cycles.noise_sigma`); when the model cannot follow a signal to its noise (reduced χ² of
  that signal above 4 — model error, as on a real rig) its σ is raised to the RMS misfit and the
  fit repeated once: the maximum-likelihood weights with one unknown variance per signal;
* brake friction is a **coefficient × the measured normal force**: the model's ``bit.wob`` is each
  window's mean measured WOB (the Pavone law ``WOB·R·(μc + (μs − μc) e^{−γ|Ω|})`` then predicts
  another brake force; with a Coulomb or table law the fitted torques are those at the first
  window's force and are scaled ∝ WOB in the others). With ``normal_force="series"`` the measured
  force drives the model instead, sample by sample (:mod:`.drive`);
* all keys are fitted jointly by :func:`scipy.optimize.least_squares` in log of each value.
  ``local`` keys (e.g. ``motor.voltage``) get one value per window — the operating point —, the
  others are shared (the structure).

Uncertainty: the quick estimate ``cov = s² (JᵀJ)⁻¹`` (``s² = max(1, χ²/dof)``); correlations;
95 % intervals ``value · exp(±1.96 σ_log)``; a key is **identifiable** when its 95 % interval is
finite and within a factor 1.5 of the value (σ_log < 0.2), when halving or doubling it alone raises
χ² by more than the 95 % χ²₁ quantile (a profile check that finite-difference noise cannot fool)
and when it is not at the search bound (a factor 20 from its start) — a key that changes nothing
fails and gets an unbounded interval. :func:`bootstrap` gives parametric-bootstrap
intervals: the whole fit repeated on records resimulated from the fitted model through the
measurement chain (random encoder zero and sub-sample phase, the record's noise and invalid
stretches, model error by a moving-block bootstrap of the residual); their spread is the fit's
sampling spread measured by Monte Carlo, where the Jacobian σ is 4–9 times too wide for keys the
noise-free current pins down (docs/experiments.md).
"""

from __future__ import annotations

import math
import time as _time
from dataclasses import dataclass, field

import numpy as np

from ..config import Config, load_config
from ..errors import ConfigError, DataError, StickSlipError
from .cycles import check_signals, cycle_residuals, measured_cycles, simulated_breakaways
from .identify import _as_si, _check_effect, _check_fit_keys
from .metrics import MIN_SLIP, MIN_STICK, _check_window, data_quality
from .fitting import PENALTY, Z95, central_jacobian, profile_effect, sandwich_covariance
from .uncertainty import bootstrap

__all__ = ["OutputFit", "identify_output", "bootstrap", "signal_rms", "IDENTIFIABLE_SIGMA"]

IDENTIFIABLE_SIGMA = 0.2  # largest σ of log(value) of an identifiable key
REWEIGHT_CHI2 = 4.0
REWEIGHT_PASSES = 3
#: fitted log-parameters stay within ±BOUND of the start (a factor 20)
BOUND = math.log(20.0)
DIFF_STEP = 0.01
TORQUE_KEYS = ("friction.static_torque", "friction.dynamic_torque", "friction.torques")
#: the model's outputs are recorded from this long before ``settle`` on, s
RECORD_MARGIN = 0.5


@dataclass
class OutputFit:
    """Result of :func:`identify_output` (values SI; ``local`` values per window)."""

    config: Config
    fitted: dict
    uncertainty: dict
    interval: dict
    identifiable: dict
    correlation: np.ndarray
    keys: tuple
    local: dict
    windows: list
    cycles: list = field(repr=False)
    configs: list = field(repr=False)
    simulations: list = field(repr=False)
    sim_breaks: list = field(repr=False)
    signal_rms: list
    sigma: list
    chi2_reduced: float
    success: bool
    message: str
    nfev: int
    seconds: float
    quality: list = field(repr=False)
    settle: float = 3.0
    bootstrap: dict = field(default_factory=dict)
    measured: list = field(default_factory=list, repr=False)
    _problem: object = field(default=None, repr=False)
    normal_force: str = "mean"

    def __str__(self):
        return self.summary()

    def summary(self) -> str:
        from .metrics import describe_quality

        lines = []
        for (t0, t1), mc, q in zip(self.windows, self.cycles, self.quality):
            wob = f", mean brake force {mc.wob:.4g} N" if math.isfinite(mc.wob) else ""
            wob += " (driving the model as measured)" if self.normal_force == "series" else ""
            lines.append(f"window {t0:g}–{t1:g} s: {mc.n_cycles} whole cycles ({mc.n_skipped} left out){wob}")
            lines += [f"  data: {x}" for x in describe_quality(q)]
        width = max(len(k) for k in self.fitted)
        for k in self.keys:
            lo, hi = self.interval[k]
            verdict = "identifiable" if self.identifiable[k] else "NOT identifiable"
            v = self.fitted[k]
            lines.append(f"{k:<{width}}  {v:.5g} ± {self.uncertainty[k]:.2g}  95 % [{lo:.4g}, {hi:.4g}]  {verdict}")
        for k, vals in self.local.items():
            lines.append(f"{k:<{width}}  per window: {', '.join(f'{v:.5g}' for v in vals)}")
        if self.bootstrap:
            lines += self._bootstrap_lines(width)
        for (t0, t1), rms in zip(self.windows, self.signal_rms):
            lines.append(f"rms misfit {t0:g}–{t1:g} s: " + ", ".join(f"{k} {v:.3g}" for k, v in rms.items()))
        lines.append(f"chi2/dof {self.chi2_reduced:.3g}, {self.nfev} model runs, {self.seconds:.1f} s"
                     + ("" if self.success else f" (not converged: {self.message})"))
        return "\n".join(lines)

    def _bootstrap_lines(self, width) -> list:
        """The bootstrap's intervals, or the one line saying why it is not valid on this record
        (its replicates do not stick-slip like the record: :func:`~.uncertainty.bootstrap`)."""
        b = self.bootstrap
        if not b.get("valid", True):
            return [b["reason"]]
        lines = [f"bootstrap ({b['n']} refits) 95 % intervals:"]
        for k in self.keys:
            lo, hi = b["interval"][k]
            lines.append(f"  {k:<{width}}  [{lo:.6g}, {hi:.6g}]")
        if b.get("unfaithful"):
            lines.append(f"  ({b['unfaithful']} of {len(b['faithful'])} replicates did not stick-slip like the record)")
        return lines


# ---------------------------------------------------------------------------------------------
# problem set-up


@dataclass
class _Problem:
    base: list  # per window: the config at its operating point, simulation settings set
    shared: list
    local: list
    p0: dict  # per key: starting value (local: per window)
    cycles: list
    tolerances: list
    settle: float
    opts: dict
    weights: list = None
    sizes: list = None
    factors: list = None  # per window: WOB / reference WOB, applied to fitted friction torques
    features: tuple = ()
    targets: list = None
    feature_weight: float = 1.0
    diff_step: float = 0.01
    #: how the fit was made, for refits (:func:`~.uncertainty.bootstrap`): the bit.wob is each
    #: window's measured mean; the stick tolerance and cut-off as given; least-squares settings
    use_wob: bool = False
    stick_tolerance: object = None
    cutoff: object = None
    max_nfev: int = 80
    reweight: bool = True
    #: per window: the measured run whose normal force drives the model (normal_force="series"), and
    #: the record time of the model's t = 0 (its clock, aligned on the breakaways at each run)
    drives: list = None
    offsets: list = None
    normal_force: str = "mean"

    @property
    def n_params(self):
        return len(self.shared) + len(self.local) * len(self.cycles)

    def changes(self, x, w):
        out = {k: self.p0[k] * math.exp(float(x[i])) for i, k in enumerate(self.shared)}
        off = len(self.shared) + w * len(self.local)
        out.update({k: self.p0[k][w] * math.exp(float(x[off + j])) for j, k in enumerate(self.local)})
        out = _assemble(out)
        if self.factors is not None and self.factors[w] != 1.0:
            f = self.factors[w]
            for k in TORQUE_KEYS:
                if k in out:
                    out[k] = tuple(v * f for v in out[k]) if isinstance(out[k], tuple) else out[k] * f
        return out

    def simulate(self, x, w):
        from ..simulate import simulate

        # the transient before the compared cycles is integrated, not recorded
        cfg = self.base[w].replace(self.changes(x, w))
        out_from = max(0.0, self.settle - RECORD_MARGIN)
        if self.drives:  # the measured force drives the run, its clock aligned on the breakaways
            sim, breaks, self.offsets[w] = self.driven_run(cfg, out_from, w)
        else:
            sim = simulate(cfg, output_from=out_from)
            breaks = simulated_breakaways(sim, self.settle, self.tolerances[w], **self.opts)
        if breaks.size < 2:
            raise DataError("model", "the model does not stick-slip")
        return sim, breaks

    def driven_run(self, cfg, out_from, w):
        from ..simulate import simulate
        from .drive import aligned_run

        mc = self.cycles[w]
        return aligned_run(lambda nf: simulate(cfg, output_from=out_from, normal_force=nf),
                           lambda sim: simulated_breakaways(sim, self.settle, self.tolerances[w], **self.opts),
                           self.drives[w], mc.window[0] - self.settle, cfg.get("simulation.duration"), mc.breaks,
                           cfg.get("simulation.output_step"))

    def residual(self, x):
        out = []
        for w, mc in enumerate(self.cycles):
            try:
                sim, breaks = self.simulate(x, w)
                r = cycle_residuals(sim, breaks, mc, self.weights[w])
                if self.features:
                    r = np.concatenate([r, self.feature_terms(sim, w)])
            except StickSlipError:
                r = np.full(self.sizes[w], PENALTY)
            out.append(r)
        return np.concatenate(out)

    def feature_terms(self, sim, w):
        """``(model − measured)/σ_f`` of the cycle features (σ_f: 1 % of the value, 0.01 for the
        stick fraction), the model measured alike over its cycles after the transient."""
        from .metrics import measured_metrics

        m = measured_metrics(sim, (self.settle, float(sim["time"].values[-1])), stick_tolerance=self.tolerances[w],
                             **self.opts)
        out = []
        for f in self.features:
            target = self.targets[w][f]
            sig = 0.01 if f == "stick_fraction" else 0.01 * abs(target)
            out.append((m[f] - target) / sig if math.isfinite(m[f]) else PENALTY)
        return np.asarray(out) * self.feature_weight

    def fit(self, max_nfev, diff_step, reweight):
        """Least squares from the start, then up to :data:`REWEIGHT_PASSES` restarts (fresh trust
        region) with the signal weights re-estimated at the current optimum."""
        x0 = np.zeros(self.n_params)
        if np.all(self.residual(x0) == PENALTY):
            raise DataError("model", "the starting model does not stick-slip in any window: start closer to the rig")
        res, nfev = self.solve(x0, max_nfev, diff_step)
        for _ in range(REWEIGHT_PASSES):
            changed = _reweight(self, res.x) if reweight else False
            res, n2 = self.solve(res.x, max_nfev, diff_step)
            nfev += n2
            if not changed:
                break
        return res, nfev

    def solve(self, x0, max_nfev, diff_step):
        """``least_squares`` (trf, bounded log-parameters) with a central-difference Jacobian of step
        ``diff_step``: the sampled residual is rough on finer scales (breakaways and transitions fall
        between samples), and a fine or one-sided step reads that roughness as slope."""
        from scipy.optimize import least_squares

        x0 = np.clip(x0, -BOUND + 1e-9, BOUND - 1e-9)
        res = least_squares(self.residual, x0, jac=lambda x: self.jacobian(x, diff_step), method="trf",
                            max_nfev=max_nfev, xtol=1e-6, ftol=1e-8, x_scale=1.0, bounds=(-BOUND, BOUND))
        return res, int(res.nfev) + int(res.njev) * 2 * x0.size

    def jacobian(self, x, step=None):
        """Central differences in log-parameter (step :data:`DIFF_STEP` unless given), for the fit
        and the covariance (see :meth:`solve`)."""
        return central_jacobian(self.residual, x, DIFF_STEP if step is None else step, BOUND)


def _windows_and_runs(ds, windows):
    if windows is None or (isinstance(windows, tuple) and len(windows) == 2 and not isinstance(windows[0], tuple)):
        windows = [windows]
    windows = list(windows)
    runs = list(ds) if isinstance(ds, (list, tuple)) else [ds] * len(windows)
    if len(runs) != len(windows):
        raise ConfigError("windows", f"{len(runs)} datasets for {len(windows)} windows")
    return runs, [_check_window(w, np.asarray(r["time"].values, float)) for r, w in zip(runs, windows)]


def _setup(runs, windows, base, shared, local, signals, settle, opts, stick_tolerance, cutoff, operating_point,
           normal_force="mean"):
    from .compare import _point_changes

    cycles, cfgs, tols, factors = [], [], [], []
    for ds, win in zip(runs, windows):
        sig = check_signals(ds, signals)
        cycles.append(measured_cycles(ds, win, sig, stick_tolerance=stick_tolerance, cutoff=cutoff, **opts))
    wobs = [mc.wob for mc in cycles]
    use_wob = operating_point and base.has("bit.wob") and "bit.wob" not in shared + local \
        and all(math.isfinite(v) and v > 0 for v in wobs)
    if use_wob:
        base = base.replace({"bit.wob": wobs[0]})  # the reference: friction torques are at this force
    for ds, mc in zip(runs, cycles):
        tols.append(mc.tolerance)
        dt = 1.0 / float(ds.attrs.get("sample_rate") or 1.0 / np.median(np.diff(ds["time"].values)))
        cfg = base.replace({"simulation.duration": settle + (mc.n_cycles + 2) * 1.3 * float(np.max(mc.periods)) + 0.3,
                            "simulation.output_step": dt})  # the measured step: taper, shifts in samples
        if use_wob:  # brake friction = coefficient x the window's normal force
            cfg = cfg.replace(_point_changes(base, "bit.wob", mc.wob, True))
        cfgs.append(cfg)
        factors.append(mc.wob / wobs[0] if use_wob else 1.0)
    p0, names = {}, []
    for k in shared + local:
        v = base.get(k)
        if isinstance(v, tuple) and k in shared and v and all(isinstance(e, float) and e > 0 for e in v):
            for i, e in enumerate(v):  # a list key (friction.torques): one parameter per element
                p0[f"{k}[{i}]"] = e
                names.append(f"{k}[{i}]")
            continue
        if v is None or not (isinstance(v, float) and v > 0):
            raise ConfigError(k, f"needs a positive number (or, shared, a list of them) as starting value, got {v!r}")
        _check_effect(base, k, v)
        p0[k] = v if k in shared else [v] * len(windows)
        if k in shared:
            names.append(k)
    prob = _Problem(cfgs, names, local, p0, cycles, tols, settle, opts, use_wob=use_wob,
                    stick_tolerance=stick_tolerance, cutoff=cutoff, normal_force=normal_force)
    if normal_force == "series":
        prob.drives = _drives(runs, windows, cfgs, settle, use_wob)
        prob.offsets = [win[0] - settle for win in windows]
    if base.get("friction.law") in ("coulomb", "table"):
        prob.factors = factors
    return prob, base


def _drives(runs, windows, cfgs, settle, use_wob):
    """Per window: the measured run whose force drives the model (checked over the model's run:
    :func:`~.drive.window_drive` refuses long gaps)."""
    from .drive import window_drive

    if not use_wob:
        raise ConfigError("normal_force", "'series' needs a wob channel in every window and bit.wob in the model, "
                                          "not among the fitted keys")
    for ds, win, cfg in zip(runs, windows, cfgs):
        window_drive(ds, win, settle, cfg.get("simulation.duration"))
    return list(runs)


def _assemble(values: dict) -> dict:
    """``{"key[i]": v}`` entries gathered into ``{"key": (v0, v1, ...)}``; others unchanged."""
    out, lists = {}, {}
    for k, v in values.items():
        if k.endswith("]") and "[" in k:
            name, _, idx = k[:-1].partition("[")
            lists.setdefault(name, {})[int(idx)] = v
        else:
            out[k] = v
    out.update({k: tuple(d[i] for i in sorted(d)) for k, d in lists.items()})
    return out


# ---------------------------------------------------------------------------------------------
# fit


def identify_output(ds, config, fit, *, windows=None, local=(), signals=None, settle=8.0, start=None,
                    stick_tolerance=None, cutoff=None, min_stick=MIN_STICK, min_slip=MIN_SLIP, max_nfev=80,
                    diff_step=DIFF_STEP, reweight=True, operating_point=True, curve_start=True,
                    feature_start=True, features=(), feature_weight=1.0, normal_force="mean") -> OutputFit:
    """Output-error fit of config keys on the raw channels of one or several windows.

    Parameters
    ----------
    ds : xarray.Dataset or list of them
        The measured run(s) (:func:`stickslip.read_measurement`); a list gives one run per window.
    config : Config, dict or path
        The model to start from (a Pavone law makes the friction follow each window's brake force).
    fit : sequence of str or str
        Keys shared by all windows (structure, friction coefficients).
    windows : (t0, t1) or list of (t0, t1)
        s; default the whole record.
    local : sequence of str
        Keys with one value per window (operating point, e.g. ``motor.voltage``).
    signals : sequence of str, optional
        Channels to compare (default :func:`~.cycles.default_signals`).
    settle : float
        Simulated transient before the first compared breakaway, s.
    start : dict, optional
        Starting values (SI or unit strings).
    reweight : bool
        Raise a signal's σ to its RMS misfit when the model cannot follow it (see module doc).
    curve_start : bool
        Start the friction keys not given in ``start`` from the first window's torque–speed curve
        (:func:`~.identify.identify`'s friction stage, at the window's mean brake force).
    features : sequence of str
        Cycle features (:data:`~.identify.FEATURES`, e.g. period, bit_speed_max, stick_fraction)
        added to the residual, ``feature_weight × (model − measured)/σ_f`` per window (σ_f 1 % of
        the value, 0.01 for the stick fraction): for a model that cannot follow every sample (a
        real rig), they keep the fit on the cycle's shape descriptors.
    feature_start : bool
        Start the other shared keys from a fit of the first window's cycle features (period,
        peak, mean speed, stick fraction: :func:`~.identify.identify`), which brings the model's
        cycle close enough for the output-error fit not to lose its phase.
    normal_force : {"mean", "series"}
        The brake force the model runs at: each window's mean (``bit.wob``), or the measured
        force itself driving it, sample by sample, from ``settle`` s before the window
        (:mod:`.drive`; the curve start then uses the torque normalised to the mean force).
    """
    from .drive import check_force

    normal_force = check_force(normal_force)
    t_start = _time.perf_counter()
    base, shared, local = _keys(config, fit, local, start)
    runs, windows = _windows_and_runs(ds, windows)
    opts = {"min_stick": min_stick, "min_slip": min_slip}
    if curve_start:
        base = _curve_start(base, shared, set(start or ()), runs[0], windows[0], stick_tolerance, cutoff, opts,
                            normal_force)
    if feature_start:
        base = _feature_start(base, shared + list(local), runs[0], windows[0], stick_tolerance, cutoff, opts,
                              normal_force)
    prob, base = _setup(runs, windows, base, shared, local, signals, float(settle), opts, stick_tolerance, cutoff,
                        operating_point, normal_force)
    prob.weights = [dict.fromkeys(mc.signals, 1.0) for mc in prob.cycles]
    if features:
        _set_features(prob, features, feature_weight, runs, windows, cutoff, opts)
    prob.sizes = [sum(v.size for s in mc.signals for v in mc.values[s]) + mc.n_cycles + len(prob.features)
                  for mc in prob.cycles]
    prob.diff_step, prob.max_nfev, prob.reweight = diff_step, int(max_nfev), bool(reweight)
    res, nfev = prob.fit(max_nfev, diff_step, reweight)
    out = _result(prob, res, windows, runs, base, nfev, _time.perf_counter() - t_start, opts, stick_tolerance,
                  cutoff)
    out._problem = (prob, diff_step)
    out.measured = list(runs)
    out.normal_force = normal_force
    return out


def _keys(config, fit, local, start):
    base = load_config(config)
    shared = _check_fit_keys(base, fit)
    local = [] if not local else _check_fit_keys(base, local)
    for k in local:
        if k in shared:
            raise ConfigError("local", f"{k} is both shared and local")
    if start:
        for k in start:
            if k not in shared + local:
                raise ConfigError("start", f"{k} is not among the fitted keys")
        base = base.replace({k: _as_si(k, v, base) for k, v in start.items()})
    return base, shared, local


def _set_features(prob, features, weight, runs, windows, cutoff, opts):
    from .identify import FEATURES
    from .metrics import measured_metrics

    for f in features:
        if f not in FEATURES:
            raise ConfigError("features", f"unknown feature {f!r}; choose from {', '.join(FEATURES)}")
    prob.features, prob.feature_weight = tuple(features), float(weight)
    prob.targets = [measured_metrics(r, win, stick_tolerance=mc.tolerance, cutoff=cutoff, **opts)
                    for r, win, mc in zip(runs, windows, prob.cycles)]


def _curve_start(base, shared, given, ds, window, stick_tolerance, cutoff, opts, normal_force="mean"):
    from .drive import at_mean_force
    from .identify import _friction_stage

    keys = [k for k in shared if k.startswith("friction.") and k not in given]
    if not keys or "bit_torque" not in ds:
        return base
    if normal_force == "series":  # the coefficient curve, at the window's mean force
        ds = at_mean_force(ds, window)
    cfg = base
    if "wob" in ds and base.has("bit.wob") and "bit.wob" not in shared:
        from .compare import _channel_mean

        wob, _ = _channel_mean(ds, "wob", window)
        if math.isfinite(wob) and wob > 0:
            cfg = base.replace({"bit.wob": wob})
    from .metrics import stick_tolerance as _tol

    tol = _tol(ds, window, cutoff=cutoff) if stick_tolerance is None else stick_tolerance
    try:
        vals, _sig, _curve = _friction_stage(cfg, keys, ds, window, {"stick_tolerance": tol, "cutoff": cutoff,
                                                                       **opts}, 20)
        return base.replace({k: v for k, v in vals.items() if _positive(v)})
    except StickSlipError:
        return base


def _feature_start(base, shared, ds, window, stick_tolerance, cutoff, opts, normal_force="mean"):
    from .identify import identify

    keys = [k for k in shared if not k.startswith("friction.")]
    if not keys:
        return base
    n = len(keys)
    feats = ("period", "bit_speed_max", "bit_speed_mean", "stick_fraction", "bit_speed_min")[:max(2, min(n, 5))]
    try:
        r = identify(ds, base, keys, window=window, features=feats, stick_tolerance=stick_tolerance, cutoff=cutoff,
                     max_nfev=30, normal_force=normal_force, **opts)
    except StickSlipError:
        return base
    sd = {k: r.uncertainty[k] / r.fitted[k] for k in keys}
    # keys the features do not pin down (σ > 50 %) keep their starting value
    return base.replace({k: r.fitted[k] for k in keys if math.isfinite(sd[k]) and sd[k] < 0.5})


def _positive(v) -> bool:
    if isinstance(v, tuple):
        return bool(v) and all(isinstance(e, float) and e > 0 for e in v)
    return isinstance(v, float) and v > 0


def signal_rms(sim, breaks, mc, weights=None) -> dict:
    """Per signal: RMS difference model − measurement over the window's whole cycles (SI), with
    the cycles re-synchronised as in the fit."""
    from .cycles import residual_layout

    w = weights or dict.fromkeys(mc.signals, 1.0)
    r = cycle_residuals(sim, breaks, mc, w)
    lab = residual_layout(mc)
    return {s: float(np.sqrt(np.mean(r[lab == j] ** 2))) * mc.sigma[s] / w[s] for j, s in enumerate(mc.signals)}


def _signal_chi2(prob, x):
    """Per window, per signal: mean squared residual at the signal's noise σ (weights 1)."""
    out = []
    for w, mc in enumerate(prob.cycles):
        try:
            sim, breaks = prob.simulate(x, w)
        except StickSlipError:
            out.append({})
            continue
        out.append({s: (v / mc.sigma[s]) ** 2 for s, v in signal_rms(sim, breaks, mc, prob.weights[w]).items()})
    return out


def _reweight(prob, x) -> bool:
    """Weights from scratch at ``x``: 1, or ``1/√χ²`` for a signal whose χ² per sample (at its
    noise σ) exceeds :data:`REWEIGHT_CHI2`. True when a weight moved by more than 20 %."""
    old = [dict(w) for w in prob.weights]
    prob.weights = [dict.fromkeys(w, 1.0) for w in old]
    changed = False
    for w, chi in enumerate(_signal_chi2(prob, x)):
        for s, c in chi.items():
            new = 1.0 / math.sqrt(c) if math.isfinite(c) and c > REWEIGHT_CHI2 else 1.0
            prob.weights[w][s] = new
            changed |= abs(new / old[w][s] - 1.0) > 0.2
    return changed


def _groups(prob):
    """The residual's contiguous stretches of one signal in one cycle, grouped per signal and window
    (the correlated series of the covariance, :func:`~.fitting.sandwich_covariance`): a list of index-array lists.
    The period and feature terms are one group each of single-entry stretches (independent)."""
    from .cycles import residual_layout

    groups, off = [], 0
    for mc in prob.cycles:
        lab = residual_layout(mc)
        edges = np.flatnonzero(np.diff(lab) != 0) + 1
        runs = np.split(np.arange(lab.size), edges)
        for j in range(len(mc.signals)):
            groups.append([off + s for s in runs if lab[s[0]] == j])
        groups.append([np.array([off + i]) for i in np.flatnonzero(lab < 0)])
        off += lab.size
        groups.append([np.array([off + i]) for i in range(len(prob.features))])
        off += len(prob.features)
    return [g for g in groups if g]


def _result(prob, res, windows, runs, base, nfev, seconds, opts, stick_tolerance, cutoff):
    x = res.x
    chi2 = float(np.sum(res.fun**2))
    m, n = res.fun.size, x.size
    J = prob.jacobian(x, prob.diff_step)
    sd, corr, s2 = sandwich_covariance(J, res.fun, _groups(prob))
    seen = profile_effect(prob.residual, x, s2)
    at_bound = np.abs(x) >= BOUND - 1e-6
    fitted, unc, interval, ident = {}, {}, {}, {}
    for i, k in enumerate(prob.shared):
        v = prob.p0[k] * math.exp(x[i])
        fitted[k], unc[k] = v, v * sd[i] if math.isfinite(sd[i]) else math.inf
        interval[k] = (v * math.exp(-Z95 * sd[i]), v * math.exp(Z95 * sd[i])) if math.isfinite(sd[i]) \
            else (0.0, math.inf)
        ident[k] = bool(math.isfinite(sd[i]) and sd[i] < IDENTIFIABLE_SIGMA and seen[i] and not at_bound[i])
        if not ident[k] and not (seen[i] and not at_bound[i]):
            interval[k] = (0.0, math.inf)  # the data do not bound it
    local = {k: [prob.changes(x, w)[k] for w in range(len(windows))] for k in prob.local}
    cfgs = [prob.base[w].replace(prob.changes(x, w)) for w in range(len(windows))]
    sims, brks = zip(*[prob.simulate(x, w) for w in range(len(windows))])
    rms = [signal_rms(sims[w], brks[w], mc, prob.weights[w]) for w, mc in enumerate(prob.cycles)]
    final = base.replace({**_assemble(fitted), **{k: v[0] for k, v in local.items()},
                          **({"bit.wob": cfgs[0].get("bit.wob")} if base.has("bit.wob") else {})})
    quality = [data_quality(r, w, stick_tolerance=mc.tolerance, cutoff=cutoff, **opts)
               for r, w, mc in zip(runs, windows, prob.cycles)]
    sigma = [{s: mc.sigma[s] / prob.weights[w][s] for s in mc.signals} for w, mc in enumerate(prob.cycles)]
    return OutputFit(final, fitted, unc, interval, ident, corr[: len(prob.shared), : len(prob.shared)],
                     tuple(prob.shared), local, list(windows), prob.cycles, cfgs, list(sims), list(brks), rms,
                     sigma, chi2 / max(m - n, 1), bool(res.success), str(res.message), nfev, seconds, quality,
                     prob.settle)
