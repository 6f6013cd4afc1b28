"""Synthetic measurements (stickslip.experiment.synthetic) and their round trip through the readers."""

from __future__ import annotations

import math
import tomllib

import numpy as np
import pytest
import xarray as xr

from stickslip.errors import ConfigError, DataError
from stickslip.experiment.readers import read_measurement
from stickslip.experiment.synthetic import synthesize, write_measurement

RPM = math.pi / 30.0
FORMATS = ("mat", "csv", "tdms")
F_SLIP = 2.8  # Hz, the rig's stick-slip frequency
AMPLITUDE = 6.0  # rad/s


def simulation(duration=5.0, dt=5e-4):
    """A simulator-like dataset on a 0.5 ms grid: analytic speeds, their exact angles, torque."""
    t = np.arange(int(round(duration / dt)) + 1) * dt
    w = 2 * np.pi * F_SLIP
    bit_speed = 8.7 + AMPLITUDE * np.sin(w * t)
    bit_angle = 8.7 * t + AMPLITUDE * (1 - np.cos(w * t)) / w
    top_speed = 8.4 + 0.5 * np.sin(w * t + 1.0)
    top_angle = 8.4 * t + 0.5 * (np.cos(1.0) - np.cos(w * t + 1.0)) / w
    return xr.Dataset(
        {
            "bit_speed": ("time", bit_speed),
            "top_speed": ("time", top_speed),
            "bit_angle": ("time", bit_angle),
            "top_angle": ("time", top_angle),
            "bit_torque": ("time", 2.0 + 0.8 * np.cos(w * t)),
            "surface_torque": ("time", 2.5 + 0.1 * np.cos(w * t)),
        },
        coords={"time": t},
    )


@pytest.fixture(scope="module")
def measured():
    return synthesize(simulation(), wob="500 N", dropout_rate=0.0)


# ---------------------------------------------------------------------------------------------
# synthesize


def test_resampled_quantised_and_noisy(measured):
    sim = simulation()
    assert measured.sizes["time"] == 5001
    np.testing.assert_allclose(np.diff(measured.time), 1e-3, rtol=1e-9)
    step = 2 * np.pi / 1000
    counts = measured.bit_angle.values / step
    np.testing.assert_allclose(counts, np.round(counts), atol=1e-6)  # whole counts
    truth = np.interp(measured.time, sim.time, sim.bit_angle)
    assert np.all((truth - measured.bit_angle.values >= -1e-9) & (truth - measured.bit_angle.values < step + 1e-9))
    assert measured.bit_angle.attrs["counts_per_rev"] == 1000
    noise = measured.bit_speed.values - np.interp(measured.time, sim.time, sim.bit_speed)
    assert noise.std() == pytest.approx(0.5 * RPM, rel=0.05)
    assert measured.wob.values.mean() == pytest.approx(500.0, abs=0.2)
    assert measured.wob.values.std() == pytest.approx(2.0, rel=0.05)
    assert measured.bit_speed.attrs["units"] == "rad/s"


def test_seed_reproducible():
    sim = simulation(1.0)
    a, b, c = synthesize(sim, seed=3), synthesize(sim, seed=3), synthesize(sim, seed=4)
    np.testing.assert_array_equal(a.bit_speed, b.bit_speed)
    assert not np.array_equal(a.bit_speed, c.bit_speed)


def test_angle_integrated_from_speed_when_missing():
    sim = simulation(1.0).drop_vars(["bit_angle", "top_angle"])
    out = synthesize(sim, counts_per_rev=None)
    t = out.time.values
    exact = 8.7 * t + AMPLITUDE * (1 - np.cos(2 * np.pi * F_SLIP * t)) / (2 * np.pi * F_SLIP)
    # trapezoidal rule on the 0.5 ms grid: error <= t * h**2 / 12 * max|speed''| = 4e-6 rad
    np.testing.assert_allclose(out.bit_angle, exact, atol=1e-5)


