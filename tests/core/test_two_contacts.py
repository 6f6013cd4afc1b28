"""Two contacts declared by a model in a test file: the engine's contact contract carries any number.

The model: two masses on springs (wall — k1 — m1 — k12 — m2 — k2 — wall), each with Coulomb friction
to the ground (static limit Fs_i, sliding force Fk_i), released from stretched springs. Each mass
sticks and breaks away on its own, pulled by the other. It is declared here, registered from this
file, and run through ``simulate`` and the engine; no engine file names it. It is checked against an
independent event-driven reference (scipy DOP853 at rtol 1e-12 with events, written again from the
equations below), and a mirror-symmetric case checks switches that fall at the same instant.

    m1 v1' = −k1 x1 + k12 (x2 − x1) − F1,    m2 v2' = −k12 (x2 − x1) − k2 x2 − F2

F_i = Fk_i sign(v_i) while mass i slides; stuck, v_i ≡ 0 while the spring force on it (what the
ground must hold) stays within ±Fs_i, and it breaks away in that force's direction.
"""

from __future__ import annotations

import math
import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest
from numba import njit
from scipy.integrate import solve_ivp

import stickslip as ss
from conftest import ROOT
from stickslip._kernel import layout as L  # the engine's own entry points, driven by two tests below
from stickslip.models.api import AUTO, COMMON, FRICTION, STUCK, Coulomb, Model, Variable, register
from stickslip.models.api import positive as _positive

# ---- the kernel (contract: stickslip.models.base)
X1, X2, V1, V2 = 0, 1, 2, 3
NS = 4
NOUT = 2  # the friction forces on the two masses
CYCLIC = -1  # no cyclic state
CONTACT_KIND = (FRICTION, FRICTION)
CONTACT_VAR = (V1, V2)
M1, M2, K1, K12, K2, FS1, FK1, FS2, FK2, X10, X20 = range(11)
NP = 11


@njit(cache=True, inline="always")
def spring_forces(P, y):
    f1 = -P[K1] * y[X1] + P[K12] * (y[X2] - y[X1])
    f2 = -P[K12] * (y[X2] - y[X1]) - P[K2] * y[X2]
    return f1, f2


@njit(cache=True, inline="always")
def hold(P, tw, tT, M, H, t, y, c):
    f1, f2 = spring_forces(P, y)
    return f1 if c == 0 else f2


@njit(cache=True, inline="always")
def limits(P, c):
    fs = P[FS1] if c == 0 else P[FS2]
    return -fs, fs


@njit(cache=True, inline="always")
def friction(P, M, f1, f2, c):
    if M[c] == STUCK:
        return f1 if c == 0 else f2
    return (1.0 if M[c] > 0 else -1.0) * (P[FK1] if c == 0 else P[FK2])


@njit(cache=True, inline="always")
def rhs(P, tw, tT, M, H, t, y, D, j):
    f1, f2 = spring_forces(P, y)
    if M[0] == STUCK:
        D[j, X1] = 0.0
        D[j, V1] = 0.0
    else:
        D[j, X1] = y[V1]
        D[j, V1] = (f1 - friction(P, M, f1, f2, 0)) / P[M1]
    if M[1] == STUCK:
        D[j, X2] = 0.0
        D[j, V2] = 0.0
    else:
        D[j, X2] = y[V2]
        D[j, V2] = (f2 - friction(P, M, f1, f2, 1)) / P[M2]


@njit(cache=True)
def outputs(P, tw, tT, M, H, t, y, O, io):
    f1, f2 = spring_forces(P, y)
    O[io, 0] = friction(P, M, f1, f2, 0)
    O[io, 1] = friction(P, M, f1, f2, 1)


@njit(cache=True)
def scales(P, tw, tT, w_nom, sc):
    k = min(P[K1], P[K2])
    m = max(P[M1], P[M2])
    sx = max(P[FS1], P[FS2]) / k
    sc[X1] = sc[X2] = sx
    sc[V1] = sc[V2] = sx * math.sqrt(k / m)
    return math.sqrt(m / k)


