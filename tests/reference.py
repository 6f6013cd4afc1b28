"""The verification reference: scipy's DOP853 at tight tolerance, event-driven, independent of the kernel.

The one reference integration of the project, used by tests/core/test_reference.py,
tests/sweep/test_sweep_accuracy.py and benchmarks/sweep.py. It is written again from the equations of
motion (paper eq. 1 and 8–9, in the package's physical form) and shares no code with the compiled
kernel: only parameter values are read, from ``stickslip.load_config(...).params`` (the frozen
records ``DrillString`` / ``TestRig``); no kernel or ``stickslip.system`` function is called.

State ``y = (φ1, x, Ω1, Ω2, e)``: bit angle, twist ``x = φ2 − φ1``, bit and top speeds, and a fifth
state ``e``: the integral of the speed error (top drive "pi"), the motor current (the rig), else 0.
With the string torque ``Tst = k x + Cs (Ω2 − Ω1)``:

* bit slipping in direction ``s = ±1``: ``φ1' = Ω1``, ``J1 Ω1' = Tst − C1 Ω1 − s Tdyn(|Ω1|)``;
  stuck (``s = 0``): ``Ω1 = 0``, ``φ1' = 0``, the bit holds ``Tst = k x + Cs Ω2`` up to ``Ts``;
* twist ``x' = Ω2 − Ω1``;
* top: speed ``Ω2 = W``; torque ``J2 Ω2' = T2 − C2 Ω2 − Tst``;
  pi ``J2 Ω2' = kp (W − Ω2) + ki e − C2 Ω2 − Tst``, ``e' = W − Ω2``;
  rig motor ``J2 Ω2' = kT e − C2 Ω2 − Tf − Tst``, ``L e' = V − R e − ke Ω2``;
* friction: coulomb ``Tdyn = Td``; pavone ``Tdyn = WOB R (μc + (μs − μc) exp(−γ|Ω1|))``, ``Ts = WOB R μs``;
  table ``Tdyn`` linear in the speed–torque table (flat beyond it).

Terminal events at every switch: stuck → slipping in the direction of ``Tst`` when ``|Tst|`` reaches
``Ts``; slipping → ``Ω1 = 0``, then stuck if ``|Tst| ≤ Ts``, else slipping the other way. Maxima of
the forward-slipping bit speed are located as (non-terminal) events, ``Ω1'`` crossing zero downward.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.integrate import solve_ivp

import stickslip
from stickslip.models.drill_string import DrillString
from stickslip.models.test_rig import TestRig
from stickslip.params import Coulomb, Pavone


@dataclass
class Reference:
    """A reference run: samples at the requested times, switch events, maxima, final state.

    ``time`` (n,), ``y`` (n, 5) states ``(φ1, x, Ω1, Ω2, e)``, ``mode`` (n,) 0 stuck / ±1 slipping,
    per sample; ``breakaways`` (m, 3) rows ``(t, φ1, cumulative stuck time)`` at every stuck → slip
    switch; ``maxima`` (p, 2) rows ``(t, Ω1)``; ``final`` (5,) and ``final_mode`` at ``t_final``.
    """

    time: np.ndarray
    y: np.ndarray
    mode: np.ndarray
    breakaways: np.ndarray
    maxima: np.ndarray
    final: np.ndarray
    final_mode: int
    t_final: float

    phi1 = property(lambda self: self.y[:, 0])
    twist = property(lambda self: self.y[:, 1])
    phi2 = property(lambda self: self.y[:, 0] + self.y[:, 1])
    bit_speed = property(lambda self: self.y[:, 2])
    top_speed = property(lambda self: self.y[:, 3])
    aux = property(lambda self: self.y[:, 4], doc="fifth state: PI speed-error integral, or motor current")
    current = aux  # the rig's motor current


def _params(config):
    if isinstance(config, (DrillString, TestRig)):
        return config
    return stickslip.load_config(config).params


def _friction(f):
    """(static limit Ts, Tdyn(|Ω1|)) of a friction record."""
    if isinstance(f, Coulomb):
        Td = f.dynamic_torque
        return f.static_torque, lambda w: Td
    if isinstance(f, Pavone):
        WR, mus, muc, gam = f.wob * f.radius, f.static_coefficient, f.dynamic_coefficient, f.decay
        return WR * mus, lambda w: WR * (muc + (mus - muc) * math.exp(-gam * w))
    speeds, torques = np.asarray(f.speeds, float), np.asarray(f.torques, float)  # Table
    return f.static_torque, lambda w: float(np.interp(w, speeds, torques))


def _top(p):
    """top(x, Ω1, Ω2, e) -> (Ω2', e') for the top drive or the rig's motor."""
    k, Cs, C2, J2 = p.stiffness, p.string_damping, p.top_damping, p.top_inertia
    if isinstance(p, TestRig):
        kT, Tf, V, R, ke, L = (p.torque_constant, p.friction_torque, p.voltage, p.resistance,
                               p.voltage_constant, p.inductance)
        return lambda x, w1, w2, e: ((kT * e - C2 * w2 - Tf - k * x - Cs * (w2 - w1)) / J2,
                                     (V - R * e - ke * w2) / L)
    W, T2, kp, ki = p.surface_speed, p.surface_torque, p.kp, p.ki
    if p.top_mode == "speed":
        return lambda x, w1, w2, e: (0.0, 0.0)
    if p.top_mode == "torque":
        return lambda x, w1, w2, e: ((T2 - C2 * w2 - k * x - Cs * (w2 - w1)) / J2, 0.0)
    return lambda x, w1, w2, e: ((kp * (W - w2) + ki * e - C2 * w2 - k * x - Cs * (w2 - w1)) / J2, W - w2)


