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
