"""The Aarsnes–Shor well off bottom at 60 rpm (issue 21): which friction law and damping give the
> 100 rpm swing of the bit speed. Aarsnes & Shor's published code holds a node at static friction
while |ω| < o_thres = 1 rad/s (their synthetic case) and applies the dynamic value above; the
lumped engine's regularised wall law with ε = 0.5 rad/s (static peak at ε, dynamic from 2ε =
o_thres) is the closest of our laws. Measured and explained in docs/waves.md, "Off bottom"."""

import numpy as np
import pytest

import stickslip as ss

RPM = np.pi / 30


def _swing(method, mus, config="aarsnes_shor_well_a.toml", **change):
    cfg = ss.load_config(config).replace(
        {"dynamics.method": method, "bit.wob": 0.0, "top_drive.mode": "pi",
         "contact.static_friction_coefficient": mus, "simulation.duration": 120.0,
         "simulation.output_step": 0.01, **change})
    w = ss.simulate(cfg).bit_speed.sel(time=slice(60.0, 120.0)).values / RPM
    return w.max() - w.min(), w.mean()


def test_static_band_of_the_published_law_gives_the_large_off_bottom_swing():
    """Static friction held to 0.5–1 rad/s (the paper's law) with μs/μk = 0.885/0.425: the string
    stick-slips with the bit off bottom (measured 167.9 rpm); with μs = μk it does not (4.5 rpm)."""
    shipped = "aarsnes_shor_well_a_off_bottom.toml"  # the band law: regularization_speed 0.5 rad/s
    swing, mean = _swing("lumped", 0.885, shipped)
    assert swing > 100.0 and mean == pytest.approx(60.0, abs=3.0)
    swing, mean = _swing("lumped", 0.425, shipped)
    assert swing < 10.0 and mean == pytest.approx(60.0, abs=1.0)


def test_exact_stick_at_zero_law_with_the_shipped_damping_does_not_swing():
    """Static friction only at ω = 0 (the wave solver's exact law; the lumped law at ε = 0.01 rad/s
    agrees): the start-up breakaway decays to a swing under 10 rpm (measured 5.0 rpm) — unless the
    mud damping is taken away (measured 128 rpm)."""
    swing, _ = _swing("characteristics", 0.885)
    assert swing < 10.0
    swing, _ = _swing("characteristics", 0.885, **{"damping.mud_damping_factor": 0.0})
    assert swing > 100.0
