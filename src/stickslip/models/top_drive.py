"""The top drive and its controller: one reusable, model-agnostic component (numba + config).

A model that has a top drive keeps this component's parameters in a block of :data:`NTD` entries of
its parameter vector, at an offset ``o`` of its choosing, and its states in :data:`NSTATES`
consecutive entries of its state vector, at an offset ``s`` (as :mod:`stickslip._kernel.friction`
does for friction laws). The component sees only the top speed ``w`` (rad/s), the string torque at
the top ``ts`` (N·m, the torque the string takes from the drive) and its own block; the model does
the top's inertia: ``J_top w' = drive_torque − C_top w − ts``.

Interface (``@njit``, inline; ``m`` is the number of the component's states the model allocated,
:data:`VARIANT_STATES` of its variant: a compile-time constant of the model's kernel)::

    speed(P, o)                       the speed set point (rad/s)
    active_state(P, o, i)             True if state s + i is in use (for ``dynamic_states``)
    drive_torque(P, o, y, s, w, ts, m)     the torque the motor applies (N·m), saturated and rate limited
    derivatives(P, o, y, s, w, ts, D, j, m)   write the states' derivatives into D[j, s:s+m]
    fill_steady(P, o, y, s, w, ts, td, m)  the states at steady rotation, the drive giving torque td
    scales(P, o, t_scale, sc, s, m)   absolute scales of the states (t_scale: a torque scale)
    steady_kind(P, o)                 STEADY_IMPOSED (the controller integrates the speed error:
                                      steady speed = set point), STEADY_TORQUE ("torque": constant
                                      torque) or STEADY_GAIN (static gains, read by steady_gains)
    steady_gains(P, o) -> (ge, gt)    DC gains from speed error and from string torque to torque

Variants (:func:`variant`). Most runs use a drive with no controller state at all, so a model compiles
its kernel once per variant (:func:`stickslip._kernel.build.specialise`), with ``TD`` the variant and
``m = VARIANT_STATES[TD]`` states allocated: ``V_SPEED`` (the speed imposed: the model holds
``w = speed(P, o)``, ``w' = 0``; no state), ``V_TORQUE`` (a constant torque, no rate limit; no
state), ``V_PI`` (a PI or SoftTorque without rate limit; one state, ∫e) and ``V_FULL`` (any other:
:data:`NSTATES` states). The variant fixes only which states exist: within it, the block's entries
still say what the drive does, so a run is the same in every variant that can hold it.

Every controller is linear, ``z' = A z + B u + L (T − T_c)``, ``T_c = C z + D u``, with inputs
``u = (w_ref − w, ts)`` and up to :data:`NZ` states; ``T = clip(T_c, ±max_torque)`` is the
saturated command, and ``L`` the anti-windup (back-calculation) gain, 0 unless saturated. Modes:

* ``speed``: the top speed is imposed (no states); ``torque``: ``T_c = torque`` (STOR);
* ``pi``, ``soft_torque``: ``T_c = kp e + ki ∫e``, ``e = w_ref − w``; anti-windup
  ``∫e' = e + (T − T_c)/kp`` (tracking time kp/ki, Åström & Hägglund 2006, §6.5). "soft_torque"
  is the same law with the SoftTorque tuning (kp, ki default to :func:`soft_torque_gains`);
* ``z_torque`` (Dwars et al. 2015): the PI speed loop tracks the set point corrected by the
  high-passed string torque, ``e_m = w_ref − w − (ts − ts_lp)/ζ``, ``ts_lp' = (ts − ts_lp)/τ_f``:
  with a stiff loop the top behaves as the impedance ``ζ (1 + 1/(s τ_f))``, i.e. kp_eff = ζ;
* ``linear``: user transfer functions ``T_c = N_e(s)/D_e(s) · e + N_t(s)/D_t(s) · ts``
  (coefficients in descending powers of s, SI), realised in controllable canonical form;
  back-calculation anti-windup on the speed function's states, ``L = B/d_e`` (saturated, they
  settle at the function's zeros: for a PI exactly the "pi" mode's rule), when it has a
  feedthrough ``d_e ≠ 0`` and is minimum phase; otherwise none.

Rate limit (``max_torque_rate`` R): the motor torque becomes a state ``T_m`` that follows the
saturated command through a first-order lag whose slew rate is clipped,
``T_m' = clip((T − T_m)/τ, −R, R)``, τ = ``torque_time_constant`` (default 0.01 s). Without a
rate limit ``drive_torque = T`` (no lag).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numba import njit

from .._kernel.linalg import least_squares_small
from ..errors import ConfigError
from ..params import check, first_bad

NZ = 4  # controller states at most
NSTATES = NZ + 1  # and the motor torque (rate limit)
MODE_TORQUE, MODE_SPEED, MODE_PI, MODE_SOFT, MODE_Z, MODE_LINEAR = range(6)
MODES = {"torque": MODE_TORQUE, "speed": MODE_SPEED, "pi": MODE_PI, "soft_torque": MODE_SOFT,
         "z_torque": MODE_Z, "linear": MODE_LINEAR}
STEADY_TORQUE, STEADY_IMPOSED, STEADY_GAIN = 0, 1, 2
V_SPEED, V_TORQUE, V_PI, V_FULL = range(4)  # variants (see the module docstring)
VARIANT_STATES = (0, 0, 1, NSTATES)
VARIANT_NAMES = ("speed", "torque", "pi", "full")
# block entries (relative to the offset)
T_MODE, T_NZ, T_W, T_T, T_TMAX, T_RATE, T_TAU, T_LAG, T_KIND, T_GE, T_GT = range(11)
T_A = 11
T_B = T_A + NZ * NZ  # column 0: speed error, column 1: string torque
T_C = T_B + 2 * NZ
T_D = T_C + NZ
T_L = T_D + 2
NTD = T_L + NZ
DEFAULT_TAU = 0.01  # s, the torque lag of a rate-limited drive

SCHEMA = {"inertia": "inertia", "mode": "choice", "torque": "torque", "speed": "angular_speed",
          "kp": "gain_torque_per_speed", "ki": "gain_torque_per_angle", "max_torque": "torque",
          "max_torque_rate": "torque_rate", "torque_time_constant": "time", "impedance": "rotational_damping",
          "torque_filter_time": "time", "speed_numerator": "list:dimensionless",
          "speed_denominator": "list:dimensionless", "torque_numerator": "list:dimensionless",
          "torque_denominator": "list:dimensionless"}


# ------------------------------------------------------------------ compiled component
@njit(cache=True, inline="always", error_model="numpy")
def speed(P, o):
    return P[o + T_W]


@njit(cache=True, inline="always", error_model="numpy")
def active_state(P, o, i):
    if i < NZ:
        return i < int(P[o + T_NZ])
    return P[o + T_LAG] > 0.0


@njit(cache=True, inline="always", error_model="numpy")
def command(P, o, y, s, w, ts, m):
    """The unsaturated controller output T_c (N·m)."""
    if m == 0 or int(P[o + T_MODE]) == MODE_TORQUE:
        return P[o + T_T]
    e = P[o + T_W] - w
    out = P[o + T_D] * e
    for i in range(min(int(P[o + T_NZ]), m)):
        out += P[o + T_C + i] * y[s + i]
    return out + P[o + T_D + 1] * ts


@njit(cache=True, inline="always", error_model="numpy")
def saturate(P, o, t):
    """The command clipped at ±max_torque (inf when unlimited)."""
    lim = P[o + T_TMAX]
    return min(max(t, -lim), lim)


@njit(cache=True, inline="always", error_model="numpy")
def drive_torque(P, o, y, s, w, ts, m):
    if m > NZ and P[o + T_LAG] > 0.0:
        return y[s + NZ]
    return saturate(P, o, command(P, o, y, s, w, ts, m))


@njit(cache=True, inline="always", error_model="numpy")
def derivatives(P, o, y, s, w, ts, D, j, m):
    if m == 0:
        return
    nz = min(int(P[o + T_NZ]), m)
    for i in range(m):
        D[j, s + i] = 0.0
    if int(P[o + T_MODE]) == MODE_SPEED:
        return
    tc = command(P, o, y, s, w, ts, m)
    tsat = saturate(P, o, tc)
    e = P[o + T_W] - w
    for i in range(nz):
        acc = 0.0
        for k in range(nz):
            acc += P[o + T_A + i * NZ + k] * y[s + k]
        acc += P[o + T_B + 2 * i] * e + P[o + T_B + 2 * i + 1] * ts
        D[j, s + i] = acc + P[o + T_L + i] * (tsat - tc)
    if m > NZ and P[o + T_LAG] > 0.0:
        r = P[o + T_RATE]
        D[j, s + NZ] = min(max((tsat - y[s + NZ]) / P[o + T_TAU], -r), r)


@njit(cache=True, error_model="numpy")
def fill_steady(P, o, y, s, w, ts, td, m):
    """States at steady rotation (speed w, string torque ts) where the drive delivers torque td:
    the least-squares solution of ``A z = −B u``, ``C z = td − D u`` (exact when it exists)."""
    nz = min(int(P[o + T_NZ]), m)
    for i in range(m):
        y[s + i] = 0.0
    if m > NZ and P[o + T_LAG] > 0.0:
        y[s + NZ] = td
    if nz == 0:
        return
    e = P[o + T_W] - w
    rest = td - P[o + T_D] * e - P[o + T_D + 1] * ts
    if nz == 1 and P[o + T_A] == 0.0:  # a PI: ∫e = (td − D u)/ki
        y[s] = rest / P[o + T_C]
        return
    M = np.zeros((nz + 1, nz))
    b = np.zeros(nz + 1)
    for i in range(nz):
        for k in range(nz):
            M[i, k] = P[o + T_A + i * NZ + k]
        b[i] = -(P[o + T_B + 2 * i] * e + P[o + T_B + 2 * i + 1] * ts)
        M[nz, i] = P[o + T_C + i]
    b[nz] = rest
    z = least_squares_small(M, b)
    for i in range(nz):
        y[s + i] = z[i]


@njit(cache=True, inline="always", error_model="numpy")
def scales(P, o, t_scale, sc, s, m):
    """State scales: a controller state z_i weighs C_i z_i in the torque (scale t_scale/|C_i|)."""
    for i in range(m):
        sc[s + i] = 1.0
    if t_scale > 0.0:
        for i in range(min(int(P[o + T_NZ]), m)):
            c = abs(P[o + T_C + i])
            sc[s + i] = t_scale / c if c > 0.0 else t_scale
        if m > NZ and P[o + T_LAG] > 0.0:
            sc[s + NZ] = t_scale


@njit(cache=True, inline="always", error_model="numpy")
def steady_kind(P, o):
    return int(P[o + T_KIND])


@njit(cache=True, inline="always", error_model="numpy")
def steady_gains(P, o):
    return P[o + T_GE], P[o + T_GT]


@njit(cache=True, inline="always", error_model="numpy")
def is_linear(P, o):
    """True if the drive's equations are linear in the state: no torque limit, no rate limit."""
    return P[o + T_TMAX] == math.inf and not P[o + T_LAG] > 0.0


