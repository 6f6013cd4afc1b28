"""Independent references for the multi-section string: scipy's DOP853, event-driven, written again
from the equations of motion (no kernel or ``stickslip.system`` function; only parameter values from
``load_config(...).params`` and the config). :func:`reference_run`: a Z-Torque or PI top drive, exact
stick/slip at the bit, no wall contact. :func:`wall_node_run`: exact Coulomb wall contact on one
inner node (stick/slip events there), top speed imposed, the bit free.

Nodes 0 (top) … N (bit), elements e = 0 … N−1 between nodes e and e+1; no wall contact::

    τ_e = k_e x_e + c_e (ω_e − ω_{e+1}),   x_e' = ω_e − ω_{e+1}
    J_0 ω_0' = T − (C_top + d_0) ω_0 − τ_0
    J_i ω_i' = τ_{i−1} − τ_i − d_i ω_i                       (0 < i < N)
    J_N ω_N' = τ_{N−1} − (d_N + C_bit) ω_N − s T_dyn(|ω_N|)   (slipping in direction s; stuck: ω_N = 0)

Top drive (Dwars et al. 2015, as docs/controllers.md states it), with ``e = W − ω_0`` and the measured
torque ``τ_0``: ``e_m = e − (τ_0 − z_2)/ζ``, ``T_c = kp e_m + ki z_1``, ``T = clip(T_c, ±T_max)``,
``z_1' = e_m + (T − T_c)/kp`` (back-calculation anti-windup), ``z_2' = (τ_0 − z_2)/τ_f``. A PI is the
same without the torque feedback (1/ζ = 0). State ``(φ_bit, x_0 … x_{N−1}, ω_0 … ω_N, z_1, z_2)``.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.integrate import solve_ivp

import stickslip
from reference import _friction, missed_stop


def _drive(cfg, p):
    """(kp, ki, 1/ζ, τ_f, T_max) of a pi / z_torque drive, read from the record and the config."""
    g = p.drive.gains
    inv_zeta = 1.0 / g["impedance"] if p.top_mode == "z_torque" else 0.0
    tf = g.get("torque_filter_time", 1.0)
    return g["kp"], g["ki"], inv_zeta, tf, cfg.get("top_drive.max_torque", math.inf)


def make_rhs(cfg):
    """rhs(s)(t, y) of the string in bit mode s (0 stuck, ±1 slipping), and the stuck bit's torque."""
    p = cfg.params
    n = int(p.elements)
    k, c = np.ravel(p.stiffness), np.ravel(p.structural_damping)
    J, d = np.ravel(p.node_inertia), np.ravel(p.mud_damping)
    kp, ki, iz, tf, tmax = _drive(cfg, p)
    W, Ctop, Cbit = p.surface_speed, p.top_damping, p.bit_damping
    _, tdyn = _friction(p.friction)

    def rhs_for(s):
        def rhs(t, y):
            x, w, z1, z2 = y[1:n + 1], y[n + 1:2 * n + 2], y[2 * n + 2], y[2 * n + 3]
            tau = k * x + c * (w[:-1] - w[1:])
            e_m = (W - w[0]) - (tau[0] - z2) * iz
            tc = kp * e_m + ki * z1
            T = min(max(tc, -tmax), tmax)
            dw = np.empty(n + 1)
            dw[0] = (T - (Ctop + d[0]) * w[0] - tau[0]) / J[0]
            dw[1:n] = (tau[:-1] - tau[1:] - d[1:n] * w[1:n]) / J[1:n]
            dw[n] = 0.0 if s == 0 else (tau[-1] - (d[n] + Cbit) * w[n] - s * tdyn(abs(w[n]))) / J[n]
            dz1 = e_m + ((T - tc) / kp if kp > 0 else 0.0)
            return np.concatenate([[0.0 if s == 0 else w[n]], w[:-1] - w[1:], dw, [dz1, (tau[0] - z2) / tf]])
        return rhs

    def hold(y):  # torque the stuck bit holds (ω_N = 0)
        return k[-1] * y[n] + c[-1] * y[2 * n]

    return rhs_for, hold, n


def reference_run(config, t_eval, *, rtol=1e-12):
    """Event-driven DOP853 run from rest, sampled at ``t_eval``: ``(states (m, 2N+4), bit modes (m,))``."""
    cfg = stickslip.load_config(config)
    Ts, _ = _friction(cfg.params.friction)
    rhs_for, hold, n = make_rhs(cfg)
    y = np.zeros(2 * n + 4)
    s = 0 if abs(hold(y)) <= Ts else int(np.sign(hold(y)))
    scale = max(abs(cfg.params.surface_speed), 1.0)
    atol = rtol * np.concatenate([[1.0], np.full(n, Ts / float(cfg.params.series_stiffness)),
                                  np.full(n + 1, scale), [1.0, Ts]])
    return _event_driven(rhs_for, lambda s: hold, Ts, 2 * n + 1, y, s, t_eval, rtol, atol)


