"""The paper's laboratory rig (eq. 8–9): a DC motor drives a rotor through a low-stiffness string.

::

    J1 Ω1' = k (φ2 − φ1) + cs (Ω2 − Ω1) − C1 Ω1 − T_1
    Jm Ω2' = kT i − Cm Ω2 − Tf − k (φ2 − φ1) − cs (Ω2 − Ω1)
    L i'   = V − R i − ke Ω2

State ``y``: rotor angle φ1, twist φ2 − φ1, rotor speed Ω1, motor speed Ω2, armature current i.

Driven by a measured normal force (:mod:`stickslip.models.normal_force`): the kernel is compiled as
the variant ``DRIVEN = 1`` (:func:`kernel`, ``build.specialise``) with a sixth state, the clock
``t``, and the series appended to ``P``; the brake friction is then ``T_dyn(|Ω1|) · N(t)/N_ref``
and the static limit ``T_s · N(t)/N_ref`` (the stick test divides the held torque by ``N(t)/N_ref``
instead, as the engine's static limit is one number). ``DRIVEN = 0`` (this module, no series) is
the autonomous model, its compiled code unchanged.
"""

from __future__ import annotations

import math
import sys
from dataclasses import dataclass

import numpy as np
from numba import njit

from .._kernel.codes import FRICTION, STUCK
from .._kernel.friction import NF, contact_torque, dynamic_torque, pack_friction
from .._kernel.friction import static_torque as _static
from ..config import COMMON
from ..params import _positive, check_friction
from .._kernel.build import specialise
from . import register
from .base import Model, Variable
from . import normal_force as _nf
from .normal_force import D_HEAD, D_M, D_REF, TINY, drive_block

PHI, X, W1, W2, I = 0, 1, 2, 3, 4
CLOCK = 5  # the driven variant's clock (s)
DRIVEN = 0  # 1: the variant driven by a normal-force series (kernel(record) compiles it)
NS = 5 + DRIVEN
NORM_STATES = 5  # the error norm averages over the five physical states (the clock's error is 0)
KERNEL_DEPENDENCIES = (_nf,)  # the drive block's layout constants (part of the engine's cache key)
BIT_ANGLE = PHI
BIT_SPEED = W1
CYCLIC = BIT_ANGLE  # the rotor angle: excluded from the periodicity and stationarity tests
CONTACT_KIND = (FRICTION,)  # one contact: the brake's friction on the rotor, on the rotor speed
CONTACT_VAR = (BIT_SPEED,)
NOUT = 2  # brake torque on the rotor, motor torque kT·i
J1, JM, K, C1, CS, CM, R, L, KE, KT, TF, V = range(12)
F0 = 12
NP = F0 + NF  # the driven variant appends the normal-force block (models.normal_force) from NP on


# ------------------------------------------------------------------ kernel (see models.base)
@njit(cache=True, inline="always", error_model="numpy")
def string_torque(P, y):
    return P[K] * y[X] + P[CS] * (y[W2] - y[W1])


@njit(cache=True, inline="always", error_model="numpy")
def held_torque(P, y):
    """The torque a stuck rotor holds (N·m)."""
    return P[K] * y[X] + P[CS] * y[W2]


@njit(cache=True, inline="always", error_model="numpy")
def force_ratio(P, y):
    """N(t)/N_ref at the clock ``y[CLOCK]`` (driven variant): linear between the samples, end
    values held outside them (binary search in ``P``, no allocation)."""
    m = int(P[NP + D_M])
    a = NP + D_HEAD  # times
    b = a + m  # forces
    t = y[CLOCK]
    if t <= P[a]:
        n = P[b]
    elif t >= P[a + m - 1]:
        n = P[b + m - 1]
    else:
        lo = 0
        hi = m - 1
        while hi - lo > 1:
            mid = (lo + hi) // 2
            if P[a + mid] <= t:
                lo = mid
            else:
                hi = mid
        n = P[b + lo] + (P[b + hi] - P[b + lo]) * (t - P[a + lo]) / (P[a + hi] - P[a + lo])
    return n / P[NP + D_REF]


@njit(cache=True, inline="always", error_model="numpy")
def stuck_torque(P, tw, tT, y):
    if DRIVEN:  # stuck while |held| ≤ T_s·N(t)/N_ref, i.e. |held|/(N(t)/N_ref) ≤ T_s
        return held_torque(P, y) / max(force_ratio(P, y), TINY)
    return P[K] * y[X] + P[CS] * y[W2]


@njit(cache=True, inline="always", error_model="numpy")
def static_torque(P):
    return _static(P, F0)


@njit(cache=True, inline="always", error_model="numpy")
def hold(P, tw, tT, M, H, t, y, c):
    """The contract's hold: what the stuck rotor must hold (N·m; driven: divided by N(t)/N_ref)."""
    return stuck_torque(P, tw, tT, y)


