"""Sweep points on the wave solver (``[dynamics] method = "characteristics"``).

:func:`stickslip.sweep.runner.run_points` hands a wave-solver config here: every point is a run of
:func:`.waves_run.simulate_waves` from its config's own initial state (rest, or steady rotation
with ``initial = "equilibrium"``), summarised over its second half exactly as ``simulate``
summarises it (``steady_*``), on the sweep's threads. Maps, bifurcation diagrams from rest and
sensitivity analyses thus run on the wave solver. Up/down continuation does not: a chain point
would start from its predecessor's whole string state (every cell's Riemann invariants), which the
runner's state vector does not carry; such sweeps are refused in one line.
"""

from __future__ import annotations

import math

import numpy as np

from ..errors import ConfigError, StickSlipError

__all__ = ["run_points_waves", "is_wave_config"]

_FROM_ATTRS = {"bit_speed_max": "steady_bit_speed_max", "bit_speed_min": "steady_bit_speed_min",
               "bit_speed_mean": "steady_bit_speed_mean", "period": "steady_period",
               "stick_fraction": "steady_stick_fraction", "severity": "steady_severity",
               "regime": "steady_regime", "status": "status", "time_to_steady": "steady_start"}


def is_wave_config(cfg) -> bool:
    """Whether a config runs on the wave solver."""
    return getattr(cfg.params, "method", "lumped") == "characteristics"


def _point(base, changes, initial):
    """One point's summary (the keys of :data:`stickslip.sweep.runner.OUTPUTS`)."""
    from .waves_run import simulate_waves

    try:
        cfg = base.replace({**({"simulation.initial": initial} if initial != "rest" else {}), **(changes or {})})
        duration = float(cfg.get("simulation.duration"))
        ds = simulate_waves(cfg, output_from=0.5 * duration)
    except StickSlipError as exc:
        return {"status": f"failed: {exc}", "regime": "unknown"}
    return {k: ds.attrs[a] for k, a in _FROM_ATTRS.items()}


def run_points_waves(base, points, *, initial="rest", chains=None, start=None) -> dict:
    """:func:`stickslip.sweep.runner.run_points` for a wave-solver config (see the module)."""
    from ..sweep.outputs import OUTPUTS
    from ..sweep.threads import n_threads

    if chains is not None or (start is not None and any(s is not None for s in start)):
        raise ConfigError("initial", "the wave solver (dynamics.method = 'characteristics') sweeps every point "
                                     "from its config's simulation.initial; up/down continuation needs "
                                     "dynamics.method = 'lumped'")
    if initial not in ("rest", "equilibrium"):
        raise ConfigError("initial", f"the wave solver starts from 'rest' or 'equilibrium', not {initial!r}")
    n = len(points)
    if n > 1 and n_threads() > 1:
        from concurrent.futures import ThreadPoolExecutor

        rows = [_point(base, points[0], initial)]  # compiles (or loads) the solver once, before the threads
        with ThreadPoolExecutor(max_workers=n_threads()) as pool:
            rows += list(pool.map(lambda ch: _point(base, ch, initial), points[1:]))
    else:
        rows = [_point(base, ch, initial) for ch in points]
    out = {k: (np.array([r.get(k, "") for r in rows], dtype=object).astype(str) if k in ("regime", "status")
               else np.array([float(r.get(k, math.nan)) for r in rows])) for k in OUTPUTS}
    out["final_state"] = np.full((n, 0), np.nan)
    out["final_mode"] = np.full(n, np.nan)
    return out
