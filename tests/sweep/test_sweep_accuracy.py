"""Accuracy of the sweep engine: a closed-form bifurcation, and an independent scipy reference.

The reference below is written again from the equations of motion (paper eq. 1 and 8–9 in the
package's physical form), sharing no code with the compiled kernel: scipy's DOP853 at rtol 1e-12
with terminal events at every stick/slip switch and the maxima of the bit speed located as events.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

import stickslip
from stickslip.params import Coulomb, DrillString
from stickslip.sweep.bifurcation import bifurcation
from stickslip.sweep.runner import run_points

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
FULL = EXAMPLES / "full_scale.toml"
RIG = EXAMPLES / "test_rig.toml"
RPM = math.pi / 30.0


# ------------------------------------------------------------------ closed form
def coulomb_cycle(k, J1, Ts, Td, v):
    w = math.sqrt(k / J1)
    y0 = (Ts - Td) / k
    psi = math.atan2(v / w, y0)
    peak = v + math.sqrt((Ts - Td) ** 2 / (k * J1) + v**2)
    stick = 2.0 * (Ts - Td) / (k * v)
    slip = (math.pi + 2.0 * psi) / w
    return peak, stick + slip, stick


def test_closed_form_coulomb_bifurcation():
    """Undamped Coulomb cycle: peak bit speed and period against the imposed RPM, 1e-6 relative."""
    k, J1, Ts, Td = 500.0, 400.0, 12e3, 8e3
    cfg = {"model": "drill_string", "lumped": {"stiffness": k, "bit_inertia": J1},
           "top_drive": {"mode": "speed", "speed": "60 rpm"},
           "friction": {"law": "coulomb", "static_torque": "12 kN*m", "dynamic_torque": "8 kN*m"},
           "simulation": {"duration": "200 s", "rtol": 1e-10}}
    rpm = [10.0, 25.0, 40.0, 60.0, 90.0, 120.0, 180.0]
    ds = bifurcation(cfg, "top_drive.speed", [f"{r} rpm" for r in rpm])
    assert ds["top_drive.speed"].attrs["units"] == "rad/s"
    np.testing.assert_allclose(ds["top_drive.speed"].values, np.array(rpm) * RPM, rtol=1e-14)
    assert (ds.status == "converged").all() and (ds.regime == "stick-slip").all()
    exact = np.array([coulomb_cycle(k, J1, Ts, Td, r * RPM) for r in rpm])
    np.testing.assert_allclose(ds.bit_speed_max.values, exact[:, 0], rtol=1e-6)
    np.testing.assert_allclose(ds.period.values, exact[:, 1], rtol=1e-6)
    np.testing.assert_allclose(ds.stick_fraction.values, exact[:, 2] / exact[:, 1], rtol=1e-6)
    np.testing.assert_allclose(ds.bit_speed_mean.values, np.array(rpm) * RPM, rtol=1e-6)
    assert np.all(np.abs(ds.bit_speed_min.values) <= 1e-9)
    # the bifurcation itself: the peak grows with the RPM (monotone, as the closed form)
    assert np.all(np.diff(ds.bit_speed_max.values) > 0)


# ------------------------------------------------------------------ independent reference
def reference(config, t_end, rtol=1e-12):
    """Event-driven scipy run from rest; returns breakaways (t, φ1, stuck time), maxima (t, Ω1), final state."""
    cfg = stickslip.load_config(config)
    p = cfg.params
    J1, k, C1, Cs, C2 = p.bit_inertia, p.stiffness, p.bit_damping, p.string_damping, p.top_damping
    f = p.friction
    if isinstance(f, Coulomb):
        Ts = f.static_torque

        def tdyn(w):
            return f.dynamic_torque
    else:
        WR, mus, muc, gam = f.wob * f.radius, f.static_coefficient, f.dynamic_coefficient, f.decay
        Ts = WR * mus

        def tdyn(w):
            return WR * (muc + (mus - muc) * math.exp(-gam * w))
    top = "motor" if not isinstance(p, DrillString) else p.top_mode

    def rhs(t, y, s):
        x, w1, w2, e = y[1], y[2], y[3], y[4]
        ts = k * x + Cs * (w2 - w1)
        d = np.zeros(5)
        if s != 0:
            d[0] = w1
            d[2] = (ts - C1 * w1 - s * tdyn(abs(w1))) / J1
        d[1] = w2 - w1
        if top == "torque":
            d[3] = (p.surface_torque - C2 * w2 - ts) / p.top_inertia
        elif top == "pi":
            d[3] = (p.kp * (p.surface_speed - w2) + p.ki * e - C2 * w2 - ts) / p.top_inertia
            d[4] = p.surface_speed - w2
        elif top == "motor":
            d[3] = (p.torque_constant * e - C2 * w2 - p.friction_torque - ts) / p.top_inertia
            d[4] = (p.voltage - p.resistance * e - p.voltage_constant * w2) / p.inductance
        return d

    def hold(y):
        return k * y[1] + Cs * y[3]

    y = np.zeros(5)
    if top == "speed":
        y[3] = p.surface_speed
    s = 0 if abs(hold(y)) <= Ts else int(np.sign(hold(y)))
    t, stuck_time = 0.0, 0.0
    breaks, maxima = [], []
    wsc = max(abs(getattr(p, "surface_speed", 0.0)), 1.0)
    atol = rtol * np.array([1.0, Ts / k, wsc, wsc, 1.0])
    while t < t_end:
        if s == 0:
            def ev(t, y):
                return abs(hold(y)) - Ts
            ev.terminal, ev.direction = True, 1
            evs = [ev]
        else:
            def ev(t, y, s=s):
                return s * y[2]
            ev.terminal, ev.direction = True, -1

            def acc(t, y, s=s):
                return rhs(t, y, s)[2]
            acc.terminal, acc.direction = False, -1
            evs = [ev, acc]
        sol = solve_ivp(lambda t, y, s=s: rhs(t, y, s), (t, t_end), y, method="DOP853", rtol=rtol, atol=atol,
                        events=evs)
        if s > 0:
            maxima += [(te, ye[2]) for te, ye in zip(sol.t_events[1], sol.y_events[1])]
        if sol.status == 1 and sol.t_events[0].size:
            te, ye = sol.t_events[0][0], sol.y_events[0][0].copy()
            if s == 0:
                stuck_time += te - t
                s = int(np.sign(hold(ye)))
                breaks.append((te, ye[0], stuck_time))
            else:
                ye[2] = 0.0
                s = 0 if abs(hold(ye)) <= Ts else int(np.sign(hold(ye)))
            t, y = te, ye
        else:
            if s == 0:
                stuck_time += sol.t[-1] - t
            t, y = sol.t[-1], sol.y[:, -1]
    return np.array(breaks), np.array(maxima), y


def reference_cycle(config, t_end):
    """Peak, period, mean speed and stick fraction of the last complete stick-slip cycle."""
    b, mx, _ = reference(config, t_end)
    assert len(b) >= 4, "reference: no sustained stick-slip"
    t0, t1 = b[-2, 0], b[-1, 0]
    sel = (mx[:, 0] > t0) & (mx[:, 0] < t1)
    T = t1 - t0
    return {"bit_speed_max": mx[sel, 1].max(), "period": T, "bit_speed_mean": (b[-1, 1] - b[-2, 1]) / T,
            "stick_fraction": (b[-1, 2] - b[-2, 2]) / T}


STICK_SLIP = [  # (config, changes, reference duration s)
    pytest.param(FULL, {"top_drive.speed": "60 rpm"}, 100, id="speed-60rpm-100kN"),
    pytest.param(FULL, {"top_drive.speed": "30 rpm", "bit.wob": "150 kN"}, 120, id="speed-30rpm-150kN"),
    pytest.param(FULL, {"top_drive.mode": "torque", "top_drive.torque": "12 kN*m"}, 200, id="torque-12kNm-100kN"),
    pytest.param(FULL, {"top_drive.mode": "torque", "top_drive.torque": "16 kN*m", "bit.wob": "150 kN"}, 200,
                 id="torque-16kNm-150kN"),
    pytest.param(FULL, {"top_drive.mode": "pi", "top_drive.speed": "40 rpm"}, 150, id="pi-40rpm-100kN"),
    pytest.param(FULL, {"top_drive.mode": "pi", "top_drive.speed": "60 rpm", "bit.wob": "150 kN"}, 150,
                 id="pi-60rpm-150kN"),
    pytest.param(RIG, {}, 20, id="rig-12.8V"),
    pytest.param(RIG, {"motor.voltage": "8 V"}, 20, id="rig-8V"),
]


@pytest.mark.parametrize("path,changes,t_end", STICK_SLIP)
def test_stick_slip_against_reference(path, changes, t_end):
    """Peak bit speed, period, mean speed and stick fraction within 1e-4 of the reference."""
    cfg = stickslip.load_config(path).replace(changes)
    ref = reference_cycle(cfg, t_end)
    out = run_points(cfg, [{}])
    assert out["status"][0] == "converged" and out["regime"][0] == "stick-slip"
    for key, want in ref.items():
        assert out[key][0] == pytest.approx(want, rel=1e-4), key
    assert abs(out["bit_speed_min"][0]) <= 1e-9 * abs(ref["bit_speed_max"])


def equilibrium_speed(cfg):
    """Speed of steady rotation, solved here independently: imposed (speed, PI), or the torque balance."""
    p = cfg.params
    if not isinstance(p, DrillString):  # rig, Coulomb brake: linear balance
        kT, ke, R = p.torque_constant, p.voltage_constant, p.resistance
        return (kT * p.voltage / R - p.friction_torque - p.friction.dynamic_torque) / (
            kT * ke / R + p.bit_damping + p.top_damping)
    if p.top_mode in ("speed", "pi"):
        return p.surface_speed
    f = p.friction
    WR = f.wob * f.radius

    def bal(w):
        return p.surface_torque - (p.bit_damping + p.top_damping) * w - WR * (
            f.dynamic_coefficient + (f.static_coefficient - f.dynamic_coefficient) * math.exp(-f.decay * w))
    return brentq(bal, 1e-6, p.surface_torque / (p.bit_damping + p.top_damping), xtol=1e-14)


STEADY = [
    pytest.param(FULL, {"top_drive.mode": "pi", "top_drive.speed": "80 rpm"}, id="pi-80rpm"),
    pytest.param(FULL, {"top_drive.mode": "pi", "top_drive.speed": "160 rpm"}, id="pi-160rpm"),
    pytest.param(FULL, {"top_drive.speed": "200 rpm"}, id="speed-200rpm"),
    pytest.param(FULL, {"top_drive.speed": "150 rpm"}, id="speed-150rpm"),
    pytest.param(FULL, {"top_drive.mode": "torque", "top_drive.torque": "16 kN*m"}, id="torque-16kNm"),
    pytest.param(RIG, {"motor.voltage": "30 V"}, id="rig-30V"),
]


@pytest.mark.parametrize("path,changes", STEADY)
def test_steady_against_equilibrium(path, changes):
    """A steady point's bit speed equals the speed of steady rotation (solved here independently), 1e-9.

    These include slowly decaying approaches (150 rpm near the jump, the rig at 30 V with two time scales).
    """
    cfg = stickslip.load_config(path).replace(changes)
    out = run_points(cfg, [{}])
    assert out["status"][0] == "converged" and out["regime"][0] == "steady"
    w = equilibrium_speed(cfg)
    for key in ("bit_speed_max", "bit_speed_min", "bit_speed_mean"):
        assert out[key][0] == pytest.approx(w, rel=1e-9), key
    assert out["severity"][0] == 0.0 and math.isnan(out["period"][0])


def test_not_converged_is_reported():
    """A point that cannot reach its steady state in max_time says so (values are the best estimate)."""
    ds = bifurcation(FULL, "top_drive.speed", ["60 rpm", "61 rpm"], max_time="3 s")
    assert list(ds.status.values) == ["not converged", "not converged"]


def test_failed_point_is_reported_not_nan():
    """An invalid point (negative WOB) fails with its reason; its neighbours run."""
    ds = bifurcation(FULL, "bit.wob", ["-10 kN", "100 kN"], initial="up")
    assert ds.status.values[0].startswith("failed: bit.wob") and ds.regime.values[0] == "unknown"
    assert ds.status.values[1] == "converged" and ds.regime.values[1] == "stick-slip"
