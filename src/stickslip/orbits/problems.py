"""The two continuation problems, in scaled unknowns ``z = (x / sc, (p − p0) / span)``.

``EquilibriumProblem``: ``F = τ · rhs / sc`` over the dynamic states (steady rotation in a slip
mode); its test functions are the largest real part of the eigenvalues (Hopf) and the tangent's
parameter component (fold). ``OrbitProblem``: ``F = (Π(x) − x) / sc`` (the return map to the
``m``-th maximum of the bit speed); tests: ``∏ (μ − 1)`` over the nontrivial multipliers (fold: an
orbit branch turns back only where ``DΠ − I`` is singular, a multiplier passing +1; the tangent's
parameter component also flips where the finite difference in the parameter straddles a nonsmooth
end, which is no fold), the real multipliers' distance to −1 (period doubling), and ``min Ω / sc``
(grazing: zero where a slip orbit first touches zero speed, turning into a stick-slip orbit).
A stick-slip branch that ends without a fold (the speed-driven string's, where the stick phase
shrinks to nothing) has its end located by :meth:`OrbitProblem.end_point`.
"""

from __future__ import annotations

import numpy as np

from . import _flow
from .arclength import RESIDUAL_TOL
from .shooting import multipliers_of, section_multipliers

__all__ = ["Family", "EquilibriumProblem", "OrbitProblem"]


class Family:
    """A config with one numeric key varied: the engine at each value, and the scaling."""

    def __init__(self, cfg, key, start, stop):
        self.cfg, self.key = cfg, key
        self.set = _flow.parameter_setter(cfg, key)
        self.p0, self.p1 = float(start), float(stop)
        self.span = abs(self.p1 - self.p0) or max(abs(self.p0), 1.0)
        self._cache = {}
        pt = self.pt(self.p0)
        self.idx, self.tau = pt.idx, pt.tau
        self.sc = pt.sc[pt.idx].copy()
        self.NS, self.BIT_SPEED = pt.eng.NS, pt.eng.SPEED

    def pt(self, p):
        p = float(p)
        got = self._cache.get(p)
        if got is None:
            if len(self._cache) > 256:
                self._cache.clear()
            got = self._cache[p] = _flow.point(self.set(p))
        return got

    def p(self, z):
        return self.p0 + z[-1] * self.span

    def state(self, z):
        """The full state and the engine at ``z``."""
        pt = self.pt(self.p(z))
        y = np.zeros(self.NS)
        pt.eng.impose(pt.P, y)
        y[self.idx] = z[:-1] * self.sc
        return y, pt

    def z(self, y, p):
        return np.append(y[self.idx] / self.sc, (p - self.p0) / self.span)


class _Problem:
    step = 1e-6
    residual_tol = RESIDUAL_TOL  # |F| an accepted point must meet (arclength.corrector)

    def __init__(self, fam, mode):
        self.fam, self.mode = fam, int(mode)
        self.n = len(fam.idx)

    def jac(self, z):
        J = np.empty((self.n, self.n + 1))
        for c in range(self.n + 1):
            zp, zm = z.copy(), z.copy()
            zp[c] += self.step
            zm[c] -= self.step
            J[:, c] = (self.F(zp) - self.F(zm)) / (2.0 * self.step)
        return J


class EquilibriumProblem(_Problem):
    kind = "equilibrium"

    def F(self, z):
        y, pt = self.fam.state(z)
        return pt.rhs(y, self.mode)[self.fam.idx] * self.fam.tau / self.fam.sc

    def info(self, z, J, t):
        lam = np.linalg.eigvals(J[:, :self.n]) / self.fam.tau
        y, _ = self.fam.state(z)
        w = float(y[self.fam.BIT_SPEED])
        top = float(np.max(lam.real))
        rec = dict(stable=top < 0.0, bit_speed_max=w, bit_speed_min=w, bit_speed_mean=w, period=np.nan,
                   stick_fraction=0.0, multiplier=top, kind=self.kind, eigenvalues=lam)
        tests = {"hopf": top * self.fam.tau, "fold": t[-1]}
        return rec, tests


