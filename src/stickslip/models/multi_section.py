"""Multi-section drill strings as N-element torsional models (lumped-mass finite elements).

The string, from the top down, is any number of sections (drill pipe, heavy-weight pipe, collars),
each a uniform tube. It is cut into N two-node torsion elements whose ends fall on section ends.
Element e (between nodes e and e+1, length l_e) has stiffness ``k_e = G_e I_e / l_e`` and inertia
``ρ_e I_e l_e``; the mass is **lumped**, half of each element's inertia on each of its nodes, with the
top-drive inertia on node 0 and the bit inertia on node N (docs/multi_section.md says why lumped)::

    J_i ω_i' = τ_{i−1} − τ_i − d_i ω_i − T_wall,i(ω_i)  (+ T_top at i = 0, − C_bit ω_N − T_bit at i = N)
    τ_e = k_e x_e + c_e (ω_e − ω_{e+1}),   x_e' = ω_e − ω_{e+1}

with ``d_i`` the mud damping of the string lumped on node i, ``c_e = β k_e`` the structural damping
(stiffness proportional, ``β = 2ξ/ω1`` so that the first mode has the damping ratio ξ), and
``T_wall`` the regularised Coulomb contact with the borehole wall. The bit is exact: stuck/slipping
modes switched at located events by the engine, with the friction laws of :mod:`.._kernel.friction`.

State ``y`` (NS = 2N + 3): bit angle, the N element twists x_e (top down), the N + 1 node speeds
ω_0 (top) … ω_N (bit), and the PI integral ∫(Ω_ref − ω_0)dt. The state count depends on N, so the
model declares its kernel per element count (:func:`kernel`, see :mod:`.base`); the compiled functions
below read N from ``P``. One engine is compiled (and cached) per element count.
"""

from __future__ import annotations

import functools
import hashlib
import inspect
import math
import sys
import types

import numpy as np
from numba import njit

from .._kernel.codes import STUCK
from .._kernel.friction import NF, contact_torque, dynamic_torque, pack_friction
from .._kernel.friction import static_torque as _static
from . import register
from ._multi_section_build import SCHEMA, MultiSection, build
from .base import Model, Variable

# ---- scalar parameters; then the top-drive block, the friction block and the per-node/element arrays
NEL, C_BIT, EPS, TAU, TREF, KTOT, JB, CSUM, TSMIN = range(9)
TD0 = 9  # top-drive block: mode, damping, torque, speed, kp, ki
TD_MODE, TD_C, TD_T, TD_W, TD_KP, TD_KI = range(6)
F0 = TD0 + 6
A0 = F0 + NF  # start of the arrays
TOP_TORQUE, TOP_SPEED, TOP_PI = 0, 1, 2
TOP_MODES = {"torque": TOP_TORQUE, "speed": TOP_SPEED, "pi": TOP_PI}
NOUT = 2  # bit torque, surface torque
BIT_ANGLE = 0


def offsets(n):
    """Offsets in ``P`` of the node inertias (n+1), element stiffnesses (n), element dampings (n),
    node mud dampings (n+1), node wall static and dynamic torques (n+1 each); and NP."""
    oj = A0
    ok = oj + n + 1
    oc = ok + n
    od = oc + n
    os_ = od + n + 1
    odyn = os_ + n + 1
    return oj, ok, oc, od, os_, odyn, odyn + n + 1


# ------------------------------------------------------------------ kernel (see models.base)
@njit(cache=True, inline="always", error_model="numpy")
def _layout(P):
    n = int(P[NEL])
    return n, A0, A0 + n + 1, A0 + 2 * n + 1, A0 + 3 * n + 1, A0 + 4 * n + 2, A0 + 5 * n + 3


@njit(cache=True, error_model="numpy")
def wall_torque(ts, td, eps, w):
    """Regularised Coulomb wall torque on a node at speed w (N·m, opposing w): rises linearly to the
    static limit ``ts`` at |w| = eps, falls linearly to the dynamic ``td`` at 2·eps, then stays."""
    if ts == 0.0:
        return 0.0
    v = abs(w)
    if v < eps:
        m = ts * v / eps
    elif v < 2.0 * eps:
        m = ts + (td - ts) * (v - eps) / eps
    else:
        m = td
    return m if w > 0.0 else -m


