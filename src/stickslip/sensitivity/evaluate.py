"""Model outputs of a sample: every row through the sweep engine (``run_many`` → ``run_points``).

Sweep variables come straight from the runner. ``critical_rpm`` — the top speed above which
stick-slip ends — is found per row by a small bifurcation over the speed key (``top_drive.speed``
for a drill string, ``motor.voltage`` for the rig): a grid of ``rpm_points`` values over
``rpm_range``, then ``refine`` bisection steps of the bracket [last stick-slip, next value].
Every grid and bisection stage is one ``run_many`` call over all rows.
"""

from __future__ import annotations

import math

import numpy as np

from .._kernel.codes import is_failed
from ..errors import ConfigError
from ..sweep.runner import OUTPUTS as RUNNER_OUTPUTS
from ..sweep.execute import run_many
from ..units import DIMENSIONS, to_si

__all__ = ["OUTPUTS", "Runner", "critical_key", "evaluate", "output_units"]

#: outputs a sensitivity analysis can take (the sweep variables and the critical speed)
OUTPUTS = ("severity", "bit_speed_max", "bit_speed_min", "bit_speed_mean", "stick_fraction", "period",
           "critical_rpm")
#: default grid of the critical-speed search, as multiples of the nominal speed (or voltage)
RPM_RANGE_FACTORS = (0.2, 3.0)


def critical_key(cfg) -> str:
    """The config key swept for ``critical_rpm``: the model's drive set point (``Model.speed_key``:
    top-drive speed, or motor voltage for the rig)."""
    key = cfg.spec.speed_key
    if not key:
        raise ConfigError("output", f"critical_rpm needs a model with a drive speed to sweep; model '{cfg.model}' "
                                    "declares none")
    if key == "top_drive.speed" and cfg.get("top_drive.mode") == "torque":
        raise ConfigError("output", "critical_rpm needs top_drive.mode = 'speed' or 'pi' (an imposed top speed); "
                                    "this config drives the top with a torque")
    return key


def output_units(cfg, output: str) -> str:
    if output == "critical_rpm":
        from ..config import SCHEMA

        sec, _, name = critical_key(cfg).partition(".")
        return DIMENSIONS[SCHEMA[cfg.model][sec][name]]
    return RUNNER_OUTPUTS[output]


class Runner:
    """Runs stages of points through the sweep engine: blocks of the one runner on the local cores,
    or on a dask cluster with ``scheduler``; a progress bar with ``progress`` (default: on a
    terminal); with ``store`` (a folder), each stage checkpoints to ``store/stage_K`` so that an
    interrupted analysis resumes (``resume=True``) without recomputing finished blocks."""

    def __init__(self, cfg, *, scheduler=None, progress=None, store=None, resume=False):
        self.cfg, self.scheduler, self.progress = cfg, scheduler, progress
        self.store, self.resume, self.stage = store, resume, 0

    def __call__(self, points) -> dict:
        from pathlib import Path

        store = None if self.store is None else Path(self.store) / f"stage_{self.stage}"
        self.stage += 1
        return run_many(self.cfg, points, initial=self.cfg.get("simulation.initial"), scheduler=self.scheduler,
                        progress=self.progress, store=store, resume=self.resume,
                        desc=f"sensitivity (stage {self.stage})")


def _points(keys, X):
    """Rows → change dicts; a NaN entry means "as in the base config" (an unset key's nominal)."""
    return [{k: float(v) for k, v in zip(keys, row) if math.isfinite(v)} for row in np.asarray(X, float)]


def evaluate(cfg, keys, X, output, *, scheduler=None, progress=None, store=None, resume=False, rpm_range=None,
             rpm_points=15, refine=4):
    """Output, status and regime of each row of X (rows × len(keys), SI values).

    ``scheduler``, ``progress``, ``store`` and ``resume``: see :class:`Runner`.

    Returns ``(Y, status, regime)``: Y float (NaN where the runner gives NaN or the point failed),
    status str per row ("converged", "not converged", "failed: …"), regime str per row.
    """
    runner = Runner(cfg, scheduler=scheduler, progress=progress, store=store, resume=resume)
    if output == "critical_rpm":
        return _critical(cfg, keys, X, runner=runner, rpm_range=rpm_range, rpm_points=rpm_points, refine=refine)
    r = runner(_points(keys, X))
    return np.asarray(r[output], float), np.asarray(r["status"], str), np.asarray(r["regime"], str)


