"""The multi-section string against closed forms: continuous two-section modes (and their order of
convergence), the torsional wave's travel time, the 2-DOF model as its one-element case, exact
stick/slip at the bit, and the shared top drive (wall contact: test_multi_section_contact.py).

Element counts are kept to a few values (1, 3, and the well's 101 at 25 m) so that the suite compiles
few engines (one per element count, cached by numba).
"""

import copy
import math

import numpy as np
import pytest
from scipy.optimize import brentq

import stickslip as ss
from conftest import coulomb_cycle

RPM = math.pi / 30
PIPE = dict(name="drill pipe", length="2269.54 m", outer_diameter="146.529 mm", inner_diameter="123.024 mm",
            shear_modulus="61 GPa", density="7850 kg/m^3")
COLLARS = dict(name="collars", length="230.46 m", outer_diameter="178.15 mm", inner_diameter="109.19 mm",
               shear_modulus="67 GPa", density="7850 kg/m^3")


def well(**sections):
    """The Aarsnes–Shor well, top fixed at 60 rpm, bit off bottom, undamped."""
    return {"model": "multi_section", "section": [dict(PIPE), dict(COLLARS)],
            "top_drive": {"mode": "speed", "speed": "60 rpm"}, "bit": {"radius": "0.108 m", "wob": 0.0},
            "friction": {"law": "pavone", "static_coefficient": 0.8, "dynamic_coefficient": 0.5, "decay": 0.9},
            "simulation": {"duration": "3 s", "output_step": "1 ms", "rtol": 1e-8}, **sections}




def two_section_exact(n=3):
    """Roots of Zp cos(ωLp/cp) cos(ωLc/cc) = Zc sin(ωLp/cp) sin(ωLc/cc) (fixed top, free bit), Hz."""
    cfg = ss.load_config(well())
    geo = []
    for i in range(2):
        g = lambda k: cfg.get(f"section[{i}].{k}")  # noqa: E731
        J = math.pi / 32 * (g("outer_diameter") ** 4 - g("inner_diameter") ** 4)
        G, rho = g("shear_modulus"), g("density")
        geo.append((g("length"), math.sqrt(G / rho), J * math.sqrt(G * rho)))
    (Lp, cp, Zp), (Lc, cc, Zc) = geo
    f = lambda w: Zp * math.cos(w * Lp / cp) * math.cos(w * Lc / cc) - Zc * math.sin(w * Lp / cp) * math.sin(w * Lc / cc)  # noqa: E731
    grid = np.linspace(1e-6, 20.0, 20001)
    vals = [f(w) for w in grid]
    roots = [brentq(f, a, b, xtol=1e-14) for a, b, fa, fb in zip(grid, grid[1:], vals, vals[1:]) if fa * fb < 0]
    return np.array(roots[:n]) / (2 * math.pi), geo


def test_two_section_frequencies_match_continuous_closed_form_at_default_discretisation():
    exact, _ = two_section_exact()
    f = ss.natural_frequencies(well(), n=3, top="fixed", bit="free")
    assert ss.load_config(well()).params.elements == 101  # the default 25-m elements
    assert exact[0] == pytest.approx(0.226, abs=5e-4)  # the paper's fundamental
    assert np.all(np.abs(f / exact - 1) < 1e-3), f / exact - 1


def test_two_section_frequencies_converge_at_second_order():
    exact, _ = two_section_exact()
    errs = []
    for h in (100.0, 50.0, 25.0, 12.5):
        cfg = well(discretization={"element_length": h})
        errs.append(np.abs(ss.natural_frequencies(cfg, n=3) / exact - 1))
    errs = np.array(errs)
    order = np.log2(errs[:-1] / errs[1:])  # halving the elements' length
    assert np.all(np.diff(errs, axis=0) < 0)  # refining always helps
    # the lumped-mass chain's dispersion error is (ωh/c)²/24: second order
    assert np.all(np.abs(order - 2.0) < 0.15), order


def test_wave_reaches_the_bit_after_the_travel_time():
    """A step in surface speed from rest arrives at the free bit after Σ L/c (to 1 %)."""
    cfg = ss.load_config(well())
    p = cfg.params
    _, geo = two_section_exact()
    travel = sum(L / c for L, c, _ in geo)
    assert float(p.wave_time) == pytest.approx(travel, rel=1e-12)
    ds = ss.simulate(cfg)
    (_, _, Zp), (_, _, Zc) = geo
    jump = 2 * (2 * Zp / (Zp + Zc)) * 60 * RPM  # transmitted into the collars, doubled at the free end
    t, w = ds.time.values, ds.bit_speed.values
    i = int(np.argmax(w > 0.5 * jump))
    arrival = t[i - 1] + (0.5 * jump - w[i - 1]) / (w[i] - w[i - 1]) * (t[i] - t[i - 1])
    assert arrival == pytest.approx(travel, rel=0.01)
    assert w[t < 0.9 * travel].max() < 0.02 * jump  # nothing before the front
    assert ds.string_speed.dims == ("time", "depth") and ds.depth.size == 102


