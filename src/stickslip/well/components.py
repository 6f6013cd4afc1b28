"""The well and the string as a drilling engineer gives them: ``[well]`` and ``[[component]]``.

``[well]``: a survey (inline ``survey = [["0 m", "0 deg", "0 deg"], ...]`` or ``survey_file``, a
CSV with ``survey_columns`` or a WITSML trajectory), ``casing_shoe`` (measured depth; above it the
hole is cased), ``hole_diameter``, ``mud_density``, the friction coefficients ``cased_static``,
``cased_dynamic`` (above the shoe), ``open_static``, ``open_dynamic`` (below), and optionally
``bit_depth`` (default: the survey's last station).

``[[component]]`` tables are listed **from the bit up**, each with ``name``, ``length``,
``outer_diameter``, ``inner_diameter``, optional ``linear_mass`` (kg/m with tool joints; default
the tube's ρA), ``contact_diameter`` (the diameter that touches the wall; default the OD),
and material ``youngs_modulus``, ``shear_modulus``, ``density`` (default steel: 207 GPa,
79.3 GPa, 7850 kg/m³). The top component is stretched to the surface (its length, if given, is
replaced), as DrillPyze does. ``[[section]]`` tables (from the top down) still work.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import ConfigError
from ..params import Tube, _positive, check, first_bad, shear_modulus

__all__ = ["Section", "Well", "STEEL", "COMPONENT", "WELL", "components", "well_from_config", "GRAVITY",
           "section_count", "read_section"]

GRAVITY = 9.80665  # m/s²
#: steel: Young's modulus (Pa), shear modulus (Pa), density (kg/m³)
STEEL = {"youngs_modulus": 207e9, "shear_modulus": 79.3e9, "density": 7850.0}
COMPONENT = {"name": "text", "length": "length", "outer_diameter": "length", "inner_diameter": "length",
             "linear_mass": "linear_density", "contact_diameter": "length", "youngs_modulus": "pressure",
             "shear_modulus": "pressure", "density": "density", "mud_damping_factor": "damping_per_length"}
WELL = {"survey": "survey", "survey_file": "text", "survey_columns": "table", "casing_shoe": "length",
        "hole_diameter": "length", "mud_density": "density", "cased_static": "dimensionless",
        "cased_dynamic": "dimensionless", "open_static": "dimensionless", "open_dynamic": "dimensionless",
        "bit_depth": "length"}


@dataclass(frozen=True, eq=False)
class Section:
    """One uniform piece of the string, top-down order in a list; SI. ``weight`` is the weight in
    air per length (N/m), ``contact_radius`` (m) the radius at the wall."""

    name: str
    tube: Tube
    shear_modulus: float
    mud_damping_factor: float
    linear_mass: float
    contact_radius: float
    youngs_modulus: float = STEEL["youngs_modulus"]

    @property
    def length(self):
        return self.tube.length

    @property
    def area(self):
        return math.pi / 4 * (self.tube.outer_diameter ** 2 - self.tube.inner_diameter ** 2)


@dataclass(frozen=True, eq=False)
class Well:
    """The hole: survey, casing shoe (m), hole diameter (m), mud density (kg/m³), friction
    coefficients above (cased) and below (open) the shoe, and the bit depth (m)."""

    survey: object
    casing_shoe: float
    hole_diameter: float
    mud_density: float
    cased_static: float
    cased_dynamic: float
    open_static: float
    open_dynamic: float
    bit_depth: float

    def coefficients(self, md, static: bool):
        """μ at measured depths ``md`` (m): cased above the shoe, open below."""
        cased, open_ = (self.cased_static, self.open_static) if static else (self.cased_dynamic, self.open_dynamic)
        return np.where(np.asarray(md) < self.casing_shoe, cased, open_)


def _count(cfg, name):
    idx = sorted({int(k[len(name) + 1:k.index("]")]) for k in cfg.values if k.startswith(f"{name}[")})
    if idx != list(range(len(idx))):
        raise ConfigError(f"{name}[{next(i for i in range(len(idx) + 1) if i not in idx)}]", f"missing: [[{name}]] tables are numbered from 0")
    return len(idx)


def _scalar(cfg, key, default=None):
    v = cfg.get(key, default)
    if v is not None and np.ndim(v):
        raise ConfigError(key, "cannot be swept (it changes the string's layout)")
    return None if v is None else float(v)


def components(cfg, bit_depth: float) -> list:
    """The ``[[component]]`` tables as :class:`Section` s, top-down, the top one stretched to the surface."""
    n = _count(cfg, "component")
    out, below = [], 0.0
    for i in range(n):
        c = f"component[{i}]"
        top = i == n - 1
        length = None if top else _scalar(cfg, f"{c}.length")
        if not top and length is None:
            raise ConfigError(f"{c}.length", "missing required value (only the top component is stretched to the surface)")
        if length is not None:
            _positive(f"{c}.length", length)
            below += length
        if top:
            length = bit_depth - below
            if not length > 0:
                raise ConfigError(f"{c}.length", f"the components below the top one ({below:g} m) are longer than the hole "
                                                 f"({bit_depth:g} m to the bit): nothing is left for '{cfg.get(f'{c}.name', c)}'")
        out.append(_section(cfg, c, length))
    return out[::-1]


def _section(cfg, c, length):
    od, id_ = _scalar(cfg, f"{c}.outer_diameter"), _scalar(cfg, f"{c}.inner_diameter")
    if od is None or id_ is None:
        raise ConfigError(f"{c}.{'outer' if od is None else 'inner'}_diameter", "missing required value")
    mat = {k: _scalar(cfg, f"{c}.{k}", v) for k, v in STEEL.items()}
    for k, v in mat.items():
        _positive(f"{c}.{k}", v)
    tube = Tube(length, od, id_, mat["density"], section=c)
    area = math.pi / 4 * (od ** 2 - id_ ** 2)
    lm = _scalar(cfg, f"{c}.linear_mass", mat["density"] * area)
    _positive(f"{c}.linear_mass", lm)
    cd = _scalar(cfg, f"{c}.contact_diameter", od)
    _positive(f"{c}.contact_diameter", cd)
    mud = _scalar(cfg, f"{c}.mud_damping_factor", cfg.get("damping.mud_damping_factor", 0.0))
    _positive(f"{c}.mud_damping_factor", mud, allow_zero=True)
    return Section(str(cfg.get(f"{c}.name", c)), tube, mat["shear_modulus"], mud, lm, 0.5 * cd, mat["youngs_modulus"])


def has_well(cfg) -> bool:
    return any(k.startswith("well.") for k in cfg.values)


def _survey(cfg):
    from .readers import load_survey, survey_from_rows

    inline, path = cfg.has("well.survey"), cfg.get("well.survey_file")
    if inline and path:
        raise ConfigError("well.survey_file", "given together with well.survey: give one of them")
    if inline:
        return survey_from_rows(cfg.values["well.survey"], "well.survey")
    if not path:
        raise ConfigError("well.survey", "missing required value (or give well.survey_file)")
    from pathlib import Path

    from ..config import EXAMPLES

    p = Path(path)
    if not p.exists() and not p.is_absolute() and (EXAMPLES / p).exists():
        p = EXAMPLES / p  # a shipped example's survey file
    return load_survey(p, columns=cfg.get("well.survey_columns"), field="well.survey_file")[0]


def _coefficient(cfg, key, why):
    v = cfg.get(key)
    if v is None:
        raise ConfigError(key, f"missing required value ({why})")
    if np.ndim(v):
        raise ConfigError(key, "cannot be swept here")
    _positive(key, v, allow_zero=True)
    return float(v)


def well_from_config(cfg) -> Well:
    """The :class:`Well` of a config's ``[well]`` table, checked."""
    survey = _survey(cfg)
    bit = _scalar(cfg, "well.bit_depth", survey.total_depth)
    _positive("well.bit_depth", bit)
    shoe = _scalar(cfg, "well.casing_shoe", 0.0)
    _positive("well.casing_shoe", shoe, allow_zero=True)
    hole = _scalar(cfg, "well.hole_diameter", math.nan)
    if not math.isnan(hole):
        _positive("well.hole_diameter", hole)
    rho_m = _scalar(cfg, "well.mud_density", 0.0)
    _positive("well.mud_density", rho_m, allow_zero=True)
    cased = [_coefficient(cfg, f"well.cased_{k}", f"the cased hole above the casing shoe at {shoe:g} m") if shoe > 0 else math.nan
             for k in ("static", "dynamic")]
    open_ = [_coefficient(cfg, f"well.open_{k}", f"the open hole below the casing shoe at {shoe:g} m") if shoe < bit else math.nan
             for k in ("static", "dynamic")]
    for region, (s, d) in (("cased", cased), ("open", open_)):
        if s < d:
            raise ConfigError(f"well.{region}_static", f"must not be below {region}_dynamic ({s:g} < {d:g})")
    return Well(survey.extended_to(bit), shoe, hole, rho_m, *cased, *open_, bit)