def speed_grid(cfg, rpm_range, rpm_points, refine=0) -> np.ndarray:
    """The critical-speed grid (SI values of the speed key)."""
    key = critical_key(cfg)
    from ..config import SCHEMA

    sec, _, name = key.partition(".")
    dim = SCHEMA[cfg.model][sec][name]
    if rpm_range is None:
        nom = cfg.get(key)
        lo, hi = nom * RPM_RANGE_FACTORS[0], nom * RPM_RANGE_FACTORS[1]
    else:
        if isinstance(rpm_range, str):
            a, sep, b = rpm_range.partition(":")
            if not sep:
                raise ConfigError("rpm_range", f"expected LOW:HIGH, got {rpm_range!r}")
            from .problem import _number_or_text

            rpm_range = (_number_or_text(a), _number_or_text(b))
        if len(rpm_range) != 2:
            raise ConfigError("rpm_range", f"expected (LOW, HIGH), got {rpm_range!r}")
        lo, hi = (to_si(v, dim, "rpm_range") for v in rpm_range)
    if not 0 <= lo < hi:
        raise ConfigError("rpm_range", f"expected 0 <= LOW < HIGH, got {lo:.6g}:{hi:.6g} {DIMENSIONS[dim]}")
    if not (isinstance(rpm_points, (int, np.integer)) and rpm_points >= 3):
        raise ConfigError("rpm_points", f"expected an integer >= 3, got {rpm_points!r}")
    if not (isinstance(refine, (int, np.integer)) and refine >= 0):
        raise ConfigError("refine", f"expected an integer >= 0, got {refine!r}")
    return np.linspace(lo, hi, int(rpm_points))


def _critical(cfg, keys, X, *, runner, rpm_range, rpm_points, refine):
    key = critical_key(cfg)
    if key in keys:
        raise ConfigError(key, "is the speed swept to find critical_rpm; it cannot also be a varied parameter")
    X = np.asarray(X, float)
    m = len(X)
    grid = speed_grid(cfg, rpm_range, rpm_points, refine)
    K = grid.size
    keys_k = list(keys) + [key]
    rows = np.repeat(X, K, axis=0)
    XK = np.column_stack([rows, np.tile(grid, m)])
    r = runner(_points(keys_k, XK))
    st = np.asarray(r["status"], str).reshape(m, K)
    ss = (np.asarray(r["regime"], str) == "stick-slip").reshape(m, K) & (st == "converged")
    Y = np.full(m, np.nan)
    status = np.full(m, "converged", dtype=object)
    regime = np.full(m, "stick-slip", dtype=object)
    lo = np.full(m, np.nan)
    hi = np.full(m, np.nan)
    for i in range(m):
        bad = [s for s in st[i] if s != "converged"]
        if not ss[i].any():
            regime[i] = "no stick-slip"
            if bad:  # a failed point may hide the stick-slip
                status[i] = bad[0]
            continue
        k = int(np.flatnonzero(ss[i])[-1])
        if k == K - 1:
            status[i] = (f"failed: stick-slip up to the top of rpm_range ({grid[-1]:.6g} "
                         f"{output_units(cfg, 'critical_rpm')}); widen rpm_range")
            continue
        above = [s for s in st[i, k + 1:] if s != "converged"]
        if above:
            status[i] = above[0]
            continue
        lo[i], hi[i] = grid[k], grid[k + 1]
    for _ in range(int(refine)):
        idx = np.flatnonzero(np.isfinite(lo) & (status == "converged"))
        if not idx.size:
            break
        mid = 0.5 * (lo[idx] + hi[idx])
        rb = runner(_points(keys_k, np.column_stack([X[idx], mid])))
        for j, i in enumerate(idx):
            s = str(rb["status"][j])
            if s != "converged":
                status[i] = s
            elif rb["regime"][j] == "stick-slip":
                lo[i] = mid[j]
            else:
                hi[i] = mid[j]
    ok = np.isfinite(lo)
    Y[ok] = 0.5 * (lo[ok] + hi[ok])
    return Y, status.astype(str), regime.astype(str)


def usable(Y, status, nan_policy):
    """(Y with the NaN policy applied, usable mask, counts) — failed / not converged never usable."""
    Y = np.array(Y, float)
    status = np.asarray(status, str)
    conv = status == "converged"
    failed = is_failed(status)
    n_nan = int(np.sum(conv & ~np.isfinite(Y)))
    if nan_policy != "drop":
        fill = 0.0 if nan_policy == "zero" else float(nan_policy)
        Y[conv & ~np.isfinite(Y)] = fill
    ok = conv & np.isfinite(Y)
    counts = {"n_failed": int(failed.sum()), "n_not_converged": int(np.sum(~conv & ~failed)), "n_nan": n_nan}
    return Y, ok, counts


def check_nan_policy(nan_policy):
    if nan_policy in ("drop", "zero"):
        return nan_policy
    if isinstance(nan_policy, str):
        try:
            nan_policy = float(nan_policy)
        except ValueError:
            raise ConfigError("nan_policy", f"must be 'drop', 'zero' or a number, got {nan_policy!r}") from None
    if isinstance(nan_policy, bool) or not isinstance(nan_policy, (int, float)) or not math.isfinite(nan_policy):
        raise ConfigError("nan_policy", f"must be 'drop', 'zero' or a finite number, got {nan_policy!r}")
    return float(nan_policy)
