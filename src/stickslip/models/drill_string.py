"""The paper's full-scale 2-DOF torsional drill string (eq. 1, damping matrix in its physical form).

::

    J1 Ω1' = k (φ2 − φ1) + Cs (Ω2 − Ω1) − C1 Ω1 − T_bit
    J2 Ω2' = T_top − C2 Ω2 − k (φ2 − φ1) − Cs (Ω2 − Ω1)

with ``T_top`` the top drive's torque (:mod:`stickslip.models.top_drive`, which sees the top speed
Ω2 and the string torque at the top ``k(φ2 − φ1) + Cs(Ω2 − Ω1)``): STOR (torque mode), a PI
``kp (Ω_ref − Ω2) + ki ∫(Ω_ref − Ω2)dt`` ("pi", "soft_torque"), Z-Torque, a user's linear
controller, each saturated and rate limited; or Ω2 imposed (speed mode; the surface torque is
then the reaction ``C2 Ω2 + k(φ2 − φ1) + Cs(Ω2 − Ω1)``).

State ``y``: bit angle φ1, twist φ2 − φ1 (integrated directly, so the error control sees it), bit
speed Ω1, top speed Ω2, then the top drive's states (in PI mode the first is the integrated speed
error ∫(Ω_ref − Ω2)dt; unused ones stay 0).
"""

from __future__ import annotations

import math
import sys
from dataclasses import dataclass

import numpy as np
from numba import njit

from .._kernel.codes import FRICTION, STUCK
from .._kernel.friction import NF, contact_torque, curvature_bound, dynamic_torque, pack_friction
from .._kernel.friction import static_torque as _static
from ..config import COMMON, TUBE, _derived, _either, _tube, _tube_partial
from ..errors import ConfigError
from ..params import Tube, _positive, check, check_friction, check_poisson, first_bad, shear_modulus
from . import register
from . import top_drive as td
from .._kernel.build import specialise
from .base import Model, Variable

# ---- states
PHI, X, W1, W2 = 0, 1, 2, 3
Z0 = 4  # the top drive's states (models.top_drive): Z0 = ∫(Ω_ref − Ω2) dt in PI mode
# ---- the top drive's compiled variant (models.top_drive): this file is the full one; kernel()
# compiles the variant each record needs (build.specialise), overriding TD, NTDS and NS
TD = td.V_FULL
NTDS = td.VARIANT_STATES[TD]  # the top drive's states allocated
NS = Z0 + NTDS
NORM_STATES = 5  # the error norm's average runs over the paper model's five states (unchanged runs)
BIT_ANGLE = PHI
BIT_SPEED = W1
CYCLIC = BIT_ANGLE  # the bit angle: excluded from the periodicity and stationarity tests
CONTACT_KIND = (FRICTION,)  # one contact: the bit's friction on the rock, on the bit speed
CONTACT_VAR = (BIT_SPEED,)
NOUT = 2  # bit torque, surface torque
# ---- parameters
J1, J2, K, C1, CS, C2 = range(6)
TD0 = 6  # top-drive block
F0 = TD0 + td.NTD  # friction block
NP = F0 + NF
TOP_TORQUE, TOP_SPEED, TOP_PI = td.MODE_TORQUE, td.MODE_SPEED, td.MODE_PI
TOP_MODES = dict(td.MODES)
KERNEL_DEPENDENCIES = (td,)


# ------------------------------------------------------------------ kernel (see models.base)
@njit(cache=True, inline="always", error_model="numpy")
def string_torque(P, y):
    """Torque the string transmits to the bit (N·m): ``k (φ2 − φ1) + Cs (Ω2 − Ω1)``."""
    return P[K] * y[X] + P[CS] * (y[W2] - y[W1])


@njit(cache=True, inline="always", error_model="numpy")
def stuck_torque(P, tw, tT, y):
    """Torque a stuck bit (Ω1 = 0) must hold (N·m)."""
    return P[K] * y[X] + P[CS] * y[W2]


@njit(cache=True, inline="always", error_model="numpy")
def static_torque(P):
    return _static(P, F0)


@njit(cache=True, inline="always", error_model="numpy")
def hold(P, tw, tT, M, H, t, y, c):
    """The contract's hold: what the stuck bit must hold (N·m)."""
    return stuck_torque(P, tw, tT, y)