# ------------------------------------------------------------------ tuning formulas
def stiff_gains(inertia, w1, factor=4.0):
    """A stiff speed PI: the drive alone (a pure inertia I) closed by the PI has the characteristic
    polynomial I s² + kp s + ki; placing a double pole at ``ω_b = factor·ω1`` (critically damped,
    Åström & Hägglund 2006, ch. 6) gives ``kp = 2 I ω_b``, ``ki = I ω_b²``. For the Aarsnes–Shor
    well (I = 2900 kg·m², ω1 = 1.42 rad/s) this is kp ≈ 33 kN·m·s/rad, ki ≈ 94 kN·m/rad, the
    field values' size (38 and 100)."""
    wb = factor * np.asarray(w1, dtype=float)
    return 2.0 * inertia * wb, inertia * wb * wb


def soft_torque_gains(inertia, w1, zeta, damping=0.0):
    """SoftTorque/SoftSpeed tuning (Kyllingstad & Nessjøen 2009, SPE/IADC-119660): the PI's
    integral term cancels the drive inertia at the stick-slip (first-mode) frequency,
    ``ki = I ω1²`` (so Im C(iω1) = 0), and the proportional term matches the pipe impedance,
    ``kp + C_top = ζ`` (the top's own viscous damping C_top counts: ``kp = max(ζ − C_top, 0)``).
    With C(s) = kp + C_top + ki/s + I s, |R|² = ((c−ζ)² + X²)/((c+ζ)² + X²), c = kp + C_top,
    X = Iω − ki/ω, which grows with X²: the minimum of R is at ω1, and it is 0 there."""
    kp = np.maximum(np.asarray(zeta, dtype=float) - damping, 0.0)
    return kp, inertia * np.asarray(w1, dtype=float) ** 2


