"""Result datasets plot and save themselves through the ``ds.stickslip`` accessor."""

import matplotlib

matplotlib.use("Agg")

import stickslip as ss  # noqa: E402
from stickslip.io import load_dataset  # noqa: E402


def test_run_plots_and_saves_itself(full_scale_path, tmp_path):
    ds = ss.simulate(ss.load_config(full_scale_path).replace({"simulation.duration": 30.0}))
    assert ds.stickslip.kind == "run"
    paths = ds.stickslip.plot(tmp_path / "run")
    assert [p.name for p in paths] == ["run_timeseries.png", "run_phase.png", "run_friction.png"]
    back = load_dataset(ds.stickslip.save(tmp_path / "run.nc"))
    assert back.stickslip.kind == "run"


def test_sweeps_and_sensitivity_know_their_kind(full_scale_path, tmp_path):
    bif = ss.bifurcation(full_scale_path, "top_drive.speed", "40rpm:200rpm:5", progress=False)
    assert bif.stickslip.kind == "bifurcation"
    bif.stickslip.plot(tmp_path / "bif.png")
    assert (tmp_path / "bif.png").stat().st_size > 10_000
    mp = ss.stick_slip_map(full_scale_path, x=("top_drive.speed", "40rpm:200rpm:3"),
                           y=("bit.wob", "50kN:150kN:3"), progress=False)
    assert mp.stickslip.kind == "map"
    mp.stickslip.plot(tmp_path / "map.png")
    assert (tmp_path / "map.png").exists()
    sens = ss.sensitivity(full_scale_path, params={"bit.wob": ("80 kN", "120 kN"), "top_drive.speed": ("40 rpm", "80 rpm")},
                          output="bit_speed_max", method="morris", n=4, seed=1)
    assert sens.stickslip.kind == "sensitivity"
    sens.stickslip.plot(tmp_path / "sens.png")
    assert (tmp_path / "sens.png").exists()
