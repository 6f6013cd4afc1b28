"""Linear torsional modes of a string: :func:`natural_frequencies`.

Each model declares its own (``Model.natural_frequencies``): the lumped 2-DOF drill string its
closed forms (:mod:`stickslip.models.drill_string`); the multi-section string the eigenvalues of
its lumped-mass finite-element chain (``K v = ω² M v``, M diagonal, so the symmetric tridiagonal
``M^-½ K M^-½``). Undamped: damping shifts the modes of a drill string by far less than the
discretisation does. Rigid-body (zero-frequency) modes are left out.
"""

from __future__ import annotations

import math

import numpy as np

from .errors import ConfigError

__all__ = ["natural_frequencies", "chain_frequencies", "wave_frequencies", "TOPS", "BITS"]

TOPS = ("fixed", "free", "drive")
BITS = ("free", "fixed")


def chain_frequencies(k, J, *, top="fixed", bit="free", n=3, top_spring=0.0):
    """Natural frequencies (Hz) of a chain of N + 1 inertias ``J`` (top first) joined by N springs ``k``.

    ``top``/``bit`` ``"fixed"`` holds the end node still; ``"free"`` leaves it free; ``top_spring``
    (N·m/rad) ties a free top to the ground (the PI controller's integral action). The lowest ``n``
    non-zero frequencies, ascending.
    """
    from scipy.linalg import eigh_tridiagonal

    k = np.asarray(k, dtype=float)
    J = np.asarray(J, dtype=float)
    diag = np.zeros(len(J))
    diag[:-1] += k
    diag[1:] += k
    diag[0] += top_spring
    off = -k.copy()
    lo, hi = (1 if top == "fixed" else 0), (len(J) - 1 if bit == "fixed" else len(J))
    if hi <= lo:
        return np.zeros(0)
    s = 1.0 / np.sqrt(J[lo:hi])
    d = diag[lo:hi] * s * s
    e = off[lo:hi - 1] * s[:-1] * s[1:]
    lam = eigh_tridiagonal(d, e, eigvals_only=True) if len(d) > 1 else d.copy()
    lam = lam[lam > 1e-10 * max(abs(lam).max(), 1e-300)]
    return np.sqrt(lam[:n]) / (2.0 * math.pi)


def _resolve_top(p, top):
    if top != "drive":
        return top
    resolved = {"speed": "fixed", "torque": "free", "pi": "drive", "soft_torque": "drive"}.get(p.top_mode)
    if resolved is None:
        raise ConfigError("top", f"top = 'drive' is defined for the speed, torque, pi and soft_torque modes, not "
                                 f"{p.top_mode!r}: use 'fixed' or 'free' (stickslip.linear_stability has the "
                                 "controller's modes)")
    return resolved


def wave_frequencies(tau, Z, *, top_inertia=0.0, bit_inertia=0.0, top="fixed", bit="free", n=3, top_spring=0.0):
    """Natural frequencies (Hz) of a continuous string of uniform segments (travel times ``tau`` (s)
    and impedances ``Z``, top first), by the roots of its transfer matrix: over a segment,
    ``(θ, τ)_L = [[cos φ, −sin φ/(Zω)], [Zω sin φ, cos φ]] (θ, τ)_0``, φ = ωτ_s; the top fixed
    (θ_0 = 0) or an inertia on a spring (τ_0 = (J_t ω² − k_t) θ_0), the bit fixed (θ_L = 0) or
    free with its inertia (τ_L + J_b ω² θ_L = 0). The wave solver's modes exactly (its sections
    with their travel times on the grid)."""
    from scipy.optimize import brentq

    tau, Z = np.asarray(tau, dtype=float), np.asarray(Z, dtype=float)

    def f(w):
        th, tq = (0.0, 1.0) if top == "fixed" else (1.0, top_inertia * w * w - top_spring)
        for ts, z in zip(tau, Z):
            c, s = math.cos(w * ts), math.sin(w * ts)
            th, tq = th * c - tq * s / (z * w), z * w * th * s + tq * c
            m = max(abs(th), abs(tq) / (z * w))
            th, tq = th / m, tq / m
        return th if bit == "fixed" else tq + bit_inertia * w * w * th

    dw = math.pi / tau.sum() / 64.0
    roots, w0, f0 = [], 1e-9 * dw, f(1e-9 * dw)
    while len(roots) < n:
        w1 = w0 + dw
        f1 = f(w1)
        if f0 * f1 < 0.0:
            r = brentq(f, w0, w1, xtol=1e-14 * w1, rtol=1e-15)
            if abs(f(r)) < 1e-6:  # a sign change of a root, not of the normalisation
                roots.append(r)
        w0, f0 = w1, f1
    return np.array(roots) / (2.0 * math.pi)


