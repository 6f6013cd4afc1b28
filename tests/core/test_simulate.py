"""simulate(): dataset schema, metrics, friction laws, initial states, CLI in-process."""

import math
import tomllib

import numpy as np
import pytest
import xarray as xr

import stickslip as ss
from conftest import lumped_coulomb
from stickslip.cli import main


def test_dataset_schema(full_scale_path):
    ds = ss.simulate(ss.load_config(full_scale_path).replace({"simulation.duration": 30.0}))
    for v in ("bit_angle", "top_angle", "twist", "bit_speed", "top_speed", "bit_torque", "surface_torque", "stuck"):
        assert v in ds and ds[v].dims == ("time",) and "units" in ds[v].attrs
    assert ds.time.attrs["units"] == "s"
    for a in ("stiffness", "bit_inertia", "top_inertia", "bit_damping", "string_damping", "top_damping",
              "stiffness_ratio", "config"):
        assert a in ds.attrs
    np.testing.assert_allclose(ds.twist, ds.top_angle - ds.bit_angle, atol=1e-9)
    assert ss.load_config(__import__("tomllib").loads(ds.attrs["config"])).params.stiffness == ds.attrs["stiffness"]


def test_rig_dataset_has_current(rig_path):
    ds = ss.simulate(ss.load_config(rig_path).replace({"simulation.duration": 2.0}))
    assert "current" in ds and ds.current.attrs["units"] == "A"
    # steady motor: V = R i + ke Ω2 holds on average over the cycle (L di/dt averages out)
    p = ss.load_config(rig_path).params
    tail = ds.sel(time=slice(1.0, None))
    lhs = p.resistance * tail.current.mean() + p.voltage_constant * tail.top_speed.mean()
    assert float(lhs) == pytest.approx(p.voltage, rel=2e-2)


def test_netcdf_round_trip(full_scale_path, tmp_path):
    from stickslip.io import load_dataset, save_dataset

    ds = ss.simulate(ss.load_config(full_scale_path).replace({"simulation.duration": 20.0}))
    path = save_dataset(ds, tmp_path / "run.nc")
    back = load_dataset(path)
    xr.testing.assert_allclose(ds, back)
    assert ss.metrics(back) == ss.metrics(ds)


def test_metrics_window_agrees_with_exact_steady_metrics(full_scale_path):
    cfg = ss.load_config(full_scale_path).replace({"simulation.output_step": 0.001, "simulation.duration": 120.0})
    ds = ss.simulate(cfg)
    exact = ss.metrics(ds)
    sampled = ss.metrics(ds, window=(60.0, 120.0))
    assert sampled["regime"] == exact["regime"] == "stick-slip"
    assert sampled["period"] == pytest.approx(exact["period"], rel=2e-3)
    assert sampled["bit_speed_max"] == pytest.approx(exact["bit_speed_max"], rel=1e-5)
    assert sampled["stick_fraction"] == pytest.approx(exact["stick_fraction"], abs=2e-3)
    assert sampled["bit_speed_mean"] == pytest.approx(exact["bit_speed_mean"], rel=2e-3)
    assert exact["severity"] == pytest.approx((exact["bit_speed_max"] - exact["bit_speed_min"]) / (2 * exact["bit_speed_mean"]))


def test_high_speed_is_steady_and_equilibrium_start_stays(full_scale_path):
    cfg = ss.load_config(full_scale_path).replace({"top_drive.speed": "200 rpm", "simulation.duration": 150.0})
    m = ss.metrics(ss.simulate(cfg))
    assert m["regime"] == "steady" and m["severity"] == 0.0
    assert m["bit_speed_mean"] == pytest.approx(200 * math.pi / 30, rel=1e-6)
    ds = ss.simulate(cfg.replace({"simulation.initial": "equilibrium", "simulation.duration": 20.0}))
    np.testing.assert_allclose(ds.bit_speed, 200 * math.pi / 30, rtol=1e-9)
    assert int(ds.stuck.sum()) == 0