@njit(cache=True, inline="always", error_model="numpy")
def limits(P, c):
    """The contract's stuck interval: the static friction limit, either way (N·m)."""
    Ts = static_torque(P)
    return -Ts, Ts


@njit(cache=True, inline="always", error_model="numpy")
def drive_torque(P, y, ts):
    """The top drive's torque (N·m), not in speed mode."""
    return td.drive_torque(P, TD0, y, Z0, y[W2], ts, NTDS)


@njit(cache=True, error_model="numpy")
def top_torque(P, y):
    """Driving torque at the top (N·m): the drive's (models.top_drive), or the speed-mode reaction."""
    if TD == td.V_SPEED:
        return P[C2] * y[W2] + string_torque(P, y)
    return drive_torque(P, y, string_torque(P, y))


@njit(cache=True, error_model="numpy")
def bit_torque(P, tw, tT, mode, y):
    """Friction torque on the bit (N·m) in ``mode`` (stuck: it balances the string)."""
    return contact_torque(P, F0, tw, tT, mode, y[W1], stuck_torque(P, tw, tT, y))


@njit(cache=True, inline="always", error_model="numpy")
def rhs(P, tw, tT, M, H, t, y, D, j):
    mode = M[0]
    ts = string_torque(P, y)
    if mode == STUCK:
        D[j, PHI] = 0.0
        D[j, W1] = 0.0
    else:
        D[j, PHI] = y[W1]
        D[j, W1] = (ts - P[C1] * y[W1] - contact_torque(P, F0, tw, tT, mode, y[W1], 0.0)) / P[J1]
    D[j, X] = y[W2] - y[W1]
    if TD == td.V_SPEED:
        D[j, W2] = 0.0
        return
    td.derivatives(P, TD0, y, Z0, y[W2], ts, D, j, NTDS)
    D[j, W2] = (drive_torque(P, y, ts) - P[C2] * y[W2] - ts) / P[J2]


@njit(cache=True, error_model="numpy")
def outputs(P, tw, tT, M, H, t, y, O, io):
    O[io, 0] = bit_torque(P, tw, tT, M[0], y)
    O[io, 1] = top_torque(P, y)


@njit(cache=True, error_model="numpy")
def scales(P, tw, tT, w_nom, sc):
    k = P[K]
    Ts = static_torque(P)
    sx = max(Ts / k, 1e-12) if Ts > 0 else 1.0
    w_amp = Ts / math.sqrt(k * P[J1]) if Ts > 0 else 0.0
    sw = w_nom if w_nom > 0 else max(w_amp, 1e-9)
    sc[PHI] = sx
    sc[X] = sx
    sc[W1] = sw
    sc[W2] = sw
    td.scales(P, TD0, Ts, sc, Z0, NTDS)
    return math.sqrt(P[J1] / k)


@njit(cache=True, error_model="numpy")
def speed_range(P, tw, tT):
    """Speed mode and controllers that integrate the speed error impose the speed; torque mode:
    STOR = (C1 + C2) Ω + T_dyn(Ω) on [0, |STOR| / (C1 + C2)]; a controller of static gains
    (``linear`` without an integrator) droops: its balance on [0, Ω_ref]."""
    kind = td.steady_kind(P, TD0)
    if TD == td.V_SPEED or kind == td.STEADY_IMPOSED:
        return td.speed(P, TD0), td.speed(P, TD0)
    if kind == td.STEADY_TORQUE:
        return 0.0, abs(P[TD0 + td.T_T]) / max(P[C1] + P[C2], 1e-300)
    return 0.0, abs(td.speed(P, TD0))


@njit(cache=True, error_model="numpy")
def speed_balance(P, tw, tT, w):
    if td.steady_kind(P, TD0) == td.STEADY_TORQUE:
        return P[TD0 + td.T_T] - (P[C1] + P[C2]) * w - dynamic_torque(P, F0, tw, tT, abs(w))
    ts = math.copysign(dynamic_torque(P, F0, tw, tT, abs(w)), w) + P[C1] * w
    ge, gt = td.steady_gains(P, TD0)
    drive = td.saturate(P, TD0, ge * (td.speed(P, TD0) - w) + gt * ts)
    return drive - P[C2] * w - ts


@njit(cache=True, error_model="numpy")
def fill_steady(P, tw, tT, w, y):
    for i in range(NS):
        y[i] = 0.0
    y[W1] = w
    y[W2] = w
    if w != 0.0:
        y[X] = (math.copysign(dynamic_torque(P, F0, tw, tT, abs(w)), w) + P[C1] * w) / P[K]
    if TD != td.V_SPEED:
        ts = string_torque(P, y)
        td.fill_steady(P, TD0, y, Z0, w, ts, P[C2] * w + ts, NTDS)


