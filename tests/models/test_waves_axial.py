"""The axial–torsional wave solver (``[dynamics] axial = true``, docs/waves.md) against closed forms
and the torque-and-drag model: the axial front's travel time and sharpness, the axial first mode
c_a/4L, a string at rest that stays so exactly (the hanging tension an exact equilibrium of the
scheme), steady rotation and picking up while rotating against ``torque_drag`` on a build-and-hold
well, the cutting bit's steady drilling, the 2-D contact law, and bad input."""

import copy
import math

import numpy as np
import pytest

import stickslip as ss
from test_multi_section import PIPE, well

RPM = math.pi / 30
L = 2269.54
C_A = math.sqrt(2.6 * 61e9 / 7850)  # PIPE gives G only: E = 2(1 + 0.3) G


def axial(cfg=None, hoist=None, **over):
    cfg = copy.deepcopy(cfg or well())
    cfg["dynamics"] = {"method": "characteristics", "axial": True}
    cfg["hoist"] = hoist or {"mode": "rate", "rate": "0 m/s"}
    for k, v in over.items():
        cfg[k] = v
    return cfg


def uniform(**over):
    """The uniform pipe on 129 torsional cells: 80 axial cells then cross it in 3e-5 of L/c_a."""
    cfg = axial(**over)
    cfg["section"] = [dict(PIPE)]
    cfg["discretization"] = {"elements": 129}
    return cfg


def test_a_block_speed_step_reaches_the_free_bit_after_the_axial_travel_time():
    """Uniform string, the block stepped to 0.1 m/s at t = 0, bit off bottom: the bit is exactly
    still before M Δt and exactly at 2V (the free end doubles the wave) from M Δt on, and M Δt is
    L/c_a within 1e-4 (the grid's rounding); the rise is within one step (outputs on the steps)."""
    cfg = uniform(bit={"radius": "0.108 m", "wob": 0.0}, hoist={"mode": "rate", "rate": "0.1 m/s"})
    p = ss.load_config(cfg).params
    M, dt = p.axial.cells, p.time_step
    assert M * dt == pytest.approx(L / C_A, rel=1e-4)
    assert p.axial.wave_time == pytest.approx(L / C_A, rel=1e-12)  # the grid keeps the cells' own c_a
    cfg["simulation"] = {"duration": 1.5 * L / C_A, "output_step": dt}
    ds = ss.simulate(cfg)
    v = ds.bit_axial_speed.values
    assert np.all(v[:M] == 0.0)
    assert np.allclose(v[M:M + 20], 0.2, rtol=1e-12)
    # the hook load drops by Z_a V at t = 0 and nothing else changes before the echo returns
    Za = float(p.axial.impedance[0])
    h = ds.hookload.values
    assert np.allclose(h[:2 * M - 1], p.axial.static[0] - Za * 0.1, rtol=1e-12)


def test_axial_first_mode_is_c_over_4L_in_a_run_and_in_the_modes():
    f1 = C_A / (4 * L)
    cfg = uniform(bit={"radius": "0.108 m", "wob": 0.0}, hoist={"mode": "rate", "rate": "0.1 m/s"})
    fa = ss.natural_frequencies(cfg, n=3, motion="axial")
    assert fa == pytest.approx(f1 * np.array([1, 3, 5]), rel=2e-4)
    assert ss.natural_frequencies(cfg, n=3, motion="axial", top="drive") == pytest.approx(fa, rel=1e-12)
    cfg["simulation"] = {"duration": 20.5 / f1, "output_step": ss.load_config(cfg).params.time_step}
    ds = ss.simulate(cfg)
    t, v = ds.time.values, ds.bit_axial_speed.values - 0.1  # a square wave of ±V about V
    up = np.flatnonzero((v[:-1] < 0) & (v[1:] >= 0))
    tc = t[up] - v[up] / (v[up + 1] - v[up]) * (t[up + 1] - t[up])
    period = (tc[-1] - tc[0]) / (len(tc) - 1)
    assert len(tc) >= 19
    assert 1 / period == pytest.approx(f1, rel=2e-4)


