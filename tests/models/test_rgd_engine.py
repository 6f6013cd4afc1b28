"""RGD on the one engine (issue 19): the run from rest through the lag's jump over a stick, and a
killed and resumed map equal to an uninterrupted one."""

from __future__ import annotations

import numpy as np
import pytest
import xarray as xr
from conftest import EXAMPLES

import stickslip as ss
from stickslip.models import rgd
from stickslip.sweep import store as store_mod

RGD = EXAMPLES / "rgd.toml"


def test_rest_passes_the_lag_jump_over_the_first_stick():
    """From rest at rtol 1e-8 (the example's), the bit is held axially from 0.159 s and stuck until
    its breakaway at 4.02 s; at 4.80 s the lag passes over that stick: the blade ahead's profile is at
    the bit's own height there, so d_n jumps from 8.3 mm to 0 and the force the wear flats must carry
    jumps above a l σ. The flats break away downwards once, and the run goes on (it failed there
    with 'step size underflow', then 'Zeno', when the held contact's one-sided law was decided from
    the side of the interval's midpoint the hold jumped from)."""
    cfg = ss.load_config(RGD).replace({"simulation.initial": "rest", "simulation.duration": "6 s",
                                       "simulation.output_step": "0.001 s"})
    ds = ss.simulate(cfg)
    assert not ds.attrs["status"].startswith("failed"), ds.attrs["status"]
    t, kind, axial = ds.event_time.values, ds.event_kind.values, ds.event_axial_mode.values
    at = np.abs(t - 4.8007) < 1e-3
    assert at.sum() == 1 and kind[at][0] == "axial" and axial[at][0] == rgd.A_DOWN
    after = (ds.time.values > t[at][0]) & (ds.time.values < t[at][0] + 0.05)
    assert np.all(ds.bit_axial_speed.values[after] > 0) and np.all(ds.depth_of_cut.values[after] >= 0)
    assert ds.time.values[-1] == pytest.approx(6.0) and np.isfinite(ds.wob.values[-1])


def test_map_killed_and_resumed_is_bit_identical(tmp_path, monkeypatch):
    """Each point of a delay model's map starts from its own initial history, so a checkpoint holds
    finished points; interrupted after one block and resumed, the map equals an uninterrupted one."""
    d = ss.load_config(RGD).replace({"simulation.duration": "8 s"}).to_dict()
    kw = {"x": ("top_drive.speed", "30rpm:60rpm:3"), "y": ("hoist.rate", "20m/h:40m/h:2"), "block_size": 2}
    ref = ss.stick_slip_map(d, **kw)
    out = tmp_path / "m.nc"
    real_save = store_mod.Checkpoint.save
    calls = []

    def flaky(self, bid, result):
        if len(calls) == 1:
            raise KeyboardInterrupt
        calls.append(bid)
        real_save(self, bid, result)

    monkeypatch.setattr(store_mod.Checkpoint, "save", flaky)
    with pytest.raises(KeyboardInterrupt):
        ss.stick_slip_map(d, **kw, output=out)
    monkeypatch.setattr(store_mod.Checkpoint, "save", real_save)
    res = ss.stick_slip_map(d, **kw, output=out, resume=True)
    xr.testing.assert_identical(res, ref)
    for v in ("stick_fraction", "bounce_fraction", "bit_speed_max", "period"):
        assert np.array_equal(res[v].values, ref[v].values, equal_nan=True)