# ------------------------------------------------------------------ a string's [[section]] tables
def section_count(cfg) -> int:
    """The number of ``[[section]]`` tables of a string's config (numbered from 0 without gaps)."""
    idx = sorted({int(k[len("section["):k.index("]")]) for k in cfg.values if k.startswith("section[")})
    if not idx:
        raise ConfigError("section", "missing: give the string as [[section]] tables, from the top down")
    if idx != list(range(len(idx))):
        raise ConfigError(f"section[{next(i for i in range(len(idx) + 1) if i not in idx)}]", "missing: sections are numbered from 0 without gaps")
    return len(idx)


def read_section(cfg, i):
    """Section ``i`` of a string's config: ``(name, Tube, G (Pa), mud damping factor (N·s/rad per m))``."""
    sec = f"section[{i}]"
    name = cfg.get(f"{sec}.name", f"section {i}")
    length = cfg.require(f"{sec}.length")
    od, id_ = cfg.require(f"{sec}.outer_diameter"), cfg.require(f"{sec}.inner_diameter")
    tube = Tube(length, od, id_, cfg.require(f"{sec}.density", "the element inertias"), section=sec)
    if cfg.has(f"{sec}.shear_modulus"):
        for k in ("youngs_modulus", "poisson_ratio"):
            if cfg.has(f"{sec}.{k}"):
                raise ConfigError(f"{sec}.{k}", "given together with shear_modulus: give one of them")
        G = cfg.get(f"{sec}.shear_modulus")
    else:
        if not cfg.has(f"{sec}.youngs_modulus"):
            raise ConfigError(f"{sec}.shear_modulus", "missing required value (or give youngs_modulus and poisson_ratio)")
        E = cfg.get(f"{sec}.youngs_modulus")
        nu = np.asarray(cfg.require(f"{sec}.poisson_ratio", "with youngs_modulus"), dtype=float)
        ok = (nu > -1.0) & (nu < 0.5)
        check(f"{sec}.poisson_ratio", ok, lambda: f"must lie in (-1, 0.5), got {first_bad(nu, ok):g}")
        _positive(f"{sec}.youngs_modulus", E)
        G = shear_modulus(E, nu)
    _positive(f"{sec}.shear_modulus", G)
    mud = cfg.get(f"{sec}.mud_damping_factor", cfg.get("damping.mud_damping_factor", 0.0))
    _positive(f"{sec}.mud_damping_factor", mud, allow_zero=True)
    return str(name), tube, G, mud
