"""estimate_bit_speed against the wave solver (exact waves, exact wall contact) at the run's 50 Hz
and from 1-Hz point samples: (a) a uniform lossless pipe in stick-slip, (b) the components well
with its wall friction. Bounds: the errors measured by benchmarks/bit_speed_estimate.py
(docs/field_logs.md) with a small margin."""

import copy
import tomllib
from pathlib import Path

import numpy as np
import pytest

import stickslip as ss
from stickslip.fieldlog import estimate_bit_speed

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


def _case(name):
    if name == "uniform":
        d = tomllib.loads((EXAMPLES / "aarsnes_shor_well_a.toml").read_text())
        d["section"] = [dict(d["section"][0], length="2000 m")]
        d.pop("contact")
        d["damping"] = {"mud_damping_factor": "0 N*m*s/rad/m"}
    else:
        d = tomllib.loads((EXAMPLES / "aarsnes_shor_well_a_components.toml").read_text())
    d["dynamics"] = {"method": "characteristics"}
    d["discretization"] = {"element_length": "10 m"}
    d["simulation"] = dict(d["simulation"], duration="120 s", output_step="0.02 s")
    return d


def _rms(est, truth, t, mean):
    sel = (t > 30.0) & np.isfinite(est)
    assert sel.sum() > 0.9 * np.count_nonzero(t > 30.0) - 2 * 0.9 / (t[1] - t[0]) - 2
    return np.sqrt(np.mean((est[sel] - truth[sel]) ** 2)) / mean


# measured (benchmarks/bit_speed_estimate.py): full rate 0.14 % / 0.93 %, 1-Hz points 37.6 % / 12.6 %
@pytest.mark.parametrize("name, full, one_hz", [("uniform", 0.002, 0.39), ("components", 0.011, 0.135)])
def test_bit_speed_estimate_error_at_full_rate_and_at_1_hz(name, full, one_hz):
    cfg = _case(name)
    run = ss.simulate(cfg)
    assert ss.metrics(run)["regime"] == "stick-slip"
    t, w = run.time.values, run.bit_speed.values
    mean = np.mean(w[t > 30.0])
    assert _rms(estimate_bit_speed(run, cfg).values, w, t, mean) < full
    r1 = run.isel(time=slice(None, None, 50))
    e1 = estimate_bit_speed(r1, cfg).values
    err1 = _rms(e1, r1.bit_speed.values, r1.time.values, mean)
    assert err1 < one_hz
    # the floor of any estimate from 1-Hz samples: the truth against its own 0.5-Hz band
    W = np.fft.rfft(np.concatenate([w, w[::-1]]))
    band = np.fft.irfft(W * (np.fft.rfftfreq(2 * w.size, t[1] - t[0]) < 0.5), 2 * w.size)[: w.size]
    assert _rms(band, w, t, mean) < err1
