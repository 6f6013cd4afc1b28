"""CLI (in process), value specs, datasets on disk, plots, and bad input (one line, exit 2)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from stickslip.cli import main
from stickslip.errors import ConfigError
from stickslip.io import load_dataset
from stickslip.sweep.bifurcation import bifurcation
from stickslip.sweep.maps import stick_slip_map
from stickslip.sweep.values import display_units, parse_spec, sweep_values

FULL = str(Path(__file__).resolve().parents[2] / "examples" / "full_scale.toml")
RIG = str(Path(__file__).resolve().parents[2] / "examples" / "test_rig.toml")
RPM = math.pi / 30.0


# ------------------------------------------------------------------ value specs
def test_specs_with_units():
    np.testing.assert_allclose(parse_spec("20rpm:200rpm:10", "angular_speed", "v"), np.linspace(20, 200, 10) * RPM)
    np.testing.assert_allclose(parse_spec("40kN:160 kN:7", "force", "v"), np.linspace(40e3, 160e3, 7))
    np.testing.assert_allclose(parse_spec("1000:2000:3", "force", "v"), [1000, 1500, 2000])  # bare = SI
    np.testing.assert_allclose(parse_spec("5 kN*m", "torque", "v"), [5000.0])
    np.testing.assert_allclose(parse_spec("10rpm,20rpm,40rpm", "angular_speed", "v"), np.array([10, 20, 40]) * RPM)
    np.testing.assert_allclose(parse_spec("7kN*m:7kN*m:1", "torque", "v"), [7000.0])
    v, dim = sweep_values(FULL, "friction.decay", ["0.5 s/rad", 0.9])
    assert dim == "inverse_angular_speed" and list(v) == [0.5, 0.9]
    assert display_units("angular_speed") == ("rpm", 30 / math.pi)
    assert display_units("force", [40e3])[0] == "kN" and display_units("force", [550.0])[0] == "N"


@pytest.mark.parametrize("key,spec,message", [
    ("top_drive.speed", "20:200rpm:10", "give units on both START and STOP or on neither"),
    ("top_drive.speed", "20rpm:200rpm:0", "NUM must be a positive integer"),
    ("top_drive.speed", "20rpm:200rpm:x", "NUM must be a positive integer"),
    ("top_drive.speed", "20rpm:200rpm", "expected START:STOP:NUM"),
    ("top_drive.speed", "20kN:200kN:3", "expected rad/s"),
    ("top_drive.speed", "20 blorp:30 blorp:3", "cannot read"),
    ("top_drive.sped", "20rpm:200rpm:3", "did you mean 'speed'"),
    ("friction.law", "1:2:3", "not a number"),
    ("friction.speeds", "1:2:3", "not a number"),
    ("rotor.inertia", "1:2:3", "belongs to 'test_rig'"),
    ("top_drive.torque", "5kN*m:20kN*m:4", "has no effect"),  # speed mode: the torque is unused
    ("top_drive.speed", "20rpm,20rpm", "distinct"),
    ("top_drive.speed", "20rpm,40rpm,30rpm", "monotonic"),
])
def test_bad_specs_raise_config_error(key, spec, message):
    with pytest.raises(ConfigError, match=message):
        bifurcation(FULL, key, spec)


def test_bad_python_arguments():
    with pytest.raises(ConfigError, match="initial"):
        bifurcation(FULL, "top_drive.speed", "20rpm:40rpm:2", initial="sideways")
    with pytest.raises(ConfigError, match="must differ"):
        stick_slip_map(FULL, x=("bit.wob", "40kN:60kN:2"), y=("bit.wob", "40kN:60kN:2"))
    with pytest.raises(ConfigError, match="max_time"):
        bifurcation(FULL, "top_drive.speed", "20rpm:40rpm:2", max_time="-1 s")


# ------------------------------------------------------------------ CLI
def test_cli_bifurcation_writes_netcdf_and_plot(tmp_path, capsys):
    out, png = tmp_path / "b.nc", tmp_path / "b.png"
    rc = main(["bifurcation", FULL, "--vary", "top_drive.speed", "--values", "20rpm:200rpm:10", "--initial", "both",
               "-o", str(out), "--plot", str(png)])
    assert rc == 0
    text = capsys.readouterr().out
    assert "bistable (up and down sweeps differ): " in text and "rpm" in text
    assert png.stat().st_size > 10_000 and not (tmp_path / "b.nc.checkpoint").exists()
    ds = load_dataset(out)
    assert ds["regime"].dims == ("branch", "top_drive.speed")
    assert ds["top_drive.speed"].attrs["units"] == "rad/s"
    assert ds.period.attrs["units"] == "s" and ds.bit_speed_max.attrs["units"] == "rad/s"
    assert set(np.unique(ds.regime.values)) <= {"steady", "stick-slip"}
    direct = bifurcation(FULL, "top_drive.speed", "20rpm:200rpm:10", initial="both")
    xr.testing.assert_identical(ds, direct)  # the file round-trips the whole dataset


def test_cli_map_writes_netcdf_and_plot(tmp_path, capsys):
    out, png = tmp_path / "m.nc", tmp_path / "m.png"
    rc = main(["map", FULL, "--x", "top_drive.speed", "40rpm:160rpm:5", "--y", "bit.wob", "60kN:140kN:3",
               "--initial", "both", "-o", str(out), "--plot", str(png), "--set", "damping.top=500 N*m*s/rad"])
    assert rc == 0
    assert "grid points" in capsys.readouterr().out
    ds = load_dataset(out)
    assert ds["regime"].dims == ("branch", "top_drive.speed", "bit.wob") and "bistable" in ds
    assert 'top = "500 N*m*s/rad"' in ds.attrs["config"]
    assert png.stat().st_size > 10_000


def test_cli_map_rig_other_keys(tmp_path):
    out = tmp_path / "r.nc"
    assert main(["map", RIG, "--x", "motor.voltage", "8V:14V:4", "--y", "friction.dynamic_torque",
                 "1.5N*m:2.5N*m:3", "-o", str(out), "--plot", str(tmp_path / "r.png")]) == 0
    ds = load_dataset(out)
    assert ds["motor.voltage"].attrs["units"] == "V" and ds["friction.dynamic_torque"].attrs["units"] == "N*m"
    assert (ds.status == "converged").all()


@pytest.mark.parametrize("argv,message", [
    (["bifurcation", FULL, "--vary", "top_drive.sped", "--values", "20rpm:40rpm:2"], "did you mean 'speed'"),
    (["bifurcation", FULL, "--vary", "top_drive.speed", "--values", "20rpm:40rpm"], "START:STOP:NUM"),
    (["bifurcation", FULL, "--vary", "top_drive.speed", "--values", "20:40rpm:3"], "did you mean '20rpm:40rpm:3'"),
    (["bifurcation", FULL, "--vary", "friction.law", "--values", "1:2:2"], "not a number"),
    (["bifurcation", FULL, "--vary", "top_drive.speed", "--values", "20rpm:40rpm:2", "--resume"], "needs -o"),
    (["bifurcation", "nope.toml", "--vary", "top_drive.speed", "--values", "20rpm:40rpm:2"], "file not found"),
    (["map", FULL, "--x", "top_drive.speed", "20rpm:40rpm:2", "--y", "bit.wob", "40kN:60:2"], "give units on both"),
    (["map", FULL, "--x", "top_drive.speed", "20rpm:40rpm:2", "--y", "bit.wobb", "40kN:60kN:2"], "did you mean 'wob'"),
    (["bifurcation", FULL, "--vary", "bit.wob", "--values", "40kN:60kN:2", "--max-time", "ten"], "simulation.max_time"),
    (["bifurcation", FULL, "--vary", "bit.wob", "--values", "40kN:60kN:2", "--scheduler", "tcp://127.0.0.1:1"],
     "cannot connect"),
])
def test_cli_bad_input_one_line_exit_2(argv, message, capsys, monkeypatch):
    monkeypatch.setattr("stickslip.sweep.distributed.CONNECT_TIMEOUT", "1s")
    assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("stickslip: error: ") and "\n" not in err and message in err, err


def test_cli_refuses_to_overwrite_a_checkpoint(tmp_path, capsys):
    out = tmp_path / "b.nc"
    (tmp_path / "b.nc.checkpoint").mkdir()
    (tmp_path / "b.nc.checkpoint" / "manifest.json").write_text('{"hash": "x", "spec": {}}')
    argv = ["bifurcation", FULL, "--vary", "bit.wob", "--values", "40kN:60kN:2", "-o", str(out)]
    assert main(argv) == 2
    assert "unfinished sweep: rerun with --resume" in capsys.readouterr().err
    assert main(argv + ["--resume"]) == 2
    assert "written for a different sweep" in capsys.readouterr().err


# ------------------------------------------------------------------ plots and progress
def test_plots_in_engineers_units():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from stickslip.plotting.sweeps import plot_bifurcation, plot_map

    b = bifurcation(FULL, "bit.wob", "40kN:200kN:5", initial="both")
    fig, ax = plt.subplots()
    assert plot_bifurcation(b, ax=ax) is fig
    assert ax.get_xlabel() == "weight on bit (kN)" and ax.get_ylabel() == "bit speed after transients (rpm)"
    assert ax.get_xlim()[1] < 300  # kN, not N
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    assert "sweep up: max and min" in labels and "sweep down: max and min" in labels
    plt.close(fig)
    m = stick_slip_map(FULL, x=("top_drive.speed", "40rpm:160rpm:4"), y=("bit.wob", "60kN:140kN:3"), initial="both")
    fig = plot_map(m)
    ax = fig.axes[0]
    assert ax.get_xlabel() == "surface speed (rpm)" and ax.get_ylabel() == "weight on bit (kN)"
    assert ax.get_xlim() == pytest.approx((20.0, 180.0))  # cells centred on 40, 80, 120, 160 rpm
    plt.close(fig)
    with pytest.raises(ValueError, match="2-D"):
        plot_map(b)


def test_progress_bar_on_stderr(capsys):
    bifurcation(FULL, "bit.wob", "40kN:200kN:5", progress=True, block_size=2)
    err = capsys.readouterr().err
    assert "0/5" in err and "pt/s" in err
    bifurcation(FULL, "bit.wob", "40kN:200kN:5", progress=False)
    assert capsys.readouterr().err == ""
