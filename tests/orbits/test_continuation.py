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


def _regime_from(cfg, y0):
    """The regime a run of ``cfg`` settles on from the state ``y0`` (the batch engine)."""
    from stickslip._kernel import layout as L
    from stickslip._kernel.codes import regime_name
    from stickslip.system import run_settings
    from stickslip.orbits._flow import point

    pt = point(cfg)
    _, G = run_settings(cfg, stop=True, n=1)
    G[:, L.G_INIT] = L.INIT_GIVEN
    y0 = y0.copy()
    pt.eng.impose(pt.P, y0)  # the new top speed
    R = np.empty((1, pt.eng.NR))
    pt.eng.run_batch(pt.P[None], pt.tw, pt.tT, y0[None], np.array([pt.eng.AUTO]), G, R)
    return regime_name(R[0, L.R_REGIME])


def _stops_again(cfg, y_break):
    """Whether the bit, slipping from the breakaway state, stops again within 1.5 periods (the scipy
    reference, independent of the engine)."""
    from reference import reference_run

    y0 = np.array([0.0, y_break[1], 1e-12, y_break[3], 0.0])
    ref = reference_run(cfg, 10.0, y0=y0, rtol=1e-11)
    return len(ref.breakaways) > 0


def test_stick_slip_ends_where_the_brute_force_engine_loses_it():
    """The speed-driven stick-slip branch ends where its stick phase shrinks to nothing: no fold
    (the stick phase forgets the state, so the orbit is unique at each speed), an end point that is
    a stable orbit that sticks (multiplier 0), located at the exact end to 1e-6 rpm: the scipy
    reference from the breakaway state stops again there and does not 1e-6 rpm above it. (Measured:
    the reference's own end lies 1e-8 to 3e-8 rpm above the located one, at rtol 1e-12 and 1e-13;
    the slip's least speed grazes zero there, changing by 1.5 rad/s per rpm.)"""
    cfg = ss.load_config(FULL)
    ds = ss.continuation(cfg, "top_drive.speed", "140 rpm", "155 rpm")
    assert "fold" not in set(ds.special_kind.values)
    end = ds.special_value.values[ds.special_kind.values == "end"]
    assert end.size == 1 and 149.95 < end[0] * 30 / math.pi < 149.99
    at = ds.isel(point=int(np.argmin(np.abs(ds["top_drive.speed"].values - end[0]) + (ds.kind.values != "periodic"))))
    assert at.stable and at.stick_fraction > 0 and at.multiplier < 1e-6
    wb = cfg.params.friction.wob * cfg.params.friction.radius * cfg.params.friction.static_coefficient
    for w, stops in ((end[0], True), (end[0] + 1e-6 * math.pi / 30, False)):
        c = cfg.replace({"top_drive.speed": w})
        p = c.params
        y_break = [0.0, (wb - p.string_damping * w) / p.stiffness, 0.0, w]
        assert _stops_again(c, y_break) is stops
    below = cfg.replace({"top_drive.speed": end[0] - 0.01 * math.pi / 30})
    orbit = ss.periodic_orbit(below)
    assert orbit.kind == "stick-slip" and orbit.stable
    assert _regime_from(below, orbit.state) == "stick-slip"
    # just past the end, the same state no longer returns to stick-slip
    above = cfg.replace({"top_drive.speed": end[0] + 0.01 * math.pi / 30})
    assert _regime_from(above, orbit.state) == "steady"


def test_test_rig_branches_through_the_model_interface():
    cfg = ss.load_config(ROOT / "examples" / "test_rig.toml")
    ds = ss.continuation(cfg, "motor.voltage", "12.8 V", "8 V")  # from the config's stick-slip down
    assert ds["motor.voltage"].attrs["units"] == "V"
    assert set(ds.kind.values) == {"equilibrium", "periodic"}
    per = ds.isel(point=np.flatnonzero(ds.kind.values == "periodic"))
    v = per["motor.voltage"].values
    i = int(np.argmin(v))
    assert v[i] == pytest.approx(8.0, abs=1e-8)  # the branch's end located on the bound
    m = ss.metrics(ss.simulate(cfg.replace({"motor.voltage": 8.0, "simulation.rtol": 1e-11})))
    assert m["regime"] == "stick-slip"
    assert per.period.values[i] == pytest.approx(m["period"], rel=1e-6)
    assert per.bit_speed_max.values[i] == pytest.approx(m["bit_speed_max"], rel=1e-6)
