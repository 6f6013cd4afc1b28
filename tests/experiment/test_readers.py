"""Channel maps and measured-data readers (stickslip.experiment.channels / .readers)."""

from __future__ import annotations

import math
import sys
import tomllib
from pathlib import Path

import numpy as np
import pytest
from conftest import EXCERPT, REAL, RIG_MAP, RPM

from stickslip.errors import DataError
from stickslip.experiment.channels import (
    DropoutSettings,
    channel_map_to_toml,
    load_channel_map,
    unit_scale,
)
from stickslip.experiment.readers import derive_speed, detect_dropouts, read_measurement


def simple_map(**extra):
    """A CSV-style channel map on plain column names."""
    cmap = {
        "channels": {
            "time": {"name": "t", "unit": "s"},
            "bit_speed": {"name": "w_bit", "unit": "rpm"},
            "bit_torque": {"name": "T_bit", "unit": "N*m"},
            "wob": {"name": "F", "unit": "kN"},
        }
    }
    cmap.update(extra)
    return cmap


def write_csv(path: Path, columns: dict) -> Path:
    names = list(columns)
    n = len(next(iter(columns.values())))
    lines = [",".join(names)]
    for i in range(n):
        lines.append(",".join("" if _isnan(columns[k][i]) else repr(float(columns[k][i])) for k in names))
    path.write_text("\n".join(lines) + "\n")
    return path


def _isnan(value) -> bool:
    return isinstance(value, float) and math.isnan(value)


def stick_slip(t, period=0.36, stick=0.4, peak=19.0):
    """Clean stick-slip bit speed, rad/s: stuck for ``stick`` of each period, then a sine pulse."""
    phase = (t % period) / period
    slip = (phase - stick) / (1.0 - stick)
    return np.where(phase >= stick, peak * np.sin(np.pi * np.clip(slip, 0, 1)), 0.0)


def basic_columns(n=200, fs=1000.0):
    t = np.arange(n) / fs
    return {
        "t": list(t),
        "w_bit": list(60.0 + 10.0 * np.sin(2 * np.pi * 3 * t)),
        "T_bit": list(2.0 + 0.1 * t),
        "F": list(np.full(n, 0.5)),
    }


# ---------------------------------------------------------------------------------------------
# channel maps


def test_example_map_loads_with_si_scales():
    cmap = load_channel_map(RIG_MAP)
    assert set(cmap.channels) == {"time", "bit_speed", "top_speed", "bit_torque", "wob"}
    assert cmap.channels["bit_speed"].scale == pytest.approx(RPM)
    assert cmap.channels["wob"].scale == pytest.approx(1.0)
    assert cmap.dropouts.channels == ("bit_speed", "top_speed")


def test_unknown_channel_key_suggests_nearest():
    bad = simple_map()
    bad["channels"]["bit_sped"] = bad["channels"].pop("bit_speed")
    with pytest.raises(DataError, match=r"channels\.bit_sped: unknown key \(did you mean 'bit_speed'\?\)"):
        load_channel_map(bad)


def test_unknown_top_level_key_suggests_nearest():
    with pytest.raises(DataError, match="did you mean 'sample_rate'"):
        load_channel_map(simple_map(sample_rat=1000))


def test_speed_in_newtons_is_rejected_naming_the_channel():
    bad = simple_map()
    bad["channels"]["bit_speed"]["unit"] = "N"
    with pytest.raises(DataError) as err:
        load_channel_map(bad)
    assert str(err.value) == "channels.bit_speed: unit 'N' is a force, expected an angular speed"


def test_frequency_unit_is_not_an_angular_speed():
    # pint would convert 1 Hz to 1 rad/s; a revolution per second is 2*pi rad/s
    with pytest.raises(DataError, match="frequency without an angle"):
        unit_scale("Hz", "angular_speed", "channels.bit_speed")


@pytest.mark.parametrize(
    "unit, cpr, scale",
    [("rad", None, 1.0), ("deg", None, math.pi / 180), ("rev", None, 2 * math.pi), ("count", 1000, 2 * math.pi / 1000)],
)
def test_angle_units(unit, cpr, scale):
    assert unit_scale(unit, "angle", "channels.bit_angle", counts_per_rev=cpr) == pytest.approx(scale)


