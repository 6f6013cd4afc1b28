"""The simulator against closed forms: the undamped Coulomb cycle and linear natural frequencies."""

import math

import numpy as np
import pytest

import stickslip as ss
from conftest import coulomb_cycle, lumped_coulomb


@pytest.mark.parametrize("rpm", [10.0, 37.0, 60.0, 150.0])
@pytest.mark.parametrize("k,J1,Ts,Td", [(500.0, 400.0, 12e3, 8e3), (2.0, 0.01, 3.0, 2.0)])
def test_undamped_coulomb_cycle_matches_closed_form(k, J1, Ts, Td, rpm):
    v = rpm * math.pi / 30
    exact = coulomb_cycle(k, J1, Ts, Td, v)
    T = exact["period"]
    cfg = lumped_coulomb(k=k, J1=J1, Ts=Ts, Td=Td, rpm=rpm, duration=6 * T, rtol=1e-11)
    cfg["simulation"]["output_step"] = T / 500
    ds = ss.simulate(cfg)
    m = ss.metrics(ds)
    assert m["regime"] == "stick-slip"
    assert m["period"] == pytest.approx(T, rel=1e-6)
    assert m["bit_speed_max"] == pytest.approx(exact["peak"], rel=1e-6)
    assert m["stick_fraction"] * m["period"] == pytest.approx(exact["stick"], rel=1e-6)
    assert m["bit_speed_min"] == 0.0
    # the cycle's mean speed equals the imposed speed (the twist is periodic)
    assert m["bit_speed_mean"] == pytest.approx(v, rel=1e-8)


def test_stick_time_from_samples_matches_closed_form():
    """The sampled ``stuck`` flag and the torque during a stick phase follow the exact solution."""
    k, J1, Ts, Td, rpm = 500.0, 400.0, 12e3, 8e3, 60.0
    v = rpm * math.pi / 30
    exact = coulomb_cycle(k, J1, Ts, Td, v)
    cfg = lumped_coulomb(k=k, J1=J1, Ts=Ts, Td=Td, rpm=rpm, duration=10 * exact["period"])
    cfg["simulation"]["output_step"] = 1e-3
    ds = ss.simulate(cfg)
    tail = ds.where(ds.time > 2 * exact["period"], drop=True)
    frac = float(tail.stuck.mean())
    assert frac == pytest.approx(exact["stick"] / exact["period"], abs=2e-3)
    # while stuck the friction holds the string torque, never above the static limit
    held = tail.bit_torque.where(tail.stuck == 1, drop=True)
    assert float(held.max()) <= Ts * (1 + 1e-9)
    assert float(held.min()) == pytest.approx(2 * Td - Ts, rel=1e-3)
    # while slipping it is the dynamic torque
    sliding = tail.bit_torque.where(tail.stuck == 0, drop=True)
    np.testing.assert_allclose(sliding, Td, rtol=1e-12)


def test_energy_balance_undamped_slip_phase():
    """During slip, ½J1Ω1² + ½k·x² changes only by the work of friction and drive: conservation check."""
    k, J1, Ts, Td, rpm = 500.0, 400.0, 12e3, 8e3, 60.0
    cfg = lumped_coulomb(k=k, J1=J1, Ts=Ts, Td=Td, rpm=rpm, duration=60.0)
    cfg["simulation"]["output_step"] = 1e-3
    ds = ss.simulate(cfg)
    t = ds.time.values
    w1, w2, x, tb = (ds[v].values for v in ("bit_speed", "top_speed", "twist", "bit_torque"))
    E = 0.5 * J1 * w1**2 + 0.5 * k * x**2
    # dE/dt = k x Ω2 (drive power into the spring) − T_bit Ω1
    power = k * x * w2 - tb * w1
    work = np.concatenate([[0.0], np.cumsum(0.5 * (power[1:] + power[:-1]) * np.diff(t))])
    drift = (E - E[0]) - work
    assert np.max(np.abs(drift)) / np.max(E) < 1e-5


def test_linear_natural_frequency_of_free_two_mass_system():
    """Torque mode, no friction torque, no damping: the twist oscillates at ω = √(k (1/J1 + 1/J2))."""
    k, J1, J2 = 500.0, 400.0, 2000.0
    cfg = {
        "model": "drill_string",
        "lumped": {"stiffness": k, "bit_inertia": J1},
        "top_drive": {"mode": "torque", "torque": 1000.0, "inertia": J2},
        # zero friction: a Coulomb law with zero torque; the bit starts slipping at once
        "friction": {"law": "coulomb", "static_torque": 1e-9, "dynamic_torque": 0.0},
        "simulation": {"duration": 60.0, "output_step": 1e-3, "rtol": 1e-11},
    }
    ds = ss.simulate(cfg)
    x = ds.twist.values
    t = ds.time.values
    # exact: x(t) = x_eq (1 − cos ω t), x_eq = T2 J1 / (k (J1 + J2))
    w = math.sqrt(k * (1 / J1 + 1 / J2))
    x_eq = 1000.0 * J1 / (k * (J1 + J2))
    np.testing.assert_allclose(x, x_eq * (1 - np.cos(w * t)), atol=1e-8 * x_eq)


def test_linear_natural_frequency_speed_mode_decay():
    """Speed mode with viscous damping and constant friction: a damped oscillator about equilibrium."""
    k, J1, C1 = 500.0, 400.0, 40.0
    cfg = {
        "model": "drill_string",
        "lumped": {"stiffness": k, "bit_inertia": J1},
        "damping": {"bit": C1},
        "top_drive": {"mode": "speed", "speed": 5.0},
        "friction": {"law": "coulomb", "static_torque": 3000.0, "dynamic_torque": 3000.0},
        "simulation": {"duration": 40.0, "output_step": 1e-3, "rtol": 1e-11, "initial": "rest"},
    }
    ds = ss.simulate(cfg)
    # after breakaway (x = Ts/k) the bit obeys J1 Ω1'' + C1 Ω1' + k Ω1 = k v: damped frequency
    wd = math.sqrt(k / J1 - (C1 / (2 * J1)) ** 2)
    s = ds.where(ds.stuck == 0, drop=True)
    w1 = s.bit_speed.values
    t = s.time.values
    peaks = np.flatnonzero((w1[1:-1] > w1[:-2]) & (w1[1:-1] >= w1[2:])) + 1
    assert len(peaks) >= 3
    assert np.diff(t[peaks]).mean() == pytest.approx(2 * math.pi / wd, rel=1e-3)
    assert ss.metrics(ds)["regime"] == "steady"
