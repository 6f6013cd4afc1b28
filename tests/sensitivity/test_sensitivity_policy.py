"""Failed, not-converged and NaN points: reported, never given to SALib, whole blocks dropped."""

from __future__ import annotations

import importlib

import numpy as np
import pytest

from stickslip.errors import ConfigError
from stickslip.io import load_dataset, save_dataset
from stickslip.sensitivity import sensitivity

RIG = "test_rig.toml"
# static torque may fall below dynamic (an invalid config: "failed"), low voltages leave the bit stuck
OVERLAP = {"friction.static_torque": (1.8, 3.0), "friction.dynamic_torque": (1.5, 2.5), "motor.voltage": (3.0, 14.0)}
evaluate_mod = importlib.import_module("stickslip.sensitivity.evaluate")


def fake_runner(monkeypatch, status_of, value_of=None):
    """Replace the sweep runner by a formula: status and output decided per point."""
    calls = []

    def run_many(config, points, *, initial="rest", scheduler=None, progress=None, **kw):
        calls.append({"n": len(points), "scheduler": scheduler})
        st = np.array([status_of(p) for p in points], dtype=object)
        y = np.array([value_of(p) if value_of else 1.0 for p in points], float)
        y[np.char.startswith(st.astype(str), "failed")] = np.nan
        reg = np.where(np.isfinite(y), "stick-slip", "unknown")
        return {k: y.copy() for k in ("severity", "bit_speed_max", "bit_speed_min", "bit_speed_mean",
                                       "stick_fraction", "period")} | {"status": st.astype(str), "regime": reg}

    monkeypatch.setattr(evaluate_mod, "run_many", run_many)
    return calls


FAKE_CFG = {"model": "drill_string", "lumped": {"stiffness": 500.0, "bit_inertia": 400.0},
            "top_drive": {"mode": "speed", "speed": 6.0},
            "friction": {"law": "coulomb", "static_torque": 12e3, "dynamic_torque": 8e3}}
FAKE_PARAMS = {"lumped.stiffness": (0.0, 1.0), "lumped.bit_inertia": (0.0, 1.0)}


def _status(p):
    a, b = p["lumped.stiffness"], p["lumped.bit_inertia"]
    if a > 0.9:
        return "failed: step size underflow"
    if b > 0.9:
        return "not converged"
    return "converged"


@pytest.mark.parametrize("method,size", [("sobol", 6), ("morris", 3)])
def test_whole_groups_dropped_and_counted(monkeypatch, method, size):
    calls = fake_runner(monkeypatch, _status, lambda p: p["lumped.stiffness"] + 2 * p["lumped.bit_inertia"])
    ds = sensitivity(FAKE_CFG, FAKE_PARAMS, output="severity", method=method, n=64 if method == "sobol" else 30,
                     seed=4)
    assert len(calls) == 1  # one runner call with every sample
    st = ds.sample_status.values
    X = ds.X.values
    assert ds.attrs["n_failed"] == int(np.sum(X[:, 0] > 0.9)) > 0
    assert ds.attrs["n_not_converged"] == int(np.sum((X[:, 1] > 0.9) & (X[:, 0] <= 0.9))) > 0
    assert ds.attrs["n_nan"] == 0
    bad = (st != "converged").reshape(-1, size).any(axis=1)
    used = ds.sample_used.values.reshape(-1, size)
    assert np.all(used == (~bad)[:, None])  # whole blocks / trajectories, and exactly the clean ones
    assert ds.attrs["n_groups_used"] == int((~bad).sum()) == ds.attrs["n_used"] // size
    assert np.all(np.isfinite(ds.Y.values[ds.sample_used.values == 1]))