def test_dropouts_injected_and_marked():
    sim = simulation(10.0)
    clean = synthesize(sim, dropout_rate=0.0, seed=5)
    dropped = synthesize(sim, dropout_rate=3.0, seed=5)
    mask = dropped.top_speed_dropout.values
    events = dropped.top_speed_dropout.attrs["events"]
    assert 15 <= events <= 45  # Poisson(30), minus the few rejected as overlapping
    offset = clean.top_speed.values - dropped.top_speed.values  # same noise: same seed, drawn first
    assert offset.max() == pytest.approx(200 * RPM, rel=0.05)
    assert np.all(offset[~mask] == 0) and np.all(offset[mask] > 0)
    np.testing.assert_array_equal(clean.bit_speed, dropped.bit_speed)


def test_synthesize_input_errors():
    with pytest.raises(DataError, match="ds.time"):
        synthesize(xr.Dataset({"bit_speed": ("x", np.ones(3))}))
    with pytest.raises(ConfigError, match="speed_noise"):
        synthesize(simulation(0.1), speed_noise="0.5 N")


# ---------------------------------------------------------------------------------------------
# write_measurement → read_measurement


@pytest.mark.parametrize("fmt", FORMATS)
def test_round_trip(tmp_path, measured, fmt):
    path = tmp_path / f"run.{fmt}"
    cmap = write_measurement(measured, path, channels_path=tmp_path / "map.toml")
    assert tomllib.loads((tmp_path / "map.toml").read_text()) == cmap
    assert cmap["channels"]["bit_angle"] == {"name": "bit_angle", "unit": "count", "counts_per_rev": 1000}
    assert cmap["channels"]["bit_speed"]["unit"] == "rpm"
    back = read_measurement(path, tmp_path / "map.toml")
    np.testing.assert_allclose(back.time, measured.time, rtol=0, atol=1e-12)
    # CSV keeps 12 significant digits; mat and tdms are binary float64
    for key in ("bit_speed", "top_speed", "bit_torque", "surface_torque", "wob"):
        np.testing.assert_allclose(back[key], measured[key], rtol=1e-11, atol=1e-12, err_msg=key)
    np.testing.assert_allclose(back.bit_angle, measured.bit_angle, rtol=1e-15, atol=1e-12)  # whole counts
    assert back.attrs["quality_bit_speed_dropouts"] == 0 and back.attrs["quality_top_speed_dropouts"] == 0
    assert back.attrs["format"] == fmt


@pytest.mark.parametrize("fmt", FORMATS)
def test_encoder_counts_give_speed_within_quantisation_and_filter_bounds(tmp_path, fmt):
    from scipy.signal import savgol_coeffs

    sim = simulation()
    measured = synthesize(sim, speed_noise=0.0)
    cmap = write_measurement(measured, tmp_path / f"enc.{fmt}", variables=["bit_angle", "bit_torque"])
    assert "bit_speed" not in cmap["channels"]
    back = read_measurement(tmp_path / f"enc.{fmt}", cmap)
    assert back.bit_speed.attrs["derived_from"] == "bit_angle"
    truth = np.interp(back.time, sim.time, sim.bit_speed)
    error = (back.bit_speed.values - truth)[10:-10]  # interior: the centred 21-point filter

    # Justification of the tolerance. The 21-point quadratic Savitzky-Golay derivative is
    # speed = sum(c_k * angle_k) with antisymmetric c (sum c = 0). (1) Quantisation: floor()
    # makes an error in [-q, 0); the constant part -q/2 cancels, the rest is within ±q/2, so the
    # worst case is (q/2) * sum|c_k| = 0.449 rad/s for q = 2*pi/1000 and the white-noise r.m.s.
    # is q/sqrt(12) * ||c|| = 0.065 rad/s. (2) Filter bias on the A sin(wt) part: A |1 - G(w)|
    # with G the filter gain (0.34 % low at 2.8 Hz, i.e. 0.02 rad/s).
    dt = 1e-3
    c = savgol_coeffs(21, 2, deriv=1, delta=dt, use="dot")
    k = np.arange(-10, 11)
    q = 2 * np.pi / 1000
    w = 2 * np.pi * F_SLIP
    bias = AMPLITUDE * abs(1 - np.sum(c * np.sin(w * k * dt)) / w)
    bound = q / 2 * np.abs(c).sum() + bias
    assert np.abs(error).max() <= bound + 1e-3
    assert np.sqrt(np.mean(error**2)) <= np.hypot(q / np.sqrt(12) * np.linalg.norm(c), bias) * 1.5  # ≈ 0.1 rad/s


