"""Identification: fit model parameters to a measured stick-slip run.

:func:`identify` fits the keys it is given in two stages.

1. **Friction keys** come from the measured torque–speed curve of the window
   (:func:`~.metrics.friction_curve`), never from the cycle:

   * ``coulomb``: ``friction.static_torque`` = the median breakaway torque (the largest torque
     of each stick phase); ``friction.dynamic_torque`` = the dissipation-equivalent slip torque
     ``Σ T|Ω| / Σ |Ω|`` over the slip samples (the constant torque that dissipates the measured
     friction power; it equals the sliding torque when that is constant);
   * ``pavone``: ``friction.static_coefficient`` = breakaway torque / (WOB·R);
     ``friction.dynamic_coefficient`` and ``friction.decay`` by a least-squares fit of
     ``WOB·R·(μc + (μs − μc) exp(−γ|Ω|))`` to the binned slip curve (WOB, R: the config's
     ``bit.wob``, ``bit.radius``);
   * ``table``: ``friction.torques`` = the binned slip curve at the config's ``friction.speeds``;
     ``friction.static_torque`` as for Coulomb.

   Their 1-σ uncertainties are the standard errors over the window's cycles (stick phases).

2. **The other keys** (stiffness, inertias, damping, motor constants…) by nonlinear least squares
   (:func:`scipy.optimize.least_squares`, in ``log`` of each parameter, so they stay positive) on
   cycle features. Each evaluation simulates the model for ``settle + span`` seconds from rest
   (``span`` = the window length) at the measured sample rate and passes the simulated bit speed
   through the very same :func:`~.metrics.measured_metrics` (same stick tolerance, cutoff and
   debouncing) over ``[settle, settle + span]``. The residual vector is

       ``r_f = (sim_f − meas_f) / σ_f``  for each feature f (default: period, peak, mean bit
       speed, stick fraction),

   with ``σ_f² = SE_f² + floor_f²``: SE the standard error of the feature over the measured
   cycles, the floor 1 % of the measured value (0.01 for the stick fraction, 1 % of the peak for
   the minimum) — the precision asked of the model. With ``waveform=True`` the mean measured
   cycle (bit speed over the normalised cycle, phase 0 at breakaway, 100 points) is compared
   with the simulated one point by point, each point weighted by ``1/(σ √N)`` so the whole
   waveform counts as one feature. The 1-σ uncertainties are ``cov = s² (JᵀJ)⁻¹`` (J the
   Jacobian of r at the optimum) with ``s² = max(1, χ²/(m − n))`` (m features, n keys; ``s² = 1``
   when m ≤ n): the parameter spread compatible with the measured cycle-to-cycle scatter,
   inflated by the misfit when the model cannot follow the data.

The fitted config is the given one with each fitted key replaced by its SI value
(:meth:`stickslip.Config.replace`); its ``[simulation]`` settings are kept, so
``stickslip simulate FITTED.toml`` runs it as it is.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass, field

import numpy as np

from ..config import SCHEMA, Config, _check_key, load_config
from ..errors import ConfigError, DataError, StickSlipError, suggest
from ..units import DIMENSIONS
from .fitting import PENALTY, forward_jacobian, white_covariance
from .metrics import (
    MIN_SLIP,
    MIN_STICK,
    _breakaways,
    _check_window,
    cycle_features,
    data_quality,
    friction_curve,
    measured_metrics,
    prepare,
)

__all__ = ["DEFAULT_FEATURES", "FEATURES", "FRICTION_KEYS", "Identification", "identify"]

#: features usable in the residual
FEATURES = ("period", "bit_speed_max", "bit_speed_min", "bit_speed_mean", "stick_fraction", "severity")
DEFAULT_FEATURES = ("period", "bit_speed_max", "bit_speed_mean", "stick_fraction")
#: friction keys fitted from the torque-speed curve, per law
FRICTION_KEYS = {
    "coulomb": ("friction.static_torque", "friction.dynamic_torque"),
    "pavone": ("friction.static_coefficient", "friction.dynamic_coefficient", "friction.decay"),
    "table": ("friction.static_torque", "friction.torques"),
}
FLOOR = 0.01  # relative precision asked of the model (1 %)
PHASE_POINTS = 100


@dataclass
class Identification:
    """Result of :func:`identify`.

    Attributes
    ----------
    config : Config
        The fitted model config (each fitted key at its fitted SI value).
    fitted, uncertainty, initial : dict
        Per fitted key: value, 1-σ uncertainty and starting value (SI; tuples for
        ``friction.torques``).
    method : dict
        Per key: ``"torque-speed curve"`` or ``"cycle features"``.
    units : dict
        Per key: the SI unit string.
    measured, simulated : dict
        :func:`measured_metrics` of the window and of the fitted simulation (same definitions).
    features : tuple of str
        Features in the residual.
    residuals : dict
        Per feature: the normalised residual ``(sim − meas)/σ``.
    relative_errors : dict
        Per feature: ``(sim − meas)/|meas|`` (for the stick fraction: ``sim − meas``).
    sigma : dict
        Per feature: the σ used to normalise it.
    residual_norm : float
        ``‖r‖`` at the optimum (in σ units).
    chi2_reduced : float
        ``‖r‖² / (m − n)`` (NaN when m ≤ n).
    waveform_rms : float
        RMS difference of the mean measured and simulated cycles, rad/s.
    simulation : xarray.Dataset
        The fitted model's run used for the comparison (starts from rest).
    sim_window : tuple
        The window of ``simulation`` compared with the measurement, s.
    window : tuple
        The measured window, s.
    stick_tolerance : float
        rad/s.
    cutoff : float or None
        Hz.
    measured_cycle, simulated_cycle : dict
        :func:`~.metrics.cycle_features` of both (per-cycle values and the mean waveform).
    curve : xarray.Dataset
        The measured torque–speed curve (:func:`~.metrics.friction_curve`).
    success : bool
    message : str
    nfev : int
        Number of simulations in the least-squares stage.
    correlation : numpy.ndarray or None
        Correlation matrix of the cycle-feature keys (order of ``structural_keys``).
    structural_keys : tuple of str
    operating : dict
        Operating conditions taken from the measurement (``bit.wob`` = the window's mean WOB).
    measured_dataset : xarray.Dataset
        The measured run (for plots).
    quality : dict
        :func:`~.metrics.data_quality` of the window: invalid samples and stretches per channel,
        cycles and whole cycles (the fit uses whole cycles only).
    """

    config: Config
    fitted: dict
    uncertainty: dict
    initial: dict
    method: dict
    units: dict
    measured: dict
    simulated: dict
    features: tuple
    residuals: dict
    relative_errors: dict
    sigma: dict
    residual_norm: float
    chi2_reduced: float
    waveform_rms: float
    simulation: object = field(repr=False)
    sim_window: tuple
    window: tuple
    stick_tolerance: float
    cutoff: float | None
    measured_cycle: dict = field(repr=False)
    simulated_cycle: dict = field(repr=False)
    curve: object = field(repr=False)
    success: bool = True
    message: str = ""
    nfev: int = 0
    correlation: np.ndarray | None = None
    structural_keys: tuple = field(default_factory=tuple)
    operating: dict = field(default_factory=dict)
    measured_dataset: object = field(default=None, repr=False)
    quality: dict = field(default_factory=dict, repr=False)

    def __str__(self) -> str:
        return self.summary()

    def summary(self) -> str:
        """Readable lines: each key with value ± σ, the residual, measured vs simulated features."""
        from .metrics import describe_quality

        lines = [f"data: {line}" for line in (describe_quality(self.quality) if self.quality else [])]
        width = max(len(k) for k in self.fitted)
        for key, value in self.operating.items():
            lines.append(f"{key:<{width}}  {value:.5g} N  (operating point: the window's measured mean WOB)")
        for key, value in self.fitted.items():
            sig = self.uncertainty[key]
            unit = self.units[key]
            if isinstance(value, tuple):
                vals = ", ".join(f"{v:.4g} ± {s:.2g}" for v, s in zip(value, sig))
                lines.append(f"{key:<{width}}  [{vals}] {unit}  ({self.method[key]})")
            else:
                rel = f" ({100 * sig / abs(value):.2g} %)" if value and math.isfinite(sig) else ""
                lines.append(f"{key:<{width}}  {value:.5g} ± {sig:.2g} {unit}{rel}  [{self.method[key]}]")
        chi = f", chi2/dof {self.chi2_reduced:.3g}" if math.isfinite(self.chi2_reduced) else ""
        lines.append(f"residual norm   {self.residual_norm:.4g} (in units of the feature sigmas{chi})")
        from ..units import RPM_PER_RAD_S as rpm
        lines.append(f"{'feature':<16}{'measured':>12}{'fitted model':>14}{'error':>10}")
        for f in FEATURES:
            m, s = self.measured.get(f), self.simulated.get(f)
            scale, unit = (rpm, " rpm") if f.startswith("bit_speed") else (1.0, " s" if f == "period" else "")
            if m is None or not (isinstance(m, float) and isinstance(s, float)):
                continue
            if f == "stick_fraction":
                err = f"{100 * (s - m):+.1f} pt"
            elif f == "bit_speed_min":
                err = f"{(s - m) * rpm:+.3g} rpm"
            else:
                err = f"{100 * (s - m) / abs(m):+.1f} %" if m else "-"
            mark = " *" if f in self.features else ""
            lines.append(f"{f + mark:<16}{m * scale:>10.4g}{unit:<2}{s * scale:>12.4g}{unit:<2}{err:>10}")
        lines.append("(* = in the fit)")
        if math.isfinite(self.waveform_rms):
            lines.append(f"waveform rms    {self.waveform_rms * rpm:.3g} rpm")
        return "\n".join(lines)


# ---------------------------------------------------------------------------------------------
# key checks


def _check_fit_keys(cfg: Config, fit) -> list:
    if isinstance(fit, str):
        fit = [k.strip() for k in fit.split(",") if k.strip()]
    fit = list(fit or ())
    if not fit:
        raise ConfigError("fit", "give at least one config key to fit (e.g. string.stiffness,rotor.inertia)")
    seen = set()
    law = cfg.get("friction.law")
    for key in fit:
        if not isinstance(key, str) or "." not in key:
            allkeys = [f"{s}.{k}" for s in SCHEMA[cfg.model] for k in SCHEMA[cfg.model][s]]
            raise ConfigError("fit", f"expected config keys 'section.key', got {key!r}{suggest(str(key), allkeys)}")
        dim = _check_key(cfg.model, key)  # unknown key -> ConfigError with a suggestion
        if key in seen:
            raise ConfigError("fit", f"{key} is given twice")
        seen.add(key)
        if key.startswith("simulation."):
            raise ConfigError(key, "is a numerical setting, not a model parameter: it cannot be fitted")
        if key.startswith("friction."):
            allowed = FRICTION_KEYS.get(law, ())
            if key not in allowed:
                raise ConfigError(key, f"cannot be fitted with friction.law = '{law}' "
                                       f"(fittable friction keys: {', '.join(allowed)})")
            continue
        if dim == "choice" or dim.startswith("list:"):
            raise ConfigError(key, "is not a number: it cannot be fitted")
    return fit


def _check_effect(cfg: Config, key: str, value: float):
    """Refuse a key that does not enter the model (e.g. bit.radius with a Coulomb law)."""
    from ..system import pack

    base = np.concatenate(pack(cfg.params))
    try:
        other = np.concatenate(pack(cfg.replace({key: value * 1.1}).params))
    except StickSlipError:
        return
    if base.shape == other.shape and np.array_equal(base, other):
        raise ConfigError(key, f"changing it has no effect on this model (friction.law = "
                               f"'{cfg.get('friction.law')}'): it cannot be fitted")


# ---------------------------------------------------------------------------------------------
# stage 1: friction from the torque-speed curve


def _friction_stage(cfg, keys, ds, window, opts, bins):
    """Fitted friction values, their σ, from the measured torque–speed curve."""
    law = cfg.get("friction.law")
    curve = friction_curve(ds, window, bins=bins, **opts)
    out, sig = {}, {}
    if not keys:
        return out, sig, curve
    if "bit_torque" not in ds:
        raise DataError("bit_torque", "fitting friction keys needs a measured bit torque")
    peaks = curve["breakaway_torque"].values
    peaks = peaks[np.isfinite(peaks)]

    def breakaway():
        if peaks.size == 0:
            raise DataError("window", "no complete stick phase in the window: cannot estimate the static torque")
        se = float(np.std(peaks, ddof=1) / math.sqrt(peaks.size)) * 1.2533 if peaks.size > 1 else math.nan
        return float(np.median(peaks)), se

    p = prepare(ds, window, need_torque=True, **opts)
    slip = ~p.stuck & np.isfinite(p.torque)
    if slip.sum() < 10:
        raise DataError("window", "too few slip samples with a torque in the window for a torque-speed curve")
    if law == "coulomb":
        if "friction.static_torque" in keys:
            out["friction.static_torque"], sig["friction.static_torque"] = breakaway()
        if "friction.dynamic_torque" in keys:
            value, se = _dissipation_torque(p, slip)
            out["friction.dynamic_torque"], sig["friction.dynamic_torque"] = value, se
        ts = out.get("friction.static_torque", cfg.get("friction.static_torque"))
        td = out.get("friction.dynamic_torque", cfg.get("friction.dynamic_torque"))
        if ts < td:
            raise DataError("bit_torque", f"the measured breakaway torque ({ts:.4g} N·m) is below the sliding "
                                          f"torque ({td:.4g} N·m): the Coulomb law cannot represent this window")
    elif law == "pavone":
        wr = cfg.require("bit.wob") * cfg.require("bit.radius")
        if "friction.static_coefficient" in keys:
            ts, se = breakaway()
            out["friction.static_coefficient"], sig["friction.static_coefficient"] = ts / wr, se / wr
        mus = out.get("friction.static_coefficient", cfg.get("friction.static_coefficient"))
        free = [k for k in ("friction.dynamic_coefficient", "friction.decay") if k in keys]
        if free:
            vals, errs = _pavone_fit(cfg, p, slip, wr, mus, free)
            out.update(vals)
            sig.update(errs)
    else:  # table
        if "friction.static_torque" in keys:
            out["friction.static_torque"], sig["friction.static_torque"] = breakaway()
        if "friction.torques" in keys:
            speeds = np.asarray(cfg.require("friction.speeds"), float)
            ok = (curve["count"].values > 0) & np.isfinite(curve["torque_mean"].values)
            c = curve["speed"].values[ok]
            m = curve["torque_mean"].values[ok]
            se = curve["torque_std"].values[ok] / np.sqrt(curve["count"].values[ok])
            out["friction.torques"] = tuple(float(x) for x in np.interp(speeds, c, m))
            sig["friction.torques"] = tuple(float(x) for x in np.interp(speeds, c, se))
        ts = out.get("friction.static_torque", cfg.get("friction.static_torque"))
        t0 = out.get("friction.torques", cfg.get("friction.torques"))[0]
        if ts is not None and ts < t0:
            out["friction.static_torque"] = float(t0)  # the law needs Ts >= T(0)
    return out, sig, curve


def _dissipation_torque(p, slip):
    """``Σ T|Ω| / Σ|Ω|`` over slip samples and its standard error over the cycles."""
    aw = np.abs(p.w)
    value = float(np.sum(p.torque[slip] * aw[slip]) / np.sum(aw[slip]))
    breaks, _, _ = _breakaways(p)
    per = []
    for a, b in itertools.pairwise(breaks):
        s = slip[a:b]
        if s.sum() > 2 and aw[a:b][s].sum() > 0:
            per.append(np.sum(p.torque[a:b][s] * aw[a:b][s]) / np.sum(aw[a:b][s]))
    se = float(np.std(per, ddof=1) / math.sqrt(len(per))) if len(per) > 1 else math.nan
    return value, se


def _pavone_fit(cfg, p, slip, wr, mus, free):
    from scipy.optimize import curve_fit

    w = np.abs(p.w[slip])
    T = p.torque[slip]
    muc0 = cfg.get("friction.dynamic_coefficient")
    g0 = cfg.get("friction.decay")

    def model(x, *args):
        kw = dict(zip(free, args))
        muc = kw.get("friction.dynamic_coefficient", muc0)
        g = kw.get("friction.decay", g0)
        return wr * (muc + (mus - muc) * np.exp(-g * x))

    start = [muc0 if k == "friction.dynamic_coefficient" else max(g0, 1e-3) for k in free]
    lower = [0.0] * len(free)
    upper = [mus if k == "friction.dynamic_coefficient" else np.inf for k in free]
    try:
        popt, pcov = curve_fit(model, w, T, p0=start, bounds=(lower, upper))
    except (RuntimeError, ValueError) as exc:
        raise DataError("bit_torque", f"the Pavone law does not fit the measured torque-speed curve ({exc})") from None
    # samples are correlated in time: scale the covariance by the samples per cycle
    breaks, _, _ = _breakaways(p)
    ncyc = max(breaks.size - 1, 1)
    factor = max(1.0, slip.sum() / ncyc)
    err = np.sqrt(np.diag(pcov) * factor)
    return dict(zip(free, map(float, popt))), dict(zip(free, map(float, err)))


# ---------------------------------------------------------------------------------------------
# stage 2: structure from the cycle


def _feature_sigma(meas: dict, cyc: dict, features) -> dict:
    out = {}
    n = cyc["n_cycles"]
    for f in features:
        m = meas[f]
        if f == "stick_fraction":
            floor = FLOOR
        elif f == "bit_speed_min":
            floor = FLOOR * abs(meas["bit_speed_max"])
        elif f == "severity":
            floor = FLOOR * max(abs(m), 1.0) if math.isfinite(m) else FLOOR
        else:
            floor = FLOOR * abs(m)
        se = 0.0
        if f in cyc and n > 1:
            v = cyc[f][np.isfinite(cyc[f])]
            if v.size > 1:
                se = float(np.std(v, ddof=1) / math.sqrt(v.size))
        out[f] = math.sqrt(se**2 + floor**2) if floor > 0 or se > 0 else 1.0
    return out


def _as_si(key, value, cfg):
    dim = _check_key(cfg.model, key)
    if dim.startswith("list:") or dim == "choice":
        return value
    from ..units import to_si

    return to_si(value, dim, key)


def identify(ds, config, fit, *, window=None, features=DEFAULT_FEATURES, waveform=False, stick_tolerance=None,
             cutoff=None, min_stick=MIN_STICK, min_slip=MIN_SLIP, settle=3.0, start=None, bins=20,
             max_nfev=100, diff_step=0.01, operating_point=True, normal_force="mean") -> Identification:
    """Fit model parameters to a measured run (see the module docstring for the method).

    Parameters
    ----------
    ds : xarray.Dataset
        The measured run (:func:`stickslip.read_measurement`): ``time``, ``bit_speed`` and, to
        fit friction keys, ``bit_torque``.
    config : Config, dict or path
        The model config to start from (e.g. ``examples/test_rig.toml``).
    fit : sequence of str or str
        Config keys to fit (``"string.stiffness,rotor.inertia"`` or a list). Friction keys of
        the config's law come from the torque–speed curve, the others from the cycle features.
    window : (float, float), optional
        The measured window, s (default: the whole record).
    features : sequence of str
        Cycle features in the residual, from :data:`FEATURES`.
    waveform : bool
        Add the mean-cycle waveform to the residual.
    stick_tolerance, cutoff, min_stick, min_slip
        As in :func:`~.metrics.measured_metrics`, applied alike to measured and simulated data
        (default tolerance: from the measured window).
    settle : float
        Simulated transient discarded before the compared span, s.
    start : dict, optional
        Starting values ``{key: value}`` (SI or unit strings) instead of the config's.
    bins : int
        Speed bins of the torque–speed curve.
    max_nfev : int
        Most simulations in the least-squares stage.
    diff_step : float
        Finite-difference step of the Jacobian, in log-parameter (0.01 = 1 %).
    operating_point : bool
        Set the model's ``bit.wob`` to the window's mean measured WOB (when the dataset has a
        ``wob`` channel and ``bit.wob`` is not fitted): the run's operating condition, which the
        Pavone law uses and :func:`~.compare.numerical_bifurcation` scales the friction from.
    normal_force : {"mean", "series"}
        ``"series"``: the measured force drives the model, from ``settle`` s before the window on
        the record's clock (:mod:`.drive`), and the friction keys come from the torque normalised
        to the window's mean force; ``bit.wob`` is then the mean (the reference). The run is not
        aligned on the measured breakaways (the features are averages over the window).

    Returns
    -------
    Identification
        ``.config`` (the fitted Config), ``.fitted`` / ``.uncertainty`` (SI), residuals and the
        fitted run; ``.summary()`` prints them.

    Raises
    ------
    ConfigError
        Unknown, duplicated, non-numeric or ineffective keys; bad features or options.
    DataError
        A window without stick-slip cycles or without the signals needed.
    """
    from .drive import check_force

    normal_force = check_force(normal_force)
    base, keys, features = _check_request(load_config(config), fit, features, waveform, settle, start)
    if "time" not in ds.coords and "time" not in ds:
        raise DataError("time", "the dataset needs a 'time' coordinate (s)")
    window = _check_window(window, np.asarray(ds["time"].values, dtype=float))
    base, operating = _operating_point(ds, base, keys, window, operating_point)
    m = _measured(ds, window, features, stick_tolerance=stick_tolerance, cutoff=cutoff, min_stick=min_stick,
                  min_slip=min_slip)
    driven = normal_force == "series"
    if driven and "bit.wob" not in operating:
        raise ConfigError("normal_force", "'series' needs a wob channel and bit.wob in the model, not fitted")
    # stage 1: friction, from the torque-speed curve
    friction_keys = [k for k in keys if k.startswith("friction.")]
    fvals, fsig, curve, cfg1 = _friction(base, friction_keys, ds, window, m["opts"], bins, driven)
    # stage 2: the other keys, from the cycle
    prob = _FeatureProblem.setup(cfg1, [k for k in keys if not k.startswith("friction.")], ds, window,
                                 float(settle), m, features, waveform, driven)
    fit_ = prob.fit(max_nfev, diff_step)
    return _identification(prob, fit_, ds, base, keys, fvals, fsig, curve, window, m, operating)


def _check_request(base: Config, fit, features, waveform, settle, start):
    """The fitted keys and features, checked; the config with the starting values given."""
    keys = _check_fit_keys(base, fit)
    features = tuple(features or ())
    for f in features:
        if f not in FEATURES:
            raise ConfigError("features", f"unknown feature {f!r}{suggest(str(f), FEATURES)}; "
                                          f"choose from {', '.join(FEATURES)}")
    if not features and not waveform:
        raise ConfigError("features", "give at least one feature (or waveform=True)")
    settle = float(settle)
    if not settle >= 0:
        raise ConfigError("settle", f"must be a non-negative number of seconds, got {settle!r}")
    start = dict(start or {})
    for k in start:
        if k not in keys:
            raise ConfigError("start", f"{k} is not among the fitted keys ({', '.join(keys)})")
    if start:
        base = base.replace({k: _as_si(k, v, base) for k, v in start.items()})
    return base, keys, features


def _operating_point(ds, base, keys, window, operating_point):
    """The config at the window's mean measured WOB (when it has ``bit.wob``, not fitted), and that change."""
    operating = {}
    if operating_point and "wob" in ds and base.has("bit.wob") and "bit.wob" not in keys:
        from .compare import _channel_mean

        wob, _ = _channel_mean(ds, "wob", window)
        if math.isfinite(wob) and wob > 0:
            operating["bit.wob"] = wob
            base = base.replace(operating)
    return base, operating


def _measured(ds, window, features, **settings) -> dict:
    """The measured side: the detection options (``opts``, the stick tolerance resolved), the
    window's metrics and mean cycle, the features' σ and the waveform's, the sample rate."""
    probe = prepare(ds, window, **settings)
    opts = {**settings, "stick_tolerance": probe.tolerance}
    meas = measured_metrics(ds, window, **opts)
    if meas["regime"] != "stick-slip":
        raise DataError("window", f"the measured window {window[0]:g}–{window[1]:g} s is not stick-slip "
                                  f"(regime: {meas['regime']}); choose a window with stick-slip cycles")
    mcyc = cycle_features(ds, window, phase_points=PHASE_POINTS, **opts)
    if mcyc["n_cycles"] < 2:
        raise DataError("window", "fewer than 2 complete stick-slip cycles in the window")
    wave_sigma = np.sqrt(np.nan_to_num(mcyc["waveform_std"]) ** 2 / mcyc["n_cycles"]
                         + (FLOOR * abs(meas["bit_speed_max"])) ** 2)
    return {"opts": opts, "measured": meas, "cycle": mcyc, "sigma": _feature_sigma(meas, mcyc, features),
            "wave_sigma": wave_sigma, "sample_rate": probe.sample_rate}


def _friction(base, keys, ds, window, opts, bins, driven):
    """Stage 1: the friction keys from the window's torque–speed curve (at the mean force when
    the measured force drives the model); the config with them."""
    from .drive import at_mean_force

    fvals, fsig, curve = _friction_stage(base, keys, at_mean_force(ds, window) if driven else ds, window, opts, bins)
    try:
        cfg = base.replace(fvals) if fvals else base
    except ConfigError as exc:
        raise DataError("bit_torque", f"the friction fitted from the torque-speed curve is not valid ({exc})") from None
    return fvals, fsig, curve, cfg


@dataclass
class _Fit:
    """What stage 2 found: the log-parameters, the residual and Jacobian there, and the solver's report."""

    x: np.ndarray
    residual: np.ndarray
    jacobian: object
    success: bool
    message: str
    nfev: int


@dataclass
class _FeatureProblem:
    """Stage 2 of :func:`identify`: the structural keys' log-parameters ``x`` (a key's value
    ``p0 · exp(x)``), each evaluation a run from rest measured like the record over ``window``."""

    base: Config  # the config of the simulated runs (duration, sample step set)
    keys: list
    p0: dict
    features: tuple
    measured: dict
    sigma: dict
    window: tuple  # the compared span of the simulated run, s
    opts: dict
    waveform: bool = False
    measured_cycle: dict = None
    wave_sigma: object = None
    drive: object = None  # the measured normal force driving the runs (normal_force="series")
    _cache: dict = field(default_factory=dict, repr=False)

    @classmethod
    def setup(cls, cfg, keys, ds, window, settle, m, features, waveform, driven):
        from .drive import window_drive

        span = window[1] - window[0]
        dt = 1.0 / m["sample_rate"]
        base = cfg.replace({"simulation.duration": settle + span + dt, "simulation.output_step": dt})
        drive = window_drive(ds, window, settle, settle + span + dt) if driven else None
        p0 = {}
        for k in keys:
            v = base.get(k)
            if v is None or not (isinstance(v, float) and v > 0):
                raise ConfigError(k, f"needs a positive starting value in the model config (or start=...), got {v!r}")
            _check_effect(base, k, v)
            p0[k] = v
        return cls(base, list(keys), p0, features, m["measured"], m["sigma"], (settle, settle + span), m["opts"],
                   waveform, m["cycle"], m["wave_sigma"], drive)

    def run(self, x):
        """The simulated run at log-parameters ``x``."""
        from ..simulate import simulate

        changes = {k: self.p0[k] * math.exp(float(u)) for k, u in zip(self.keys, x)}
        cfg = self.base.replace(changes) if changes else self.base
        return simulate(cfg, normal_force=self.drive)

    def features_of(self, sim):
        m = measured_metrics(sim, self.window, **self.opts)
        c = cycle_features(sim, self.window, phase_points=PHASE_POINTS, **self.opts) if self.waveform else None
        return m, c

    def residual(self, x):
        """``(sim_f − meas_f)/σ_f`` per feature (+ the waveform's points); :data:`~.fitting.PENALTY` where not produced."""
        try:
            m, c = self.features_of(self.run(x))
        except StickSlipError:
            return np.full(len(self.features) + (PHASE_POINTS if self.waveform else 0), PENALTY)
        r = []
        for f in self.features:
            v = m[f]
            r.append((v - self.measured[f]) / self.sigma[f] if math.isfinite(v) else PENALTY)
        if self.waveform:
            wv = c["waveform"] if c is not None and c["n_cycles"] > 0 else None
            if wv is None or not np.all(np.isfinite(wv)):
                r.extend([PENALTY] * PHASE_POINTS)
            else:
                r.extend((wv - self.measured_cycle["waveform"]) / self.wave_sigma / math.sqrt(PHASE_POINTS))
        return np.asarray(r, dtype=float)

    def _cached(self, x):
        key = tuple(np.round(x, 14))
        if key not in self._cache:
            self._cache.clear()
            self._cache[key] = self.residual(x)
        return self._cache[key]

    def fit(self, max_nfev, diff_step) -> _Fit:
        """``least_squares`` (trf) from the start, a forward-difference Jacobian of fixed step in
        log-parameter (the features are sampled: breakaways on the sample grid, so an infinitesimal
        step would see only noise). No keys: the residual at the start."""
        x0 = np.zeros(len(self.keys))
        if not self.keys:
            return _Fit(x0, self.residual(x0), None, True, "friction only", 0)
        from scipy.optimize import least_squares

        if np.all(self.residual(x0) == PENALTY):
            raise DataError("window", "the starting model does not stick-slip: start from values closer to the rig")
        counter = [0]

        def jac(x):
            counter[0] += x.size
            return forward_jacobian(self.residual, x, diff_step, self._cached(x))

        res = least_squares(self._cached, x0, jac=jac, method="trf", x_scale=1.0, max_nfev=max_nfev, xtol=1e-4,
                            ftol=1e-6)
        return _Fit(res.x, res.fun, res.jac, bool(res.success), str(res.message), int(res.nfev) + counter[0])


def _identification(prob, fit_, ds, base, keys, fvals, fsig, curve, window, m, operating) -> Identification:
    """The result: fitted values (friction from stage 1, the others from stage 2, with their σ
    ``cov = s² (JᵀJ)⁻¹``, ``s² = max(1, χ²/dof)``), the fitted run and its comparison."""
    meas, mcyc, features, opts = m["measured"], m["cycle"], prob.features, m["opts"]
    m_eff = len(features) + (1 if prob.waveform else 0)
    chi2 = float(np.sum(fit_.residual**2))
    dof = m_eff - len(prob.keys)
    chi2_red = chi2 / dof if dof > 0 else math.nan
    fitted, unc, method, units, corr = {}, {}, {}, {}, None
    for k in (k for k in keys if k.startswith("friction.")):
        fitted[k], unc[k], method[k] = fvals[k], fsig[k], "torque-speed curve"
    if prob.keys:
        scale = max(1.0, chi2_red) if math.isfinite(chi2_red) else 1.0
        cov = white_covariance(fit_.jacobian, scale)
        sd = np.sqrt(np.abs(np.diag(cov)))
        if np.all(np.isfinite(sd)) and np.all(sd > 0):
            corr = cov / np.outer(sd, sd)
        for i, k in enumerate(prob.keys):
            v = prob.p0[k] * math.exp(float(fit_.x[i]))
            fitted[k] = v
            unc[k] = float(v * sd[i]) if math.isfinite(sd[i]) else math.inf
            method[k] = "cycle features"
    for k in keys:
        dim = _check_key(base.model, k)
        units[k] = DIMENSIONS.get(dim.removeprefix("list:"), "") or "1"
    ordered = {k: fitted[k] for k in keys}
    sim = prob.run(fit_.x)
    sm = measured_metrics(sim, prob.window, **opts)
    scyc = cycle_features(sim, prob.window, phase_points=PHASE_POINTS, **opts)
    rel = {}
    for f in FEATURES:
        a, b = meas[f], sm[f]
        rel[f] = b - a if f == "stick_fraction" else ((b - a) / abs(a) if a else math.nan)
    wrms = float(np.sqrt(np.mean((scyc["waveform"] - mcyc["waveform"]) ** 2))) if scyc["n_cycles"] else math.nan
    return Identification(
        config=base.replace(ordered),  # base: the given config (+ start values, + operating point)
        fitted=ordered, uncertainty={k: unc[k] for k in keys},
        initial={k: base.get(k) for k in keys}, method={k: method[k] for k in keys}, units=units,
        measured=meas, simulated=sm, features=features,
        residuals={f: float(fit_.residual[i]) for i, f in enumerate(features)}, relative_errors=rel,
        sigma=prob.sigma, residual_norm=math.sqrt(chi2), chi2_reduced=chi2_red, waveform_rms=wrms, simulation=sim,
        sim_window=prob.window, window=window, stick_tolerance=opts["stick_tolerance"], cutoff=opts["cutoff"],
        measured_cycle=mcyc, simulated_cycle=scyc, curve=curve, success=fit_.success, message=fit_.message,
        nfev=fit_.nfev, correlation=corr, structural_keys=tuple(prob.keys), operating=operating,
        measured_dataset=ds, quality=data_quality(ds, window, **opts),
    )