@njit(cache=True, inline="always", error_model="numpy")
def limits(P, c):
    """The contract's stuck interval: the static friction limit, either way (N·m)."""
    Ts = static_torque(P)
    return -Ts, Ts


@njit(cache=True, error_model="numpy")
def bit_torque(P, tw, tT, mode, y):
    if DRIVEN:
        if mode == STUCK:
            return held_torque(P, y)
        return force_ratio(P, y) * contact_torque(P, F0, tw, tT, mode, y[W1], 0.0)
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
        D[j, W1] = (ts - P[C1] * y[W1] - bit_torque(P, tw, tT, mode, y)) / P[J1]
    D[j, X] = y[W2] - y[W1]
    D[j, W2] = (P[KT] * y[I] - P[CM] * y[W2] - ts - P[TF]) / P[JM]
    D[j, I] = (P[V] - P[R] * y[I] - P[KE] * y[W2]) / P[L]
    if DRIVEN:
        D[j, CLOCK] = 1.0


@njit(cache=True, error_model="numpy")
def outputs(P, tw, tT, M, H, t, y, O, io):
    O[io, 0] = bit_torque(P, tw, tT, M[0], y)
    O[io, 1] = P[KT] * y[I]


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
    sc[I] = max(Ts / P[KT], 1e-12) if Ts > 0 else 1.0
    if DRIVEN:
        sc[CLOCK] = math.sqrt(P[J1] / k)
    return math.sqrt(P[J1] / k)


@njit(cache=True, error_model="numpy")
def speed_range(P, tw, tT):
    """kT (V − ke Ω)/R = (C1 + Cm) Ω + Tf + T_dyn(Ω) on [0, V/ke]."""
    return 0.0, P[V] / P[KE]


@njit(cache=True, error_model="numpy")
def speed_balance(P, tw, tT, w):
    return (P[KT] * (P[V] - P[KE] * w) / P[R] - (P[C1] + P[CM]) * w - P[TF]
            - dynamic_torque(P, F0, tw, tT, abs(w)))


@njit(cache=True, error_model="numpy")
def fill_steady(P, tw, tT, w, y):
    y[PHI] = 0.0
    y[W1] = w
    y[W2] = w
    y[X] = (math.copysign(dynamic_torque(P, F0, tw, tT, abs(w)), w) + P[C1] * w) / P[K]
    y[I] = (P[V] - P[KE] * w) / P[R]
    if DRIVEN:
        y[CLOCK] = 0.0


@njit(cache=True, error_model="numpy")
def impose(P, y):
    pass


@njit(cache=True, error_model="numpy")
def dynamic_states(P, idx):
    idx[0] = X
    idx[1] = W1
    idx[2] = W2
    idx[3] = I
    if DRIVEN:  # the clock: its constant rate leaves Newton no equilibrium (no steady-state shortcut)
        idx[4] = CLOCK
        return 5
    return 4


# ------------------------------------------------------------------ declaration
@dataclass(frozen=True)
class TestRig:
    """Laboratory rig (paper eq. 8–9): rotor on a low-stiffness string driven by a DC motor, SI.

    bit_inertia: rotor 1 (kg·m²); top_inertia: motor Jm (kg·m²); stiffness (N·m/rad);
    string_damping (N·m·s/rad); bit_damping: rotor bearings (N·m·s/rad); top_damping: motor Cm
    (N·m·s/rad); resistance R (Ω); inductance L (H); voltage_constant ke (V·s/rad);
    torque_constant kT (N·m/A); friction_torque Tf (N·m, a constant load as in eq. 8); voltage V (V).
    """

    bit_inertia: float
    top_inertia: float
    stiffness: float
    friction: object
    resistance: float
    inductance: float
    voltage_constant: float
    torque_constant: float
    voltage: float
    friction_torque: float = 0.0
    string_damping: float = 0.0
    bit_damping: float = 0.0
    top_damping: float = 0.0
    stiffness_ratio: float = math.nan
    #: a measured normal force driving the brake friction (models.normal_force.NormalForce), or None
    normal_force: object = None

    model = "test_rig"
    __test__ = False  # not a pytest class

    def __post_init__(self):
        for field, name in (("rotor.inertia", "bit_inertia"), ("motor.inertia", "top_inertia"),
                            ("string.stiffness", "stiffness"), ("motor.resistance", "resistance"),
                            ("motor.inductance", "inductance"), ("motor.voltage_constant", "voltage_constant"),
                            ("motor.torque_constant", "torque_constant")):
            _positive(field, getattr(self, name))
        for field, name in (("string.damping", "string_damping"), ("rotor.damping", "bit_damping"),
                            ("motor.damping", "top_damping"), ("motor.friction_torque", "friction_torque")):
            _positive(field, getattr(self, name), allow_zero=True)
        check_friction(self.friction)