def test_torque_mode_below_half_static_limit_stays_stuck(full_scale_path):
    cfg = ss.load_config(full_scale_path).replace({"top_drive.mode": "torque", "top_drive.torque": "6 kN*m",
                                                    "simulation.duration": 200.0})
    ds = ss.simulate(cfg)
    m = ss.metrics(ds)
    assert m["regime"] == "stuck" and m["stick_fraction"] == 1.0
    assert float(np.abs(ds.bit_speed).max()) == 0.0
    # even the undamped overshoot (twice the torque) stays below the static limit; at rest the stuck
    # bit holds the full surface torque
    assert float(ds.bit_torque[-1]) == pytest.approx(6e3, rel=1e-4)


def test_table_law_reproduces_coulomb():
    a = ss.simulate(lumped_coulomb(rtol=1e-10, duration=60.0))
    tab = lumped_coulomb(rtol=1e-10, duration=60.0)
    tab["friction"] = {"law": "table", "speeds": [0.0, 10.0, 100.0], "torques": [8e3, 8e3, 8e3], "static_torque": 12e3}
    b = ss.simulate(tab)
    np.testing.assert_allclose(a.bit_speed, b.bit_speed, atol=1e-9)


def test_table_law_reproduces_pavone_closely(full_scale_path):
    cfg = ss.load_config(full_scale_path).replace({"simulation.duration": 60.0})
    f = cfg.params.friction
    w = np.linspace(0, 40, 4001)
    tab = cfg.to_dict()
    tab["friction"] = {"law": "table", "speeds": w.tolist(), "torques": f.torque(w).tolist()}
    m1, m2 = ss.metrics(ss.simulate(cfg)), ss.metrics(ss.simulate(tab))
    assert m2["period"] == pytest.approx(m1["period"], rel=1e-4)
    assert m2["bit_speed_max"] == pytest.approx(m1["bit_speed_max"], rel=1e-4)


def test_cli_simulate_writes_outputs(full_scale_path, tmp_path, capsys):
    out = tmp_path / "run.nc"
    rc = main(["simulate", str(full_scale_path), "-o", str(out), "--plot", str(tmp_path / "fig"),
               "--set", "bit.wob=80 kN", "--set", "simulation.duration=60"])
    text = capsys.readouterr().out
    assert rc == 0
    assert "regime" in text and "rpm" in text
    assert out.exists()
    for name in ("timeseries", "phase", "friction"):
        assert (tmp_path / f"fig_{name}.png").stat().st_size > 10_000
    ds = xr.open_dataset(out)
    written = tomllib.loads(ds.attrs["config"])  # the --set values reached the written run's config
    assert written["bit"]["wob"] == "80 kN" and written["simulation"]["duration"] == 60.0
    assert ds.attrs["stickslip_kind"] == "run"
    ds.close()


def test_unstable_equilibrium_start_is_not_called_steady(full_scale_path):
    """Started exactly at the (unstable) equilibrium inside the stick-slip range, the run never
    leaves it without a perturbation: reported as not converged with an unknown regime."""
    cfg = ss.load_config(full_scale_path).replace({"simulation.initial": "equilibrium", "top_drive.speed": "30 rpm",
                                                    "simulation.duration": 60.0})
    ds = ss.simulate(cfg)
    m = ss.metrics(ds)
    assert ds.attrs["status"] == "not converged"
    assert m["regime"] == "unknown" and math.isnan(m["severity"])
    # inside the bistable range the same start is a stable steady state
    m60 = ss.metrics(ss.simulate(cfg.replace({"top_drive.speed": "60 rpm"})))
    assert m60["regime"] == "steady"


def test_output_from_records_the_same_run_from_a_later_time(rig_path):
    """simulate(output_from=T) integrates from t = 0 as always and keeps the outputs from T on:
    the same samples, bit for bit, on the same k·output_step grid."""
    cfg = ss.load_config(rig_path).replace({"simulation.duration": 6.0, "simulation.output_step": 0.001})
    full = ss.simulate(cfg)
    late = ss.simulate(cfg, output_from=4.0005)
    assert late["time"].values[0] == pytest.approx(4.001)
    i = int(np.searchsorted(full["time"].values, late["time"].values[0]))
    assert late.sizes["time"] == full.sizes["time"] - i
    for v in full.data_vars:
        np.testing.assert_array_equal(late[v].values, full[v].values[i:])
    with pytest.raises(ss.ConfigError, match="output_from"):
        ss.simulate(cfg, output_from=7.0)
