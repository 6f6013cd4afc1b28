"""Multi-section drill strings as N-element torsional models (lumped-mass finite elements).

The string, from the top down, is any number of sections (drill pipe, heavy-weight pipe, collars),
each a uniform tube. It is cut into N two-node torsion elements whose ends fall on section ends.
Element e (between nodes e and e+1, length l_e) has stiffness ``k_e = G_e I_e / l_e`` and inertia
``ρ_e I_e l_e``; the mass is **lumped**, half of each element's inertia on each of its nodes, with the
top-drive inertia on node 0 and the bit inertia on node N (docs/multi_section.md says why lumped)::

    J_i ω_i' = τ_{i−1} − τ_i − d_i ω_i − T_wall,i(ω_i)  (+ T_drive − C_top ω_0 at i = 0,
                                                          − C_bit ω_N − T_bit at i = N)
    τ_e = k_e x_e + c_e (ω_e − ω_{e+1}),   x_e' = ω_e − ω_{e+1}

with ``d_i`` the mud damping of the string lumped on node i, ``c_e = β k_e`` the structural damping
(stiffness proportional, ``β = 2ξ/ω1`` so that the first mode has the damping ratio ξ), and
``T_wall`` the regularised Coulomb contact with the borehole wall. The bit is exact: stuck/slipping
modes switched at located events by the engine, with the friction laws of :mod:`.._kernel.friction`.
The bit node's own wall contact is no regularised band but part of the bit's exact law: its static
limit is added to the bit's static limit, its sliding torque to the bit's sliding torque (two
Coulomb contacts on one node stick and slip together), so ``T_wall,N = 0`` above.

The top drive is the shared component :mod:`.top_drive` (every mode: speed, torque, pi,
soft_torque, z_torque, linear; max_torque, max_torque_rate), exactly as in the 2-DOF model: it sees
the top speed ω_0 and the first element's torque ``τ_0`` (the torque the string takes from the
drive) and gives ``T_drive``; in speed mode ω_0 is held at the set point and the surface torque is
the reaction ``τ_0 + (d_0 + C_top) ω_0 + T_wall,0``.

State ``y``: bit angle, the N element twists x_e (top down), the N + 1 node speeds ω_0 (top) … ω_N
(bit), then the top drive's states at ``Z0 = 2N + 2`` (NTDS of them: 0 in speed and torque mode, 1
for a PI or SoftTorque without rate limit, the PI integral ∫(Ω_ref − ω_0)dt, else
``top_drive.NSTATES``). NS = 2N + 2 + NTDS. The kernel below is written once against the module
constants ``TD`` (the top drive's variant), ``NTDS`` and ``NS``; :func:`kernel` compiles one variant
per (element count, top-drive variant) with ``build.specialise`` (the functions read N from ``P``),
each compiled once and cached by numba.
"""

from __future__ import annotations

import math
import sys

import numpy as np
from numba import njit

from .._kernel.build import specialise
from .._kernel.codes import FRICTION, STUCK
from .._kernel.friction import NF, contact_torque, dynamic_torque, pack_friction
from .._kernel.friction import static_torque as _static
from . import register
from . import top_drive as td
from ._multi_section_build import SCHEMA, MultiSection, build
from .base import Model, Variable

# ---- scalar parameters; then the top-drive block, the friction block and the per-node/element arrays
NEL, C_BIT, EPS, TAU, TREF, KTOT, JB, CSUM, TSMIN, C_TOP, WS_BIT, WD_BIT = range(12)
TD0 = 12  # top-drive block (models.top_drive)
F0 = TD0 + td.NTD
A0 = F0 + NF  # start of the arrays
TOP_TORQUE, TOP_SPEED, TOP_PI = td.MODE_TORQUE, td.MODE_SPEED, td.MODE_PI
TOP_MODES = dict(td.MODES)
NOUT = 2  # bit torque, surface torque
BIT_ANGLE = 0
KERNEL_DEPENDENCIES = (td,)
# ---- the top drive's compiled variant (models.top_drive): this file is the full one; kernel()
# compiles the variant each record needs (build.specialise), overriding TD, NTDS, NS, BIT_SPEED and
# NORM_STATES for its element count (NS and BIT_SPEED below are those of one element)
TD = td.V_FULL
NTDS = td.VARIANT_STATES[TD]  # the top drive's states allocated
NS = 2 * 1 + 2 + NTDS
BIT_SPEED = 2 * 1 + 1
NORM_STATES = 2 * 1 + 3  # the error norm's average: over 2N + 3 states, as before the shared drive
CYCLIC = BIT_ANGLE  # the bit angle: excluded from the periodicity and stationarity tests
CONTACT_KIND = (FRICTION,)  # one contact: the bit node's friction, on the bit speed (the walls'
CONTACT_VAR = (BIT_SPEED,)  # contacts are regularised); kernel() overrides CONTACT_VAR with BIT_SPEED


