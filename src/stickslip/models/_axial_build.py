"""Config → the axial half of the wave solver's string (``[dynamics] axial = true``, models.waves_axial).

The axial wave runs on its own grid: section s has ``m_s`` cells, each crossed at ``c_a = √(E/ρ)``
in the common step Δt (``_multi_section_build._joint_cells``). The record holds that grid, the
static (hanging) tension the dynamics is written about, the hoist and the bit, and for every
torsional node the data of its 2-D wall contact: its axial host node, its force limits at the
static tension and how they scale with the live tension (docs/waves.md, "The axial wave").
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import ConfigError
from ..params import _positive

__all__ = ["Axial", "build_axial", "youngs_modulus"]

NU_STEEL = 0.3  # E = 2(1 + ν) G for a section given by its shear modulus only
SAMPLES = 8  # points per node share at which the normal force's tension dependence is sampled


@dataclass(frozen=True, eq=False)
class Axial:
    """The axial string, SI. Axial nodes ``j = 0 … M`` (top to bit), cells ``0 … M − 1``."""

    cells: int
    depth: np.ndarray  # axial node depths (m)
    impedance: np.ndarray  # Z_a = A √(Eρ) per cell (N·s/m)
    wave_speed: np.ndarray  # c_a = √(E/ρ) per cell (m/s)
    damping: np.ndarray  # axial mud damping per axial node (N·s/m)
    static: np.ndarray  # hanging tension at the axial nodes (N), 0 at the bit
    static_t: np.ndarray  # hanging tension at the torsional nodes (N)
    host: np.ndarray  # per torsional node: its axial host node (interior nodes only; −1 for the ends)
    first: np.ndarray  # per axial node: its first guest (torsional node), and
    count: np.ndarray  # how many guests it has
    lo: np.ndarray  # per torsional node: the axial node above it, and
    frac: np.ndarray  # its fraction towards the one below (linear interpolation of the tension)
    radius: np.ndarray  # contact radius per torsional node (m)
    force_static: np.ndarray  # static wall force limit per torsional node at the hanging tension (N)
    force_dynamic: np.ndarray  # sliding wall force per torsional node at the hanging tension (N)
    k2: np.ndarray  # the node share's F_N² = k2 T² + 2 k1 T + k0 (mean over the share)
    k1: np.ndarray
    k0: np.ndarray
    hoist: str  # "rate" or "load"
    rate: float  # block speed (m/s, > 0 lowering the string)
    load: float  # hook load (N)
    wob: float  # the bit's force with a torsional law (N)
    cutting: tuple  # (a, n, ε, ζ, σ, l, μ, γ) of law = "cutting" or "regenerative", or ()
    regenerative: bool = False  # law = "regenerative": the depth of cut the blade ahead left (models.waves_regen)

    @property
    def wave_time(self):
        """Σ L/c_a of the grid (s)."""
        return float(np.sum(np.diff(self.depth) / self.wave_speed))


def youngs_modulus(cfg, i, sec):
    """Young's modulus of section i (Pa): the section's own, or 2(1 + ν) G with ν = 0.3."""
    if cfg.has(f"section[{i}].youngs_modulus"):
        return float(np.ravel(cfg.get(f"section[{i}].youngs_modulus"))[0])
    if any(k.startswith("component[") for k in cfg.values):
        return float(np.ravel(sec.youngs_modulus)[0])
    return 2.0 * (1.0 + NU_STEEL) * float(np.ravel(sec.shear_modulus)[0])


def _hoist(cfg):
    from .rgd import _hoist as rgd_hoist

    if not any(k.startswith("hoist.") for k in cfg.values):
        raise ConfigError("hoist", "missing: dynamics.axial = true needs [hoist] (mode = \"rate\", rate = ..., "
                                   "or mode = \"load\", load = ...)")
    mode = rgd_hoist(cfg)
    return mode, float(cfg.get("hoist.rate", 0.0)), float(cfg.get("hoist.load", math.nan))


def _cutting(cfg):
    if cfg.get("friction.law") not in ("cutting", "regenerative"):
        return ()
    from .rgd import _blades, _check_positive

    keys = ("bit.radius", "rock.intrinsic_specific_energy", "rock.cutting_ratio", "rock.contact_strength",
            "wear_flat.length", "wear_flat.friction")
    a, eps, zeta, sigma, l, mu = (float(_check_positive(cfg, k)) for k in keys)
    gamma = float(cfg.get("wear_flat.geometry", 1.0))
    _positive("wear_flat.geometry", gamma, allow_zero=True)
    return (a, float(_blades(cfg)), eps, zeta, sigma, l, mu, gamma)


def _static_tension(well, string, nodes, x, rho_mud):
    """The hanging tension at depths x (N): ∫ w cos θ ds from x to the bit, w the buoyed weight per
    length of the section at each depth, exact on the survey's TVD (the torque-and-drag rotating
    tension)."""
    from ..well.components import GRAVITY

    w = np.array([float(np.ravel(s.linear_mass)[0]) * GRAVITY * (1.0 - rho_mud / float(np.ravel(s.tube.density)[0]))
                  for s in string])
    tvd = (lambda d: well.survey.positions(np.asarray(d, float))[0]) if well is not None else (lambda d: np.asarray(d, float))
    out = np.zeros(np.size(x))
    tv_nodes = tvd(nodes)
    for k, xi in enumerate(np.ravel(x)):
        s = np.searchsorted(nodes, xi, side="right") - 1
        s = min(max(s, 0), len(string) - 1)
        below = sum(w[q] * (tv_nodes[q + 1] - tv_nodes[q]) for q in range(s + 1, len(string)))
        out[k] = below + w[s] * (tv_nodes[s + 1] - float(tvd(xi)))
    return out, w


def _shares(well, string, nodes, tdepth, w):
    """Per torsional node: (k2, k1, k0), the means over its share of the normal force's
    ``F_N² = (Tκ)² + 2 Tκ w n_z + w² (1 − t_z²)`` coefficients (numba-free, at SAMPLES points)."""
    n = tdepth.size
    k2, k1, k0 = np.zeros(n), np.zeros(n), np.zeros(n)
    if well is None:
        return k2, k1, k0
    mids = 0.5 * (tdepth[1:] + tdepth[:-1])
    a = np.concatenate([[tdepth[0]], mids])
    b = np.concatenate([mids, [tdepth[-1]]])
    u = (np.arange(SAMPLES) + 0.5) / SAMPLES
    x = a[:, None] + (b - a)[:, None] * u[None, :]
    t, kap, nv = well.survey.tangent(x.ravel())
    sec = np.clip(np.searchsorted(nodes, x.ravel(), side="right") - 1, 0, len(string) - 1)
    we = w[sec]
    tz, nz = t[:, 2], nv[:, 2]
    k2 = np.mean((kap * kap).reshape(n, SAMPLES), axis=1)
    k1 = np.mean((kap * we * nz).reshape(n, SAMPLES), axis=1)
    k0 = np.mean((we * we * (1.0 - tz * tz)).reshape(n, SAMPLES), axis=1)
    return k2, k1, k0


def build_axial(cfg, rec, well, string, acounts):
    """The :class:`Axial` record of a characteristics config with ``dynamics.axial = true``."""
    if np.ndim(rec.wall_static) > 1 or np.ndim(rec.mud_damping) > 1:
        raise ConfigError("dynamics.axial", "cannot be swept over points: run one config at a time")
    mode, rate, load = _hoist(cfg)
    lengths = [float(np.ravel(s.length)[0]) for s in string]
    nodes = np.concatenate([[0.0], np.cumsum(lengths)])
    E = np.array([youngs_modulus(cfg, i, s) for i, s in enumerate(string)])
    rho = np.array([float(np.ravel(s.tube.density)[0]) for s in string])
    area = np.array([float(np.ravel(s.area)[0]) for s in string])
    for i, e in enumerate(E):
        if not e > 0:
            raise ConfigError(f"section[{i}].youngs_modulus", f"must be positive, got {e:g}")
    le = np.concatenate([np.full(m, L / m) for L, m in zip(lengths, acounts)])
    adepth = np.concatenate([[0.0], np.cumsum(le)])
    cell_sec = np.repeat(np.arange(len(string)), acounts)
    Za = (area * np.sqrt(E * rho))[cell_sec]
    ca = np.sqrt(E / rho)[cell_sec]
    dfac = cfg.get("damping.axial_mud_damping_factor", 0.0)
    _positive("damping.axial_mud_damping_factor", dfac, allow_zero=True)
    half = 0.5 * float(dfac) * le
    damping = np.concatenate([half, [0.0]]) + np.concatenate([[0.0], half])
    rho_mud = float(np.ravel(well.mud_density)[0]) if well is not None else 0.0
    tdepth = np.asarray(rec.depth, float)
    static, w = _static_tension(well, string, nodes, adepth, rho_mud)
    static_t, _ = _static_tension(well, string, nodes, tdepth, rho_mud)
    host, first, count = _hosts(adepth, tdepth)
    lo = np.clip(np.searchsorted(adepth, tdepth, side="right") - 1, 0, adepth.size - 2)
    frac = np.clip((tdepth - adepth[lo]) / (adepth[lo + 1] - adepth[lo]), 0.0, 1.0)
    radius, fs, fk = _forces(well, rec, tdepth, string, nodes)
    k2, k1, k0 = _shares(well, string, nodes, tdepth, w)
    cut = _cutting(cfg)
    return Axial(cells=int(sum(acounts)), depth=adepth, impedance=Za, wave_speed=ca, damping=damping, static=static,
                 static_t=static_t, host=host, first=first, count=count, lo=lo, frac=frac, radius=radius,
                 force_static=fs, force_dynamic=fk, k2=k2, k1=k1, k0=k0, hoist=mode, rate=rate, load=load,
                 wob=float(cfg.get("bit.wob", 0.0) or 0.0) if not cut else 0.0, cutting=cut,
                 regenerative=cfg.get("friction.law") == "regenerative")


def _hosts(adepth, tdepth):
    """Each interior torsional node's host: the nearest interior axial node (the guests of a host
    are contiguous). Returns (host per torsional node, first guest and count per axial node)."""
    M, n = adepth.size - 1, tdepth.size - 1
    host = np.full(n + 1, -1, dtype=np.int64)
    if M >= 2:
        j = np.clip(np.searchsorted(adepth, tdepth), 1, M)
        j = np.where((j > 1) & (np.abs(adepth[j - 1] - tdepth) <= np.abs(adepth[np.minimum(j, M)] - tdepth)), j - 1, j)
        host[1:n] = np.clip(j[1:n], 1, M - 1)
    first = np.zeros(M + 1, dtype=np.int64)
    count = np.zeros(M + 1, dtype=np.int64)
    for i in range(1, n):
        h = host[i]
        if h < 0:
            continue
        if count[h] == 0:
            first[h] = i
        count[h] += 1
    return host, first, count


def _forces(well, rec, tdepth, string, nodes):
    """Per torsional node: the contact radius (∫ r F_N / ∫ F_N over its share) and the static and
    sliding wall force limits (the record's torque limits over that radius), at the hanging tension."""
    n = tdepth.size
    ws, wd = np.ravel(rec.wall_static).astype(float), np.ravel(rec.wall_dynamic).astype(float)
    if well is None or not np.any(ws > 0):
        return np.ones(n), np.zeros(n), np.zeros(n)
    from ..well.torque_drag import _buoyed, wall_integrals

    counts = np.bincount(np.asarray(rec.element_section), minlength=len(string))
    wb = np.concatenate([np.full(c, float(np.ravel(x)[0])) for c, x in zip(counts, _buoyed(string, well.mud_density))])
    r = np.concatenate([np.full(c, float(np.ravel(s.contact_radius)[0])) for c, s in zip(counts, string)])
    cr, orr = wall_integrals(well, tdepth, wb, r)
    c1, o1 = wall_integrals(well, tdepth, wb, np.ones_like(r))
    one = c1 + o1
    radius = np.where(one > 0, (cr + orr) / np.where(one > 0, one, 1.0), 1.0)
    return radius, ws / radius, wd / radius
