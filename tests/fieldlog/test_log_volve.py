"""A real public WITSML 1.4.1.1 drilling log, shipped: 600 rows of a Volve "GenTime" time log
(well NO 15/9-F-9 A, 29 September 2016; Equinor's Volve data village, Equinor Open Data Licence,
tests/data/volve/LICENCE.md). It reads without error (its channels, units, nulls, time index) and
``stickslip log analyze`` draws its figure, in SI and in field units."""

import json
import math
from pathlib import Path

import numpy as np
import pytest

from stickslip.cli import main
from stickslip.fieldlog import read_log
from stickslip.fieldlog.analyze import analyze_log

ROOT = Path(__file__).resolve().parents[2]
LOG = ROOT / "tests" / "data" / "volve" / "volve_F-9A_GenTime_rows3300-3899.xml"
MAP = ROOT / "examples" / "log_channels_volve.toml"


@pytest.fixture(scope="module")
def log():
    return read_log(LOG, MAP)


def test_the_volve_log_reads_its_channels_units_and_time_index(log):
    assert log.sizes["time"] == 600 and log.attrs["format"] == "witsml"
    assert log.attrs["start_time"].startswith("2016-09-29T18:13:41")
    t = log.time.values
    assert t[0] == 0.0 and set(np.unique(np.diff(t))) == {2.0, 3.0}  # the rig's 2-s and 3-s steps
    assert t[-1] == pytest.approx((18 * 3600 + 41 * 60 + 38) - (18 * 3600 + 13 * 60 + 41))  # 18:41:38 last row
    units = {k: log[k].attrs["source_unit"] for k in log.data_vars}
    assert units == {"surface_rpm": "c/s", "surface_torque": "N.m", "wob": "N", "hookload": "N", "bit_depth": "m",
                     "hole_depth": "m", "block_position": "m", "rig_state": "unitless"}
    assert all(log[k].attrs["nulls"] == 0 for k in log.data_vars)  # null value -999.25: none in these rows
    assert np.isfinite(np.stack([log[k].values for k in log.data_vars])).all()
    # c/s (revolutions per second) in rad/s: the file's 0.16516402 c/s is 9.9 rpm
    assert log.surface_rpm.values[0] == pytest.approx(0.16516402 * 2 * math.pi, rel=1e-12)
    assert 24 < np.nanmax(log.surface_rpm.values) * 30 / math.pi < 25
    assert 30e3 < np.nanmax(log.surface_torque.values) < 31e3  # N.m as written
    assert float(log.hole_depth.values.min()) == float(log.hole_depth.values.max()) == 1206.0
    assert 85 < np.nanmin(log.bit_depth.values) and np.nanmax(log.bit_depth.values) < 185


def test_the_volve_log_analysed_against_its_rig_state(log):
    out = analyze_log(log)
    acts = json.loads(out.attrs["activity_names"])
    found = {a: int((out.activity.values == i).sum()) for i, a in enumerate(acts)}
    assert found["on_bottom_drilling"] == 0 and out.attrs["stands"] == 0  # a workover: the bit is never on bottom
    assert found["rotating_off_bottom"] > 250
    # the rig calls most of that rotation "in slips, circulating, rotating" (code 114): we agree on ~1/5
    assert 0.15 < out.attrs["rig_state_agreement"] < 0.3


@pytest.fixture
def saved(monkeypatch):
    from matplotlib.figure import Figure

    out, original = [], Figure.savefig

    def record(fig, fname, *a, **kw):
        out.append(fig)
        return original(fig, fname, *a, **kw)

    monkeypatch.setattr(Figure, "savefig", record)
    return out


def test_cli_log_analyze_draws_the_figure_in_si_and_field_units(log, saved, tmp_path, capsys):
    figs = {}
    for units in ("si", "field"):
        png = tmp_path / f"volve_{units}.png"
        assert main(["log", "analyze", str(LOG), "--channels", str(MAP), "--plot", str(png), "--units", units]) == 0
        assert png.stat().st_size > 30_000
        figs[units] = saved[-1]
    out = capsys.readouterr().out
    assert "600 samples" in out and "rig state       agrees on 21.0 % of samples" in out
    si, field = figs["si"].axes, figs["field"].axes
    assert si[0].get_ylabel() == "bit depth (m)" and field[0].get_ylabel() == "bit depth (ft)"
    assert (si[1].get_xlabel(), si[2].get_xlabel()) == ("torque (kN·m)", "WOB (kN)")
    assert (field[1].get_xlabel(), field[2].get_xlabel()) == ("torque (kft·lbf)", "WOB (klbf)")
    wob_si, wob_f = si[2].get_lines()[0], field[2].get_lines()[0]
    np.testing.assert_allclose(wob_si.get_xdata(), log.wob.values * 1e-3, rtol=1e-12)
    np.testing.assert_allclose(wob_f.get_xdata(), log.wob.values / 4448.2216152605, rtol=1e-12)
    np.testing.assert_allclose(wob_f.get_ydata(), log.bit_depth.values / 0.3048, rtol=1e-12)