def test_counts_need_counts_per_rev():
    cmap = {"channels": {"bit_angle": {"name": "enc1", "unit": "count"}}}
    with pytest.raises(DataError, match=r"channels\.bit_angle: .*counts_per_rev"):
        load_channel_map(cmap)


def test_missing_unit_and_bad_options():
    with pytest.raises(DataError, match=r"channels\.wob: missing 'unit'"):
        load_channel_map({"channels": {"wob": {"name": "F"}}})
    with pytest.raises(DataError, match=r"speed_filter\.order"):
        load_channel_map(simple_map(speed_filter={"window": "21 ms", "order": 0}))
    with pytest.raises(DataError, match=r"dropouts\.channels: unknown channel 'top_sped' \(did you mean 'top_speed'\?\)"):
        load_channel_map(simple_map(dropouts={"channels": ["top_sped"]}))


def test_speed_filter_and_sample_rate_accept_quantity_strings():
    cmap = load_channel_map(simple_map(sample_rate="2 kHz", speed_filter={"window": "31 ms", "order": 3}))
    assert cmap.sample_rate == pytest.approx(2000.0)
    assert cmap.speed_filter.window == pytest.approx(0.031)
    assert cmap.speed_filter.order == 3


def test_channel_map_toml_round_trip():
    data = simple_map(sample_rate=1000.0, tdms={"group": "g"}, dropouts={"channels": ["bit_speed"], "threshold": 6.0})
    data["channels"]["bit_angle"] = {"name": 'enc "1"', "unit": "count", "counts_per_rev": 1000}
    assert tomllib.loads(channel_map_to_toml(data)) == data


# ---------------------------------------------------------------------------------------------
# reading


def test_csv_is_read_in_si_with_metadata(tmp_path):
    cols = basic_columns()
    path = write_csv(tmp_path / "run.csv", cols)
    ds = read_measurement(path, simple_map())
    assert ds.time.dtype == np.float64 and ds.time.attrs["units"] == "s"
    np.testing.assert_allclose(ds.bit_speed, np.array(cols["w_bit"]) * RPM, rtol=1e-12)
    np.testing.assert_allclose(ds.wob, 500.0)
    assert ds.bit_speed.attrs["units"] == "rad/s" and ds.wob.attrs["units"] == "N"
    assert ds.bit_torque.attrs["long_name"] == "torque on bit"
    assert ds.attrs["format"] == "csv" and ds.attrs["source"] == str(path)
    assert ds.attrs["sample_rate"] == pytest.approx(1000.0)
    assert load_channel_map(__import__("json").loads(ds.attrs["channel_map"])).channels["wob"].unit == "kN"
    assert bool(ds.bit_speed_valid.all())


def test_dataset_saves_to_netcdf(tmp_path):
    import xarray as xr

    ds = read_measurement(write_csv(tmp_path / "run.csv", basic_columns()), simple_map())
    ds.to_netcdf(tmp_path / "run.nc")
    with xr.open_dataset(tmp_path / "run.nc") as back:
        np.testing.assert_array_equal(back.bit_speed, ds.bit_speed)
        assert back.bit_speed_valid.dtype == bool
        assert back.attrs["quality"] == ds.attrs["quality"]


def test_missing_channel_lists_available_names_with_suggestion(tmp_path):
    path = write_csv(tmp_path / "run.csv", basic_columns())
    bad = simple_map()
    bad["channels"]["bit_torque"]["name"] = "T_bt"
    with pytest.raises(DataError) as err:
        read_measurement(path, bad)
    msg = str(err.value)
    assert msg.startswith("channels.bit_torque: no column 'T_bt' in run.csv (did you mean 'T_bit'?)")
    assert "available: t, w_bit, T_bit, F" in msg


def test_mismatched_lengths_are_reported(tmp_path):
    import scipy.io

    path = tmp_path / "run.mat"
    scipy.io.savemat(path, {"t": np.arange(10.0).reshape(-1, 1) / 1000, "w": np.ones((9, 1))})
    cmap = {"channels": {"time": {"name": "t", "unit": "s"}, "bit_speed": {"name": "w", "unit": "rpm"}}}
    with pytest.raises(DataError, match=r"channels\.bit_speed: 'w' has 9 samples but channels\.time \('t'\) has 10"):
        read_measurement(path, cmap)


