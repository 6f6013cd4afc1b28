"""The RGD drag-bit model: lumped axial–torsional bit–rock interaction with a state-dependent delay.

Richard, Germay & Detournay (2007, *J. Sound Vib.* 305), Germay, Denoël & Detournay (2009). A bit of
radius ``a`` with ``n`` blades cuts a helicoidal bottom hole; its depth of cut per blade is set by
where the blade ahead was one blade angle ago:

    d_n(t) = U(t) − U(t − t_n),        Φ(t) − Φ(t − t_n) = 2π/n        (a state-dependent delay t_n)

Bit–rock interaction (ε intrinsic specific energy, ζ cutting ratio, σ contact strength; wear flats
of length l, friction μ, geometry γ):

    cutting     W_c = n a ζ ε d_n,       T_c = ½ n a² ε d_n
    wear flat   W_f = a l σ (V > 0),  ∈ [0, a l σ] (V = 0),  0 (V < 0);   T_f = ½ γ μ a W_f

Lumped string (U, V = U' axial position and speed, down positive; Φ, Ω bit angle and speed; X the
twist from the top, which turns at the imposed Ω₀):

    M V' = W₀ − W − c_a V,         I Ω' = C X − c_t Ω − T,        X' = Ω₀ − Ω,

with ``W = W_c + W_f`` the weight on bit and ``T = T_c + T_f`` the torque on bit, ``W₀`` the
constant axial force the hoist leaves on the bit assembly (``hoist.load``; or, with
``hoist.rate``, the force that drills steadily at that ROP at Ω₀).

Three contacts, located as events by the engine (:mod:`stickslip._kernel.engine`, with the memory of its dense output):

* **torsional** (modes slipping ±, stuck): the bit sticks when Ω reaches 0 with the spring torque
  C X within the static limit T_c + T_f, and breaks away when C X exceeds it;
* **axial** (modes moving down, held, moving up, lifted): at V = 0 the wear flats hold any force in
  [0, a l σ] (held); the bit lifts off when d_n reaches 0 (no cutting, no wear-flat contact:
  W = T = 0 exactly) and touches down when d_n becomes positive again.

While stuck or held the depth of cut stays a function of the history (the lag solves for the angle,
not the time). The blade ahead is the one 2π/n back *in angle*: where the bit sat still while moving
axially (a stick), the lag jumps over that stretch when the next blade reaches its angle, and so does
d_n (the step the stuck blade left in the profile) — a touch-down can happen on such a step. As in
the papers, d_n refers to the blade ahead only: after a lift-off, the surface it would have cut is
not replaced by the deeper one left earlier. Steady drilling at (Ω₀, V₀): d_n0 = 2π V₀/(n Ω₀), W = n a ζ ε d_n0 + a l σ,
T = ½ n a² ε d_n0 + ½ γ μ a² l σ (:func:`steady_drilling`). Its linear stability is that of a
constant-delay equation (:func:`linearisation`).
"""

import math

import numpy as np
from numba import njit

from .._kernel.codes import FRICTION, GAP, IN_CONTACT, LIFTED, STUCK

NS = 5
U_, V_, PHI, OMEGA, X_ = 0, 1, 2, 3, 4  # states
NOUT = 3  # wob, bit_torque, depth_of_cut
CYCLIC = PHI
# the contacts: torsional (the bit's stick), axial (the wear flats' one-sided law), lift-off (d_n ≥ 0)
C_TORSION, C_AXIAL, C_LIFT = 0, 1, 2
CONTACT_KIND = (FRICTION, FRICTION, GAP)
CONTACT_VAR = (OMEGA, V_, -1)
NHIST = NS  # the engine keeps the history of every state (the depth of cut reads U one blade back)
LAG_STATE = PHI  # the lag solves Φ(t) − Φ(t − t_n) = 2π/n
ABSOLUTE_ERROR = 1  # the positions grow: the error control measures every state against its scale
T_SLIP, T_STUCK, T_BACK = 1, 0, -1  # torsional modes (the engine's FRICTION modes)
A_DOWN, A_HOLD, A_UP, A_LIFT = 1, 0, -1, 2  # axial modes as reported: the axial contact's, or lifted
# parameter vector
P_N, P_A, P_KW, P_KT, P_WF, P_TF, P_M, P_I, P_C, P_CA, P_CT, P_W0, P_OM0, P_V0, P_X0, P_DSC, NP = range(17)
INIT_REST, INIT_EQUILIBRIUM = 1, 2


