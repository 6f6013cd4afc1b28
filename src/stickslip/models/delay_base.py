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

__all__ = ["DelayModel", "register_delay", "memory_dataset", "run_delay", "run_point", "run_points_delay",
           "refuse_delay_model", "DELAY_STATUS", "run_memory"]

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


def run_memory(eng, P, rtol, t_end, max_steps, init, out_t, out_y, out_o, H=None, tw=None, tT=None, y0=None,
               mode0=None):
    """One run of a model with memory on the engine: ``(R, modes, H)`` — the engine's summary, the
    contacts' modes at the output times (NaN where not recorded), and the memory (its history and
    event log; ``H`` given: the run continues it, from ``y0`` and contact 0 in ``mode0`` with
    ``init = INIT_GIVEN``: :mod:`.delay_carry`)."""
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
    y0 = np.zeros(eng.NS) if y0 is None else np.asarray(y0, float)
    eng.integrate_memory(P, tw, tT, y0, C.AUTO if mode0 is None else int(mode0), G, out_t, out_y, out_o, md, R, H)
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
    after)``, and the summary (status, t, steps, events, breaking points, …): :func:`run_point`."""
    Y, O, M, ev, res, _ = run_point(cfg, t_out, initial=initial)
    k = min(ev[0].size, max_events)
    return Y, O, M, tuple(e[:k] for e in ev), res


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


#: the longest cycle recognised, in breakaways (as the engine's MAXLAG for a model without memory)
MAXLAG = 6


def cycle_lag(breaks, tol, maxlag=MAXLAG):
    """The least p ≤ ``maxlag`` for which the intervals between the breakaways ``breaks`` repeat
    with lag p over the last three cycles (each of the p phases varying by at most ``tol`` s across
    them: for p = 1 the last three intervals), or 0. A delay equation's stick-slip is often a
    period-2 or period-4 cycle of breakaways, none of whose periods is the delay."""
    d = np.diff(np.asarray(breaks, float))
    for p in range(1, maxlag + 1):
        if d.size < 3 * p:
            break
        last = d[-3 * p:].reshape(3, p)
        if np.all(np.ptp(last, axis=0) <= tol):
            return p
    return 0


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
    lag = cycle_lag(breaks, 1e-3 * period)
    periodic = lag > 0
    if lag > 1:  # a cycle of `lag` breakaways: its period is their intervals' sum
        period = float(np.sum(np.diff(breaks)[-lag:]))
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
    data.update(_final_variables(cfg, R, H, res))
    ds = xr.Dataset(data, coords={"time": ("time", t, {"units": "s", "long_name": "time"})})
    ds.attrs.update({"model": cfg.model, "config": cfg.to_toml(), "rtol": float(cfg.get("simulation.rtol"))})
    ds.attrs.update(model.attrs(p))
    summary = delay_summary(model, ev, t, ds["bit_speed"].values, res)
    ds.attrs.update({f"steady_{k}" if k != "status" else k: v for k, v in summary.items()})
    ds.attrs.update({"steady_start": float(res[1]) * 0.5, "n_steps": int(res[2]),
                     "n_breaking_points": int(res[4]), "least_delay": float(res[6])})
    return tag(ds, "run")


def run_point(cfg, t_out, *, start=None, initial=None):
    """One run of a delay model's config recording at ``t_out`` (s), from its ``simulation.initial``
    (or ``initial``), or continuing a predecessor: ``start = (state, mode, carried history)``
    (:mod:`.delay_carry`); ``(state, mode, None)``: from that state, with the pre-history the
    model's ``prehistory`` draws through it. Returns ``(Y, O, M, events, res, final)`` as :func:`run_delay`, plus
    ``final``: the run's ``(state, mode, carried history)`` to continue from (None if it failed)."""
    from .._kernel import layout as L
    from .delay_carry import carry, memory_from, start_state

    model = cfg.spec
    eng = model.engine
    P = model.pack(cfg.params, 1)[0][0]
    t_out = np.asarray(t_out, float)
    Y, O = np.full((t_out.size, eng.NS), np.nan), np.full((t_out.size, eng.NOUT), np.nan)
    H = y0 = mode0 = None
    if start is None:
        init = L.INIT_EQUILIBRIUM if (initial or cfg.get("simulation.initial")) == "equilibrium" else L.INIT_REST
    elif start[2] is None:  # a given state, the history the model's prehistory draws through it
        y0, mode0, init = np.asarray(start[0], float).copy(), start[1], L.INIT_GIVEN
    else:
        y0, mode0 = start_state(eng, P, start[0], start[1])
        H, init = memory_from(eng, start[2], model.kernel, P, y0), L.INIT_GIVEN
    R, md, H = run_memory(eng, P, float(cfg.get("simulation.rtol")), float(cfg.get("simulation.duration")),
                          20_000_000, init, t_out, Y, O, H, y0=y0, mode0=mode0)
    mrep, ev, res = reported(model, R, md, H)
    M = np.zeros((t_out.size, mrep.shape[1]), np.int64)
    ok = np.isfinite(md[:, 0])
    M[ok] = mrep[ok]
    final = None
    if int(res[0]) == 0:
        y = R[L.R_Y:L.R_Y + eng.NS].copy()
        final = (y, int(R[L.R_MODE]), carry(model.kernel, P, H, y, float(R[L.R_T])))
    return Y, O, M, ev, res, final


