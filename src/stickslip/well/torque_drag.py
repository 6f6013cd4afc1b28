"""Torque and drag: the soft-string model (Johancsik et al. 1984) on the real well, and the wall's
normal force the dynamic models take from it.

:func:`torque_drag` (``stickslip.torque_drag``) returns the tension, the normal force per length
and the torque along the string for one operation:

==========================  =========================================  ===================
operation                   axial friction / torque                    at the bit
==========================  =========================================  ===================
``"rotating"``              none / dynamic coefficients                off bottom: T = 0
``"pick_up"``               dynamic, string moving up / none           off bottom
``"slack_off"``             dynamic, string moving down / none         off bottom
``"rotating_on_bottom"``    none / dynamic                             T = −WOB, + bit law's torque at the surface speed
``"break_off"``             none / static (torque to start turning)    off bottom
==========================  =========================================  ===================

The equations are in :mod:`._soft_string`. :func:`normal_force` is the one public entry for the
wall's normal force per length (N/m) of a config, rotating off bottom by default: the
multi-section model (:mod:`stickslip.models.multi_section`) takes its wall-contact limits from it.
"""

from __future__ import annotations

import math

import numpy as np

from ..errors import ConfigError
from .components import GRAVITY

__all__ = ["OPERATIONS", "torque_drag", "normal_force", "profile", "wall_integrals", "string_of", "DEFAULT_STEP"]

OPERATIONS = ("rotating", "pick_up", "slack_off", "rotating_on_bottom", "break_off")
#: axial friction sign, static coefficients?, on bottom?
_OPS = {"rotating": (0.0, False, False), "pick_up": (1.0, False, False), "slack_off": (-1.0, False, False),
        "rotating_on_bottom": (0.0, False, True), "break_off": (0.0, True, False)}
#: the longest integration step (m)
DEFAULT_STEP = 1.0


def _grid(top, bottom, breaks, step):
    """Points from ``top`` to ``bottom`` (m) through every break point inside, no step longer than ``step``."""
    b = np.unique(np.concatenate([[top, bottom], np.asarray(breaks, float)]))
    b = b[(b >= top) & (b <= bottom)]
    b = b[np.concatenate([[True], np.diff(b) > 1e-9])]
    L = np.diff(b)
    n = np.maximum(1, np.ceil(L / step - 1e-9).astype(int))
    k = np.repeat(np.arange(L.size), n)
    j = np.arange(k.size) - np.repeat(np.cumsum(n) - n, n)
    return np.concatenate([b[k] + L[k] * j / n[k], [b[-1]]])


def profile(survey, nodes, weight, radius, mu_axial, mu_torque, *, axial=0.0, T_bit=0.0, M_bit=0.0, breaks=(),
            step=DEFAULT_STEP):
    """The soft-string profile on a grid through ``nodes`` (m, increasing from the surface to the bit).

    ``weight`` (buoyed, N/m) and ``radius`` (m) are per interval between nodes; ``mu_axial`` and
    ``mu_torque`` are functions of measured depth (arrays). Returns ``(s, T, M, F_N)`` on the grid
    (m, N, N·m, N/m).
    """
    from ._soft_string import integrate

    nodes = np.asarray(nodes, float)
    s = _grid(nodes[0], nodes[-1], np.concatenate([nodes, survey.md, np.asarray(breaks, float)]), step)
    mid = 0.5 * (s[1:] + s[:-1])
    arc = np.clip(np.searchsorted(survey.md, mid, side="right") - 1, 0, survey.md.size - 2)
    geo = np.empty((mid.size, 3, 5))
    for q, x in enumerate((s[:-1], mid, s[1:])):  # each step's top, middle, bottom on its own arc
        t, kap, n = survey.tangent(x, arc)
        geo[:, q, 0], geo[:, q, 1], geo[:, q, 2:] = t[:, 2], kap, n
    e = np.clip(np.searchsorted(nodes, mid) - 1, 0, nodes.size - 2)
    w, r = np.asarray(weight, float)[e], np.asarray(radius, float)[e]
    T, M, F = integrate(s, geo, w, r, np.asarray(mu_axial(mid), float), np.asarray(mu_torque(mid), float),
                        float(axial), float(T_bit), float(M_bit))
    return s, T, M, F


