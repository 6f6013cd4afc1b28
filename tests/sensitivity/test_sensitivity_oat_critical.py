"""One-at-a-time curves (the same numbers as the sweep runner) and the critical-speed output."""

from __future__ import annotations

import math

import numpy as np
import pytest

from stickslip import load_config
from stickslip.sensitivity import sensitivity
from stickslip.sweep.runner import run_points

FULL = "full_scale.toml"
RIG = "test_rig.toml"
RPM = math.pi / 30


def test_oat_curves_are_the_runner_outputs():
    params = {"top_drive.speed": ("40 rpm", "200 rpm"), "bit.wob": ("80 kN", "120 kN")}
    ds = sensitivity(FULL, params, output="severity", method="oat", n=5)
    speeds = np.linspace(40, 200, 5) * RPM
    np.testing.assert_allclose(ds.value.sel(param="top_drive.speed"), speeds)
    direct = run_points(FULL, [{"top_drive.speed": float(w)} for w in speeds] + [{}])
    np.testing.assert_allclose(ds.curve.sel(param="top_drive.speed"), direct["severity"][:5], rtol=1e-12)
    assert float(ds.nominal_value) == pytest.approx(direct["severity"][5], rel=1e-12)
    # bifurcation: stick-slip at low speed, steady (severity 0) at 200 rpm
    c = ds.curve.sel(param="top_drive.speed").values
    assert c[0] > 1 and c[-1] == 0
    assert np.all(ds.low_value == ds.curve[:, 0]) and np.all(ds.high_value == ds.curve[:, -1])
    np.testing.assert_allclose(ds.swing, ds.curve.max("level") - ds.curve.min("level"))
    assert ds.attrs["n_samples"] == 11 and ds.sizes["level"] == 5


def test_critical_rpm_brackets_the_end_of_stick_slip():
    ds = sensitivity(FULL, {"bit.wob": ("80 kN", "120 kN")}, output="critical_rpm", method="oat", n=3,
                     rpm_range=("20 rpm", "300 rpm"), rpm_points=15, refine=4)
    assert ds.attrs["critical_key"] == "top_drive.speed" and ds.attrs["output_units"] == "rad/s"
    crit = ds.curve.sel(param="bit.wob").values
    assert np.all(np.diff(crit) > 0)  # more weight on bit → stick-slip persists to higher speeds
    half = (300 - 20) / 14 * RPM / 2**4 / 2
    c0 = float(ds.nominal_value)
    assert 100 * RPM < c0 < 200 * RPM
    r = run_points(FULL, [{"top_drive.speed": c0 - half}, {"top_drive.speed": c0 + half}])
    assert list(r["regime"]) == ["stick-slip", "steady"]


def test_critical_voltage_for_the_rig_and_a_too_narrow_grid():
    ds = sensitivity(RIG, {"friction.static_torque": (2.6, 3.4)}, output="critical_rpm", method="oat", n=3)
    assert ds.attrs["critical_key"] == "motor.voltage" and ds.attrs["output_units"] == "V"
    assert np.all(np.diff(ds.curve.values[0]) > 0)  # a stronger brake needs a higher voltage
    nominal = load_config(RIG).get("motor.voltage")
    assert ds.attrs["rpm_range_low"] == pytest.approx(0.2 * nominal)
    narrow = sensitivity(RIG, {"friction.static_torque": (2.6, 3.4)}, output="critical_rpm", method="oat", n=3,
                         rpm_range=(2.0, 6.0))
    assert narrow.attrs["n_failed"] == 4
    assert all("stick-slip up to the top of rpm_range" in s for s in narrow.sample_status.values)
    assert np.all(np.isnan(narrow.curve.values))