def test_units_and_names_override(tmp_path, measured):
    units = {"wob": "kN", "bit_torque": "kN*m", "bit_speed": "rad/s", "bit_angle": "deg"}
    names = {"wob": "WOB_kN", "bit_speed": "Bit_Speed"}
    cmap = write_measurement(measured, tmp_path / "run.csv", units=units, names=names)
    assert cmap["channels"]["wob"] == {"name": "WOB_kN", "unit": "kN"}
    raw = np.genfromtxt(tmp_path / "run.csv", delimiter=",", names=True)
    np.testing.assert_allclose(raw["WOB_kN"], measured.wob / 1000, rtol=1e-11)
    back = read_measurement(tmp_path / "run.csv", cmap)
    for key in ("wob", "bit_torque", "bit_speed", "bit_angle"):
        np.testing.assert_allclose(back[key], measured[key], rtol=1e-10, err_msg=key)


@pytest.mark.parametrize("fmt", ["csv", "tdms"])
def test_time_channel_option(tmp_path, measured, fmt):
    cmap = write_measurement(measured, tmp_path / f"run.{fmt}", time_channel=(fmt == "tdms"))
    assert ("time" in cmap["channels"]) == (fmt == "tdms")
    assert ("sample_rate" in cmap) == (fmt == "csv")
    back = read_measurement(tmp_path / f"run.{fmt}", cmap)
    np.testing.assert_allclose(back.time, measured.time, atol=1e-12)


def test_injected_dropouts_detected_after_round_trip(tmp_path):
    dropped = synthesize(simulation(10.0), dropout_rate=3.0, seed=7)
    cmap = write_measurement(dropped, tmp_path / "run.tdms")
    back = read_measurement(tmp_path / "run.tdms", cmap)
    mask = dropped.top_speed_dropout.values
    flagged = ~back.top_speed_valid.values
    starts = np.flatnonzero(np.diff(np.r_[0, mask.astype(int)]) == 1)
    assert all(flagged[s : s + 15].any() for s in starts)  # recall: every dip found
    near = np.convolve(mask, np.ones(5), mode="same") > 0  # a dip ± 2 samples
    assert not flagged[~near].any()  # no flags away from the dips
    assert back.attrs["quality_bit_speed_dropouts"] == 0
    assert back.attrs["quality_top_speed_dropouts"] == flagged.sum()


def test_no_dropouts_on_clean_synthetic_record(tmp_path):
    measured = synthesize(simulation(30.0), seed=11)
    back = read_measurement(tmp_path / "run.mat", write_measurement(measured, tmp_path / "run.mat"))
    assert back.attrs["quality_bit_speed_dropouts"] == 0
    assert back.attrs["quality_top_speed_dropouts"] == 0


def test_write_errors(tmp_path, measured):
    with pytest.raises(DataError, match="format"):
        write_measurement(measured, tmp_path / "run.xlsx")
    with pytest.raises(DataError, match=r"names\.wob: '2wob' is not a valid MATLAB variable name"):
        write_measurement(measured, tmp_path / "run.mat", names={"wob": "2wob"})
    with pytest.raises(DataError, match=r"units\.wob: unit 'rpm' is an angular speed, expected a force"):
        write_measurement(measured, tmp_path / "run.csv", units={"wob": "rpm"})
    with pytest.raises(DataError, match="variables"):
        write_measurement(measured, tmp_path / "run.csv", variables=["current"])