@njit(cache=True, error_model="numpy", inline="always")
def lag_value(P):
    """The blade angle 2π/n (rad): the lag solves Φ(t) − Φ(t − t_n) = 2π/n."""
    return 2.0 * math.pi / P[P_N]


@njit(cache=True, error_model="numpy", inline="always")
def _forces(P, M, y, H):
    """(W, T_sliding, W_c) in the modes ``M``, the delayed state in ``H[0]``: the weight on bit, the
    torque the bit resists with while turning (N, N·m), and the cutting force."""
    if M[C_LIFT] == LIFTED:
        return 0.0, 0.0, 0.0
    d = y[U_] - H[0, U_]
    wc, tc = P[P_KW] * d, P[P_KT] * d
    if M[C_AXIAL] > 0:
        wf = P[P_WF]
    elif M[C_AXIAL] < 0:
        wf = 0.0
    else:  # held at V = 0: the wear flats carry what the cutters do not, within [0, a l σ]
        wf = min(max(P[P_W0] - wc, 0.0), P[P_WF])
    return wc + wf, tc + P[P_TF] * wf / P[P_WF], wc


@njit(cache=True, error_model="numpy", inline="always")
def rhs(P, tw, tT, M, H, t, y, D, j):
    """M V' = W₀ − W − c_a V,  I Ω' = C X − c_t Ω − T,  X' = Ω₀ − Ω (stuck: Ω ≡ 0; held: V ≡ 0)."""
    w, tq, _ = _forces(P, M, y, H)
    if M[C_AXIAL] == STUCK and M[C_LIFT] != LIFTED:
        D[j, U_] = 0.0
        D[j, V_] = 0.0
    else:
        D[j, U_] = y[V_]
        D[j, V_] = (P[P_W0] - w - P[P_CA] * y[V_]) / P[P_M]
    if M[C_TORSION] == STUCK:
        D[j, PHI] = 0.0
        D[j, OMEGA] = 0.0
        D[j, X_] = P[P_OM0]
    else:
        D[j, PHI] = y[OMEGA]
        D[j, OMEGA] = (P[P_C] * y[X_] - P[P_CT] * y[OMEGA] - M[C_TORSION] * tq) / P[P_I]
        D[j, X_] = P[P_OM0] - y[OMEGA]


@njit(cache=True, error_model="numpy", inline="always")
def hold(P, tw, tT, M, H, t, y, c):
    """What a stuck contact must hold. Torsional: the spring torque C X in units of the static
    limit T_c + T_f (its limits are ±1; lifted, the limit is 0 and any twist breaks away). Axial:
    the force the wear flats must carry, W₀ − W_c (limits [0, a l σ]); lifted, nothing holds the bit
    (a force above the limit: it moves down)."""
    if c == C_TORSION:
        _, ts, _ = _forces(P, M, y, H)
        return P[P_C] * y[X_] / max(ts, 1e-300)
    if M[C_LIFT] == LIFTED:
        return P[P_WF] + abs(P[P_W0]) + 1.0
    return P[P_W0] - P[P_KW] * (y[U_] - H[0, U_])


@njit(cache=True, error_model="numpy", inline="always")
def limits(P, c):
    """The stuck intervals: ±1 (torsional, in units of the static limit), [0, a l σ] (axial)."""
    if c == C_TORSION:
        return -1.0, 1.0
    return 0.0, P[P_WF]


@njit(cache=True, error_model="numpy", inline="always")
def gap(P, tw, tT, M, H, t, y, c):
    """The depth of cut d_n = U(t) − U(t − t_n): in contact while ≥ 0."""
    return y[U_] - H[0, U_]


@njit(cache=True, error_model="numpy", inline="always")
def active(P, M, c):
    """The wear flats' contact does not switch while the bit is off the rock."""
    return not (c == C_AXIAL and M[C_LIFT] == LIFTED)


@njit(cache=True, error_model="numpy", inline="always")
def _axial_at_rest(P, y, H):
    f = P[P_W0] - P[P_KW] * (y[U_] - H[0, U_])
    return 1 if f > P[P_WF] else (-1 if f < 0.0 else STUCK)