def z_torque_settings(inertia, w1, zeta):
    """Z-Torque (Dwars et al. 2015, SPE/IADC-173037): impedance matching, the drive emulating the
    pipe's characteristic impedance ``ζ = J√(Gρ)`` of the top section (kp_eff = ζ), through a stiff
    speed loop (:func:`stiff_gains`) and torque feedback high-passed at ``1/τ_f = ω1/10`` (the mean
    speed is kept; R(ω1) ≈ 1/(2·10) there)."""
    kp, ki = stiff_gains(inertia, w1)
    return {"kp": kp, "ki": ki, "impedance": np.asarray(zeta, dtype=float) * 1.0,
            "torque_filter_time": 10.0 / np.asarray(w1, dtype=float)}


# ------------------------------------------------------------------ config → block
@dataclass(frozen=True)
class TopDrive:
    """The packed top drive: mode name and its block entries ``{index: value}`` (scalars or arrays
    over points), plus the gains for reporting."""

    mode: str
    entries: dict
    gains: dict

    def block(self, n):
        B = np.zeros((n, NTD))
        for i, v in self.entries.items():
            B[:, i] = v
        return B

    @property
    def variant(self) -> int:
        """The compiled variant that holds this drive (module docstring): the fewest states."""
        if self.mode == "speed":
            return V_SPEED
        if np.any(np.asarray(self.entries.get(T_LAG, 0.0)) > 0.0):
            return V_FULL
        if self.mode == "torque":
            return V_TORQUE
        if self.mode in ("pi", "soft_torque"):
            return V_PI
        return V_FULL

    def kernel_constants(self, first_state: int):
        """``(tag, constants)`` of the model kernel compiled for this drive
        (:func:`stickslip._kernel.build.specialise`): the variant ``TD``, its ``NTDS`` states, and
        ``NS`` when the drive's states come last, from index ``first_state``."""
        v = self.variant
        m = VARIANT_STATES[v]
        return VARIANT_NAMES[v], {"TD": v, "NTDS": m, "NS": first_state + m}