def _final_variables(cfg, R, H, res):
    """A run's end, to continue from (``simulate(cfg, start=ds)``; none if the run failed):
    ``final_state`` (the engine's states), ``final_mode`` (contact 0) and ``final_history`` (the
    carried history, :mod:`.delay_carry`)."""
    from .._kernel import layout as L
    from .delay_carry import carry

    if int(res[0]) != 0:
        return {}
    ns = cfg.spec.engine.NS
    y = np.asarray(R[L.R_Y:L.R_Y + ns], float).copy()
    P = cfg.spec.pack(cfg.params, 1)[0][0]
    C = carry(cfg.spec.kernel, P, H, y, float(R[L.R_T]))
    return {"final_state": (("state",), y, {"long_name": "state at the end of the run (the engine's order)"}),
            "final_mode": ((), int(R[L.R_MODE]), {"long_name": "mode of contact 0 at the end of the run"}),
            "final_history": (("history_row", "history_column"), C,
                              {"long_name": "the history a continuation starts from (stickslip.models.delay_carry)"})}


def start_of(start):
    """``(state, mode, history)`` of a ``start``: a run dataset of a model with memory (its
    ``final_*`` variables), or such a triple."""
    if hasattr(start, "data_vars"):
        if "final_history" not in start:
            raise ConfigError("start", "this run dataset holds no final state and history to continue from "
                                       "(its run failed, or its model has no memory)")
        return (start["final_state"].values, int(start["final_mode"].values), start["final_history"].values)
    try:
        state, mode, hist = start
    except (TypeError, ValueError):
        raise ConfigError("start", "expected a run dataset or (state, mode, history)") from None
    return np.asarray(state, float), int(mode), np.asarray(hist, float)


def _point(base, changes, start=None):
    """One sweep point of a delay model: ``(summary, final)`` — its summary (the keys of
    :data:`stickslip.sweep.runner.OUTPUTS`) over the last half of its run, and its final state and
    history (None if failed).

    A point not converged after ``simulation.duration`` D goes on, up to ``simulation.max_time``
    (default D: no more; a shorter max_time is the run's length), in segments that continue the run exactly (state and history carried)
    and double it each time (D, 2D, 4D … in total): each is the last half of the run so far, and
    is judged whole — a cycle of several breakaways needs three of its periods in view."""
    from ..errors import StickSlipError

    try:
        cfg = base.replace(changes) if changes else base
        duration, dt = float(cfg.get("simulation.duration")), float(cfg.get("simulation.output_step"))
        t_max = cfg.get("simulation.max_time")
        t_max = duration if t_max is None else float(t_max)
        if t_max < duration:  # (a shorter max_time: one segment of that length, as for any model)
            cfg, duration = cfg.replace({"simulation.duration": t_max}), t_max
        initial = None
        if isinstance(start, str):  # a chain's seed: "rest", "equilibrium", or "stable" (steady drilling if stable)
            initial = start if start != "stable" else ("equilibrium" if _stable(cfg) else "rest")
            start = None
        seg, window, elapsed = cfg, 0.5, 0.0
        while True:
            length = float(seg.get("simulation.duration"))
            t = np.arange(math.ceil((1 - window) * length / dt), math.floor(length / dt * (1 + 1e-12)) + 1) * dt
            Y, O, M, ev, res, final = run_point(seg, t, start=start, initial=initial)
            elapsed += float(res[1])
            omega = cfg.spec.variables(cfg.params, Y, O, M)["bit_speed"]
            out = delay_summary(cfg.spec, ev, t, omega, res, window=window)
            more = min(elapsed, t_max - elapsed)
            if out["status"] != "not converged" or final is None or more <= 1e-9 * t_max:
                break
            seg, window, start = cfg.replace({"simulation.duration": more}), 1.0, final
    except StickSlipError as exc:
        return {"status": f"failed: {exc}", "regime": "unknown"}, None
    out["time_to_steady"] = elapsed - window * float(res[1])
    return out, final