@pytest.mark.parametrize("bad_value, how", [(0.003, "goes back from"), (0.004, "repeats")])
def test_non_monotonic_time_names_first_index(tmp_path, bad_value, how):
    cols = basic_columns(20)
    cols["t"][5] = bad_value  # t[4] = 0.004
    with pytest.raises(DataError, match=rf"channels\.time: time is not strictly increasing: at index 5 .* {how}"):
        read_measurement(write_csv(tmp_path / "run.csv", cols), simple_map())


def test_nans_are_counted_not_filled(tmp_path):
    cols = basic_columns()
    for i in (3, 4, 100):
        cols["F"][i] = float("nan")
    cols["w_bit"][50] = float("nan")
    ds = read_measurement(write_csv(tmp_path / "run.csv", cols), simple_map())
    assert ds.attrs["quality_wob_nan"] == 3 and ds.attrs["quality_bit_speed_nan"] == 1
    assert ds.attrs["quality_bit_torque_nan"] == 0
    assert np.flatnonzero(~ds.wob_valid.values).tolist() == [3, 4, 100]
    assert np.isnan(ds.wob.values[[3, 4, 100]]).all()
    assert "wob: 3 NaN" in ds.attrs["quality"]


def test_non_numeric_csv_value_names_line(tmp_path):
    path = write_csv(tmp_path / "run.csv", basic_columns(10))
    lines = path.read_text().splitlines()
    fields = lines[4].split(",")
    lines[4] = ",".join(fields[:3] + ["n/a?"])
    path.write_text("\n".join(lines) + "\n")
    with pytest.raises(DataError, match=r"channels\.wob: column 'F' has a non-numeric value 'n/a\?' on line 5"):
        read_measurement(path, simple_map())


def test_file_and_format_errors(tmp_path):
    with pytest.raises(DataError, match="unknown format '.xlsx'"):
        read_measurement(tmp_path / "run.xlsx", simple_map())
    with pytest.raises(DataError, match="no such file"):
        read_measurement(tmp_path / "nope.csv", simple_map())


def test_time_from_sample_rate_when_no_time_channel(tmp_path):
    cols = basic_columns(50)
    del cols["t"]
    cmap = simple_map(sample_rate=500.0)
    del cmap["channels"]["time"]
    ds = read_measurement(write_csv(tmp_path / "run.csv", cols), cmap)
    np.testing.assert_allclose(ds.time, np.arange(50) / 500.0)
    del cmap["sample_rate"]
    with pytest.raises(DataError, match=r"channels\.time: no time channel, no sample_rate"):
        read_measurement(tmp_path / "run.csv", cmap)


def test_sample_rate_must_agree_with_time_channel(tmp_path):
    with pytest.raises(DataError, match="sample_rate: 2000 Hz disagrees with the time channel"):
        read_measurement(write_csv(tmp_path / "run.csv", basic_columns()), simple_map(sample_rate=2000))


def test_wrapping_counter_is_unwrapped_and_differentiated(tmp_path):
    fs, cpr = 1000.0, 4096
    t = np.arange(3000) / fs
    speed = 5.0 + 0.5 * t  # rad/s, slowly accelerating
    counts = np.floor((5.0 * t + 0.25 * t**2) / (2 * np.pi) * cpr) + 65000  # wraps at 2**16
    path = write_csv(tmp_path / "enc.csv", {"t": list(t), "enc": list(np.mod(counts, 65536))})
    cmap = {
        "channels": {
            "time": {"name": "t", "unit": "s"},
            "bit_angle": {"name": "enc", "unit": "count", "counts_per_rev": cpr, "wrap": 65536},
        }
    }
    ds = read_measurement(path, cmap)
    np.testing.assert_allclose(ds.bit_angle, counts * 2 * np.pi / cpr)  # counts[0] < 2**16: no offset
    assert ds.bit_speed.attrs["derived_from"] == "bit_angle"
    assert "Savitzky-Golay" in ds.attrs["speed_filter"]
    # quantisation bound of the 21-point derivative: (q/2) * sum|c| = 0.11 rad/s for 4096 counts/rev
    assert np.abs(ds.bit_speed.values[10:-10] - speed[10:-10]).max() < 0.12


def test_mat_struct_fields_by_dotted_name(tmp_path):
    import scipy.io

    path = tmp_path / "run.mat"
    scipy.io.savemat(path, {"data": {"t": np.arange(5) / 10.0, "w": np.arange(5.0)}})
    cmap = {"channels": {"time": {"name": "data.t", "unit": "s"}, "bit_speed": {"name": "data.w", "unit": "rad/s"}}}
    ds = read_measurement(path, cmap)
    np.testing.assert_allclose(ds.bit_speed, np.arange(5.0))


