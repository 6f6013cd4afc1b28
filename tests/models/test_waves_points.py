"""Sweeps on the wave solver (``dynamics.method = "characteristics"``, models/waves_points.py):
every point is the run ``simulate`` makes of it, summarised the same way; the status is
"converged" only for a sampled steady state or a periodic stick-slip; up/down continuation is
refused in one line."""

import numpy as np
import pytest

import stickslip as ss
from stickslip.sweep.runner import run_points
from test_waves import uniform


def stick_slip_string(speed="30 rpm", duration=120.0):
    """The uniform 2 270-m pipe in speed mode with a Pavone bit on bottom (100 kN): a periodic
    stick-slip at 30 rpm (breakaways every 4.89 s), irregular at 60 rpm (double sticks)."""
    cfg = uniform(bit={"radius": "0.108 m", "wob": "100 kN"}, top_drive={"mode": "speed", "speed": speed},
                  friction={"law": "pavone", "static_coefficient": 0.8, "dynamic_coefficient": 0.5,
                            "decay": "0.9 s/rad"})
    cfg["simulation"] = {"duration": duration, "output_step": 0.01}
    return ss.load_config(cfg)


def test_a_map_point_is_the_simulate_run_of_that_point():
    cfg = stick_slip_string()
    speeds = [30.0, 60.0, 100.0]
    m = ss.stick_slip_map(cfg, x=("top_drive.speed", "30rpm:100rpm:2"), y=("bit.wob", "80kN:100kN:2"))
    assert m.sizes == {"top_drive.speed": 2, "bit.wob": 2}
    for i, rpm in enumerate((30.0, 100.0)):
        for j, wob in enumerate((80e3, 100e3)):
            ds = ss.simulate(cfg.replace({"top_drive.speed": f"{rpm} rpm", "bit.wob": wob}))
            pt = m.isel({"top_drive.speed": i, "bit.wob": j})
            assert str(pt.regime.values) == ds.attrs["steady_regime"] and str(pt.status.values) == ds.attrs["status"]
            for k in ("bit_speed_max", "bit_speed_min", "bit_speed_mean", "period", "stick_fraction", "severity"):
                assert np.array_equal(pt[k].values, ds.attrs[f"steady_{k}"], equal_nan=True), k
    # threads or not, the same numbers
    pts = [{"top_drive.speed": f"{s} rpm"} for s in speeds]
    one = [run_points(cfg, [p]) for p in pts]
    many = run_points(cfg, pts)
    for k in ("bit_speed_max", "period", "severity"):
        assert np.array_equal(many[k], np.concatenate([o[k] for o in one]), equal_nan=True)


def test_status_is_converged_only_for_a_periodic_or_steady_second_half():
    pts = run_points(stick_slip_string(), [{"top_drive.speed": "30 rpm"}, {"top_drive.speed": "60 rpm"}])
    assert list(pts["regime"]) == ["stick-slip", "stick-slip"]
    assert list(pts["status"]) == ["converged", "not converged"]  # 60 rpm: double sticks every few cycles
    assert pts["period"][0] == pytest.approx(4.89, abs=0.01)
    eq = run_points(stick_slip_string(duration=30.0).replace({"bit.wob": 0.0}), [{}], initial="equilibrium")
    assert eq["status"][0] == "converged" and eq["regime"][0] == "steady"


def test_continuation_sweeps_are_refused_in_one_line():
    with pytest.raises(ss.ConfigError, match="up/down continuation needs dynamics.method = 'lumped'"):
        ss.bifurcation(stick_slip_string(duration=10.0), "top_drive.speed", "20rpm:40rpm:3", initial="both")