def test_sobol_on_reduced_blocks_equals_salib_directly(monkeypatch):
    """What is analysed is SALib on the clean blocks only (SALib infers N' = size / (2D + 2))."""
    from SALib.analyze import sobol

    fake_runner(monkeypatch, _status, lambda p: np.sin(3 * p["lumped.stiffness"]) + p["lumped.bit_inertia"] ** 2)
    ds = sensitivity(FAKE_CFG, FAKE_PARAMS, output="severity", method="sobol", n=128, seed=9)
    keep = ds.sample_used.values == 1
    problem = {"num_vars": 2, "names": list(FAKE_PARAMS), "bounds": [[0, 1], [0, 1]]}
    rng_seed = int(np.random.SeedSequence(9).generate_state(1)[0]) + 1
    S = sobol.analyze(problem, ds.Y.values[keep], calc_second_order=True, seed=rng_seed)
    np.testing.assert_allclose(ds.S1.values, S["S1"])
    np.testing.assert_allclose(ds.ST_conf.values, S["ST_conf"])


def test_scheduler_passed_to_the_runner(monkeypatch):
    calls = fake_runner(monkeypatch, lambda p: "converged")
    sensitivity(FAKE_CFG, {"lumped.stiffness": (1.0, 2.0)}, output="period", method="oat", n=3,
                scheduler="tcp://127.0.0.1:8786")
    assert calls == [{"n": 4, "scheduler": "tcp://127.0.0.1:8786"}]


def test_real_failures_and_stuck_points_on_the_rig():
    ds = sensitivity(RIG, OVERLAP, output="severity", method="sobol", n=64, seed=2)
    a = ds.attrs
    st, reg, X = ds.sample_status.values, ds.sample_regime.values, ds.X.values
    failed = np.char.startswith(st.astype(str), "failed")
    assert a["n_failed"] == failed.sum() > 0
    assert np.all(failed == (X[:, 0] < X[:, 1]))  # exactly the points with static < dynamic torque
    assert "must not be below dynamic_torque" in st[failed][0]
    assert a["n_nan"] == int(np.sum(reg == "stuck")) > 0  # stuck bit: severity NaN
    assert 8 <= a["n_groups_used"] < a["n_groups"] == 64
    assert np.all(np.isfinite(ds.S1.values)) and np.all(np.isfinite(ds.ST_conf.values))
    # "zero" keeps the stuck points (as severity 0) but still drops the failed ones
    dz = sensitivity(RIG, OVERLAP, output="severity", method="sobol", n=64, seed=2, nan_policy="zero")
    assert a["n_groups_used"] < dz.attrs["n_groups_used"] < 64
    assert dz.attrs["n_nan"] == a["n_nan"] and dz.attrs["nan_policy"] == "zero"


def test_netcdf_round_trip(tmp_path):
    ds = sensitivity(RIG, OVERLAP, output="severity", method="morris", n=30, seed=2)
    back = load_dataset(save_dataset(ds, tmp_path / "m.nc"))
    assert list(back.param.values) == list(OVERLAP)
    assert back.attrs["n_failed"] == ds.attrs["n_failed"] > 0 and back.attrs["method"] == "morris"
    assert "test_rig" in back.attrs["config"] and "dists" in back.attrs["bounds"]
    assert str(back.sample_status.values[0]) == str(ds.sample_status.values[0])
    np.testing.assert_allclose(back.mu_star.values, ds.mu_star.values)


def test_too_few_usable_blocks_is_a_clear_error():
    with pytest.raises(ConfigError, match=r"only \d+ of 16 Saltelli blocks .* sample_status") as e:
        sensitivity(RIG, {"friction.static_torque": (1.0, 2.0), "friction.dynamic_torque": (1.9, 2.5)},
                    output="severity", method="sobol", n=16)
    assert "\n" not in str(e.value)


def test_constant_output_is_a_clear_error():
    # well above the critical voltage the rig always turns steadily: severity is 0 everywhere
    with pytest.raises(ConfigError, match="is constant"):
        sensitivity(RIG, {"motor.voltage": (25.0, 30.0), "string.stiffness": (1.8, 2.2)}, output="severity",
                    method="morris", n=6)