@njit(cache=True, error_model="numpy")
def drive_torque(P, o, w_top, e):
    """Top-drive torque (N·m) in torque or PI mode (block at offset ``o``; a shared component's
    contract: mode, damping, torque, speed, kp, ki), net of the drive's own viscous damping."""
    if int(P[o + TD_MODE]) == TOP_TORQUE:
        return P[o + TD_T] - P[o + TD_C] * w_top
    return P[o + TD_KP] * (P[o + TD_W] - w_top) + P[o + TD_KI] * e - P[o + TD_C] * w_top


@njit(cache=True, inline="always", error_model="numpy")
def static_torque(P):
    """The bit's static limit (N·m), never below ``P[TSMIN]`` (1e-12 of the torque scale, at least
    1e-9 N·m): with a zero limit (bit off bottom) a stuck bit under zero torque would break away and
    re-stick at the same instant, for ever; the floor lets it break away once its torque grows."""
    return max(_static(P, F0), P[TSMIN])


@njit(cache=True, inline="always", error_model="numpy")
def stuck_torque(P, tw, tT, y):
    """Torque a stuck bit must hold (N·m): the last element's at ω_N = 0."""
    n, oj, ok, oc, od, os_, odyn = _layout(P)
    return P[ok + n - 1] * y[n] + P[oc + n - 1] * y[2 * n]


@njit(cache=True, error_model="numpy")
def bit_torque(P, tw, tT, mode, y):
    return contact_torque(P, F0, tw, tT, mode, y[2 * int(P[NEL]) + 1], stuck_torque(P, tw, tT, y))


@njit(cache=True, inline="always", error_model="numpy")
def rhs(P, tw, tT, mode, y, D, j):
    n, oj, ok, oc, od, os_, odyn = _layout(P)
    w0 = n + 1
    eps = P[EPS]
    top = int(P[TD0 + TD_MODE])
    tau_above = 0.0
    for i in range(n + 1):
        wi = y[w0 + i]
        net = tau_above - P[od + i] * wi - wall_torque(P[os_ + i], P[odyn + i], eps, wi)
        if i < n:
            te = P[ok + i] * y[1 + i] + P[oc + i] * (wi - y[w0 + i + 1])
            net -= te
            D[j, 1 + i] = wi - y[w0 + i + 1]
            tau_above = te
        if i == 0:
            if top == TOP_SPEED:
                D[j, w0] = 0.0
                continue
            net += drive_torque(P, TD0, wi, y[2 * n + 2])
        if i == n:
            if mode == STUCK:
                D[j, w0 + n] = 0.0
                continue
            net -= P[C_BIT] * wi + bit_torque(P, tw, tT, mode, y)
        D[j, w0 + i] = net / P[oj + i]
    D[j, 0] = 0.0 if mode == STUCK else y[w0 + n]
    D[j, 2 * n + 2] = P[TD0 + TD_W] - y[w0] if top == TOP_PI else 0.0


@njit(cache=True, error_model="numpy")
def surface_torque(P, y):
    """Driving torque at the top (N·m): the drive's, or in speed mode the reaction that holds ω_0."""
    n, oj, ok, oc, od, os_, odyn = _layout(P)
    w = y[n + 1]
    if int(P[TD0 + TD_MODE]) != TOP_SPEED:
        return drive_torque(P, TD0, w, y[2 * n + 2]) + P[TD0 + TD_C] * w
    te = P[ok] * y[1] + P[oc] * (w - y[n + 2])
    return te + (P[od] + P[TD0 + TD_C]) * w + wall_torque(P[os_], P[odyn], P[EPS], w)


@njit(cache=True, error_model="numpy")
def outputs(P, tw, tT, mode, y, O, io):
    O[io, 0] = bit_torque(P, tw, tT, mode, y)
    O[io, 1] = surface_torque(P, y)


@njit(cache=True, error_model="numpy")
def scales(P, tw, tT, w_nom, sc):
    n, oj, ok, oc, od, os_, odyn = _layout(P)
    tr = P[TREF]
    sc[0] = tr / P[KTOT] if tr > 0 else 1.0
    for e in range(n):
        sc[1 + e] = max(tr / P[ok + e], 1e-12) if tr > 0 else 1.0
    w_amp = tr / math.sqrt(P[KTOT] * P[JB]) if tr > 0 else 0.0
    sw = w_nom if w_nom > 0 else max(w_amp, 1e-9)
    for i in range(n + 1):
        sc[n + 1 + i] = sw
    pi = int(P[TD0 + TD_MODE]) == TOP_PI
    sc[2 * n + 2] = tr / P[TD0 + TD_KI] if (pi and tr > 0) else 1.0
    return P[TAU]


