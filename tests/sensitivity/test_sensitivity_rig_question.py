"""The paper's rig question on the shipped example: which parameters drive the stick-slip severity.

A small version of docs/sensitivity.md (Morris 50 trajectories, Sobol' N = 256): the conclusions
stated there must hold — static torque and motor voltage first, the two dampings negligible, the
rotor inertia acting mostly through interactions (ST well above S1). The thresholds hold for seeds
1–8 at these sizes (checked), not just for the one used here.
"""

from __future__ import annotations

import numpy as np
import pytest

from stickslip import load_config
from stickslip.sensitivity import sensitivity

SPREAD = {"friction.static_torque": 0.2, "friction.dynamic_torque": 0.2, "motor.voltage": 0.3,
          "rotor.inertia": 0.3, "string.stiffness": 0.3, "string.damping": 0.3, "motor.damping": 0.3}
DAMPINGS = {"string.damping", "motor.damping"}


@pytest.fixture(scope="module")
def params():
    cfg = load_config("test_rig.toml")
    return cfg, {k: (cfg.get(k) * (1 - s), cfg.get(k) * (1 + s)) for k, s in SPREAD.items()}


def test_rig_morris_ranking(params):
    cfg, p = params
    ds = sensitivity(cfg, p, output="severity", method="morris", n=50, seed=1)
    assert ds.attrs["n_failed"] == ds.attrs["n_not_converged"] == ds.attrs["n_nan"] == 0
    mu = ds.mu_star.to_series().sort_values(ascending=False)
    assert set(mu.index[:2]) == {"friction.static_torque", "motor.voltage"}
    assert mu[list(DAMPINGS)].max() < 0.1 * mu.iloc[0]
    assert ds.mu.sel(param="friction.static_torque") > 0 > ds.mu.sel(param="motor.voltage")  # more brake, worse


def test_rig_sobol_ranking(params):
    cfg, p = params
    ds = sensitivity(cfg, p, output="severity", method="sobol", n=256, seed=1)
    assert ds.attrs["n_groups_used"] == 256
    st = ds.ST.to_series().sort_values(ascending=False)
    assert list(st.index[:2]) == ["friction.static_torque", "motor.voltage"]
    assert set(st.index[-2:]) == DAMPINGS and st[list(DAMPINGS)].max() < 0.05
    # interactions: the inertia shifts the stick-slip boundary rather than acting alone
    assert float(ds.ST.sel(param="rotor.inertia") - ds.S1.sel(param="rotor.inertia")) > 0.05
    # both regimes are sampled: the severity answers "whether" as well as "how badly"
    frac = np.mean(ds.sample_regime.values == "stick-slip")
    assert 0.3 < frac < 0.9
