"""Periodic orbits by shooting on the Poincaré section at maxima of the bit speed.

The unknowns are the dynamic states ``x`` at a section point; the residual is ``R(x) = Π(x) − x``,
``Π`` the return map (the flow to the ``m``-th maximum of the bit speed, exact events on the way).
Since ``Π`` is constant along the flow direction, ``DΠ`` has the eigenvalue 0 there instead of the
trivial Floquet multiplier 1, and ``DΠ − I`` is regular at an isolated orbit: plain Newton applies
to stable and unstable orbits alike. ``DΠ`` is taken by central differences through the events;
the nontrivial Floquet multipliers are its eigenvalues on the section's tangent space.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass, field, replace

import numpy as np

from ..errors import ConfigError
from ..system import run_settings
from . import _flow

__all__ = ["PeriodicOrbit", "periodic_orbit", "return_jacobian", "monodromy", "orbit_at", "OrbitSwitchWarning"]


class OrbitSwitchWarning(UserWarning):
    """Newton converged on an orbit of another kind than the cycle the guess was near."""

#: relative finite-difference step (of each state's scale)
FD_STEP = 1e-5


@dataclass(frozen=True)
class PeriodicOrbit:
    """A periodic orbit: its section point, period, Floquet multipliers and summary.

    ``state`` the full state at the section (a maximum of the bit speed), ``mode`` the slip mode
    there, ``returns`` the section returns per period. ``multipliers`` the nontrivial Floquet
    multipliers (``len(states) − 1``), ``monodromy`` the monodromy matrix over ``states`` (the
    period's flow map, by finite differences through the events; it has the trivial multiplier 1
    besides ``multipliers``), ``return_jacobian`` the Jacobian of the return map. ``guess_kind`` the
    kind of the guess's own first return ("slip": the bit kept turning; "stick-slip"; "" without a
    guess) and ``guess_distance`` the distance of its section point from the orbit's (the largest
    over the states, in units of their scales).
    """

    state: np.ndarray
    mode: int
    period: float
    returns: int
    states: tuple
    multipliers: np.ndarray
    monodromy: np.ndarray
    return_jacobian: np.ndarray
    bit_speed_max: float
    bit_speed_min: float
    bit_speed_mean: float
    stick_fraction: float
    residual: float
    events: np.ndarray = field(repr=False, default=None)
    guess_kind: str = ""
    guess_distance: float = float("nan")

    @property
    def stable(self) -> bool:
        return bool(np.all(np.abs(self.multipliers) < 1.0))

    @property
    def kind(self) -> str:
        return "stick-slip" if (self.stick_fraction > 0.0 or self.bit_speed_min <= 0.0) else "slip"

    @property
    def largest_multiplier(self) -> float:
        return float(np.max(np.abs(self.multipliers))) if len(self.multipliers) else 0.0


def _ret(pt, x, y_ref, mode, m, sec=None):
    y = y_ref.copy()
    y[pt.idx] = x
    y_end, out, _ = pt.flow(y, mode, pt.eng.SEC_MAX if sec is None else sec, m)
    return y_end[pt.idx], out


def return_jacobian(pt, y, mode, m=1, step=FD_STEP, sec=None):
    """``DΠ`` over the dynamic states at the full state ``y``, by central differences."""
    n = len(pt.idx)
    J = np.empty((n, n))
    x = y[pt.idx]
    for c in range(n):
        d = step * pt.sc[pt.idx[c]]
        xp, xm = x.copy(), x.copy()
        xp[c] += d
        xm[c] -= d
        J[:, c] = (_ret(pt, xp, y, mode, m, sec)[0] - _ret(pt, xm, y, mode, m, sec)[0]) / (2.0 * d)
    return J


def monodromy(pt, y, mode, period, step=FD_STEP):
    """The monodromy matrix: the Jacobian of the flow over one period, through the events."""
    n = len(pt.idx)
    M = np.empty((n, n))
    for c in range(n):
        d = step * pt.sc[pt.idx[c]]
        cols = []
        for s in (d, -d):
            yy = y.copy()
            yy[pt.idx[c]] += s
            cols.append(pt.flow(yy, mode, pt.eng.SEC_TIME, t_stop=period)[0][pt.idx])
        M[:, c] = (cols[0] - cols[1]) / (2.0 * d)
    return M


def multipliers_of(M, f):
    """Nontrivial Floquet multipliers: eigenvalues of the monodromy ``M`` on the orthogonal
    complement of the flow direction ``f`` (an eigenvector of ``M`` with eigenvalue 1)."""
    n = len(f)
    if n == 1:
        return np.zeros(0, dtype=complex)
    q, _ = np.linalg.qr(np.column_stack([f, np.eye(n)]))
    B = q[:, 1:n]
    return np.linalg.eigvals(B.T @ M @ B)


def section_multipliers(pt, y, mode, DP):
    """Eigenvalues of ``DΠ`` on the tangent space of the section ``{dΩ/dt = 0}`` at ``y``."""
    n = len(pt.idx)
    if n == 1:
        return np.zeros(0, dtype=complex)
    g = np.empty(n)
    b = pt.eng.SPEED
    for c in range(n):
        d = FD_STEP * pt.sc[pt.idx[c]]
        yp, ym = y.copy(), y.copy()
        yp[pt.idx[c]] += d
        ym[pt.idx[c]] -= d
        g[c] = (pt.rhs(yp, mode)[b] - pt.rhs(ym, mode)[b]) / (2.0 * d)
    # orthonormal basis of the tangent space {v : g·v = 0} (DΠ maps into it)
    q, _ = np.linalg.qr(np.column_stack([g, np.eye(n)]))
    B = q[:, 1:n]
    return np.linalg.eigvals(B.T @ DP @ B)


def newton(pt, y, mode, m=1, tol=1e-10, maxit=25, sec=None):
    """Newton on ``Π(x) − x``; returns the converged section state (full) and its residual.
    ``sec``: the engine's section (default SEC_MAX; SEC_MAX_SLIP for the smooth slip flow)."""
    x = y[pt.idx].copy()
    s = pt.sc[pt.idx]
    for _ in range(maxit):
        px, _ = _ret(pt, x, y, mode, m, sec)
        r = px - x
        if np.max(np.abs(r) / s) < tol:
            y = y.copy()
            y[pt.idx] = px
            return y, float(np.max(np.abs(r) / s))
        yy = y.copy()
        yy[pt.idx] = x
        J = return_jacobian(pt, yy, mode, m, sec=sec) - np.eye(len(x))
        dx = np.linalg.solve(J, -r)
        x = x + dx
    raise _flow.ReturnFailed("Newton on the return map did not converge")


