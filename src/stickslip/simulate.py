"""Single runs: :func:`simulate` integrates one config and returns a labelled dataset."""

from __future__ import annotations

import math

import numpy as np

from ._kernel import layout as L
from ._kernel.integrate import integrate
from .config import Config, load_config
from .errors import ConfigError
from .system import REGIMES, STATUSES, initial_state, pack, settings

__all__ = ["simulate", "run_settings", "PARAMETER_ATTRS", "VARIABLES"]

PARAMETER_ATTRS = ("stiffness", "bit_inertia", "top_inertia", "bit_damping", "string_damping",
                   "top_damping", "stiffness_ratio")
#: name -> (units, long name)
VARIABLES = {
    "bit_angle": ("rad", "bit angle φ1"),
    "top_angle": ("rad", "top angle φ2"),
    "twist": ("rad", "twist φ2 − φ1"),
    "bit_speed": ("rad/s", "bit speed Ω1"),
    "top_speed": ("rad/s", "top speed Ω2"),
    "bit_torque": ("N*m", "friction torque on the bit"),
    "surface_torque": ("N*m", "driving torque at the top"),
    "stuck": ("1", "bit stuck (1) or slipping (0)"),
    "current": ("A", "armature current"),
}


def run_settings(cfg: Config, *, stop: bool):
    """Duration (s), rtol and the kernel settings vector for a config."""
    duration = cfg.get("simulation.duration")
    rtol = cfg.get("simulation.rtol")
    sstol = cfg.get("simulation.steady_tolerance")
    if not duration > 0:
        raise ConfigError("simulation.duration", f"must be positive, got {duration:g} s")
    if not 1e-14 <= rtol <= 1e-2:
        raise ConfigError("simulation.rtol", f"must lie in [1e-14, 1e-2], got {rtol:g}")
    if not 0 < sstol < 1:
        raise ConfigError("simulation.steady_tolerance", f"must lie in (0, 1), got {sstol:g}")
    return duration, settings(cfg.params, rtol=rtol, steady_tolerance=sstol, stop=stop)


def summary_attrs(res) -> dict:
    """Kernel summary vector → dataset attributes (the steady-state metrics, exact events)."""
    from .metrics import severity

    regime = REGIMES[int(res[L.R_REGIME])] if math.isfinite(res[L.R_REGIME]) else "unknown"
    out = {
        "status": STATUSES[int(res[L.R_STATUS])],
        "steady_regime": regime,
        "steady_period": float(res[L.R_PERIOD]) if regime == "stick-slip" else math.nan,
        "steady_bit_speed_max": float(res[L.R_MAX]),
        "steady_bit_speed_min": float(res[L.R_MIN]),
        "steady_bit_speed_mean": float(res[L.R_MEAN]),
        "steady_stick_fraction": float(res[L.R_STICK]),
        "steady_start": float(res[L.R_TSTEADY]),
        "n_steps": int(res[L.R_NSTEPS]),
    }
    out["steady_severity"] = severity(regime, out["steady_bit_speed_max"], out["steady_bit_speed_min"],
                                      out["steady_bit_speed_mean"])
    return out


def simulate(config):
    """Integrate one run of a model config with exact stick/slip events.

    Parameters
    ----------
    config : Config, dict or path
        See :func:`stickslip.load_config`. ``[simulation]`` sets duration (s), output_step (s),
        rtol and initial ("rest" or "equilibrium").

    Returns
    -------
    xarray.Dataset
        Coordinate ``time`` (s); variables ``bit_angle``, ``top_angle``, ``twist`` (rad),
        ``bit_speed``, ``top_speed`` (rad/s), ``bit_torque``, ``surface_torque`` (N·m), ``stuck``
        (0/1) and, for the rig, ``current`` (A). Attributes: the derived lumped parameters (SI), the
        config as TOML, and the steady-state metrics found by the integrator (``steady_*``).
    """
    import xarray as xr

    cfg = load_config(config)
    p = cfg.params
    duration, G = run_settings(cfg, stop=False)
    dt = cfg.get("simulation.output_step")
    if not 0 < dt <= duration:
        raise ConfigError("simulation.output_step", f"must lie in (0, duration], got {dt:g} s")
    n = int(math.floor(duration / dt * (1 + 1e-12))) + 1
    t = np.arange(n) * dt
    P, tw, tT = pack(p)
    y0, m0 = initial_state(p, cfg.get("simulation.initial"))
    Y = np.full((n, L.NS), np.nan)
    tb = np.full(n, np.nan)
    tt = np.full(n, np.nan)
    md = np.full(n, np.nan)
    res = np.empty(L.NR)
    integrate(P, tw, tT, y0, m0, duration, G, t, Y, tb, tt, md, res)

    data = {
        "bit_angle": Y[:, L.S_PHI],
        "top_angle": Y[:, L.S_PHI] + Y[:, L.S_X],
        "twist": Y[:, L.S_X],
        "bit_speed": Y[:, L.S_W1],
        "top_speed": Y[:, L.S_W2],
        "bit_torque": tb,
        "surface_torque": tt,
        "stuck": (md == L.STUCK).astype(np.int8),
    }
    if cfg.model == "test_rig":
        data["current"] = Y[:, L.S_E]
    ds = xr.Dataset(
        {k: ("time", v, {"units": VARIABLES[k][0], "long_name": VARIABLES[k][1]}) for k, v in data.items()},
        coords={"time": ("time", t, {"units": "s", "long_name": "time"})},
    )
    attrs = {"model": cfg.model, "config": cfg.to_toml(), "rtol": G[L.G_RTOL]}
    if cfg.model == "drill_string":
        attrs["top_mode"] = p.top_mode
    for name in PARAMETER_ATTRS:
        v = getattr(p, name)
        if not (name == "stiffness_ratio" and math.isnan(v)):
            attrs[name] = float(v)
    attrs["static_torque"] = float(p.friction.static_torque)
    attrs["stick_tolerance"] = float(cfg.get("friction.stick_tolerance"))
    attrs.update(summary_attrs(res))
    ds.attrs.update(attrs)
    from .io import tag

    return tag(ds, "run")
