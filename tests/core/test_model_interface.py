"""A model written against the interface, here in a test file: proof that the interface is all a
model needs (no engine file knows it).

The model: a 1-DOF torsional pendulum — a rotor of inertia J on a spring of stiffness k whose far
end is driven at constant speed v — with the Coulomb law at the rotor. Its undamped stick-slip cycle
has the closed form of ``conftest.coulomb_cycle``. It runs through ``simulate``, ``bifurcation`` and
``stick_slip_map``.
"""

from __future__ import annotations

import math
import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest
from numba import njit

import stickslip as ss
from conftest import ROOT, coulomb_cycle
from stickslip.models.api import COMMON, FRICTION, NF, STUCK, Model, Variable, dynamic_torque, pack_friction, register
from stickslip.models.api import positive as _positive
from stickslip.models.api import static_torque as _static

# ---- the kernel (contract: stickslip.models.base)
PHI, X, W = 0, 1, 2
NS = 3
NOUT = 1
CYCLIC = PHI
CONTACT_KIND, CONTACT_VAR = (FRICTION,), (W,)
J, K, V = 0, 1, 2
F0 = 3
NP = F0 + NF


@njit(cache=True)
def stuck_torque(P, tw, tT, y):
    return P[K] * y[X]


@njit(cache=True)
def static_torque(P):
    return _static(P, F0)


@njit(cache=True)
def hold(P, tw, tT, M, H, t, y, c):
    return stuck_torque(P, tw, tT, y)


@njit(cache=True)
def limits(P, c):
    return -static_torque(P), static_torque(P)


@njit(cache=True)
def _friction(P, tw, tT, mode, y):
    if mode == STUCK:
        return stuck_torque(P, tw, tT, y)
    s = 1.0 if mode > 0 else -1.0
    return s * dynamic_torque(P, F0, tw, tT, max(s * y[W], 0.0))


@njit(cache=True)
def rhs(P, tw, tT, M, H, t, y, D, j):
    mode = M[0]
    D[j, X] = P[V] - y[W]
    if mode == STUCK:
        D[j, PHI] = 0.0
        D[j, W] = 0.0
    else:
        D[j, PHI] = y[W]
        D[j, W] = (P[K] * y[X] - _friction(P, tw, tT, mode, y)) / P[J]


@njit(cache=True)
def outputs(P, tw, tT, M, H, t, y, O, io):
    O[io, 0] = _friction(P, tw, tT, M[0], y)


@njit(cache=True)
def scales(P, tw, tT, w_nom, sc):
    Ts = static_torque(P)
    sc[PHI] = sc[X] = Ts / P[K]
    sc[W] = w_nom if w_nom > 0 else Ts / math.sqrt(P[K] * P[J])
    return math.sqrt(P[J] / P[K])


@njit(cache=True)
def speed_range(P, tw, tT):
    return P[V], P[V]


@njit(cache=True)
def speed_balance(P, tw, tT, w):
    return P[V] - w


@njit(cache=True)
def fill_steady(P, tw, tT, w, y):
    y[PHI] = 0.0
    y[W] = w
    y[X] = math.copysign(dynamic_torque(P, F0, tw, tT, abs(w)), w) / P[K]


@njit(cache=True)
def impose(P, y):
    pass


@njit(cache=True)
def dynamic_states(P, idx):
    idx[0] = X
    idx[1] = W
    return 2


# ---- the declaration
@dataclass(frozen=True)
class Pendulum:
    inertia: float
    stiffness: float
    speed: float
    friction: object
    model = "pendulum"

    def __post_init__(self):
        _positive("pendulum.inertia", self.inertia)
        _positive("pendulum.stiffness", self.stiffness)


def build(cfg):
    r = cfg.require
    return Pendulum(r("pendulum.inertia"), r("pendulum.stiffness"), r("pendulum.speed"), cfg.friction)


def pack(p, n):
    P = np.zeros((n, NP))
    P[:, J], P[:, K], P[:, V] = p.inertia, p.stiffness, p.speed
    P[:, F0:], tw, tT = pack_friction(p.friction, n)
    return P, tw, tT