@njit(cache=True, error_model="numpy")
def impose(P, y):
    if TD == td.V_SPEED:
        y[W2] = td.speed(P, TD0)


@njit(cache=True, error_model="numpy")
def dynamic_states(P, idx):
    idx[0] = X
    idx[1] = W1
    n = 2
    if TD != td.V_SPEED:
        idx[n] = W2
        n += 1
    for i in range(NTDS):
        if td.active_state(P, TD0, i):
            idx[n] = Z0 + i
            n += 1
    return n



@njit(cache=True, error_model="numpy")
def slip_curvature(P, tw, tT, M, ye, sc):
    """The optional contract entry (models.base): ``(L, r)`` bounding the slip dynamics' departure
    from their linearisation at the equilibrium ``ye``, in scale units. The bit's friction is the
    only nonlinearity (in the bit's equation, a function of the bit speed alone):
    ``|g| ≤ ½ sup|T_dyn''| δ² / (J1 sc_Ω1) = L z²`` with δ = sc_Ω1 z, while |z| ≤ r = ½ Ω_e / sc_Ω1
    (the bit speed stays above Ω_e / 2: it slips on, in its mode). None (inf) with a torque or
    rate limit on the drive."""
    if not td.is_linear(P, TD0):
        return math.inf, 0.0
    w = abs(ye[W1])
    m2 = curvature_bound(P, F0, 0.5 * w)
    return 0.5 * m2 * sc[W1] / P[J1], 0.5 * w / sc[W1]


# ------------------------------------------------------------------ declaration
@dataclass(frozen=True)
class DrillString:
    """Lumped 2-DOF torsional drill string (paper eq. 1), SI.

    bit_inertia J1 (kg·m²), top_inertia J2 (kg·m²), stiffness k (N·m/rad), bit_damping C1,
    string_damping Cs, top_damping C2 (N·m·s/rad); top_mode "torque" | "speed" | "pi" | "soft_torque" |
    "z_torque" | "linear" (the controller itself: ``drive``, see stickslip.models.top_drive);
    surface_torque (N·m), surface_speed (rad/s), kp (N·m·s/rad), ki (N·m/rad); friction law;
    stiffness_ratio K_DP/K_BHA (NaN unless built from geometry).
    """

    bit_inertia: float
    top_inertia: float
    stiffness: float
    friction: object
    bit_damping: float = 0.0
    string_damping: float = 0.0
    top_damping: float = 0.0
    top_mode: str = "speed"
    surface_torque: float = 0.0
    surface_speed: float = 0.0
    kp: float = 0.0
    ki: float = 0.0
    stiffness_ratio: float = math.nan
    drive: object = None  # the packed top drive (stickslip.models.top_drive.TopDrive), from a config

    model = "drill_string"

    def __post_init__(self):
        _positive("bit_inertia", self.bit_inertia)
        _positive("stiffness", self.stiffness)
        for field, name in (("damping.bit", "bit_damping"), ("damping.string", "string_damping"),
                            ("damping.top", "top_damping")):
            _positive(field, getattr(self, name), allow_zero=True)
        if self.top_mode not in TOP_MODES:
            raise ConfigError("top_drive.mode", f"must be one of {', '.join(TOP_MODES)}, got {self.top_mode!r}")
        if self.top_mode != "speed" or not np.all(np.isnan(self.top_inertia)):
            _positive("top_drive.inertia", self.top_inertia)  # given in speed mode too: still physical
        if self.top_mode == "pi":
            kp, ki = np.asarray(self.kp, dtype=float), np.asarray(self.ki, dtype=float)
            ok = np.isfinite(kp) & (kp >= 0)
            check("top_drive.kp", ok, lambda: f"PI mode needs kp >= 0, got {first_bad(kp, ok):g}")
            ok = np.isfinite(ki) & (ki > 0)
            check("top_drive.ki", ok, lambda: f"PI mode needs ki > 0, got {first_bad(ki, ok):g}")
        check_friction(self.friction)

    @classmethod
    def from_geometry(cls, pipe: Tube, bha: Tube, *, youngs_modulus: float, poisson_ratio: float,
                      mud_damping_factor: float = 0.0, structural_damping_ratio: float = 0.0, **kw):
        """Build from drill-pipe and BHA geometry (paper eq. 2–5) and material (E in Pa, ν).

        ``mud_damping_factor`` Dr (N·s/rad, per metre of pipe) gives ``C1 = Dr L_DP``;
        ``structural_damping_ratio`` ξ gives ``Cs = 2ξ√(k J1)``. Other keywords go to the constructor.
        """
        _positive("drill_pipe.youngs_modulus", youngs_modulus)
        check_poisson(poisson_ratio)
        G = shear_modulus(youngs_modulus, poisson_ratio)
        k = pipe.torsional_stiffness(G)
        k_bha = bha.torsional_stiffness(G)
        J1 = bha.rotary_inertia
        kw.setdefault("bit_damping", mud_damping_factor * pipe.length)
        kw.setdefault("string_damping", 2.0 * structural_damping_ratio * np.sqrt(k * J1))
        kw.setdefault("stiffness", k)
        kw.setdefault("bit_inertia", J1)
        return cls(stiffness_ratio=k / k_bha, **kw)


