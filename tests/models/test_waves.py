"""The wave solver (``[dynamics] method = "characteristics"``) against closed forms: the travel time
and sharpness of a front, the first mode c/4L, a string at rest (and in steady rotation) that stays
so exactly, its modes against the continuous two-section closed form, and exact Coulomb contact at
every node (docs/waves.md). One compiled kernel serves every cell count."""

import copy
import math

import numpy as np
import pytest

import stickslip as ss
from test_multi_section import PIPE, two_section_exact, well

RPM = math.pi / 30
OMEGA = 60 * RPM


def wave(cfg=None, **over):
    cfg = copy.deepcopy(cfg or well())
    cfg["dynamics"] = {"method": "characteristics"}
    for k, v in over.items():
        cfg[k] = v
    return cfg


def uniform(**over):
    cfg = wave(**over)
    cfg["section"] = [dict(PIPE)]
    return cfg


def test_the_grid_keeps_the_total_travel_time_and_rounds_each_section_finely():
    _, geo = two_section_exact()
    p = ss.load_config(wave()).params
    travel = sum(L / c for L, c, _ in geo)
    assert p.elements * p.time_step == pytest.approx(travel, rel=1e-12)
    # each section's own travel time, on the grid n_s Δt
    n_pipe = int(np.sum(p.element_section == 0))
    assert n_pipe * p.time_step == pytest.approx(geo[0][0] / geo[0][1], rel=2e-3)


def test_a_speed_step_reaches_the_free_bit_after_exactly_the_travel_time():
    """Uniform string, top stepped to 60 rpm at t = 0, bit free: the bit is exactly still before
    L/c and exactly at 2Ω (the free end doubles the wave) from L/c on (outputs on the steps)."""
    cfg = uniform(bit={"radius": "0.108 m", "wob": 0.0})
    p = ss.load_config(cfg).params
    L, c = 2269.54, math.sqrt(61e9 / 7850)
    assert p.elements * p.time_step == pytest.approx(L / c, rel=1e-12)
    cfg["simulation"] = {"duration": 1.2 * L / c, "output_step": p.time_step}
    ds = ss.simulate(cfg)
    t, w = ds.time.values, ds.bit_speed.values
    k = p.elements
    assert np.all(w[:k] == 0.0)
    assert w[k] == pytest.approx(2 * OMEGA, rel=1e-12)
    assert np.allclose(w[k:k + 10], 2 * OMEGA, rtol=1e-12)
    assert t[k] == pytest.approx(L / c, rel=1e-12)


def test_the_front_at_the_bit_of_the_well_is_on_time_and_sharp():
    """The two-section well on 2.5-m cells: the bit's half-height crossing within 0.1 % of Σ L/c, its
    10–90 % rise within 2 cells' travel time (the output interpolates linearly between steps)."""
    _, geo = two_section_exact()
    travel = sum(L / c for L, c, _ in geo)
    cfg = wave(discretization={"element_length": "2.5 m"})
    cfg["simulation"] = {"duration": 1.05 * travel, "output_step": "0.05 ms"}
    p = ss.load_config(cfg).params
    ds = ss.simulate(cfg)
    t, w = ds.time.values, ds.bit_speed.values
    plateau = w[-1]  # before the collars' first echo returns (2·230 m/c = 0.16 s later)
    (_, _, Zp), (_, _, Zc) = geo
    # an exact reflection at the impedance jump: transmitted 2 Zp/(Zp + Zc), doubled at the free bit
    assert plateau == pytest.approx(2 * 2 * Zp / (Zp + Zc) * OMEGA, rel=1e-12)

    def cross(f):
        i = np.argmax(w >= f * plateau)
        return t[i - 1] + (f * plateau - w[i - 1]) / (w[i] - w[i - 1]) * (t[i] - t[i - 1])

    assert cross(0.5) == pytest.approx(travel, rel=1e-3)
    assert cross(0.9) - cross(0.1) <= 2 * p.time_step
    assert np.all(w[t < travel - 2 * p.time_step] == 0.0)


