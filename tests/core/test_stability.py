"""Steady rotation loses stability where the linear theory says (the lower edge of the jump).

Speed mode, bit sliding at Ω: linearised, J1 δΩ'' + (C1 + Cs + T'(Ω)) δΩ' + k δΩ = 0, with the Pavone
slope T'(Ω) = −WOB·R·(μs − μc)·γ·e^(−γΩ). Steady rotation is stable iff C1 + Cs + T'(Ω) > 0, i.e. above

    Ω_c = ln(WOB·R·(μs − μc)·γ / (C1 + Cs)) / γ.
"""

import math

import numpy as np
import pytest

import stickslip as ss


def critical_speed(p):
    f = p.friction
    return math.log(f.wob * f.radius * (f.static_coefficient - f.dynamic_coefficient) * f.decay
                    / (p.bit_damping + p.string_damping)) / f.decay


@pytest.mark.parametrize("wob", ["60 kN", "100 kN", "150 kN"])
def test_equilibrium_stability_switches_at_the_linear_limit(full_scale_path, wob):
    cfg = ss.load_config(full_scale_path).replace({"bit.wob": wob, "simulation.initial": "equilibrium",
                                                    "simulation.duration": 40.0})
    wc = critical_speed(cfg.params)
    above = ss.simulate(cfg.replace({"top_drive.speed": wc * 1.01}))
    below = ss.simulate(cfg.replace({"top_drive.speed": wc * 0.99}))
    assert above.attrs["status"] == "converged" and above.attrs["steady_regime"] == "steady"
    assert below.attrs["steady_regime"] == "unknown"  # an unstable equilibrium, never called steady


def test_down_sweep_leaves_steady_rotation_at_the_linear_limit(full_scale_path):
    cfg = ss.load_config(full_scale_path)
    wc = critical_speed(cfg.params)  # 4.70 rad/s = 44.8 rpm at 100 kN
    rpm = np.arange(70.0, 30.0, -1.0)
    ds = ss.bifurcation(cfg, "top_drive.speed", [f"{r} rpm" for r in rpm], initial="down", progress=False)
    w = ds["top_drive.speed"].values
    steady = (ds.regime.values == "steady") & (ds.status.values == "converged")
    assert steady[w > wc * 1.05].all()
    assert not steady[w < wc].any()
    assert (ds.regime.values[w < wc * 0.95] == "stick-slip").all()
