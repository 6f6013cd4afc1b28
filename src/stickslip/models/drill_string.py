"""The paper's full-scale 2-DOF torsional drill string (eq. 1, damping matrix in its physical form).

::

    J1 Ω1' = k (φ2 − φ1) + Cs (Ω2 − Ω1) − C1 Ω1 − T_bit
    J2 Ω2' = T_top − C2 Ω2 − k (φ2 − φ1) − Cs (Ω2 − Ω1)

with ``T_top`` = STOR (torque mode), ``kp (Ω_ref − Ω2) + ki ∫(Ω_ref − Ω2)dt`` (PI mode), or Ω2
imposed (speed mode; the surface torque is then the reaction ``C2 Ω2 + k(φ2 − φ1) + Cs(Ω2 − Ω1)``).

State ``y``: bit angle φ1, twist φ2 − φ1 (integrated directly, so the error control sees it), bit
speed Ω1, top speed Ω2, and in PI mode the integrated speed error ∫(Ω_ref − Ω2)dt.
"""

from __future__ import annotations

import math
import sys

import numpy as np
from numba import njit

from .._kernel.codes import STUCK
from .._kernel.friction import NF, dynamic_torque, pack_friction
from .._kernel.friction import static_torque as _static
from ..config import COMMON, TUBE, _derived, _either, _tube, _tube_partial
from ..errors import ConfigError
from ..params import DrillString, _positive, check_poisson, shear_modulus
from . import register
from .base import Model, Variable

# ---- states
PHI, X, W1, W2, E = 0, 1, 2, 3, 4
NS = 5
BIT_ANGLE = PHI
BIT_SPEED = W1
NOUT = 2  # bit torque, surface torque
# ---- parameters
J1, J2, K, C1, CS, C2, TOP, T2, W, KP, KI = range(11)
F0 = 11  # friction block
NP = F0 + NF
TOP_TORQUE, TOP_SPEED, TOP_PI = 0, 1, 2
TOP_MODES = {"torque": TOP_TORQUE, "speed": TOP_SPEED, "pi": TOP_PI}


# ------------------------------------------------------------------ kernel (see models.base)
@njit(cache=True, error_model="numpy")
def string_torque(P, y):
    """Torque the string transmits to the bit (N·m): ``k (φ2 − φ1) + Cs (Ω2 − Ω1)``."""
    return P[K] * y[X] + P[CS] * (y[W2] - y[W1])


@njit(cache=True, error_model="numpy")
def stuck_torque(P, tw, tT, y):
    """Torque a stuck bit (Ω1 = 0) must hold (N·m)."""
    return P[K] * y[X] + P[CS] * y[W2]


@njit(cache=True, error_model="numpy")
def static_torque(P):
    return _static(P, F0)


@njit(cache=True, error_model="numpy")
def top_torque(P, y):
    """Driving torque at the top (N·m): STOR, the PI output, or the speed-mode reaction."""
    top = int(P[TOP])
    if top == TOP_TORQUE:
        return P[T2]
    if top == TOP_PI:
        return P[KP] * (P[W] - y[W2]) + P[KI] * y[E]
    return P[C2] * y[W2] + string_torque(P, y)


@njit(cache=True, error_model="numpy")
def bit_torque(P, tw, tT, mode, y):
    """Friction torque on the bit (N·m) in ``mode`` (stuck: it balances the string)."""
    if mode == STUCK:
        return stuck_torque(P, tw, tT, y)
    s = 1.0 if mode > 0 else -1.0
    return s * dynamic_torque(P, F0, tw, tT, max(s * y[W1], 0.0))


@njit(cache=True, inline="always", error_model="numpy")
def rhs(P, tw, tT, mode, y, D, j):
    ts = string_torque(P, y)
    if mode == STUCK:
        D[j, PHI] = 0.0
        D[j, W1] = 0.0
    else:
        D[j, PHI] = y[W1]
        D[j, W1] = (ts - P[C1] * y[W1] - bit_torque(P, tw, tT, mode, y)) / P[J1]
    D[j, X] = y[W2] - y[W1]
    top = int(P[TOP])
    if top == TOP_SPEED:
        D[j, W2] = 0.0
        D[j, E] = 0.0
        return
    D[j, W2] = (top_torque(P, y) - P[C2] * y[W2] - ts) / P[J2]
    D[j, E] = P[W] - y[W2] if top == TOP_PI else 0.0


@njit(cache=True, error_model="numpy")
def outputs(P, tw, tT, mode, y, O, io):
    O[io, 0] = bit_torque(P, tw, tT, mode, y)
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
    sc[E] = Ts / P[KI] if (int(P[TOP]) == TOP_PI and Ts > 0) else 1.0
    return math.sqrt(P[J1] / k)


@njit(cache=True, error_model="numpy")
def speed_range(P, tw, tT):
    """Speed and PI modes impose the speed; torque mode: STOR = (C1 + C2) Ω + T_dyn(Ω) on
    [0, |STOR| / (C1 + C2)]."""
    if int(P[TOP]) != TOP_TORQUE:
        return P[W], P[W]
    return 0.0, abs(P[T2]) / max(P[C1] + P[C2], 1e-300)