def test_mat_matrix_is_not_a_channel(tmp_path):
    import scipy.io

    path = tmp_path / "run.mat"
    scipy.io.savemat(path, {"t": np.arange(5.0), "w": np.ones((5, 2))})
    cmap = {"channels": {"time": {"name": "t", "unit": "s"}, "bit_speed": {"name": "w", "unit": "rpm"}}}
    with pytest.raises(DataError, match=r"channels\.bit_speed: 'w' has shape \(5, 2\); expected a vector"):
        read_measurement(path, cmap)


def _fake_mat73(path: Path, columns: dict) -> Path:
    """A MATLAB v7.3 file: 512-byte MAT header (version 0x0200) as HDF5 user block."""
    h5py = pytest.importorskip("h5py")
    with h5py.File(path, "w", userblock_size=512) as handle:
        for name, values in columns.items():
            handle[name] = np.asarray(values, dtype=float).reshape(1, -1)  # MATLAB n×1 → HDF5 1×n
    header = b"MATLAB 7.3 MAT-file, Platform: test".ljust(116) + b"\0" * 8 + b"\x00\x02IM"
    with open(path, "r+b") as handle:
        handle.write(header)
    return path


def test_mat_v73_via_h5py(tmp_path):
    path = _fake_mat73(tmp_path / "run73.mat", {"t": np.arange(6) / 1000.0, "w": np.arange(6.0)})
    cmap = {"channels": {"time": {"name": "t", "unit": "s"}, "bit_speed": {"name": "w", "unit": "rpm"}}}
    ds = read_measurement(path, cmap)
    assert ds.attrs["format"] == "mat-v7.3"
    np.testing.assert_allclose(ds.bit_speed, np.arange(6.0) * RPM)


def test_mat_v73_without_h5py_is_a_clear_error(tmp_path, monkeypatch):
    path = tmp_path / "run73.mat"
    path.write_bytes(b"MATLAB 7.3 MAT-file".ljust(116) + b"\0" * 8 + b"\x00\x02IM" + b"\0" * 512)
    monkeypatch.setitem(sys.modules, "h5py", None)  # import h5py now raises ImportError
    cmap = {"channels": {"bit_speed": {"name": "w", "unit": "rpm"}}}
    with pytest.raises(DataError, match="MATLAB v7.3 .*install h5py"):
        read_measurement(path, cmap)


def _tdms(path: Path, groups: dict, increment=0.001):
    from nptdms import ChannelObject, TdmsWriter

    objects = [
        ChannelObject(group, name, np.asarray(values, dtype=float), properties={"wf_increment": increment})
        for group, channels in groups.items()
        for name, values in channels.items()
    ]
    with TdmsWriter(path) as writer:
        writer.write_segment(objects)
    return path


def test_tdms_channels_found_in_any_group_and_time_from_wf_increment(tmp_path):
    path = _tdms(tmp_path / "run.tdms", {"A": {"w": np.arange(8.0)}, "B": {"T": np.ones(8)}}, increment=0.002)
    cmap = {"channels": {"bit_speed": {"name": "w", "unit": "rad/s"}, "bit_torque": {"name": "T", "unit": "N*m"}}}
    ds = read_measurement(path, cmap)
    np.testing.assert_allclose(ds.time, np.arange(8) * 0.002)
    assert ds.attrs["sample_rate"] == pytest.approx(500.0)


def test_tdms_group_errors(tmp_path):
    path = _tdms(tmp_path / "run.tdms", {"rig": {"w": np.arange(8.0)}, "rig2": {"w": np.arange(8.0)}})
    cmap = {"channels": {"bit_speed": {"name": "w", "unit": "rad/s"}}}
    with pytest.raises(DataError, match=r"channels\.bit_speed: channel 'w' is in several groups .*set \[tdms\] group"):
        read_measurement(path, cmap)
    with pytest.raises(DataError, match=r"tdms\.group: no group 'rg' in run\.tdms \(did you mean 'rig'\?\)"):
        read_measurement(path, {**cmap, "tdms": {"group": "rg"}})
    assert read_measurement(path, {**cmap, "tdms": {"group": "rig2"}}).sizes["time"] == 8