@njit(cache=True, error_model="numpy", inline="always")
def after_switch(P, tw, tT, M, H, t, y, c):
    """At a lift-off or touch-down through d_n = 0, d_n = 0 exactly (not where the bit lands on the
    step a stuck blade left: the lag jumps over the stick, and so does d_n); touched down, the wear
    flats' mode follows the axial speed (at rest, their law)."""
    if c == C_LIFT:
        if abs(y[U_] - H[0, U_]) <= 1e-6 * P[P_DSC]:
            y[U_] = H[0, U_]
        if M[C_LIFT] == IN_CONTACT:
            M[C_AXIAL] = 1 if y[V_] > 0.0 else (-1 if y[V_] < 0.0 else _axial_at_rest(P, y, H))


@njit(cache=True, error_model="numpy")
def outputs(P, tw, tT, M, H, t, y, O, io):
    """wob (N), bit_torque (N·m: the sliding torque, or the held spring torque while stuck),
    depth_of_cut per revolution n·d_n (m)."""
    w, tq, _ = _forces(P, M, y, H)
    O[io, 0] = w
    O[io, 1] = M[C_TORSION] * tq if M[C_TORSION] != STUCK else P[P_C] * y[X_] - P[P_CT] * y[OMEGA]
    O[io, 2] = P[P_N] * (y[U_] - H[0, U_])


@njit(cache=True, error_model="numpy")
def scales(P, tw, tT, w_nom, sc):
    """Absolute error scales (the depth of cut, its rate, a radian, Ω₀, the steady twist); returns
    the steady lag 2π/(n Ω₀) as the time scale."""
    sc[U_] = P[P_DSC]
    sc[V_] = P[P_DSC] * P[P_OM0]
    sc[PHI] = 1.0
    sc[OMEGA] = P[P_OM0]
    sc[X_] = max(abs(P[P_X0]), 1e-3)
    return 2.0 * math.pi / (P[P_N] * P[P_OM0])


@njit(cache=True, error_model="numpy")
def speed_range(P, tw, tT):
    """The bit turns at the imposed surface speed in steady drilling."""
    return P[P_OM0], P[P_OM0]


@njit(cache=True, error_model="numpy")
def speed_balance(P, tw, tT, w):
    return 0.0


@njit(cache=True, error_model="numpy")
def fill_steady(P, tw, tT, w, y):
    """Steady drilling: U = Φ = 0 at t = 0, V = V₀, Ω = Ω₀, X = X₀."""
    for i in range(NS):
        y[i] = 0.0
    y[V_], y[OMEGA], y[X_] = P[P_V0], w, P[P_X0]


@njit(cache=True, error_model="numpy")
def impose(P, y):
    return None


@njit(cache=True, error_model="numpy")
def dynamic_states(P, idx):
    idx[0], idx[1], idx[2] = V_, OMEGA, X_
    return 3


@njit(cache=True, error_model="numpy")
def prehistory(P, y, PRE):
    """The straight line before t = 0: steady drilling (U = V₀ t, Φ = Ω₀ t), or a bit at rest on a
    flat bottom (U = 0; the virtual pre-rotation Φ = Ω₀ t makes every earlier blade pass at the same
    height: d_n = 0)."""
    for i in range(NS):
        PRE[0, i] = y[i]
        PRE[1, i] = 0.0
    PRE[1, U_] = y[V_]
    PRE[1, PHI] = P[P_OM0]


# ------------------------------------------------------------------ declaration
from dataclasses import dataclass, replace  # noqa: E402

from ..errors import ConfigError  # noqa: E402
from ..params import check, first_bad  # noqa: E402
from .base import Variable  # noqa: E402
from .delay_base import DelayModel, register_delay  # noqa: E402

SCHEMA = {
    "bit": {"radius": "length", "blades": "dimensionless"},
    "rock": {"intrinsic_specific_energy": "pressure", "cutting_ratio": "dimensionless",
             "contact_strength": "pressure"},
    "wear_flat": {"length": "length", "friction": "dimensionless", "geometry": "dimensionless"},
    "string": {"axial_mass": "mass", "inertia": "inertia", "torsional_stiffness": "stiffness",
               "axial_damping": "axial_damping", "torsional_damping": "rotational_damping"},
    "top_drive": {"speed": "angular_speed"},
    "hoist": {"mode": "choice", "rate": "speed", "load": "force"},
    "simulation": {"duration": "time", "output_step": "time", "rtol": "dimensionless", "initial": "choice",
                   "steady_tolerance": "dimensionless", "max_time": "time"},
}
REQUIRED = ("bit.radius", "bit.blades", "rock.intrinsic_specific_energy", "rock.cutting_ratio",
            "rock.contact_strength", "wear_flat.length", "wear_flat.friction", "string.axial_mass",
            "string.inertia", "string.torsional_stiffness", "top_drive.speed")


