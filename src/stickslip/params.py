"""Frozen, validated parameter records (SI), built from geometry or given lumped.

The paper's formulas (eq. 2–5), with its slips corrected (docs/physics.md):

* ``I = π/32 (OD⁴ − ID⁴)`` — polar area moment of a tube (m⁴);
* ``G = E / (2(1 + ν))`` — shear modulus (Pa);
* ``k = G I_DP / L_DP`` — drill-pipe torsional stiffness (N·m/rad);
* ``J1 = ρ_BHA I_BHA L_BHA`` — BHA mass moment of inertia (kg·m²);
* ``C1 = Dr L_DP`` — mud damping at the bit (N·m·s/rad);
* ``Cs = 2 ξ √(k J1)`` — structural damping (the paper prints ``2ξ√k J1``, which is not a damping).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .errors import ConfigError

__all__ = [
    "check", "first_bad", "positive", "check_friction",
    "polar_moment", "shear_modulus", "Tube", "Coulomb", "Pavone", "Table", "DrillString", "TestRig",
]


def polar_moment(outer_diameter: float, inner_diameter: float) -> float:
    """Polar area moment of inertia of a tube, ``π/32 (OD⁴ − ID⁴)`` (m⁴); diameters in m."""
    od2, id2 = outer_diameter * outer_diameter, inner_diameter * inner_diameter  # inf, not OverflowError
    return math.pi / 32.0 * (od2 * od2 - id2 * id2)


def shear_modulus(youngs_modulus: float, poisson_ratio: float) -> float:
    """``G = E / (2 (1 + ν))`` (Pa) from Young's modulus (Pa) and Poisson's ratio."""
    return youngs_modulus / (2.0 * (1.0 + poisson_ratio))


def first_bad(value, ok) -> float:
    """The first value (a scalar, or an array over points) where ``ok`` fails, as a float."""
    v = np.broadcast_to(np.asarray(value, dtype=float), np.shape(ok))
    return float(v[~np.asarray(ok)].flat[0]) if np.ndim(ok) else float(v)


def check(field, ok, problem):
    """Raise ``ConfigError(field, problem)`` unless ``ok`` holds (at every point of an array).

    ``problem`` is a string or a callable giving it (called only on failure). The error's ``where``
    is the mask of the failing points, so that a batch can fail them alone.
    """
    ok = np.asarray(ok, dtype=bool)
    if ok.all():
        return
    raise ConfigError(field, problem() if callable(problem) else problem, where=~ok if ok.ndim else None)


def positive(field, value, allow_zero=False):
    """Raise ``ConfigError(field, ...)`` unless ``value`` (a scalar or an array over points) is finite
    and positive (non-negative with ``allow_zero``)."""
    v = np.asarray(value, dtype=float)
    with np.errstate(invalid="ignore"):
        ok = np.isfinite(v) & ((v >= 0.0) if allow_zero else (v > 0.0))
    check(field, ok, lambda: f"must be {'non-negative' if allow_zero else 'positive'}, got {first_bad(v, ok):g}")


_positive = positive


@dataclass(frozen=True)
class Tube:
    """A tubular section: length (m), outer/inner diameter (m), density (kg/m³; only needed for inertia)."""

    length: float
    outer_diameter: float
    inner_diameter: float
    density: float = math.nan
    section: str = "tube"

    def __post_init__(self):
        for name in ("length", "outer_diameter"):
            _positive(f"{self.section}.{name}", getattr(self, name))
        if not np.all(np.isnan(self.density)):
            _positive(f"{self.section}.density", self.density)
        _positive(f"{self.section}.inner_diameter", self.inner_diameter, allow_zero=True)
        ok = np.asarray(self.inner_diameter) < np.asarray(self.outer_diameter)
        check(f"{self.section}.inner_diameter", ok,
              lambda: f"must be smaller than outer_diameter ({first_bad(self.inner_diameter, ok):g} m >= "
                      f"{first_bad(self.outer_diameter, ok):g} m)")

    @property
    def polar_moment(self) -> float:
        """π/32 (OD⁴ − ID⁴) (m⁴)."""
        return polar_moment(self.outer_diameter, self.inner_diameter)

    def torsional_stiffness(self, shear_modulus: float) -> float:
        """G I / L (N·m/rad), the paper's eq. 4, for shear modulus G (Pa)."""
        return shear_modulus * self.polar_moment / self.length

    @property
    def rotary_inertia(self) -> float:
        """ρ I L (kg·m²), the paper's eq. 2."""
        return self.density * self.polar_moment * self.length


