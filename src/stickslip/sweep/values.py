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

__all__ = ["DISPLAY", "display_units", "key_dimension", "key_units", "parse_spec", "sweep_values"]


def sweep_values(config, key: str, values, field: str | None = None) -> tuple[np.ndarray, str]:
    """SI values of a sweep over ``key`` and the key's dimension.

    ``values``: a spec string (see :func:`~stickslip.units.parse_spec`), or a sequence of numbers (SI)
    and unit strings (:func:`~stickslip.units.axis_values`).
    """
    return key_values(config, key, values, field, limit=check_size)


#: engineer's display units of a dimension: (unit label, factor from SI)
DISPLAY = {
    "angular_speed": ("rpm", 30.0 / math.pi),
    "force": ("kN", 1e-3),
    "torque": ("kN·m", 1e-3),
    "time": ("s", 1.0),
    "inverse_angular_speed": ("s/rad", 1.0),
    "voltage": ("V", 1.0),
    "dimensionless": ("", 1.0),
}


def display_units(dim: str, values=None) -> tuple[str, float]:
    """``(label, factor)`` to show SI values of a dimension in engineer's units (rpm, kN, kN·m).

    Forces and torques below 1 kN (kN·m) — a laboratory rig — are shown in N (N·m).
    """
    label, factor = DISPLAY.get(dim, (key_units(dim) if dim in DIMENSIONS else "", 1.0))
    if values is not None and dim in ("force", "torque"):
        v = np.abs(np.asarray(values, dtype=float))
        if v.size and np.nanmax(v) < 1e3:
            label, factor = ("N" if dim == "force" else "N·m"), 1.0
    return label, factor
