"""Coexisting states: up and down continuation sweeps differ in a bistable range, agree outside it.

Full-scale example (Pavone law, WOB 100 kN, imposed surface speed). Both states are stable between
the subcritical Hopf point of steady rotation, 44.847 rpm, and the grazing that ends the stick-slip
branch, 149.977 rpm (located by continuation: tests/orbits). Sweeping up from stick-slip, the cycle
persists to the end of its branch; sweeping down from steady rotation, the steady state persists
down to the Hopf point; from rest the bit stick-slips up to about 145 rpm. (Before the sweeps
recognised stick-slip at the breakaway and went on from there, an up sweep went on from the
cycle's speed maximum and fell off the branch in its narrowing basin, at 110–146 rpm depending on
the grid.)
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from stickslip.sweep.bifurcation import bifurcation, bistable_ranges
from stickslip.sweep.maps import stick_slip_map

FULL = Path(__file__).resolve().parents[2] / "examples" / "full_scale.toml"
RPM = math.pi / 30.0


@pytest.fixture(scope="module")
def both():
    return bifurcation(FULL, "top_drive.speed", "20rpm:200rpm:19", initial="both")


def _at(ds, branch, rpm):
    return ds.sel(branch=branch).sel({"top_drive.speed": rpm * RPM}, method="nearest")


def test_dataset_layout(both):
    assert both["regime"].dims == ("branch", "top_drive.speed")
    assert list(both.branch.values) == ["up", "down"]
    assert both["top_drive.speed"].attrs["units"] == "rad/s"
    assert both.attrs["initial"] == "both" and "config" in both.attrs
    assert (both.status == "converged").all()


def test_bistable_range(both):
    # inside: up keeps stick-slip, down keeps steady rotation
    for rpm in (60, 70, 80, 90, 100):
        up, dn = _at(both, "up", rpm), _at(both, "down", rpm)
        assert str(up.regime.values) == "stick-slip", rpm
        assert str(dn.regime.values) == "steady", rpm
        assert float(up.bit_speed_max) > 2.0 * rpm * RPM  # the violent cycle
        assert float(dn.bit_speed_max) == pytest.approx(rpm * RPM, rel=1e-3)
        assert bool(both.bistable.sel({"top_drive.speed": rpm * RPM}, method="nearest"))
    (lo, hi), = bistable_ranges(both)  # one contiguous range: the grid's points inside the window
    assert (lo, hi) == pytest.approx((50 * RPM, 140 * RPM), rel=1e-12)


def test_branches_agree_outside(both):
    for rpm in (20, 30, 40):  # stick-slip on both
        up, dn = _at(both, "up", rpm), _at(both, "down", rpm)
        assert str(up.regime.values) == str(dn.regime.values) == "stick-slip"
        for v in ("bit_speed_max", "period", "bit_speed_mean", "stick_fraction"):
            assert float(up[v]) == pytest.approx(float(dn[v]), rel=1e-5), (rpm, v)
    up = _at(both, "up", 140)  # inside the window, below the branch's end: the cycle holds
    assert str(up.regime.values) == "stick-slip" and float(up.bit_speed_max) > 2.0 * 140 * RPM
    for rpm in (150, 160, 180, 200):  # steady on both
        up, dn = _at(both, "up", rpm), _at(both, "down", rpm)
        assert str(up.regime.values) == str(dn.regime.values) == "steady"
        assert float(up.bit_speed_mean) == pytest.approx(float(dn.bit_speed_mean), rel=1e-3)
    m = both.bistable.values
    x = both["top_drive.speed"].values / RPM
    assert not m[(x <= 40) | (x >= 150)].any()


def test_rest_matches_the_paper(both):
    """From rest (the paper's initial condition) the jump to steady rotation is at a higher RPM than up."""
    rest = bifurcation(FULL, "top_drive.speed", "20rpm:200rpm:19")
    assert "branch" not in rest.dims
    r = rest.regime.values
    x = rest["top_drive.speed"].values / RPM
    jump = x[np.argmax(r == "steady")]
    assert 120 <= jump <= 160
    assert (r[x < jump] == "stick-slip").all() and (r[x >= jump] == "steady").all()
    # rest and up agree where up is still stick-slip (the same stable cycle)
    up = both.sel(branch="up")
    same = (up.regime.values == "stick-slip") & (r == "stick-slip")
    np.testing.assert_allclose(up.bit_speed_max.values[same], rest.bit_speed_max.values[same], rtol=1e-5)


def test_single_branch_equals_its_half_of_both(both):
    up = bifurcation(FULL, "top_drive.speed", "20rpm:200rpm:19", initial="up")
    values = both["top_drive.speed"].values
    down = bifurcation(FULL, "top_drive.speed", values[::-1], initial="down")
    for v in ("bit_speed_max", "bit_speed_min", "period", "regime", "status"):
        np.testing.assert_array_equal(up[v].values, both.sel(branch="up")[v].values)
        # values given decreasing: the coordinate keeps the given order, the down sweep runs down in value
        np.testing.assert_array_equal(down[v].values[::-1], both.sel(branch="down")[v].values)


def test_map_marks_bistable_cells():
    m = stick_slip_map(FULL, x=("top_drive.speed", "40rpm:160rpm:13"), y=("bit.wob", ["80 kN", "100 kN", "120 kN"]),
                       initial="both")
    assert m["regime"].dims == ("branch", "top_drive.speed", "bit.wob")
    assert m["bit.wob"].attrs["units"] == "N" and m["top_drive.speed"].attrs["units"] == "rad/s"
    assert m.bistable.dims == ("top_drive.speed", "bit.wob")
    b100 = m.bistable.sel({"bit.wob": 100e3}).values
    x = m["top_drive.speed"].values / RPM
    assert b100[(x >= 60) & (x <= 100)].all() and not b100[x >= 140].any()
    # each map column is the 1-D bifurcation at that WOB
    one = bifurcation(FULL, "top_drive.speed", "40rpm:160rpm:13", initial="both")
    np.testing.assert_array_equal(m.bit_speed_max.sel({"bit.wob": 100e3}).values, one.bit_speed_max.values)


def test_down_sweep_starts_from_steady_rotation():
    """At high WOB steady rotation at 250 rpm is stable but not reached from rest: the down sweep
    (by default from steady rotation) finds it and keeps it down to ~60 rpm; from rest it cannot."""
    import stickslip

    cfg = stickslip.load_config(FULL).replace({"bit.wob": "230 kN"})
    dflt = bifurcation(cfg, "top_drive.speed", "60rpm:250rpm:20", initial="both")
    rest = bifurcation(cfg, "top_drive.speed", "60rpm:250rpm:20", initial="both", first="rest")
    x = dflt["top_drive.speed"].values / RPM
    assert (dflt.sel(branch="down").regime.values[x >= 100] == "steady").all()
    assert (rest.sel(branch="down").regime.values == "stick-slip").all()
    assert (dflt.sel(branch="up").regime.values[x < 240] == "stick-slip").all()  # up from rest: the same both times
    np.testing.assert_array_equal(dflt.sel(branch="up").bit_speed_max.values, rest.sel(branch="up").bit_speed_max.values)
    assert dflt.bistable.values[(x >= 100) & (x < 240)].all()
    assert not rest.bistable.values[x < 240].any()
    assert dflt.attrs["first_point"] == "up: rest down: equilibrium"