def offsets(n):
    """Offsets in ``P`` of the node inertias (n+1), element stiffnesses (n), element dampings (n),
    node mud dampings (n+1), node wall static and dynamic torques (n+1 each: the regularised contact;
    the bit node's entries are 0, its contact is the bit's, ``P[WS_BIT]`` and ``P[WD_BIT]``); and NP."""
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
def wall_torque(ts, td_, eps, w):
    """Regularised Coulomb wall torque on a node at speed w (N·m, opposing w): rises linearly to the
    static limit ``ts`` at |w| = eps, falls linearly to the dynamic ``td_`` at 2·eps, then stays."""
    if ts == 0.0:
        return 0.0
    v = abs(w)
    if v < eps:
        m = ts * v / eps
    elif v < 2.0 * eps:
        m = ts + (td_ - ts) * (v - eps) / eps
    else:
        m = td_
    return m if w > 0.0 else -m


@njit(cache=True, inline="always", error_model="numpy")
def top_string_torque(P, y):
    """τ_0 (N·m): the first element's torque, the torque the string takes from the drive."""
    n = int(P[NEL])
    return P[A0 + n + 1] * y[1] + P[A0 + 2 * n + 1] * (y[n + 1] - y[n + 2])


@njit(cache=True, inline="always", error_model="numpy")
def drive_torque(P, y, ts):
    """The top drive's torque (N·m), not in speed mode (models.top_drive; states at Z0 = 2N + 2)."""
    n = int(P[NEL])
    return td.drive_torque(P, TD0, y, 2 * n + 2, y[n + 1], ts, NTDS)


@njit(cache=True, inline="always", error_model="numpy")
def static_torque(P):
    """The bit node's static limit (N·m): the bit's plus the static wall contact of the bit node
    (``P[WS_BIT]``), never below ``P[TSMIN]`` (1e-12 of the torque scale, at least 1e-9 N·m): with a
    zero limit (bit off bottom) a stuck bit under zero torque would break away and re-stick at the
    same instant, for ever; the floor lets it break away once its torque grows."""
    return max(_static(P, F0) + P[WS_BIT], P[TSMIN])


@njit(cache=True, inline="always", error_model="numpy")
def stuck_torque(P, tw, tT, y):
    """Torque a stuck bit must hold (N·m): the last element's at ω_N = 0."""
    n, oj, ok, oc, od, os_, odyn = _layout(P)
    return P[ok + n - 1] * y[n] + P[oc + n - 1] * y[2 * n]


@njit(cache=True, inline="always", error_model="numpy")
def hold(P, tw, tT, M, H, t, y, c):
    """The contract's hold: what the stuck bit node must hold (N·m)."""
    return stuck_torque(P, tw, tT, y)


@njit(cache=True, inline="always", error_model="numpy")
def limits(P, c):
    """The contract's stuck interval: the bit node's static limit, either way (N·m)."""
    Ts = static_torque(P)
    return -Ts, Ts


@njit(cache=True, error_model="numpy")
def node_friction(P, tw, tT, mode, y):
    """Friction torque on the bit node (N·m): stuck, the torque it holds; slipping in direction s, the
    bit's law plus the bit node's sliding wall contact, ``s · (T_dyn(|ω_N|) + P[WD_BIT])``."""
    t = contact_torque(P, F0, tw, tT, mode, y[2 * int(P[NEL]) + 1], stuck_torque(P, tw, tT, y))
    if mode != STUCK and P[WD_BIT] != 0.0:
        t += P[WD_BIT] if mode > 0 else -P[WD_BIT]
    return t