def test_first_mode_of_a_uniform_string_is_c_over_4L_in_a_run_and_in_the_modes():
    L, c = 2269.54, math.sqrt(61e9 / 7850)
    f1 = c / (4 * L)
    cfg = uniform(bit={"radius": "0.108 m", "wob": 0.0})
    assert ss.natural_frequencies(cfg, n=3) == pytest.approx(f1 * np.array([1, 3, 5]), rel=1e-12)
    cfg["simulation"] = {"duration": 20.5 / f1, "output_step": "1 ms"}
    ds = ss.simulate(cfg)
    t, w = ds.time.values, ds.bit_speed.values - OMEGA  # a square wave of ±Ω about Ω
    up = np.flatnonzero((w[:-1] < 0) & (w[1:] >= 0))
    tc = t[up] - w[up] / (w[up + 1] - w[up]) * (t[up + 1] - t[up])
    period = (tc[-1] - tc[0]) / (len(tc) - 1)
    assert len(tc) >= 19
    assert 1 / period == pytest.approx(f1, rel=5e-4)


def test_two_section_modes_converge_to_the_continuous_closed_form():
    exact, _ = two_section_exact()
    e25 = np.abs(ss.natural_frequencies(wave(), n=3) / exact - 1)
    e10 = np.abs(ss.natural_frequencies(wave(discretization={"element_length": "10 m"}), n=3) / exact - 1)
    assert np.all(e25 < 3e-4) and np.all(e10 < 3e-5), (e25, e10)  # the sections' travel times on the grid


def test_a_string_at_rest_stays_at_rest_exactly():
    cfg = ss.load_config("aarsnes_shor_well_a.toml").replace(
        {"dynamics.method": "characteristics", "top_drive.speed": 0.0, "simulation.duration": 20.0,
         "simulation.output_step": 0.1})
    ds = ss.simulate(cfg)
    for v in ("string_speed", "string_torque", "string_angle", "surface_torque", "bit_torque"):
        assert np.all(ds[v].values == 0.0), v


def test_steady_rotation_stays_steady_with_damping_and_sliding_wall_contact():
    """From the exact equilibrium (μs = μk, mud damping, the bit's Pavone law on bottom) the state is
    kept to rounding: the node sources balance the invariants."""
    cfg = ss.load_config("aarsnes_shor_well_a.toml").replace(
        {"dynamics.method": "characteristics", "top_drive.mode": "speed", "simulation.initial": "equilibrium",
         "contact.static_friction_coefficient": 0.425, "simulation.duration": 30.0, "simulation.output_step": 0.5})
    ds = ss.simulate(cfg)
    w = ds.string_speed.values
    assert np.max(np.abs(w / OMEGA - 1)) < 1e-12
    tq = ds.string_torque.values
    assert np.max(np.abs(tq - tq[0])) < 1e-9 * np.max(np.abs(tq))
    p = cfg.params
    expected = np.sum(p.mud_damping) * OMEGA + np.sum(p.wall_dynamic) + float(ds.bit_torque[0])
    assert np.allclose(ds.surface_torque.values, expected, rtol=1e-12)


def one_contact(rpm, mus=0.4, muk=0.25):
    """The uniform pipe, vertical but for a short horizontal stretch around the node at 1000 m, whose
    wall contact is then the only one (25-m cells); top stepped to ``rpm``, bit free."""
    x, h = 1000.0, 2269.54 / 91
    x = round(x / h) * h
    rows = [["0 m", "0 deg"], [f"{x - h / 2} m", "0 deg"], [f"{x - h / 4} m", "90 deg"], [f"{x + h / 4} m", "90 deg"],
            [f"{x + h / 2} m", "0 deg"], ["3000 m", "0 deg"]]
    cfg = uniform(bit={"radius": "0.108 m", "wob": 0.0}, top_drive={"mode": "speed", "speed": f"{rpm} rpm"},
                  contact={"static_friction_coefficient": mus, "dynamic_friction_coefficient": muk, "survey": rows})
    return cfg


