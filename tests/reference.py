"""An independent reference: scipy's DOP853 at tight tolerance with terminal events per mode.

Written from the paper's equations, sharing no code with the kernel, to check it.
"""

import math

import numpy as np
from scipy.integrate import solve_ivp


def friction_dyn(p, w):
    f = p["friction"]
    if f["law"] == "pavone":
        return f["wob"] * f["radius"] * (f["muc"] + (f["mus"] - f["muc"]) * math.exp(-f["gamma"] * abs(w)))
    return f["Td"]


def static_limit(p):
    f = p["friction"]
    return f["wob"] * f["radius"] * f["mus"] if f["law"] == "pavone" else f["Ts"]


def reference_run(p, t_end, t_eval, y0=None):
    """p: dict with k, J1, J2, C1, Cs, C2, top ('torque'|'speed'|'pi'|'motor'), T2, W, kp, ki,
    R, L, ke, kT, Tf, V, friction. State: phi1, phi2, w1, w2, e. Returns (t, Y, modes) at t_eval."""
    Ts = static_limit(p)

    def top_torque(y, st):
        if p["top"] == "torque":
            return p["T2"]
        if p["top"] == "pi":
            return p["kp"] * (p["W"] - y[3]) + p["ki"] * y[4]
        if p["top"] == "motor":
            return p["kT"] * y[4]
        return p["C2"] * y[3] + st

    def f(t, y, mode):
        phi1, phi2, w1, w2, e = y
        st = p["k"] * (phi2 - phi1) + p["Cs"] * (w2 - w1)
        d = np.zeros(5)
        if mode == 0:
            d[0] = 0.0
            d[2] = 0.0
        else:
            d[0] = w1
            d[2] = (st - p["C1"] * w1 - mode * friction_dyn(p, w1)) / p["J1"]
        if p["top"] == "speed":
            d[1] = p["W"]
            return d
        d[1] = w2
        d[3] = (top_torque(y, st) - p["C2"] * w2 - st - p.get("Tf", 0.0)) / p["J2"]
        if p["top"] == "pi":
            d[4] = p["W"] - w2
        elif p["top"] == "motor":
            d[4] = (p["V"] - p["R"] * e - p["ke"] * w2) / p["L"]
        return d

    def hold(y):
        return p["k"] * (y[1] - y[0]) + p["Cs"] * y[3]

    y = np.zeros(5) if y0 is None else np.array(y0, float)
    if p["top"] == "speed" and y0 is None:
        y[3] = p["W"]
    mode = 0 if abs(hold(y)) <= Ts else int(np.sign(hold(y)))
    t = 0.0
    ts, ys, ms = [], [], []
    while t < t_end:
        if mode == 0:
            ev = lambda t, y, m=mode: abs(hold(y)) - Ts
            ev.direction = 1
        else:
            ev = lambda t, y, m=mode: m * y[2]
            ev.direction = -1
        ev.terminal = True
        sel = t_eval[(t_eval >= t) & (t_eval <= t_end)]
        sol = solve_ivp(f, (t, t_end), y, method="DOP853", rtol=1e-12, atol=1e-12, args=(mode,),
                        events=ev, dense_output=True)
        t_stop = sol.t_events[0][0] if sol.status == 1 else t_end
        sel = sel[sel <= t_stop] if sol.status == 1 else sel
        if sel.size:
            ts.append(sel)
            ys.append(sol.sol(sel).T)
            ms.append(np.full(sel.size, mode))
        y = sol.y_events[0][0].copy() if sol.status == 1 else sol.y[:, -1]
        t = t_stop
        if sol.status != 1:
            break
        # switch
        if mode == 0:
            mode = int(np.sign(hold(y)))
        else:
            y[2] = 0.0
            mode = 0 if abs(hold(y)) <= Ts else int(np.sign(hold(y)))
        t_eval = t_eval[t_eval > t]
    T = np.concatenate(ts)
    Y = np.concatenate(ys)
    M = np.concatenate(ms)
    _, idx = np.unique(T, return_index=True)
    return T[idx], Y[idx], M[idx]


def peaks_and_breakaways(t, w1, modes):
    """Peak values of Ω1 and breakaway times (stuck → slip) from a sampled reference run."""
    brk = t[1:][(modes[:-1] == 0) & (modes[1:] != 0)]
    pk = np.flatnonzero((w1[1:-1] > w1[:-2]) & (w1[1:-1] >= w1[2:])) + 1
    return w1[pk], brk
