"""Single runs: :func:`simulate` integrates one config and returns a labelled dataset."""

from __future__ import annotations

import math

import numpy as np

from ._kernel import layout as L
from ._kernel.codes import STUCK, decode
from .config import load_config
from .errors import ConfigError
from .progress import PROGRESS_AFTER, shown  # a run shows its progress bar after PROGRESS_AFTER s
from .system import pack, run_settings

__all__ = ["simulate", "run_settings", "summary_attrs"]


def summary_attrs(res) -> dict:
    """Engine summary vector → dataset attributes (the steady-state metrics, exact events)."""
    from .metrics import severity

    d = decode(np.asarray(res)[None])  # one row (the metrics below as the run left them, failed or not)
    status, regime = str(d["status"][0]), str(d["regime"][0])
    out = {
        "status": status,
        "steady_regime": regime,
        "steady_period": float(res[L.R_PERIOD]) if regime == "stick-slip" else math.nan,
        "steady_bit_speed_max": float(res[L.R_MAX]),
        "steady_bit_speed_min": float(res[L.R_MIN]),
        "steady_bit_speed_mean": float(res[L.R_MEAN]),
        "steady_stick_fraction": float(res[L.R_STICK]),
        "steady_start": float(res[L.R_TSTEADY]),
        "n_steps": int(d["n_steps"][0]),
    }
    out["steady_severity"] = severity(regime, out["steady_bit_speed_max"], out["steady_bit_speed_min"],
                                      out["steady_bit_speed_mean"])
    return out


def simulate(config, *, output_from=0.0, normal_force=None, progress=False, start=None):
    """Integrate one run of a model config with exact stick/slip events.

    Parameters
    ----------
    config : Config, dict or path
        See :func:`stickslip.load_config`. ``[simulation]`` sets duration (s), output_step (s),
        rtol and initial ("rest" or "equilibrium").
    output_from : float
        Keep the outputs from this time on (s; the grid stays ``k · output_step``): the run still
        starts at t = 0, only a transient nobody looks at is not recorded.
    normal_force : NormalForce, (times, forces) or DataArray over time, optional
        Rig model only: a measured brake normal force (N) on the run's clock (t = 0 at its start)
        that drives the friction, linearly interpolated, end values held
        (:mod:`stickslip.models.normal_force`; e.g.
        ``normal_force.from_measurement(ds, t0, t1, offset=t0)``). The law is given at the
        config's ``bit.wob``, and scaled by N(t)/``bit.wob``. A driven run is not autonomous: it
        runs to its end and is never declared steady (status ``not converged``; the
        ``steady_*`` metrics are those of its last cycles). Default: the constant ``bit.wob``.
    start : xarray.Dataset or (state, mode, history), optional
        A model with memory (``rgd``) only: continue a previous run — its dataset, whose
        ``final_state``, ``final_mode`` and ``final_history`` it starts from at t = 0 (the bit
        angle restarting at zero, the history shifted with it), with this config's parameters:
        what a continuation sweep's next point does (:mod:`stickslip.models.delay_carry`).
    progress : bool or None
        Show a progress bar on stderr when the run takes longer than a few seconds (None: when
        stderr is a terminal). Default False.

    Ctrl-C stops a call from the main thread at once (``KeyboardInterrupt``, within 0.1 s): the
    compiled run goes on a worker thread without the GIL, and is abandoned (it finishes in the
    background of a process that goes on; a CLI process exits).

    Returns
    -------
    xarray.Dataset
        Coordinate ``time`` (s); the model's variables — for the drill string ``bit_angle``,
        ``top_angle``, ``twist`` (rad), ``bit_speed``, ``top_speed`` (rad/s), ``bit_torque``,
        ``surface_torque`` (N·m), and for the rig also ``current`` (A) — and ``stuck`` (0/1).
        Attributes: the derived lumped parameters (SI), the config as TOML, and the steady-state
        metrics found by the integrator (``steady_*``), with the run's ``status``.
    """
    cfg = load_config(config)
    p = cfg.params
    model = cfg.spec
    if getattr(p, "method", "lumped") == "characteristics":
        from .models.waves_run import simulate_waves

        if normal_force is not None:
            raise ConfigError("normal_force", "only the test_rig model takes a normal-force series")
        return simulate_waves(cfg, output_from=output_from)
    memory = getattr(model, "delay_kernel", "")  # a model with memory (a delay equation)
    if normal_force is not None:
        p = _driven(cfg, p, normal_force)
    duration, G = run_settings(cfg, stop=False)
    dt = cfg.get("simulation.output_step")
    if not 0 < dt <= duration:
        raise ConfigError("simulation.output_step", f"must lie in (0, duration], got {dt:g} s")
    G[L.G_TEND] = duration
    n = int(math.floor(duration / dt * (1 + 1e-12))) + 1
    if not 0 <= output_from <= duration:
        raise ConfigError("output_from", f"must lie in [0, duration = {duration:g} s], got {output_from!r}")
    first = int(math.ceil(output_from / dt * (1 - 1e-12)))
    t = np.arange(first, n) * dt
    n = t.size
    P, tw, tT = pack(p)
    eng = model.engine_for(p)
    y0, m0, H = np.zeros(eng.NS), 0, None
    if start is not None:
        if not memory:
            raise ConfigError("start", f"model '{cfg.model}' has no memory: start continues a run of a delay model (rgd)")
        from .models.delay_base import start_of
        from .models.delay_carry import memory_from, start_state

        state, mode, hist = start_of(start)
        y0, m0 = start_state(eng, P, state, mode)
        H = memory_from(eng, hist, model.kernel, P, y0)
        G[L.G_INIT] = L.INIT_GIVEN
    if G[L.G_INIT] == L.INIT_EQUILIBRIUM and not eng.steady_rotation(P, tw, tT, np.zeros(eng.NS)):
        raise ConfigError("simulation.initial", "'equilibrium' asked for, but no steady rotation exists at this operating point")
    Y = np.full((n, eng.NS), np.nan)
    O = np.full((n, eng.NOUT), np.nan)
    md = np.full((n, eng.NC), np.nan)
    res = np.empty(eng.NR)
    args = (P, tw, tT, y0, m0, G, t, Y, O, md, res)
    if memory:  # its history and event log are the run's memory H
        from .models.delay_base import memory_dataset

        H = eng.new_memory() if H is None else H
        _integrate(eng.integrate_memory, (*args, H), md, duration, progress)
        return memory_dataset(cfg, t, Y, O, md, res, H)
    _integrate(eng.integrate, args, md, duration, progress)

    data = dict(model.variables(p, Y, O))
    data["stuck"] = (md[:, 0] == STUCK).astype(np.int8)
    ds = run_dataset(model, p, t, data)
    attrs = {"model": cfg.model, "config": cfg.to_toml(), "rtol": float(G[L.G_RTOL])}
    attrs.update(model.attrs(p))
    if getattr(p, "friction", None) is not None:  # contact 0's friction law (every built-in model has one)
        attrs["static_torque"] = float(p.friction.static_torque)
    attrs["stick_tolerance"] = float(cfg.get("friction.stick_tolerance"))
    if normal_force is not None:
        attrs["normal_force"] = f"driven by a series ({p.normal_force.source or 'given'}), reference {p.normal_force.reference:g} N"
    attrs.update(summary_attrs(res))
    ds.attrs.update(attrs)
    from .io import tag

    return tag(ds, "run")