def _canonical(num, den, key):
    """(A, B, C, D) of N(s)/D(s) in controllable canonical form (scipy.signal.tf2ss's)."""
    num, den = np.trim_zeros(np.asarray(num, float), "f"), np.trim_zeros(np.asarray(den, float), "f")
    if den.size == 0:
        raise ConfigError(f"top_drive.{key}_denominator", "needs a non-zero coefficient")
    if num.size > den.size:
        raise ConfigError(f"top_drive.{key}_numerator", "the transfer function must be proper (degree of the "
                                                        "numerator ≤ that of the denominator)")
    if not (np.all(np.isfinite(num)) and np.all(np.isfinite(den))):
        raise ConfigError(f"top_drive.{key}_numerator", "coefficients must be finite")
    num, den = num / den[0], den / den[0]
    n = den.size - 1
    num = np.concatenate([np.zeros(n + 1 - num.size), num])
    d = num[0]
    A = np.zeros((n, n))
    if n:
        A[0, :] = -den[1:]
        A[1:, :-1] = np.eye(n - 1)
    C = num[1:] - d * den[1:]
    return A, C, d


def _linear(cfg, td):
    """Block entries of the "linear" mode: both transfer functions, block diagonal."""
    parts = []
    for key, default in (("speed", ([0.0], [1.0])), ("torque", ([0.0], [1.0]))):
        num = cfg.get(f"top_drive.{key}_numerator", default[0])
        den = cfg.get(f"top_drive.{key}_denominator", default[1])
        parts.append(_canonical(num, den, key))
    (Ae, Ce, de), (At, Ct, dt) = parts
    ne, nt = Ae.shape[0], At.shape[0]
    if ne + nt > NZ:
        raise ConfigError("top_drive.speed_denominator", f"the two transfer functions have {ne + nt} states; "
                                                         f"at most {NZ} are supported")
    den_t = np.trim_zeros(np.asarray(cfg.get("top_drive.torque_denominator", [1.0]), float), "f")
    if den_t[-1] == 0.0:
        raise ConfigError("top_drive.torque_denominator", "a pole at s = 0 (an integral of the torque) has no "
                                                          "steady state")
    den_e = np.trim_zeros(np.asarray(cfg.get("top_drive.speed_denominator", [1.0]), float), "f")
    nume = np.asarray(cfg.get("top_drive.speed_numerator", [0.0]), float)
    numt = np.asarray(cfg.get("top_drive.torque_numerator", [0.0]), float)
    integ = den_e[-1] == 0.0
    td[T_KIND] = STEADY_IMPOSED if integ else STEADY_GAIN
    td[T_GE] = 0.0 if integ else (nume[-1] if nume.size else 0.0) / den_e[-1]
    td[T_GT] = (numt[-1] if numt.size else 0.0) / den_t[-1]
    _put(td, A=_blockdiag(Ae, At), Bcol=[(range(ne), 0), (range(ne, ne + nt), 1)], C=np.concatenate([Ce, Ct]),
         D=(de, dt), L=np.concatenate([_anti_windup(Ae, Ce, de), np.zeros(nt)]))
    return {"speed_numerator": tuple(nume), "speed_denominator": tuple(den_e), "torque_numerator": tuple(numt),
            "torque_denominator": tuple(den_t)}


