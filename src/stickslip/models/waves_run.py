"""Runs of the wave solver (:mod:`.waves`): a multi-section config with ``[dynamics] method =
"characteristics"`` → the same labelled dataset as the engine's multi-section runs."""

from __future__ import annotations

import math

import numpy as np

from ..errors import ConfigError
from . import multi_section as ms
from . import top_drive as td
from .waves import M_TD, run, wave_arrays as _arrays

__all__ = ["simulate_waves", "initial_state", "march"]


def _check(cfg, p):
    if np.any(np.asarray(p.structural_damping_ratio) > 0):
        raise ConfigError("damping.structural_damping_ratio", "not with dynamics.method = 'characteristics' "
                          "(stiffness-proportional damping is not a wave: use mud_damping_factor)")


def initial_state(cfg, p, P, tw, tT):
    """(a, b, w, th, mode, yt): at rest, or in steady rotation at the drive's set point
    (``simulation.initial = "equilibrium"``, for drives that impose their speed)."""
    Z, d, fs, fk = _arrays(p)
    n = Z.size
    a, b, w, th = np.zeros(n), np.zeros(n), np.zeros(n + 1), np.zeros(n + 1)
    mode = np.zeros(n + 1, dtype=np.int64)
    yt = np.zeros(1 + M_TD)
    if p.top_mode == "speed":  # the set speed imposed from t = 0, as the engine imposes it
        w[0] = float(P[ms.TD0 + td.T_W])
        a[0] = 2.0 * Z[0] * w[0]
    if cfg.get("simulation.initial") == "equilibrium":
        blk = P[ms.TD0:ms.TD0 + td.NTD]
        if p.top_mode != "speed" and int(blk[td.T_KIND]) != td.STEADY_IMPOSED:
            raise ConfigError("simulation.initial", "'equilibrium' with dynamics.method = 'characteristics' needs "
                                                    "a drive that imposes its speed (speed, pi, soft_torque, z_torque)")
        W = float(blk[td.T_W])
        s = 1 if W > 0 else (-1 if W < 0 else 0)
        w[:] = W
        mode[:] = s
        tau = s * (ms.dynamic_torque(P, ms.F0, tw, tT, abs(W)) + P[ms.WD_BIT]) + (P[ms.C_BIT] + d[n]) * W
        for e in range(n - 1, -1, -1):  # cell e carries everything below it
            a[e], b[e] = tau + Z[e] * W, tau - Z[e] * W
            tau += d[e] * W + s * fk[e]
        yt[0] = W
        top = tau + P[ms.C_TOP] * W
        td.fill_steady(P, ms.TD0, yt, 1, W, a[0] - Z[0] * W, top, M_TD)
    return a, b, w, th, mode, yt


def march(p, P, tw, tT, state, t_out, t_end):
    """Run the solver from ``state`` to ``t_end`` (s), outputs at ``t_out``: (speeds, torques,
    angles along the string, scalars (bit torque, surface torque, stuck))."""
    Z, d, fs, fk = _arrays(p)
    a, b, w, th, mode, yt = state
    n = Z.size
    dt = float(p.time_step)
    nsteps = int(math.ceil(t_end / dt * (1 - 1e-12)))
    m = t_out.size
    W, T, TH, SC = (np.full((m, n + 1), np.nan), np.full((m, n + 1), np.nan), np.full((m, n + 1), np.nan),
                    np.full((m, 3), np.nan))
    Jt = float(p.top_inertia) if p.top_mode != "speed" else 1.0
    run(P, tw, tT, Z, d, fs, fk, Jt, float(p.bit_inertia), dt, nsteps, p.top_mode == "speed", a, b, w, th, mode,
        yt, np.ascontiguousarray(t_out, dtype=float), W, T, TH, SC)
    return W, T, TH, SC


