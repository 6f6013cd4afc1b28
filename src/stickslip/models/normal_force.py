"""A measured brake normal force N(t) that drives the rig model (:mod:`stickslip.models.test_rig`).

The rig's brake friction is a coefficient × the normal force × the radius. Without a series the
model runs at one force, ``bit.wob`` (for a measured window: its mean). With a
:class:`NormalForce` attached to the record (``simulate(config, normal_force=...)``) the friction
follows ``N(t)``, linearly interpolated between the samples and held at the end values outside
them: the sliding torque is ``T_dyn(|Ω|) · N(t)/N_ref`` and the static limit ``T_s · N(t)/N_ref``,
``N_ref`` the config's ``bit.wob``, at which the law's torques (Coulomb, table) or its
``WOB · R`` (Pavone: then exactly ``μ(|Ω|) · N(t) · R``) are given.

The driven model is no longer autonomous, so its kernel is a compiled variant with one more
state, a clock (``dt/dt = 1``, in the model's dynamic states): the engine then never finds a
repeating Poincaré return, an equilibrium or a proof that the bit is stuck for good (Newton's
system has the clock's constant rate as an unsolvable row), and a driven run goes to its end
(status ``not converged``): it is never declared steady early on the strength of autonomy.

:func:`from_measurement` takes the series from a measured dataset's ``wob`` channel: invalid
samples (NaN, ``wob_valid`` False) in runs no longer than :data:`MAX_GAP` (5 ms)
are bridged linearly, as the metrics bridge them; a longer run of invalid samples is refused
(one-line error naming ``wob``), never interpolated through; a reading below 0 N (a load cell's
offset) is taken as 0 N, no contact.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import ConfigError, DataError

__all__ = ["NormalForce", "from_measurement", "as_normal_force", "drive_block"]

#: entries of the drive block appended to the rig's parameter vector
D_REF = 0  # the reference force N_ref (N) the friction block is given at
D_M = 1  # the number m of samples; then m times (s), then m forces (N)
D_HEAD = 2
#: the smallest force ratio N/N_ref the stick test divides by (a vanishing force: the bit slips)
TINY = 1e-12
#: longest stretch of invalid samples bridged by linear interpolation, s (the measured metrics
#: bridge the same: :data:`stickslip.experiment.metrics.MAX_GAP`)
MAX_GAP = 0.005


@dataclass(frozen=True, eq=False)
class NormalForce:
    """A normal-force series on the model's clock: ``times`` (s, strictly increasing, t = 0 at the
    start of the run), ``values`` (N, finite, ≥ 0), and the reference force ``reference`` (N) at
    which the friction law is given (set by :func:`stickslip.simulate` from ``bit.wob``)."""

    times: np.ndarray
    values: np.ndarray
    reference: float = math.nan
    source: str = ""

    def __post_init__(self):
        t = np.asarray(self.times, dtype=float)
        v = np.asarray(self.values, dtype=float)
        if t.ndim != 1 or v.shape != t.shape or t.size < 2:
            raise ConfigError("normal_force", f"needs times and forces of one equal length ≥ 2, got {t.shape} and {v.shape}")
        if not np.all(np.isfinite(t)) or np.any(np.diff(t) <= 0):
            raise ConfigError("normal_force.times", "must be finite and strictly increasing")
        bad = ~np.isfinite(v) | (v < 0)
        if bad.any():
            i = int(np.flatnonzero(bad)[0])
            raise ConfigError("normal_force", f"forces must be finite and ≥ 0 N, got {v[i]!r} at t = {t[i]:g} s")
        object.__setattr__(self, "times", t)
        object.__setattr__(self, "values", v)

    def with_reference(self, reference: float) -> "NormalForce":
        if not (isinstance(reference, (int, float)) and math.isfinite(reference) and reference > 0):
            raise ConfigError("bit.wob", f"a normal-force series needs a positive reference bit.wob, got {reference!r}")
        return NormalForce(self.times, self.values, float(reference), self.source)

    def at(self, t):
        """N at times ``t`` (s): the kernel's interpolation (linear, end values held)."""
        return np.interp(t, self.times, self.values)


def as_normal_force(value) -> NormalForce:
    """A :class:`NormalForce` from one, a ``(times, forces)`` pair or an xarray DataArray with a
    ``time`` coordinate (s, N)."""
    if isinstance(value, NormalForce):
        return value
    if hasattr(value, "dims") and "time" in getattr(value, "coords", {}):
        return NormalForce(np.asarray(value["time"].values, float), np.asarray(value.values, float),
                           source=str(getattr(value, "name", "") or ""))
    try:
        times, forces = value
    except (TypeError, ValueError):
        raise ConfigError("normal_force", "expected a NormalForce, a (times, forces) pair or a DataArray over "
                                          f"time, got {type(value).__name__}") from None
    return NormalForce(np.asarray(times, float), np.asarray(forces, float))


def from_measurement(ds, start: float, stop: float, *, offset: float = 0.0, max_gap: float | None = None):
    """The measured normal force (``wob`` channel) over ``[start, stop]`` (record time, s), on the
    model's clock ``t_model = t_record − offset``.

    Runs of invalid samples up to ``max_gap`` (default the metrics' ``MAX_GAP``, 5 ms) are bridged
    by the linear interpolation between their valid neighbours; a longer run inside the span is a
    :class:`DataError` naming ``wob`` and the stretch. The span is clipped to the record; before
    its first and after its last sample the kernel holds the end values.
    """
    if "wob" not in ds:
        raise DataError("wob", "the measurement has no normal-force (wob) channel to drive the model with")
    gap = MAX_GAP if max_gap is None else max_gap
    t = np.asarray(ds["time"].values, dtype=float)
    v = np.asarray(ds["wob"].values, dtype=float)
    ok = np.isfinite(v) & (np.asarray(ds["wob_valid"].values, bool) if "wob_valid" in ds else True)
    sel = (t >= start) & (t <= stop)
    if not (sel & ok).sum() >= 2:
        raise DataError("wob", f"fewer than 2 valid normal-force samples in {start:g}–{stop:g} s")
    i = np.flatnonzero(sel)
    lo, hi = i[0], i[-1]
    tv, vv = t[lo:hi + 1][ok[lo:hi + 1]], v[lo:hi + 1][ok[lo:hi + 1]]
    fs = 1.0 / float(np.median(np.diff(t)))
    jumps = np.flatnonzero(np.diff(tv) > gap + 1.5 / fs)
    edges = [(t[lo], tv[0]), (tv[-1], t[hi])]
    long_edge = [(a, b) for a, b in edges if b - a > gap + 0.5 / fs]
    if jumps.size or long_edge:
        a, b = (tv[jumps[0]], tv[jumps[0] + 1]) if jumps.size else long_edge[0]
        raise DataError("wob", f"{b - a:.3g} s of invalid normal-force samples at {a:g}–{b:g} s (longer than "
                               f"{gap * 1e3:g} ms): the measured force cannot drive the model there; "
                               "use the window's mean force or a span without the gap")
    if (vv < 0).any():
        vv = np.maximum(vv, 0.0)  # a load cell reading below zero: no contact
    return NormalForce(tv - offset, vv, source=f"wob {start:g}–{stop:g} s")


def drive_block(nf: NormalForce) -> np.ndarray:
    """The entries appended to the rig's parameter vector: ``N_ref, m, times, forces``."""
    if not (math.isfinite(nf.reference) and nf.reference > 0):
        raise ConfigError("bit.wob", "a normal-force series needs a positive reference bit.wob")
    m = nf.times.size
    return np.concatenate([[nf.reference, float(m)], nf.times, nf.values])