def reference_run(config, t_end, t_eval=None, *, rtol=1e-12, y0=None) -> Reference:
    """Event-driven DOP853 run of a config (path, dict, ``Config`` or params record) to ``t_end``.

    From rest (the top at the imposed speed in speed mode) unless ``y0 = (φ1, x, Ω1, Ω2, e)``;
    ``t_eval``: times to sample (those in [0, t_end]), sampled from each segment's dense output;
    a sample at a switch belongs to the segment it ends. ``atol = rtol × (1, Ts/k, Ω, Ω, 1)``
    with ``Ω = max(|W|, 1 rad/s)``.
    """
    p = _params(config)
    J1, k, C1, Cs = p.bit_inertia, p.stiffness, p.bit_damping, p.string_damping
    Ts, tdyn = _friction(p.friction)
    top = _top(p)
    W = getattr(p, "surface_speed", 0.0)

    def make_rhs(s):
        if s == 0:
            def rhs(t, y):
                d3, d4 = top(y[1], 0.0, y[3], y[4])
                return [0.0, y[3], 0.0, d3, d4]
        else:
            def rhs(t, y):
                x, w1, w2 = y[1], y[2], y[3]
                d3, d4 = top(x, w1, w2, y[4])
                return [w1, w2 - w1, (k * x + Cs * (w2 - w1) - C1 * w1 - s * tdyn(abs(w1))) / J1, d3, d4]
        return rhs

    def hold(y):  # torque the stuck bit holds
        return k * y[1] + Cs * y[3]

    def after_stop(y):  # mode once the bit speed is zero
        return 0 if abs(hold(y)) <= Ts else int(np.sign(hold(y)))

    if y0 is None:
        y = np.zeros(5)
        if isinstance(p, DrillString) and p.top_mode == "speed":
            y[3] = W
    else:
        y = np.array(y0, float)
    s = int(np.sign(y[2])) if y[2] != 0.0 else after_stop(y)

    wsc = max(abs(W), 1.0)
    atol = rtol * np.array([1.0, Ts / k, wsc, wsc, 1.0])
    # the rig's armature circuit: keep steps near its time constant L/R, so that the dense output
    # between steps resolves the current (long stuck phases otherwise let DOP853 stride over it)
    max_step = np.inf if isinstance(p, DrillString) else 2.0 * p.inductance / p.resistance
    pending = np.array([], float) if t_eval is None else np.asarray(t_eval, float)
    pending = np.sort(pending[(pending >= 0.0) & (pending <= t_end)])
    ts, ys, ms = [], [], []
    t, stuck_time = 0.0, 0.0
    breaks, maxima = [], []
    while t < t_end:
        rhs = make_rhs(s)
        if s == 0:
            def switch(t, y):
                return abs(hold(y)) - Ts
            switch.terminal, switch.direction = True, 1
            events = [switch]
        else:
            def switch(t, y, s=s):
                return s * y[2]
            switch.terminal, switch.direction = True, -1

            def peak(t, y, rhs=rhs):
                return rhs(t, y)[2]
            peak.terminal, peak.direction = False, -1

            def trough(t, y, rhs=rhs, s=s):  # the slipping speed's least values: see _missed_stop
                return s * rhs(t, y)[2]
            trough.terminal, trough.direction = False, 1
            events = [switch, peak, trough]
        sol = solve_ivp(rhs, (t, t_end), y, method="DOP853", rtol=rtol, atol=atol, events=events,
                        dense_output=True, max_step=max_step)
        if sol.status < 0:
            raise RuntimeError(f"reference: DOP853 failed at t = {sol.t[-1]:g} s: {sol.message}")
        stopped = sol.status == 1 and sol.t_events[0].size > 0
        t_stop = sol.t_events[0][0] if stopped else sol.t[-1]
        if s != 0:
            t_miss = missed_stop(sol, s, t_stop, iw=2, k=2)
            if t_miss is not None:
                stopped, t_stop = True, t_miss
                sol.t_events[0], sol.y_events[0] = np.array([t_miss]), sol.sol(t_miss)[None, :]
        if s > 0:
            maxima += [(te, ye[2]) for te, ye in zip(sol.t_events[1], sol.y_events[1]) if te <= t_stop]
        take = pending[pending <= t_stop]
        if take.size:
            pending = pending[take.size:]
            ts.append(take)
            ys.append(sol.sol(take).T)
            ms.append(np.full(take.size, s))
        if s == 0:
            stuck_time += t_stop - t
        if stopped:
            y = sol.y_events[0][0].copy()
            if s == 0:
                s = int(np.sign(hold(y)))
                breaks.append((t_stop, y[0], stuck_time))
            else:
                y[2] = 0.0
                s = after_stop(y)
        else:
            y = sol.y[:, -1]
        t = t_stop
    return Reference(time=_cat(ts, (0,)), y=_cat(ys, (0, 5)), mode=_cat(ms, (0,)).astype(int),
                     breakaways=np.array(breaks).reshape(-1, 3), maxima=np.array(maxima).reshape(-1, 2),
                     final=y, final_mode=s, t_final=t)


