"""The model against the log with an issue-20 well: ``--well`` given as ``[well]`` (survey, casing
shoe, mud, friction) + ``[[component]]`` (the shipped Aarsnes-Shor well A as components). On a
synthetic log drilled by that well, whose truth is known, the model (the well at each stand's bit
depth) gets the regime right on every stand."""

import math
from pathlib import Path

import numpy as np
import pytest

from stickslip.cli import main
from stickslip.fieldlog.synthetic import synthetic_log, write_field_log
from stickslip.io import load_dataset

RPM = math.pi / 30
EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
WELL = EXAMPLES / "aarsnes_shor_well_a_components.toml"


@pytest.fixture(scope="module")
def well(tmp_path_factory):
    """The shipped components well discretised into 101 elements instead of its 25-m elements (103):
    the element count of the shipped section well (aarsnes_shor_well_a.toml), so that the engine
    compiled for it serves this file too (one engine fewer in a cold suite: docs/testing.md)."""
    text = WELL.read_text()
    assert 'element_length = "25 m"' in text
    path = tmp_path_factory.mktemp("well") / WELL.name
    path.write_text(text.replace('element_length = "25 m"', "elements = 101"))
    return path


@pytest.fixture(scope="module")
def synthetic(well):
    return synthetic_log(well, [(60 * RPM, 60e3), (150 * RPM, 40e3)], drill_time=100.0)


def test_stand_config_puts_the_components_at_the_stands_bit_depth():
    from stickslip.fieldlog.against_model import stand_config

    cfg = stand_config(WELL, 2600.0, 80 * RPM, 70e3)
    assert cfg.get("well.bit_depth") == 2600.0 and float(cfg.params.depth[-1]) == pytest.approx(2600.0, rel=1e-12)
    assert (cfg.get("top_drive.speed"), cfg.get("bit.wob")) == (80 * RPM, 70e3)
    whole = stand_config(WELL, 2500.0, 80 * RPM, 70e3)
    assert int(cfg.params.elements) == int(whole.params.elements)  # one compiled engine for every stand
    # the BHA keeps its length; the drill pipe (the top component) takes the 100 m more
    bha = float(whole.params.depth[-1]) - 2269.54
    assert bha == pytest.approx(230.46, abs=1e-9)


def test_model_against_a_synthetic_log_with_a_components_well(synthetic, well, tmp_path, capsys):
    ds, truth = synthetic
    assert truth["regime"][0] == "stick-slip" and truth["severity"][1] < 0.05  # the second: steady on a log
    write_field_log(ds, tmp_path / "log.xml", "witsml", nulls=[("surface_torque", 5)])
    rc = main(["log", "analyze", str(tmp_path / "log.xml"), "--channels", str(EXAMPLES / "log_channels.toml"),
               "--well", str(well), "-o", str(tmp_path / "log.nc"),
               "--plot", str(tmp_path / "log.png")])
    out = capsys.readouterr().out
    assert rc == 0 and "model vs log    2 of 2 stands agree" in out, out
    res = load_dataset(tmp_path / "log.nc")
    names = ["n/a", "steady", "oscillating", "stick-slip"]
    assert [names[r] for r in res.stand_regime.values] == ["stick-slip", "steady"]
    assert res.regime_agrees.values.all() and list(res.predicted_regime.values) == list(res.stand_regime.values)
    # the model's severity is the truth's (the same well, 1-2 m deeper): within 10 %
    assert res.predicted_severity.values[0] == pytest.approx(truth["severity"][0], rel=0.1)
    assert np.all(res.stand_depth_bottom.values > 2500.0)  # below the survey's last station: extended
    assert "bit_speed_estimate" in res  # the string's transfer, of the components well
    assert (tmp_path / "log.png").stat().st_size > 30_000
