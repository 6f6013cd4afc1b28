"""The explorer's unit systems: SI, metric field units and US field units, per dimension.

Each entry is ``(label, factor from SI)``. Forces and torques of a laboratory rig (below 1 kN,
1 kN·m) are shown in N, N·m, lbf, ft·lbf instead of their kilo forms. Lengths (depths) are m or ft,
a normal force per length N/m or lbf/ft, a depth of cut mm or in.
"""

from __future__ import annotations

import math

from ..units import DIMENSIONS

__all__ = ["SYSTEMS", "DEFAULT_SYSTEM", "unit_table"]

LBF = 4.4482216152605  # N
FT_LBF = 1.3558179483314004  # N·m
RPM = 30.0 / math.pi
FT = 0.3048  # m

#: unit systems: name -> readable name
SYSTEMS = {"SI": "SI (rad/s, kN, kN·m)", "metric": "field, metric (rpm, kN, kN·m)",
           "US": "field, US (rpm, klbf, kft·lbf)"}
DEFAULT_SYSTEM = "metric"

_LARGE = {
    "angular_speed": {"SI": ("rad/s", 1.0), "metric": ("rpm", RPM), "US": ("rpm", RPM)},
    "force": {"SI": ("kN", 1e-3), "metric": ("kN", 1e-3), "US": ("klbf", 1e-3 / LBF)},
    "torque": {"SI": ("kN·m", 1e-3), "metric": ("kN·m", 1e-3), "US": ("kft·lbf", 1e-3 / FT_LBF)},
    "length": {"SI": ("m", 1.0), "metric": ("m", 1.0), "US": ("ft", 1.0 / FT)},
    "force_per_length": {"SI": ("N/m", 1.0), "metric": ("N/m", 1.0), "US": ("lbf/ft", FT / LBF)},
    "depth_of_cut": {"SI": ("mm", 1e3), "metric": ("mm", 1e3), "US": ("in", 1.0 / 0.0254)},
}
_SMALL = {
    "angular_speed": _LARGE["angular_speed"],
    "force": {"SI": ("N", 1.0), "metric": ("N", 1.0), "US": ("lbf", 1.0 / LBF)},
    "torque": {"SI": ("N·m", 1.0), "metric": ("N·m", 1.0), "US": ("ft·lbf", 1.0 / FT_LBF)},
}
for _dim in ("length", "force_per_length", "depth_of_cut"):
    _SMALL[_dim] = _LARGE[_dim]
_PRETTY = {"N*m": "N·m", "N*m/rad": "N·m/rad", "N*m*s/rad": "N·m·s/rad", "kg*m**2": "kg·m²", "N*s/rad": "N·s/rad",
           "V*s/rad": "V·s/rad", "N*m/A": "N·m/A", "kg/m**3": "kg/m³", "N*m/s": "N·m/s"}


def unit_table(small: bool) -> dict:
    """``{dimension: {system: [label, factor]}}`` for every dimension of :data:`stickslip.units.DIMENSIONS`."""
    base = _SMALL if small else _LARGE
    out = {}
    for dim, si in {**DIMENSIONS, "force_per_length": "N/m", "depth_of_cut": "m"}.items():
        if dim in base:
            out[dim] = {s: list(v) for s, v in base[dim].items()}
        else:
            label = _PRETTY.get(si, si)
            out[dim] = {s: [label, 1.0] for s in SYSTEMS}
    return out