def _axial_modes(p, top, bit, n):
    """The axial wave's modes (``dynamics.axial = true``): its cells, each crossed in Δt. ``top``:
    ``"fixed"`` (the block speed imposed), ``"free"`` (a constant hook load), ``"drive"`` the hoist's
    mode (rate: fixed, load: free); ``bit``: ``"free"`` (off bottom, or a constant WOB) or
    ``"fixed"``."""
    ax = getattr(p, "axial", None)
    if ax is None:
        raise ConfigError("motion", "'axial' needs dynamics.method = 'characteristics' with dynamics.axial = true")
    if top == "drive":
        top = "fixed" if ax.hoist == "rate" else "free"
    Z = np.asarray(ax.impedance, dtype=float)
    return wave_frequencies(np.full(Z.size, float(p.time_step)), Z, top=top, bit=bit, n=n)


def natural_frequencies(config, n=3, top="fixed", bit="free", motion="torsional"):
    """The lowest ``n`` natural frequencies (Hz) of a config's string, ascending (numpy array).

    ``motion``: ``"torsional"`` or ``"axial"`` (the wave solver's axial string, ``dynamics.axial =
    true``: its cells each crossed in the common step, ``top`` fixed = the block speed imposed).
    With ``dynamics.method = "characteristics"`` the modes of the wave solver's string (continuous
    sections, each crossed in a whole number of its time steps: :func:`wave_frequencies`).
    ``top="fixed"`` is ideal speed control; ``"free"`` a free top-drive inertia; ``"drive"`` the top
    drive with its controller (speed mode: fixed; torque mode: free; PI and SoftTorque: the integral gain ki as a
    torsional spring to the ground, the proportional gain being a damper). ``bit="free"`` (off or
    on bottom, sliding) or ``"fixed"`` (stuck). The 2-DOF string returns its closed form; rigid-body
    modes are left out, so fewer than ``n`` may come back.
    """
    from .config import load_config

    cfg = load_config(config)
    if motion not in ("torsional", "axial"):
        raise ConfigError("motion", f"must be 'torsional' or 'axial', got {motion!r}")
    if top not in TOPS:
        raise ConfigError("top", f"must be one of {', '.join(TOPS)}, got {top!r}")
    if bit not in BITS:
        raise ConfigError("bit", f"must be one of {', '.join(BITS)}, got {bit!r}")
    if not (isinstance(n, (int, np.integer)) and n >= 1):
        raise ConfigError("n", f"must be a whole number of at least 1, got {n!r}")
    modes = cfg.spec.natural_frequencies  # the model's own (Model.natural_frequencies)
    if modes is None:
        raise ConfigError("model", f"natural frequencies are defined for drill_string and multi_section, not {cfg.model!r}")
    p = cfg.params
    if motion == "axial":
        return _axial_modes(p, top, bit, n)
    top = _resolve_top(p, top)
    if top != "fixed" and not np.all(np.isfinite(p.top_inertia)):
        raise ConfigError("top_drive.inertia", f"missing required value (top = {top!r})")
    return modes(p, top, bit, n)
