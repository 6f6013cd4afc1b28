"""Presentation units: what printed summaries and figure axes show. Values stay SI everywhere else.

Two unit systems, chosen on the CLI by ``--units si|field`` (and in Python by :func:`use`):

========================  =================  ==================
quantity                  ``si`` (default)   ``field``
========================  =================  ==================
speed of rotation         rpm                rpm
force (drill string)      kN                 klbf
force (laboratory rig)    N                  lbf
torque (drill string)     kN·m               kft·lbf
torque (laboratory rig)   N·m                ft·lbf
length, depth             m                  ft
rate of penetration       m/h                ft/h
depth of cut              mm/rev             in/rev
mud density               kg/m³              ppg
========================  =================  ==================

Every factor is pint's (``registry().Quantity(1, SI).to(shown)``), computed once. This is the one
table of display units: the CLI's printed summaries, the figures (:mod:`stickslip.plotting`), the
torque-and-drag output and the explorer's SI/field toggle (:mod:`stickslip.explore.units`) all read
it. Datasets on disk stay SI.

    >>> with use("field"):
    ...     label, factor = unit("force")
    >>> label, round(factor * 4448.2216152605, 9)
    ('klbf', 1.0)
"""

from __future__ import annotations

import contextlib
import contextvars
import functools

from .errors import ConfigError
from .units import DIMENSIONS

__all__ = ["SYSTEMS", "current", "check", "use", "unit", "convert", "display_units"]

#: the unit systems of printed and plotted output
SYSTEMS = ("si", "field")

#: dimension -> (SI unit, {system: shown unit}), pint spellings; dimensions beyond
#: :data:`stickslip.units.DIMENSIONS` are presentation-only ("depth_of_cut": m per revolution)
_SHOWN = {
    "angular_speed": ("rad/s", {"si": "rpm", "field": "rpm"}),
    "force": ("N", {"si": "kN", "field": "klbf"}),
    "torque": ("N*m", {"si": "kN*m", "field": "kft*lbf"}),
    "length": ("m", {"si": "m", "field": "ft"}),
    "speed": ("m/s", {"si": "m/h", "field": "ft/h"}),
    "depth_of_cut": ("m", {"si": "mm", "field": "in"}),
    "density": ("kg/m**3", {"si": "kg/m**3", "field": "ppg"}),
    "force_per_length": ("N/m", {"si": "N/m", "field": "lbf/ft"}),
    "linear_density": ("kg/m", {"si": "kg/m", "field": "lb/ft"}),
    "pressure": ("Pa", {"si": "kPa", "field": "psi"}),
    "stiffness": ("N*m/rad", {"si": "N*m/rad", "field": "ft*lbf/rad"}),
    "gain_torque_per_angle": ("N*m/rad", {"si": "N*m/rad", "field": "ft*lbf/rad"}),
    "gain_torque_per_speed": ("N*m*s/rad", {"si": "N*m*s/rad", "field": "ft*lbf*s/rad"}),
    "rotational_damping": ("N*m*s/rad", {"si": "N*m*s/rad", "field": "ft*lbf*s/rad"}),
    "inertia": ("kg*m**2", {"si": "kg*m**2", "field": "lb*ft**2"}),
    "torque_rate": ("N*m/s", {"si": "kN*m/s", "field": "kft*lbf/s"}),
}
#: a laboratory rig's forces and torques (below 1 kN, 1 kN·m) without the kilo
_SMALL = {"force": {"si": "N", "field": "lbf"}, "torque": {"si": "N*m", "field": "ft*lbf"},
          "torque_rate": {"si": "N*m/s", "field": "ft*lbf/s"}}
_LABELS = {"kN*m": "kN·m", "kft*lbf": "kft·lbf", "N*m": "N·m", "ft*lbf": "ft·lbf", "kg/m**3": "kg/m³",
           "N*m/rad": "N·m/rad", "ft*lbf/rad": "ft·lbf/rad", "N*m*s/rad": "N·m·s/rad", "ft*lbf*s/rad": "ft·lbf·s/rad",
           "kg*m**2": "kg·m²", "lb*ft**2": "lb·ft²", "kN*m/s": "kN·m/s", "kft*lbf/s": "kft·lbf/s", "N*m/s": "N·m/s",
           "ft*lbf/s": "ft·lbf/s", "mm": "mm/rev", "in": "in/rev", "N*s/rad": "N·s/rad", "V*s/rad": "V·s/rad",
           "N*m/A": "N·m/A", "N*s/m": "N·s/m"}

_current = contextvars.ContextVar("stickslip_display_units", default="si")


def check(system, option: str = "--units") -> str:
    """``system`` if it is one of :data:`SYSTEMS`; else a one-line :class:`ConfigError` naming ``option``."""
    if system not in SYSTEMS:
        raise ConfigError(option, f"must be one of {', '.join(SYSTEMS)}, got {system!r}")
    return system


def current() -> str:
    """The unit system in use ("si" unless inside :func:`use`)."""
    return _current.get()


@contextlib.contextmanager
def use(system: str):
    """Show printed and plotted quantities in ``system`` ("si" or "field") inside the block."""
    token = _current.set(check(system))
    try:
        yield system
    finally:
        _current.reset(token)


def unit(dimension: str, *, small: bool = False, system: str | None = None) -> tuple[str, float]:
    """``(label, factor)``: SI values of ``dimension`` times ``factor`` are shown in ``label``.

    ``small``: a laboratory rig's force or torque (N, N·m; lbf, ft·lbf). A dimension without a
    display unit is shown in SI (its :data:`~stickslip.units.DIMENSIONS` unit).
    """
    return _unit(dimension, bool(small), check(system or current()))


@functools.lru_cache(maxsize=None)
def _unit(dimension, small, system):
    if dimension not in _SHOWN:
        si = DIMENSIONS.get(dimension, "")
        return _LABELS.get(si, si), 1.0
    si, shown = _SHOWN[dimension]
    target = (_SMALL.get(dimension, shown) if small else shown)[system]
    from .units import registry

    factor = float(registry().Quantity(1.0, si).to(target).magnitude)
    return _LABELS.get(target, target), factor


def convert(value, dimension: str, *, small: bool = False, system: str | None = None):
    """``value`` (SI) in the display unit of ``dimension``: ``value * unit(dimension)[1]``."""
    return value * unit(dimension, small=small, system=system)[1]


#: dimension of a stored SI unit string (a ``units`` attribute); the first of DIMENSIONS wins
_BY_SI = {}
for _dim, _si in DIMENSIONS.items():
    _BY_SI.setdefault(_si, _dim)
_BY_SI.update({"1": "dimensionless", "": "dimensionless"})


def unit_of(si: str, *, small: bool = False, system: str | None = None) -> tuple[str, float]:
    """:func:`unit` for values stored in the SI unit ``si`` (e.g. a variable's ``units``
    attribute "N*m" or "rad/s"); an unknown unit string is shown as it is."""
    dim = _BY_SI.get(str(si))
    if dim is None:
        return str(si), 1.0
    return unit(dim, small=small, system=system)


def display_units(system: str) -> dict:
    """The display units of ``system`` ("si" or "field") as ``{quantity: (SI per displayed unit,
    symbol)}`` for the torque-and-drag output; from this module's table."""
    dims = {"length": "length", "force": "force", "torque": "torque", "force_per_length": "force_per_length",
            "speed": "angular_speed", "density": "density"}
    out = {}
    for q, dim in dims.items():
        label, factor = unit(dim, system=system)
        out[q] = (1.0 / factor, label)
    return out
