"""Sobol' indices where they are known: the undamped Coulomb cycle's peak bit speed.

With no damping, Coulomb friction (Ts > Td) and an imposed top speed v, every start from rest
ends on the stick-slip cycle whose peak bit speed is  v + sqrt((Ts − Td)² / (k·J1) + v²).
The simulator's indices of ``bit_speed_max`` must agree (1) with SALib run on that formula over
the very same sample, to the simulator's accuracy, and (2) with the exact indices of the formula
(Gauss–Legendre quadrature of the variance decomposition), within the confidence intervals.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from stickslip.sensitivity import sensitivity

J1, TD = 400.0, 8e3
CONFIG = {
    "model": "drill_string", "lumped": {"stiffness": 500.0, "bit_inertia": J1},
    "top_drive": {"mode": "speed", "speed": "60 rpm"},
    "friction": {"law": "coulomb", "static_torque": "12 kN*m", "dynamic_torque": "8 kN*m"},
    "simulation": {"duration": "200 s", "rtol": 1e-8},
}
# Ts stays above Td = 8 kN·m over its range; damping.top has no effect with an imposed top speed
PARAMS = {"top_drive.speed": ("30 rpm", "90 rpm"), "friction.static_torque": ("10 kN*m", "14 kN*m"),
          "lumped.stiffness": (300.0, 700.0), "damping.top": (0.0, 1000.0)}
BOUNDS = np.array([[math.pi, 3 * math.pi], [10e3, 14e3], [300.0, 700.0], [0.0, 1000.0]])
# the simulator's peak is accurate to ~1e-8 relative (rtol 1e-8): index differences from it are
# O(1e-7); 1e-3 is a generous allowance on top of the bootstrap CI for the comparison with the truth
SLACK = 1e-3


def peak(X):
    v, Ts, k = X[:, 0], X[:, 1], X[:, 2]
    return v + np.sqrt((Ts - TD) ** 2 / (k * J1) + v**2)


def exact_indices(npts=48):
    """S1 and ST of the formula on the uniform box by tensor Gauss–Legendre quadrature."""
    x, w = np.polynomial.legendre.leggauss(npts)
    w = w / 2
    g = [lo + (x + 1) / 2 * (hi - lo) for lo, hi in BOUNDS[:3]]
    V, T, K = np.meshgrid(*g, indexing="ij")
    F = peak(np.stack([V.ravel(), T.ravel(), K.ravel()], axis=1)).reshape(V.shape)
    W = w[:, None, None] * w[None, :, None] * w[None, None, :]
    mean = (W * F).sum()
    var = (W * (F - mean) ** 2).sum()
    s1, st = [], []
    for i in range(3):
        others = tuple(a for a in range(3) if a != i)
        cond = (W * F).sum(axis=others) / W.sum(axis=others)  # E[f | x_i]
        s1.append((w * (cond - mean) ** 2).sum() / var)
        rest = (W * F).sum(axis=i, keepdims=True) / W.sum(axis=i, keepdims=True)  # E[f | x_~i]
        st.append((W * (F - rest) ** 2).sum() / var)
    return np.array(s1 + [0.0]), np.array(st + [0.0])


@pytest.fixture(scope="module")
def sobol_ds():
    return sensitivity(CONFIG, PARAMS, output="bit_speed_max", method="sobol", n=512, seed=3)


def test_simulated_peaks_match_closed_form(sobol_ds):
    ds = sobol_ds
    assert ds.attrs["n_used"] == ds.attrs["n_samples"] == 512 * 10
    assert set(ds.sample_regime.values) == {"stick-slip"}
    np.testing.assert_allclose(ds.X.values.min(0), BOUNDS[:, 0], rtol=0, atol=1e-3 * np.ptp(BOUNDS, 1).max())
    np.testing.assert_allclose(ds.Y.values, peak(ds.X.values), rtol=1e-6)


def test_indices_equal_salib_on_the_formula_same_sample(sobol_ds):
    from SALib.analyze import sobol

    ds = sobol_ds
    problem = {"num_vars": 4, "names": list(PARAMS), "bounds": BOUNDS.tolist()}
    S = sobol.analyze(problem, peak(ds.X.values), calc_second_order=True, seed=11)
    for name in ("S1", "ST"):
        np.testing.assert_allclose(ds[name].values, S[name], atol=1e-5, err_msg=name)
    np.testing.assert_allclose(np.nan_to_num(ds.S2.values), np.nan_to_num(S["S2"]), atol=1e-5)


def test_indices_agree_with_exact_within_confidence_intervals(sobol_ds):
    ds = sobol_ds
    s1, st = exact_indices()
    assert s1[0] > 0.5 and s1[1] > 0.3 and 0.03 < s1[2] < 0.1  # a non-trivial ranking: speed, Ts, k
    for name, exact in (("S1", s1), ("ST", st)):
        err = np.abs(ds[name].values - exact)
        conf = ds[f"{name}_conf"].values
        assert np.all(conf[:3] > 0) and np.all(conf < 0.15), (name, conf)
        assert np.all(err <= conf + SLACK), (name, ds[name].values, exact, conf)
    # the inert parameter (top damping under an imposed top speed) gets exactly nothing
    assert abs(float(ds.ST.sel(param="damping.top"))) < 1e-9
    order = list(ds.param.values[np.argsort(-ds.ST.values)])
    assert order[:3] == ["top_drive.speed", "friction.static_torque", "lumped.stiffness"]


def test_morris_on_the_closed_form():
    """Morris μ* of the simulator equals μ* of the formula on the same trajectories."""
    from SALib.analyze import morris

    ds = sensitivity(CONFIG, PARAMS, output="bit_speed_max", method="morris", n=20, seed=5)
    problem = {"num_vars": 4, "names": list(PARAMS), "bounds": BOUNDS.tolist()}
    S = morris.analyze(problem, ds.X.values, peak(ds.X.values), num_levels=4)
    np.testing.assert_allclose(ds.mu_star.values, S["mu_star"], rtol=1e-6, atol=1e-9)
    np.testing.assert_allclose(ds.sigma.values, S["sigma"], rtol=1e-5, atol=1e-9)
    assert float(ds.mu_star.sel(param="damping.top")) < 1e-9
    assert ds.mu.sel(param="top_drive.speed") > 0 and ds.mu.sel(param="lumped.stiffness") < 0