class OrbitProblem(_Problem):
    kind = "periodic"
    step = 1e-5

    def __init__(self, fam, mode, m=1, slip=False):
        super().__init__(fam, mode)
        self.m = int(m)
        self.slip = bool(slip)  # slip orbits: the smooth slip flow (valid while min Ω > 0)

    def sec(self, pt):
        return pt.eng.SEC_MAX_SLIP if self.slip else pt.eng.SEC_MAX

    def F(self, z):
        y, pt = self.fam.state(z)
        y_end = pt.flow(y, self.mode, self.sec(pt), self.m)[0]
        return (y_end[self.fam.idx] - y[self.fam.idx]) / self.fam.sc

    def info(self, z, J, t):
        fam = self.fam
        y, pt = fam.state(z)
        D = np.diag(fam.sc)
        DP = D @ (J[:, :self.n] + np.eye(self.n)) @ np.linalg.inv(D)
        mu = section_multipliers(pt, y, self.mode, DP)
        _, out, _ = pt.flow(y, self.mode, self.sec(pt), self.m)
        e = pt.eng
        T = float(out[e.FL_T])
        stick = float(out[e.FL_STUCK]) / T
        wmin = float(out[e.FL_MIN])
        if self.slip and near_grazing(wmin / fam.sc[list(fam.idx).index(fam.BIT_SPEED)]):
            mu = variational_multipliers(pt, y, self.mode, T)
        elif stick > 0.0 and not self.slip:  # an orbit that sticks: the saltation form (finite
            # differences through the events straddle a stick phase that shrinks to nothing)
            from .saltation import monodromy_at

            mu = multipliers_of(monodromy_at(pt, y, self.mode, self.m), pt.rhs(y, self.mode)[fam.idx])
        big = float(np.max(np.abs(mu))) if len(mu) else 0.0
        rec = dict(stable=big < 1.0, bit_speed_max=float(out[e.FL_MAX]), bit_speed_min=wmin,
                   bit_speed_mean=float(out[e.CYCLIC] - y[e.CYCLIC]) / T, period=T, stick_fraction=stick,
                   multiplier=big, kind=self.kind, multipliers=mu, state=y, mode=self.mode,
                   orbit="stick-slip" if (stick > 0.0 or wmin <= 0.0) else "slip")
        tests = orbit_tests(mu, wmin / fam.sc[list(fam.idx).index(fam.BIT_SPEED)] if self.slip else np.nan)
        return rec, tests

    def end_point(self, z, t, rec, direction):
        """The exact end of a stable stick-slip branch past its last point ``z`` (tangent ``t``,
        going in ``direction`` = ±1 of the parameter), or None: the last parameter value (to
        ``LOCATE_TOL`` of the range) at which forward iteration of the return map from the last
        orbit still converges on an orbit that sticks (strongly stable orbits only: largest
        ``|μ| < END_CONTRACTION``). The point there has its multipliers in saltation form (the
        finite differences through the events straddle the end)."""
        if self.slip or rec["stick_fraction"] <= 0.0 or not rec["multiplier"] < END_CONTRACTION:
            return None
        fam = self.fam
        y0, _ = fam.state(z)
        a, ya = z[-1], _settle(fam.pt(fam.p(z)), y0, self.mode, self.m)
        if ya is None:
            return None
        step = END_FIRST_STEP
        while step > LOCATE_TOL:
            yb = _settle(fam.pt(fam.p0 + (a + direction * step) * fam.span), ya, self.mode, self.m)
            if yb is None:
                step *= 0.5
            else:
                a, ya, step = a + direction * step, yb, 2.0 * step
        return self._saltation_point(ya, fam.p0 + a * fam.span, t)

    def _saltation_point(self, y, p, t):
        """``(z, t, rec, tests)`` of the stick-slip orbit through the section point ``y`` at ``p``,
        its multipliers from the monodromy in saltation form."""
        from .saltation import monodromy_at

        fam = self.fam
        pt = fam.pt(p)
        M = monodromy_at(pt, y, self.mode, self.m)
        mu = multipliers_of(M, pt.rhs(y, self.mode)[fam.idx])
        _, out, _ = pt.flow(y, self.mode, pt.eng.SEC_MAX, self.m)
        e = pt.eng
        T = float(out[e.FL_T])
        big = float(np.max(np.abs(mu))) if len(mu) else 0.0
        rec = dict(stable=big < 1.0, bit_speed_max=float(out[e.FL_MAX]), bit_speed_min=float(out[e.FL_MIN]),
                   bit_speed_mean=float(out[e.CYCLIC] - y[e.CYCLIC]) / T, period=T,
                   stick_fraction=float(out[e.FL_STUCK]) / T, multiplier=big, kind=self.kind, multipliers=mu,
                   state=y, mode=self.mode, orbit="stick-slip")
        return fam.z(y, p), t, rec, orbit_tests(mu, np.nan)


#: the largest |multiplier| of a stick-slip orbit whose branch end is located by forward iteration
END_CONTRACTION = 0.5
END_FIRST_STEP = 1e-6  # of the scaled parameter: the first trial step past the last point
LOCATE_TOL = 1e-10


def _settle(pt, y, mode, m, tol=1e-11, maxit=40):
    """The section point of the stick-slip orbit forward iteration of the return map converges on
    from ``y`` (full state), or None (no return, no convergence, or an orbit that does not stick)."""
    from ._flow import ReturnFailed

    y = y.copy()
    pt.eng.impose(pt.P, y)
    s = pt.sc[pt.idx]
    for _ in range(maxit):
        try:
            y_new, out, _ = pt.flow(y, mode, pt.eng.SEC_MAX, m)
        except ReturnFailed:
            return None
        if float(out[pt.eng.FL_STUCK]) <= 0.0:
            return None
        done = np.max(np.abs(y_new[pt.idx] - y[pt.idx]) / s) < tol
        y = y_new
        if done:
            return y
    return None


#: least bit speed (of its scale) below which a slip orbit's multipliers come from the variational
#: equation: the finite differences of the flow straddle the slip law's kink at zero speed there
#: (the shipped string's multiplier fell from 128.3 to 124.9 over the last points to the grazing)
NEAR_GRAZING = 2e-4


def near_grazing(least):
    return least < NEAR_GRAZING


def variational_multipliers(pt, y, mode, T):
    """The nontrivial multipliers of the slip orbit through ``y`` (period ``T``), from the monodromy
    by the variational equation (:func:`.saltation.variational_segment`)."""
    from .saltation import variational_segment

    return multipliers_of(variational_segment(pt, y, mode, T), pt.rhs(y, mode)[pt.idx])


def orbit_tests(mu, grazing):
    """The test functions of an orbit with nontrivial multipliers ``mu`` (fold: ``∏ Re(μ − 1)``,
    real for complex pairs up to sign; period doubling: the least real multiplier + 1)."""
    real = mu[np.abs(mu.imag) <= 1e-9 * np.maximum(1.0, np.abs(mu))].real
    fold = float(np.prod(mu - 1.0).real) if len(mu) else -1.0
    return {"fold": fold, "period_doubling": float(np.min(real) + 1.0) if len(real) else 1.0, "grazing": grazing}