@pytest.mark.parametrize("rpm", [1.0, 60.0], ids=["stuck: reflects", "slips: transmits"])
def test_a_front_meets_one_coulomb_contact_exactly(rpm):
    """d'Alembert at a point contact: the front ``A = 2ZΩ`` (τ = ZΩ) sticks the node while
    ``A ≤ T_s`` (the node is a fixed end: nothing passes, the torque above doubles) and otherwise
    slips it at ``Ω − T_k/(2Z)``, passed on below."""
    cfg = one_contact(rpm)
    p = ss.load_config(cfg).params
    ws, wk = np.asarray(p.wall_static), np.asarray(p.wall_dynamic)
    (node,) = np.flatnonzero(ws)
    assert p.elements == 91 and ws[node] > 0
    Z, W = float(p.impedance[0]), rpm * RPM
    dt = p.time_step
    cfg["simulation"] = {"duration": 1.5 * node * dt, "output_step": dt}
    ds = ss.simulate(cfg)
    k = node + 3  # three steps after the front reached the node
    w = ds.string_speed.values[k]
    tq = ds.string_torque.values[k]
    if 2 * Z * W <= ws[node]:
        assert np.all(ds.string_speed.values[:, node:] == 0.0)  # stuck exactly: nothing passes
        assert tq[node - 2] == pytest.approx(2 * Z * W, rel=1e-12)  # the reflection from a fixed end
        assert w[node - 2] == 0.0  # and the string behind it wound up, still
    else:
        slip = W - wk[node] / (2 * Z)
        assert w[node] == pytest.approx(slip, rel=1e-12)
        assert w[node + 1] == pytest.approx(slip, rel=1e-12)
        assert w[node - 1] == pytest.approx(slip, rel=1e-12)  # the reflected −T_k/2 behind
        assert tq[node - 1] == pytest.approx(Z * W + wk[node] / 2, rel=1e-12)
        assert tq[node + 1] == pytest.approx(Z * W - wk[node] / 2, rel=1e-12)


def test_a_string_lying_in_an_inclined_hole_needs_the_break_off_torque():
    """Rotated at 1 rpm from rest in a 60° hole (μ 0.3): the bit is exactly still until the
    surface torque reaches ∫ μ w sin(inc) r dx (within 1 %: the wave's own Z Ω), every node exactly
    stuck until its load exceeds its static limit."""
    rows = [["0 m", "60 deg"], ["3000 m", "60 deg"]]
    cfg = uniform(bit={"radius": "0.108 m", "wob": 0.0}, top_drive={"mode": "speed", "speed": "1 rpm"},
                  contact={"static_friction_coefficient": 0.3, "survey": rows},
                  simulation={"duration": "30 s", "output_step": "0.01 s"})
    cfg["section"][0]["length"] = "600 m"  # wound up in 18 s
    p = ss.load_config(cfg).params
    area = math.pi / 4 * (0.146529 ** 2 - 0.123024 ** 2)
    closed = 0.3 * 7850 * 9.80665 * area * math.sin(math.radians(60)) * 0.146529 / 2 * 600
    assert float(np.sum(p.wall_static)) == pytest.approx(closed, rel=1e-9)
    ds = ss.simulate(cfg)
    w, T = ds.bit_speed.values, ds.surface_torque.values
    i = np.argmax(w > 0)
    assert i > 0 and np.all(w[:i] == 0.0)
    assert T[i] == pytest.approx(closed, rel=1e-2)


def aarsnes_shor(mode, mus):
    """The shipped well off bottom at 60 rpm, 120 s from rest (wall μk 0.425)."""
    cfg = ss.load_config("aarsnes_shor_well_a.toml").replace(
        {"dynamics.method": "characteristics", "bit.wob": 0.0, "top_drive.mode": mode,
         "contact.static_friction_coefficient": mus, "simulation.duration": 120.0, "simulation.output_step": 0.01})
    ds = ss.simulate(cfg)
    w = ds.bit_speed.sel(time=slice(60.0, 120.0)).values / RPM
    return w.max() - w.min(), w.mean()