SCHEMA = {
    "drill_pipe": {**TUBE, "youngs_modulus": "pressure", "poisson_ratio": "dimensionless"},
    "bha": dict(TUBE),
    "lumped": {"stiffness": "stiffness", "bit_inertia": "inertia"},
    "damping": {"bit": "rotational_damping", "mud_damping_factor": "damping_per_length",
                "string": "rotational_damping", "structural_damping_ratio": "dimensionless",
                "top": "rotational_damping"},
    "top_drive": dict(td.SCHEMA),
    **COMMON,
}


def build(cfg) -> DrillString:
    """The parameter record of a drill-string config (scalars, or arrays over points)."""
    pipe_geo = ("drill_pipe.outer_diameter", "drill_pipe.inner_diameter", "drill_pipe.youngs_modulus",
                "drill_pipe.poisson_ratio")
    bha_geo = tuple(f"bha.{k}" for k in TUBE)
    nu = cfg.get("drill_pipe.poisson_ratio")
    if nu is not None:
        check_poisson(nu)
    G = None
    if cfg.has("drill_pipe.youngs_modulus") or nu is not None:
        E_ = cfg.require("drill_pipe.youngs_modulus")
        _positive("drill_pipe.youngs_modulus", E_)
        G = shear_modulus(E_, cfg.require("drill_pipe.poisson_ratio"))
    pipe = _tube_partial(cfg, "drill_pipe")
    if _either(cfg, "lumped.stiffness", pipe_geo, "stiffness"):
        k = cfg.get("lumped.stiffness")
    else:
        if pipe is None or G is None:
            missing = next(k for k in ("drill_pipe.length", *pipe_geo) if not cfg.has(k))
            raise ConfigError(missing, "missing required value (or give lumped.stiffness)")
        k = _derived("drill_pipe", pipe.torsional_stiffness(G), "torsional stiffness", "N·m/rad")
    bha = _tube(cfg, "bha") if any(cfg.has(k) for k in bha_geo) else None
    if _either(cfg, "lumped.bit_inertia", bha_geo, "bit inertia"):
        J1_ = cfg.get("lumped.bit_inertia")
    else:
        if bha is None:
            raise ConfigError("bha.length", "missing required value (or give lumped.bit_inertia)")
        J1_ = _derived("bha", bha.rotary_inertia, "rotary inertia", "kg·m²")
    ratio = math.nan
    if bha is not None and G is not None and pipe is not None and not cfg.has("lumped.stiffness"):
        k_bha = np.asarray(bha.torsional_stiffness(G), dtype=float)
        with np.errstate(invalid="ignore", divide="ignore"):
            ratio = np.where(np.isfinite(k_bha) & (k_bha > 0), k / k_bha, math.nan)
        ratio = float(ratio) if ratio.ndim == 0 else ratio
    C1_, Cs_ = _damping(cfg, k, J1_)
    mode = cfg.get("top_drive.mode")
    J2_ = cfg.get("top_drive.inertia")
    if J2_ is None:
        J2_ = math.nan if mode == "speed" else cfg.require("top_drive.inertia", f"top_drive.mode = '{mode}'")
    drive = td.build(cfg, _String(cfg, k, J1_, J2_, cfg.get("damping.top", 0.0)))
    kw = dict(top_mode=mode, bit_damping=C1_, string_damping=Cs_, top_damping=cfg.get("damping.top", 0.0),
              drive=drive, surface_torque=drive.entries.get(td.T_T, 0.0),
              surface_speed=drive.entries.get(td.T_W, 0.0), kp=drive.gains.get("kp", 0.0),
              ki=drive.gains.get("ki", 0.0))
    return DrillString(bit_inertia=J1_, top_inertia=J2_, stiffness=k, friction=cfg.friction,
                       stiffness_ratio=ratio, **kw)


