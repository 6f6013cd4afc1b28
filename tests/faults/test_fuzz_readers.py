"""Fuzz the readers: random bytes, truncated and damaged files (.csv, .mat, .tdms, .nc) give the
library's user-error exception or a dataset, never a traceback (issue 13, item 7)."""

from __future__ import annotations

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from stickslip import load_config, simulate
from stickslip.errors import StickSlipError
from stickslip.experiment.readers import read_measurement
from stickslip.experiment.synthetic import synthesize, write_measurement
from stickslip.io import load_dataset, save_dataset

FUZZ = settings(max_examples=40, deadline=None, derandomize=True, database=None,
                suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])
SUFFIXES = (".csv", ".mat", ".tdms")


@pytest.fixture(scope="module")
def valid(tmp_path_factory):
    """A small valid file of each format, its channel map, and a valid result netCDF."""
    from conftest import RIG

    d = tmp_path_factory.mktemp("valid")
    run = simulate(load_config(RIG).replace({"simulation.duration": 1.0, "simulation.output_step": 0.002}))
    ds = synthesize(run, seed=0)
    files = {}
    for suffix in SUFFIXES:
        path = d / f"run{suffix}"
        cmap = write_measurement(ds, path)
        read_measurement(path, cmap)  # the seed files are valid
        files[suffix] = (path.read_bytes(), cmap)
    files[".nc"] = (save_dataset(run, d / "run.nc").read_bytes(), None)
    return files


def _read(path, cmap):
    try:
        if path.suffix == ".nc":
            load_dataset(path)
        else:
            read_measurement(path, cmap)
    except StickSlipError as exc:
        assert "\n" not in str(exc) and str(exc)


@FUZZ
@given(data=st.binary(max_size=2000), suffix=st.sampled_from((*SUFFIXES, ".nc")))
def test_random_bytes(tmp_path_factory, valid, data, suffix):
    path = tmp_path_factory.mktemp("rand") / f"f{suffix}"
    path.write_bytes(data)
    _read(path, valid[suffix if suffix != ".nc" else ".csv"][1])


@FUZZ
@given(frac=st.floats(0.0, 1.0), suffix=st.sampled_from((*SUFFIXES, ".nc")))
def test_truncated_files(tmp_path_factory, valid, frac, suffix):
    data, cmap = valid[suffix]
    path = tmp_path_factory.mktemp("trunc") / f"f{suffix}"
    path.write_bytes(data[: int(frac * len(data))])
    _read(path, cmap)


@FUZZ
@given(st.data())
def test_damaged_bytes(tmp_path_factory, valid, data):
    suffix = data.draw(st.sampled_from((*SUFFIXES, ".nc")))
    raw, cmap = valid[suffix]
    buf = bytearray(raw)
    for _ in range(data.draw(st.integers(1, 8))):
        i = data.draw(st.integers(0, len(buf) - 1))
        buf[i] = data.draw(st.integers(0, 255))
    path = tmp_path_factory.mktemp("dmg") / f"f{suffix}"
    path.write_bytes(bytes(buf))
    _read(path, cmap)


@pytest.mark.parametrize("suffix", [*SUFFIXES, ".nc"])
def test_every_truncation_length_class(tmp_path, valid, suffix):
    """Zero bytes, one byte, the header only, all but the last byte."""
    data, cmap = valid[suffix]
    for n in (0, 1, 16, 128, len(data) // 2, len(data) - 1):
        path = tmp_path / f"t{n}{suffix}"
        path.write_bytes(data[:n])
        _read(path, cmap)


# ------------------------------------------------------------------ channel maps
def _map_values():
    leaf = st.one_of(st.text(max_size=8), st.floats(), st.integers(-10**30, 10**30), st.booleans(),
                     st.sampled_from(["s", "rpm", "N*m", "kN", "count", "blorp", "1 kHz", "-5 s", "0"]))
    return st.recursive(leaf, lambda kids: st.one_of(st.lists(kids, max_size=3),
                                                    st.dictionaries(st.text(max_size=6), kids, max_size=3)),
                        max_leaves=6)


@st.composite
def channel_maps(draw, valid=None):
    """A valid channel map damaged at random (values replaced, keys added or deleted)."""
    import copy

    from conftest import RIG_MAP

    import tomllib

    data = copy.deepcopy(tomllib.loads(RIG_MAP.read_text()))
    keys = ["time", "bit_speed", "top_speed", "bit_torque", "wob"]
    for _ in range(draw(st.integers(1, 3))):
        action = draw(st.integers(0, 4))
        if action <= 1:
            ch = draw(st.sampled_from(keys))
            if isinstance(data.get("channels"), dict) and isinstance(data["channels"].get(ch), dict):
                data["channels"][ch][draw(st.sampled_from(["name", "unit", "scale", "counts_per_rev", "wrap",
                                                           "x"]))] = draw(_map_values())
        elif action == 2 and isinstance(data.get("channels"), dict):
            data["channels"].pop(draw(st.sampled_from(keys)), None)
        else:
            data[draw(st.sampled_from(["channels", "sample_rate", "tdms", "csv", "speed_filter", "dropouts",
                                       "x"]))] = draw(_map_values())
    return data


@FUZZ
@given(channel_maps())
def test_random_channel_maps(valid, data):
    from stickslip.experiment.channels import load_channel_map

    try:
        load_channel_map(data)
    except StickSlipError as exc:
        assert "\n" not in str(exc)


@FUZZ
@given(st.binary(max_size=300))
def test_random_channel_map_files(tmp_path_factory, data):
    from stickslip.experiment.channels import load_channel_map

    path = tmp_path_factory.mktemp("map") / "m.toml"
    path.write_bytes(data)
    try:
        load_channel_map(path)
    except StickSlipError as exc:
        assert "\n" not in str(exc)


@FUZZ
@given(cmap=channel_maps(), suffix=st.sampled_from(SUFFIXES))
def test_valid_file_with_a_damaged_map(tmp_path_factory, valid, cmap, suffix):
    import copy

    data, good = valid[suffix]
    path = tmp_path_factory.mktemp("map") / f"f{suffix}"
    path.write_bytes(data)
    damaged = copy.deepcopy(good)
    for k, v in cmap.items():  # the damage applied to this file's own map
        if k != "channels":
            damaged[k] = v
        elif isinstance(v, dict):
            for ch, spec in v.items():
                if ch in damaged["channels"] and isinstance(spec, dict):
                    damaged["channels"][ch] = {**damaged["channels"][ch],
                                               **{a: b for a, b in spec.items() if a != "name"}}
        else:
            damaged["channels"] = v
    _read(path, damaged)
