"""Saving and loading result datasets (netCDF, explicit schema)."""

from __future__ import annotations

import os
from pathlib import Path

__all__ = ["save_dataset", "load_dataset"]


def save_dataset(ds, path) -> Path:
    """Write a dataset to netCDF atomically (a temporary file renamed into place)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.name + ".partial")
    ds.to_netcdf(tmp)
    os.replace(tmp, path)
    return path


def load_dataset(path):
    """Read a dataset written by :func:`save_dataset` (fully loaded, file closed)."""
    import xarray as xr

    with xr.open_dataset(path) as ds:
        return ds.load()