@njit(cache=True, error_model="numpy")
def speed_balance(P, tw, tT, w):
    return P[T2] - (P[C1] + P[C2]) * w - dynamic_torque(P, F0, tw, tT, abs(w))


@njit(cache=True, error_model="numpy")
def fill_steady(P, tw, tT, w, y):
    for i in range(NS):
        y[i] = 0.0
    y[W1] = w
    y[W2] = w
    if w != 0.0:
        y[X] = (math.copysign(dynamic_torque(P, F0, tw, tT, abs(w)), w) + P[C1] * w) / P[K]
    if int(P[TOP]) == TOP_PI:
        y[E] = (P[C2] * w + P[K] * y[X]) / P[KI]


@njit(cache=True, error_model="numpy")
def impose(P, y):
    if int(P[TOP]) == TOP_SPEED:
        y[W2] = P[W]


@njit(cache=True, error_model="numpy")
def dynamic_states(P, idx):
    top = int(P[TOP])
    idx[0] = X
    idx[1] = W1
    n = 2
    if top != TOP_SPEED:
        idx[n] = W2
        n += 1
    if top == TOP_PI:
        idx[n] = E
        n += 1
    return n


# ------------------------------------------------------------------ declaration
SCHEMA = {
    "drill_pipe": {**TUBE, "youngs_modulus": "pressure", "poisson_ratio": "dimensionless"},
    "bha": dict(TUBE),
    "lumped": {"stiffness": "stiffness", "bit_inertia": "inertia"},
    "damping": {"bit": "rotational_damping", "mud_damping_factor": "damping_per_length",
                "string": "rotational_damping", "structural_damping_ratio": "dimensionless",
                "top": "rotational_damping"},
    "top_drive": {"inertia": "inertia", "mode": "choice", "torque": "torque", "speed": "angular_speed",
                  "kp": "gain_torque_per_speed", "ki": "gain_torque_per_angle"},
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
    kw = dict(top_mode=mode, bit_damping=C1_, string_damping=Cs_, top_damping=cfg.get("damping.top", 0.0))
    if mode == "torque":
        kw["surface_torque"] = cfg.require("top_drive.torque", "top_drive.mode = 'torque'")
    else:
        kw["surface_speed"] = cfg.require("top_drive.speed", f"top_drive.mode = '{mode}'")
    if mode == "pi":
        kw["kp"] = cfg.require("top_drive.kp", "top_drive.mode = 'pi'")
        kw["ki"] = cfg.require("top_drive.ki", "top_drive.mode = 'pi'")
    J2_ = cfg.get("top_drive.inertia")
    if J2_ is None:
        J2_ = math.nan if mode == "speed" else cfg.require("top_drive.inertia", f"top_drive.mode = '{mode}'")
    return DrillString(bit_inertia=J1_, top_inertia=J2_, stiffness=k, friction=cfg.friction,
                       stiffness_ratio=ratio, **kw)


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
        Cs_ = 2.0 * cfg.get("damping.structural_damping_ratio", 0.0) * np.sqrt(np.maximum(k * J1_, 0.0))
    return C1_, Cs_


def pack(p: DrillString, n: int):
    """Kernel parameter vectors (n, NP) and friction table of a record (fields scalar or (n,))."""
    P = np.zeros((n, NP))
    P[:, J1] = p.bit_inertia
    P[:, K] = p.stiffness
    P[:, C1] = p.bit_damping
    P[:, CS] = p.string_damping
    P[:, C2] = p.top_damping
    P[:, TOP] = TOP_MODES[p.top_mode]
    P[:, J2] = p.top_inertia if p.top_mode != "speed" else 1.0
    P[:, T2] = p.surface_torque
    P[:, W] = p.surface_speed
    P[:, KP] = p.kp
    P[:, KI] = p.ki
    P[:, F0:F0 + NF], tw, tT = pack_friction(p.friction, n)
    return P, tw, tT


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


MODEL = register(Model(
    name="drill_string", kernel=sys.modules[__name__], schema=SCHEMA, build=build, pack=pack,
    states=(Variable("bit_angle", "rad", "bit angle φ1"), Variable("twist", "rad", "twist φ2 − φ1"),
            Variable("bit_speed", "rad/s", "bit speed Ω1"), Variable("top_speed", "rad/s", "top speed Ω2"),
            Variable("speed_error_integral", "rad", "∫(Ω_ref − Ω2) dt (PI mode)")),
    outputs=(Variable("bit_torque", "N*m", "friction torque on the bit"),
             Variable("surface_torque", "N*m", "driving torque at the top")),
    variables=variables, dataset_variables=DATASET_VARIABLES, attrs=attrs,
    choices={"top_drive.mode": tuple(TOP_MODES)}, defaults={"top_drive.mode": "speed"},
))
