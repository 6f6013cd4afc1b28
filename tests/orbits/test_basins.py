"""Basins of attraction in the bistable window: the unstable slip orbit is their boundary."""

from pathlib import Path

import numpy as np
import pytest

import stickslip as ss

FULL = Path(__file__).resolve().parents[2] / "examples" / "full_scale.toml"


@pytest.fixture(scope="module")
def cfg():
    return ss.load_config(FULL).replace({"top_drive.speed": "80 rpm"})


def test_the_separatrix_separates_steady_rotation_from_stick_slip(cfg):
    ds = ss.basins(cfg, x=("twist", [15.0]), y=("bit_speed", [8.0]))
    sx, sy = ds.separatrix_twist.values, ds.separatrix_bit_speed.values
    eq = ss.system.equilibrium(cfg.params)
    for k in (0, 100, 250):  # three points around the unstable orbit
        inside = eq[[1, 2]] + 0.97 * (np.array([sx[k], sy[k]]) - eq[[1, 2]])
        outside = eq[[1, 2]] + 1.03 * (np.array([sx[k], sy[k]]) - eq[[1, 2]])
        for point, regime in ((inside, "steady"), (outside, "stick-slip")):
            one = ss.basins(cfg, x=("twist", [point[0]]), y=("bit_speed", [point[1]]))
            assert one.regime.values.item() == regime and one.status.values.item() == "converged"


def test_grid_saves_and_plots(cfg, tmp_path):
    import matplotlib

    matplotlib.use("Agg")
    ds = ss.basins(cfg, x=("twist", "5:28:12"), y=("bit_speed", "0rpm:190rpm:10"))
    assert set(np.unique(ds.regime.values)) == {"steady", "stick-slip"}
    back = ss.io.load_dataset(ds.stickslip.save(tmp_path / "b.nc"))
    assert back.stickslip.kind == "basins"
    back.stickslip.plot(tmp_path / "b.png")
    assert (tmp_path / "b.png").stat().st_size > 10_000


def test_outside_the_window_there_is_no_separatrix(cfg):
    ds = ss.basins(cfg.replace({"top_drive.speed": "200 rpm"}), x=("twist", [20.0]), y=("bit_speed", [20.0]))
    assert "separatrix_twist" not in ds and ds.regime.values.item() == "steady"


@pytest.mark.parametrize("x, field", [(("nope", [1.0]), "x"), (("twist", "1 kN:2 kN:3"), "x"),
                                      (("twist", [1.0, np.nan]), "x")])
def test_user_errors_name_the_axis(cfg, x, field):
    with pytest.raises(ss.ConfigError, match=f"^{field}"):
        ss.basins(cfg, x=x, y=("bit_speed", [1.0]))