@dataclass(frozen=True)
class RGD:
    """The RGD bit on a lumped string, SI (fields scalars, or arrays over points).

    radius a (m), blades n, intrinsic_specific_energy ε (Pa), cutting_ratio ζ, contact_strength σ
    (Pa), flat_length l (m), flat_friction μ, flat_geometry γ, axial_mass M (kg), inertia I (kg·m²),
    stiffness C (N·m/rad), axial_damping c_a (N·s/m), torsional_damping c_t (N·m·s/rad),
    surface_speed Ω₀ (rad/s), load W₀ (N), hoist "rate" or "load" (which one was given).
    """

    radius: float
    blades: float
    intrinsic_specific_energy: float
    cutting_ratio: float
    contact_strength: float
    flat_length: float
    flat_friction: float
    flat_geometry: float
    axial_mass: float
    inertia: float
    stiffness: float
    axial_damping: float
    torsional_damping: float
    surface_speed: float
    load: float
    hoist: str = "load"
    model: str = "rgd"

    @property
    def cutting_stiffness(self):
        """K_w = n a ζ ε (N/m): the cutting force per unit depth of cut per blade."""
        return self.blades * self.radius * self.cutting_ratio * self.intrinsic_specific_energy

    @property
    def cutting_torque_rate(self):
        """K_t = ½ n a² ε (N·m/m)."""
        return 0.5 * self.blades * self.radius ** 2 * self.intrinsic_specific_energy

    @property
    def flat_force(self):
        """W_f = a l σ (N): the wear flats' contact force while the bit advances."""
        return self.radius * self.flat_length * self.contact_strength

    @property
    def flat_torque(self):
        """T_f = ½ γ μ a W_f (N·m)."""
        return 0.5 * self.flat_geometry * self.flat_friction * self.radius * self.flat_force


def _check_positive(cfg, key, allow_zero=False):
    v = np.asarray(cfg.require(key), dtype=float)
    with np.errstate(invalid="ignore"):
        ok = np.isfinite(v) & ((v >= 0) if allow_zero else (v > 0))
    check(key, ok, lambda: f"must be {'non-negative' if allow_zero else 'positive'}, got {first_bad(v, ok):g}")
    return v if v.ndim else float(v)


def _blades(cfg):
    n = np.asarray(cfg.require("bit.blades"), dtype=float)
    ok = np.isfinite(n) & (n >= 1) & (n == np.round(n))
    check("bit.blades", ok, lambda: f"must be a positive whole number, got {first_bad(n, ok):g}")
    return n if n.ndim else float(n)


def _hoist(cfg):
    """Which of hoist.rate / hoist.load drives the bit (exactly one, agreeing with hoist.mode)."""
    rate, load = cfg.has("hoist.rate"), cfg.has("hoist.load")
    if rate and load:
        raise ConfigError("hoist.load", "give the ROP (hoist.rate) or the hook load (hoist.load), not both")
    mode = cfg.get("hoist.mode") or ("rate" if rate else "load")
    if not (rate or load):
        raise ConfigError(f"hoist.{mode}", "missing required value (the imposed ROP hoist.rate or hook load hoist.load)")
    if (mode == "rate") != rate:
        raise ConfigError(f"hoist.{mode}", f"missing required value (hoist.mode = '{mode}')")
    return mode


def build(cfg) -> RGD:
    """The parameter record of an ``rgd`` config."""
    for key in REQUIRED:
        cfg.require(key)
    v = {k: _check_positive(cfg, k) for k in REQUIRED if k != "bit.blades"}
    for k in ("wear_flat.geometry", "string.axial_damping", "string.torsional_damping"):
        v[k] = _check_positive(cfg, k, allow_zero=True)
    zeta = v["rock.cutting_ratio"]
    mode = _hoist(cfg)
    rec = RGD(radius=v["bit.radius"], blades=_blades(cfg), intrinsic_specific_energy=v["rock.intrinsic_specific_energy"],
              cutting_ratio=zeta, contact_strength=v["rock.contact_strength"], flat_length=v["wear_flat.length"],
              flat_friction=v["wear_flat.friction"], flat_geometry=v["wear_flat.geometry"],
              axial_mass=v["string.axial_mass"], inertia=v["string.inertia"],
              stiffness=v["string.torsional_stiffness"], axial_damping=v["string.axial_damping"],
              torsional_damping=v["string.torsional_damping"], surface_speed=v["top_drive.speed"],
              load=np.nan, hoist=mode)
    if mode == "rate":
        V0 = _check_positive(cfg, "hoist.rate")
        return replace(rec, load=steady_load(rec, V0))
    return replace(rec, load=cfg.get("hoist.load"))


