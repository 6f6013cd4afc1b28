"""The regenerative bit on the axial–torsional wave solver (``friction.law = "regenerative"``,
docs/waves.md "The regenerative bit"): steady drilling kept at the closed forms, bit bounce when
lightly damped, a steady WOB when heavily damped, the record's lag search, and bad input."""

import math

import numpy as np
import pytest

import stickslip as ss
from test_waves_axial import RPM, cutting

HANGING = 7850 * 9.81 * math.pi / 4 * (0.146529**2 - 0.123024**2) * 500  # the 500-m pipe's weight (N)


def regen(damping, wob=80e3, flat="1 mm", duration=60.0):
    """The cutting config's pipe and rock, the hook load held at the hanging weight − ``wob``, short
    wear flats (their sliding force barely dissipates), axial mud damping ``damping`` (N·s/m/m)."""
    cfg = cutting(friction={"law": "regenerative"}, hoist={"mode": "load", "load": f"{(HANGING - wob) / 1e3} kN"},
                  damping={"mud_damping_factor": "2 N*m*s/rad/m", "axial_mud_damping_factor": f"{damping} N*s/m/m"},
                  simulation={"duration": duration, "output_step": 0.002})
    cfg["wear_flat"] = dict(cfg["wear_flat"], length=flat)
    return cfg


def test_steady_drilling_is_kept_at_the_cutting_closed_forms():
    """From the equilibrium at 60 rpm and 30 m/h (a record of steady drilling behind the bit):
    d_n = 2πV/(nΩ), WOB = a l σ + n a ζ ε d_n, torque = ½ n a² ε d_n + ½ γ μ a² l σ within 1e-9."""
    a, n, eps, zeta, sigma, l, mu = 0.108, 4, 60e6, 0.6, 60e6, 0.011, 0.6
    V, Om = 30 / 3600, 60 * RPM
    dn = 2 * math.pi * V / (n * Om)
    W = a * l * sigma + n * a * zeta * eps * dn
    T = 0.5 * n * a * a * eps * dn + 0.5 * mu * a * a * l * sigma
    ds = ss.simulate(cutting(friction={"law": "regenerative"},
                             simulation={"duration": 5.0, "output_step": 0.05, "initial": "equilibrium"}))
    assert ds.attrs["bit_law"] == "regenerative"
    for var, ref in (("wob", W), ("bit_torque", T), ("depth_of_cut", dn), ("bit_axial_speed", V), ("bit_speed", Om)):
        assert np.max(np.abs(ds[var].values / ref - 1)) < 1e-9, var


def test_lightly_damped_the_bit_bounces():
    """30 N·s/m/m: a regenerative limit cycle in which the bit leaves the rock: WOB exactly 0 (and
    the depth of cut ≤ 0) for more than 5 % of the time, and it still drills down on average."""
    ds = ss.simulate(regen(30)).sel(time=slice(30.0, None))
    lifted = ds.wob.values == 0.0
    assert lifted.mean() > 0.05
    assert np.all(ds.depth_of_cut.values[lifted] <= 0.0) and np.all(ds.bit_torque.values[lifted] == 0.0)
    assert float(ds.bit_axial_speed.mean()) > 0.0
    assert abs(float(ds.wob.mean()) / 80e3 - 1) < 0.05  # the hook load held: the mean WOB is its deficit


def test_heavily_damped_the_wob_is_steady():
    """3000 N·s/m/m: the same bit drills steadily, std(WOB)/mean under 1 %, never lifted."""
    ds = ss.simulate(regen(3000)).sel(time=slice(30.0, None))
    assert float(ds.wob.std() / ds.wob.mean()) < 0.01
    assert np.all(ds.wob.values > 0.0)


def test_the_lag_search_interpolates_the_record_linearly_in_angle():
    """The record's U at an angle: linear between the entries around it, the oldest entry's U before
    the record, found from either side of the last place."""
    from stickslip.models import waves_regen as wr

    hist, hs = wr.new_record(8, 0.0, 0.0, 0.0, 0.0, 1.0, False)
    for k in range(1, 12):  # 11 entries into 8 columns: the oldest kept is k = 4
        hs[wr.H_HEAD] = (hs[wr.H_HEAD] + 1) % 8
        hist[:, int(hs[wr.H_HEAD])] = (0.5 * k, k * k)
        hs[wr.H_COUNT] = min(hs[wr.H_COUNT] + 1, 8)
        hs[wr.H_J] += 1
    assert wr.delayed(hist, hs, 2.75) == pytest.approx(25 + 0.5 * 11)  # between k = 5 and 6
    assert wr.delayed(hist, hs, 4.9) == pytest.approx(81 + 0.8 * 19)
    assert wr.delayed(hist, hs, 2.6) == pytest.approx(25 + 0.2 * 11)
    assert wr.delayed(hist, hs, 0.1) == 16.0  # before the oldest entry


@pytest.mark.parametrize("change,message", [
    ({"bit.blades": 0}, "bit.blades: must be a positive whole number, got 0"),
    ({"dynamics.axial": False}, "friction.law: 'regenerative' needs dynamics.axial = true"),
    ({"rock.cutting_ratio": -1}, "rock.cutting_ratio: must be positive"),
], ids=["zero blades", "no axial wave", "negative cutting ratio"])
def test_bad_input_is_one_line_naming_the_field(change, message):
    cfg = cutting(friction={"law": "regenerative"})
    for k, v in change.items():
        sec, _, key = k.partition(".")
        cfg[sec] = dict(cfg[sec], **{key: v})
    with pytest.raises(ss.ConfigError) as exc:
        ss.simulate(cfg)
    assert str(exc.value).startswith(message) and "\n" not in str(exc.value)