def _anti_windup(A, C, d):
    """Back-calculation gain of the speed transfer function's states (controllable canonical form,
    B = e_1): ``L = B/d``. Saturated, the states then follow ``z' = (A − B C/d) z + ...``, whose
    eigenvalues are the transfer function's zeros (Åström & Hägglund 2006, §6.5, observer form;
    for a PI, ``L = 1/kp``: the tracking time kp/ki of the "pi" mode). Only for a proper transfer
    function with a feedthrough ``d ≠ 0`` and its zeros in the left half-plane (minimum phase);
    otherwise no anti-windup (0): the states would not settle while saturated."""
    L = np.zeros(A.shape[0])
    if A.shape[0] == 0 or d == 0.0:
        return L
    L[0] = 1.0 / d
    Z = A.copy()
    Z[0, :] -= C / d
    if not np.all(np.linalg.eigvals(Z).real < 0.0):
        L[0] = 0.0
    return L


def _blockdiag(A1, A2):
    n1, n2 = A1.shape[0], A2.shape[0]
    A = np.zeros((n1 + n2, n1 + n2))
    A[:n1, :n1] = A1
    A[n1:, n1:] = A2
    return A


def _put(td, *, A, Bcol, C, D, L):
    """Write a realisation into the entries: A (n×n), B as a single 1 in the first state of each
    input's chain ((rows, column) pairs: controllable form), C (n), D (2), L (n)."""
    n = A.shape[0]
    td[T_NZ] = n
    for i in range(n):
        for k in range(n):
            if A[i, k] != 0.0:
                td[T_A + i * NZ + k] = A[i, k]
    for rows, col in Bcol:
        rows = list(rows)
        if rows:
            td[T_B + 2 * rows[0] + col] = 1.0
    for i in range(n):
        td[T_C + i] = C[i]
        td[T_L + i] = L[i]
    td[T_D], td[T_D + 1] = D