#: the poll interval of the worker thread (s)
POLL = 0.1


def _integrate(run, args, md, duration, progress):
    """``run(*args)`` (the engine's ``integrate``), interruptible: on a worker thread (the entry point releases the
    GIL, see :mod:`stickslip._kernel.build`) while this thread waits in short polls, where Ctrl-C
    (and the CLI's SIGTERM) arrive; the output rows filled so far (``md``) are the progress."""
    import threading
    import time

    if threading.current_thread() is not threading.main_thread():
        run(*args)  # no signals to wait for here
        return
    failure = []

    def work():
        try:
            run(*args)
        except BaseException as exc:  # noqa: BLE001 - re-raised on the calling thread
            failure.append(exc)

    worker = threading.Thread(target=work, daemon=True, name="stickslip-simulate")
    worker.start()
    times, start, bar = args[6], time.monotonic(), None
    try:
        while worker.is_alive():
            worker.join(POLL)
            if progress is not False and bar is None and time.monotonic() - start > PROGRESS_AFTER:
                bar = _bar(duration, progress)
            if bar is not None:
                k = int(np.count_nonzero(np.isfinite(md[:, 0])))
                bar.n = round(float(times[k - 1]), 1) if k else 0.0
                bar.refresh()
    finally:
        if bar is not None:
            if not worker.is_alive():
                bar.n = duration
            bar.close()
    if failure:
        raise failure[0]


def _bar(duration, progress):
    import sys

    from tqdm.auto import tqdm

    return tqdm(total=duration, disable=not shown(progress), file=sys.stderr, unit="s", desc="simulate",
                bar_format="{desc}: {percentage:3.0f}%|{bar}| {n:.0f}/{total:.0f} s simulated [{elapsed}<{remaining}]")
def run_dataset(model, p, t, data):
    """The run's variables ``data`` (over ``time``, or ``time`` and a model coordinate such as
    ``depth``, matched by length) as a dataset with units and long names."""
    import xarray as xr

    info = {v.name: v for v in model.dataset_variables}
    info["stuck"] = type(next(iter(info.values())))("stuck", "1", "bit stuck (1) or slipping (0)")
    coords = {"time": ("time", t, {"units": "s", "long_name": "time"})}
    extra = model.coords(p)  # extra dimensions (e.g. depth along a string), matched by length
    by_len = {len(vals): dim for dim, (vals, _, _) in extra.items()}
    for dim, (vals, units, long_name) in extra.items():
        coords[dim] = (dim, np.asarray(vals, dtype=float), {"units": units, "long_name": long_name})

    def dims(v):
        return ("time",) if np.ndim(v) == 1 else ("time", by_len[np.shape(v)[1]])

    return xr.Dataset(
        {k: (dims(v), v, {"units": info[k].units, "long_name": info[k].long_name}) for k, v in data.items()},
        coords=coords,
    )


def _driven(cfg, p, normal_force):
    """The record with a normal-force series attached (reference: the config's bit.wob), by the
    model's ``with_normal_force``."""
    from .models.normal_force import as_normal_force

    drive = cfg.spec.with_normal_force
    if drive is None:
        raise ConfigError("normal_force", f"model '{cfg.model}' takes no normal-force series (only test_rig does)")
    return drive(p, as_normal_force(normal_force).with_reference(cfg.get("bit.wob")))
