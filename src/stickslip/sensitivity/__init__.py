"""Sensitivity analysis: which uncertain inputs decide whether, and how badly, the string sticks.

:func:`sensitivity` samples config keys over ranges (or distributions), runs every sample through
the sweep runner (:func:`stickslip.sweep.runner.run_points`, one call, compiled and parallel) and
analyses one output:

* ``method="oat"`` — one at a time: each key over ``n`` values from LOW to HIGH, the others at
  their nominal (bifurcation-style ``curve``; ``low_value``/``high_value``/``swing`` for a tornado);
* ``method="morris"`` — Morris screening (SALib, ``n`` trajectories, 4 levels): ``mu``,
  ``mu_star``, ``mu_star_conf``, ``sigma`` (in the output's units);
* ``method="sobol"`` — Sobol' indices (SALib Saltelli/Sobol' sample, ``n`` a power of 2 base rows,
  N(2D+2) runs): ``S1``, ``ST``, ``S2`` with their ``*_conf`` half-widths (bootstrap, 95 %).

Outputs: the sweep variables ``severity``, ``bit_speed_max``, ``bit_speed_min``,
``bit_speed_mean`` (rad/s), ``stick_fraction``, ``period`` (s), and ``critical_rpm``: the top
speed above which stick-slip ends (see :mod:`.evaluate`; for the rig the motor voltage).

Unusable points — and the policy for them
-----------------------------------------
A point is usable when its status is ``"converged"`` and its output is finite. Failed points
(``"failed: …"``, e.g. an invalid combination such as static < dynamic torque) and points whose
steady state was not reached (``"not converged"``) are never usable. A converged point may still
have a NaN output: ``severity`` of a stuck bit, ``period`` of steady rotation (its severity is 0,
not NaN), ``critical_rpm`` with no stick-slip on the grid. ``nan_policy`` decides those:
``"drop"`` (default) treats them as unusable, ``"zero"`` or a number replaces them by that value.

Unusable points are never given to SALib: Sobol' drops each whole Saltelli block (the base row
and its 2D+1 derived rows) that holds one and analyses the remaining N' blocks; Morris drops each
whole trajectory (D+1 rows). With fewer than 8 blocks / 4 trajectories left it raises. The indices
then describe the output over the usable part of the input space. One-at-a-time curves keep NaN at
unusable levels. Counts go to attrs (``n_failed``, ``n_not_converged``, ``n_nan``, ``n_used``,
``n_groups_used``) and every point's status to ``sample_status``.
"""

from __future__ import annotations

import numpy as np

from ..config import load_config
from ..errors import ConfigError, suggest
from .evaluate import (
    OUTPUTS,
    check_nan_policy,
    critical_key,
    evaluate,
    output_units,
    speed_grid,
    usable,
)
from .methods import analyze, check_n, sample
from .problem import Param, parse_params, parse_range_text, problem_json

__all__ = ["METHODS", "OUTPUTS", "Param", "parse_range_text", "sensitivity"]

METHODS = ("sobol", "morris", "oat")