def orbit_at(pt, y, mode, m=1, tol=1e-10, with_monodromy=True):
    """The periodic orbit through the section point nearest ``y`` (Newton), fully characterised."""
    y, res = newton(pt, y, mode, m, tol)
    return characterise(pt, y, mode, m, res, with_monodromy)


def characterise(pt, y, mode, m, res=0.0, with_monodromy=True):
    """Period, summary and multipliers of the orbit whose section point is ``y``."""
    _, out, ev = pt.flow(y, mode, pt.eng.SEC_MAX, m, nev=64)
    e = pt.eng
    T = float(out[e.FL_T])
    DP = return_jacobian(pt, y, mode, m)
    M = monodromy(pt, y, mode, T) if with_monodromy else np.full_like(DP, np.nan)
    mean = (out[e.CYCLIC] - y[e.CYCLIC]) / T
    return PeriodicOrbit(state=y.copy(), mode=int(mode), period=T, returns=int(m), states=pt.names,
                         multipliers=section_multipliers(pt, y, mode, DP), monodromy=M, return_jacobian=DP,
                         bit_speed_max=float(out[e.FL_MAX]), bit_speed_min=float(out[e.FL_MIN]),
                         bit_speed_mean=float(mean), stick_fraction=float(out[e.FL_STUCK]) / T,
                         residual=res, events=ev)


def _simulated_guess(cfg, pt):
    """A section point of the cycle the config's own run settles on."""
    e = pt.eng
    _, G = run_settings(cfg, stop=True)
    y0 = np.zeros(e.NS)
    R = np.empty(e.NR)
    empty = np.empty(0)
    e.integrate(pt.P, pt.tw, pt.tT, y0, e.AUTO, G, empty, np.empty((0, e.NS)), np.empty((0, e.NOUT)),
                np.empty((0, e.NC)), R)
    if not np.isfinite(R[e.R_PERIOD]):
        raise ConfigError("guess", "the config's run settles on no cycle (steady or stuck): give a guess")
    return R[e.R_Y:e.R_Y + e.NS].copy(), int(R[e.R_MODE])


def _returns(pt, y, mode, tol=1e-4):
    """The smallest number of section returns (≤ 6) after which the state repeats."""
    s = pt.sc[pt.idx]
    yy = y
    for m in range(1, 7):
        yy = pt.flow(yy, mode, pt.eng.SEC_MAX, 1)[0]
        if np.max(np.abs(yy[pt.idx] - y[pt.idx]) / s) < tol:
            return m
    return 1


