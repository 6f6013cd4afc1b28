"""Bridge from parameter records to the compiled kernel: packing, scales, initial states.

Nothing here is physics of its own: the equilibrium solve calls the kernel's friction law.
"""

from __future__ import annotations

import math

import numpy as np

from ._kernel import layout as L
from ._kernel.friction import dynamic_torque, dynamic_torque_array
from .errors import ConfigError
from .params import Coulomb, DrillString, Pavone, Table

__all__ = ["pack", "settings", "initial_state", "equilibrium", "sliding_torque", "REGIMES", "STATUSES"]

REGIMES = ("steady", "stick-slip", "stuck", "oscillating", "unknown")
STATUSES = ("converged", "not converged", "failed: step size underflow", "failed: too many steps",
            "failed: non-finite state")
_TOP = {"torque": L.TOP_TORQUE, "speed": L.TOP_SPEED, "pi": L.TOP_PI}
_EMPTY_TABLE = (np.zeros(2), np.zeros(2))


def pack(params):
    """``(P, tw, tT)``: the kernel's parameter vector and friction table for a parameter record."""
    P = np.zeros(L.NP)
    P[L.I_J1] = params.bit_inertia
    P[L.I_K] = params.stiffness
    P[L.I_C1] = params.bit_damping
    P[L.I_CS] = params.string_damping
    P[L.I_C2] = params.top_damping
    if isinstance(params, DrillString):
        P[L.I_MODEL] = L.DRILL_STRING
        P[L.I_TOP] = _TOP[params.top_mode]
        P[L.I_J2] = params.top_inertia if params.top_mode != "speed" else 1.0
        P[L.I_T2] = params.surface_torque
        P[L.I_W] = params.surface_speed
        P[L.I_KP] = params.kp
        P[L.I_KI] = params.ki
    else:
        P[L.I_MODEL] = L.TEST_RIG
        P[L.I_TOP] = L.TOP_MOTOR
        P[L.I_J2] = params.top_inertia
        P[L.I_R] = params.resistance
        P[L.I_L] = params.inductance
        P[L.I_KE] = params.voltage_constant
        P[L.I_KT] = params.torque_constant
        P[L.I_TF] = params.friction_torque
        P[L.I_V] = params.voltage
    tw, tT = _pack_friction(params.friction, P)
    return P, tw, tT


def _pack_friction(f, P):
    """Write a friction law into P; return its table (tw, tT)."""
    P[L.I_TS] = f.static_torque
    tw, tT = _EMPTY_TABLE
    if isinstance(f, Coulomb):
        P[L.I_LAW] = L.LAW_COULOMB
        P[L.I_TD] = f.dynamic_torque
    elif isinstance(f, Pavone):
        P[L.I_LAW] = L.LAW_PAVONE
        P[L.I_WR] = f.wob * f.radius
        P[L.I_MUS] = f.static_coefficient
        P[L.I_MUC] = f.dynamic_coefficient
        P[L.I_GAMMA] = f.decay
    elif isinstance(f, Table):
        P[L.I_LAW] = L.LAW_TABLE
        tw, tT = np.asarray(f.speeds, float), np.asarray(f.torques, float)
    return tw, tT


def sliding_torque(friction, speed):
    """Sliding friction torque magnitude (N·m) of a law at bit speeds (rad/s), by the kernel."""
    P = np.zeros(L.NP)
    tw, tT = _pack_friction(friction, P)
    w = np.asarray(speed, dtype=float)
    return dynamic_torque_array(P, tw, tT, np.atleast_1d(w).ravel()).reshape(w.shape)


def nominal_speed(params) -> float:
    """A representative rotation speed (rad/s): the imposed/reference speed or the equilibrium's."""
    if isinstance(params, DrillString) and params.top_mode != "torque":
        return abs(params.surface_speed)
    y = equilibrium(params, strict=False)
    return abs(y[L.S_W2]) if y is not None else 0.0


def settings(params, *, rtol=1e-8, steady_tolerance=1e-6, stop=False, max_steps=20_000_000):
    """The kernel's settings vector ``G`` (time and state scales derived from the parameters)."""
    J1, k = params.bit_inertia, params.stiffness
    tau = math.sqrt(J1 / k)
    Ts = params.friction.static_torque
    w_amp = Ts / math.sqrt(k * J1) if Ts > 0 else 0.0
    w_nom = nominal_speed(params)
    G = np.zeros(L.NG)
    G[L.G_RTOL] = rtol
    G[L.G_TAU] = tau
    G[L.G_SETTLE] = 4.0 * math.pi * tau
    G[L.G_SSTOL] = steady_tolerance
    G[L.G_STOP] = 1.0 if stop else 0.0
    G[L.G_MAXSTEPS] = max_steps
    G[L.G_SX] = max(Ts / k, 1e-12) if Ts > 0 else 1.0
    G[L.G_SW] = w_nom if w_nom > 0 else max(w_amp, 1e-9)
    if isinstance(params, DrillString):
        G[L.G_SE] = (Ts / params.ki) if (params.top_mode == "pi" and Ts > 0) else 1.0
    else:
        G[L.G_SE] = max(Ts / params.torque_constant, 1e-12) if Ts > 0 else 1.0
    return G


