"""Two-parameter continuation of the bistable window's ends (issue 11): curves in (key, ykey).

A special point of the one-parameter problem in ``key`` is followed as ``ykey`` varies, by the
same pseudo-arclength continuation on the augmented system ``(F(z; q), g(z; q)) = 0``: ``F`` the
problem's equations at ``ykey = q`` and ``g`` its defining function:

* ``"hopf"``: the real part of the critical complex pair of steady rotation's eigenvalues (× τ);
* ``"grazing"``: the least bit speed of the unstable slip orbit (multiple shooting; / its scale) —
  where the slip orbit touches zero speed, and the stick-slip orbit ends with it.

The state scaling is the first row's for the whole curve, so that ``z`` means the same everywhere.
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from ..config import key_values
from ..units import si_units as key_units
from .arclength import corrector, follow
from .continuation import branches
from .multiple import MultipleShootingProblem, from_single, segments_of
from .problems import EquilibriumProblem, Family

__all__ = ["window_curves", "CurveProblem"]


class CurveProblem:
    """``z = (z₁, (q − q0) / qspan)``: ``z₁`` the one-parameter problem's unknowns (``key`` last)."""

    kind = "curve"
    # ``step``: of the scaled unknowns, for the finite-difference Jacobian (Hopf: 1e-4, as g holds a
    # finite-difference Jacobian itself; grazing: 1e-6, the segments' flows are smooth)

    def __init__(self, ref, ykey, q0, q1, make, g, name, step=1e-4):
        self.ref, self.ykey, self.q0, self.q1, self.step = ref, ykey, float(q0), float(q1), float(step)
        self.qspan = abs(self.q1 - self.q0) or 1.0
        self.make, self.g, self.name = make, g, name
        self._cache = {}

    def q(self, z):
        return self.q0 + z[-1] * self.qspan * np.sign(self.q1 - self.q0)

    def problem(self, q):
        got = self._cache.get(q)
        if got is None:
            if len(self._cache) > 128:
                self._cache.clear()
            r = self.ref
            fam = Family(r.cfg.replace({self.ykey: float(q)}), r.key, r.p0, r.p1)
            fam.sc, fam.tau = r.sc, r.tau  # one scaling along the curve
            got = self._cache[q] = self.make(fam)
        return got

    def F(self, z):
        prob = self.problem(self.q(z))
        return np.r_[prob.F(z[:-1]), self.g(prob, z[:-1])]

    def jac(self, z):
        J = np.empty((len(z) - 1, len(z)))
        for c in range(len(z)):
            zp, zm = z.copy(), z.copy()
            zp[c] += self.step
            zm[c] -= self.step
            J[:, c] = (self.F(zp) - self.F(zm)) / (2.0 * self.step)
        return J

    def info(self, z, J, t):
        return dict(kind=self.name, value=self.ref.p(z[:-1]), y=self.q(z)), {}


def _hopf_test(prob, z):
    lam = np.linalg.eigvals(prob.jac(z)[:, :prob.n])
    pair = lam[np.abs(lam.imag) > 1e-12]
    return float(pair.real[np.argmin(np.abs(pair.real))]) if pair.size else float(np.max(lam.real))


def _start(fam, brs, kind):
    """The curve's problem factory, defining function and first point, from the branches of the
    one-parameter continuation at the curve's first ``ykey`` value."""
    for br in brs:
        for k, z, rec in br.special:
            if k != kind:
                continue
            prob = br.problem
            if kind == "hopf":
                return (lambda f, m=prob.mode: EquilibriumProblem(f, m)), _hopf_test, fam, z
            if len(z) == len(fam.idx) + 1:  # located by single shooting
                prob, z, _ = from_single(prob, z, np.eye(len(z))[-1])
            prob, z = at_minimum(prob, z)
            b = list(fam.idx).index(fam.BIT_SPEED)
            return ((lambda f, m=prob.mode, T=prob.T0, N=prob.N: MultipleShootingProblem(f, m, T, N)),
                    lambda p, zz: zz[b], fam, z)
    return None


