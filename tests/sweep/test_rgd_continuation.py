"""Continuation sweeps of a delay model (issue 19, item 5): along an up/down sweep of ``rgd`` each
point continues from the previous point's final state **and history** (the carried history,
stickslip.models.delay_carry); a run continued in pieces equals an uninterrupted one; checkpoints
of such sweeps resume bit-identical; a history too short for the next point fails loudly."""

from __future__ import annotations

import numpy as np
import pytest
import xarray as xr
from conftest import EXAMPLES

import stickslip as ss
from stickslip.models import rgd
from stickslip.models.delay_base import _point, cycle_lag
from stickslip.sweep import store as store_mod

RGD = EXAMPLES / "rgd.toml"
METRICS = ("stick_fraction", "bounce_fraction", "bit_speed_max", "bit_speed_min", "bit_speed_mean", "period",
           "time_to_steady")


def _cfg(duration="4 s"):
    return ss.load_config(RGD).replace({"simulation.duration": duration, "simulation.initial": "rest"})


def test_up_sweep_point_is_a_simulate_from_the_previous_final_state_and_history():
    """Point k of an up-sweep over Ω0 is, bit for bit, ``simulate`` of point k's config started from
    point k−1's run (its final state, mode and history); block_size 2 cuts the chain, so point 2
    continues from the history stored in block 0's result."""
    cfg = _cfg()
    b = ss.bifurcation(cfg, "top_drive.speed", "30rpm:50rpm:3", initial="up", block_size=2)
    prev = None
    for k, w in enumerate(b["top_drive.speed"].values):
        ds = ss.simulate(cfg.replace({"top_drive.speed": float(w)}), start=prev)
        assert ds.attrs["status"] == str(b.status.values[k]) and ds.attrs["steady_regime"] == str(b.regime.values[k])
        for m in METRICS[:-1]:
            assert np.array_equal(ds.attrs[f"steady_{m}"], b[m].values[k], equal_nan=True), (k, m)
        prev = ds
    # the continuation matters: from rest, the second point is another run
    fresh = ss.simulate(cfg.replace({"top_drive.speed": float(b["top_drive.speed"][1])}))
    assert fresh.attrs["steady_stick_fraction"] != b.stick_fraction.values[1]


def test_a_run_continued_from_its_history_equals_the_uninterrupted_run():
    """5 s, then 4 s from its final state and history, against one 9 s run from rest (rtol 1e-8,
    through sticks and the lag's jumps): the same switches to 1e-7 s, the WOB to 1e-7 of its size,
    the depth of cut to 1e-8 m; the bit angle restarts at 0 (the history shifted with it)."""
    cfg = _cfg("9 s")
    full = ss.simulate(cfg)
    a = ss.simulate(cfg.replace({"simulation.duration": "5 s"}))
    b = ss.simulate(cfg.replace({"simulation.duration": "4 s"}), start=a)
    te = full.event_time.values
    te = te[te > 5.0]
    tb = b.event_time.values[1:] + 5.0  # (entry 0: the initial modes)
    assert te.size == tb.size >= 5 and np.max(np.abs(te - tb)) < 1e-7
    late = full.sel(time=slice(5.0, 9.0))
    assert np.max(np.abs(late.wob.values - b.wob.values)) < 1e-7 * np.max(np.abs(late.wob.values))
    assert np.max(np.abs(late.depth_of_cut.values - b.depth_of_cut.values)) < 1e-8
    assert b.bit_angle.values[0] == 0.0
    assert np.allclose(late.bit_angle.values - late.bit_angle.values[0], b.bit_angle.values, atol=1e-8)


def test_a_history_shorter_than_the_next_delay_fails_the_point_in_one_line():
    """Down a sweep of the blade count 4 → 1 the delay (one blade angle) quadruples: the carried
    history (two delays) does not reach back far enough, and the point fails; it is never run on a
    made-up past."""
    cfg = _cfg("8 s")
    b = ss.bifurcation(cfg, "bit.blades", [1, 4], initial="down")
    assert not str(b.status.values[1]).startswith("failed")  # (the down sweep's first point, 4 blades)
    assert str(b.status.values[0]).startswith("failed: start: the carried history holds"), str(b.status.values[0])


def test_continuation_sweep_interrupted_and_resumed_is_bit_identical(tmp_path, monkeypatch):
    """An up-and-down sweep (chains cut into blocks of 2), interrupted after 2 blocks and resumed:
    the resumed chains start from the states and histories stored in the checkpoint, and the
    result equals the uninterrupted sweep."""
    cfg = _cfg("3 s")
    kw = {"initial": "both", "block_size": 2}
    ref = ss.bifurcation(cfg, "top_drive.speed", "30rpm:50rpm:4", **kw)
    out = tmp_path / "b.nc"
    real_save = store_mod.Checkpoint.save
    calls = []

    def flaky(self, bid, result):
        if len(calls) == 2:
            raise KeyboardInterrupt
        calls.append(bid)
        real_save(self, bid, result)

    monkeypatch.setattr(store_mod.Checkpoint, "save", flaky)
    with pytest.raises(KeyboardInterrupt):
        ss.bifurcation(cfg, "top_drive.speed", "30rpm:50rpm:4", **kw, output=out)
    monkeypatch.setattr(store_mod.Checkpoint, "save", real_save)
    ck = out.with_name("b.nc.checkpoint")
    assert len(list(ck.glob("block_*.npz"))) == 2
    res = ss.bifurcation(cfg, "top_drive.speed", "30rpm:50rpm:4", **kw, output=out, resume=True)
    xr.testing.assert_identical(res, ref)
    for v in METRICS:
        assert np.array_equal(res[v].values, ref[v].values, equal_nan=True)