def _nonneg(key, v, strict=False):
    a = np.asarray(v, dtype=float)
    with np.errstate(invalid="ignore"):
        ok = np.isfinite(a) & ((a > 0) if strict else (a >= 0))
    check(key, ok, lambda: f"must be {'positive' if strict else 'non-negative'}, got {first_bad(a, ok):g}")


def _pi_entries(td, kp, ki, key_kp="top_drive.kp", key_ki="top_drive.ki", mode="pi"):
    a, b = np.asarray(kp, dtype=float), np.asarray(ki, dtype=float)
    ok = np.isfinite(a) & (a >= 0)
    check(key_kp, ok, lambda: f"{mode.upper() if mode == 'pi' else mode} mode needs kp >= 0, got {first_bad(a, ok):g}")
    ok = np.isfinite(b) & (b > 0)
    check(key_ki, ok, lambda: f"{mode.upper() if mode == 'pi' else mode} mode needs ki > 0, got {first_bad(b, ok):g}")
    td[T_NZ] = 1
    td[T_KIND] = STEADY_IMPOSED
    td[T_B] = 1.0
    td[T_C] = ki
    td[T_D] = kp
    td[T_L] = np.divide(1.0, a, out=np.zeros_like(a), where=a > 0)  # back-calculation: 1/kp


def _z_entries(td, kp, ki, zeta, tf):
    _pi_entries(td, kp, ki, mode="z_torque")
    _nonneg("top_drive.impedance", zeta, strict=True)
    _nonneg("top_drive.torque_filter_time", tf, strict=True)
    td[T_NZ] = 2
    td[T_A + 1] = 1.0 / zeta  # ∫e_m' = e − ts/ζ + ts_lp/ζ
    td[T_B + 1] = -1.0 / zeta
    td[T_A + NZ + 1] = -1.0 / tf  # ts_lp' = (ts − ts_lp)/τ_f
    td[T_B + 3] = 1.0 / tf
    td[T_C + 1] = kp / zeta  # T_c = kp e_m + ki ∫e_m
    td[T_D + 1] = -kp / zeta


def build(cfg, string):
    """The :class:`TopDrive` of a config's [top_drive] (scalars, or arrays over points).

    ``string`` gives what the tunings need, lazily: ``string.w1()`` the first-mode angular
    frequency (rad/s), ``string.zeta()`` the characteristic impedance of the top pipe section
    (N·m·s/rad; raises a one-line ConfigError when the model cannot tell), ``string.inertia`` and
    ``string.damping`` the top-drive inertia (kg·m²) and viscous damping (N·m·s/rad).
    """
    mode = cfg.get("top_drive.mode")
    td = {T_MODE: MODES[mode], T_TMAX: math.inf, T_RATE: math.inf, T_TAU: DEFAULT_TAU, T_KIND: STEADY_IMPOSED}
    gains = {}
    if mode == "torque":
        td[T_T] = cfg.require("top_drive.torque", "top_drive.mode = 'torque'")
        td[T_KIND] = STEADY_TORQUE
    else:
        td[T_W] = cfg.require("top_drive.speed", f"top_drive.mode = '{mode}'")
    if mode == "pi":
        gains = {"kp": cfg.require("top_drive.kp", "top_drive.mode = 'pi'"),
                 "ki": cfg.require("top_drive.ki", "top_drive.mode = 'pi'")}
        _pi_entries(td, gains["kp"], gains["ki"])
    elif mode == "soft_torque":
        kp, ki = (cfg.get("top_drive.kp"), cfg.get("top_drive.ki"))
        if kp is None or ki is None:
            kp0, ki0 = soft_torque_gains(string.inertia, string.w1(), string.zeta(), string.damping)
            kp, ki = (kp0 if kp is None else kp), (ki0 if ki is None else ki)
        gains = {"kp": kp, "ki": ki}
        _pi_entries(td, kp, ki, mode="soft_torque")
    elif mode == "z_torque":
        gains = {k: cfg.get(f"top_drive.{k}") for k in ("kp", "ki", "impedance", "torque_filter_time")}
        if any(v is None for v in gains.values()):
            zeta = gains["impedance"] if gains["impedance"] is not None else string.zeta()
            auto = z_torque_settings(string.inertia, string.w1(), zeta)
            gains = {k: (auto[k] if v is None else v) for k, v in gains.items()}
        _z_entries(td, gains["kp"], gains["ki"], gains["impedance"], gains["torque_filter_time"])
    elif mode == "linear":
        gains = _linear(cfg, td)
    _limits(cfg, mode, td)
    return TopDrive(mode, td, gains)


