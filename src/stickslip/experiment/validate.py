"""Validation: predict a measured window that was not used in the fit, and report the errors.

:func:`validate` takes a fitted model config and a measured window, sets the model's operating
point from the window (``bit.wob`` = its mean brake force; with a Coulomb or table law the
friction torques are scaled with it — friction = coefficient × normal force, as in
:func:`~.oefit.identify_output`), simulates it from rest (``settle`` s discarded, then the
window's length) and compares, with the same definitions on both sides:

* the cycle metrics (:func:`~.metrics.measured_metrics`: period, peak, mean, stick fraction);
* the mean cycle's bit speed (:func:`~.metrics.cycle_features`, normalised cycle): RMS difference;
* each raw signal over the whole cycles, re-synchronised at each breakaway
  (:func:`~.oefit.signal_rms`).

With ``normal_force="series"`` the window's measured force drives the model instead of its mean,
from ``settle`` s before the window on the record's clock (:mod:`.drive`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..config import load_config
from ..errors import DataError
from ..units import RPM_PER_RAD_S as RPM
from .cycles import check_signals, measured_cycles, simulated_breakaways
from .metrics import MIN_SLIP, MIN_STICK, _check_window, cycle_features, data_quality, measured_metrics

__all__ = ["Validation", "validate"]

METRICS = ("period", "bit_speed_max", "bit_speed_mean", "stick_fraction")


@dataclass
class Validation:
    """Result of :func:`validate` (SI)."""

    window: tuple
    wob: float
    measured: dict
    predicted: dict
    errors: dict
    waveform_rms: float
    signal_rms: dict
    quality: dict = field(repr=False)
    simulation: object = field(repr=False)
    sim_window: tuple = ()
    config: object = field(default=None, repr=False)
    measured_cycle: dict = field(default=None, repr=False)
    predicted_cycle: dict = field(default=None, repr=False)
    measured_dataset_time: object = field(default=None, repr=False)
    measured_dataset_speed: object = field(default=None, repr=False)
    normal_force: str = "mean"

    def __str__(self):
        return self.summary()

    def summary(self) -> str:
        from .metrics import describe_quality

        t0, t1 = self.window
        wob = f", mean brake force {self.wob:.4g} N" if math.isfinite(self.wob) else ""
        if self.normal_force == "series":
            wob += " (the model driven by the measured force)"
        lines = [f"window {t0:g}–{t1:g} s{wob}"] + [f"data: {x}" for x in describe_quality(self.quality)]
        lines.append(f"{'':<16}{'measured':>12}{'predicted':>12}{'error':>10}")
        for k in METRICS:
            m, p, e = self.measured[k], self.predicted[k], self.errors[k]
            if k == "stick_fraction":
                lines.append(f"{k:<16}{100 * m:>10.1f} %{100 * p:>10.1f} %{100 * e:>+7.1f} pt")
            elif k == "period":
                lines.append(f"{k:<16}{m:>10.4g} s{p:>10.4g} s{100 * e:>+8.1f} %")
            else:
                lines.append(f"{k:<16}{m * RPM:>8.4g} rpm{p * RPM:>8.4g} rpm{100 * e:>+8.1f} %")
        lines.append(f"mean-cycle bit speed RMS difference {self.waveform_rms * RPM:.3g} rpm")
        lines.append("signals (RMS difference, re-synchronised at each breakaway): "
                     + ", ".join(f"{k} {v:.3g}" for k, v in self.signal_rms.items()))
        return "\n".join(lines)


def validate(config, ds, window=None, *, signals=None, settle=8.0, stick_tolerance=None, cutoff=None,
             min_stick=MIN_STICK, min_slip=MIN_SLIP, operating_point=True, scale_friction=True,
             normal_force="mean") -> Validation:
    """Predict a measured window with a fitted model (see the module docstring)."""
    from ..errors import ConfigError
    from ..simulate import simulate
    from .compare import _point_changes
    from .drive import aligned_run, check_force, window_drive
    from .oefit import signal_rms

    normal_force = check_force(normal_force)
    cfg = load_config(config)
    window = _check_window(window, np.asarray(ds["time"].values, float))
    opts = {"min_stick": min_stick, "min_slip": min_slip}
    mc = measured_cycles(ds, window, check_signals(ds, signals), stick_tolerance=stick_tolerance, cutoff=cutoff,
                         **opts)
    tol = mc.tolerance
    if operating_point and math.isfinite(mc.wob) and mc.wob > 0 and cfg.has("bit.wob"):
        cfg = cfg.replace(_point_changes(cfg, "bit.wob", mc.wob, scale_friction))
    span = window[1] - window[0]
    dt = 1.0 / float(ds.attrs.get("sample_rate") or 1.0 / np.median(np.diff(ds["time"].values)))
    run_cfg = cfg.replace({"simulation.duration": settle + span + dt, "simulation.output_step": dt})
    if normal_force == "series":  # driven by the measured force, the clock aligned on the breakaways
        if not (operating_point and math.isfinite(mc.wob) and mc.wob > 0 and cfg.has("bit.wob")):
            raise ConfigError("normal_force", "'series' needs a wob channel and bit.wob in the model")
        window_drive(ds, window, settle, settle + span + dt)  # long gaps: refused here
        sim, _, _ = aligned_run(lambda nf: simulate(run_cfg, normal_force=nf),
                                lambda s: simulated_breakaways(s, settle, tol, **opts), ds, window[0] - settle,
                                settle + span + dt, mc.breaks, dt)
    else:
        sim = simulate(run_cfg)
    sim_window = (settle, settle + span)
    mopts = {"stick_tolerance": tol, "cutoff": cutoff, **opts}
    meas = measured_metrics(ds, window, **mopts)
    pred = measured_metrics(sim, sim_window, **mopts)
    errors = {k: (pred[k] - meas[k]) if k == "stick_fraction" else (pred[k] - meas[k]) / abs(meas[k])
              for k in METRICS}
    mcyc, pcyc = cycle_features(ds, window, **mopts), cycle_features(sim, sim_window, **mopts)
    wrms = float(np.sqrt(np.mean((mcyc["waveform"] - pcyc["waveform"]) ** 2))) if pcyc["n_cycles"] else math.nan
    breaks = simulated_breakaways(sim, settle, tol, **opts)
    if breaks.size < 2:
        raise DataError("model", f"the model does not stick-slip at this operating point "
                                 f"(regime: {pred['regime']}); nothing to compare cycle by cycle")
    return Validation(window, mc.wob, meas, pred, errors, wrms, signal_rms(sim, breaks, mc),
                      data_quality(ds, window, **mopts), sim, sim_window, cfg, mcyc, pcyc,
                      np.asarray(ds["time"].values, float), np.asarray(ds["bit_speed"].values, float), normal_force)