@pytest.mark.parametrize("config", ["aarsnes_shor_well_a.toml", "aarsnes_shor_well_a_components.toml"])
def test_a_string_at_rest_stays_at_rest_exactly_with_its_weight_hanging(config):
    """The shipped well hanging in its curved hole (wall contact at every node), the block and the
    drive still: every speed exactly 0 for 10 s, the tension exactly the hanging tension, whose hook
    value is the torque-and-drag rotating hook load."""
    cfg = ss.load_config(config).replace(
        {"dynamics.method": "characteristics", "dynamics.axial": True, "hoist.mode": "rate", "hoist.rate": 0.0,
         "top_drive.mode": "speed", "top_drive.speed": 0.0, "bit.wob": 0.0, "simulation.duration": 10.0,
         "simulation.output_step": 0.1})
    ds = ss.simulate(cfg)
    for v in ("string_speed", "axial_speed", "bit_axial_speed", "string_torque", "wob"):
        assert np.all(ds[v].values == 0.0), v
    ten = ds.tension.values
    assert np.all(ten == ten[0]) and np.all(ds.hookload.values == ten[0, 0])
    if "components" in config:
        td = ss.torque_drag(cfg, "rotating")
        assert float(ds.hookload[0]) == pytest.approx(float(td.hookload), rel=1e-9)


def build_and_hold(rate, initial="rest", duration=20.0):
    """Vertical to 600 m, built to 40° at 1200 m, held to 2000 m; 150 m of collars under 5-in pipe,
    1.2 g/cm³ mud, μ 0.3/0.25; turned at 60 rpm, the block at ``rate`` (m/s, < 0 picking up)."""
    return {"model": "multi_section",
            "well": {"survey": [["0 m", "0 deg", "0 deg"], ["600 m", "0 deg", "0 deg"], ["1200 m", "40 deg", "0 deg"],
                                ["2000 m", "40 deg", "0 deg"]],
                     "mud_density": "1200 kg/m^3", "open_static": 0.3, "open_dynamic": 0.25},
            "component": [{"name": "collars", "length": "150 m", "outer_diameter": "6.75 in",
                           "inner_diameter": "2.8125 in"},
                          {"name": "drill pipe", "outer_diameter": "5 in", "inner_diameter": "4.276 in"}],
            "discretization": {"element_length": "10 m"},
            "dynamics": {"method": "characteristics", "axial": True},
            "hoist": {"mode": "rate", "rate": f"{rate} m/s"},
            "top_drive": {"mode": "speed", "speed": "60 rpm"},
            "bit": {"radius": "0.108 m", "wob": 0.0},
            "friction": {"law": "coulomb", "static_torque": "1 N*m", "dynamic_torque": "0 N*m"},
            "simulation": {"duration": duration, "output_step": 0.01, "initial": initial}}


def test_rotating_off_bottom_takes_the_torque_and_drag_hook_load_and_torque():
    """Steady rotation at 60 rpm (the block still) on the build-and-hold well: the hook load is the
    hanging tension and the surface torque the 2-D contact's sliding torque at the live normal
    force, both equal to torque_drag's rotating off bottom (to 1e-9), and held for 5 s."""
    cfg = build_and_hold(0.0, "equilibrium", 5.0)
    ds = ss.simulate(cfg)
    td = ss.torque_drag(cfg, "rotating")
    assert np.allclose(ds.hookload.values, float(td.hookload), rtol=1e-9)
    assert np.allclose(ds.surface_torque.values, float(td.surface_torque), rtol=1e-9)
    assert np.max(np.abs(ds.string_speed.values / (60 * RPM) - 1)) < 1e-12


def test_picking_up_while_rotating_takes_the_combined_motion_torque_and_drag():
    """The block raised at 0.2 m/s while turning at 60 rpm, from rest: after 30 s the hook load and
    surface torque equal the soft-string model with the friction split along the sliding velocity
    (μ v/|u| axially, μ ω r/|u| in torque, |u| = |(v, ω r)|; torque_drag's own integrator, the same
    vector normal force; the surface torque plus the mud damping's) within 1e-3 (the issue asks
    0.5 %)."""
    from stickslip.well.torque_drag import _buoyed, profile, string_of

    V, Om, mu = 0.2, 60 * RPM, 0.25
    cfg = build_and_hold(-V, "rest", 30.0)
    cfg["damping"] = {"mud_damping_factor": "0.5 N*m*s/rad/m"}  # settles the torsional transient by 25 s
    ds = ss.simulate(cfg)
    mud = float(np.sum(ss.load_config(cfg).params.mud_damping)) * Om
    well_, secs = string_of(ss.load_config(cfg))
    nodes = np.concatenate([[0.0], np.cumsum([float(np.ravel(s.length)[0]) for s in secs])])
    w = np.array([float(np.ravel(x)[0]) for x in _buoyed(secs, well_.mud_density)])
    r = np.array([float(np.ravel(s.contact_radius)[0]) for s in secs])
    rad = lambda md: r[np.clip(np.searchsorted(nodes, md, side="right") - 1, 0, r.size - 1)]  # noqa: E731
    _, T, M, _ = profile(well_.survey, nodes, w, r, lambda md: mu * V / np.hypot(V, Om * rad(md)),
                         lambda md: mu * Om * rad(md) / np.hypot(V, Om * rad(md)), axial=1.0)
    hook = ds.hookload.sel(time=slice(29.0, 30.0)).values
    torque = ds.surface_torque.sel(time=slice(29.0, 30.0)).values
    assert np.max(np.abs(hook / T[0] - 1)) < 1e-3
    assert np.max(np.abs(torque / (M[0] + mud) - 1)) < 1e-3
    # the pick-up tension exceeds the rotating one by the axial share of the friction
    assert T[0] > float(ss.torque_drag(cfg, "rotating").hookload) * 1.05


