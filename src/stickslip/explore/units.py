"""The explorer's unit systems: SI, metric field units and US field units, per dimension (the
factors are :mod:`stickslip.display`'s, the one table of display units).

Each entry is ``(label, factor from SI)``. Forces and torques of a laboratory rig (below 1 kN,
1 kN·m) are shown in N, N·m, lbf, ft·lbf instead of their kilo forms. Lengths (depths) are m or ft,
a normal force per length N/m or lbf/ft, a depth of cut mm/rev or in/rev (all from :mod:`stickslip.display`).
"""

from __future__ import annotations

import math

from ..units import DIMENSIONS

__all__ = ["SYSTEMS", "DEFAULT_SYSTEM", "unit_table"]

RPM = 30.0 / math.pi

#: unit systems: name -> readable name
SYSTEMS = {"SI": "SI (rad/s, kN, kN·m)", "metric": "field, metric (rpm, kN, kN·m)",
           "US": "field, US (rpm, klbf, kft·lbf)"}
DEFAULT_SYSTEM = "metric"
#: the explorer's systems in :mod:`stickslip.display` (the one table of display units, by pint);
#: "SI" is the metric one with speeds in rad/s
_DISPLAY_SYSTEM = {"SI": "si", "metric": "si", "US": "field"}
_TOGGLED = ("angular_speed", "force", "torque", "length", "force_per_length", "depth_of_cut")


def _shown(dim, system, small):
    from .. import display

    if dim == "angular_speed" and system == "SI":
        return ("rad/s", 1.0)
    return display.unit(dim, small=small, system=_DISPLAY_SYSTEM[system])


_PRETTY = {"N*m": "N·m", "N*m/rad": "N·m/rad", "N*m*s/rad": "N·m·s/rad", "kg*m**2": "kg·m²", "N*s/rad": "N·s/rad",
           "V*s/rad": "V·s/rad", "N*m/A": "N·m/A", "kg/m**3": "kg/m³", "N*m/s": "N·m/s"}


def unit_table(small: bool) -> dict:
    """``{dimension: {system: [label, factor]}}`` for every dimension of :data:`stickslip.units.DIMENSIONS`."""
    out = {}
    for dim, si in {**DIMENSIONS, "force_per_length": "N/m", "depth_of_cut": "m"}.items():
        if dim in _TOGGLED:
            out[dim] = {s: list(_shown(dim, s, small)) for s in SYSTEMS}
        else:
            label = _PRETTY.get(si, si)
            out[dim] = {s: [label, 1.0] for s in SYSTEMS}
    return out