def sensitivity(config, params, output="severity", method="sobol", n=None, seed=0, *, nan_policy="drop",
                rpm_range=None, rpm_points=15, refine=4, scheduler=None, progress=None, store=None,
                resume=False, conf_level=0.95, num_resamples=100):
    """Sensitivity of a steady-state output to uncertain config values.

    Parameters
    ----------
    config : Config, dict or path
        The nominal config.
    params : dict
        ``{key: (low, high)}`` (numbers in SI or unit strings, or ``"LOW:HIGH"``), or a distribution
        tuple such as ``("norm", mean, sd)`` — see :mod:`stickslip.sensitivity.problem`.
    output : str
        One of :data:`OUTPUTS`.
    method : {"sobol", "morris", "oat"}
    n : int, optional
        Sobol': base samples (a power of 2, default 128; N(2D+2) runs); Morris: trajectories
        (default 20; N(D+1) runs); OAT: levels per parameter (default 11; D·n+1 runs).
    seed : int, optional
        Seed of the sample and of the bootstrap (default 0: the same call gives the same numbers).
    nan_policy : {"drop", "zero"} or float
        What a NaN output of a converged point becomes (see the module doc).
    rpm_range, rpm_points, refine
        ``critical_rpm`` only: the speed grid (``(low, high)``, SI or unit strings such as
        ``("20 rpm", "200 rpm")``; volts for the rig; default 0.2–3 × nominal), its number of
        values, and the bisection steps refining the bracket (each halves it).
    scheduler : str, distributed.Client or cluster, optional
        Run the samples' blocks on a dask.distributed cluster (default: the local cores).
    progress : bool, optional
        Show a progress bar (default: when stderr is a terminal).
    store : path, optional
        Checkpoint folder: finished blocks are saved there as they complete, so that an
        interrupted analysis resumes with ``resume=True`` and loses no finished point. The CLI
        puts it next to ``-o FILE`` (``FILE.checkpoint``) and removes it once FILE is written.
    resume : bool
        Continue the analysis checkpointed in ``store``.
    conf_level, num_resamples
        Bootstrap confidence level and resamples of the SALib analyses.

    Returns
    -------
    xarray.Dataset
        Indices on a ``param`` dimension (the keys): ``S1``, ``S1_conf``, ``ST``, ``ST_conf``,
        ``S2``, ``S2_conf`` (param × param2) for Sobol'; ``mu``, ``mu_star``, ``mu_star_conf``,
        ``sigma`` for Morris; ``curve``, ``value`` (param × level), ``low_value``, ``high_value``,
        ``curve_min``, ``curve_max``, ``swing``, ``nominal_value`` for OAT. Always: ``X`` (sample ×
        param, SI), ``Y``, ``sample_status``, ``sample_regime``, ``sample_used``, and per param
        ``low``, ``high``, ``nominal``, ``distribution``, ``units``; attrs ``method``, ``output``,
        ``n``, ``seed``, ``config`` (TOML), ``bounds`` (the SALib problem, JSON) and the counts.
    """
    import xarray as xr

    cfg = load_config(config)
    if method not in METHODS:
        raise ConfigError("method", f"must be one of {', '.join(METHODS)}, got {method!r}{suggest(str(method), METHODS)}")
    if output not in OUTPUTS:
        raise ConfigError("output", f"must be one of {', '.join(OUTPUTS)}, got {output!r}{suggest(str(output), OUTPUTS)}")
    nan_policy = check_nan_policy(nan_policy)
    if seed is not None and (isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0):
        raise ConfigError("seed", f"expected a non-negative integer, got {seed!r}")
    if seed is None:
        seed = int(np.random.SeedSequence().entropy % 2**31)
    plist = parse_params(cfg, params)
    keys = [p.key for p in plist]
    n = check_n(method, n)
    extra = {}
    if output == "critical_rpm":
        ckey = critical_key(cfg)
        if ckey in keys:
            raise ConfigError(ckey, "is the speed swept to find critical_rpm; it cannot also be a varied parameter")
        grid = speed_grid(cfg, rpm_range, rpm_points, refine)
        extra = {"critical_key": ckey, "rpm_range_low": float(grid[0]), "rpm_range_high": float(grid[-1]),
                 "rpm_points": int(rpm_points), "refine": int(refine)}

    from ..sweep.limits import check_size

    D = len(plist)
    rows = {"sobol": n * (2 * D + 2), "morris": n * (D + 1)}.get(method, n * D + 1)
    check_size(rows * (int(rpm_points) if output == "critical_rpm" else 1), "n",
               f"use a smaller n (-n) than {n}, or fewer parameters")
    X, _ = sample(method, plist, n, int(seed))
    Y, status, regime = evaluate(cfg, keys, X, output, scheduler=scheduler, progress=progress, store=store,
                                 resume=resume, rpm_range=rpm_range, rpm_points=rpm_points, refine=refine)
    Yp, ok, counts = usable(Y, status, nan_policy)
    idx, used = analyze(method, plist, X, Yp, ok, seed=int(seed), n=n, conf_level=conf_level,
                        num_resamples=num_resamples)

    units = output_units(cfg, output)
    data = {name: (dims, np.asarray(v), _index_attrs(name, units)) for name, (dims, v) in idx.items()}
    data.update({
        "X": (("sample", "param"), np.asarray(X, float), {"long_name": "sampled inputs (SI)"}),
        "Y": ("sample", np.asarray(Y, float), {"units": units, "long_name": f"{output} of each sample (raw)"}),
        "sample_status": ("sample", np.asarray(status, str)),
        "sample_regime": ("sample", np.asarray(regime, str)),
        "sample_used": ("sample", used.astype(np.int8), {"long_name": "1 if the sample entered the analysis"}),
        "low": ("param", np.array([p.low for p in plist])),
        "high": ("param", np.array([p.high for p in plist])),
        "nominal": ("param", np.array([p.nominal for p in plist])),
        "distribution": ("param", np.array([p.dist for p in plist], dtype=str)),
        "units": ("param", np.array([p.units for p in plist], dtype=str)),
    })
    coords = {"param": ("param", np.array(keys, dtype=str)), "sample": np.arange(len(X))}
    if method == "sobol":
        coords["param2"] = ("param2", np.array(keys, dtype=str))
    if method == "oat":
        coords["level"] = np.arange(n)
    ds = xr.Dataset(data, coords=coords)
    size = {"sobol": 2 * len(keys) + 2, "morris": len(keys) + 1}.get(method)
    ds.attrs.update({
        "method": method, "output": output, "output_units": units, "n": int(n), "seed": int(seed),
        "model": cfg.model, "config": cfg.to_toml(), "bounds": problem_json(plist),
        "params": "; ".join(p.describe() for p in plist), "nan_policy": str(nan_policy),
        "conf_level": float(conf_level), "n_samples": len(X), "n_used": int(used.sum()), **counts,
        **({"n_groups": int(len(X) // size), "n_groups_used": int(used.sum() // size)} if size else {}),
        **extra,
    })
    from ..io import tag

    return tag(ds, "sensitivity")


def _index_attrs(name, units):
    conf = "half-width of the confidence interval"
    return {
        "S1": {"long_name": "first-order Sobol' index"}, "S1_conf": {"long_name": f"S1 {conf}"},
        "ST": {"long_name": "total Sobol' index"}, "ST_conf": {"long_name": f"ST {conf}"},
        "S2": {"long_name": "second-order Sobol' index"}, "S2_conf": {"long_name": f"S2 {conf}"},
        "mu": {"long_name": "Morris mean elementary effect", "units": units},
        "mu_star": {"long_name": "Morris mean absolute elementary effect", "units": units},
        "mu_star_conf": {"long_name": f"mu_star {conf}", "units": units},
        "sigma": {"long_name": "Morris standard deviation of elementary effects", "units": units},
        "curve": {"long_name": "output along each parameter's range", "units": units},
        "value": {"long_name": "parameter value at each level (SI)"},
    }.get(name, {"units": units})
