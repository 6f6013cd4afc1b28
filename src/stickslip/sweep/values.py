"""Sweep values: a swept key's ``START:STOP:NUM`` spec (with units) or list, as an SI array.

The dimension of a swept key comes from the config schema (:func:`stickslip.config.key_dimension`),
so ``"20rpm:200rpm:37"`` for ``top_drive.speed`` and ``"40kN:160kN:7"`` for ``bit.wob`` both land in
SI (rad/s, N); the values are read by the package's one parser (:func:`stickslip.units.axis_values`),
the sweep's memory guard applied. A bare number is SI, as everywhere in the package.
"""

from __future__ import annotations

import math

import numpy as np

from ..config import key_dimension, key_values
from ..units import DIMENSIONS, parse_spec
from ..units import si_units as key_units
from .limits import check_size

__all__ = ["display_units", "key_dimension", "key_units", "parse_spec", "sweep_values"]


def sweep_values(config, key: str, values, field: str | None = None) -> tuple[np.ndarray, str]:
    """SI values of a sweep over ``key`` and the key's dimension.

    ``values``: a spec string (see :func:`~stickslip.units.parse_spec`), or a sequence of numbers (SI)
    and unit strings (:func:`~stickslip.units.axis_values`).
    """
    return key_values(config, key, values, field, limit=check_size)


def display_units(dim: str, values=None) -> tuple[str, float]:
    """``(label, factor)`` to show SI values of a dimension in the display units in use
    (:mod:`stickslip.display`: rpm, kN, kN·m; with ``--units field`` klbf, kft·lbf, ft).

    Forces and torques below 1 kN (kN·m) — a laboratory rig — are shown without the kilo (N, N·m;
    lbf, ft·lbf).
    """
    from .. import display

    small = False
    if values is not None and dim in ("force", "torque"):
        v = np.abs(np.asarray(values, dtype=float))
        small = bool(v.size and np.nanmax(v) < 1e3)
    if dim in ("time", "inverse_angular_speed", "voltage", "dimensionless"):
        return {"time": "s", "inverse_angular_speed": "s/rad", "voltage": "V", "dimensionless": ""}[dim], 1.0
    if dim not in DIMENSIONS:
        return "", 1.0
    if dim not in ("angular_speed", "force", "torque") and display.current() == "si":
        return key_units(dim), 1.0  # SI as stored (a swept length in m, a ROP in m/s)
    label, factor = display.unit(dim, small=small)
    return (key_units(dim) if label == DIMENSIONS[dim] else label), factor