def cutting(**over):
    """A vertical 500-m pipe on the cutting bit of examples/rgd.toml, rate mode, speed imposed (the
    drill-off time, the bit's K_w/Ω over the string's EA/L, is 2.6 s)."""
    sec = dict(PIPE, length="500 m")
    cfg = {"model": "multi_section", "section": [sec], "discretization": {"element_length": "10 m"},
           "dynamics": {"method": "characteristics", "axial": True},
           "hoist": {"mode": "rate", "rate": "30 m/h"}, "top_drive": {"mode": "speed", "speed": "60 rpm"},
           "bit": {"radius": "108 mm", "blades": 4, "inertia": "50 kg*m^2"},
           "rock": {"intrinsic_specific_energy": "60 MPa", "cutting_ratio": 0.6, "contact_strength": "60 MPa"},
           "wear_flat": {"length": "11 mm", "friction": 0.6, "geometry": 1.0},
           "friction": {"law": "cutting"},
           "damping": {"mud_damping_factor": "2 N*m*s/rad/m", "axial_mud_damping_factor": "200 N*s/m/m"},
           "simulation": {"duration": 60.0, "output_step": 0.05}}
    cfg.update(over)
    return cfg


@pytest.mark.parametrize("initial", ["equilibrium", "rest"])
def test_the_cutting_bit_drills_at_the_closed_forms(initial):
    """Steady drilling at 60 rpm and 30 m/h: ROP = V, d_n = 2πV/(nΩ), WOB = a l σ + n a ζ ε d_n,
    torque = ½ n a² ε d_n + ½ γ μ a² l σ, within 1e-9 from the equilibrium and within 1e-6 after
    60 s from rest (the bit lowered onto the rock by the block)."""
    a, n, eps, zeta, sigma, l, mu = 0.108, 4, 60e6, 0.6, 60e6, 0.011, 0.6
    V, Om = 30 / 3600, 60 * RPM
    dn = 2 * math.pi * V / (n * Om)
    W = a * l * sigma + n * a * zeta * eps * dn
    T = 0.5 * n * a * a * eps * dn + 0.5 * mu * a * a * l * sigma
    cfg = cutting(simulation={"duration": 60.0 if initial == "rest" else 5.0, "output_step": 0.05,
                              "initial": initial})
    ds = ss.simulate(cfg).sel(time=slice(55.0 if initial == "rest" else 0.0, None))
    tol = 1e-6 if initial == "rest" else 1e-9
    assert np.max(np.abs(ds.wob.values / W - 1)) < tol
    assert np.max(np.abs(ds.bit_torque.values / T - 1)) < tol
    assert np.max(np.abs(ds.bit_axial_speed.values / V - 1)) < tol
    assert np.max(np.abs(ds.bit_speed.values / Om - 1)) < tol


def test_the_2d_contact_is_set_valued_and_slides_against_the_sliding_velocity():
    """One node, diag(Ma, Mu) u + F ∋ r: stuck exactly (u = 0) while |r| ≤ F_s; sliding, the force
    is F_k along u (its two components in the ratio of the velocity's) and balances the node; with
    equal masses the closed form |u| = (|r| − F_k)/M."""
    from stickslip.models.waves_axial import contact2d

    assert contact2d(3.0, 2.0, 4.0, 5.0, 5.0, 4.0, 0, 0.0)[:3] == (0.0, 0.0, 0)  # |r| = 5 ≤ F_s
    v, u, mode, m = contact2d(3.0, 2.0, 4.0, 5.0, 5.0, 4.0, 1, 0.0)  # slipping: |r| = 5 > F_k = 4
    assert mode == 1 and v > 0 and u > 0
    Fa, Fu = 3.0 - 2.0 * v, 4.0 - 5.0 * u  # the contact's force from the node balance
    assert math.hypot(Fa, Fu) == pytest.approx(4.0, rel=1e-12)
    assert Fa * u == pytest.approx(Fu * v, rel=1e-12)  # parallel to the sliding velocity
    v, u, _, _ = contact2d(6.0, 2.0, 8.0, 2.0, 5.0, 4.0, 0, 0.0)
    assert math.hypot(v, u) == pytest.approx((10.0 - 4.0) / 2.0, rel=1e-12)
    assert contact2d(6.0, 2.0, 8.0, 2.0, 5.0, 4.0, 1, 0.3)[:2] == pytest.approx((v, u), rel=1e-12)  # warm start