def steady_load(p, rop):
    """W₀ that drills steadily at ``rop`` V₀ (m/s) and Ω₀: n a ζ ε d_n0 + a l σ + c_a V₀ (N)."""
    d_n = 2.0 * np.pi * rop / (p.blades * p.surface_speed)
    return p.cutting_stiffness * d_n + p.flat_force + p.axial_damping * rop


def steady_rop(p):
    """ROP V₀ (m/s) of steady drilling under the record's W₀ at Ω₀: (W₀ − a l σ)/(2π a ζ ε/Ω₀ + c_a);
    NaN where W₀ ≤ a l σ (the wear flats carry it all: the bit does not penetrate)."""
    k = 2.0 * np.pi * p.radius * p.cutting_ratio * p.intrinsic_specific_energy / p.surface_speed
    v = (p.load - p.flat_force) / (k + p.axial_damping)
    return np.where(v > 0, v, np.nan) if np.ndim(v) else (float(v) if v > 0 else math.nan)


def steady_drilling(p) -> dict:
    """The steady drilling state: ``rop`` V₀ (m/s), ``depth_of_cut`` n d_n0 (m per revolution),
    ``delay`` t_n0 = 2π/(nΩ₀) (s), ``wob`` W = n a ζ ε d_n0 + a l σ (N), ``torque``
    T = ½ n a² ε d_n0 + ½ γ μ a² l σ (N·m), ``twist`` X₀ = (T + c_t Ω₀)/C (rad). NaN where none."""
    V0 = steady_rop(p)
    tn = 2.0 * np.pi / (p.blades * p.surface_speed)
    d_n = V0 * tn
    T = p.cutting_torque_rate * d_n + p.flat_torque
    return {"rop": V0, "depth_of_cut": p.blades * d_n, "delay": tn, "wob": p.cutting_stiffness * d_n + p.flat_force,
            "torque": T, "twist": (T + p.torsional_damping * p.surface_speed) / p.stiffness}


def pack(p, n=1):
    """The kernel's parameter vectors (n, NP); no friction table (``tw, tT`` empty)."""
    s = steady_drilling(p)
    P = np.zeros((n, NP))
    P[:, P_N], P[:, P_A] = p.blades, p.radius
    P[:, P_KW], P[:, P_KT] = p.cutting_stiffness, p.cutting_torque_rate
    P[:, P_WF], P[:, P_TF] = p.flat_force, p.flat_torque
    P[:, P_M], P[:, P_I], P[:, P_C] = p.axial_mass, p.inertia, p.stiffness
    P[:, P_CA], P[:, P_CT] = p.axial_damping, p.torsional_damping
    P[:, P_W0], P[:, P_OM0] = p.load, p.surface_speed
    P[:, P_V0] = np.nan_to_num(s["rop"], nan=0.0)
    P[:, P_X0] = np.where(np.isfinite(s["twist"]), s["twist"], p.flat_torque / p.stiffness)
    P[:, P_DSC] = np.where(np.isfinite(s["depth_of_cut"]), s["depth_of_cut"], 1e-3 * p.radius)
    return P, np.zeros(0), np.zeros(0)


# ---------------------------------------------------------------- linear stability of steady drilling

