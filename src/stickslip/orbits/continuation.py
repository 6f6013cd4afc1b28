"""``stickslip.continuation``: the complete bifurcation diagram in one numeric key.

Branches: the equilibrium (steady rotation) from ``start``, with its eigenvalues; periodic orbits
from each Hopf point (a small orbit along the critical eigenvector) and from the orbits the
config's own runs settle on at ``start`` and ``stop``. A slip-orbit branch ends where it grazes
(touches zero bit speed; past a multiplier of 20 a slip orbit is shot in segments:
:mod:`.multiple`); a stick-slip branch where its period-one orbit ends (a fold). Special points: Hopf, fold (of either branch kind), grazing, period doubling.
"""

from __future__ import annotations

import numpy as np

from ..errors import ConfigError
from . import _flow
from .arclength import NoConvergence, corrector, follow, tangent
from .multiple import from_single
from .problems import EquilibriumProblem, Family, OrbitProblem
from .shooting import _returns, _simulated_guess

__all__ = ["continuation", "branches"]

HOPF_AMPLITUDE = 1e-3  # of the state scales: the first orbit off a Hopf point
MULTIPLE_SHOOTING_ABOVE = 20.0  # largest |multiplier| beyond which slip orbits are shot in segments


def _equilibrium_branch(fam, sgn):
    z_start = fam.p0 if sgn > 0 else fam.p1
    pt = fam.pt(z_start)
    y = pt.equilibrium()
    if y is None or y[fam.BIT_SPEED] == 0.0:
        return None
    prob = EquilibriumProblem(fam, 1 if y[fam.BIT_SPEED] > 0 else -1)
    z0 = fam.z(y, z_start)
    t0 = np.zeros(len(z0))
    t0[-1] = sgn * np.sign(fam.p1 - fam.p0)
    try:
        z0, _, _ = corrector(prob, z0, t0)
    except NoConvergence:
        return None
    return follow(prob, z0, t0, bounds=_bounds(fam), ends=())


def _bounds(fam):
    a, b = 0.0, np.sign(fam.p1 - fam.p0) or 1.0
    return (min(a, b), max(a, b))


def _hopf_start(fam, z, mode):
    """The first small orbit off a Hopf point, on the section, with its tangent."""
    J = EquilibriumProblem(fam, mode).jac(z)[:, :-1]
    w, V = np.linalg.eig(J)
    k = int(np.argmin(np.abs(w.real) + (np.abs(w.imag) < 1e-12) * 1e9))
    v = V[:, k]
    b = list(fam.idx).index(fam.BIT_SPEED)
    d = (v * np.conj(v[b]) / abs(v[b])).real  # the ellipse's point of greatest bit speed
    d /= np.linalg.norm(d)
    prob = OrbitProblem(fam, mode, 1, slip=True)
    t = np.append(d, 0.0)
    z1, J1, _ = corrector(prob, z + HOPF_AMPLITUDE * t, t)
    return prob, z1, tangent(J1, t)


def _orbit_branch(fam, prob, z0, t0):
    """One orbit branch. A slip orbit is followed by single shooting until its largest multiplier
    exceeds ``MULTIPLE_SHOOTING_ABOVE``, then by multiple shooting (:mod:`.multiple`): single
    shooting amplifies the integrator's error by the multiplier, and stalls before the grazing."""
    until = (lambda rec: rec["multiplier"] > MULTIPLE_SHOOTING_ABOVE) if prob.slip else None
    br = follow(prob, z0, t0, bounds=_bounds(fam), until=until)
    if br.end == "until":
        z, t, _, _ = br.points[-1]
        try:
            ms, zm, tm = from_single(prob, z, t)
            rest = follow(ms, zm, tm, bounds=_bounds(fam))
        except (NoConvergence, _flow.ReturnFailed, np.linalg.LinAlgError):
            br.end = "corrector failed"
        else:
            br.points += rest.points[1:]
            br.special += rest.special
            br.end, br.problem = rest.end, ms  # (points from here on are multiple-shooting ones)
    return [br]