def test_aarsnes_shor_well_off_bottom_with_coulomb_wall_contact_rotates_smoothly():
    """μs = μk: under the field PI the bit's swing over 60–120 s is below 10 rpm around 60 rpm."""
    swing, mean = aarsnes_shor("pi", 0.425)
    assert swing < 10.0 and mean == pytest.approx(60.0, abs=1.0)


def test_aarsnes_shor_well_off_bottom_z_torque_with_the_static_drop():
    """μs/μk = 0.885/0.425 under Z-Torque: the swing over 60–120 s is below 5 rpm."""
    swing, mean = aarsnes_shor("z_torque", 0.885)
    assert swing < 5.0 and mean == pytest.approx(60.0, abs=1.0)


def test_cli_simulate_runs_the_wave_solver_and_continuation_refuses_it(tmp_path, capsys):
    from stickslip.cli import main

    cfg = ss.load_config("aarsnes_shor_well_a.toml").replace(
        {"dynamics.method": "characteristics", "simulation.duration": 5.0, "simulation.output_step": 0.05})
    path = tmp_path / "well.toml"
    path.write_text(cfg.to_toml())
    out = tmp_path / "run.nc"
    # the wave solver recognises no steady state: its runs end "not converged" (exit status 3)
    assert main(["simulate", str(path), "-o", str(out)]) == 3
    import xarray as xr

    assert "status" in capsys.readouterr().out
    with xr.open_dataset(out) as ds:
        assert ds.attrs["method"] == "characteristics" and ds.string_speed.shape[1] == cfg.params.elements + 1
    with pytest.raises(ss.ConfigError, match="dynamics.method"):
        ss.continuation(cfg, "top_drive.speed", "40 rpm", "60 rpm")


def test_steady_rotation_in_a_straight_inclined_hole_takes_the_torque_and_drag_closed_form():
    """Rotated at 60 rpm from rest in a straight 60° hole (μ 0.3, buoyed in 1.2 g/cm³ mud, mud
    damping d): the surface torque settles on ``μ w sin θ r L + d L Ω`` (within 1e-6 over 110–120 s;
    the torque-and-drag closed form of a soft string rotating off bottom)."""
    rows = [["0 m", "60 deg"], ["3000 m", "60 deg"]]
    cfg = uniform(bit={"radius": "0.108 m", "wob": 0.0}, top_drive={"mode": "speed", "speed": "60 rpm"},
                  contact={"static_friction_coefficient": 0.3, "survey": rows, "mud_density": "1200 kg/m^3"},
                  damping={"mud_damping_factor": "0.05 N*m*s/rad/m"},
                  simulation={"duration": "120 s", "output_step": "0.01 s"})
    L = 2269.54
    area = math.pi / 4 * (0.146529 ** 2 - 0.123024 ** 2)
    w = 7850 * 9.80665 * area * (1 - 1200 / 7850)
    closed = 0.3 * w * math.sin(math.radians(60)) * 0.146529 / 2 * L + 0.05 * L * OMEGA
    T = ss.simulate(cfg).surface_torque.sel(time=slice(110.0, 120.0)).values
    assert np.max(np.abs(T / closed - 1)) < 1e-6


@pytest.mark.parametrize("change,message", [
    ({"dynamics.method": "charactristics"}, "dynamics.method: must be one of"),
    ({"damping.structural_damping_ratio": 0.01}, "damping.structural_damping_ratio: not with dynamics.method"),
], ids=["misspelt method", "structural damping"])
def test_bad_input_is_one_line_naming_the_field(change, message):
    with pytest.raises(ss.ConfigError) as exc:
        ss.simulate(ss.load_config("aarsnes_shor_well_a.toml").replace({"dynamics.method": "characteristics", **change}))
    assert str(exc.value).startswith(message) and "\n" not in str(exc.value)
    with pytest.raises(ss.ConfigError, match="^motion: 'axial'"):
        ss.natural_frequencies(ss.load_config("aarsnes_shor_well_a.toml"), motion="axial")