# ---------------------------------------------------------------------------------------------
# dropouts and derived speeds


def test_no_false_dropouts_on_clean_stick_slip():
    rng = np.random.default_rng(1)
    t = np.arange(60_000) / 1000.0
    bit = stick_slip(t) + rng.normal(0, 0.5 * RPM, t.size)  # noisy around 0 when stuck
    top = 8.4 + 2.0 * np.sin(2 * np.pi * t / 0.36) + rng.normal(0, 0.5 * RPM, t.size)
    assert not detect_dropouts(bit, 1000.0).any()
    assert not detect_dropouts(top, 1000.0).any()


def test_injected_dips_are_found():
    rng = np.random.default_rng(2)
    fs = 1000.0
    t = np.arange(20_000) / fs
    clean = 8.4 + 2.0 * np.sin(2 * np.pi * t / 0.36) + rng.normal(0, 0.5 * RPM, t.size)
    dip = np.zeros_like(t)
    centres = np.arange(500, 19_500, 317)  # ~3 per second, like the real top speed
    shape = 200 * RPM * np.hanning(17)[1:-1]
    for c in centres:
        dip[c - 7 : c + 8] = shape
    flags = detect_dropouts(clean - dip, fs)
    assert all(flags[c] for c in centres)  # every event found
    assert flags[dip > 0.2 * dip.max()].all()  # and its whole core
    near = np.convolve(dip > 0, np.ones(5), mode="same") > 0  # an event, ± 2 samples
    assert not flags[~near].any()  # nothing flagged elsewhere


def test_detector_ignores_nans():
    x = np.sin(np.linspace(0, 20, 2000))
    x[[10, 500, 501]] = np.nan
    x[1000] -= 5.0
    flags = detect_dropouts(x, 1000.0, DropoutSettings())
    assert np.flatnonzero(flags).tolist() == [1000]


def test_derive_speed_of_a_ramp_is_exact():
    t = np.arange(200) / 1000.0
    speed, text = derive_speed(3.0 * t + 2.0 * t**2, 1000.0)
    np.testing.assert_allclose(speed, 3.0 + 4.0 * t, atol=1e-9)
    assert text.startswith("Savitzky-Golay derivative, window 21 samples (0.021 s), polyorder 2")


# ---------------------------------------------------------------------------------------------
# the real rig data


def test_excerpt_of_rig_data_flags_top_dips_only():
    cmap = load_channel_map(RIG_MAP)
    ds = read_measurement(EXCERPT, cmap)
    raw = np.genfromtxt(EXCERPT, delimiter=",", names=True)
    assert ds.sizes["time"] == 2000
    assert ds.attrs["quality_bit_speed_dropouts"] == 0
    np.testing.assert_allclose(ds.bit_speed, raw["Bit_Speed_Sample_175_complete"] * RPM)
    top_raw = raw["Top_Speed_Sample_175_complete"]
    assert not ds.top_speed_valid.values[top_raw < -50].any()
    assert ds.attrs["quality_top_speed_dropouts"] > (top_raw < -50).sum()


@pytest.mark.skipif(not REAL.is_file(), reason=f"real rig data not found at {REAL}")
def test_real_rig_file(tmp_path):
    import scipy.io

    ds = read_measurement(REAL, RIG_MAP)
    assert ds.sizes["time"] == 59_000
    assert ds.time.values[0] == 0.0 and ds.time.values[-1] == pytest.approx(58.999)
    assert ds.attrs["sample_rate"] == pytest.approx(1000.0)
    assert float(ds.bit_speed.sel(time=slice(37.0, 41.0)).mean()) == pytest.approx(8.69, rel=0.01)
    # bit speed is clean: nothing flagged, its -3.8 rpm encoder noise kept
    assert ds.attrs["quality_bit_speed_nan"] == 0 and ds.attrs["quality_bit_speed_dropouts"] == 0
    assert float(ds.bit_speed.min()) == pytest.approx(-3.760995 * RPM)
    # top speed: every deep negative excursion is flagged, and not most of the record
    top_raw = scipy.io.loadmat(REAL)["Top_Speed_Sample_175_complete"].ravel()
    assert not ds.top_speed_valid.values[top_raw < -20].any()
    assert 1000 < ds.attrs["quality_top_speed_dropouts"] < 0.15 * top_raw.size
    ds.to_netcdf(tmp_path / "rig.nc")