def _simulated_branches(fam, known):
    """Branches from the cycles the config's runs settle on at each end, unless already found."""
    out = []
    for p_end, sgn in ((fam.p0, 1.0), (fam.p1, -1.0)):
        pt = fam.pt(p_end)
        try:
            y, mode = _simulated_guess(fam.set(p_end), pt)
            y = pt.flow(y, mode, pt.eng.SEC_MAX, 1)[0]
        except (ConfigError, _flow.ReturnFailed):
            continue
        if _on_branches(fam, known + out, y, p_end):
            continue
        m = _returns(pt, y, mode)
        prob = OrbitProblem(fam, 1 if y[fam.BIT_SPEED] > 0 else -1, m)
        t0 = np.zeros(len(fam.idx) + 1)
        t0[-1] = sgn * np.sign(fam.p1 - fam.p0)
        try:
            z0, _, _ = corrector(prob, fam.z(y, p_end), t0)
        except NoConvergence:
            continue
        out += _orbit_branch(fam, prob, z0, t0)
    return out


def _on_branches(fam, brs, y, p, tol=1e-5):
    z = fam.z(y, p)
    for br in brs:
        if br.problem.kind != "periodic":
            continue
        for zb, *_ in br.points:
            if abs(zb[-1] - z[-1]) < tol and np.max(np.abs(zb[:len(z) - 1] - z[:-1])) < 1e-3:  # (x_0 first)
                return True
    return False


def branches(cfg, key, start, stop):
    """All branches (see the module doc) as a list of :class:`~.arclength.Branch`."""
    fam = Family(cfg, key, start, stop)
    brs = []
    eq = _equilibrium_branch(fam, 1.0) or _equilibrium_branch(fam, -1.0)
    if eq is not None:
        brs.append(eq)
        for kind, z, rec in list(eq.special):
            if kind != "hopf" or np.max(np.abs(rec["eigenvalues"].imag)) == 0.0:
                continue
            try:
                prob, z1, t1 = _hopf_start(fam, z, eq.problem.mode)
            except NoConvergence:
                continue
            brs += _orbit_branch(fam, prob, z1, t1)
    brs += _simulated_branches(fam, brs)
    return fam, brs


def continuation(cfg, key, start, stop, *, progress=False):
    """The complete bifurcation diagram of ``cfg`` in the numeric key ``key`` from ``start`` to
    ``stop`` (SI numbers or strings with units), as one dataset: every branch's points along
    ``point`` (``branch``, ``kind``, ``stable``, the key's value, ``bit_speed_max/min/mean``,
    ``period``, ``stick_fraction``, ``multiplier``) and the located special points along ``special``
    (``special_kind``: "hopf", "fold", "grazing", "period_doubling"; ``special_value``;
    ``special_branch``). ``progress``: a line on stderr counting the points, with the branch kind
    and the key's value, once it has run for 3 s (None: when stderr is a terminal;
    :mod:`stickslip.progress`)."""
    from ..config import load_config
    from ..progress import Progress
    from .arclength import ON_POINT
    from .dataset import to_dataset

    cfg = load_config(cfg)
    from ..models.delay_base import refuse_delay_model

    refuse_delay_model(cfg, "continuation")
    a, b, dim = _values(cfg, key, start, stop)
    with Progress("continuation", unit="pt", progress=progress) as bar:
        token = ON_POINT.set(_reporter(bar, key, a, b, dim))
        try:
            fam, brs = branches(cfg, key, a, b)
        finally:
            ON_POINT.reset(token)
    return to_dataset(fam, brs, dim)


def _reporter(bar, key, a, b, dim):
    """``on_point(branch)`` for :data:`.arclength.ON_POINT`: counts the points on ``bar``, with
    the branch's kind and the key's value (in display units) at its last point."""
    from ..sweep.values import display_units

    label, factor = display_units(dim, np.array([a, b]))
    span = abs(b - a) or max(abs(a), 1.0)  # as problems.Family

    def on_point(br):
        p = a + br.points[-1][0][-1] * span
        bar.update(bar.n + 1, f"{br.problem.kind} branch, {key} = {p * factor:.6g} {label}".rstrip())

    return on_point


def _values(cfg, key, start, stop):
    from ..config import key_values

    _flow.parameter_setter(cfg, key)
    a = key_values(cfg, key, [start], "--from")[0][0]
    b, dim = key_values(cfg, key, [stop], "--to")
    if a == b[0]:
        raise ConfigError("--to", "continuation needs start != stop")
    return float(a), float(b[0]), dim