def missed_stop(sol, s, t_stop, *, iw, k):
    """The time the slipping speed ``s y[iw]`` first reached zero before ``t_stop`` where the stop
    event missed it, or None. A shallow dip below zero and back within one step shows no sign change
    at the step's ends, so the event function never sees it; the least value of the dip is an event
    of its own (event ``k``: ``s y[iw]'`` crossing zero upwards), and a negative least value means a
    missed stop, then located on the dense output between the last step point still slipping and
    the dip. Shared by the multi-section reference."""
    from scipy.optimize import brentq

    for te in sol.t_events[k]:
        if te > t_stop:
            return None
        if s * sol.sol(te)[iw] < 0.0:
            steps = sol.t[sol.t < te]
            ahead = [tk for tk in steps if s * sol.sol(tk)[iw] > 0.0]
            lo = ahead[-1] if ahead else sol.t[0]
            return brentq(lambda tt: s * sol.sol(tt)[iw], lo, te, xtol=1e-15, rtol=4 * np.finfo(float).eps)
    return None


def _cat(parts, shape):
    return np.concatenate(parts) if parts else np.empty(shape)


def last_cycle(ref: Reference) -> dict:
    """Peak bit speed, period, mean bit speed and stick fraction of the last complete stick-slip cycle.

    The cycle runs between the last two breakaways; at least four are required (sustained stick-slip).
    """
    b, mx = ref.breakaways, ref.maxima
    if len(b) < 4:
        raise AssertionError("reference: no sustained stick-slip")
    t0, t1 = b[-2, 0], b[-1, 0]
    sel = (mx[:, 0] > t0) & (mx[:, 0] < t1)
    T = t1 - t0
    return {"bit_speed_max": float(mx[sel, 1].max()), "period": float(T),
            "bit_speed_mean": float((b[-1, 1] - b[-2, 1]) / T), "stick_fraction": float((b[-1, 2] - b[-2, 2]) / T)}