def simulate_waves(cfg, *, output_from=0.0):
    """:func:`stickslip.simulate` for ``dynamics.method = "characteristics"`` (docs/waves.md)."""
    from ..io import tag
    from ..metrics import sampled_metrics, severity
    from ..simulate import run_dataset

    p = cfg.params
    _check(cfg, p)
    duration = cfg.get("simulation.duration")
    step = cfg.get("simulation.output_step")
    if not 0 < step <= duration:
        raise ConfigError("simulation.output_step", f"must lie in (0, duration], got {step:g} s")
    if not 0 <= output_from <= duration:
        raise ConfigError("output_from", f"must lie in [0, duration = {duration:g} s], got {output_from!r}")
    n = int(math.floor(duration / step * (1 + 1e-12))) + 1
    t = np.arange(int(math.ceil(output_from / step * (1 - 1e-12))), n) * step
    P, tw, tT = ms.pack(p, 1)
    P = np.ascontiguousarray(P[0])
    if p.axial is not None:
        from .waves_axial_run import initial_axial, march_axial

        out, SC = march_axial(p, P, tw, tT, initial_axial(cfg, p, P, tw, tT), t, duration)
        W, T, TH = out[:, 0], out[:, 1], out[:, 2]
    else:
        W, T, TH, SC = march(p, P, tw, tT, initial_state(cfg, p, P, tw, tT), t, duration)
    data = {"bit_angle": TH[:, -1], "top_angle": TH[:, 0], "twist": TH[:, 0] - TH[:, -1], "bit_speed": W[:, -1],
            "top_speed": W[:, 0], "bit_torque": SC[:, 0], "surface_torque": SC[:, 1], "string_angle": TH,
            "string_speed": W, "string_torque": T, "stuck": SC[:, 2].astype(np.int8)}
    ds = run_dataset(ms.MODEL, p, t, data)
    if p.axial is not None:
        _axial_variables(ds, p, out, SC)
    attrs = {"model": cfg.model, "config": cfg.to_toml(), "method": "characteristics",
             "time_step": float(p.time_step), "rtol": math.nan}
    attrs.update(ms.attrs(p))
    attrs["static_torque"] = float(p.friction.static_torque)
    attrs["stick_tolerance"] = float(cfg.get("friction.stick_tolerance"))
    attrs.update(_summary(t, W[:, -1], SC[:, 2] > 0.5, duration, sampled_metrics, severity))
    attrs["n_steps"] = int(math.ceil(duration / p.time_step * (1 - 1e-12)))
    ds.attrs.update(attrs)
    return tag(ds, "run")


def _axial_variables(ds, p, out, SC):
    """The axial run variables on the dataset (and the axial grid's attributes)."""
    from .waves_axial_run import AXIAL_VARIABLES

    vals = {"bit_axial_speed": SC[:, 3], "wob": SC[:, 4], "hookload": SC[:, 5], "axial_speed": out[:, 3],
            "tension": out[:, 4]}
    for name, units, long_name in AXIAL_VARIABLES:
        v = vals[name]
        ds[name] = (("time",) if v.ndim == 1 else ("time", "depth"), v, {"units": units, "long_name": long_name})
    ax = p.axial
    if ax.regenerative:
        ds["depth_of_cut"] = (("time",), SC[:, 6], {"units": "m", "long_name": "depth of cut per blade d_n"})
    ds.attrs.update(axial=1, axial_cells=int(ax.cells), axial_wave_time=ax.wave_time, hoist=ax.hoist,
                    bit_law=("regenerative" if ax.regenerative else "cutting") if ax.cutting else "torsional")


def _summary(t, w, stuck, duration, sampled_metrics, severity):
    """The steady_* attributes from the run's second half, sampled (the wave solver locates no
    events): ``status`` "converged" when that half is steady (the bit speed within 1e-6 of its mean
    over its last quarter) or a periodic stick-slip (at least four breakaway intervals, all equal
    within 1e-3 of the period or two output steps), else "not converged"."""
    window = (0.5 * duration, duration)
    m = sampled_metrics(t, w, stuck, window)
    ok = np.isfinite(w).all()
    status = ("failed: non-finite state" if not ok else
              "converged" if _settled(t, w, stuck, window, m["regime"]) else "not converged")
    return {"status": status, "steady_regime": m["regime"],
            "steady_period": float(m["period"]), "steady_bit_speed_max": float(m["bit_speed_max"]),
            "steady_bit_speed_min": float(m["bit_speed_min"]), "steady_bit_speed_mean": float(m["bit_speed_mean"]),
            "steady_stick_fraction": float(m["stick_fraction"]), "steady_start": window[0],
            "steady_window": f"{window[0]:g}-{window[1]:g} s (sampled)",
            "steady_severity": float(severity(m["regime"], m["bit_speed_max"], m["bit_speed_min"],
                                              m["bit_speed_mean"])), "n_steps": 0}


def _settled(t, w, stuck, window, regime):
    """Whether the sampled second half is a steady state (see :func:`_summary`)."""
    if regime == "steady":
        late = w[t >= window[0] + 0.5 * (window[1] - window[0])]
        return late.size > 1 and float(np.ptp(late)) <= 1e-6 * max(abs(float(np.mean(late))), 1e-300)
    if regime == "stuck":
        return bool(np.all(stuck[t >= window[0]]))
    if regime != "stick-slip":
        return False
    sel = t >= window[0]
    ts, st = t[sel], np.asarray(stuck[sel], bool)
    breaks = ts[1:][st[:-1] & ~st[1:]]
    if breaks.size < 5:
        return False
    gaps = np.diff(breaks)
    step = float(t[1] - t[0]) if t.size > 1 else 0.0
    return float(np.ptp(gaps)) <= max(1e-3 * float(np.mean(gaps)), 2.0 * step)