@njit(cache=True, error_model="numpy")
def bit_torque(P, tw, tT, mode, y):
    """The bit's own share of the bit node's friction (N·m): slipping, its law; stuck, the held torque
    shared with the bit node's wall contact in proportion to their static limits."""
    held = stuck_torque(P, tw, tT, y)
    if mode == STUCK and P[WS_BIT] > 0.0:
        ts = _static(P, F0)
        return held * ts / (ts + P[WS_BIT])
    return contact_torque(P, F0, tw, tT, mode, y[2 * int(P[NEL]) + 1], held)


@njit(cache=True, inline="always", error_model="numpy")
def _bit_sliding(P, tw, tT, w):
    """The bit node's friction in steady rotation at w ≠ 0 (N·m, signed), 0 at w = 0."""
    return math.copysign(dynamic_torque(P, F0, tw, tT, abs(w)) + P[WD_BIT], w) if w != 0.0 else 0.0


@njit(cache=True, inline="always", error_model="numpy")
def rhs(P, tw, tT, M, H, t, y, D, j):
    mode = M[0]
    n, oj, ok, oc, od, os_, odyn = _layout(P)
    w0 = n + 1
    eps = P[EPS]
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
            if TD == td.V_SPEED:
                D[j, w0] = 0.0
                continue
            td.derivatives(P, TD0, y, 2 * n + 2, wi, te, D, j, NTDS)
            net += drive_torque(P, y, te) - P[C_TOP] * wi
        if i == n:
            if mode == STUCK:
                D[j, w0 + n] = 0.0
                continue
            net -= P[C_BIT] * wi + node_friction(P, tw, tT, mode, y)
        D[j, w0 + i] = net / P[oj + i]
    D[j, 0] = 0.0 if mode == STUCK else y[w0 + n]


@njit(cache=True, error_model="numpy")
def surface_torque(P, y):
    """Driving torque at the top (N·m): the drive's, or in speed mode the reaction that holds ω_0."""
    n, oj, ok, oc, od, os_, odyn = _layout(P)
    w = y[n + 1]
    te = top_string_torque(P, y)
    if TD != td.V_SPEED:
        return drive_torque(P, y, te)
    return te + (P[od] + P[C_TOP]) * w + wall_torque(P[os_], P[odyn], P[EPS], w)


@njit(cache=True, error_model="numpy")
def outputs(P, tw, tT, M, H, t, y, O, io):
    O[io, 0] = bit_torque(P, tw, tT, M[0], y)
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
    td.scales(P, TD0, tr, sc, 2 * n + 2, NTDS)
    return P[TAU]


@njit(cache=True, error_model="numpy")
def speed_range(P, tw, tT):
    """Speed mode and controllers that integrate the speed error impose the speed; torque mode:
    T = CSUM Ω + T_dyn(Ω) + Σ T_wall on [0, |T| / CSUM]; a controller of static gains droops: its
    balance on [0, Ω_ref]."""
    kind = td.steady_kind(P, TD0)
    if TD == td.V_SPEED or kind == td.STEADY_IMPOSED:
        return td.speed(P, TD0), td.speed(P, TD0)
    if kind == td.STEADY_TORQUE:
        return 0.0, abs(P[TD0 + td.T_T]) / max(P[CSUM], 1e-300)
    return 0.0, abs(td.speed(P, TD0))


@njit(cache=True, error_model="numpy")
def _steady_top(P, tw, tT, w):
    """At steady rotation w: (τ_0, the torque the top node's own losses take, d_0 ω + C_top ω + T_wall,0)."""
    n, oj, ok, oc, od, os_, odyn = _layout(P)
    tau = _bit_sliding(P, tw, tT, w) + P[C_BIT] * w
    for i in range(n, 0, -1):
        tau += P[od + i] * w + wall_torque(P[os_ + i], P[odyn + i], P[EPS], w)
    return tau, (P[od] + P[C_TOP]) * w + wall_torque(P[os_], P[odyn], P[EPS], w)


