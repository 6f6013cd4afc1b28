"""Identification (stickslip.experiment.identify): known parameters back from synthetic files,
and the real rig run's period and peak reproduced by the fitted model."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from stickslip import load_config, metrics, simulate
from stickslip.errors import ConfigError, DataError
from stickslip.experiment.identify import identify
from stickslip.experiment.readers import read_measurement
from stickslip.experiment.synthetic import synthesize, write_measurement

REPO = Path(__file__).resolve().parents[2]
RIG = REPO / "examples" / "test_rig.toml"
RIG_MAP = REPO / "examples" / "rig_channels.toml"
REAL = REPO.parent / "shared" / "data" / "175_completo.mat"
RPM = math.pi / 30.0
TRUTH = {"string.stiffness": 2.0, "rotor.inertia": 0.01, "friction.static_torque": 3.0,
         "friction.dynamic_torque": 2.0}


@pytest.fixture(scope="module")
def model():
    return load_config(RIG).replace({**TRUTH, "simulation.duration": 8.0, "simulation.output_step": 0.001})


@pytest.fixture(scope="module")
def measured(model):
    """The rig simulated with known parameters, as a noisy, quantised measurement with dropouts."""
    return synthesize(simulate(model), wob="550 N", seed=7, dropout_rate=2.0)


def _round_trip(measured, tmp_path_factory, fmt):
    path = tmp_path_factory.mktemp("synthetic") / f"run.{fmt}"
    cmap = write_measurement(measured, path)
    return fmt, read_measurement(path, cmap)


@pytest.fixture(scope="module", params=["csv", "tdms"])
def from_file(request, measured, tmp_path_factory):
    return _round_trip(measured, tmp_path_factory, request.param)


@pytest.fixture(scope="module")
def from_csv(measured, tmp_path_factory):
    return _round_trip(measured, tmp_path_factory, "csv")[1]


def test_recovers_known_parameters_from_csv_and_tdms(from_file, model):
    fmt, ds = from_file
    start = {k: 1.2 * v for k, v in TRUTH.items()}  # every key 20 % off
    r = identify(ds, model, list(TRUTH), window=(3.0, 8.0), start=start)
    errors = {k: r.fitted[k] / v - 1 for k, v in TRUTH.items()}
    print(fmt, {k: f"{100 * e:+.2f} %" for k, e in errors.items()})
    for key, err in errors.items():
        assert abs(err) < 0.05, f"{fmt}: {key} off by {100 * err:.2f} %"
        assert 0 < r.uncertainty[key] < 0.2 * TRUTH[key]
    assert r.method["friction.static_torque"] == "torque-speed curve"
    assert r.method["string.stiffness"] == "cycle features"
    assert r.residual_norm < 3.0
    assert r.simulated["period"] == pytest.approx(r.measured["period"], rel=0.01)
    assert r.operating["bit.wob"] == pytest.approx(550.0, rel=1e-3)
    text = r.summary()
    for key in TRUTH:
        assert key in text and "±" in text


def test_recovers_from_opposite_perturbations(from_csv, model):
    ds = from_csv
    start = {"string.stiffness": 2.4, "rotor.inertia": 0.008}  # stiffer, lighter: another period and peak
    r = identify(ds, model, ["string.stiffness", "rotor.inertia"], window=(3.0, 8.0), start=start,
                 features=("period", "bit_speed_max", "stick_fraction"), waveform=True)
    assert r.fitted["string.stiffness"] == pytest.approx(2.0, rel=0.05)
    assert r.fitted["rotor.inertia"] == pytest.approx(0.01, rel=0.05)
    assert r.waveform_rms < 2 * RPM


def test_fitted_config_is_complete_and_holds_the_fitted_values(from_csv, model, tmp_path):
    ds = from_csv
    r = identify(ds, model.replace({"simulation.duration": 20.0}), ["string.stiffness", "rotor.inertia"],
                 window=(3.0, 8.0), start={"string.stiffness": 2.3})
    path = tmp_path / "fitted.toml"
    path.write_text(r.config.to_toml())
    cfg = load_config(path)
    for key in ("string.stiffness", "rotor.inertia"):
        assert cfg.get(key) == pytest.approx(r.fitted[key], rel=1e-12)
    assert cfg.get("simulation.duration") == 20.0  # the model's own settings are kept
    m = metrics(simulate(cfg))
    assert m["period"] == pytest.approx(r.measured["period"], rel=0.01)
    assert m["bit_speed_max"] == pytest.approx(r.measured["bit_speed_max"], rel=0.01)


def test_pavone_friction_from_the_torque_speed_curve():
    data = load_config(RIG).to_dict()
    data["friction"] = {"law": "pavone", "static_coefficient": 0.07, "dynamic_coefficient": 0.045, "decay": 0.3}
    cfg = load_config(data).replace({"simulation.duration": 8.0, "simulation.output_step": 0.001})
    ds = synthesize(simulate(cfg), wob="550 N", seed=3)
    start = {"friction.static_coefficient": 0.08, "friction.dynamic_coefficient": 0.05, "friction.decay": 0.5}
    r = identify(ds, cfg, list(start), window=(3.0, 8.0), start=start)
    assert r.fitted["friction.static_coefficient"] == pytest.approx(0.07, rel=0.05)
    assert r.fitted["friction.dynamic_coefficient"] == pytest.approx(0.045, rel=0.05)
    assert r.fitted["friction.decay"] == pytest.approx(0.3, rel=0.1)


def test_table_friction_from_the_torque_speed_curve():
    data = load_config(RIG).to_dict()
    speeds, torques = [0.0, 5.0, 10.0, 15.0, 25.0], [2.4, 2.35, 2.0, 1.75, 1.5]
    data["friction"] = {"law": "table", "speeds": speeds, "torques": torques, "static_torque": 2.8}
    cfg = load_config(data).replace({"simulation.duration": 8.0, "simulation.output_step": 0.001})
    ds = synthesize(simulate(cfg), wob="550 N", seed=4)
    r = identify(ds, cfg.replace({"friction.torques": [2.0] * 5, "friction.static_torque": 3.0}),
                 ["friction.static_torque", "friction.torques"], window=(3.0, 8.0))
    assert r.fitted["friction.static_torque"] == pytest.approx(2.8, rel=0.02)
    got = np.asarray(r.fitted["friction.torques"])
    np.testing.assert_allclose(got[1:4], torques[1:4], rtol=0.05)  # speeds inside the measured slip range
    assert isinstance(r.uncertainty["friction.torques"], tuple)


# ---------------------------------------------------------------------------------------------
# errors


@pytest.mark.parametrize("fit, match", [
    (["string.stifness"], "did you mean 'stiffness'"),
    (["string.stiffness", "string.stiffness"], "twice"),
    (["friction.law"], "cannot be fitted"),
    (["friction.decay"], "friction.law = 'coulomb'"),
    (["simulation.duration"], "numerical setting"),
    (["bit.radius"], "no effect"),
    (["top_drive.speed"], "not used by model"),
    ([], "at least one"),
    ("stiffness", "section.key"),
])
def test_bad_fit_keys(measured, model, fit, match):
    with pytest.raises(ConfigError, match=match):
        identify(measured, model, fit, window=(3.0, 8.0))


def test_bad_feature_and_start(measured, model):
    with pytest.raises(ConfigError, match="did you mean 'period'"):
        identify(measured, model, ["string.stiffness"], window=(3.0, 8.0), features=["periode"])
    with pytest.raises(ConfigError, match="not among the fitted keys"):
        identify(measured, model, ["string.stiffness"], window=(3.0, 8.0), start={"rotor.inertia": 0.02})


def test_window_without_stick_slip(measured, model):
    fast = load_config(RIG).replace({"motor.voltage": "40 V", "simulation.duration": 6.0,
                                     "simulation.output_step": 0.001})
    steady = simulate(fast)
    assert metrics(steady)["regime"] != "stick-slip"
    with pytest.raises(DataError, match="not stick-slip"):
        identify(steady, model, ["string.stiffness"], window=(3.0, 6.0))


# ---------------------------------------------------------------------------------------------
# the real rig run


def test_real_run_fitted_model_reproduces_period_and_peak(tmp_path):
    if not REAL.exists():
        pytest.skip(f"real rig data not found at {REAL}")
    ds = read_measurement(REAL, RIG_MAP)
    keys = ["friction.static_torque", "friction.dynamic_torque", "string.stiffness", "rotor.inertia",
            "motor.voltage"]
    r = identify(ds, RIG, keys, window=(37.0, 41.0), features=("period", "bit_speed_max", "bit_speed_mean"))
    # the fitted TOML as written, simulated as it is by `stickslip simulate`
    path = tmp_path / "fitted.toml"
    path.write_text(r.config.to_toml())
    m = metrics(simulate(path))
    assert m["regime"] == "stick-slip"
    assert m["period"] == pytest.approx(r.measured["period"], rel=0.10)
    assert m["bit_speed_max"] == pytest.approx(r.measured["bit_speed_max"], rel=0.10)
    assert r.measured["period"] == pytest.approx(0.36, rel=0.05)
    for key in keys:
        assert r.fitted[key] > 0 and math.isfinite(r.uncertainty[key])


def test_shipped_fitted_example_reproduces_the_real_run():
    """examples/rig_fitted.toml (written by `stickslip experiment identify`) against the measured figures."""
    m = metrics(simulate(REPO / "examples" / "rig_fitted.toml"))
    assert m["period"] == pytest.approx(0.3645, rel=0.10)
    assert m["bit_speed_max"] == pytest.approx(183.4 * RPM, rel=0.10)
