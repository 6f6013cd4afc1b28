"""Units at the edges: parse ``"139.7 mm"`` / ``"60 rpm"`` with pint and return SI floats.

Inside the package every quantity is a plain float in SI (m, kg, s, rad, N, N·m, A, V, Ω, H).
A bare number in an input file means SI. Angles are radians, so ``"60 rpm"`` becomes 2π rad/s.
"""

from __future__ import annotations

import functools
import math

from .errors import ConfigError

__all__ = ["to_si", "registry", "DIMENSIONS", "RPM_PER_RAD_S", "RAD_S_PER_RPM", "display_units", "UNIT_SYSTEMS"]

#: unit conversions of the display edge (plots, printed summaries): rpm per rad/s and back
RPM_PER_RAD_S = 30.0 / math.pi
RAD_S_PER_RPM = math.pi / 30.0

#: the unit systems of printed and plotted output: quantity -> (SI per displayed unit, symbol)
UNIT_SYSTEMS = {
    "si": {"length": (1.0, "m"), "force": (1e3, "kN"), "torque": (1e3, "kN·m"), "force_per_length": (1.0, "N/m"),
           "speed": (RAD_S_PER_RPM, "rpm"), "density": (1.0, "kg/m³")},
    "field": {"length": (0.3048, "ft"), "force": (4448.2216152605, "klbf"), "torque": (1355.8179483314004, "kft·lbf"),
              "force_per_length": (4.4482216152605 / 0.3048, "lbf/ft"), "speed": (RAD_S_PER_RPM, "rpm"),
              "density": (119.82642731689663, "ppg")},
}


def display_units(system: str) -> dict:
    """The display units of ``system`` ("si" or "field"), see :data:`UNIT_SYSTEMS`."""
    if system not in UNIT_SYSTEMS:
        raise ConfigError("--units", f"must be one of {', '.join(UNIT_SYSTEMS)}, got {system!r}")
    return UNIT_SYSTEMS[system]


#: expected dimension name -> pint unit whose SI magnitude we return
DIMENSIONS = {
    "length": "m",
    "mass": "kg",
    "time": "s",
    "density": "kg/m**3",
    "pressure": "Pa",
    "force": "N",
    "torque": "N*m",
    "torque_rate": "N*m/s",
    "stiffness": "N*m/rad",
    "inertia": "kg*m**2",
    "angular_speed": "rad/s",
    "angle": "rad",
    "rotational_damping": "N*m*s/rad",
    "damping_per_length": "N*s/rad",
    "linear_density": "kg/m",
    "inverse_angular_speed": "s/rad",
    "resistance": "ohm",
    "inductance": "H",
    "voltage": "V",
    "current": "A",
    "voltage_constant": "V*s/rad",
    "torque_constant": "N*m/A",
    "gain_torque_per_speed": "N*m*s/rad",
    "gain_torque_per_angle": "N*m/rad",
    "dimensionless": "",
    "speed": "m/s",  # a rate of penetration (ROP)
    "axial_damping": "N*s/m",
    "axial_damping_per_length": "N*s/m**2",
}


@functools.lru_cache(maxsize=None)
def registry():
    """The package's pint UnitRegistry (created on first use, not at import)."""
    import pint

    ureg = pint.UnitRegistry()
    # counts of an encoder are handled by the channel map; the drilling engineer's mud weight:
    ureg.define("ppg = pound / gallon")  # pounds per (US) gallon
    return ureg


def to_si(value, dimension: str, field: str) -> float:
    """Convert a number or a unit string to a float in the SI unit of ``dimension``.

    Parameters
    ----------
    value : float, int or str
        A bare number (taken as SI) or a string such as ``"139.7 mm"``.
    dimension : str
        A key of :data:`DIMENSIONS`.
    field : str
        The config key, used in the error message.
    """
    target = DIMENSIONS[dimension]
    if isinstance(value, bool):
        raise ConfigError(field, f"expected a number or a quantity string, got {value!r}")
    if isinstance(value, (int, float)):
        try:
            out = float(value)
        except OverflowError:
            digits = int(abs(value).bit_length() * 0.30103) + 1
            raise ConfigError(field, f"number out of range (about {digits} digits, too large for a float)") from None
    elif isinstance(value, str):
        try:
            out = _string_to_si(value.strip(), target)
        except _Unreadable as exc:
            raise ConfigError(field, str(exc).replace("VALUE", repr(value))) from None
    else:
        raise ConfigError(field, f"expected a number or a quantity string, got {type(value).__name__}")
    if not math.isfinite(out):
        raise ConfigError(field, f"must be finite, got {value!r}")
    return out


class _Unreadable(ValueError):
    """A unit string pint cannot read or convert (the message has VALUE where the text goes)."""


@functools.lru_cache(maxsize=4096)
def _string_to_si(text: str, target: str) -> float:
    """``text`` (a quantity string) in the SI unit ``target``; cached: pint parses a string in
    ~0.1 ms, and the same strings come back (every config load, every sweep spec)."""
    import pint

    ureg = registry()
    try:
        q = ureg.Quantity(text)
    except Exception as exc:  # undefined units, syntax and tokenizer errors alike
        raise _Unreadable(f"cannot read VALUE as a quantity ({exc})") from None
    try:
        if not isinstance(q, ureg.Quantity):  # "5", "inf": pint returns a bare number
            q = ureg.Quantity(float(q))
        if q.unitless:  # a bare number in a string is SI, like a bare number
            return float(q.magnitude)
        return float(q.to(target).magnitude) if target else float(q.to("").magnitude)
    except pint.errors.DimensionalityError:
        want = target or "dimensionless"
        raise _Unreadable(f"VALUE has units of {q.units:~P} (dimension {q.dimensionality}), expected {want}") from None