def _sliding_torque(params, w):
    P, tw, tT = pack(params)
    return dynamic_torque(P, tw, tT, abs(w))


def equilibrium(params, *, strict=True):
    """State of steady rotation at the operating point (Ω1 = Ω2), or of the stuck rest state.

    Torque balance with the bit sliding at Ω > 0: ``k·twist = T_dyn(Ω) + C1 Ω``, plus for the top
    (torque mode) ``STOR = (C1 + C2) Ω + T_dyn(Ω)``, (PI) ``ki ∫e = C2 Ω + k·twist``, (rig)
    ``kT (V − ke Ω)/R = (C1 + Cm) Ω + Tf + T_dyn(Ω)``. Where the balance has several roots the
    fastest (the physically stable branch in these models) is taken; with none, the bit is stuck.
    Returns the state vector, or None (``strict=False``) if no steady rotation exists.
    """
    from scipy.optimize import brentq

    P, tw, tT = pack(params)
    y = np.zeros(L.NS)
    C1, k = params.bit_damping, params.stiffness
    if isinstance(params, DrillString) and params.top_mode in ("speed", "pi"):
        w = params.surface_speed
        y[L.S_W1] = y[L.S_W2] = w
        y[L.S_X] = (math.copysign(dynamic_torque(P, tw, tT, abs(w)), w) + C1 * w) / k if w != 0 else 0.0
        if params.top_mode == "pi":
            y[L.S_E] = (params.top_damping * w + k * y[L.S_X]) / params.ki
        return y
    if isinstance(params, DrillString):
        def balance(w):
            return (params.surface_torque - (C1 + params.top_damping) * w
                    - dynamic_torque_array(P, tw, tT, np.atleast_1d(np.asarray(w, float))))
        w_hi = abs(params.surface_torque) / max(C1 + params.top_damping, 1e-300)
    else:
        R, ke, kT = params.resistance, params.voltage_constant, params.torque_constant

        def balance(w):
            return (kT * (params.voltage - ke * w) / R - (C1 + params.top_damping) * w - params.friction_torque
                    - dynamic_torque_array(P, tw, tT, np.atleast_1d(np.asarray(w, float))))
        w_hi = params.voltage / ke
    root = _largest_root(balance, w_hi, brentq)
    if root is None:
        if strict:
            raise ConfigError("simulation.initial", "'equilibrium' asked for, but no steady rotation exists at this operating point")
        return None
    y[L.S_W1] = y[L.S_W2] = root
    y[L.S_X] = (dynamic_torque(P, tw, tT, root) + C1 * root) / k
    if not isinstance(params, DrillString):
        y[L.S_E] = (params.voltage - params.voltage_constant * root) / params.resistance
    return y


def _largest_root(f, w_hi, brentq, n=2000):
    if not (w_hi > 0 and math.isfinite(w_hi)):
        return None
    w = np.linspace(0.0, w_hi, n)
    v = f(w)
    idx = np.nonzero(np.sign(v[:-1]) * np.sign(v[1:]) <= 0)[0]
    idx = [i for i in idx if not (v[i] == 0 and i == 0)]
    if not idx:
        return None
    i = idx[-1]
    if v[i + 1] == 0:
        return float(w[i + 1])
    return float(brentq(lambda x: float(f(x)[0]), w[i], w[i + 1], xtol=1e-14, rtol=1e-14))


def initial_state(params, initial: str = "rest"):
    """``(y0, mode0)`` for ``initial`` = "rest" (zero angles and speeds; an imposed top speed
    starts at its value) or "equilibrium" (steady rotation at the operating point)."""
    if initial == "equilibrium":
        return equilibrium(params), L.AUTO
    if initial != "rest":
        raise ConfigError("simulation.initial", f"must be 'rest' or 'equilibrium', got {initial!r}")
    y = np.zeros(L.NS)
    if isinstance(params, DrillString) and params.top_mode == "speed":
        y[L.S_W2] = params.surface_speed
    return y, L.AUTO