def linearisation(p):
    """The linearised equation about steady drilling, ``x' = A0 x + A1 x(t − t_n0)``, x = (u, v, φ, ω).

    Perturb U = V₀t + u, Φ = Ω₀t − X₀ + φ, t_n = t_n0 + δ. The lag equation gives
    Ω₀ δ + φ(t) − φ(t − t_n0) = 0, so the depth of cut changes by

        δd_n = u(t) − u(t − t_n0) − (V₀/Ω₀) [φ(t) − φ(t − t_n0)],

    and  M u'' + c_a u' + K_w δd_n = 0,  I φ'' + c_t φ' + C φ + K_t δd_n = 0  (K_w = n a ζ ε,
    K_t = ½ n a² ε). Returns ``(A0, A1, t_n0)``; None where there is no steady drilling. λ = 0 is a
    root at every operating point (a rigid axial shift leaves δd_n unchanged).
    """
    s = steady_drilling(p)
    if not np.isfinite(s["rop"]):
        return None
    M, I_, C = p.axial_mass, p.inertia, p.stiffness
    Kw, Kt, r = p.cutting_stiffness, p.cutting_torque_rate, s["rop"] / p.surface_speed
    A0 = np.array([[0.0, 1.0, 0.0, 0.0],
                   [-Kw / M, -p.axial_damping / M, Kw * r / M, 0.0],
                   [0.0, 0.0, 0.0, 1.0],
                   [-Kt / I_, 0.0, (Kt * r - C) / I_, -p.torsional_damping / I_]])
    A1 = np.zeros((4, 4))
    A1[1, 0], A1[1, 2] = Kw / M, -Kw * r / M
    A1[3, 0], A1[3, 2] = Kt / I_, -Kt * r / I_
    return A0, A1, s["delay"]


def _abscissa(p, N=24):
    from ..stability import spectral_abscissa

    lin = linearisation(p)
    if lin is None:
        return math.nan
    A0, A1, tn = lin
    return spectral_abscissa(A0, [(tn, A1)], N=N, known=(0.0,))


def stability_boundary(cfg, speeds, *, along=None, bracket=None, n=24):
    """The curve in (Ω₀, W₀ or V₀) where steady drilling changes stability.

    For each surface speed Ω₀ (rad/s), every hook load W₀ (N; ``along="hoist.load"``, the default
    in load mode) or ROP V₀ (m/s; ``along="hoist.rate"``) in ``bracket`` at which the rightmost
    characteristic root (other than the structural λ = 0) crosses the imaginary axis: the spectral
    abscissa is scanned on ``n`` geometric steps and each sign change refined by Brent's method.
    Default bracket: W₀ from just above a l σ (no penetration below) to 4× the config's, or V₀ from
    1e-3× to 4× the config's. Returns ``{"speed": (m,), along: (m, k) crossings (NaN-padded),
    "stable_at_low": (m,) bool (stable at the bracket's low end)}``.
    """
    from scipy.optimize import brentq

    p = cfg.params
    along = along or ("hoist.rate" if p.hoist == "rate" else "hoist.load")
    if bracket is None:
        ref = steady_drilling(p)["rop"] if along == "hoist.rate" else p.load
        lo = 1e-3 * ref if along == "hoist.rate" else p.flat_force * (1 + 1e-3)
        bracket = (lo, 4.0 * ref)
    grid = np.geomspace(bracket[0], bracket[1], n)
    speeds = np.atleast_1d(np.asarray(speeds, float))
    rows, low = [], []
    for w in speeds:
        q = replace(p, surface_speed=float(w))

        def f(x, q=q):
            return _abscissa(replace(q, load=steady_load(q, x) if along == "hoist.rate" else x))

        a = np.array([f(x) for x in grid])
        cross = [brentq(f, grid[i], grid[i + 1], xtol=1e-12 * grid[i + 1], rtol=1e-12)
                 for i in range(n - 1) if a[i] * a[i + 1] < 0]
        rows.append(cross)
        low.append(bool(a[0] < 0))
    k = max([len(r) for r in rows] + [1])
    values = np.full((speeds.size, k), np.nan)
    for i, r in enumerate(rows):
        values[i, :len(r)] = r
    return {"speed": speeds, along: values, "stable_at_low": np.asarray(low)}


def linear_stability(cfg, *, boundary=True, boundary_speeds=None) -> dict:
    """Linear stability of steady drilling at the config's operating point (the keys of
    :func:`stickslip.linear_stability`: ``stable``, ``eigenvalues`` — the rightmost characteristic
    roots of the delay equation, the structural λ = 0 left out — and ``bit_speed``), plus
    ``steady`` (:func:`steady_drilling`) and ``boundary`` (:func:`stability_boundary` over
    ``boundary_speeds``, default 0.5 Ω₀ … 2 Ω₀ in 6 steps, the load scanned on 10; ``boundary=False``: not computed)."""
    from ..stability import characteristic_roots

    p = cfg.params
    lin = linearisation(p)
    if lin is None:
        return {"stable": False, "eigenvalues": np.empty(0, complex), "bit_speed": math.nan,
                "steady": steady_drilling(p), "boundary": None}
    A0, A1, tn = lin
    lam = characteristic_roots(A0, [(tn, A1)], count=8, N=40, known=(0.0,))
    speeds = boundary_speeds if boundary_speeds is not None else np.linspace(0.5, 2.0, 6) * p.surface_speed
    return {"stable": bool(lam[0].real < 0), "eigenvalues": lam, "bit_speed": float(p.surface_speed),
            "steady": steady_drilling(p), "boundary": stability_boundary(cfg, speeds, n=10) if boundary else None}