def at_minimum(ms, z):
    """The orbit of the multiple-shooting point ``z`` cut anew from its least bit speed (where the
    phase condition ``dΩ/dt = 0`` holds as well): ``(problem, z)``. Anchored there, a grazing is
    ``Ω(x_0) = 0``, a linear condition, and the flow touches the slip law's kink at zero speed only
    at ``x_0`` (an orbit dipping below zero elsewhere would make ``F`` nonsmooth)."""
    pt, ys, T = ms.unpack(z)
    fam, dt = ms.fam, T / ms.N
    acc = [pt.rhs(y, ms.mode)[fam.BIT_SPEED] for y in ys]
    i = next(k for k in range(ms.N) if acc[k] < 0.0 <= acc[(k + 1) % ms.N])

    def acc_at(t):
        y = pt.flow(ys[i], ms.mode, pt.eng.SEC_FROZEN, t_stop=t)[0]
        return pt.rhs(y, ms.mode)[fam.BIT_SPEED], y

    a, b = 0.0, dt
    fa, fb = acc[i], acc[(i + 1) % ms.N]
    for _ in range(200):  # Illinois on the time of the minimum
        t = (a * fb - b * fa) / (fb - fa)
        ft, y = acc_at(t)
        if abs(ft) * fam.tau < 1e-13 * fam.sc[list(fam.idx).index(fam.BIT_SPEED)] or b - a < 1e-14 * T:
            break
        if (ft < 0.0) == (fa < 0.0):
            a, fa, fb = t, ft, 0.5 * fb
        else:
            b, fb, fa = t, ft, 0.5 * fa
    y[pt.eng.CYCLIC] = 0.0
    new = MultipleShootingProblem(fam, ms.mode, T, ms.N)
    return new, new.pack(segments_of(pt, y, ms.mode, T, ms.N), T, fam.p(z))


def curve(fam, brs, y, kind):
    """One curve: a list of ``(key value, ykey value)`` (SI) from ``q0`` to ``q1``, started from
    the special point ``kind`` on the branches ``brs`` (of ``fam``, at ``ykey = q0``)."""
    ykey, q0, q1 = y
    got = _start(fam, brs, kind)
    if got is None:
        return []
    make, g, fam, z1 = got
    prob = CurveProblem(fam, ykey, q0, q1, make, g, kind, step=1e-4 if kind == "hopf" else 1e-6)
    z0 = np.append(z1, 0.0)
    e = np.eye(len(z0))[-1]
    z0, _, _ = corrector(prob, z0, e)
    br = follow(prob, z0, e, ds=0.05, ds_max=0.3, bounds=(0.0, 1.0), ends=())
    return [(rec["value"], rec["y"]) for _, _, rec, _ in br.points]


def window_curves(cfg, key, start, stop, y, kinds=("hopf", "grazing")):
    """The Hopf and grazing curves of the bistable window in (``key``, ``ykey``) by two-parameter
    continuation; ``y = (ykey, from, to)``. A dataset along ``point``: ``curve`` (the kind), ``key``
    and ``ykey`` (SI, with units)."""
    from ..config import load_config

    cfg = load_config(cfg)
    ykey, a, b = y
    (q0, q1), ydim = key_values(cfg, ykey, [a, b], "y")
    (p0, p1), dim = key_values(cfg, key, [start, stop], "--from")
    fam, brs = branches(cfg.replace({ykey: q0}), key, p0, p1)
    rows = [(k, v, w) for k in kinds for v, w in curve(fam, brs, (ykey, q0, q1), k)]
    return xr.Dataset(
        {"curve": ("point", np.array([r[0] for r in rows], dtype=str)),
         key: ("point", np.array([r[1] for r in rows], dtype=float), {"units": key_units(dim)}),
         ykey: ("point", np.array([r[2] for r in rows], dtype=float), {"units": key_units(ydim)})},
        attrs={"parameter": key, "y": ykey})