def _stable(cfg):
    """Steady drilling exists at the config's operating point and is linearly stable."""
    try:
        return bool(cfg.spec.stability(cfg, boundary=False)["stable"])
    except TypeError:
        return bool(cfg.spec.stability(cfg)["stable"])


def run_points_delay(base, points, *, initial="rest", chains=None, start=None) -> dict:
    """:func:`stickslip.sweep.runner.run_points` for a delay model, on threads: every point from its
    config's own ``simulation.initial`` (rest, or steady drilling), or along ``chains`` from the
    previous point's final state **and history** (:mod:`.delay_carry`; after a failed point, from
    its own initial state). ``start`` (per point, None, a seed string or a predecessor's ``(state,
    mode, history)``) starts a chain's first point. Besides the outputs, ``final_state``,
    ``final_mode``, and for the last point of each chain ``final_history`` /
    ``final_history_offsets`` (the carried histories, ragged: :func:`.delay_carry.pack_ragged`)."""
    from concurrent.futures import ThreadPoolExecutor

    from ..sweep.outputs import OUTPUTS
    from ..sweep.threads import n_threads
    from .delay_carry import pack_ragged

    n = len(points)
    start = [None] * n if start is None else list(start)
    if len(start) != n:
        raise ValueError("start must have one entry per point")
    runs = [[i] for i in range(n)] if chains is None else [list(c) for c in chains]
    eng = base.spec.engine  # compile (or load) once, before the threads

    def chain(idx):
        out, prev = [], start[idx[0]]
        for i in idx:
            row, final = _point(base, points[i], prev)
            out.append((i, row, final))
            prev = final
        return out

    rows, finals = [None] * n, [None] * n
    with ThreadPoolExecutor(max_workers=n_threads()) as pool:
        for done in pool.map(chain, runs):
            for i, row, final in done:
                rows[i], finals[i] = row, final
    out = {k: (np.array([r.get(k, "") for r in rows], dtype=object).astype(str) if k in ("regime", "status")
               else np.array([float(r.get(k, math.nan)) for r in rows])) for k in OUTPUTS}
    out["final_state"] = np.array([f[0] if f is not None else np.full(eng.NS, np.nan) for f in finals]).reshape(n, eng.NS)
    out["final_mode"] = np.array([f[1] if f is not None else np.nan for f in finals], dtype=float)
    last = {c[-1] for c in runs} if chains is not None else set()
    kept = [finals[i][2] if i in last and finals[i] is not None else None for i in range(n)]
    width = next((k.shape[1] for k in kept if k is not None), 0)
    out["final_history"], out["final_history_offsets"] = pack_ragged(kept, width)
    return out


def refuse_delay_model(cfg, what: str, reason: str | None = None):
    """Raise the one-line refusal of an analysis that does not carry a delay model's history (the
    model's ``refusal``, or the analysis' own ``reason``)."""
    if not getattr(cfg.spec, "refusal", ""):
        return
    reason = reason or cfg.spec.refusal
    if reason:
        raise ConfigError("model", f"{what} does not apply to model '{cfg.model}': {reason}")