@njit(cache=True, error_model="numpy")
def speed_range(P, tw, tT):
    if int(P[TD0 + TD_MODE]) != TOP_TORQUE:
        return P[TD0 + TD_W], P[TD0 + TD_W]
    return 0.0, abs(P[TD0 + TD_T]) / max(P[CSUM], 1e-300)


@njit(cache=True, error_model="numpy")
def speed_balance(P, tw, tT, w):
    n, oj, ok, oc, od, os_, odyn = _layout(P)
    wall = 0.0
    for i in range(n + 1):
        wall += wall_torque(P[os_ + i], P[odyn + i], P[EPS], w)
    return P[TD0 + TD_T] - P[CSUM] * w - dynamic_torque(P, F0, tw, tT, abs(w)) - wall


@njit(cache=True, error_model="numpy")
def fill_steady(P, tw, tT, w, y):
    """Steady rotation at w: every node at w, each element carrying what lies below it."""
    n, oj, ok, oc, od, os_, odyn = _layout(P)
    for i in range(2 * n + 3):
        y[i] = 0.0
    for i in range(n + 1):
        y[n + 1 + i] = w
    tau = (math.copysign(dynamic_torque(P, F0, tw, tT, abs(w)), w) if w != 0.0 else 0.0) + P[C_BIT] * w
    for i in range(n, 0, -1):
        tau += P[od + i] * w + wall_torque(P[os_ + i], P[odyn + i], P[EPS], w)
        y[i] = tau / P[ok + i - 1]
    if int(P[TD0 + TD_MODE]) == TOP_PI:
        top = tau + (P[od] + P[TD0 + TD_C]) * w + wall_torque(P[os_], P[odyn], P[EPS], w)
        y[2 * n + 2] = top / P[TD0 + TD_KI]


@njit(cache=True, error_model="numpy")
def impose(P, y):
    if int(P[TD0 + TD_MODE]) == TOP_SPEED:
        y[int(P[NEL]) + 1] = P[TD0 + TD_W]


@njit(cache=True, error_model="numpy")
def dynamic_states(P, idx):
    n = int(P[NEL])
    top = int(P[TD0 + TD_MODE])
    m = 0
    for i in range(1, 2 * n + 2):
        if i == n + 1 and top == TOP_SPEED:
            continue
        idx[m] = i
        m += 1
    if top == TOP_PI:
        idx[m] = 2 * n + 2
        m += 1
    return m


_FUNCTIONS = ("rhs", "stuck_torque", "static_torque", "outputs", "scales", "speed_balance", "speed_range",
              "fill_steady", "impose", "dynamic_states")


@functools.lru_cache(maxsize=None)
def kernel_module(n: int):
    """The kernel module of an n-element string: the constants for its size, and the functions above."""
    mod = types.ModuleType(f"{__name__}_n{n}")
    mod.NS, mod.NOUT, mod.BIT_ANGLE, mod.BIT_SPEED = 2 * n + 3, NOUT, BIT_ANGLE, 2 * n + 1
    for name in _FUNCTIONS:
        setattr(mod, name, globals()[name])
    text = inspect.getsource(sys.modules[__name__])  # the kernel's part only (Python-side edits keep the cache)
    text = text[text.index("# ---- scalar parameters"):text.index("# ---------------------------------------------------------"
                                                                   "--------- declaration")]
    mod.__kernel_source__ = f"# n = {n}\n# {hashlib.sha256(text.encode()).hexdigest()}\n"
    sys.modules[mod.__name__] = mod
    return mod


def kernel(record):
    """The kernel module for a record's element count (see :mod:`.base`)."""
    return kernel_module(int(record.elements))


