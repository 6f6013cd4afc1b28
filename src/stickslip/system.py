"""Bridge from configs and parameter records to a model's compiled engine.

Nothing here is physics of its own: the model modules (:mod:`stickslip.models`) hold the equations,
:mod:`stickslip._kernel.engine` the integrator; this module packs their inputs and decodes their
outputs, for one point or for arrays of points at once.
"""

from __future__ import annotations

import numpy as np

from ._kernel import layout as L
from ._kernel.codes import REGIMES, STATUSES
from ._kernel.friction import sliding_torque
from .errors import ConfigError
from .params import check, first_bad

__all__ = ["model_of", "engine_of", "pack", "run_settings", "equilibrium", "sliding_torque", "REGIMES",
           "STATUSES"]

#: the default step budget of a run
MAX_STEPS = 20_000_000


def model_of(params):
    """The model declaration of a parameter record (or config)."""
    from . import models

    return models.get(params.model)


def engine_of(params):
    """The compiled engine of a record's (or config's) model."""
    record = getattr(params, "params", params)  # a Config holds its record
    return model_of(record).engine_for(record)


def pack(params, n=None):
    """``(P, tw, tT)``: the kernel's parameter vector (or (n, NP) vectors) and the friction table."""
    P, tw, tT = model_of(params).pack(params, 1 if n is None else n)
    return (P[0] if n is None else P), tw, tT


def run_settings(cfg, *, stop: bool, n=None, initial=None):
    """Duration (s) and the engine's settings ``G`` ((NG,), or (n, NG)) of a config (scalar or arrays).

    ``initial``: ``"rest"``, ``"equilibrium"``, ``"stable"`` (steady rotation if stable, else rest)
    or ``"given"`` (default: the config's ``simulation.initial``).
    """
    duration = cfg.get("simulation.duration")
    rtol = cfg.get("simulation.rtol")
    sstol = cfg.get("simulation.steady_tolerance")
    d = np.asarray(duration, dtype=float)
    check("simulation.duration", d > 0, lambda: f"must be positive, got {first_bad(d, d > 0):g} s")
    r = np.asarray(rtol, dtype=float)
    ok = (r >= 1e-14) & (r <= 1e-2)
    check("simulation.rtol", ok, lambda: f"must lie in [1e-14, 1e-2], got {first_bad(r, ok):g}")
    s = np.asarray(sstol, dtype=float)
    ok = (s > 0) & (s < 1)
    check("simulation.steady_tolerance", ok, lambda: f"must lie in (0, 1), got {first_bad(s, ok):g}")
    t_max = cfg.get("simulation.max_time")
    if t_max is not None:
        tm = np.asarray(t_max, dtype=float)
        check("simulation.max_time", tm > 0, lambda: f"must be positive, got {first_bad(tm, tm > 0):g} s")
    init = {"given": L.INIT_GIVEN, "rest": L.INIT_REST, "equilibrium": L.INIT_EQUILIBRIUM,
            "stable": L.INIT_STABLE}[initial or cfg.get("simulation.initial")]
    G = np.zeros((1 if n is None else n, L.NG))
    G[:, L.G_RTOL] = r
    G[:, L.G_SSTOL] = s
    G[:, L.G_STOP] = 1.0 if stop else 0.0
    G[:, L.G_MAXSTEPS] = MAX_STEPS
    G[:, L.G_TEND] = d if t_max is None else t_max
    G[:, L.G_INIT] = init
    return duration, (G[0] if n is None else G)


def equilibrium(params, *, strict=True):
    """State of steady rotation at the operating point (the fastest root of the model's speed
    balance, by the compiled engine), or None (``strict=False``) if no steady rotation exists."""
    eng = engine_of(params)
    P, tw, tT = pack(params)
    y = np.zeros(eng.NS)
    if eng.steady_rotation(P, tw, tT, y):
        return y
    if strict:
        raise ConfigError("simulation.initial", "'equilibrium' asked for, but no steady rotation exists at this operating point")
    return None