def _guess_state(cfg, pt, guess):
    e = pt.eng
    if guess is None:
        y, mode = _simulated_guess(cfg, pt)
    elif isinstance(guess, PeriodicOrbit):
        return guess.state.copy(), guess.mode, guess.returns, guess.kind, None
    else:
        y = np.zeros(e.NS)
        if isinstance(guess, dict):
            names = [v.name for v in _model_states(cfg)]
            for k, v in guess.items():
                if k not in names:
                    raise ConfigError("guess", f"unknown state {k!r}; one of {', '.join(names)}")
                y[names.index(k)] = float(v)
        else:
            g = np.asarray(guess, dtype=float)
            if g.shape != (e.NS,):
                raise ConfigError("guess", f"expected {e.NS} state values, got shape {g.shape}")
            y[:] = g
        e.impose(pt.P, y)
        mode = e.AUTO
    y0 = y.copy()
    y, out, _ = pt.flow(y, mode, e.SEC_MAX, 1)  # onto the section (the next maximum after a minimum)
    return y, int(out[e.FL_MODE]), None, _return_kind(out, e), y0


def _return_kind(out, e):
    return "slip" if out[e.FL_STUCK] <= 0.0 and out[e.FL_MIN] > 0.0 else "stick-slip"


def _model_states(cfg):
    from ..system import model_of

    return model_of(cfg.params).states


def periodic_orbit(cfg, guess=None, *, returns=None, tol=1e-10):
    """The periodic orbit near ``guess``, by shooting with the exact event-driven integrator.

    ``guess``: None (the cycle the config's own run settles on), a :class:`PeriodicOrbit`, a full
    state vector, or ``{state name: value}`` (SI; e.g. ``{"twist": ..., "bit_speed": ...}``).
    Works for stable and unstable orbits, with or without stick phases. The result says which
    orbit it is (``kind``) and how far from the guess (``guess_distance``). A guess whose first
    return keeps the bit turning is shot on the smooth slip flow as well when Newton through the
    events lands on a stick-slip orbit (an unstable slip orbit repels the return map's iterates
    into the stick-slip basin); an :class:`OrbitSwitchWarning` says when the orbit found is still
    of another kind than the guess's cycle. Raises :class:`~stickslip.errors.ConfigError` (field
    ``guess``) when Newton finds no orbit there.
    """
    from ..config import load_config

    cfg = load_config(cfg)
    from ..models.delay_base import refuse_delay_model

    refuse_delay_model(cfg, "periodic_orbit")
    pt = _flow.point(cfg)
    y, mode, m, kind, raw = _guess_state(cfg, pt, guess)
    m = returns or m or _returns(pt, y, mode)
    orbit = _shoot(pt, y, mode, m, tol, kind, raw)
    d = float(np.max(np.abs(orbit.state[pt.idx] - y[pt.idx]) / pt.sc[pt.idx]))
    if guess is not None and orbit.kind != kind:
        warnings.warn(f"periodic_orbit: the guess's cycle is a {kind} one, but Newton converged on a "
                      f"{'stable' if orbit.stable else 'unstable'} {orbit.kind} orbit {d:.2g} (of the state "
                      "scales) from it: not the orbit the guess was near", OrbitSwitchWarning, stacklevel=2)
    return replace(orbit, guess_kind=kind if guess is not None else "", guess_distance=d)


def _shoot(pt, y, mode, m, tol, kind, raw=None):
    """Newton through the events; for a slip guess that lands elsewhere, Newton on the smooth slip
    flow too, from the guess itself (its first section point is a return later, amplified by an
    unstable orbit's multiplier) and from that point; an orbit of the slip flow is the system's
    while its least bit speed is positive."""
    try:
        orbit = orbit_at(pt, y, mode, m, tol)
    except (_flow.ReturnFailed, np.linalg.LinAlgError) as exc:
        orbit, failure = None, exc
    if kind == "slip" and (orbit is None or orbit.kind != "slip") and mode != pt.eng.STUCK:
        for start in ([] if raw is None else [raw]) + [y]:
            try:
                ys, res = newton(pt, start, mode, m, tol, sec=pt.eng.SEC_MAX_SLIP)
                slip = characterise(pt, ys, mode, m, res)
            except (_flow.ReturnFailed, np.linalg.LinAlgError):
                continue
            if slip.kind == "slip":
                return slip
    if orbit is None:
        raise ConfigError("guess", f"no periodic orbit found from this guess ({failure})") from None
    return orbit