@njit(cache=True)
def speed_range(P, tw, tT):
    return 0.0, 0.0  # no steady motion: the speed is "imposed" at zero


@njit(cache=True)
def speed_balance(P, tw, tT, w):
    return -w


@njit(cache=True)
def fill_steady(P, tw, tT, w, y):
    y[:] = 0.0


@njit(cache=True)
def impose(P, y):
    y[X1] = P[X10]  # released from the stretched springs
    y[X2] = P[X20]


@njit(cache=True)
def dynamic_states(P, idx):
    for i in range(4):
        idx[i] = i
    return 4


# ---- the declaration
@dataclass(frozen=True)
class TwoMasses:
    m1: float
    m2: float
    k1: float
    k12: float
    k2: float
    fs1: float
    fk1: float
    fs2: float
    fk2: float
    x1: float
    x2: float
    model = "two_masses"

    @property
    def friction(self):
        """Contact 0's law (what a run's attributes report as the static limit)."""
        return Coulomb(self.fs1, self.fk1)

    def __post_init__(self):
        for f in ("m1", "m2", "k1", "k12", "k2", "fs1", "fk1", "fs2", "fk2"):
            _positive(f"masses.{f}", getattr(self, f))


KEYS = ("m1", "m2", "k1", "k12", "k2", "fs1", "fk1", "fs2", "fk2", "x1", "x2")


def build(cfg):
    return TwoMasses(*(cfg.require(f"masses.{k}") for k in KEYS))


def pack(p, n):
    P = np.zeros((n, NP))
    for i, k in enumerate(KEYS):
        P[:, i] = getattr(p, k)
    return P, np.zeros(1), np.zeros(1)


STATES = (Variable("x1", "m", "position of mass 1"), Variable("x2", "m", "position of mass 2"),
          Variable("v1", "m/s", "speed of mass 1"), Variable("v2", "m/s", "speed of mass 2"))
OUTS = (Variable("f1", "N", "friction on mass 1"), Variable("f2", "N", "friction on mass 2"))
MODEL = register(Model(
    name="two_masses", kernel=sys.modules[__name__],
    schema={"masses": {k: "dimensionless" for k in KEYS}, **COMMON},
    build=build, pack=pack, states=STATES, outputs=OUTS,
    variables=lambda p, Y, O: {"x1": Y[:, X1], "x2": Y[:, X2], "v1": Y[:, V1], "v2": Y[:, V2],
                               "f1": O[:, 0], "f2": O[:, 1]},
    dataset_variables=STATES + OUTS,
))

BASE = dict(m1=1.0, m2=2.0, k1=100.0, k12=50.0, k2=80.0, fs1=6.0, fk1=5.0, fs2=9.0, fk2=7.0, x1=0.3, x2=-0.2)
MIRROR = dict(m1=1.0, m2=1.0, k1=100.0, k12=50.0, k2=100.0, fs1=12.0, fk1=10.0, fs2=12.0, fk2=10.0, x1=0.33, x2=-0.33)
T_END = 3.0


def config(values, rtol=1e-11, duration=T_END):
    return {"model": "two_masses", "masses": dict(values),
            "simulation": {"duration": duration, "rtol": rtol, "output_step": 0.01}}


