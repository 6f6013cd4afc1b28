"""The bistable window's exact ends per row of a second key (e.g. WOB), for the RPM × WOB map.

For each value of ``y`` a continuation in ``key``: the Hopf point of steady rotation (the lower end
in the speed-driven string), the end of the stable stick-slip branch (its largest ``key`` value:
the fold where the one-stop orbit ends) and the grazing of the unstable slip orbit.
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from ..config import key_values, load_config
from ..sweep.limits import check_size
from ..units import si_units as key_units
from .continuation import continuation

__all__ = ["bistable_window", "window_edges"]


def window_edges(ds):
    """``(hopf, stick_slip_end, grazing)`` (SI, NaN where absent) of a continuation result."""
    key = ds.attrs["parameter"]
    kinds, vals = ds.special_kind.values, ds.special_value.values
    hopf = vals[kinds == "hopf"]
    graz = vals[kinds == "grazing"]
    stick = (ds.kind.values == "periodic") & (ds.stick_fraction.values > 0) & ds.stable.values
    end = ds[key].values[stick]
    return (float(hopf.min()) if hopf.size else np.nan, float(end.max()) if end.size else np.nan,
            float(graz.max()) if graz.size else np.nan)


def bistable_window(cfg, key, start, stop, y):
    """Window edges in ``key`` for each value of ``y = (key, values)``; a dataset over ``y``."""
    cfg = load_config(cfg)
    ykey, spec = y
    ys, dim = key_values(cfg, ykey, spec, "y", limit=check_size)
    rows = [window_edges(continuation(cfg.replace({ykey: float(v)}), key, start, stop)) for v in ys]
    units = key_units(key_values(cfg, key, [start], "--from")[1])
    a = np.array(rows).reshape(len(ys), 3)
    return xr.Dataset({name: (ykey, a[:, i], {"units": units}) for i, name in
                       enumerate(("hopf", "stick_slip_end", "slip_orbit_grazing"))},
                      coords={ykey: (ykey, ys, {"units": key_units(dim)})}, attrs={"parameter": key})