# ------------------------------------------------------------------ exact wall contact on one node
def _wall_node_rhs(p, j, s):
    """rhs(t, y) of the string with the top speed imposed, the bit free (no bit friction) and exact
    Coulomb wall contact on node ``j`` only, in its mode s (0 stuck: ω_j = 0; ±1 slipping).
    State ``(x_0 … x_{N−1}, ω_1 … ω_N)``; and the torque the stuck node holds, ``τ_{j−1} − τ_j``."""
    n = int(p.elements)
    k, c = np.ravel(p.stiffness), np.ravel(p.structural_damping)
    J, d = np.ravel(p.node_inertia), np.ravel(p.mud_damping)
    W, Cbit, wd = float(p.surface_speed), float(p.bit_damping), float(np.ravel(p.wall_dynamic)[j])

    def torques(y):
        w = np.concatenate([[W], y[n:]])
        return w, k * y[:n] + c * (w[:-1] - w[1:])

    def rhs(t, y):
        w, tau = torques(y)
        dw = np.zeros(n + 1)
        dw[1:n] = (tau[:-1] - tau[1:] - d[1:n] * w[1:n]) / J[1:n]
        dw[n] = (tau[-1] - (d[n] + Cbit) * w[n]) / J[n]
        dw[j] = 0.0 if s == 0 else dw[j] - s * wd / J[j]
        return np.concatenate([w[:-1] - w[1:], dw[1:]])

    def hold(y):
        _, tau = torques(y)
        return tau[j - 1] - tau[j]

    return rhs, hold, n


def wall_node_run(config, j, t_eval, *, rtol=1e-11):
    """Event-driven DOP853 run from rest of a string whose only friction is exact Coulomb wall contact
    on the inner node ``j`` (static ``wall_static[j]``, sliding ``wall_dynamic[j]``), top speed imposed:
    ``(node speeds ω_0 … ω_N at t_eval (m, N+1), modes of node j (m,))``."""
    p = stickslip.load_config(config).params
    assert p.top_mode == "speed" and 0 < j < int(p.elements)
    ws = float(np.ravel(p.wall_static)[j])
    assert np.sum(p.wall_static) == ws, "the wall contact must sit on node j alone"
    n = int(p.elements)
    scale = max(abs(float(p.surface_speed)), 1e-3)
    atol = rtol * np.concatenate([np.full(n, ws / float(p.series_stiffness)), np.full(n, scale)])
    Y, modes = _event_driven(lambda s: _wall_node_rhs(p, j, s)[0], lambda s: _wall_node_rhs(p, j, s)[1], ws,
                             n + j - 1, np.zeros(2 * n), 0, t_eval, rtol, atol)
    return np.concatenate([np.full((Y.shape[0], 1), float(p.surface_speed)), Y[:, n:]], axis=1), modes


def _event_driven(rhs_for, hold_for, limit, iw, y, s, t_eval, rtol, atol):
    """The exact stick/slip loop of both references: DOP853 in mode s (0 stuck, ±1 slipping) of the
    one node whose speed is ``y[iw]``, to the next switch (stuck: |torque held| reaches ``limit``;
    slipping: the speed reaches 0), then the new mode. ``(states at t_eval (m, len(y)), modes (m,))``."""
    t_eval = np.asarray(t_eval, float)
    t, out, modes = 0.0, [], []
    while t < t_eval[-1]:
        hold = hold_for(s)
        if s == 0:
            def switch(t, y):
                return abs(hold(y)) - limit
            switch.direction = 1
        else:
            def switch(t, y, s=s):
                return s * y[iw]
            switch.direction = -1
        switch.terminal = True
        events = [switch]
        if s != 0:
            def trough(t, y, s=s, rhs=rhs_for(s)):  # a shallow dip below zero: see reference.missed_stop
                return s * rhs(t, y)[iw]
            trough.terminal, trough.direction = False, 1
            events.append(trough)
        sol = solve_ivp(rhs_for(s), (t, t_eval[-1]), y, method="DOP853", rtol=rtol, atol=atol, events=events,
                        dense_output=True)
        assert sol.status >= 0, sol.message
        stopped = sol.status == 1
        t_stop = sol.t_events[0][0] if stopped else sol.t[-1]
        t_miss = missed_stop(sol, s, t_stop, iw=iw, k=1) if s != 0 else None
        if t_miss is not None:
            stopped, t_stop = True, t_miss
            sol.t_events[0], sol.y_events[0] = np.array([t_miss]), sol.sol(t_miss)[None, :]
        take = t_eval[(t_eval >= t) & (t_eval <= t_stop)] if not out else t_eval[(t_eval > t) & (t_eval <= t_stop)]
        out.append(sol.sol(take).T)
        modes.append(np.full(take.size, s))
        y = sol.y_events[0][0].copy() if stopped else sol.y[:, -1]
        if stopped and s == 0:
            s = int(np.sign(hold(y)))
        elif stopped:
            y[iw] = 0.0
            s = 0 if abs(hold(y)) <= limit else int(np.sign(hold(y)))
        t = t_stop
    return np.concatenate(out), np.concatenate(modes)