# ---- the independent reference: scipy DOP853, events per mode combination
def reference(v, t_eval, t_end=T_END):
    """Samples at ``t_eval``, the switches (t, modes after, masses that switched) and the final state."""
    k1, k12, k2, m = v["k1"], v["k12"], v["k2"], (v["m1"], v["m2"])
    fs, fk = (v["fs1"], v["fs2"]), (v["fk1"], v["fk2"])

    def springs(y):
        return (-k1 * y[0] + k12 * (y[1] - y[0]), -k12 * (y[1] - y[0]) - k2 * y[1])

    def law(f, i):  # the mode of mass i at rest under spring force f
        return 0 if abs(f) <= fs[i] else (1 if f > 0 else -1)

    def make(modes):
        def f(t, y):
            sp = springs(y)
            d = np.zeros(4)
            for i in range(2):
                if modes[i] != 0:
                    d[i] = y[2 + i]
                    d[2 + i] = (sp[i] - modes[i] * fk[i]) / m[i]
            return d

        evs = []
        for i in range(2):
            if modes[i] == 0:
                def ev(t, y, i=i):
                    return abs(springs(y)[i]) - fs[i]
                ev.direction = 1
            else:
                def ev(t, y, i=i, s=modes[i]):
                    return s * y[2 + i]
                ev.direction = -1
            ev.terminal = True
            evs.append(ev)
        return f, evs

    y = np.array([v["x1"], v["x2"], 0.0, 0.0])
    sp = springs(y)
    modes = [law(sp[0], 0), law(sp[1], 1)]
    t = 0.0
    out = np.full((len(t_eval), 4), np.nan)
    switches = []
    while t < t_end:
        f, evs = make(modes)
        sol = solve_ivp(f, (t, t_end), y, method="DOP853", rtol=1e-12, atol=1e-15, events=evs, dense_output=True)
        seg = (t_eval >= t) & (t_eval <= sol.t[-1])
        if seg.any():
            out[seg] = sol.sol(t_eval[seg]).T
        t, y = sol.t[-1], sol.y[:, -1].copy()
        if sol.status != 1:
            break
        hit = [i for i in range(2) if sol.t_events[i].size]
        for i in hit:
            if modes[i] != 0:
                y[2 + i] = 0.0
        for i in hit:  # the law, with the other's mode as it now is
            sp = springs(y)
            modes[i] = law(sp[i], i) if modes[i] != 0 else (1 if sp[i] > 0 else -1)
        switches.append((t, tuple(modes), tuple(hit)))
    for i in range(2):  # a stuck mass's position and zero speed are exact
        if modes[i] == 0:
            y[2 + i] = 0.0
    return out, switches, y


def test_no_engine_file_knows_the_model():
    for path in Path(ROOT / "src" / "stickslip").rglob("*.py"):
        text = path.read_text().lower()
        assert "two_masses" not in text and "twomasses" not in text, path


@pytest.fixture(scope="module")
def base_run():
    ds = ss.simulate(config(BASE))
    t = ds["time"].values
    ref, switches, final = reference(BASE, t)
    return ds, ref, switches, final


def test_two_contacts_match_the_event_driven_reference(base_run):
    ds, ref, switches, final = base_run
    modes = [m for _, m, _ in switches]
    # mass 2 sticks while mass 1 slides, and breaks away again, pulled by mass 1; at the end both stick
    assert any(m[0] != 0 and m[1] == 0 for m in modes)
    assert any(a[1] == 0 and b[1] != 0 and b[0] != 0 for a, b in zip(modes, modes[1:]))
    assert modes[-1] == (0, 0) and len(switches) >= 8
    for k, name in enumerate(("x1", "x2", "v1", "v2")):
        scale = 0.3 if k < 2 else 3.0
        err = np.nanmax(np.abs(ds[name].values - ref[:, k])) / scale
        assert err < 1e-8, (name, err)
    stuck1 = ds["stuck"].values.astype(bool)
    assert np.mean(stuck1 != (ref[:, 2] == 0.0)) < 0.01  # samples within rounding of a switch may differ


def flow_events(values, t_end=T_END):
    """The engine's flow over [0, t_end] from the released state: its summary and event log."""
    from stickslip.orbits._flow import point

    pt = point(ss.load_config(config(values)), rtol=1e-12)
    e = pt.eng
    y0 = np.zeros(e.NS)
    e.impose(pt.P, y0)
    out = np.empty(e.NFL)
    ev = np.zeros((64, e.NS + 3))
    e.flow(pt.P, pt.tw, pt.tT, y0, AUTO, e.SEC_TIME, 1, t_end, 1e-12, out, ev)
    return e, out, ev[:min(64, int(out[e.FL_NEV]))]


