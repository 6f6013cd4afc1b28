"""Parameter ranges with units, distributions, and the one-line errors for bad input."""

from __future__ import annotations

import math

import numpy as np
import pytest

from stickslip import load_config
from stickslip.errors import ConfigError
from stickslip.sensitivity import sensitivity
from stickslip.sensitivity.problem import parse_params, parse_range_text

FULL = "full_scale.toml"
RIG = "test_rig.toml"
RPM = math.pi / 30


def test_ranges_with_units_are_converted_with_the_key_dimension():
    cfg = load_config(FULL)
    (wob, speed, decay, plain) = parse_params(cfg, {"bit.wob": "80kN:120kN", "top_drive.speed": ("40 rpm", "80 rpm"),
                                                     "friction.decay": (0.6, "1.2 s/rad"),
                                                     "damping.top": "300:500"})
    assert (wob.low, wob.high, wob.units, wob.nominal) == (80e3, 120e3, "N", 100e3)
    assert speed.low == pytest.approx(40 * RPM) and speed.high == pytest.approx(80 * RPM)
    assert (decay.low, decay.high, plain.low, plain.high) == (0.6, 1.2, 300.0, 500.0)
    assert parse_range_text("bit.wob=80 kN:120 kN") == ("bit.wob", ("80 kN", "120 kN"))
    assert parse_range_text("string.stiffness=1.5:2.5") == ("string.stiffness", (1.5, 2.5))


def test_distributions_map_to_salib():
    cfg = load_config(FULL)
    ps = parse_params(cfg, {"bit.wob": ("norm", "100 kN", "10 kN"), "friction.decay": ("triang", 0.6, 0.9, 1.2),
                            "damping.top": ("lognorm", "425 N*m*s/rad", 0.2),
                            "friction.static_coefficient": ("truncnorm", 0.6, 1.0, 0.8, 0.1)})
    assert ps[0].bounds == (100e3, 10e3) and ps[0].low == pytest.approx(100e3 - 1.96 * 10e3, rel=1e-3)
    assert ps[1].bounds == pytest.approx((0.6, 1.2, 0.5))
    assert ps[2].bounds == pytest.approx((math.log(425), 0.2))
    ds = sensitivity(FULL, {"bit.wob": ("norm", "100 kN", "10 kN"), "friction.decay": ("triang", 0.6, 0.9, 1.2)},
                     output="bit_speed_max", method="sobol", n=8, seed=1)
    wob = ds.X.sel(param="bit.wob").values
    assert abs(np.mean(wob) - 100e3) < 5e3 and 5e3 < np.std(wob) < 15e3
    assert list(ds.distribution.values) == ["norm", "triang"]
    with pytest.raises(ConfigError, match="Morris needs a bounded distribution"):
        sensitivity(FULL, {"bit.wob": ("norm", "100 kN", "10 kN")}, output="severity", method="morris")


@pytest.mark.parametrize("params,kw,match", [
    ({"bit.wobb": (1, 2)}, {}, r"^bit\.wobb: unknown key 'wobb' in \[bit\] \(did you mean 'wob'\?\)$"),
    ({"rotor.inertia": (1, 2)}, {}, r"section \[rotor\] is not used by model 'drill_string'"),
    ({"bit.wob": ("120 kN", "80 kN")}, {}, r"^bit\.wob: LOW must be below HIGH, got 120000 >= 80000 N$"),
    ({"bit.wob": (5, 5)}, {}, "LOW must be below HIGH"),
    ({"friction.law": (1, 2)}, {}, "is a choice, not a numeric parameter"),
    ({"friction.speeds": (1, 2)}, {}, "is a list, not a numeric parameter"),
    ({"bit.wob": ("1 kg", "2 kg")}, {}, "expected N"),
    ({"bit.wob": ("gauss", 1, 2)}, {}, "expected .LOW, HIGH. or"),
    ({"bit.wob": ("norm", 1)}, {}, "takes 2 values"),
    ({}, {}, "at least one parameter"),
    ({"bit.wob": (1, 2)}, {"output": "sevrity"}, r"^output: must be one of .* \(did you mean 'severity'\?\)$"),
    ({"bit.wob": (1, 2)}, {"method": "sobl"}, r"^method: .*\(did you mean 'sobol'\?\)$"),
    ({"bit.wob": (1, 2)}, {"n": 100}, r"power of 2 .* got 100 \(use 64 or 128\)"),
    ({"bit.wob": (1, 2)}, {"method": "morris", "n": 1}, "at least 4 trajectories"),
    ({"bit.wob": (1, 2)}, {"nan_policy": "ignore"}, "nan_policy"),
    ({"bit.wob": (1, 2)}, {"seed": -1}, "seed"),
    ({"top_drive.speed": (1, 2)}, {"output": "critical_rpm"}, "cannot also be a varied parameter"),
    ({"bit.wob": (1, 2)}, {"output": "critical_rpm", "rpm_range": (5, 2)}, "rpm_range"),
])
def test_bad_input_is_one_line_config_error(params, kw, match):
    with pytest.raises(ConfigError, match=match) as e:
        sensitivity(FULL, params, **{"output": "severity", "method": "sobol", **kw})
    assert "\n" not in str(e.value)


def test_critical_rpm_needs_an_imposed_speed():
    cfg = load_config(FULL).replace({"top_drive.mode": "torque"})
    with pytest.raises(ConfigError, match="top_drive.mode = 'speed' or 'pi'"):
        sensitivity(cfg, {"bit.wob": (8e4, 1.2e5)}, output="critical_rpm", method="oat")