class _String:
    """What the top-drive tunings need from the 2-DOF string (lazily: only asked for when used)."""

    def __init__(self, cfg, k, J1_, J2_, C2_):
        self.cfg, self.k, self.J1, self.inertia, self.damping = cfg, k, J1_, J2_, C2_

    def w1(self):
        """The string's one torsional mode with the top held: ω1 = √(k/J1) (rad/s)."""
        return np.sqrt(self.k / self.J1)

    def zeta(self):
        return impedance(self.cfg)


def impedance(cfg):
    """Characteristic impedance ζ = J√(Gρ) of the drill pipe (the top section; N·m·s/rad).

    The 2-DOF model has no wave in it: ζ is that of the pipe its stiffness stands for, from the
    [drill_pipe] geometry and material; a lumped config gives it as ``top_drive.impedance``.
    """
    keys = ("drill_pipe.outer_diameter", "drill_pipe.inner_diameter", "drill_pipe.density",
            "drill_pipe.youngs_modulus", "drill_pipe.poisson_ratio")
    missing = [key for key in keys if not cfg.has(key)]
    if missing:
        if cfg.has("top_drive.impedance"):
            return cfg.get("top_drive.impedance")
        raise ConfigError(missing[0], "needed for the pipe's characteristic impedance ζ = J√(Gρ) (give the "
                                      "drill-pipe geometry and material, or top_drive.impedance)")
    from ..params import polar_moment

    G = shear_modulus(cfg.get("drill_pipe.youngs_modulus"), cfg.get("drill_pipe.poisson_ratio"))
    J = polar_moment(cfg.get("drill_pipe.outer_diameter"), cfg.get("drill_pipe.inner_diameter"))
    return J * np.sqrt(G * cfg.get("drill_pipe.density"))


def _damping(cfg, k, J1_):
    """C1 and Cs, each either lumped or from its factor (C1 = Dr·L_DP, Cs = 2ξ√(k·J1))."""
    if _either(cfg, "damping.bit", ("damping.mud_damping_factor",), "bit damping"):
        C1_ = cfg.get("damping.bit")
    elif cfg.has("damping.mud_damping_factor"):
        L = cfg.require("drill_pipe.length", "C1 = Dr·L_DP needs the drill-pipe length")
        _positive("drill_pipe.length", L)
        C1_ = cfg.get("damping.mud_damping_factor") * L
    else:
        C1_ = 0.0
    if _either(cfg, "damping.string", ("damping.structural_damping_ratio",), "structural damping"):
        Cs_ = cfg.get("damping.string")
    else:
        xi = cfg.get("damping.structural_damping_ratio", 0.0)
        # no ratio, no damping (also where k·J1 is not finite: the record's validation names that field)
        Cs_ = 2.0 * xi * np.sqrt(np.maximum(k * J1_, 0.0)) if xi else 0.0
    return C1_, Cs_


def pack(p: DrillString, n: int):
    """Kernel parameter vectors (n, NP) and friction table of a record (fields scalar or (n,))."""
    P = np.zeros((n, NP))
    P[:, J1] = p.bit_inertia
    P[:, K] = p.stiffness
    P[:, C1] = p.bit_damping
    P[:, CS] = p.string_damping
    P[:, C2] = p.top_damping
    P[:, J2] = p.top_inertia if p.top_mode != "speed" else 1.0
    P[:, TD0:TD0 + td.NTD] = (p.drive or _legacy(p)).block(n)
    P[:, F0:F0 + NF], tw, tT = pack_friction(p.friction, n)
    return P, tw, tT


def kernel(record):
    """The kernel compiled for a record's top drive: its variant (models.top_drive), with only the
    states it needs (see models.base)."""
    tag, constants = (record.drive or _legacy(record)).kernel_constants(Z0)
    return specialise(sys.modules[__name__], tag, constants)