# ------------------------------------------------------------------ the string and well of a config
def string_of(cfg):
    """``(well, sections)`` of a config: the hole (:class:`~.components.Well`) and the string's
    :class:`~.components.Section` s top-down, from ``[well]``/``[[component]]`` or the older
    ``[contact]``/``[[section]]`` tables."""
    from .components import components, has_well, well_from_config

    comps = any(k.startswith("component[") for k in cfg.values)
    secs = any(k.startswith("section[") for k in cfg.values)
    if comps and secs:
        raise ConfigError("component", "given together with [[section]]: describe the string one way")
    if has_well(cfg):
        wall = [k for k in cfg.values if k.startswith("contact.") and k != "contact.regularization_speed"]
        if wall:
            raise ConfigError(wall[0], "given together with [well]: give the wall contact in [well] (its survey, "
                                       "mud and cased/open friction)")
        well = well_from_config(cfg)
        sections = components(cfg, well.bit_depth) if comps else _sections(cfg)
        _fits(well, sections)
        if comps:
            return well, sections
        return _deepen(well, sum(float(np.ravel(s.length)[0]) for s in sections)), sections
    if comps:
        raise ConfigError("well", "missing: [[component]] tables need a [well] (its survey gives the bit depth)")
    sections = _sections(cfg)
    return _contact_well(cfg, sum(float(np.ravel(s.length)[0]) for s in sections)), sections


def _fits(well, sections):
    """Refuse a component wider than the hole (``well.hole_diameter``, when given)."""
    hole = well.hole_diameter
    if not math.isfinite(hole):
        return
    for sec in sections:
        d = float(np.max(2.0 * np.asarray(sec.contact_radius)))
        od = float(np.max(sec.tube.outer_diameter))
        if max(d, od) >= hole:
            key = "contact_diameter" if d > od else "outer_diameter"
            raise ConfigError(f"{sec.tube.section}.{key}", f"{max(d, od) * 1e3:g} mm does not fit in the hole "
                                                           f"(well.hole_diameter {hole * 1e3:g} mm)")


def _sections(cfg):
    from .components import Section
    from .components import read_section as _section
    from .components import section_count as _count

    out = []
    for i in range(_count(cfg)):
        name, tube, G, mud = _section(cfg, i)
        rho = tube.density
        area = math.pi / 4 * (np.asarray(tube.outer_diameter) ** 2 - np.asarray(tube.inner_diameter) ** 2)
        out.append(Section(name, tube, G, mud, rho * area, 0.5 * np.asarray(tube.outer_diameter)))
    return out


def _deepen(well, length):
    from dataclasses import replace

    if abs(length - well.bit_depth) > 1e-6 * max(length, 1.0) and length > well.bit_depth:
        return replace(well, survey=well.survey.extended_to(length), bit_depth=length)
    return replace(well, bit_depth=length)


def _contact_well(cfg, length):
    """The older ``[contact]`` table as a :class:`~.components.Well`: one pair of coefficients
    everywhere (open hole), ``survey`` rows ``[md, inc]`` or ``[md, inc, azi]``."""
    from .components import Well
    from .readers import survey_from_rows

    if not any(k.startswith("contact.") and k != "contact.regularization_speed" for k in cfg.values):
        return None
    mus = cfg.require("contact.static_friction_coefficient")
    mud = cfg.get("contact.dynamic_friction_coefficient", mus)
    rows = cfg.values.get("contact.survey")
    if rows is None:
        raise ConfigError("contact.survey", "missing required value (wall contact needs the well path)")
    survey = survey_from_rows(rows, "contact.survey").extended_to(length)
    return Well(survey, 0.0, math.nan, cfg.get("contact.mud_density", 0.0), math.nan, math.nan, mus, mud, length)


def _buoyed(sections, rho_mud):
    """Buoyed weight per length (N/m) per section: m g (1 − ρ_mud/ρ_steel)."""
    return [np.asarray(s.linear_mass) * GRAVITY * (1.0 - np.asarray(rho_mud) / np.asarray(s.tube.density)) for s in sections]


