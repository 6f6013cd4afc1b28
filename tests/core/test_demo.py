"""``make demo`` as a test: the built-in examples end to end, with the paper's figures."""

import matplotlib

matplotlib.use("Agg")

from stickslip.demo import main  # noqa: E402
from stickslip.io import load_dataset  # noqa: E402


def test_demo_writes_runs_and_paper_figures(tmp_path, capsys):
    assert main(["--out", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert "stick-slip" in out and "rpm" in out
    for name in ("full_scale.nc", "test_rig.nc", "map_rpm_wob.nc"):
        assert (tmp_path / name).exists()
    for name in ("full_scale_timeseries", "full_scale_phase", "full_scale_friction", "test_rig_timeseries",
                 "fig5a_bifurcation_rpm", "fig5b_bifurcation_rpm", "fig5c_bifurcation_wob",
                 "fig5d_bifurcation_wob", "fig6_limit_cycles", "map_rpm_wob"):
        assert (tmp_path / f"{name}.png").stat().st_size > 20_000, name
    ds = load_dataset(tmp_path / "full_scale.nc")
    assert ds.attrs["steady_regime"] == "stick-slip"
