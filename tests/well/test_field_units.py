"""``--units field`` on every command that prints or plots results: the field units are shown and the
values are the SI run's (or pint's) converted; a bad ``--units`` is one line, exit status 2."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest

from stickslip import display
from stickslip.cli import main
from stickslip.errors import ConfigError
from stickslip.units import registry

ROOT = Path(__file__).resolve().parents[2]
FULL = str(ROOT / "examples" / "full_scale.toml")
RIG = str(ROOT / "examples" / "test_rig.toml")
RIG_MAP = str(ROOT / "examples" / "rig_channels.toml")
EXCERPT = str(ROOT / "tests" / "data" / "rig_175_excerpt_1-3s.csv")
SHORT = ["--set", "simulation.duration=6", "--set", "simulation.output_step=0.05"]
KN_TO_KLBF = 1e3 / 4448.2216152605  # exact: 1 lbf = 4.4482216152605 N
KNM_TO_KFTLBF = 1e3 / 1355.8179483314004  # 1 ft·lbf = 0.3048 m × 4.4482216152605 N


@pytest.fixture
def saved(monkeypatch):
    """Every figure the command saves: ``[(figure, path)]`` (recorded in ``Figure.savefig``)."""
    from matplotlib.figure import Figure

    out, original = [], Figure.savefig

    def record(fig, fname, *a, **kw):
        out.append((fig, str(fname)))
        return original(fig, fname, *a, **kw)

    monkeypatch.setattr(Figure, "savefig", record)
    return out


def _labels(fig):
    return [t for ax in fig.axes for t in (ax.get_xlabel(), ax.get_ylabel(), ax.get_title())]


# ------------------------------------------------------------------ the one table
@pytest.mark.parametrize("dim,si,field", [("force", "N", "klbf"), ("torque", "N*m", "kft*lbf"), ("length", "m", "ft"),
                                          ("speed", "m/s", "ft/h"), ("density", "kg/m**3", "ppg"),
                                          ("angular_speed", "rad/s", "rpm"), ("depth_of_cut", "m", "in")])
def test_display_factors_are_pints(dim, si, field):
    label, factor = display.unit(dim, system="field")
    assert factor == pytest.approx(registry().Quantity(1.0, si).to(field).magnitude, rel=1e-15)
    assert label.split("/")[0] == field.replace("*", "·").split("/")[0]
    assert display.unit("force", system="field")[1] == pytest.approx(KN_TO_KLBF * 1e-3, rel=1e-14)
    assert display.unit("torque", small=True, system="field") == ("ft·lbf", pytest.approx(KNM_TO_KFTLBF, rel=1e-14))


def test_use_sets_and_restores_the_system():
    assert display.current() == "si" and display.unit("force") == ("kN", 1e-3)
    with display.use("field"):
        assert display.current() == "field" and display.unit("force")[0] == "klbf"
    assert display.current() == "si"
    with pytest.raises(ConfigError, match=r"--units: must be one of si, field, got 'US'"):
        with display.use("US"):
            pass


def test_the_explorer_and_torque_drag_read_the_same_table():
    from stickslip.explore.units import unit_table
    from stickslip.display import display_units

    assert unit_table(False)["torque"]["US"] == list(display.unit("torque", system="field"))
    assert unit_table(True)["force"]["US"] == list(display.unit("force", small=True, system="field"))
    assert unit_table(False)["angular_speed"]["SI"] == ["rad/s", 1.0]
    td = display_units("field")
    assert td["force"] == (pytest.approx(4448.2216152605, rel=1e-14), "klbf")
    assert td["length"] == (pytest.approx(0.3048, rel=1e-14), "ft")


# ------------------------------------------------------------------ bad --units
@pytest.mark.parametrize("argv", [
    ["simulate", FULL], ["modes", FULL], ["controller", FULL], ["torque-drag", "aarsnes_shor_well_a_components.toml"],
    ["bifurcation", FULL, "--vary", "bit.wob", "--values", "80kN:100kN:2"], ["map", FULL],
    ["continuation", FULL, "--vary", "top_drive.speed", "--from", "20rpm", "--to", "60rpm"],
    ["sensitivity", FULL, "--param", "bit.wob=80kN:120kN", "--metric", "severity", "--method", "oat"],
    ["log", "analyze", "x.xml", "--channels", "c.toml"], ["experiment", "analyze", EXCERPT, "--channels", RIG_MAP],
], ids=lambda a: a[0] + ("-" + a[1] if a[0] in ("log", "experiment") else ""))
def test_a_bad_units_value_is_one_line_exit_2(argv, capsys):
    assert main([*argv, "--units", "imperial"]) == 2
    out, err = capsys.readouterr()
    assert err.strip() == "stickslip: error: --units: must be one of si, field, got 'imperial'" and not out


# ------------------------------------------------------------------ each command
def test_simulate_plots_torques_in_kft_lbf(saved, tmp_path, capsys):
    runs = {}
    for units in ("si", "field"):
        saved.clear()
        # 6 s is too short for a steady state: exit status 3 (not converged), figures written all the same
        assert main(["simulate", FULL, *SHORT, "--no-progress", "--plot", str(tmp_path / units), "--units", units]) in (0, 3)
        runs[units] = (capsys.readouterr().out, {n: f for f, p in saved for n in ("timeseries", "friction") if n in p})
    (out_si, figs_si), (out_f, figs_f) = runs["si"], runs["field"]
    assert out_si == out_f.replace(str(tmp_path / "field"), str(tmp_path / "si"))  # rpm, s, %: the same
    ts_si, ts_f = figs_si["timeseries"].axes[1], figs_f["timeseries"].axes[1]
    assert ts_si.get_ylabel() == "torque (kN·m)" and ts_f.get_ylabel() == "torque (kft·lbf)"
    for a, b in zip(ts_si.get_lines(), ts_f.get_lines()):
        np.testing.assert_allclose(b.get_ydata(), np.asarray(a.get_ydata()) * KNM_TO_KFTLBF, rtol=1e-12)
    assert figs_f["friction"].axes[0].get_ylabel().endswith("(kft·lbf)")


def test_bifurcation_prints_the_wob_in_klbf(saved, tmp_path, capsys):
    argv = ["bifurcation", FULL, "--vary", "bit.wob", "--values", "80kN:120kN:2", *SHORT, "--no-progress",
            "--plot", str(tmp_path / "b.png"), "--units", "field"]
    assert main(argv) in (0, 3)  # 3: a point short of its steady state in 6 s
    out = capsys.readouterr().out
    assert "bit.wob (klbf)" in out
    rows = [float(line.split()[0]) for line in out.splitlines()[1:3]]
    np.testing.assert_allclose(rows, [80 * KN_TO_KLBF, 120 * KN_TO_KLBF], rtol=1e-4)  # printed to 5 digits
    (fig, _), = saved
    assert fig.axes[0].get_xlabel().endswith("(klbf)")
    x = np.concatenate([c.get_offsets()[:, 0] for c in fig.axes[0].collections if len(c.get_offsets())])
    np.testing.assert_allclose(np.unique(x), [80 * KN_TO_KLBF, 120 * KN_TO_KLBF], rtol=1e-12)


def test_map_axes_in_klbf(saved, tmp_path, capsys):
    argv = ["map", FULL, "--x", "top_drive.speed", "50rpm:70rpm:2", "--y", "bit.wob", "80kN:120kN:2", *SHORT,
            "--no-progress", "--plot", str(tmp_path / "m.png"), "--units", "field"]
    assert main(argv) in (0, 3)
    capsys.readouterr()
    (fig, _), = saved
    ax = fig.axes[0]
    assert ax.get_ylabel().endswith("(klbf)") and ax.get_xlabel().endswith("(rpm)")
    lo, hi = ax.collections[0].get_coordinates()[[0, -1], 0, 1]  # the mesh's cell edges around 80 and 120 kN
    assert lo < 80 * KN_TO_KLBF < 120 * KN_TO_KLBF < hi and hi - lo == pytest.approx(80 * KN_TO_KLBF, rel=1e-9)


def test_continuation_special_points_in_field_units(capsys):
    import xarray as xr

    from stickslip.cli.continuation import _report

    ds = xr.Dataset({"special_kind": ("special", ["hopf"]), "special_value": ("special", [100e3]),
                     "special_branch": ("special", [0]), "bit.wob": ("point", [90e3, 110e3]),
                     "branch": ("point", [0, 0])},
                    attrs={"parameter": "bit.wob", "dimension": "force"})
    for units, want in (("si", "bit.wob = 100 kN"), ("field", f"bit.wob = {100 * KN_TO_KLBF:.9g} klbf")):
        with display.use(units):
            _report(ds)
        assert want in capsys.readouterr().out


def test_modes_print_hertz_either_way(capsys):
    assert main(["modes", FULL]) == 0
    si = capsys.readouterr().out
    assert main(["modes", FULL, "--units", "field"]) == 0
    assert capsys.readouterr().out == si and "frequency (Hz)" in si  # frequencies have no field unit


def test_controller_prints_the_impedance_in_ft_lbf(capsys):
    out = {}
    for units in ("si", "field"):
        assert main(["controller", FULL, "--units", units]) == 0
        out[units] = capsys.readouterr().out
    z_si = float(re.search(r"impedance ζ\s+(\S+) N·m·s/rad", out["si"]).group(1))
    z_f = float(re.search(r"impedance ζ\s+(\S+) ft·lbf·s/rad", out["field"]).group(1))
    assert z_f == pytest.approx(z_si / 1.3558179483314004, rel=1e-5)  # 6 digits printed


def test_sensitivity_labels_in_field_units():
    import xarray as xr

    from stickslip.plotting.sensitivity import param_label

    ds = xr.Dataset({"low": ("param", [80e3]), "high": ("param", [120e3]), "units": ("param", ["N"]),
                     "distribution": ("param", ["unif"])}, coords={"param": ["bit.wob"]})
    assert param_label(ds, 0) == "bit.wob\n8e+04–1.2e+05 N"  # SI as stored, unchanged
    with display.use("field"):
        assert param_label(ds, 0) == f"bit.wob\n{80 * KN_TO_KLBF:.3g}–{120 * KN_TO_KLBF:.3g} klbf"


def test_experiment_analyze_torques_in_ft_lbf(saved, tmp_path, capsys):
    out = {}
    for units in ("si", "field"):
        saved.clear()
        plot = ["--plot", str(tmp_path / units)] if units == "field" else []
        assert main(["experiment", "analyze", EXCERPT, "--channels", RIG_MAP, *plot, "--units", units]) == 0
        out[units] = capsys.readouterr().out
    b_si = float(re.search(r"breakaway torque (\S+) N\*m", out["si"]).group(1))
    b_f = float(re.search(r"breakaway torque (\S+) ft·lbf", out["field"]).group(1))
    assert b_f == pytest.approx(b_si / 1.3558179483314004, rel=1e-3)  # 4 digits printed
    (fig, _), = saved
    assert "torque on bit (ft·lbf)" in _labels(fig)
