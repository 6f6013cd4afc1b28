"""Continuation: the Hopf point against the closed form, the dataset's layout, the CLI."""

import math
from pathlib import Path

import numpy as np
import pytest

import stickslip as ss
from stickslip.cli import main

ROOT = Path(__file__).resolve().parents[2]
FULL = ROOT / "examples" / "full_scale.toml"
VARIABLES = {"branch", "kind", "stable", "top_drive.speed", "bit_speed_max", "bit_speed_min", "bit_speed_mean",
             "period", "stick_fraction", "multiplier", "special_kind", "special_value", "special_branch"}


def critical_speed(p):
    f = p.friction
    return math.log(f.wob * f.radius * (f.static_coefficient - f.dynamic_coefficient) * f.decay
                    / (p.bit_damping + p.string_damping)) / f.decay


@pytest.fixture(scope="module")
def window():
    cfg = ss.load_config(FULL)
    return cfg, ss.continuation(cfg, "top_drive.speed", "30 rpm", "60 rpm")


def test_hopf_point_matches_the_closed_form(window):
    cfg, ds = window
    hopf = ds.special_value.values[ds.special_kind.values == "hopf"]
    assert hopf.size == 1
    assert hopf[0] == pytest.approx(critical_speed(cfg.params), rel=1e-6)


def test_branches_and_their_stability(window):
    cfg, ds = window
    assert set(ds.data_vars) == VARIABLES and set(ds.dims) == {"point", "special"}
    assert ds["top_drive.speed"].attrs["units"] == "rad/s"
    wc = critical_speed(cfg.params)
    w = ds["top_drive.speed"].values
    eq = ds.kind.values == "equilibrium"
    assert (ds.stable.values[eq] == (w[eq] > wc)).all()
    slip = (~eq) & (ds.branch.values == ds.special_branch.values[ds.special_kind.values == "hopf"][0] + 1)
    assert slip.any() and not ds.stable.values[slip].any()  # the subcritical Hopf's orbits: unstable
    assert (w[slip] >= wc * (1 - 1e-9)).all()
    stick = (~eq) & (ds.stick_fraction.values > 0)
    assert stick.any() and ds.stable.values[stick].all()
    assert np.nanmax(ds.multiplier.values[stick]) < 1e-6


def test_dataset_saves_and_plots(window, tmp_path):
    _, ds = window
    path = ds.stickslip.save(tmp_path / "c.nc")
    back = ss.io.load_dataset(path)
    assert back.stickslip.kind == "continuation"
    assert list(back.special_kind.values) == list(ds.special_kind.values)
    import matplotlib

    matplotlib.use("Agg")
    back.stickslip.plot(tmp_path / "c.png")
    assert (tmp_path / "c.png").stat().st_size > 10_000


def test_cli_writes_result_and_plot(tmp_path, capsys):
    out, png = tmp_path / "c.nc", tmp_path / "c.png"
    rc = main(["continuation", str(FULL), "--vary", "top_drive.speed", "--from", "40rpm", "--to", "50rpm",
               "-o", str(out), "--plot", str(png)])
    assert rc == 0 and out.is_file() and png.is_file()
    assert "hopf             top_drive.speed = 44.847142" in capsys.readouterr().out


@pytest.mark.parametrize("argv, field", [
    (["--vary", "top_drive.mode", "--from", "1", "--to", "2"], "top_drive.mode"),
    (["--vary", "top_drive.speed", "--from", "40 kN", "--to", "50rpm"], "--from"),
    (["--vary", "top_drive.speed", "--from", "40rpm", "--to", "40rpm"], "--to"),
])
def test_user_errors_name_the_field(argv, field, capsys):
    assert main(["continuation", str(FULL), *argv]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith(f"stickslip: error: {field}")