# ------------------------------------------------------------------ the public functions
def _run(well, sections, operation, *, wob=0.0, bit_torque=0.0, step=DEFAULT_STEP):
    axial, static, _ = _OPS[operation]
    lengths = [float(np.ravel(s.length)[0]) for s in sections]
    nodes = np.concatenate([[0.0], np.cumsum(lengths)])
    w = np.array([float(np.ravel(x)[0]) for x in _buoyed(sections, well.mud_density)])
    r = np.array([float(np.ravel(s.contact_radius)[0]) for s in sections])
    mu = lambda md: well.coefficients(md, static)  # noqa: E731
    none = lambda md: np.zeros(np.shape(md))  # noqa: E731
    rotating = axial == 0.0  # tripping without rotation: axial friction only; rotating: torque only
    return profile(well.survey, nodes, w, r, none if rotating else mu, mu if rotating else none, axial=axial, T_bit=-wob, M_bit=bit_torque,
                   breaks=[well.casing_shoe], step=step)


def _bit(cfg, operation):
    """(WOB in N, bit torque in N·m) of an operation: on bottom, the config's bit.wob and the bit law's
    torque at the surface speed; else 0."""
    if not _OPS[operation][2]:
        return 0.0, 0.0
    wob = cfg.get("bit.wob")
    if wob is None:
        raise ConfigError("bit.wob", "missing required value (operation 'rotating_on_bottom' needs the weight on bit)")
    speed = cfg.get("top_drive.speed")
    if speed is None:
        raise ConfigError("top_drive.speed", "missing required value (the bit law's torque is taken at the surface speed)")
    return float(wob), float(np.ravel(cfg.friction.torque(abs(speed)))[0])


def torque_drag(config, operation: str = "rotating", *, step: float = DEFAULT_STEP):
    """Torque and drag of a config's string in its well (soft string, Johancsik et al. 1984).

    Parameters
    ----------
    config : Config, dict or path
        A ``multi_section`` config with ``[well]`` and ``[[component]]`` (or ``[contact]`` and
        ``[[section]]``).
    operation : str
        One of :data:`OPERATIONS`, or ``"all"`` (every one that applies, on an ``operation``
        dimension; ``rotating_on_bottom`` when ``bit.wob`` is given).
    step : float
        The longest integration step (m).

    Returns
    -------
    xarray.Dataset
        On ``depth`` (m): ``tension`` (N), ``normal_force`` (N/m), ``torque`` (N·m), the path
        ``inc``, ``azi``, ``tvd``, ``north``, ``east``; scalars ``hookload`` (N, the tension at
        the surface) and ``surface_torque`` (N·m).
    """
    from ..config import load_config

    cfg = load_config(config)
    if cfg.model != "multi_section":
        raise ConfigError("model", f"torque and drag needs a multi_section config (a string in a [well]), got {cfg.model!r}")
    well, sections = string_of(cfg)
    if well is None:
        raise ConfigError("well", "missing: torque and drag needs a [well] (or [contact] with a survey)")
    ops = _operations(cfg, operation)
    parts = []
    for op in ops:
        wob, tb = _bit(cfg, op)
        parts.append((op, wob, _run(well, sections, op, wob=wob, bit_torque=tb, step=step)))
    return _dataset(well, sections, parts, single=operation != "all")


def _operations(cfg, operation):
    from ..errors import suggest

    if operation == "all":
        return [op for op in OPERATIONS if op != "rotating_on_bottom" or cfg.get("bit.wob") is not None]
    if operation not in OPERATIONS:
        raise ConfigError("operation", f"must be one of {', '.join(OPERATIONS)} or 'all', got {operation!r}"
                                       f"{suggest(str(operation), OPERATIONS)}")
    return [operation]


