"""Pseudo-arclength continuation of ``F(z) = 0``, ``z = (x, p)`` scaled, with located special points.

Predictor along the unit tangent, Newton corrector on the hyperplane orthogonal to it (finite
difference Jacobian ``[F_x F_p]``), adaptive step. A sign change of a problem's test function
between two points is located by the Illinois method on the step length, each trial point
corrected on the branch, to ``LOCATE_TOL`` (scaled units: the parameter to that fraction of the
continuation range).
"""

from __future__ import annotations

from contextvars import ContextVar
from dataclasses import dataclass, field

import numpy as np

from ._flow import ReturnFailed

__all__ = ["Branch", "follow", "corrector", "tangent", "LOCATE_TOL"]

LOCATE_TOL = 1e-10
NEWTON_TOL = 1e-9
NOISE_TOL = 1e-8  # Newton step accepted from the third iteration on (the noise of strongly unstable orbits)
RESIDUAL_TOL = 1e-8  # |F| at an accepted point (scaled): a stagnating Newton off the branch is no point on it
APPROACH = 1e-4  # step (scaled) within which an end point is located


#: who hears of each point a branch accepts (``on_point(branch)``): the progress of a continuation
ON_POINT = ContextVar("stickslip_on_point", default=None)


class NoConvergence(RuntimeError):
    pass


@dataclass
class Branch:
    problem: object
    points: list = field(default_factory=list)  # (z, t, rec, tests)
    special: list = field(default_factory=list)  # (kind, z, rec)
    end: str = ""


def corrector(prob, z_pred, t, maxit=10):
    """Newton on ``F(z) = 0, t·(z − z_pred) = 0``; returns (z, J at z, iterations).

    A point of a problem that declares ``residual_tol`` (the orbit and equilibrium branches: their
    ``|F|`` at a converged point is at rounding level) is accepted only where ``|F| ≤ residual_tol``
    too: near a nonsmooth end of a branch
    (the stick phase of a stick-slip orbit shrinking to nothing) the finite-difference Jacobian
    straddles the kink, Newton's steps shrink while the residual stays (1.5e-6 past the end of the
    shipped string's stick-slip branch), and such a point is not an orbit. The two-parameter curves
    (:mod:`.curves`) declare none: their residual's floor is the located grazing's own, about 1e-8."""
    z = z_pred.copy()
    for it in range(1, maxit + 1):
        try:
            f = prob.F(z)
            J = prob.jac(z)
        except (ReturnFailed, FloatingPointError) as exc:
            raise NoConvergence(str(exc)) from None
        A = np.vstack([J, t])
        r = -np.append(f, t @ (z - z_pred))
        try:
            dz = np.linalg.solve(A, r)
        except np.linalg.LinAlgError:
            raise NoConvergence("singular") from None
        z = z + dz
        if not np.all(np.isfinite(z)):
            raise NoConvergence("non-finite")
        step = np.max(np.abs(dz))
        # converged, or stagnating at the level of the integration noise (a strongly unstable orbit
        # amplifies the integrator's rounding by its multiplier)
        if step < NEWTON_TOL or (it >= 3 and step < NOISE_TOL):
            tol = getattr(prob, "residual_tol", None)  # the orbit problems' (see RESIDUAL_TOL)
            if tol is not None:
                try:
                    res = np.max(np.abs(prob.F(z)))
                except (ReturnFailed, FloatingPointError) as exc:
                    raise NoConvergence(str(exc)) from None
                if not res <= tol:
                    raise NoConvergence(f"Newton stagnated at a residual of {res:.1e}")
            return z, prob.jac(z), it
    raise NoConvergence("Newton did not converge")


def tangent(J, t_prev):
    """Unit null vector of ``J`` (n × n+1), oriented along ``t_prev``."""
    A = np.vstack([J, t_prev])
    b = np.zeros(J.shape[0] + 1)
    b[-1] = 1.0
    t = np.linalg.solve(A, b)
    return t / np.linalg.norm(t)


def _evaluate(prob, z, J, t_prev):
    t = tangent(J, t_prev)
    rec, tests = prob.info(z, J, t)
    return t, rec, tests


def _at(prob, za, ta, s):
    z, J, _ = corrector(prob, za + s * ta, ta)
    return (z, *_evaluate(prob, z, J, ta))


def locate(prob, za, ta, ga, sb, gb, test):
    """Illinois on the step ``s ∈ (0, sb)`` for a zero of ``test``; returns the point there."""
    a, b = 0.0, sb
    best = None
    side = 0
    s_prev = np.inf
    for _ in range(100):
        s = (a * gb - b * ga) / (gb - ga) if gb != ga else 0.5 * (a + b)
        if not (a < s < b):
            s = 0.5 * (a + b)
        try:
            trial = _at(prob, za, ta, s)
        except NoConvergence:  # past a nonsmooth end of the branch: shrink towards the known side
            b, side = s, 0
            gb = gb if gb != ga else -ga
            continue
        best = trial
        g = test(best)
        if g == 0.0 or b - a < LOCATE_TOL or abs(s - s_prev) < 0.1 * LOCATE_TOL:
            break
        s_prev = s
        if (g > 0.0) == (gb > 0.0):
            b, gb = s, g
            if side == -1:
                ga *= 0.5
            side = -1
        else:
            a, ga = s, g
            if side == 1:
                gb *= 0.5
            side = 1
    return best