# ------------------------------------------------------------------ declaration
def pack(p: MultiSection, n: int):
    """Kernel parameter vectors (n, NP) and friction table of a record (fields scalar or over points)."""
    ne = int(p.elements)
    oj, ok, oc, od, os_, odyn, NP = offsets(ne)
    P = np.zeros((n, NP))
    P[:, NEL] = ne
    P[:, C_BIT] = p.bit_damping
    P[:, EPS] = p.regularization_speed
    P[:, TAU] = p.time_scale
    P[:, TREF] = np.maximum(p.friction.static_torque, np.sum(p.wall_static, axis=-1))
    P[:, TSMIN] = np.maximum(1e-12 * P[:, TREF], 1e-9)
    P[:, KTOT] = p.series_stiffness
    P[:, JB] = np.sum(p.node_inertia[..., 1:], axis=-1)
    P[:, CSUM] = p.bit_damping + p.top_damping + np.sum(p.mud_damping, axis=-1)
    P[:, TD0 + TD_MODE] = TOP_MODES[p.top_mode]
    P[:, TD0 + TD_C] = p.top_damping
    P[:, TD0 + TD_T] = p.surface_torque
    P[:, TD0 + TD_W] = p.surface_speed
    P[:, TD0 + TD_KP] = p.kp
    P[:, TD0 + TD_KI] = p.ki
    P[:, F0:F0 + NF], tw, tT = pack_friction(p.friction, n)
    J = np.array(p.node_inertia, dtype=float)
    if p.top_mode == "speed":
        J[..., 0] = np.where(np.isfinite(J[..., 0]) & (J[..., 0] > 0), J[..., 0], 1.0)  # never divided by
    for off, arr in ((oj, J), (ok, p.stiffness), (oc, p.structural_damping), (od, p.mud_damping),
                     (os_, p.wall_static), (odyn, p.wall_dynamic)):
        m = np.shape(arr)[-1]
        P[:, off:off + m] = arr
    return P, tw, tT


def variables(p, Y, O):
    """Bit and top variables as the 2-DOF model's, and along the string (``depth``): node angle,
    speed and string torque (at a node, the mean of the element torques on its two sides)."""
    n = int(p.elements)
    x = Y[:, 1:n + 1]
    w = Y[:, n + 1:2 * n + 2]
    below = np.concatenate([np.cumsum(x[:, ::-1], axis=1)[:, ::-1], np.zeros((len(Y), 1))], axis=1)
    angle = Y[:, :1] + below
    te = np.asarray(p.stiffness) * x + np.asarray(p.structural_damping) * (w[:, :-1] - w[:, 1:])
    tq = np.empty_like(w)
    tq[:, 0] = te[:, 0]
    tq[:, -1] = te[:, -1]
    tq[:, 1:-1] = 0.5 * (te[:, 1:] + te[:, :-1])
    return {"bit_angle": Y[:, 0], "top_angle": angle[:, 0], "twist": below[:, 0], "bit_speed": w[:, -1],
            "top_speed": w[:, 0], "bit_torque": O[:, 0], "surface_torque": O[:, 1], "string_angle": angle,
            "string_speed": w, "string_torque": tq}


DATASET_VARIABLES = (
    Variable("bit_angle", "rad", "bit angle"),
    Variable("top_angle", "rad", "top angle"),
    Variable("twist", "rad", "total twist, top angle − bit angle"),
    Variable("bit_speed", "rad/s", "bit speed"),
    Variable("top_speed", "rad/s", "top speed"),
    Variable("bit_torque", "N*m", "friction torque on the bit"),
    Variable("surface_torque", "N*m", "driving torque at the top"),
    Variable("string_angle", "rad", "angle along the string"),
    Variable("string_speed", "rad/s", "speed along the string"),
    Variable("string_torque", "N*m", "torque along the string"),
)


def coords(p):
    return {"depth": (p.depth, "m", "measured depth of the node")}


def attrs(p) -> dict:
    out = {"top_mode": p.top_mode, "elements": int(p.elements), "sections": ", ".join(p.names)}
    for name in ("series_stiffness", "first_mode", "wave_time", "bit_damping", "top_damping",
                 "regularization_speed"):
        out[name] = float(np.ravel(getattr(p, name))[0])
    out["string_length"] = float(p.depth[-1])
    return out


MODEL = register(Model(
    name="multi_section", kernel=kernel, schema=SCHEMA, build=build, pack=pack,
    states=(Variable("bit_angle", "rad", "bit angle"), Variable("twist", "rad", "element twists x_e (top down)"),
            Variable("speed", "rad/s", "node speeds ω_0 (top) … ω_N (bit)"),
            Variable("speed_error_integral", "rad", "∫(Ω_ref − ω_0) dt (PI mode)")),
    outputs=(Variable("bit_torque", "N*m", "friction torque on the bit"),
             Variable("surface_torque", "N*m", "driving torque at the top")),
    variables=variables, dataset_variables=DATASET_VARIABLES, attrs=attrs, coords=coords,
    choices={"top_drive.mode": tuple(TOP_MODES)}, defaults={"top_drive.mode": "speed"}, lists=("section",),
))
__all__ = ["MODEL", "kernel", "kernel_module", "offsets", "pack"]