def _legacy(p: DrillString):
    """The top drive of a record built without a config (DrillString(top_mode=...) directly)."""
    return td.legacy(p.top_mode, p.surface_speed, p.surface_torque, p.kp, p.ki)


def variables(p, Y, O):
    return {"bit_angle": Y[:, PHI], "top_angle": Y[:, PHI] + Y[:, X], "twist": Y[:, X], "bit_speed": Y[:, W1],
            "top_speed": Y[:, W2], "bit_torque": O[:, 0], "surface_torque": O[:, 1]}


DATASET_VARIABLES = (
    Variable("bit_angle", "rad", "bit angle φ1"),
    Variable("top_angle", "rad", "top angle φ2"),
    Variable("twist", "rad", "twist φ2 − φ1"),
    Variable("bit_speed", "rad/s", "bit speed Ω1"),
    Variable("top_speed", "rad/s", "top speed Ω2"),
    Variable("bit_torque", "N*m", "friction torque on the bit"),
    Variable("surface_torque", "N*m", "driving torque at the top"),
)


def attrs(p) -> dict:
    out = {"top_mode": p.top_mode}
    for name in ("stiffness", "bit_inertia", "top_inertia", "bit_damping", "string_damping", "top_damping",
                 "stiffness_ratio"):
        v = float(getattr(p, name))
        if not (name == "stiffness_ratio" and math.isnan(v)):
            out[name] = v
    return out


def top_drive_view(cfg) -> dict:
    """The top drive as :mod:`stickslip.control` analyses it (see there). The 2-DOF string has one
    torsional mode with the top held, ``f1 = √(k/J1)/2π``; ζ is that of its drill pipe
    (:func:`impedance`)."""
    p = cfg.params
    P, _, _ = pack(p, 1)
    return {"block": P[0, TD0:TD0 + td.NTD], "inertia": float(p.top_inertia), "damping": float(p.top_damping),
            "impedance": lambda: float(impedance(cfg)),
            "modes": (float(np.sqrt(p.stiffness / p.bit_inertia)) / (2.0 * math.pi),)}


def natural_frequencies(p, top, bit, n):
    """The 2-DOF string's modes in closed form (Hz; :func:`stickslip.natural_frequencies`)."""
    J1, J2, k = float(p.bit_inertia), float(p.top_inertia), float(p.stiffness)
    ki = float(p.ki) if top == "drive" else 0.0  # only the PI drive ties the top to the ground
    if top == "fixed":
        w2 = [] if bit == "fixed" else [k / J1]
    elif bit == "fixed":
        w2 = [(k + ki) / J2]
    elif ki > 0:  # J1 J2 ω⁴ − (k J1 + k J2 + ki J1) ω² + k ki = 0
        b = k * (J1 + J2) + ki * J1
        disc = math.sqrt(b * b - 4.0 * J1 * J2 * k * ki)
        w2 = [(b - disc) / (2 * J1 * J2), (b + disc) / (2 * J1 * J2)]
    else:
        w2 = [k * (1.0 / J1 + 1.0 / J2)]
    return np.sqrt(np.array(w2[:n])) / (2.0 * math.pi)


MODEL = register(Model(
    name="drill_string", kernel=kernel, schema=SCHEMA, build=build, pack=pack,
    states=(Variable("bit_angle", "rad", "bit angle φ1"), Variable("twist", "rad", "twist φ2 − φ1"),
            Variable("bit_speed", "rad/s", "bit speed Ω1"), Variable("top_speed", "rad/s", "top speed Ω2"),
            Variable("speed_error_integral", "rad", "∫(Ω_ref − Ω2) dt (PI mode; controller state 1)"),
            *(Variable(f"controller_state_{i + 2}", "1", f"top-drive controller state {i + 2} (SI)")
              for i in range(td.NZ - 1)),
            Variable("motor_torque", "N*m", "motor torque (rate-limited drive)")),
    outputs=(Variable("bit_torque", "N*m", "friction torque on the bit"),
             Variable("surface_torque", "N*m", "driving torque at the top")),
    variables=variables, dataset_variables=DATASET_VARIABLES, attrs=attrs,
    choices={"top_drive.mode": tuple(TOP_MODES)}, defaults={"top_drive.mode": "speed"},
    speed_key="top_drive.speed", variant_keys=("top_drive.mode", "friction.law"),
    natural_frequencies=natural_frequencies, top_drive_view=top_drive_view, torque_scale=(1e-3, "kN·m"),
))