@njit(cache=True, error_model="numpy")
def speed_balance(P, tw, tT, w):
    n, oj, ok, oc, od, os_, odyn = _layout(P)
    if td.steady_kind(P, TD0) == td.STEADY_TORQUE:
        wall = 0.0
        for i in range(n + 1):
            wall += wall_torque(P[os_ + i], P[odyn + i], P[EPS], w)
        return (td.saturate(P, TD0, P[TD0 + td.T_T]) - P[CSUM] * w - (dynamic_torque(P, F0, tw, tT, abs(w)) + P[WD_BIT])
                - wall)
    ts, losses = _steady_top(P, tw, tT, w)
    ge, gt = td.steady_gains(P, TD0)
    return td.saturate(P, TD0, ge * (td.speed(P, TD0) - w) + gt * ts) - losses - ts


@njit(cache=True, error_model="numpy")
def fill_steady(P, tw, tT, w, y):
    """Steady rotation at w: every node at w, each element carrying what lies below it."""
    n, oj, ok, oc, od, os_, odyn = _layout(P)
    for i in range(2 * n + 2 + NTDS):
        y[i] = 0.0
    for i in range(n + 1):
        y[n + 1 + i] = w
    tau = _bit_sliding(P, tw, tT, w) + P[C_BIT] * w
    for i in range(n, 0, -1):
        tau += P[od + i] * w + wall_torque(P[os_ + i], P[odyn + i], P[EPS], w)
        y[i] = tau / P[ok + i - 1]
    if TD != td.V_SPEED:
        top = tau + (P[od] + P[C_TOP]) * w + wall_torque(P[os_], P[odyn], P[EPS], w)
        td.fill_steady(P, TD0, y, 2 * n + 2, w, tau, top, NTDS)


@njit(cache=True, error_model="numpy")
def impose(P, y):
    if TD == td.V_SPEED:
        y[int(P[NEL]) + 1] = td.speed(P, TD0)


@njit(cache=True, error_model="numpy")
def dynamic_states(P, idx):
    n = int(P[NEL])
    m = 0
    for i in range(1, 2 * n + 2):
        if i == n + 1 and TD == td.V_SPEED:
            continue
        idx[m] = i
        m += 1
    for i in range(NTDS):
        if td.active_state(P, TD0, i):
            idx[m] = 2 * n + 2 + i
            m += 1
    return m


# ------------------------------------------------------------------ declaration
def kernel(record):
    """The kernel compiled for a record: its element count and its top drive's variant
    (models.top_drive), with only the states it needs (see models.base)."""
    if getattr(record, "method", "lumped") == "characteristics":
        from ..errors import ConfigError

        raise ConfigError("dynamics.method", "'characteristics' runs simulate and sweeps from each point's own "
                                             "initial state (maps, bifurcation from rest, sensitivity): continuation, "
                                             "up/down sweeps, basins and stability use the event-driven engine "
                                             "(method = 'lumped')")
    n = int(record.elements)
    tag, constants = record.drive.kernel_constants(2 * n + 2)
    return specialise(sys.modules[__name__], f"n{n}_{tag}",
                      {**constants, "BIT_SPEED": 2 * n + 1, "CONTACT_VAR": (2 * n + 1,),
                       "NORM_STATES": 2 * n + 3})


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
    P[:, C_TOP] = p.top_damping
    P[:, TD0:TD0 + td.NTD] = p.drive.block(n)
    P[:, F0:F0 + NF], tw, tT = pack_friction(p.friction, n)
    J = np.array(p.node_inertia, dtype=float)
    if p.top_mode == "speed":
        J[..., 0] = np.where(np.isfinite(J[..., 0]) & (J[..., 0] > 0), J[..., 0], 1.0)  # never divided by
    ws, wd = _wall_above_the_bit(p.wall_static), _wall_above_the_bit(p.wall_dynamic)
    P[:, WS_BIT], P[:, WD_BIT] = np.asarray(p.wall_static)[..., -1], np.asarray(p.wall_dynamic)[..., -1]
    for off, arr in ((oj, J), (ok, p.stiffness), (oc, p.structural_damping), (od, p.mud_damping),
                     (os_, ws), (odyn, wd)):
        m = np.shape(arr)[-1]
        P[:, off:off + m] = arr
    return P, tw, tT


