"""The measured normal force of a window as the model's drive (``normal_force="series"``).

The identification, validation and comparison functions take ``normal_force``:

* ``"mean"`` (the default): the model runs at the window's mean measured brake force
  (``bit.wob``), constant;
* ``"series"``: the model is driven by the measured force itself,
  friction = coefficient(|Ω|) × N(t) × R (:mod:`stickslip.models.normal_force`). A window's run
  starts from rest ``settle`` seconds before the window, on the record's own clock
  (``t_model = t_record − (t0 − settle)``), and the force of the record drives it over the whole
  run — transient included, so the model meets the window in the state the measured force put
  it in. The model's stick-slip phase is its own (an autonomous cycle's phase is neutral; a
  force varying slowly does not lock it), so the run is **aligned**: its clock is shifted so that
  its breakaways after ``settle`` fall, on average, on the measured ones (the phase of the cycle
  against the force is an initial condition of the record, not a parameter), and simulated again
  (:func:`aligned_run`: at most :data:`PASSES` shifts, until the shift is below half a sample).
  ``bit.wob`` stays the window's mean (the reference at which the law's torques are
  given). Where the run starts before the record or ends after it, the end values are held;
  a stretch of invalid force samples longer than 5 ms inside the run is refused (a one-line
  error naming ``wob``), shorter ones are bridged linearly.

The friction curve the friction keys start from is then taken on the torque normalised to the
window's mean force, ``T · N_mean/N(t)``, sample by sample: the coefficient curve × N_mean × R.
"""

from __future__ import annotations

import math

import numpy as np

from ..errors import ConfigError

__all__ = ["FORCES", "PASSES", "check_force", "window_drive", "record_drive", "aligned_run", "at_mean_force"]

FORCES = ("mean", "series")
#: most re-alignments of a driven run's clock on the measured breakaways
PASSES = 2


def check_force(value) -> str:
    """``"mean"`` or ``"series"`` (a one-line error naming ``normal_force`` otherwise)."""
    if value not in FORCES:
        raise ConfigError("normal_force", f"must be one of {', '.join(FORCES)}, got {value!r}")
    return value


def window_drive(ds, window, settle: float, duration: float):
    """The record's normal force for a model run of ``duration`` s that reaches the window's start
    ``settle`` s after its own (see the module docstring): a :class:`NormalForce` on the run's clock."""
    return record_drive(ds, float(window[0]) - float(settle), duration)


def record_drive(ds, offset: float, duration: float):
    """The record's normal force over ``[offset, offset + duration]`` (record time, s, clipped to the
    record) on the run's clock ``t_model = t_record − offset``."""
    from ..models.normal_force import from_measurement

    t = np.asarray(ds["time"].values, float)
    lo, hi = max(offset, float(t[0])), min(offset + float(duration), float(t[-1]))
    return from_measurement(ds, lo, hi, offset=offset)


def aligned_run(run, breaks_of, ds, offset: float, duration: float, measured_breaks, dt: float):
    """A driven run whose breakaways fall, on average, on the measured ones.

    ``run(drive) -> sim`` simulates with a :class:`NormalForce`; ``breaks_of(sim)`` gives the
    model's breakaways after its transient (model time). The clock offset (record time of the
    run's t = 0) starts at ``offset`` and is shifted by the mean difference between the measured
    breakaways and the model's (as many as both have), at most :data:`PASSES` times, until the
    shift is below ``dt / 2``. Returns ``(sim, breaks, offset)``.
    """
    measured_breaks = np.asarray(measured_breaks, float)
    for k in range(PASSES + 1):
        sim = run(record_drive(ds, offset, duration))
        breaks = breaks_of(sim)
        n = min(breaks.size, measured_breaks.size)
        if k == PASSES or n == 0:
            break
        shift = float(np.mean(measured_breaks[:n] - (breaks[:n] + offset)))
        if abs(shift) < 0.5 * dt:
            break
        offset += shift
    return sim, breaks, offset


def at_mean_force(ds, window):
    """``ds`` with its bit torque normalised to the window's mean normal force (``T·N̄/N(t)``), for
    the friction curve of a model driven by the measured force."""
    from .compare import _channel_mean

    if "wob" not in ds or "bit_torque" not in ds:
        return ds
    mean, _ = _channel_mean(ds, "wob", window)
    if not (math.isfinite(mean) and mean > 0):
        return ds
    n = np.asarray(ds["wob"].values, float)
    ok = np.isfinite(n) & (n > 0) & (np.asarray(ds["wob_valid"].values, bool) if "wob_valid" in ds else True)
    ratio = np.where(ok, mean / np.where(ok, n, 1.0), np.nan)  # no force: no torque at the mean force
    torque = ds["bit_torque"].copy(data=np.asarray(ds["bit_torque"].values, float) * ratio)
    return ds.assign(bit_torque=torque)