def _crossed(ta_tests, tb_tests, name):
    ga, gb = ta_tests[name], tb_tests[name]
    return np.isfinite(ga) and np.isfinite(gb) and (ga > 0.0) != (gb > 0.0)


def _distance_left(br, name):
    """Arclength to the zero of a test function, extrapolated from the last two points."""
    if len(br.points) < 2:
        return np.inf
    (z1, _, _, q1), (z2, _, _, q2) = br.points[-2:]
    slope = (q2[name] - q1[name]) / np.linalg.norm(z2 - z1)
    return abs(q2[name] / slope) if slope != 0.0 else np.inf


def _mark_end(br, tol=1e-4):
    """A branch the corrector cannot continue ends at its last point (a nonsmooth end, e.g. of a
    stick-slip orbit whose stick phase shrinks to nothing): a special point ``end``, if that point
    is the branch's extreme parameter value and no fold was located there. A problem with an
    ``end_point(z, t, rec)`` method locates the end exactly beyond the last point (the corrector's
    finite differences straddle it before it is reached); the located point ends the branch."""
    if len(br.points) < 2:
        return
    z, t, rec, _ = br.points[-1]
    ps = np.array([p[0][-1] for p in br.points])
    # the direction the branch went (the tangent's parameter component is corrupted where the
    # finite difference in the parameter straddles the end)
    d = np.sign(ps[-1] - ps[-2]) or np.sign(t[-1])
    extreme = z[-1] >= ps.max() if d > 0 else z[-1] <= ps.min()
    if not extreme or any(k == "fold" and abs(zf[-1] - z[-1]) < tol for k, zf, _ in br.special):
        return
    locate_end = getattr(br.problem, "end_point", None)
    found = locate_end(z, t, rec, d) if locate_end is not None else None
    if found is not None:
        br.points.append(found)
        z, rec = found[0], found[2]
    br.special.append(("end", z, rec))


def _specials(prob, br, ds, new, skip):
    """The special points whose test functions change sign between the last point and ``new``,
    located: ``[(name, point)]``. A fold is placed at the extreme parameter value (robust where the
    branch has a corner); a sign change of the tangent's parameter component at the branch's first
    point is its start's orientation (e.g. off a Hopf point, where the branch starts vertically),
    not a fold."""
    za, ta, _, qa = br.points[-1]
    out = []
    for name in qa:
        if name in skip or not _crossed(qa, new[3], name):
            continue
        found = locate(prob, za, ta, qa[name], ds, new[3][name], lambda p, n=name: p[3][n])
        if name == "fold":
            found = max((found, new, br.points[-1]), key=lambda c: np.sign(ta[-1]) * c[0][-1])
            if len(br.points) == 1 and abs(found[0][-1] - za[-1]) <= 10.0 * LOCATE_TOL:
                continue
        out.append((name, found))
    return out


def follow(prob, z0, t0, *, ds=0.02, ds_min=1e-7, ds_max=0.05, max_points=500, bounds=(0.0, 1.0),
           ends=("grazing",), skip=(), until=None):
    """Follow a branch from the point ``z0`` (on it) along ``t0``; stop at a bound of the scaled
    parameter, at a special point named in ``ends``, when the corrector fails at ``ds_min``, or
    (``end = "until"``) at the first point whose record satisfies ``until(rec)``."""
    t, rec, tests = _evaluate(prob, z0, prob.jac(z0), t0)
    br = Branch(prob, [(z0, t, rec, tests)])
    lo, hi = bounds
    while len(br.points) < max_points:
        za, ta, ra, qa = br.points[-1]
        try:
            z, J, it = corrector(prob, za + ds * ta, ta)
            if np.linalg.norm(z - za) > 3.0 * ds:
                raise NoConvergence("jumped")
            tb, rb, qb = _evaluate(prob, z, J, ta)
        except NoConvergence:
            ds *= 0.5
            if ds < ds_min:
                br.end = "corrector failed"
                _mark_end(br)
                return br
            continue
        near = [n for n in qa if n in ends and n not in skip and _crossed(qa, qb, n)]
        if near and ds > APPROACH:  # approach a (nonsmooth) end in steps of half the distance left
            ds = max(min(0.5 * ds, 0.5 * _distance_left(br, near[0])), 0.5 * APPROACH)
            continue
        for name, found in _specials(prob, br, ds, (z, tb, rb, qb), skip):
            br.special.append((name, found[0], found[2]))
            if name in ends:
                br.points.append(found)
                br.end = name
                return br
        if not lo <= z[-1] <= hi:
            edge = hi if z[-1] > hi else lo
            br.points.append(locate(prob, za, ta, za[-1] - edge, ds, z[-1] - edge, lambda p: p[0][-1] - edge))
            br.end = "bound"
            return br
        br.points.append((z, tb, rb, qb))
        _heard(br)
        if until is not None and until(rb):
            br.end = "until"
            return br
        ds = min(ds * (1.5 if it <= 3 else 1.2 if it <= 6 else 1.0 if it <= 8 else 0.5), ds_max)
    br.end = "max points"
    return br


def _heard(br):
    on_point = ON_POINT.get()
    if on_point is not None:
        on_point(br)