MODEL = register(Model(
    name="pendulum", kernel=sys.modules[__name__],
    schema={"pendulum": {"inertia": "inertia", "stiffness": "stiffness", "speed": "angular_speed"}, **COMMON},
    build=build, pack=pack,
    states=(Variable("bit_angle", "rad", "rotor angle"), Variable("twist", "rad", "spring twist"),
            Variable("bit_speed", "rad/s", "rotor speed")),
    outputs=(Variable("bit_torque", "N*m", "friction torque"),),
    variables=lambda p, Y, O: {"bit_angle": Y[:, PHI], "twist": Y[:, X], "bit_speed": Y[:, W],
                               "bit_torque": O[:, 0]},
    dataset_variables=(Variable("bit_angle", "rad", "rotor angle"), Variable("twist", "rad", "spring twist"),
                       Variable("bit_speed", "rad/s", "rotor speed"),
                       Variable("bit_torque", "N*m", "friction torque")),
))

k_, J_, Ts_, Td_ = 500.0, 400.0, 12e3, 8e3


def config(rpm=60.0, duration=200.0):
    return {"model": "pendulum",
            "pendulum": {"inertia": J_, "stiffness": k_, "speed": f"{rpm} rpm"},
            "friction": {"law": "coulomb", "static_torque": Ts_, "dynamic_torque": Td_},
            "simulation": {"duration": duration, "rtol": 1e-11, "output_step": 0.01}}


def test_no_engine_file_knows_the_model():
    src = ROOT / "src" / "stickslip"
    for path in Path(src).rglob("*.py"):
        assert "pendulum" not in path.read_text().lower(), path


def test_the_model_needs_no_private_import():
    """This model imports from the public ``stickslip.models.api`` alone (and runs through ``stickslip``)."""
    import ast

    tree = ast.parse(Path(__file__).read_text())
    used = {n.module for n in ast.walk(tree) if isinstance(n, ast.ImportFrom) and (n.module or "").startswith("stickslip")}
    used |= {a.name for n in ast.walk(tree) if isinstance(n, ast.Import) for a in n.names if a.name.startswith("stickslip")}
    assert used == {"stickslip", "stickslip.models.api"}, used


@pytest.mark.parametrize("rpm", [10.0, 60.0, 150.0])
def test_simulate_matches_closed_form(rpm):
    exact = coulomb_cycle(k_, J_, Ts_, Td_, rpm * math.pi / 30)
    ds = ss.simulate(config(rpm, duration=6 * exact["period"]))
    m = ss.metrics(ds)
    assert ds.attrs["model"] == "pendulum" and ds.attrs["status"] == "converged"
    assert m["regime"] == "stick-slip"
    assert m["period"] == pytest.approx(exact["period"], rel=1e-6)
    assert m["bit_speed_max"] == pytest.approx(exact["peak"], rel=1e-6)
    assert m["stick_fraction"] * m["period"] == pytest.approx(exact["stick"], rel=1e-6)
    assert float(ds.bit_torque.max()) <= Ts_ * (1 + 1e-9)


def test_bifurcation_matches_closed_form():
    rpm = np.array([20.0, 45.0, 80.0, 130.0])
    # from rest, as in the paper (continuation up an undamped string may land on one of its neutral
    # pure-slip oscillations instead: a centre, not an attractor)
    ds = ss.bifurcation(config(), "pendulum.speed", [f"{r} rpm" for r in rpm], initial="rest", progress=False)
    exact = [coulomb_cycle(k_, J_, Ts_, Td_, r * math.pi / 30) for r in rpm]
    assert (ds.status.values == "converged").all() and (ds.regime.values == "stick-slip").all()
    np.testing.assert_allclose(ds.bit_speed_max.values, [e["peak"] for e in exact], rtol=1e-6)
    np.testing.assert_allclose(ds.period.values, [e["period"] for e in exact], rtol=1e-6)


def test_map_matches_closed_form_and_fails_bad_points_alone():
    rpm = np.array([30.0, 90.0])
    Ts = np.array([7e3, 9e3, 12e3])  # 7 kN·m < Td: an invalid point
    ds = ss.stick_slip_map(config(), x=("pendulum.speed", [f"{r} rpm" for r in rpm]),
                           y=("friction.static_torque", list(Ts)), progress=False)
    for i, r in enumerate(rpm):
        for j, ts in enumerate(Ts):
            pt = ds.isel({"pendulum.speed": i, "friction.static_torque": j})
            if ts < Td_:
                assert str(pt.status.values).startswith("failed: friction.static_torque: must not be below")
                continue
            exact = coulomb_cycle(k_, J_, ts, Td_, r * math.pi / 30)
            assert float(pt.bit_speed_max) == pytest.approx(exact["peak"], rel=1e-6)
            assert float(pt.period) == pytest.approx(exact["period"], rel=1e-6)
