"""Models with memory (delay equations) on the engine: their declaration, runs and summaries.

A delay model is a :class:`~.base.Model` whose kernel declares a memory (``NHIST > 0``, the delay
``LAG_STATE`` / ``lag_value`` and a ``prehistory``: the contract in :mod:`stickslip.models.base`).
It runs on the one engine (:mod:`stickslip._kernel.engine`), which keeps the history of its dense
output, locates the breaking points the delay carries forward, and logs every switch into the
memory ``H``; this module turns a run into its dataset and steady-state summary (from that exact
event log: the steady state of a delay equation is a history, which the engine's detectors do not
judge), and runs sweeps point by point.

``DelayModel.dde()`` is a small facade over the engine with the former delay integrator's calling
convention (``run(P, G, t, Y, O, M, ev_t, ev_e, ev_m, res)``: settings ``G = [rtol, t_end,
max_steps, initial (1 rest, 2 equilibrium, 0 the kernel's own), h_max (unused)]``, the reported
modes and event kinds of the model's ``report``, and the summary ``res = [status, t, steps, events,
breaking points, history status, least lag]``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable

import numpy as np

from ..errors import ConfigError
from .base import Model

__all__ = ["DelayModel", "register_delay", "memory_dataset", "run_delay", "run_points_delay", "refuse_delay_model",
           "DELAY_STATUS", "run_memory"]

#: a delay run's status (``res[0]``) → the run's ``status``
DELAY_STATUS = ("finished", "failed: too many steps", "failed: step size underflow", "failed: non-finite state",
                "failed: the delay reached further back than the history holds",
                "failed: Zeno (switches accumulate)")
MAX_EVENTS = 200_000


def _status_map():
    from .._kernel import codes as C

    return {C.ST_NOT_CONVERGED: 0, C.ST_CONVERGED: 0, C.ST_FAIL_STEPS: 1, C.ST_FAIL_STEP: 2,
            C.ST_FAIL_NONFINITE: 3, C.ST_FAIL_HISTORY: 4, C.ST_ZENO: 5}


@dataclass(frozen=True)
class DelayModel(Model):
    """A :class:`~.base.Model` with memory. Extra fields:

    stability : callable
        ``stability(config) -> dict``: what :func:`stickslip.linear_stability` returns.
    events : tuple of str
        Names of the reported event kinds.
    refusal : str
        Why shooting and continuation do not apply (their one-line refusal).
    report : callable
        ``report(contacts, modes) -> (kinds, reported_modes)``: the engine's switches (contact
        indices, -1 for the initial entry) and every contact's modes after each, as the model
        reports them (its event kinds, e.g. lift-off and touch-down of one contact as two kinds,
        and its own mode columns).

    mode_names : tuple of str
        Names of the reported mode columns (the event log's ``event_<name>`` variables).
    """

    stability: Callable = None
    events: tuple = ()
    refusal: str = ""
    report: Callable = None
    mode_names: tuple = ()

    @property
    def delay_kernel(self):
        """The kernel module (a model with memory: truthy)."""
        return self.kernel.__name__

    def dde(self):
        """The model's runs on the engine, in the delay integrator's calling convention."""
        return DelayEngine(self)


class DelayEngine:
    """``run(P, G, t, Y, O, M, ev_t, ev_e, ev_m, res)`` on the engine (see the module docstring)."""

    NR = 7

    def __init__(self, model):
        self.model = model
        self.engine = model.engine
        self.NS, self.NOUT = self.engine.NS, self.engine.NOUT
        self.NC = len(model.mode_names)

    def run(self, P, G, out_t, out_y, out_o, out_m, ev_t, ev_e, ev_m, res, H=None):
        from .._kernel import layout as L

        init = {1: L.INIT_REST, 2: L.INIT_EQUILIBRIUM}.get(int(G[3]), L.INIT_REST)
        R, md, H = run_memory(self.engine, P, G[0], G[1], int(G[2]), init, out_t, out_y, out_o, H)
        mrep, (times, kinds, modes), summary = reported(self.model, R, md, H)
        k = min(times.size, ev_t.shape[0])
        ev_t[:k], ev_e[:k] = times[:k], kinds[:k]
        ev_m[:k] = modes[:k, :ev_m.shape[1]]
        ok = np.isfinite(md[:, 0])
        out_m[ok] = mrep[ok, :out_m.shape[1]]
        res[:7] = summary
        return int(ok.sum())


def reported(model, R, md, H):
    """A run of a model with memory as the model reports it: ``(modes, events, res)`` — its mode
    columns at the output times, the event log ``(times, kinds, modes after)``, and the summary
    ``[status, t, steps, events, breaking points, history status, least lag]``."""
    from .._kernel import history as hs
    from .._kernel import layout as L

    times, contacts, modes = hs.event_log(H, md.shape[1])
    if model.report is not None:
        kinds, modes = model.report(contacts, modes)
        _, mrep = model.report(np.zeros(md.shape[0], np.int64), np.nan_to_num(md).astype(np.int64))
    else:
        kinds, mrep = contacts, md
    meta = H[hs.HR_META]
    res = np.array([_status_map().get(int(R[L.R_STATUS]), 2), R[L.R_T], R[L.R_NSTEPS], times.size,
                    meta[hs.HM_NBP], meta[hs.HM_STATUS], meta[hs.HM_LAGMIN]])
    return mrep, (times, kinds, modes), res


def run_memory(eng, P, rtol, t_end, max_steps, init, out_t, out_y, out_o, H=None, tw=None, tT=None):
    """One run of a model with memory on the engine: ``(R, modes, H)`` — the engine's summary, the
    contacts' modes at the output times (NaN where not recorded), and the memory (its history and
    event log; ``H`` given: the run continues it)."""
    from .._kernel import codes as C
    from .._kernel import layout as L

    G = np.zeros(L.NG)
    G[L.G_RTOL], G[L.G_TEND], G[L.G_MAXSTEPS], G[L.G_INIT], G[L.G_SSTOL] = rtol, t_end, max_steps, init, 1e-6
    if H is None:
        H = eng.new_memory()
    out_t = np.asarray(out_t, float)
    md = np.full((out_t.size, eng.NC), np.nan)
    R = np.empty(eng.NR)
    tw = np.zeros(0) if tw is None else tw
    tT = np.zeros(0) if tT is None else tT
    eng.integrate_memory(P, tw, tT, np.zeros(eng.NS), C.AUTO, G, out_t, out_y, out_o, md, R, H)
    return R, md, H


def _log(H, nc):
    from .._kernel.history import event_log

    return event_log(H, nc)


def register_delay(model: DelayModel) -> DelayModel:
    from . import register

    return register(model)


def run_delay(cfg, t_out, *, initial=None, max_events=MAX_EVENTS):
    """Run a delay model's config, recording at ``t_out`` (s). Returns ``(Y, O, M, events, res)``:
    states, outputs, reported modes at the output times, the event log ``(times, kind, modes
    after)``, and the summary (``DelayEngine.run``: status, t, steps, events, breaking points, …)."""
    model = cfg.spec
    eng = model.dde()
    p = cfg.params
    P = model.pack(p, 1)[0][0]
    duration = float(cfg.get("simulation.duration"))
    kind = 2 if (initial or cfg.get("simulation.initial")) == "equilibrium" else 1
    G = np.array([cfg.get("simulation.rtol"), duration, 20_000_000, kind, duration / 20.0])
    n = len(t_out)
    nc = len(model.mode_names)
    Y, O, M = np.full((n, eng.NS), np.nan), np.full((n, eng.NOUT), np.nan), np.zeros((n, nc), np.int64)
    ev_t, ev_e, ev_m = np.full(max_events, np.nan), np.zeros(max_events, np.int64), np.zeros((max_events, nc), np.int64)
    res = np.zeros(eng.NR)
    eng.run(P, G, np.asarray(t_out, float), Y, O, M, ev_t, ev_e, ev_m, res)
    k = min(int(res[3]), max_events)
    return Y, O, M, (ev_t[:k], ev_e[:k], ev_m[:k]), res


def _fractions(ev, t0, t1, col, value):
    """Share of [t0, t1] that contact ``col`` spent in mode ``value``, from the exact event log."""
    times, _, modes = ev
    edges = np.append(times, np.inf)
    total = 0.0
    for i in range(times.size):
        a, b = max(edges[i], t0), min(edges[i + 1], t1)
        if b > a and modes[i, col] == value:
            total += b - a
    return total / (t1 - t0) if t1 > t0 else math.nan


def delay_summary(model, ev, t, w, res, *, stuck=(0, 0), lifted=(1, 2), window=0.5) -> dict:
    """The steady-state metrics of a delay run over its last ``window`` share of time: ``regime``
    (``bit bounce`` if the bit lifts off, ``stick-slip`` if it sticks, ``stuck``, ``steady`` if no
    switch happens and the bit speed varies by less than 1e-6 of its mean, else ``oscillating``),
    ``period`` (mean time between breakaways), ``stick_fraction``, ``bounce_fraction`` (exact, from
    the event log) and the bit-speed statistics and severity of the sampled output."""
    from ..metrics import severity

    status = DELAY_STATUS[int(res[0])]
    t1 = float(res[1])
    t0 = t1 * (1.0 - window)
    keep = (t >= t0) & np.isfinite(w)
    out = {"status": status, "stick_fraction": _fractions(ev, t0, t1, *stuck),
           "bounce_fraction": _fractions(ev, t0, t1, *lifted)}
    wk = w[keep]
    wmax, wmin, wmean = (float(f(wk)) if wk.size else math.nan for f in (np.max, np.min, np.mean))
    times, fn, modes = ev
    late = times > t0
    breaks = times[late & (fn == stuck[0]) & (modes[:, stuck[0]] != stuck[1])]
    if status.startswith("failed"):
        regime = "unknown"
    elif out["bounce_fraction"] > 0:
        regime = "bit bounce"
    elif out["stick_fraction"] >= 1.0:
        regime = "stuck"
    elif out["stick_fraction"] > 0:
        regime = "stick-slip"
    elif not late.any() and wk.size and wmax - wmin <= 1e-6 * abs(wmean):
        regime = "steady"
    else:
        regime = "oscillating"
    period = float(np.mean(np.diff(breaks))) if breaks.size > 1 else math.nan
    periodic = breaks.size > 3 and np.ptp(np.diff(breaks[-4:])) <= 1e-3 * period
    if not status.startswith("failed"):
        status = "converged" if regime in ("steady", "stuck") or periodic else "not converged"
    out.update({"status": status, "regime": regime, "period": period if regime in ("stick-slip", "bit bounce") else math.nan,
                "bit_speed_max": wmax, "bit_speed_min": wmin, "bit_speed_mean": wmean,
                "severity": float(severity("steady" if regime == "steady" else "stick-slip", wmax, wmin, wmean))
                if regime not in ("unknown", "stuck") else math.nan})
    return out


def memory_dataset(cfg, t, Y, O, md, R, H):
    """The dataset of one run of a model with memory (:func:`stickslip.simulate` ran it on the
    engine: states ``Y``, outputs ``O``, contact modes ``md`` at the times ``t``, summary ``R``, memory
    ``H``): kind ``run``, with the event log on dimension ``event`` (``event_time``, ``event_kind``,
    and the modes after each switch) and the steady-state metrics as ``steady_*`` attributes."""
    import xarray as xr

    from ..io import tag

    model, p = cfg.spec, cfg.params
    M, ev, res = reported(model, R, md, H)
    info = {v.name: v for v in model.dataset_variables}
    data = {k: (("time",), v, {"units": info[k].units, "long_name": info[k].long_name})
            for k, v in model.variables(p, Y, O, M).items()}
    times, fn, modes = ev
    names = np.array(["initial", *model.events], dtype=object)[fn + 1].astype(str)
    data["event_time"] = (("event",), times, {"units": "s", "long_name": "time of each switch (located)"})
    data["event_kind"] = (("event",), names, {"long_name": "switching function (initial: the starting modes)"})
    for c, name in enumerate(model.mode_names[:modes.shape[1]]):
        data[f"event_{name}"] = (("event",), modes[:, c], {"long_name": f"{name.replace('_', ' ')} after the switch"})
    ds = xr.Dataset(data, coords={"time": ("time", t, {"units": "s", "long_name": "time"})})
    ds.attrs.update({"model": cfg.model, "config": cfg.to_toml(), "rtol": float(cfg.get("simulation.rtol"))})
    ds.attrs.update(model.attrs(p))
    summary = delay_summary(model, ev, t, ds["bit_speed"].values, res)
    ds.attrs.update({f"steady_{k}" if k != "status" else k: v for k, v in summary.items()})
    ds.attrs.update({"steady_start": float(res[1]) * 0.5, "n_steps": int(res[2]),
                     "n_breaking_points": int(res[4]), "least_delay": float(res[6])})
    return tag(ds, "run")


def _point(base, changes):
    """One sweep point of a delay model: its summary (the keys of :data:`stickslip.sweep.runner.OUTPUTS`)."""
    from ..errors import StickSlipError

    try:
        cfg = base.replace(changes) if changes else base
        duration, dt = float(cfg.get("simulation.duration")), float(cfg.get("simulation.output_step"))
        t = np.arange(math.ceil(0.5 * duration / dt), math.floor(duration / dt * (1 + 1e-12)) + 1) * dt
        Y, O, M, ev, res = run_delay(cfg, t)
    except StickSlipError as exc:
        return {"status": f"failed: {exc}", "regime": "unknown"}
    omega = cfg.spec.variables(cfg.params, Y, O, M)["bit_speed"]
    out = delay_summary(cfg.spec, ev, t, omega, res)
    out["time_to_steady"] = 0.5 * float(res[1])
    return out


def run_points_delay(base, points, *, initial="rest", chains=None, start=None) -> dict:
    """:func:`stickslip.sweep.runner.run_points` for a delay model: every point from its config's own
    ``simulation.initial`` (rest, or steady drilling), on threads. No continuation along a sweep:
    the state of a delay model is its history, which a chain does not carry (refused)."""
    from concurrent.futures import ThreadPoolExecutor

    from ..sweep.runner import OUTPUTS
    from ..sweep.threads import n_threads

    if chains is not None or (start is not None and any(s is not None for s in start)):
        raise ConfigError("initial", f"model '{base.model}' has memory (a history), which sweeps do not carry "
                                     "from point to point: sweep it with initial 'rest' (each point from "
                                     "its config's simulation.initial)")
    base.spec.engine  # compile (or load) once, before the threads
    with ThreadPoolExecutor(max_workers=n_threads()) as pool:
        rows = list(pool.map(lambda ch: _point(base, ch), points))
    n = len(points)
    out = {k: (np.array([r.get(k, "") for r in rows], dtype=object).astype(str) if k in ("regime", "status")
               else np.array([float(r.get(k, math.nan)) for r in rows])) for k in OUTPUTS}
    out["final_state"] = np.full((n, 0), np.nan)
    out["final_mode"] = np.full(n, np.nan)
    return out


def refuse_delay_model(cfg, what: str):
    """Raise the one-line refusal of an analysis that does not carry a delay model's history."""
    reason = getattr(cfg.spec, "refusal", "")
    if reason:
        raise ConfigError("model", f"{what} does not apply to model '{cfg.model}': {reason}")