def _limits(cfg, mode, td):
    """max_torque, max_torque_rate and the rate limit's lag, checked (not in speed mode)."""
    for key in ("max_torque", "max_torque_rate", "torque_time_constant"):
        if cfg.has(f"top_drive.{key}") and mode == "speed":
            raise ConfigError(f"top_drive.{key}", "not used with top_drive.mode = 'speed' (an imposed speed takes "
                                                  "whatever torque it needs): use mode 'pi'")
    if cfg.has("top_drive.max_torque"):
        _nonneg("top_drive.max_torque", cfg.get("top_drive.max_torque"), strict=True)
        td[T_TMAX] = cfg.get("top_drive.max_torque")
    if cfg.has("top_drive.torque_time_constant") and not cfg.has("top_drive.max_torque_rate"):
        raise ConfigError("top_drive.torque_time_constant", "is the lag of the rate limit: give "
                                                            "top_drive.max_torque_rate too")
    if cfg.has("top_drive.max_torque_rate"):
        _nonneg("top_drive.max_torque_rate", cfg.get("top_drive.max_torque_rate"), strict=True)
        td[T_RATE] = cfg.get("top_drive.max_torque_rate")
        tau = cfg.get("top_drive.torque_time_constant", DEFAULT_TAU)
        _nonneg("top_drive.torque_time_constant", tau, strict=True)
        td[T_TAU] = tau
        td[T_LAG] = 1.0


def legacy(mode, surface_speed, surface_torque, kp, ki):
    """The TopDrive of a record built without a config (DrillString(top_mode=...) directly)."""
    td = {T_MODE: MODES[mode], T_TMAX: math.inf, T_RATE: math.inf, T_TAU: DEFAULT_TAU, T_KIND: STEADY_IMPOSED,
          T_W: surface_speed, T_T: surface_torque}
    if mode == "torque":
        td[T_KIND] = STEADY_TORQUE
    if mode in ("pi", "soft_torque"):
        _pi_entries(td, kp, ki)
    return TopDrive(mode, td, {"kp": kp, "ki": ki} if mode in ("pi", "soft_torque") else {})


def transfer(block, inertia, damping, s):
    """The drive's mechanical impedance C(s) = (I s + C_top + H G_e)/(1 − H G_t) seen by the string
    (perturbations: ts = −C(s) w), at complex frequencies ``s``; G_e, G_t the controller's transfer
    functions from speed error and string torque, H = 1/(1 + τ s) the rate limit's lag (if any).
    Speed mode: an infinite impedance (inf)."""
    b = np.asarray(block, dtype=float)
    s = np.asarray(s, dtype=complex)
    if int(b[T_MODE]) == MODE_SPEED:
        return np.full(s.shape, np.inf + 0j)
    n = int(b[T_NZ])
    A = b[T_A:T_A + NZ * NZ].reshape(NZ, NZ)[:n, :n]
    B = b[T_B:T_B + 2 * NZ].reshape(NZ, 2)[:n]
    C = b[T_C:T_C + n]
    D = b[T_D:T_D + 2]
    G = np.empty(s.shape + (2,), dtype=complex)
    for idx, si in np.ndenumerate(s):
        x = np.linalg.solve(si * np.eye(n) - A, B) if n else np.zeros((0, 2))
        G[idx] = C @ x + D
    if int(b[T_MODE]) == MODE_TORQUE:
        G[...] = 0.0
    H = 1.0 / (1.0 + b[T_TAU] * s) if b[T_LAG] > 0 else 1.0
    return (inertia * s + damping + H * G[..., 0]) / (1.0 - H * G[..., 1])