# ---------------------------------------------------------------- declaration

def variables(p, Y, O, M):
    return {"bit_axial_speed": Y[:, V_], "bit_speed": Y[:, OMEGA], "bit_angle": Y[:, PHI],
            "bit_position": Y[:, U_], "twist": Y[:, X_], "wob": O[:, 0], "bit_torque": O[:, 1],
            "depth_of_cut": O[:, 2], "lifted": (M[:, 1] == A_LIFT).astype(np.int8),
            "stuck": (M[:, 0] == T_STUCK).astype(np.int8)}


DATASET_VARIABLES = (
    Variable("bit_axial_speed", "m/s", "bit axial speed V (down positive)"),
    Variable("bit_speed", "rad/s", "bit speed Ω"),
    Variable("bit_angle", "rad", "bit angle Φ"),
    Variable("bit_position", "m", "bit axial position U (down positive)"),
    Variable("twist", "rad", "twist from the top X"),
    Variable("wob", "N", "weight on bit W = W_c + W_f"),
    Variable("bit_torque", "N*m", "torque on bit T = T_c + T_f"),
    Variable("depth_of_cut", "m", "depth of cut per revolution n·d_n"),
    Variable("lifted", "1", "bit off the rock (1): bit bounce"),
    Variable("stuck", "1", "bit stuck (1) or turning (0)"),
)
EVENT_NAMES = ("torsional", "axial", "lift-off")
#: the kernel's states, in order (U, V, Φ, Ω, X): the axes of ``stickslip.basins``
STATES = tuple(next(v for v in DATASET_VARIABLES if v.name == n)
               for n in ("bit_position", "bit_axial_speed", "bit_angle", "bit_speed", "twist"))


def report(contacts, modes):
    """The engine's switches as reported: kinds 0 torsional, 1 axial (the wear flats' stop and hold,
    and the touch-down), 2 lift-off (-1: the initial entry); modes (torsional, axial), the axial one
    ``A_LIFT`` while the bit is off the rock."""
    from .._kernel.codes import LIFTED

    contacts = np.asarray(contacts)
    lifted = modes[:, C_LIFT] == LIFTED
    kinds = np.where(contacts == C_LIFT, np.where(lifted, 2, 1), contacts)
    out = np.stack([modes[:, C_TORSION], np.where(lifted, A_LIFT, modes[:, C_AXIAL])], axis=1)
    return kinds.astype(np.int64), out.astype(np.int64)


def attrs(p) -> dict:
    s = steady_drilling(p)
    out = {k: float(getattr(p, k)) for k in ("radius", "blades", "intrinsic_specific_energy", "cutting_ratio",
                                             "contact_strength", "flat_length", "flat_friction", "flat_geometry",
                                             "axial_mass", "inertia", "stiffness", "axial_damping",
                                             "torsional_damping", "surface_speed", "load")}
    out.update({f"steady_drilling_{k}": float(v) for k, v in s.items()})
    out["hoist"] = p.hoist
    return out


MODEL = register_delay(DelayModel(
    name="rgd", kernel=__import__("sys").modules[__name__], schema=SCHEMA, build=build, pack=pack, states=STATES, outputs=(),
    variables=variables, dataset_variables=DATASET_VARIABLES, attrs=attrs,
    choices={"hoist.mode": ("rate", "load"), "simulation.initial": ("rest", "equilibrium")},
    defaults={"wear_flat.geometry": 1.0, "string.axial_damping": 0.0, "string.torsional_damping": 0.0},
    stability=linear_stability, events=EVENT_NAMES, report=report, mode_names=("torsional_mode", "axial_mode"),
    torque_scale=(1e-3, "kN·m"),
    refusal="the RGD model is a delay equation: its state is a history, which periodic-orbit shooting "
            "and continuation do not carry yet",
))