def _dataset(well, sections, parts, single):
    import xarray as xr

    from ..io import tag

    s = parts[0][2][0]
    tvd, north, east = well.survey.positions(s)
    t, _, _ = well.survey.tangent(s)
    inc = np.arccos(np.clip(t[:, 2], -1.0, 1.0))
    azi = np.mod(np.arctan2(t[:, 1], t[:, 0]), 2 * math.pi)
    stack = lambda i: np.array([p[2][i] for p in parts])  # noqa: E731
    dims = ("operation", "depth")
    data = {"tension": (dims, stack(1), {"units": "N", "long_name": "tension (compression < 0)"}),
            "torque": (dims, stack(2), {"units": "N*m", "long_name": "torque"}),
            "normal_force": (dims, stack(3), {"units": "N/m", "long_name": "wall normal force per length"}),
            "hookload": (("operation",), stack(1)[:, 0], {"units": "N", "long_name": "hook load (string only)"}),
            "surface_torque": (("operation",), stack(2)[:, 0], {"units": "N*m", "long_name": "surface torque"}),
            "wob": (("operation",), np.array([p[1] for p in parts]), {"units": "N", "long_name": "weight on bit"})}
    for name, v, unit in (("inc", inc, "rad"), ("azi", azi, "rad"), ("tvd", tvd, "m"), ("north", north, "m"), ("east", east, "m")):
        data[name] = ("depth", v, {"units": unit})
    ds = xr.Dataset(data, coords={"depth": ("depth", s, {"units": "m", "long_name": "measured depth"}),
                                  "operation": ("operation", [p[0] for p in parts])})
    ds.attrs.update(title="torque and drag", model="soft string (Johancsik et al. 1984)", casing_shoe=well.casing_shoe,
                    mud_density=float(np.ravel(well.mud_density)[0]), bit_depth=well.bit_depth,
                    components=", ".join(sec.name for sec in sections), survey=str(well.survey.source))
    if single:
        ds = ds.isel(operation=0)
        ds.attrs["operation"] = str(parts[0][0])
    return tag(ds, "torque and drag")


def normal_force(config, depth=None, *, operation: str = "rotating", step: float = DEFAULT_STEP):
    """The wall's normal force per length (N/m) along a config's string: the soft-string
    ``F_N = |T κ n + w z⊥|`` of :func:`torque_drag` for ``operation`` (default rotating off
    bottom), as an ``xarray.DataArray`` on ``depth`` (m; given depths are linearly interpolated
    from the ≤ ``step`` grid, default that grid)."""
    ds = torque_drag(config, operation, step=step)
    f = ds["normal_force"]
    if depth is None:
        return f
    d = np.asarray(depth, float)
    return f.interp(depth=d) if d.ndim else f.interp(depth=float(d))


#: wall_integrals of recent strings and wells (a sweep over the bit or the drive rebuilds the same)
_WALL_CACHE: dict = {}


def wall_integrals(well, depth, weight, radius, step=DEFAULT_STEP):
    """Per node of a multi-section string (node depths ``depth``, m; ``weight`` buoyed N/m and
    ``radius`` m per element), the rotating-off-bottom wall torque with a unit coefficient over
    the two half-elements beside the node, split ``(cased, open)`` (N·m each, (N + 1,) arrays):
    a node's static limit is ``μ_s,cased · cased + μ_s,open · open``, its sliding torque the same
    with the dynamic coefficients."""
    depth, weight, radius = (np.ascontiguousarray(a, dtype=float) for a in (depth, weight, radius))
    sv = well.survey
    key = tuple(a.tobytes() for a in (sv.md, sv.inc, sv.azi, depth, weight, radius)) + (well.casing_shoe, step)
    if key not in _WALL_CACHE:
        if len(_WALL_CACHE) > 64:
            _WALL_CACHE.clear()
        _WALL_CACHE[key] = _wall_integrals(well, depth, weight, radius, step)
    return tuple(a.copy() for a in _WALL_CACHE[key])


def _wall_integrals(well, depth, weight, radius, step):
    mids = 0.5 * (depth[1:] + depth[:-1])
    shoe = well.casing_shoe
    one = lambda md: np.ones(np.shape(md))  # noqa: E731
    s, _, M, _ = profile(well.survey, depth, weight, radius, lambda md: np.zeros(np.shape(md)), one,
                         breaks=np.concatenate([mids, [shoe]]), step=step)
    at = lambda x: M[np.clip(np.searchsorted(s, np.asarray(x) - 1e-9), 0, s.size - 1)]  # noqa: E731
    a = np.concatenate([[depth[0]], mids])  # each node's share [a, b]
    b = np.concatenate([mids, [depth[-1]]])
    cased = np.where(a < shoe, at(a) - at(np.minimum(b, shoe)), 0.0)
    open_ = np.where(b > shoe, at(np.maximum(a, shoe)) - at(b), 0.0)
    return cased, open_
