"""Uncertain inputs: ranges and distributions of config keys → a SALib problem.

A parameter is a numeric config key (``"string.stiffness"``) with either a range or a distribution.
Values may carry units; they are converted with the key's dimension from :data:`config.SCHEMA`.

Accepted specifications (Python; the CLI takes ``KEY=LOW:HIGH`` only)::

    (low, high)                        uniform on [low, high]        e.g. ("80 kN", "120 kN")
    "LOW:HIGH"                         the same, as one string       e.g. "80kN:120kN"
    ("unif", low, high)                uniform
    ("logunif", low, high)             log-uniform (0 < low)
    ("triang", low, mode, high)        triangular, peak at mode (low <= mode < high)
    ("norm", mean, sd)                 normal
    ("truncnorm", low, high, mean, sd) normal truncated to [low, high]
    ("lognorm", median, s)             log-normal: ln X ~ N(ln median, s), s dimensionless

``low``/``high`` of a parameter are its bounds, or for the unbounded ``norm``/``lognorm`` its
2.5 % and 97.5 % quantiles (the range used by one-at-a-time curves and plots).
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass

import numpy as np

from ..config import _check_key
from ..errors import ConfigError
from ..units import DIMENSIONS, to_si

__all__ = ["DISTRIBUTIONS", "Param", "parse_params", "parse_range_text", "salib_problem", "to_unit_quantiles"]

#: distribution name -> number of values after the name
DISTRIBUTIONS = {"unif": 2, "logunif": 2, "triang": 3, "norm": 2, "truncnorm": 4, "lognorm": 2}
BOUNDED = ("unif", "logunif", "triang", "truncnorm")
Z975 = 1.959963984540054


@dataclass(frozen=True)
class Param:
    """One uncertain input: config key, SALib distribution and bounds (SI), and its plotting range."""

    key: str
    dist: str
    bounds: tuple  # as SALib wants them for ``dist``
    low: float
    high: float
    units: str
    nominal: float  # the base config's value (SI), NaN when the key is not set

    def describe(self) -> str:
        if self.dist == "unif":
            return f"{self.key}={self.low:.6g}:{self.high:.6g}"
        return f"{self.key}~{self.dist}({', '.join(f'{b:.6g}' for b in self.bounds)})"


def parse_range_text(text: str, field: str = "--param"):
    """``"KEY=LOW:HIGH"`` → ``(key, (low, high))`` with LOW/HIGH kept as strings (units allowed)."""
    key, sep, rng = text.partition("=")
    key = key.strip()
    lo, sep2, hi = rng.partition(":")
    if not sep or not key or not sep2 or not lo.strip() or not hi.strip():
        raise ConfigError(field, f"expected KEY=LOW:HIGH (e.g. bit.wob=80kN:120kN), got {text!r}")
    return key, (_number_or_text(lo), _number_or_text(hi))


def _number_or_text(s: str):
    s = s.strip()
    try:
        return float(s)
    except ValueError:
        return s


def _dimension(model: str, key: str) -> str:
    dim = _check_key(model, key)  # the same error (and suggestion) as Config.replace
    if dim == "choice" or dim.startswith("list:"):
        kind = "a choice" if dim == "choice" else "a list"
        raise ConfigError(key, f"is {kind}, not a numeric parameter: it cannot be varied in a sensitivity analysis")
    return dim


def _param(cfg, key, spec) -> Param:
    dim = _dimension(cfg.model, key)
    si = lambda v, what: to_si(v, dim, f"{key} ({what})")
    if isinstance(spec, str):
        spec = parse_range_text(f"{key}={spec}", key)[1]
    if not isinstance(spec, (tuple, list)) or not spec:
        raise ConfigError(key, f"expected (LOW, HIGH) or a distribution tuple, got {spec!r}")
    if isinstance(spec[0], str) and spec[0] in DISTRIBUTIONS:
        dist, vals = spec[0], tuple(spec[1:])
        if len(vals) != DISTRIBUTIONS[dist]:
            raise ConfigError(key, f"distribution {dist!r} takes {DISTRIBUTIONS[dist]} values, got {len(vals)}")
    elif len(spec) == 2:
        dist, vals = "unif", tuple(spec)
    else:
        raise ConfigError(key, f"expected (LOW, HIGH) or (dist, ...) with dist one of {', '.join(DISTRIBUTIONS)}, got {spec!r}")

    def ordered(lo, hi):
        if not lo < hi:
            raise ConfigError(key, f"LOW must be below HIGH, got {lo:.6g} >= {hi:.6g} {DIMENSIONS[dim]}".rstrip())
        return lo, hi

    if dist in ("unif", "logunif"):
        lo, hi = ordered(si(vals[0], "low"), si(vals[1], "high"))
        if dist == "logunif" and not lo > 0:
            raise ConfigError(key, f"a log-uniform range needs LOW > 0, got {lo:.6g}")
        bounds, low, high = (lo, hi), lo, hi
    elif dist == "triang":
        lo, mode, hi = si(vals[0], "low"), si(vals[1], "mode"), si(vals[2], "high")
        ordered(lo, hi)
        if not lo <= mode < hi:
            raise ConfigError(key, f"triangular mode must lie in [low, high), got {mode:.6g}")
        bounds, low, high = (lo, hi, (mode - lo) / (hi - lo)), lo, hi
    elif dist == "norm":
        mean, sd = si(vals[0], "mean"), si(vals[1], "sd")
        if not sd > 0:
            raise ConfigError(key, f"standard deviation must be positive, got {sd:.6g}")
        bounds, low, high = (mean, sd), mean - Z975 * sd, mean + Z975 * sd
    elif dist == "truncnorm":
        lo, hi = ordered(si(vals[0], "low"), si(vals[1], "high"))
        mean, sd = si(vals[2], "mean"), si(vals[3], "sd")
        if not sd > 0:
            raise ConfigError(key, f"standard deviation must be positive, got {sd:.6g}")
        bounds, low, high = (lo, hi, mean, sd), lo, hi
    else:  # lognorm
        median = si(vals[0], "median")
        s = to_si(vals[1], "dimensionless", f"{key} (s)")
        if not median > 0 or not s > 0:
            raise ConfigError(key, f"log-normal needs median > 0 and s > 0, got {median:.6g}, {s:.6g}")
        bounds, low, high = (math.log(median), s), median * math.exp(-Z975 * s), median * math.exp(Z975 * s)
    nominal = cfg.get(key)
    nominal = float(nominal) if isinstance(nominal, (int, float)) else math.nan
    return Param(key, dist, tuple(float(b) for b in bounds), float(low), float(high), DIMENSIONS[dim], nominal)


def parse_params(cfg, params) -> list[Param]:
    """``{key: spec}`` (or a list of ``"KEY=LOW:HIGH"``) → validated :class:`Param` list."""
    if isinstance(params, (list, tuple)):
        items = [parse_range_text(p) if isinstance(p, str) else tuple(p) for p in params]
    elif isinstance(params, dict):
        items = list(params.items())
    else:
        raise ConfigError("params", f"expected a mapping {{key: (low, high)}}, got {type(params).__name__}")
    if not items:
        raise ConfigError("params", "give at least one parameter to vary (KEY=LOW:HIGH)")
    keys = [k for k, _ in items]
    dup = next((k for k in keys if keys.count(k) > 1), None)
    if dup:
        raise ConfigError(dup, "given more than once")
    return [_param(cfg, k, spec) for k, spec in items]


def salib_problem(params: list[Param]) -> dict:
    return {
        "num_vars": len(params),
        "names": [p.key for p in params],
        "bounds": [list(p.bounds) for p in params],
        "dists": [p.dist for p in params],
    }


def problem_json(params: list[Param]) -> str:
    """The SALib problem as a JSON string (a netCDF-safe attribute)."""
    return json.dumps(salib_problem(params))


def to_unit_quantiles(params: list[Param], U: np.ndarray) -> np.ndarray:
    """Map unit-cube quantiles U (rows × D) to parameter values through each distribution."""
    from SALib.util import scale_samples

    return scale_samples(np.array(U, dtype=float), salib_problem(params))
