"""Config → parameter record of the multi-section string (:mod:`.multi_section`): the sections, their
discretisation into elements, damping, top drive, bit and wall contact. Numpy only (no kernel), so
that swept keys evaluate as arrays over points.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..config import COMMON
from ..errors import ConfigError
from . import top_drive as td
from ..params import _positive, check
from ..well.components import COMPONENT, WELL

__all__ = ["SCHEMA", "MultiSection", "build", "discretize", "GRAVITY"]

GRAVITY = 9.80665  # m/s²
DEFAULT_ELEMENT_LENGTH = 25.0  # m
MAX_ELEMENTS = 2000
#: default wall-contact regularisation speed (rad/s), see docs/multi_section.md
DEFAULT_REGULARIZATION = 0.01

SECTION = {"name": "text", "length": "length", "outer_diameter": "length", "inner_diameter": "length",
           "shear_modulus": "pressure", "youngs_modulus": "pressure", "poisson_ratio": "dimensionless",
           "density": "density", "mud_damping_factor": "damping_per_length"}
SCHEMA = {
    "section": SECTION,
    "component": dict(COMPONENT),
    "well": dict(WELL),
    "discretization": {"element_length": "length", "elements": "dimensionless"},
    "dynamics": {"method": "choice", "axial": "boolean"},
    "hoist": {"mode": "choice", "rate": "speed", "load": "force"},
    "rock": {"intrinsic_specific_energy": "pressure", "cutting_ratio": "dimensionless", "contact_strength": "pressure"},
    "wear_flat": {"length": "length", "friction": "dimensionless", "geometry": "dimensionless"},
    "damping": {"mud_damping_factor": "damping_per_length", "structural_damping_ratio": "dimensionless",
                "axial_mud_damping_factor": "axial_damping_per_length",
                "top": "rotational_damping", "bit": "rotational_damping"},
    "top_drive": dict(td.SCHEMA),
    "contact": {"static_friction_coefficient": "dimensionless", "dynamic_friction_coefficient": "dimensionless",
                "mud_density": "density", "survey": "survey", "regularization_speed": "angular_speed"},
    **COMMON,
    "bit": {**COMMON["bit"], "inertia": "inertia", "blades": "dimensionless"},
}


@dataclass(frozen=True, eq=False)
class MultiSection:
    """An N-element string, SI. Per-element arrays (length N) and per-node arrays (N + 1, node 0 at
    the top) carry a leading axis over points when built from swept keys."""

    elements: int
    depth: np.ndarray  # node measured depths (m)
    element_section: np.ndarray  # section index of each element
    names: tuple
    stiffness: np.ndarray  # k_e (N·m/rad)
    structural_damping: np.ndarray  # c_e (N·m·s/rad)
    node_inertia: np.ndarray  # J_i (kg·m²), with the top-drive and bit inertias
    mud_damping: np.ndarray  # d_i (N·m·s/rad)
    wall_static: np.ndarray  # static wall torque limit per node (N·m)
    wall_dynamic: np.ndarray  # dynamic wall torque per node (N·m)
    wave_speed: np.ndarray  # c = √(G/ρ) per element (m/s)
    impedance: np.ndarray  # Z = I√(Gρ) per element (N·m·s/rad)
    friction: object
    top_mode: str
    top_inertia: float
    bit_inertia: float
    bit_damping: float
    top_damping: float
    surface_torque: float
    surface_speed: float
    kp: float
    ki: float
    regularization_speed: float
    first_mode: float  # ω1 (rad/s), top fixed, bit free, undamped
    structural_damping_ratio: float
    drive: object = None  # the packed top drive (models.top_drive.TopDrive)
    method: str = "lumped"  # [dynamics] method: "lumped" (the engine's chain) or "characteristics" (models.waves)
    time_step: float = 0.0  # the wave solver's Δt (s): every cell's travel time (0 for "lumped")
    axial: object = None  # the axial string (models._axial_build.Axial) with dynamics.axial = true

    model = "multi_section"

    @property
    def series_stiffness(self):
        return 1.0 / np.sum(1.0 / np.asarray(self.stiffness), axis=-1)

    @property
    def break_off_torque(self):
        """The static wall torque the string holds before it turns, off bottom (N·m): the sum of
        the nodes' static limits, ``torque_drag(config, "break_off").surface_torque``; the bit's
        own static torque (its law) comes on top."""
        return np.sum(np.asarray(self.wall_static), axis=-1)

    @property
    def wave_time(self):
        """One-way travel time of a torsional wave down the string, Σ l_e/c_e (s)."""
        return np.sum(np.diff(self.depth) / np.asarray(self.wave_speed), axis=-1)

    @property
    def time_scale(self):
        """√(J_below / k_series): the lumped string's slowest time scale (s), the engine's τ."""
        return np.sqrt(np.sum(self.node_inertia[..., 1:], axis=-1) / self.series_stiffness)


# ------------------------------------------------------------------ sections
def _scalar(field, v, what):
    a = np.asarray(v, dtype=float)
    if a.ndim and not np.all(a == a.flat[0]):
        raise ConfigError(field, f"cannot be swept: it changes the {what}")
    return float(a.flat[0]) if a.ndim else float(a)


def discretize(cfg, lengths) -> list:
    """Element counts per section: sections cut into equal elements no longer than
    ``discretization.element_length`` (default 25 m), or ``discretization.elements`` in all,
    shared out so that the longest element is as short as possible."""
    total = sum(lengths)
    if cfg.has("discretization.elements"):
        if cfg.has("discretization.element_length"):
            raise ConfigError("discretization.elements", "given together with element_length: give one of them")
        n = cfg.get("discretization.elements")
        if np.ndim(n) or not float(n).is_integer() or n < 1:
            raise ConfigError("discretization.elements", f"must be a whole number of at least 1, got {n!r}")
        n = int(n)
        if n < len(lengths):
            raise ConfigError("discretization.elements", f"must be at least the number of sections ({len(lengths)}), got {n}")
        if n > MAX_ELEMENTS:
            raise ConfigError("discretization.elements", f"at most {MAX_ELEMENTS}, got {n}")
        counts = [1] * len(lengths)
        for _ in range(n - len(lengths)):
            j = max(range(len(lengths)), key=lambda s: lengths[s] / counts[s])
            counts[j] += 1
        return counts
    h = cfg.get("discretization.element_length", DEFAULT_ELEMENT_LENGTH)
    h = _scalar("discretization.element_length", h, "number of elements")
    _positive("discretization.element_length", h)
    if h > total * (1 + 1e-12):
        raise ConfigError("discretization.element_length", f"an element ({h:g} m) longer than the string ({total:g} m)")
    counts = [max(1, math.ceil(L / h - 1e-9)) for L in lengths]
    if sum(counts) > MAX_ELEMENTS:
        raise ConfigError("discretization.element_length", f"gives {sum(counts)} elements, at most {MAX_ELEMENTS}")
    return counts


def _rounded(tau, dt, N):
    """Largest-remainder rounding of the τ_s/Δt to whole cells (each at least 1) summing to N."""
    exact = tau / dt
    n = np.maximum(np.floor(exact).astype(int), 1)
    while n.sum() < N:
        n[np.argmax(exact - n)] += 1
    while n.sum() > N:
        k = np.argmax(np.where(n > 1, n - exact, -np.inf))
        n[k] -= 1
    return n


def wave_cells(cfg, lengths, speeds, axial_speeds=None):
    """Cells per section and the time step Δt (s) of the wave solver (models.waves): every cell is
    crossed in Δt, so section s has ``n_s = τ_s/Δt`` cells, τ_s = L_s/c_s its travel time. Δt is
    Σ τ_s / N (the total travel time exact): N = ``elements`` when given, else the N in
    [N0, 1.25 N0] (N0 the count of ``element_length``, as :func:`discretize`) whose largest-remainder rounding of the τ_s/Δt leaves the
    smallest relative error in any section's travel time (docs/waves.md)."""
    tau = np.array(lengths) / np.array(speeds)
    n0 = sum(discretize(cfg, lengths))
    best = None
    last = n0 if cfg.has("discretization.elements") else n0 + max(1, n0 // 4)  # N given: exactly N
    for N in range(n0, last + 1):
        dt = tau.sum() / N
        exact = tau / dt
        n = np.maximum(np.floor(exact).astype(int), 1)
        while n.sum() < N:
            n[np.argmax(exact - n)] += 1
        while n.sum() > N:
            k = np.argmax(np.where(n > 1, n - exact, -np.inf))
            n[k] -= 1
        err = float(np.max(np.abs(n * dt / tau - 1.0)))
        if best is None or err < best[0] - 1e-15:
            best = (err, [int(v) for v in n], dt)
        if err == 0.0 or N > MAX_ELEMENTS:
            break
    if sum(best[1]) > MAX_ELEMENTS:
        raise ConfigError("discretization.element_length", f"gives {sum(best[1])} cells, at most {MAX_ELEMENTS}")
    if axial_speeds is None:
        return best[1], best[2]
    return _joint_cells(cfg, tau, np.array(lengths) / np.array(axial_speeds), n0)


def _joint_cells(cfg, tau, tau_a, n0):
    """Both waves one cell per common step (``dynamics.axial``): the N in [N0, 1.25 N0] (exactly N0
    when ``elements`` is given) whose Δt = Σ τ_s / N leaves the smallest relative error in any
    section's torsional or axial travel time and in the axial total (the torsional total is exact).
    Returns (torsional cells, Δt, axial cells) per section."""
    best = None
    last = n0 if cfg.has("discretization.elements") else n0 + max(1, n0 // 4)
    for N in range(n0, last + 1):
        dt = tau.sum() / N
        n = _rounded(tau, dt, N)
        na = _rounded(tau_a, dt, max(int(round(tau_a.sum() / dt)), tau_a.size))
        err = max(float(np.max(np.abs(n * dt / tau - 1.0))), float(np.max(np.abs(na * dt / tau_a - 1.0))),
                  abs(na.sum() * dt / tau_a.sum() - 1.0))
        if best is None or err < best[0] - 1e-15:
            best = (err, [int(v) for v in n], dt, [int(v) for v in na])
        if N > MAX_ELEMENTS:
            break
    if sum(best[1]) > MAX_ELEMENTS:
        raise ConfigError("discretization.element_length", f"gives {sum(best[1])} cells, at most {MAX_ELEMENTS}")
    return best[1], best[2], best[3]


def _per_element(values, counts):
    """Per-section values (scalars or arrays over points) → (…, N) per element."""
    cols = [np.broadcast_to(np.asarray(v, dtype=float)[..., None], np.shape(v) + (c,)) for v, c in zip(values, counts)]
    shape = np.broadcast_shapes(*[c.shape[:-1] for c in cols])
    return np.concatenate([np.broadcast_to(c, shape + c.shape[-1:]) for c in cols], axis=-1)


def _to_nodes(per_element):
    """Half of each element's share on each of its two nodes: (…, N) → (…, N + 1)."""
    half = 0.5 * per_element
    pad = np.zeros(per_element.shape[:-1] + (1,))
    return np.concatenate([half, pad], axis=-1) + np.concatenate([pad, half], axis=-1)


# ------------------------------------------------------------------ the record
def build(cfg) -> MultiSection:
    """The parameter record of a multi-section config (scalars, or arrays over points)."""
    from ..well.torque_drag import string_of

    well, string = string_of(cfg)
    secs = [(x.name, x.tube, x.shear_modulus, x.mud_damping_factor) for x in string]
    lengths = [_scalar(f"section[{i}].length", t.length, "number of elements") for i, (_, t, _, _) in enumerate(secs)]
    method = cfg.get("dynamics.method")
    speeds = [_scalar(f"section[{i}].shear_modulus", np.sqrt(g / t.density), "wave grid") for i, (_, t, g, _) in enumerate(secs)]
    axial = bool(cfg.get("dynamics.axial", False))
    if axial and method != "characteristics":
        raise ConfigError("dynamics.axial", "needs dynamics.method = 'characteristics' (the axial wave is the wave solver's)")
    law = cfg.get("friction.law")
    if law in ("cutting", "regenerative") and not axial:
        raise ConfigError("friction.law",
                          f"'{law}' needs dynamics.axial = true (the depth of cut is the bit's axial motion)")
    if axial:
        from ._axial_build import youngs_modulus

        ca = [_scalar(f"section[{i}].youngs_modulus", np.sqrt(youngs_modulus(cfg, i, x) / x.tube.density), "wave grid")
              for i, x in enumerate(string)]
        counts, dt, acounts = wave_cells(cfg, lengths, speeds, ca)
    else:
        counts, dt = (wave_cells(cfg, lengths, speeds) if method == "characteristics" else (discretize(cfg, lengths), 0.0))
    le = np.concatenate([np.full(c, L / c) for L, c in zip(lengths, counts)])
    depth = np.concatenate([[0.0], np.cumsum(le)])
    Ip = _per_element([t.polar_moment for _, t, _, _ in secs], counts)
    G = _per_element([g for _, _, g, _ in secs], counts)
    rho = _per_element([t.density for _, t, _, _ in secs], counts)
    k = G * Ip / le
    m = rho * Ip * le
    mud = _to_nodes(_per_element([d for *_, d in secs], counts) * le)
    mode = cfg.get("top_drive.mode")
    J_top = _top_inertia(cfg, mode)
    Jbit = cfg.get("bit.inertia", 0.0)
    _positive("bit.inertia", Jbit, allow_zero=True)
    J = _to_nodes(m)
    J = J + np.concatenate([np.zeros(J.shape[:-1] + (J.shape[-1] - 1,)), np.ones(J.shape[:-1] + (1,))], -1) * np.asarray(Jbit)[..., None]
    J[..., 0] = J[..., 0] + (J_top if mode != "speed" or np.all(np.isfinite(J_top)) else 0.0)
    w1 = _first_mode(k, J)
    xi = cfg.get("damping.structural_damping_ratio", 0.0)
    _positive("damping.structural_damping_ratio", xi, allow_zero=True)
    c = (2.0 * np.asarray(xi) / w1)[..., None] * k if np.any(np.asarray(xi) > 0) else np.zeros_like(k)
    for key in ("damping.top", "damping.bit"):
        _positive(key, cfg.get(key, 0.0), allow_zero=True)
    ws, wd, eps = _wall(cfg, well, string, counts, depth)
    Z = Ip * np.sqrt(G * rho)
    drive = td.build(cfg, _String(w1, Z[..., 0], J_top, cfg.get("damping.top", 0.0)))
    rec = MultiSection(
        elements=int(sum(counts)), depth=depth, element_section=np.repeat(np.arange(len(secs)), counts),
        names=tuple(s[0] for s in secs), stiffness=k, structural_damping=c, node_inertia=J, mud_damping=mud,
        wall_static=ws, wall_dynamic=wd, wave_speed=np.sqrt(G / rho), impedance=Z,
        friction=_friction(cfg), bit_inertia=Jbit, bit_damping=cfg.get("damping.bit", 0.0),
        top_damping=cfg.get("damping.top", 0.0), regularization_speed=eps, first_mode=w1,
        structural_damping_ratio=xi, method=method, time_step=dt, **_drive_fields(drive, J_top))
    if not axial:
        return rec
    from dataclasses import replace

    from ._axial_build import build_axial

    return replace(rec, axial=build_axial(cfg, rec, well, string, acounts))


def _friction(cfg):
    """The bit's torsional law; ``cutting`` (the wave solver's axial bit, models.waves_axial) packs a
    placeholder the cutting bit does not use."""
    if cfg.get("friction.law") in ("cutting", "regenerative"):
        from ..params import Coulomb

        return Coulomb(1e-9, 0.0)
    return cfg.friction


def _first_mode(k, J):
    """ω1 (rad/s) of the undamped string with the top fixed and the bit free (per point)."""
    from ..modes import chain_frequencies

    k2, J2 = np.atleast_2d(k), np.atleast_2d(J)
    J2 = np.broadcast_to(J2, np.broadcast_shapes(k2.shape[:-1], J2.shape[:-1]) + J2.shape[-1:])
    k2 = np.broadcast_to(k2, J2.shape[:-1] + k2.shape[-1:])
    w = np.array([chain_frequencies(kk, jj, top="fixed", bit="free", n=1)[0] * 2 * math.pi for kk, jj in zip(k2, J2)])
    return w.reshape(np.shape(k)[:-1]) if np.ndim(k) > 1 else float(w[0])


def _top_inertia(cfg, mode):
    """The top-drive inertia (kg·m²; NaN in speed mode when not given), checked."""
    if mode not in td.MODES:
        raise ConfigError("top_drive.mode", f"must be one of {', '.join(td.MODES)}, got {mode!r}")
    J = cfg.get("top_drive.inertia")
    if J is None:
        return math.nan if mode == "speed" else cfg.require("top_drive.inertia", f"top_drive.mode = '{mode}'")
    _positive("top_drive.inertia", J)
    return J


class _String:
    """What the top-drive tunings need from the string (models.top_drive.build): ω1 with the top held
    (rad/s), ζ = J√(Gρ) of the top section (its first element), the top's inertia and damping."""

    def __init__(self, w1, zeta, inertia, damping):
        self._w1, self._zeta, self.inertia, self.damping = w1, zeta, inertia, damping

    def w1(self):
        return self._w1

    def zeta(self):
        return self._zeta


def _drive_fields(drive, J_top) -> dict:
    """The record's top-drive fields from the packed component (models.top_drive.TopDrive)."""
    return dict(drive=drive, top_mode=drive.mode, top_inertia=J_top, surface_torque=drive.entries.get(td.T_T, 0.0),
                surface_speed=drive.entries.get(td.T_W, 0.0), kp=drive.gains.get("kp", 0.0),
                ki=drive.gains.get("ki", 0.0))


# ------------------------------------------------------------------ wall contact
def _wall(cfg, well, string, counts, depth):
    """Static and dynamic wall torque limits per node (N·m), and the regularisation speed (rad/s).

    The soft-string normal force of the string rotating off bottom (:mod:`stickslip.well.torque_drag`:
    ``F_N = |T κ n + w z⊥|``, tension–curvature, azimuth and buoyancy), times the contact radius,
    integrated over the two half-elements beside each node, with the cased coefficients above
    the casing shoe and the open ones below (``[contact]``: one pair everywhere). In a straight
    hole without mud it is the low-side weight ``μ w sin(inc) r`` of before.
    """
    from ..well.torque_drag import wall_integrals

    eps = cfg.get("contact.regularization_speed", DEFAULT_REGULARIZATION)
    _positive("contact.regularization_speed", eps)
    zero = np.zeros(int(sum(counts)) + 1)
    if well is None:
        return zero, zero, eps
    coeffs = _coefficients(cfg, well)
    rho_m = np.asarray(well.mud_density, float)
    _positive("contact.mud_density" if not cfg.has("well.mud_density") else "well.mud_density", rho_m, allow_zero=True)
    lm = _per_element([x.linear_mass for x in string], counts)
    rho = _per_element([x.tube.density for x in string], counts)
    w = lm * GRAVITY * (1.0 - rho_m[..., None] / rho)
    r = _per_element([x.contact_radius for x in string], counts)
    batch = np.broadcast_shapes(w.shape[:-1], r.shape[:-1])
    cased, open_ = np.empty(batch + (depth.size,)), np.empty(batch + (depth.size,))
    wb, rb = np.broadcast_to(w, batch + w.shape[-1:]), np.broadcast_to(r, batch + r.shape[-1:])
    for idx in np.ndindex(*batch) if batch else [()]:
        cased[idx], open_[idx] = wall_integrals(well, depth, wb[idx], rb[idx])
    (cs, cd), (os_, od) = coeffs
    ws = np.asarray(cs)[..., None] * cased + np.asarray(os_)[..., None] * open_
    wd = np.asarray(cd)[..., None] * cased + np.asarray(od)[..., None] * open_
    return ws, wd, eps


def _coefficients(cfg, well):
    """((cased static, dynamic), (open static, dynamic)): [well]'s, or [contact]'s everywhere
    (those may be swept: arrays over points)."""
    if cfg.has("well.survey") or cfg.has("well.survey_file"):
        nan0 = lambda v: 0.0 if np.all(np.isnan(v)) else v  # noqa: E731  a region the string never reaches
        return ((nan0(well.cased_static), nan0(well.cased_dynamic)), (nan0(well.open_static), nan0(well.open_dynamic)))
    mus = cfg.require("contact.static_friction_coefficient")
    mud = cfg.get("contact.dynamic_friction_coefficient", mus)
    _positive("contact.static_friction_coefficient", mus, allow_zero=True)
    _positive("contact.dynamic_friction_coefficient", mud, allow_zero=True)
    ok = np.asarray(mus) >= np.asarray(mud)
    check("contact.static_friction_coefficient", ok, "must not be below dynamic_friction_coefficient")
    return (0.0, 0.0), (mus, mud)