@dataclass(frozen=True)
class Coulomb:
    """The paper's modified Coulomb law: static limit ``static_torque`` ≥ sliding ``dynamic_torque`` (N·m)."""

    static_torque: float
    dynamic_torque: float

    law = "coulomb"

    def __post_init__(self):
        _positive("friction.static_torque", self.static_torque)
        _positive("friction.dynamic_torque", self.dynamic_torque, allow_zero=True)
        ok = np.asarray(self.static_torque) >= np.asarray(self.dynamic_torque)
        check("friction.static_torque", ok,
              lambda: f"must not be below dynamic_torque ({first_bad(self.static_torque, ok):g} < "
                      f"{first_bad(self.dynamic_torque, ok):g} N·m)")

    def torque(self, speed):
        """Sliding torque magnitude (N·m) at |bit speed| (rad/s), evaluated by the compiled law."""
        return _kernel_torque(self, speed)


@dataclass(frozen=True)
class Pavone:
    """Pavone & Desplans (1994): ``TOB = WOB·R·(μc + (μs − μc) exp(−γ|Ω|))``.

    wob (N), radius (m), static and dynamic coefficients (–), decay γ (s/rad).
    """

    wob: float
    radius: float
    static_coefficient: float
    dynamic_coefficient: float
    decay: float

    law = "pavone"

    def __post_init__(self):
        _positive("bit.wob", self.wob, allow_zero=True)
        _positive("bit.radius", self.radius)
        _positive("friction.static_coefficient", self.static_coefficient)
        _positive("friction.dynamic_coefficient", self.dynamic_coefficient, allow_zero=True)
        _positive("friction.decay", self.decay, allow_zero=True)
        ok = np.asarray(self.static_coefficient) >= np.asarray(self.dynamic_coefficient)
        check("friction.static_coefficient", ok,
              lambda: f"must not be below dynamic_coefficient ({first_bad(self.static_coefficient, ok):g} < "
                      f"{first_bad(self.dynamic_coefficient, ok):g})")

    @property
    def static_torque(self) -> float:
        return self.wob * self.radius * self.static_coefficient

    def torque(self, speed):
        """Sliding torque magnitude (N·m) at |bit speed| (rad/s), evaluated by the compiled law."""
        return _kernel_torque(self, speed)


@dataclass(frozen=True)
class Table:
    """Speed–torque look-up table (speeds rad/s ascending from 0, torques N·m), linear, flat beyond."""

    speeds: tuple
    torques: tuple
    static_torque: float

    law = "table"

    def __post_init__(self):
        w, T = np.asarray(self.speeds, float), np.asarray(self.torques, float)
        if w.ndim != 1 or w.size < 2 or w.size != T.size:
            raise ConfigError("friction.speeds", "needs at least two entries, as many as friction.torques")
        if w[0] != 0.0 or np.any(np.diff(w) <= 0):
            raise ConfigError("friction.speeds", "must start at 0 and increase strictly")
        if np.any(T < 0) or not np.all(np.isfinite(T)):
            raise ConfigError("friction.torques", "must be finite and non-negative")
        check("friction.static_torque", np.asarray(self.static_torque) >= T[0],
              f"must not be below the table's torque at zero speed ({T[0]:g} N·m)")

    def torque(self, speed):
        """Sliding torque magnitude (N·m) at |bit speed| (rad/s), evaluated by the compiled law."""
        return _kernel_torque(self, speed)


def _kernel_torque(friction, speed):
    from ._kernel.friction import sliding_torque

    return sliding_torque(friction, speed)


def check_poisson(nu):
    """Poisson's ratio must lie in (-1, 0.5)."""
    nu = np.asarray(nu, dtype=float)
    ok = (nu > -1.0) & (nu < 0.5)
    check("drill_pipe.poisson_ratio", ok, lambda: f"must lie in (-1, 0.5), got {first_bad(nu, ok):g}")


def check_friction(friction):
    """Raise ``ConfigError("friction.law", ...)`` unless ``friction`` is a friction-law record."""
    if not isinstance(friction, (Coulomb, Pavone, Table)):
        raise ConfigError("friction.law", f"unknown friction object {friction!r}")


def __getattr__(name):
    """The models' records, where each model keeps its own (``DrillString`` in
    :mod:`stickslip.models.drill_string`, ``TestRig`` in :mod:`stickslip.models.test_rig`)."""
    where = {"DrillString": "drill_string", "TestRig": "test_rig"}.get(name)
    if where is None:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    import importlib

    return getattr(importlib.import_module(f"stickslip.models.{where}"), name)
