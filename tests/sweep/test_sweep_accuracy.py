"""Accuracy of the sweep engine: a closed-form bifurcation, and an independent scipy reference.

The reference is the project's one verification reference, tests/reference.py: written again from
the equations of motion (paper eq. 1 and 8–9 in the package's physical form), sharing no code with
the compiled kernel: scipy's DOP853 at rtol 1e-12 with terminal events at every stick/slip switch
and the maxima of the bit speed located as events.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from conftest import coulomb_cycle
from reference import last_cycle, reference_run
from scipy.optimize import brentq

import stickslip
from stickslip.models.drill_string import DrillString
from stickslip.sweep.bifurcation import bifurcation
from stickslip.sweep.runner import run_points

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
FULL = EXAMPLES / "full_scale.toml"
RIG = EXAMPLES / "test_rig.toml"
RPM = math.pi / 30.0


# ------------------------------------------------------------------ closed form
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
    exact = [coulomb_cycle(k, J1, Ts, Td, r * RPM) for r in rpm]
    peak, period, stick = (np.array([c[key] for c in exact]) for key in ("peak", "period", "stick"))
    np.testing.assert_allclose(ds.bit_speed_max.values, peak, rtol=1e-6)
    np.testing.assert_allclose(ds.period.values, period, rtol=1e-6)
    np.testing.assert_allclose(ds.stick_fraction.values, stick / period, rtol=1e-6)
    np.testing.assert_allclose(ds.bit_speed_mean.values, np.array(rpm) * RPM, rtol=1e-6)
    assert np.all(np.abs(ds.bit_speed_min.values) <= 1e-9)
    # the bifurcation itself: the peak grows with the RPM (monotone, as the closed form)
    assert np.all(np.diff(ds.bit_speed_max.values) > 0)


# ------------------------------------------------------------------ independent reference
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
    ref = last_cycle(reference_run(cfg, t_end))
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


def test_each_point_keeps_its_own_max_time():
    """The simulated-time limit is per point: a batch mixing short and long limits honours both."""
    pts = [{"simulation.max_time": 5.0}, {"simulation.max_time": 300.0}, {"simulation.max_time": 5.0}]
    r = run_points(FULL, pts)
    assert list(r["status"]) == ["not converged", "converged", "not converged"]
    assert r["regime"][1] == "stick-slip"
