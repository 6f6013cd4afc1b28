"""Sweep values: ``START:STOP:NUM`` specs (with units) and lists, turned into SI arrays.

The dimension of a swept key comes from the config schema (:data:`stickslip.config.SCHEMA`), so
``"20rpm:200rpm:37"`` for ``top_drive.speed`` and ``"40kN:160kN:7"`` for ``bit.wob`` both land in SI
(rad/s, N). A bare number is SI, as everywhere in the package.
"""

from __future__ import annotations

import math
import re

import numpy as np

from ..config import load_config
from ..errors import ConfigError
from ..units import DIMENSIONS, to_si

__all__ = ["display_units", "key_dimension", "key_units", "parse_spec", "sweep_values"]

_NUMBER = re.compile(r"^\s*[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?\s*$")


def key_dimension(config, key: str) -> str:
    """Dimension name of a numeric config key (a key of :data:`stickslip.units.DIMENSIONS`).

    Raises :class:`~stickslip.errors.ConfigError` for an unknown key (with the nearest suggestion)
    or a non-numeric one (a choice such as ``friction.law``, or a list such as ``friction.speeds``).
    """
    from ..config import _check_key

    cfg = load_config(config)
    if not isinstance(key, str) or "." not in key:
        raise ConfigError(str(key), "expected a config key 'section.key', e.g. 'top_drive.speed' or 'bit.wob'")
    dim = _check_key(cfg.model, key)
    if dim == "choice" or dim.startswith("list:"):
        kind = "a choice" if dim == "choice" else "a list"
        raise ConfigError(key, f"is {kind}, not a number: a sweep needs a numeric key "
                               "(e.g. top_drive.speed, top_drive.torque, bit.wob, friction.decay)")
    return dim


def key_units(dim: str) -> str:
    """SI unit string of a dimension, as written to a coordinate's ``units`` attribute."""
    return DIMENSIONS[dim] or "1"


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


def parse_spec(spec, dim: str, field: str) -> np.ndarray:
    """``"START:STOP:NUM"`` (evenly spaced, both ends included) or ``"V1,V2,..."`` → SI array.

    START and STOP may carry units (``"40kN:160kN:7"``, ``"20 rpm:200 rpm:37"``); give units on
    both or on neither (a bare number is SI). NUM is a positive integer; with NUM = 1 the sweep is
    START alone.
    """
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
        from .limits import check_size

        check_size(n, field, f"use a smaller NUM than {n} in {spec!r}")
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


def sweep_values(config, key: str, values, field: str | None = None) -> tuple[np.ndarray, str]:
    """SI values of a sweep over ``key`` and the key's dimension.

    ``values``: a spec string (see :func:`parse_spec`), or a sequence of numbers (SI) and unit strings.
    """
    field = field or key
    dim = key_dimension(config, key)
    if isinstance(values, str):
        out = parse_spec(values, dim, field)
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
    return out, dim


def format_value(v: float) -> str:
    return f"{v:.6g}" if math.isfinite(v) else str(v)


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
