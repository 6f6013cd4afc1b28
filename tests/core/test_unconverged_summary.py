"""The summary of a run that never recognised its steady state: over whole stick-slip cycles while
the bit still sticks at the end, breakaway to breakaway.

Before, it covered the last returns to the Poincaré section (maxima of the bit speed): on a long
string whose higher modes put many maxima into each slip phase those were the last ripples of one
phase, so an irregular stick-slip run could be summarised as "oscillating" with a swing of 1e-4.
"""

import numpy as np
import pytest

import stickslip as ss


def test_unrecognised_stick_slip_is_summarised_over_whole_cycles(full_scale_path):
    """A periodic stick-slip run whose recognition is switched off (a steady tolerance no integration
    meets): the whole-cycle summary equals the recognised cycle's metrics."""
    cfg = ss.load_config(full_scale_path).replace({"top_drive.speed": "60 rpm", "simulation.duration": 120.0})
    done = ss.simulate(cfg).attrs
    open_ = ss.simulate(cfg.replace({"simulation.steady_tolerance": 1e-300})).attrs
    assert done["status"] == "converged" and open_["status"] == "not converged"
    assert done["steady_regime"] == open_["steady_regime"] == "stick-slip"
    for k in ("period", "bit_speed_max", "bit_speed_mean", "stick_fraction"):
        assert open_[f"steady_{k}"] == pytest.approx(done[f"steady_{k}"], rel=1e-6), k
    assert open_["steady_bit_speed_min"] == 0.0 == done["steady_bit_speed_min"]
    # the last whole cycles of the run: NB // 2 = 8 of them
    assert open_["steady_start"] + 8 * open_["steady_period"] < 120.0


def test_the_whole_cycle_summary_agrees_with_the_samples(full_scale_path):
    """Its window: from the first breakaway it spans to the end of the run. The peak is the located
    maximum (the samples, 10 ms apart, reach it within their spacing), the stick fraction and mean
    speed those of whole cycles (the samples' include the part-cycle after the last breakaway)."""
    cfg = ss.load_config(full_scale_path).replace({"top_drive.speed": "60 rpm", "simulation.duration": 120.0,
                                                    "simulation.steady_tolerance": 1e-300})
    ds = ss.simulate(cfg)
    a = ds.attrs
    t, w = ds.time.values, ds.bit_speed.values
    win = t >= a["steady_start"]
    assert w[win].max() <= a["steady_bit_speed_max"] <= w[win].max() * (1 + 1e-3)
    stuck = ds.stuck.values.astype(bool)
    breakaways = t[1:][stuck[:-1] & ~stuck[1:]]
    last = breakaways[-1]
    cycles = win & (t < last)
    assert a["steady_stick_fraction"] == pytest.approx(stuck[cycles].mean(), abs=2e-3)
    assert a["steady_bit_speed_mean"] == pytest.approx(w[cycles].mean(), rel=2e-3)
    n = round((last - a["steady_start"]) / a["steady_period"])
    dt = float(cfg.get("simulation.output_step"))  # sampled breakaways: within one sample
    assert n >= 2 and np.diff(breakaways[-n - 1:]) == pytest.approx(a["steady_period"], abs=1.01 * dt)