def test_two_contacts_switch_times_by_flow(base_run):
    """The engine's flow locates every switch (of either contact) at the reference's instants."""
    ds, ref, switches, final = base_run
    e, out, ev = flow_events(BASE)
    assert out[e.FL_STATUS] == e.FL_REACHED
    assert len(ev) == len(switches)
    assert np.max(np.abs(ev[:, 0] - [t for t, _, _ in switches])) < 1e-9
    assert np.array_equal(ev[:, 2], [m[0] for _, m, _ in switches])
    assert np.max(np.abs(out[:4] - final) / np.array([0.3, 0.3, 3.0, 3.0])) < 1e-8


def mirror_closed_form(v):
    """Mirror symmetry x2 = −x1 reduces the pair to one mass on k = k1 + 2 k12 with Coulomb
    friction: half swings of π/ω about ±Fk/k, the amplitude shrinking by 2 Fk/k each, until a turning
    point where k|x| ≤ Fs. Returns the switch times, the turning points and ω."""
    k, m = v["k1"] + 2.0 * v["k12"], v["m1"]
    w = math.sqrt(k / m)
    x = [v["x1"]]
    while k * abs(x[-1]) > v["fs1"]:
        x.append(-x[-1] + math.copysign(2.0 * v["fk1"] / k, x[-1]))
    return np.arange(1, len(x)) * math.pi / w, np.array(x), w


def test_simultaneous_switches_switch_together():
    """Mirror symmetry (x2 = −x1, exact in floating point): both masses reverse and stop at the same
    instants, each instant one event for both contacts, at the closed form's times; the run keeps
    the symmetry exactly."""
    ds = ss.simulate(config(MIRROR))
    assert np.array_equal(ds["x2"].values, -ds["x1"].values)
    assert np.array_equal(ds["v2"].values, -ds["v1"].values)
    times, turns, w = mirror_closed_form(MIRROR)
    assert len(times) == 3
    t = ds["time"].values
    n = np.minimum(np.searchsorted(times, t), len(turns) - 1)  # the half swing each sample is in
    t0 = np.concatenate([[0.0], times])[n]
    c = np.sign(turns[n]) * MIRROR["fk1"] / (MIRROR["k1"] + 2 * MIRROR["k12"])
    x = np.where(t < times[-1], c + (turns[n] - c) * np.cos(w * (t - t0)), turns[-1])
    assert np.max(np.abs(ds["x1"].values - x)) < 1e-9
    e, out, ev = flow_events(MIRROR)
    assert len(ev) == len(times)  # one event per instant, not one per contact
    assert np.max(np.abs(ev[:, 0] - times)) < 1e-9
    assert np.all(ev[:, 3 + X2] == -ev[:, 3 + X1]) and ev[-1, 2] == STUCK
    assert out[X1] == pytest.approx(turns[-1], abs=1e-12) and out[X2] == -out[X1]


def test_final_modes_in_the_summary(base_run):
    """The summary vector carries every contact's final mode (the R layout's tail)."""
    ds, ref, switches, final = base_run
    cfg = ss.load_config(config(BASE))
    eng = cfg.spec.engine_for(cfg.params)
    P, tw, tT = MODEL.pack(cfg.params, 1)
    G = np.zeros(L.NG)
    G[L.G_RTOL], G[L.G_SSTOL], G[L.G_MAXSTEPS], G[L.G_TEND], G[L.G_INIT] = 1e-11, 1e-9, 1e7, T_END, L.INIT_REST
    R = np.empty(eng.NR)
    e = np.empty(0)
    eng.integrate(P[0], tw, tT, np.zeros(NS), AUTO, G, e, np.empty((0, NS)), np.empty((0, NOUT)),
                  np.empty((0, 2)), R)
    assert tuple(R[eng.R_MODES:eng.R_MODES + 2]) == switches[-1][1] == (0, 0)
    assert R[L.R_MODE] == STUCK
