"""Multiple shooting for strongly unstable slip orbits (issue 11).

Single shooting solves ``Π(x) = x`` over one whole period, so the integrator's error is amplified
by the orbit's largest multiplier (several hundred near the grazing at WOB ≥ 140 kN) and Newton
stalls. Here the period is cut into ``N`` segments of equal duration ``T/N`` on the smooth slip
flow (the engine's event-free ``SEC_FROZEN`` flow): the unknowns are the segments' start states
``x_0 … x_{N−1}`` and the period ``T``, the equations the continuity conditions
``φ(x_i, T/N) = x_{i+1}`` (``x_N = x_0``) and the phase condition ``dΩ/dt(x_0) = 0`` (a maximum of
the bit speed, as the single-shooting section). Each segment amplifies errors by only about
``μ^{1/N}``. The Jacobian is assembled from the segment Jacobians ``Φ_i`` (central differences),
the flow's end velocities (``∂φ/∂T``) and differences in the parameter; the monodromy matrix is the
product ``Φ_{N−1} ⋯ Φ_0``, whose nontrivial eigenvalues (on the complement of the flow direction)
are the Floquet multipliers.
"""

from __future__ import annotations

import numpy as np

from .arclength import RESIDUAL_TOL
from .shooting import multipliers_of

__all__ = ["MultipleShootingProblem", "from_single", "segment", "segments_of", "multipliers_of", "SEGMENTS"]

#: segments per period
SEGMENTS = 12
FD_STEP = 1e-6  # of each state's scale


def segments_of(pt, y, mode, T, N):
    """The start states (full) of ``N`` equal-time segments of the slip orbit through ``y``."""
    ys, yy = [y.copy()], y.copy()
    for _ in range(N - 1):
        yy = pt.flow(yy, mode, pt.eng.SEC_FROZEN, t_stop=T / N)[0]
        yy[pt.eng.CYCLIC] = y[pt.eng.CYCLIC]
        ys.append(yy.copy())
    return ys


def segment(pt, y, mode, dt, jacobian=True):
    """``(end state over the dynamic states, flow summary, Φ)`` of one slip segment of length dt."""
    end, out, _ = pt.flow(y, mode, pt.eng.SEC_FROZEN, t_stop=dt)
    if not jacobian:
        return end[pt.idx], out, None
    n = len(pt.idx)
    Phi = np.empty((n, n))
    for c in range(n):
        d = FD_STEP * pt.sc[pt.idx[c]]
        yp, ym = y.copy(), y.copy()
        yp[pt.idx[c]] += d
        ym[pt.idx[c]] -= d
        Phi[:, c] = (pt.flow(yp, mode, pt.eng.SEC_FROZEN, t_stop=dt)[0][pt.idx]
                     - pt.flow(ym, mode, pt.eng.SEC_FROZEN, t_stop=dt)[0][pt.idx]) / (2.0 * d)
    return end[pt.idx], out, Phi