# ------------------------------------------------------------------ the 2-DOF model as one element
def _one_element(mode, J_bit=400.0, xi=0.02):
    td = {"mode": mode, "inertia": "2122 kg*m^2", "speed": "60 rpm", "torque": "14 kN*m", "kp": 2000.0, "ki": 1000.0}
    sim = {"duration": "60 s", "output_step": "0.05 s", "rtol": 1e-9}
    fr = {"law": "pavone", "static_coefficient": 0.8, "dynamic_coefficient": 0.5, "decay": "0.9 s/rad"}
    bit = {"radius": "0.155 m", "wob": "100 kN"}
    ms = {"model": "multi_section", "section": [dict(PIPE, length="2780 m")], "discretization": {"elements": 1},
          "damping": {"structural_damping_ratio": xi, "top": 425.0, "bit": 50.0}, "top_drive": td,
          "bit": dict(bit, inertia=J_bit), "friction": fr, "simulation": sim}
    p = ss.load_config(ms).params
    k, (J_top_node, J_bit_node) = float(p.stiffness[0]), p.node_inertia
    two = {"model": "drill_string", "lumped": {"stiffness": k, "bit_inertia": J_bit_node},
           "damping": {"structural_damping_ratio": xi, "top": 425.0, "bit": 50.0},
           "top_drive": dict(td, inertia=J_top_node), "bit": bit, "friction": fr, "simulation": sim}
    return ms, two


@pytest.mark.parametrize("mode", ["speed", "torque", "pi"])
def test_one_element_with_lumped_bit_inertia_reproduces_the_two_dof_model(mode):
    ms, two = _one_element(mode)
    a, b = ss.simulate(ms), ss.simulate(two)
    assert a.attrs["elements"] == 1
    for var in ("bit_speed", "top_speed", "bit_torque", "surface_torque", "twist", "bit_angle"):
        scale = float(np.abs(b[var]).max())
        assert np.abs(a[var].values - b[var].values).max() <= 1e-9 * scale, var
    assert (a.stuck.values == b.stuck.values).all()
    ma, mb = ss.metrics(a), ss.metrics(b)
    assert ma["regime"] == mb["regime"]
    for key in ("period", "bit_speed_max", "stick_fraction"):
        if math.isfinite(mb[key]):
            assert ma[key] == pytest.approx(mb[key], rel=1e-9), key
    # the natural frequency too: the multi-section eigenproblem and the 2-DOF closed form
    for top in ("fixed", "free", "drive"):
        assert ss.natural_frequencies(ms, top=top) == pytest.approx(ss.natural_frequencies(two, top=top), rel=1e-12)


def test_structural_damping_ratio_is_the_first_modes():
    """c_e = β k_e with β = 2ξ/ω1: for one element, the 2-DOF's Cs = 2ξ√(k J1)."""
    ms, two = _one_element("speed", xi=0.05)
    p, q = ss.load_config(ms).params, ss.load_config(two).params
    assert float(p.structural_damping[0]) == pytest.approx(q.string_damping, rel=1e-12)


# ------------------------------------------------------------------ exact stick/slip at the bit
def test_exact_stick_slip_at_the_bit_matches_the_undamped_coulomb_cycle():
    k_target, J1, Ts, Td, rpm = None, 400.0, 12e3, 8e3, 60.0
    ms, _ = _one_element("speed", J_bit=J1, xi=0.0)
    ms["damping"] = {}
    ms["friction"] = {"law": "coulomb", "static_torque": Ts, "dynamic_torque": Td}
    p = ss.load_config(ms).params
    k, J = float(p.stiffness[0]), float(p.node_inertia[1])
    exact = coulomb_cycle(k, J, Ts, Td, rpm * RPM)
    ms["simulation"] = {"duration": 6 * exact["period"], "output_step": exact["period"] / 500, "rtol": 1e-11}
    m = ss.metrics(ss.simulate(ms))
    assert m["regime"] == "stick-slip"
    assert m["period"] == pytest.approx(exact["period"], rel=1e-6)
    assert m["bit_speed_max"] == pytest.approx(exact["peak"], rel=1e-6)
    assert m["stick_fraction"] * m["period"] == pytest.approx(exact["stick"], rel=1e-6)
    assert m["bit_speed_min"] == 0.0
    assert k_target is None


def test_three_element_string_sticks_exactly_and_independently_of_the_output_step():
    cfg = well(discretization={"elements": 3}, bit={"radius": "0.108 m", "wob": "100 kN"},
               top_drive={"mode": "speed", "speed": "30 rpm"},
               simulation={"duration": "30 s", "output_step": "0.01 s", "rtol": 1e-9})
    ds = ss.simulate(cfg)
    stuck = ds.stuck.values == 1
    assert stuck.any() and (~stuck).any()
    assert np.all(ds.bit_speed.values[stuck] == 0.0)  # exactly zero, no creep
    Ts = ds.attrs["static_torque"]
    assert np.all(np.abs(ds.bit_torque.values[stuck]) <= Ts * (1 + 1e-12))
    coarse = copy.deepcopy(cfg)
    coarse["simulation"]["output_step"] = "0.37 s"
    a, b = ss.metrics(ds), ss.metrics(ss.simulate(coarse))
    assert a["regime"] == "stick-slip"
    for key in ("period", "bit_speed_max", "stick_fraction"):
        assert a[key] == pytest.approx(b[key], rel=1e-12)