def _wall_above_the_bit(per_node):
    """The regularised wall contact per node: the bit node's is 0, given to the bit's exact law
    (``P[WS_BIT]``, ``P[WD_BIT]``), so that no regularised band acts where the bit sticks."""
    a = np.array(per_node, dtype=float)
    a[..., -1] = 0.0
    return a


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


def top_drive_view(cfg) -> dict:
    """The top drive as :mod:`stickslip.control` analyses it (see there): the string's first three
    torsional modes with the top held (bit free, undamped lumped chain), and ζ = J√(Gρ) of the top
    section (its first element)."""
    from ..modes import chain_frequencies

    p = cfg.params
    P, _, _ = pack(p, 1)
    modes = chain_frequencies(np.ravel(p.stiffness), np.ravel(p.node_inertia), top="fixed", bit="free", n=3)
    return {"block": P[0, TD0:TD0 + td.NTD], "inertia": float(p.top_inertia), "damping": float(p.top_damping),
            "impedance": lambda: float(np.ravel(p.impedance)[0]), "modes": tuple(float(f) for f in modes)}


def natural_frequencies(p, top, bit, n):
    """The string's modes (Hz; :func:`stickslip.natural_frequencies`): its lumped-mass chain, or with
    ``dynamics.method = "characteristics"`` the wave solver's sections."""
    from ..modes import chain_frequencies

    if getattr(p, "method", "lumped") == "characteristics":
        return _wave_modes(p, top, bit, n)
    spring = float(p.ki) if top == "drive" else 0.0
    return chain_frequencies(np.ravel(p.stiffness), np.ravel(p.node_inertia), top="free" if top == "drive" else top,
                             bit=bit, n=n, top_spring=spring)


def _wave_modes(p, top, bit, n):
    """The wave solver's modes: cell by cell (each cell crossed in Δt; ``wave_frequencies``)."""
    from ..modes import wave_frequencies

    Z = np.ravel(p.impedance)
    tau = np.full(Z.size, float(p.time_step))
    spring = float(p.ki) if top == "drive" else 0.0
    Jt = float(p.top_inertia) if top != "fixed" else 0.0
    return wave_frequencies(tau, Z, top_inertia=Jt, bit_inertia=float(p.bit_inertia), top="fixed" if top == "fixed" else "free",
                            bit=bit, n=n, top_spring=spring)


MODEL = register(Model(
    name="multi_section", kernel=kernel, schema=SCHEMA, build=build, pack=pack,
    states=(Variable("bit_angle", "rad", "bit angle"), Variable("twist", "rad", "element twists x_e (top down)"),
            Variable("speed", "rad/s", "node speeds ω_0 (top) … ω_N (bit)"),
            Variable("speed_error_integral", "rad", "∫(Ω_ref − ω_0) dt (PI mode; top-drive state 1)"),
            *(Variable(f"controller_state_{i + 2}", "1", f"top-drive controller state {i + 2} (SI)")
              for i in range(td.NZ - 1)),
            Variable("motor_torque", "N*m", "motor torque (rate-limited drive)")),
    outputs=(Variable("bit_torque", "N*m", "friction torque on the bit"),
             Variable("surface_torque", "N*m", "driving torque at the top")),
    variables=variables, dataset_variables=DATASET_VARIABLES, attrs=attrs, coords=coords,
    choices={"top_drive.mode": tuple(TOP_MODES), "dynamics.method": ("lumped", "characteristics"),
             "hoist.mode": ("rate", "load"), "friction.law": ("pavone", "coulomb", "table", "cutting",
                                                                           "regenerative")},
    defaults={"top_drive.mode": "speed", "dynamics.method": "lumped"}, lists=("section", "component"),
    speed_key="top_drive.speed", variant_keys=("top_drive.mode", "friction.law"),
    natural_frequencies=natural_frequencies, top_drive_view=top_drive_view, torque_scale=(1e-3, "kN·m"),
))


__all__ = ["MODEL", "kernel", "offsets", "pack", "natural_frequencies", "top_drive_view"]