SCHEMA = {
    "rotor": {"inertia": "inertia", "damping": "rotational_damping"},
    "string": {"stiffness": "stiffness", "damping": "rotational_damping"},
    "motor": {"inertia": "inertia", "damping": "rotational_damping", "resistance": "resistance",
              "inductance": "inductance", "voltage_constant": "voltage_constant",
              "torque_constant": "torque_constant", "friction_torque": "torque", "voltage": "voltage"},
    **COMMON,
}


def build(cfg) -> TestRig:
    r = cfg.require
    return TestRig(
        bit_inertia=r("rotor.inertia"), top_inertia=r("motor.inertia"), stiffness=r("string.stiffness"),
        friction=cfg.friction, resistance=r("motor.resistance"), inductance=r("motor.inductance"),
        voltage_constant=r("motor.voltage_constant"), torque_constant=r("motor.torque_constant"),
        voltage=r("motor.voltage"), friction_torque=cfg.get("motor.friction_torque", 0.0),
        string_damping=cfg.get("string.damping", 0.0), bit_damping=cfg.get("rotor.damping", 0.0),
        top_damping=cfg.get("motor.damping", 0.0),
    )


def pack(p: TestRig, n: int):
    P = np.zeros((n, NP))
    P[:, J1] = p.bit_inertia
    P[:, JM] = p.top_inertia
    P[:, K] = p.stiffness
    P[:, C1] = p.bit_damping
    P[:, CS] = p.string_damping
    P[:, CM] = p.top_damping
    P[:, R] = p.resistance
    P[:, L] = p.inductance
    P[:, KE] = p.voltage_constant
    P[:, KT] = p.torque_constant
    P[:, TF] = p.friction_torque
    P[:, V] = p.voltage
    P[:, F0:F0 + NF], tw, tT = pack_friction(p.friction, n)
    if p.normal_force is not None:  # the driven variant: the series after the model's parameters
        P = np.hstack([P, np.broadcast_to(drive_block(p.normal_force), (n, D_HEAD + 2 * p.normal_force.times.size))])
    return P, tw, tT


def kernel(record):
    """This module's kernel, or, for a record driven by a normal-force series, its variant
    ``DRIVEN = 1`` with the clock state (compiled once, from this source)."""
    if getattr(record, "normal_force", None) is None:
        return sys.modules[__name__]
    return specialise(sys.modules[__name__], "driven", {"DRIVEN": 1, "NS": 6})


def variables(p, Y, O):
    out = {"bit_angle": Y[:, PHI], "top_angle": Y[:, PHI] + Y[:, X], "twist": Y[:, X], "bit_speed": Y[:, W1],
           "top_speed": Y[:, W2], "bit_torque": O[:, 0], "surface_torque": O[:, 1], "current": Y[:, I]}
    if p.normal_force is not None:  # the driving force at the run's clock
        out["wob"] = p.normal_force.at(Y[:, CLOCK])
    return out


DATASET_VARIABLES = (
    Variable("bit_angle", "rad", "bit angle φ1"),
    Variable("top_angle", "rad", "top angle φ2"),
    Variable("twist", "rad", "twist φ2 − φ1"),
    Variable("bit_speed", "rad/s", "bit speed Ω1"),
    Variable("top_speed", "rad/s", "top speed Ω2"),
    Variable("bit_torque", "N*m", "friction torque on the bit"),
    Variable("surface_torque", "N*m", "driving torque at the top"),
    Variable("current", "A", "armature current"),
    Variable("wob", "N", "brake normal force driving the friction (runs driven by a series)"),
)


def attrs(p) -> dict:
    return {name: float(getattr(p, name)) for name in ("stiffness", "bit_inertia", "top_inertia", "bit_damping",
                                                          "string_damping", "top_damping")}


def with_normal_force(p, series):
    """The record with its brake driven by a measured normal-force series (``DRIVEN = 1``)."""
    import dataclasses

    return dataclasses.replace(p, normal_force=series)


MODEL = register(Model(
    name="test_rig", kernel=kernel, schema=SCHEMA, build=build, pack=pack,
    states=(Variable("rotor_angle", "rad", "rotor angle φ1"), Variable("twist", "rad", "twist φ2 − φ1"),
            Variable("rotor_speed", "rad/s", "rotor speed Ω1"), Variable("motor_speed", "rad/s", "motor speed Ω2"),
            Variable("current", "A", "armature current i")),
    outputs=(Variable("bit_torque", "N*m", "brake torque on the rotor"),
             Variable("surface_torque", "N*m", "motor torque kT·i")),
    variables=variables, dataset_variables=DATASET_VARIABLES, attrs=attrs,
    speed_key="motor.voltage", with_normal_force=with_normal_force,
    plot_labels={"surface_torque": "motor torque kT·i"},
))
