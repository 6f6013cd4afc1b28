"""Linear torsional modes of a string: :func:`natural_frequencies`.

For the lumped 2-DOF drill string the closed forms; for the multi-section string the eigenvalues of
its lumped-mass finite-element chain (``K v = ω² M v``, M diagonal, so the symmetric tridiagonal
``M^-½ K M^-½``). Undamped: damping shifts the modes of a drill string by far less than the
discretisation does. Rigid-body (zero-frequency) modes are left out.
"""

from __future__ import annotations

import math

import numpy as np

from .errors import ConfigError

__all__ = ["natural_frequencies", "chain_frequencies", "TOPS", "BITS"]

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


def _two_dof(p, top, bit, n):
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


def _resolve_top(p, top):
    if top != "drive":
        return top
    resolved = {"speed": "fixed", "torque": "free", "pi": "drive", "soft_torque": "drive"}.get(p.top_mode)
    if resolved is None:
        raise ConfigError("top", f"top = 'drive' is defined for the speed, torque, pi and soft_torque modes, not "
                                 f"{p.top_mode!r}: use 'fixed' or 'free' (stickslip.linear_stability has the "
                                 "controller's modes)")
    return resolved


def natural_frequencies(config, n=3, top="fixed", bit="free"):
    """The lowest ``n`` natural frequencies (Hz) of a config's string, ascending (numpy array).

    ``top="fixed"`` is ideal speed control; ``"free"`` a free top-drive inertia; ``"drive"`` the top
    drive with its controller (speed mode: fixed; torque mode: free; PI and SoftTorque: the integral gain ki as a
    torsional spring to the ground, the proportional gain being a damper). ``bit="free"`` (off or
    on bottom, sliding) or ``"fixed"`` (stuck). The 2-DOF string returns its closed form; rigid-body
    modes are left out, so fewer than ``n`` may come back.
    """
    from .config import load_config

    cfg = load_config(config)
    if top not in TOPS:
        raise ConfigError("top", f"must be one of {', '.join(TOPS)}, got {top!r}")
    if bit not in BITS:
        raise ConfigError("bit", f"must be one of {', '.join(BITS)}, got {bit!r}")
    if not (isinstance(n, (int, np.integer)) and n >= 1):
        raise ConfigError("n", f"must be a whole number of at least 1, got {n!r}")
    p = cfg.params
    top = _resolve_top(p, top)
    if cfg.model == "drill_string":
        if top != "fixed" and not np.isfinite(p.top_inertia):
            raise ConfigError("top_drive.inertia", f"missing required value (top = {top!r})")
        return _two_dof(p, top, bit, n)
    if cfg.model != "multi_section":
        raise ConfigError("model", f"natural frequencies are defined for drill_string and multi_section, not {cfg.model!r}")
    if top != "fixed" and not np.all(np.isfinite(p.top_inertia)):
        raise ConfigError("top_drive.inertia", f"missing required value (top = {top!r})")
    spring = float(p.ki) if top == "drive" else 0.0
    return chain_frequencies(np.ravel(p.stiffness), np.ravel(p.node_inertia), top="free" if top == "drive" else top,
                             bit=bit, n=n, top_spring=spring)