def test_cycles_of_several_breakaways_are_recognised():
    """A delay equation's stick-slip is often a cycle of 2 or 4 breakaways: recognised (the least
    lag, each phase over three cycles within the tolerance), and not a drifting sequence."""
    d2 = np.tile([2.424356, 2.273885], 6)
    assert cycle_lag(np.cumsum(d2), 1e-3) == 2
    d4 = np.tile([2.1, 2.5, 2.3, 3.0], 4)
    assert cycle_lag(np.cumsum(d4), 1e-3) == 4
    assert cycle_lag(np.cumsum(np.full(5, 2.0)), 1e-3) == 1
    drift = 2.0 + 1e-2 * np.arange(20)
    assert cycle_lag(np.cumsum(drift), 1e-3) == 0


def test_a_point_runs_in_segments_up_to_max_time_until_it_converges():
    """60 rpm, 60 m/h from steady drilling: the undamped string leaves it at ~12 s and settles on a
    cycle of two breakaways after ~35 s. With 20 s segments (each continuing the one before) and
    max_time 100 s the point converges, on that 2-cycle, in fewer than 100 s; one segment alone does not."""
    base = ss.load_config(RGD).replace({"simulation.duration": "20 s", "simulation.output_step": "0.05 s"})
    ch = {"top_drive.speed": "60 rpm", "hoist.rate": "60 m/h"}
    one, _ = _point(base, ch)
    assert one["status"] == "not converged"
    out, final = _point(base.replace({"simulation.max_time": "100 s"}), ch)
    assert out["status"] == "converged" and out["regime"] == "stick-slip", out
    assert 20.0 < out["time_to_steady"] < 100.0 and final is not None
    assert out["period"] == pytest.approx(2.424356 + 2.273885, rel=1e-3)


def test_basins_start_each_state_with_the_models_prehistory():
    """Basins on rgd: each start is a state with the model's pre-history through it. The start at
    steady drilling (Ω0, X0 with V0) is the run from simulation.initial = "equilibrium", bit for bit
    over 20 s of the undamped string, which leaves that unstable state (at 14 s) into stick-slip; on the damped
    string every start of the grid relaxes to steady drilling (converged, bit speed Ω0)."""
    cfg = ss.load_config(RGD).replace({"simulation.duration": "20 s", "simulation.output_step": "0.05 s"})
    s = rgd.steady_drilling(cfg.params)
    w0 = cfg.params.surface_speed
    b = ss.basins(cfg, ("bit_speed", [0.0, w0]), ("twist", [s["twist"]]))
    one = ss.simulate(cfg.replace({"simulation.initial": "equilibrium"}))
    cell = b.isel(twist=0, bit_speed=1)
    assert str(cell.regime.values) == one.attrs["steady_regime"] == "stick-slip"
    assert float(cell.stick_fraction) == one.attrs["steady_stick_fraction"]
    assert float(cell.bit_speed_max) == one.attrs["steady_bit_speed_max"]
    assert b.attrs["prehistory"].startswith("the model's prehistory")
    damped = cfg.replace({"string.axial_damping": "1e6 N*s/m", "string.torsional_damping": "500 N*m*s/rad",
                          "simulation.duration": "20 s", "simulation.max_time": "160 s"})
    d = ss.basins(damped, ("bit_speed", [0.0, 6.0]), ("twist", [0.0, 20.0]))
    assert np.all(d.status.values == "converged") and np.all(d.regime.values == "steady")
    assert np.allclose(d.bit_speed_max.values, w0, rtol=1e-6)


def test_cli_up_sweep_runs_and_start_is_refused_for_a_model_without_memory(tmp_path, capsys):
    """`stickslip bifurcation rgd --initial up` runs (it was refused); `simulate(start=…)` of a model
    without memory is refused in one line naming the field."""
    from stickslip.cli import main
    from stickslip.io import load_dataset

    out = tmp_path / "b.nc"
    rc = main(["bifurcation", str(RGD), "--vary", "top_drive.speed", "--values", "30rpm:40rpm:2", "--initial", "up",
               "--set", "simulation.duration=2s", "--set", "simulation.initial=rest", "--no-progress", "-o", str(out)])
    assert rc in (0, 3), capsys.readouterr().err
    ds = load_dataset(out)
    assert ds.attrs["initial"] == "up" and ds.attrs["continuation_key"] == "top_drive.speed"
    assert not any(str(s).startswith("failed") for s in ds.status.values)
    run = ss.simulate(_cfg("1 s"))
    with pytest.raises(ss.ConfigError, match="^start: model 'drill_string' has no memory"):
        ss.simulate(EXAMPLES / "full_scale.toml", start=run)
