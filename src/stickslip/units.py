"""Units at the edges: parse ``"139.7 mm"`` / ``"60 rpm"`` with pint and return SI floats.

Inside the package every quantity is a plain float in SI (m, kg, s, rad, N, N·m, A, V, Ω, H).
A bare number in an input file means SI. Angles are radians, so ``"60 rpm"`` becomes 2π rad/s.

The one parser of unit-bearing values, for configs and command lines alike: :func:`to_si` (one
value), :func:`parse_spec` (``START:STOP:NUM`` or ``V1,V2,...``) and :func:`axis_values` (an axis
of values: a spec or a sequence).
"""

from __future__ import annotations

import functools
import math
import re

from .errors import ConfigError

__all__ = ["to_si", "parse_spec", "axis_values", "si_units", "registry", "DIMENSIONS", "RPM_PER_RAD_S",
           "RAD_S_PER_RPM"]

#: unit conversions of the display edge (plots, printed summaries): rpm per rad/s and back
RPM_PER_RAD_S = 30.0 / math.pi
RAD_S_PER_RPM = math.pi / 30.0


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
        _refuse_arithmetic(value, field)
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


_NUMBER = re.compile(r"^\s*[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?\s*$")


def _is_bare_number(text: str) -> bool:
    """A number without units, including ``nan`` and ``inf`` (refused later, as not finite)."""
    if _NUMBER.match(text):
        return True
    try:
        float(text)
    except ValueError:
        return False
    return True


def _split_quantity(text: str, field: str):
    """``("40kN", True)`` for a quantity with units; ``("40", False)`` for a bare number (SI)."""
    t = text.strip()
    if not t:
        raise ConfigError(field, "empty value")
    if _is_bare_number(t) and not math.isfinite(float(t)):
        raise ConfigError(field, f"must be finite, got {t!r}")
    return t, not _is_bare_number(t)


def parse_spec(spec, dim: str, field: str, *, limit=None):
    """``"START:STOP:NUM"`` (evenly spaced, both ends included) or ``"V1,V2,..."`` → SI array.

    START and STOP may carry units (``"40kN:160kN:7"``, ``"20 rpm:200 rpm:37"``); give units on
    both or on neither (a bare number is SI). NUM is a positive integer; with NUM = 1 the sweep is
    START alone. ``limit(n, field, hint)``, if given, may refuse ``n`` values before they are made
    (the sweeps' memory guard, :func:`stickslip.sweep.limits.check_size`).
    """
    import numpy as np

    if not isinstance(spec, str):
        raise ConfigError(field, f"expected START:STOP:NUM, got {spec!r}")
    text = spec.strip()
    if ":" in text:
        parts = text.split(":")
        if len(parts) != 3:
            raise ConfigError(field, f"expected START:STOP:NUM (e.g. 20rpm:200rpm:37), got {spec!r}")
        a, b, num = parts
        (ta, ua), (tb, ub) = _split_quantity(a, field), _split_quantity(b, field)
        if ua != ub:
            unit = re.sub(r"^\s*[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?\s*", "", tb if ub else ta)
            fixed = f"{ta if ua else ta + unit}:{tb if ub else tb + unit}:{num.strip()}"
            raise ConfigError(field, f"{spec!r}: give units on both START and STOP or on neither "
                                     f"(a bare number is SI; did you mean '{fixed}'?)")
        try:
            n = int(num.strip())
        except ValueError:
            raise ConfigError(field, f"NUM must be a positive integer, got {num.strip()!r} in {spec!r}") from None
        if n < 1 or str(n) != num.strip().lstrip("+"):
            raise ConfigError(field, f"NUM must be a positive integer, got {num.strip()!r} in {spec!r}")
        start, stop = _to_si(ta, ua, dim, field), _to_si(tb, ub, dim, field)
        if limit is not None:
            limit(n, field, f"use a smaller NUM than {n} in {spec!r}")
        return np.array([start]) if n == 1 else np.linspace(start, stop, n)
    items = [s for s in text.split(",")]
    if not text or any(not s.strip() for s in items):
        raise ConfigError(field, f"expected START:STOP:NUM or a comma-separated list, got {spec!r}")
    for s in items:
        _refuse_arithmetic(s, field)
    return np.array([_to_si(*_split_quantity(s, field), dim, field) for s in items], dtype=float)


#: a leading number, and a sum or difference after it (not an exponent: ``s^-1``, ``1e-3``)
_LEADING = re.compile(r"^\s*[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?")
_SUM = re.compile(r"(?<![\^*eE])\s*[-+]\s*(\d|\.\d)")


def _refuse_arithmetic(item: str, field: str):
    """``20rpm-200rpm`` is not a value (pint would read it as −180 rpm): a range is START:STOP:NUM."""
    m = _LEADING.match(item)
    rest = item[m.end():] if m else item
    if _SUM.search(rest):
        a, b = re.split(r"\s*[-+]\s*(?=[\d.])", item.strip(), maxsplit=1) if m else (item, "")
        hint = f"; did you mean '{a}:{b}:NUM'?" if a and b else ""
        raise ConfigError(field, f"{item.strip()!r} is a sum or difference, not a value: a range is "
                                 f"START:STOP:NUM{hint}")


def _to_si(text, has_unit, dim, field):
    return to_si(text if has_unit else float(text), dim, field)


def si_units(dim: str) -> str:
    """SI unit string of a dimension, as written to a coordinate's ``units`` attribute."""
    return DIMENSIONS[dim] or "1"


def axis_values(values, dim: str, field: str, *, limit=None):
    """The SI values of an axis (a sweep's, a continuation's): a spec string (:func:`parse_spec`),
    or a number, or a sequence of numbers (SI) and unit strings; finite, distinct and monotonic."""
    import numpy as np

    if isinstance(values, str):
        out = parse_spec(values, dim, field, limit=limit)
    else:
        if isinstance(values, (list, tuple)):
            seq = list(values)
        elif isinstance(values, (int, float, np.generic)):
            seq = [values]
        else:
            try:
                seq = list(np.ravel(np.asarray(values)))
            except (TypeError, ValueError):
                raise ConfigError(field, f"expected a sequence of values, got {type(values).__name__}") from None
        out = np.array([to_si(v.item() if isinstance(v, np.generic) else v, dim, field) for v in seq], dtype=float)
    if out.size == 0:
        raise ConfigError(field, "no values to sweep")
    if not np.all(np.isfinite(out)):
        raise ConfigError(field, "values must be finite")
    if np.unique(out).size != out.size:
        raise ConfigError(field, "values must be distinct")
    if out.size > 1:
        d = np.diff(out)
        if not (np.all(d > 0) or np.all(d < 0)):
            raise ConfigError(field, "values must be monotonic (increasing or decreasing)")
    return out