@pytest.mark.parametrize("change,message", [
    ({"hoist.load": "500 kN"}, "hoist.load: give the ROP (hoist.rate) or the hook load (hoist.load), not both"),
    ({"hoist": None}, "hoist: missing"),
    ({"dynamics.method": "lumped"}, "dynamics.axial: needs dynamics.method = 'characteristics'"),
    ({"dynamics.axial": "yes"}, "dynamics.axial: expected true or false"),
], ids=["rate and load", "no hoist", "lumped", "not a boolean"])
def test_bad_input_is_one_line_naming_the_field(change, message):
    d = axial(hoist={"mode": "rate", "rate": "30 m/h"})
    for k, v in change.items():
        sec, _, key = k.partition(".")
        if v is None:
            d.pop(sec)
        else:
            d.setdefault(sec, {})[key] = v
    with pytest.raises(ss.ConfigError) as exc:
        ss.simulate(d)
    assert str(exc.value).startswith(message) and "\n" not in str(exc.value)


def test_cutting_needs_the_axial_wave():
    d = cutting()
    d["dynamics"] = {"method": "characteristics"}
    with pytest.raises(ss.ConfigError, match="^friction.law: 'cutting' needs dynamics.axial = true"):
        ss.simulate(d)


def test_cli_refuses_both_hoist_keys_with_status_2(tmp_path, capsys):
    import tomli_w

    from stickslip.cli import main

    d = axial(hoist={"mode": "rate", "rate": "30 m/h", "load": "500 kN"})
    path = tmp_path / "both.toml"
    path.write_text(tomli_w.dumps(d))
    assert main(["simulate", str(path)]) == 2
    err = capsys.readouterr().err.strip()
    assert "hoist.load" in err and len(err.splitlines()) == 1


def test_the_load_hoist_holds_the_hook_load_and_frees_the_top():
    """``hoist.mode = "load"``: the hook load is exactly the set load at every output, a load 10 kN
    under the hanging weight starts the top down at 10 kN/Z_a, and the axial modes are those of a
    free top (free–free: n c_a/2L, through top = "drive")."""
    cfg = uniform(bit={"radius": "0.108 m", "wob": 0.0})
    p = ss.load_config(cfg).params
    S0, Za, dt = float(p.axial.static[0]), float(p.axial.impedance[0]), p.time_step
    cfg["hoist"] = {"mode": "load", "load": f"{S0 - 1e4} N"}
    cfg["simulation"] = {"duration": 0.5 * L / C_A, "output_step": dt}
    ds = ss.simulate(cfg)
    assert np.all(ds.hookload.values == pytest.approx(S0 - 1e4, rel=1e-12))
    assert float(ds.axial_speed[0, 0]) == pytest.approx(1e4 / Za, rel=1e-12)
    fa = ss.natural_frequencies(cfg, n=3, motion="axial", top="drive")
    assert fa == pytest.approx(C_A / (2 * L) * np.array([1, 2, 3]), rel=2e-4)


def test_runs_equal_the_solver_before_its_batched_contact_to_rounding():
    """The shipped wave runs (torsional, and axial + torsional with 2-D contact sliding and sticking,
    the live normal force, the load hoist, the cutting bit, tests/data/make_waves_reference.py) equal
    those of the solver before the contact was batched and vectorised (commit 6343fc1) within 1e-12
    of each variable's largest value; the stick flag exactly."""
    import importlib.util
    from pathlib import Path

    data = Path(__file__).resolve().parent.parent / "data"
    spec = importlib.util.spec_from_file_location("make_waves_reference", data / "make_waves_reference.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    ref = np.load(data / "waves_runs_6343fc1.npz")
    for name, d in mod.CASES.items():
        for v, x in mod.variables(ss.simulate(d)).items():
            old = ref[f"{name}.{v}"]
            if v == "stuck":
                np.testing.assert_array_equal(x, old, err_msg=f"{name}.{v}")
            else:
                scale = np.max(np.abs(old)) or 1.0
                assert np.max(np.abs(x - old)) <= 1e-12 * scale, f"{name}.{v}"
