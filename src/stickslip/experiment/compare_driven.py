"""The model's side of an experimental bifurcation diagram, window by window, driven by the
measured normal force (``experiment compare --normal-force series``).

:func:`~.compare.numerical_bifurcation` sweeps the model over constant values of the key. With a
measured normal force the model can instead be run for each measured window as the rig was: at
the window's mean force (``bit.wob``, the reference; Coulomb and table torques scaled to it) and
driven by the force measured in it, from ``settle`` seconds before the window on the record's
clock (:mod:`.drive`). The result has the layout of a numerical diagram over ``bit.wob``, one
point per measured window at its mean force, so :func:`~.compare.compare_bifurcation` compares
each window with its own prediction. The windows' runs are not aligned on the measured breakaways
(a window need not stick-slip); the metrics are those of the whole window.
"""

from __future__ import annotations

import numpy as np

from ..config import load_config
from ..errors import ConfigError, StickSlipError
from .metrics import MIN_SLIP, MIN_STICK, measured_metrics

__all__ = ["driven_bifurcation"]


def driven_bifurcation(config, exp, runs, *, stick_tolerance="4 rpm", settle=5.0, sample_rate=1000.0,
                       scale_friction=True, cutoff=None, min_stick=MIN_STICK, min_slip=MIN_SLIP):
    """One model point per point of ``exp`` (:func:`~.compare.experimental_bifurcation` over
    ``bit.wob``), driven by that window's measured normal force (see the module docstring).

    ``runs``: the measured dataset(s) ``exp`` was built from (``exp.run`` indexes them).
    """
    import xarray as xr

    from ..simulate import simulate
    from .compare import _METRIC_VARS, _point_changes, _point_variables, _settled
    from .drive import window_drive

    key = "bit.wob"
    if key not in exp.dims:
        raise ConfigError("normal_force", "'series' compares windows keyed by their mean measured force (--vary bit.wob)")
    runs = list(runs) if isinstance(runs, (list, tuple)) else [runs]
    cfg = load_config(config)
    dt = 1.0 / float(sample_rate)
    n = exp.sizes[key]
    out = {k: np.full(n, np.nan) for k in _METRIC_VARS}
    regime, status = np.full(n, "unknown", dtype=object), np.empty(n, dtype=object)
    for j in range(n):
        ds = runs[int(exp["run"].values[j])]
        win = (float(exp["window_start"].values[j]), float(exp["window_end"].values[j]))
        span = win[1] - win[0]
        try:
            c = cfg.replace({"simulation.duration": settle + span + dt, "simulation.output_step": dt,
                             **_point_changes(cfg, key, float(exp[key].values[j]), scale_friction)})
            sim = simulate(c, normal_force=window_drive(ds, win, settle, settle + span + dt))
            m = measured_metrics(sim, (settle, settle + span), stick_tolerance=stick_tolerance, cutoff=cutoff,
                                 min_stick=min_stick, min_slip=min_slip)
        except StickSlipError as exc:
            status[j] = f"failed: {exc}"
            continue
        for k in _METRIC_VARS:
            out[k][j] = m[k]
        regime[j] = m["regime"]
        status[j] = _settled(sim, settle, span, m, stick_tolerance, cutoff, min_stick, min_slip)
    ds_out = xr.Dataset(_point_variables(key, out, regime, status), coords={key: exp[key]})
    ds_out.attrs.update({
        "title": "stickslip model per measured window, driven by its measured normal force",
        "kind": "numerical bifurcation", "model": cfg.model, "config": cfg.to_toml(), "swept_keys": key,
        "initial": "rest", "settle": float(settle), "normal_force": "series",
        "friction_scaled_with_wob": int(scale_friction and cfg.get("friction.law") in ("coulomb", "table")),
    })
    from ..io import tag

    return tag(ds_out, "numerical bifurcation")