# ------------------------------------------------------------------ the shared top drive (issue 10)
def small_well(elements=3, contact=True, **sim):
    """The shipped Aarsnes–Shor well (examples/aarsnes_shor_well_a.toml) cut into a few elements."""
    import tomllib

    from conftest import EXAMPLES

    with open(EXAMPLES / "aarsnes_shor_well_a.toml", "rb") as fh:
        d = tomllib.load(fh)
    d["discretization"] = {"elements": elements}
    if not contact:
        del d["contact"]
    d["simulation"].update(sim)
    return ss.load_config(d)


def test_state_layout_follows_the_top_drive_variant():
    """NS = 2N + 2 + NTDS: no drive state in speed and torque mode, the PI integral, or the full block."""
    from stickslip.models import multi_section as msm
    from stickslip.models import top_drive as td

    base = small_well()
    n = 3
    for changes, ntds in (({"top_drive.mode": "speed"}, 0), ({"top_drive.mode": "torque"}, 0),
                          ({"top_drive.mode": "pi"}, 1), ({"top_drive.mode": "soft_torque"}, 1),
                          ({"top_drive.mode": "z_torque"}, td.NSTATES),
                          ({"top_drive.mode": "pi", "top_drive.max_torque_rate": "50 kN*m/s"}, td.NSTATES)):
        k = msm.kernel(base.replace(changes).params)
        assert (k.NS, k.NTDS, k.BIT_SPEED, k.NORM_STATES) == (2 * n + 2 + ntds, ntds, 2 * n + 1, 2 * n + 3), changes


def test_z_torque_drive_with_saturation_matches_the_dop853_reference():
    """Z-Torque (tuned from the string) saturating at 12 kN·m, bit stick-slipping from rest: the kernel
    against the independent event-driven DOP853 integration of the same equations."""
    from reference_multi_section import reference_run

    base = small_well(contact=False, duration="20 s", output_step="0.05 s", rtol=1e-10)
    cfg = base.replace({**ss.tune(base, "z_torque"), "top_drive.max_torque": "12 kN*m"})
    ds = ss.simulate(cfg)
    t = ds.time.values
    Y, modes = reference_run(cfg, t)
    n = 3
    assert Y.shape == (t.size, 2 * n + 4)
    assert (modes == 0).any() and (modes != 0).any()  # it sticks and slips
    assert np.nanmax(ds.surface_torque.values) == pytest.approx(12e3, rel=1e-12)  # the limit is reached
    scale = float(np.max(np.abs(Y[:, n + 1:2 * n + 2])))
    np.testing.assert_allclose(ds.string_speed.values, Y[:, n + 1:2 * n + 2], atol=1e-6 * scale)
    twist = Y[:, 1:n + 1].sum(axis=1)
    np.testing.assert_allclose(ds.twist.values, twist, atol=1e-6 * np.max(np.abs(twist)))
    assert np.mean(ds.stuck.values == (modes == 0)) > 0.995


def test_pi_run_is_the_same_in_the_full_variant_as_a_linear_controller():
    """A PI realised as the "linear" transfer function kp + ki/s runs in the full 7-state drive block;
    the PI mode in its one-state variant: the same run (the error norm averages over 2N + 3 states)."""
    base = small_well(duration="40 s")
    p = base.params
    pi = ss.simulate(base)
    lin = ss.simulate(base.replace({"top_drive.mode": "linear", "top_drive.speed_numerator": [p.kp, p.ki],
                                    "top_drive.speed_denominator": [1.0, 0.0]}))
    assert pi.time.size == lin.time.size
    for var in ("bit_speed", "top_speed", "surface_torque", "string_speed"):
        np.testing.assert_allclose(lin[var].values, pi[var].values, rtol=0, atol=1e-9 * float(np.abs(pi[var]).max()))


def test_rate_limited_drive_bounds_the_surface_torque_slew():
    """max_torque_rate on the multi-section string: the motor torque (the surface torque output) never
    slews faster than the limit (to the run's tolerance), and the run stays finite."""
    cfg = small_well(duration="60 s", output_step="0.01 s", rtol=1e-8).replace({"top_drive.max_torque_rate": "2 kN*m/s"})
    ds = ss.simulate(cfg)
    rate = np.diff(ds.surface_torque.values) / np.diff(ds.time.values)
    assert np.max(np.abs(rate)) <= 2000.0 * (1 + 1e-6)
    assert np.max(np.abs(rate)) >= 2000.0 * (1 - 1e-6)  # and the limit is reached
    assert np.all(np.isfinite(ds.string_speed.values))