class MultipleShootingProblem:
    """Slip orbits in the continuation's scaled unknowns ``z = (x_0/sc, w·x_1/sc, …, w·x_{N−1}/sc,
    T/T0, (p − p0)/span)``, ``w = 1/√(N − 1)`` (so that the arclength weighs the orbit about as single
    shooting does). Same ``F``/``jac``/``info`` contract as :class:`~.problems.OrbitProblem`."""

    kind = "periodic"
    step = 1e-6  # of the scaled parameter, for ∂F/∂p
    residual_tol = RESIDUAL_TOL  # |F| an accepted point must meet (arclength.corrector)

    def __init__(self, fam, mode, T0, N=SEGMENTS):
        self.fam, self.mode, self.T0, self.N = fam, int(mode), float(T0), int(N)
        self.n = len(fam.idx)
        self.slip = True
        self.w = np.r_[1.0, np.full(self.N - 1, 1.0 / np.sqrt(self.N - 1))]

    def unpack(self, z):
        """``(engine, full start states, period)`` at ``z``."""
        fam, n = self.fam, self.n
        pt = fam.pt(fam.p(z))
        ys = []
        for i in range(self.N):
            y = np.zeros(fam.NS)
            pt.eng.impose(pt.P, y)
            y[fam.idx] = z[i * n:(i + 1) * n] * fam.sc / self.w[i]
            ys.append(y)
        return pt, ys, z[-2] * self.T0

    def pack(self, ys, T, p):
        fam = self.fam
        x = np.concatenate([ys[i][fam.idx] / fam.sc * self.w[i] for i in range(self.N)])
        return np.r_[x, T / self.T0, (p - fam.p0) / fam.span]

    def _residual(self, pt, ys, T, jacobian):
        fam, N = self.fam, self.N
        segs = [segment(pt, y, self.mode, T / N, jacobian) for y in ys]
        F = np.concatenate([(segs[i][0] - ys[(i + 1) % N][fam.idx]) / fam.sc for i in range(N)])
        phase = pt.rhs(ys[0], self.mode)[fam.BIT_SPEED] * fam.tau / fam.sc[self._b]
        return np.r_[F, phase], segs

    @property
    def _b(self):
        return list(self.fam.idx).index(self.fam.BIT_SPEED)

    def F(self, z):
        return self._residual(*self.unpack(z), jacobian=False)[0]

    def jac(self, z):
        fam, n, N = self.fam, self.n, self.N
        pt, ys, T = self.unpack(z)
        _, segs = self._residual(pt, ys, T, jacobian=True)
        J = np.zeros((n * N + 1, n * N + 2))
        D = fam.sc
        for i, (end, _, Phi) in enumerate(segs):
            rows, j = slice(i * n, (i + 1) * n), (i + 1) % N
            J[rows, i * n:(i + 1) * n] += (Phi * D[None, :] / D[:, None]) / self.w[i]
            J[rows, j * n:(j + 1) * n] -= np.eye(n) / self.w[j]
            y_end = ys[i].copy()
            y_end[fam.idx] = end
            J[rows, -2] = pt.rhs(y_end, self.mode)[fam.idx] / D * self.T0 / N
        J[-1, :n] = self._phase_gradient(pt, ys[0])
        zp, zm = z.copy(), z.copy()
        zp[-1] += self.step
        zm[-1] -= self.step
        J[:, -1] = (self.F(zp) - self.F(zm)) / (2.0 * self.step)
        return J

    def summaries(self, z):
        """The engine's flow summaries of the segments at ``z``."""
        pt, ys, T = self.unpack(z)
        return [segment(pt, y, self.mode, T / self.N, False)[1] for y in ys]

    def _phase_gradient(self, pt, y):
        fam, g = self.fam, np.empty(self.n)
        for c in range(self.n):
            d = FD_STEP * fam.sc[c]
            yp, ym = y.copy(), y.copy()
            yp[fam.idx[c]] += d
            ym[fam.idx[c]] -= d
            g[c] = (pt.rhs(yp, self.mode)[fam.BIT_SPEED] - pt.rhs(ym, self.mode)[fam.BIT_SPEED]) / (2.0 * d)
        return g * fam.tau / fam.sc[self._b] * fam.sc

    def info(self, z, J, t):
        fam, n, N = self.fam, self.n, self.N
        M = np.eye(n)
        for i in range(N):  # Φ_i in scaled coordinates: a similarity transform of the monodromy's
            M = J[i * n:(i + 1) * n, i * n:(i + 1) * n] * self.w[i] @ M
        pt, ys, T = self.unpack(z)
        mu = multipliers_of(M, pt.rhs(ys[0], self.mode)[fam.idx] / fam.sc)
        outs = self.summaries(z)
        e = pt.eng
        wmin = min(float(o[e.FL_MIN]) for o in outs)
        from .problems import near_grazing, orbit_tests, variational_multipliers

        if near_grazing(wmin / fam.sc[self._b]):
            mu = variational_multipliers(pt, ys[0], self.mode, T)
        big = float(np.max(np.abs(mu))) if len(mu) else 0.0
        rec = dict(stable=big < 1.0, bit_speed_max=max(float(o[e.FL_MAX]) for o in outs), bit_speed_min=wmin,
                   bit_speed_mean=sum(float(o[e.CYCLIC]) - ys[0][e.CYCLIC] for o in outs) / T, period=T,
                   stick_fraction=0.0, multiplier=big, kind=self.kind, multipliers=mu, state=ys[0], mode=self.mode,
                   orbit="slip")
        return rec, orbit_tests(mu, wmin / fam.sc[self._b])


def from_single(prob, z, t, N=SEGMENTS):
    """The multiple-shooting problem, point and tangent equivalent to the single-shooting point
    ``z`` (tangent ``t``) of the slip-orbit problem ``prob``."""
    from .arclength import tangent

    fam = prob.fam
    y, pt = fam.state(z)
    T = float(pt.flow(y, prob.mode, pt.eng.SEC_MAX_SLIP, prob.m)[1][pt.eng.FL_T])
    ms = MultipleShootingProblem(fam, prob.mode, T, N)
    zm = ms.pack(segments_of(pt, y, prob.mode, T, N), T, fam.p(z))
    guess = np.zeros(len(zm))
    guess[:ms.n] = t[:ms.n]
    guess[-1] = t[-1]
    return ms, zm, tangent(ms.jac(zm), guess / np.linalg.norm(guess))
