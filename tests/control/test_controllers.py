"""Top-drive controllers (issue 10): R(f) against its closed form, the SoftTorque minimum, PI-mode
stability against an independent eigenvalue calculation, saturation, kp × ki maps."""

import math

import numpy as np
import pytest
from scipy.optimize import brentq, minimize_scalar

import stickslip as ss
from conftest import EXAMPLES
from stickslip.errors import ConfigError

FULL = EXAMPLES / "full_scale.toml"
WELL = EXAMPLES / "aarsnes_shor_2dof.toml"


def pipe_impedance(cfg):
    """ζ = J √(G ρ) of the drill pipe, by hand."""
    od, id_ = cfg.get("drill_pipe.outer_diameter"), cfg.get("drill_pipe.inner_diameter")
    G = cfg.get("drill_pipe.youngs_modulus") / (2 * (1 + cfg.get("drill_pipe.poisson_ratio")))
    return math.pi / 32 * (od**4 - id_**4) * math.sqrt(G * cfg.get("drill_pipe.density"))


@pytest.mark.parametrize("kp, ki, inertia", [(2000.0, 1000.0, 2122.0), (498.0, 6143.0, 2900.0), (0.0, 50.0, 10.0)])
def test_reflection_coefficient_is_the_closed_form(kp, ki, inertia):
    cfg = ss.load_config(FULL).replace({"top_drive.mode": "pi", "top_drive.kp": kp, "top_drive.ki": ki,
                                         "top_drive.inertia": inertia, "damping.top": 0.0})
    f = np.geomspace(1e-3, 50.0, 400)
    R = ss.reflection_coefficient(cfg, f)
    zeta = pipe_impedance(cfg)
    s = 2j * np.pi * f
    C = kp + ki / s + inertia * s
    closed = np.abs((C - zeta) / (C + zeta))
    assert R.attrs["impedance"] == pytest.approx(zeta, rel=1e-14)
    assert np.max(np.abs(R.values - closed)) < 1e-12
    assert R.dims == ("frequency",) and np.array_equal(R.frequency.values, f)


def test_reflection_includes_top_damping_and_speed_mode_reflects_all():
    cfg = ss.load_config(FULL).replace({"top_drive.mode": "pi"})
    f = np.array([0.1, 0.5, 2.0])
    s = 2j * np.pi * f
    C = 2000.0 + 425.0 + 1000.0 / s + 2122.0 * s
    zeta = pipe_impedance(cfg)
    assert np.max(np.abs(ss.reflection_coefficient(cfg, f).values - np.abs((C - zeta) / (C + zeta)))) < 1e-12
    assert np.all(ss.reflection_coefficient(ss.load_config(FULL), f).values == 1.0)


@pytest.mark.parametrize("path", [FULL, WELL])
def test_soft_torque_tuning_puts_the_minimum_of_R_at_the_first_mode(path):
    cfg = ss.load_config(path)
    p = cfg.params
    f1 = math.sqrt(p.stiffness / p.bit_inertia) / (2 * math.pi)
    tuned = ss.tune(cfg, "soft_torque")
    assert tuned["top_drive.mode"] == "soft_torque"
    assert tuned["top_drive.kp"] == pytest.approx(pipe_impedance(cfg) - p.top_damping, rel=1e-12)
    assert tuned["top_drive.ki"] == pytest.approx(p.top_inertia * (2 * math.pi * f1) ** 2, rel=1e-12)
    soft = cfg.replace(tuned)
    res = minimize_scalar(lambda lf: float(ss.reflection_coefficient(soft, [math.exp(lf)])[0]),
                          bracket=(math.log(f1 / 2), math.log(f1 * 2)), tol=1e-10)
    assert math.exp(res.x) == pytest.approx(f1, rel=1e-4)  # the minimum is flat (quadratic): 1e-4 in f
    assert float(ss.reflection_coefficient(soft, [f1])[0]) < 1e-9  # and it is zero there (kp = ζ)
    grid = ss.reflection_coefficient(soft, np.geomspace(f1 / 10, f1 * 10, 2001))
    assert abs(float(grid.frequency[np.argmin(grid.values)]) / f1 - 1) < 2e-3


def test_z_torque_absorbs_over_a_broad_band_and_stiff_reflects():
    cfg = ss.load_config(WELL)
    f1 = ss.reflection_coefficient(cfg, [1.0]).attrs["first_modes"][0]
    f = np.array([f1 / 2, f1, 2 * f1])
    z = ss.reflection_coefficient(cfg.replace(ss.tune(cfg, "z_torque")), f).values
    stiff = ss.reflection_coefficient(cfg.replace(ss.tune(cfg, "stiff")), f).values
    assert np.all(z < 0.1) and np.all(stiff > 0.95)  # (at 4 f1 the finite speed loop shows: R = 0.23)


# ------------------------------------------------------------------ linear stability, PI mode
def pi_matrix(p, w):
    """The 2-DOF string + PI drive linearised about steady rotation at w, written by hand:
    states (x, Ω1, Ω2, ∫e). T'(w) the Pavone slope."""
    f = p.friction
    dT = -f.wob * f.radius * (f.static_coefficient - f.dynamic_coefficient) * f.decay * math.exp(-f.decay * w)
    k, J1, J2, C1, Cs, C2 = p.stiffness, p.bit_inertia, p.top_inertia, p.bit_damping, p.string_damping, p.top_damping
    return np.array([
        [0.0, -1.0, 1.0, 0.0],
        [k / J1, -(Cs + C1 + dT) / J1, Cs / J1, 0.0],
        [-k / J2, Cs / J2, -(Cs + C2 + p.kp) / J2, p.ki / J2],
        [0.0, 0.0, -1.0, 0.0],
    ])


def lead(eig):
    return max(np.real(eig))


@pytest.mark.parametrize("rpm", [30.0, 50.0, 80.0])
def test_pi_mode_eigenvalues_match_the_hand_linearisation(rpm):
    cfg = ss.load_config(FULL).replace({"top_drive.mode": "pi", "top_drive.speed": f"{rpm} rpm"})
    out = ss.linear_stability(cfg)
    w = rpm * math.pi / 30
    assert out["bit_speed"] == pytest.approx(w, rel=1e-14)
    ref = np.linalg.eigvals(pi_matrix(cfg.params, w))
    got = out["eigenvalues"]
    assert got.shape == (4,)
    key = lambda z: (round(z.real, 6), round(z.imag, 6))  # noqa: E731
    for a, b in zip(sorted(got, key=key), sorted(ref, key=key)):
        assert abs(a - b) <= 1e-6 * max(abs(b), 1.0)
    assert out["stable"] == (lead(ref) < 0)


def test_pi_mode_critical_surface_speed_matches_the_hand_linearisation():
    cfg = ss.load_config(FULL).replace({"top_drive.mode": "pi"})
    p = cfg.params
    w_ref = brentq(lambda w: lead(np.linalg.eigvals(pi_matrix(p, w))), 2.0, 10.0, xtol=1e-14, rtol=1e-15)
    w_lib = brentq(lambda w: lead(ss.linear_stability(cfg.replace({"top_drive.speed": w}))["eigenvalues"]),
                   2.0, 10.0, xtol=1e-12, rtol=1e-14)
    assert abs(w_lib / w_ref - 1) < 1e-6
    assert ss.linear_stability(cfg.replace({"top_drive.speed": w_ref * 1.001}))["stable"]
    assert not ss.linear_stability(cfg.replace({"top_drive.speed": w_ref * 0.999}))["stable"]


@pytest.mark.parametrize("changes, n", [
    ({"top_drive.mode": "speed"}, 2), ({"top_drive.mode": "torque"}, 3), ({"top_drive.mode": "pi"}, 4),
    ({"top_drive.mode": "soft_torque"}, 4), ({"top_drive.mode": "z_torque"}, 5),
    ({"top_drive.mode": "linear", "top_drive.speed_numerator": [2000.0, 1000.0],
      "top_drive.speed_denominator": [1.0, 0.0]}, 4),
    ({"top_drive.mode": "pi", "top_drive.max_torque_rate": "50 kN*m/s"}, 5),
])
def test_linear_stability_covers_every_mode(changes, n):
    out = ss.linear_stability(ss.load_config(FULL).replace(changes))
    assert out["eigenvalues"].shape == (n,) and np.all(np.isfinite(out["eigenvalues"]))
    assert isinstance(out["stable"], bool) and out["bit_speed"] > 0


def test_linear_mode_realises_a_pi_exactly():
    base = ss.load_config(FULL).replace({"top_drive.speed": "40 rpm"})
    pi = ss.simulate(base.replace({"top_drive.mode": "pi"}))
    lin = ss.simulate(base.replace({"top_drive.mode": "linear", "top_drive.speed_numerator": [2000.0, 1000.0],
                                    "top_drive.speed_denominator": [1.0, 0.0]}))
    np.testing.assert_allclose(lin.bit_speed.values, pi.bit_speed.values, rtol=0, atol=1e-9)


def test_linear_mode_has_the_pi_anti_windup_when_saturated():
    """A saturated linear controller winds up unless its states are tracked back: with L = B/d_e its
    realisation of a PI is the "pi" mode, anti-windup included (the drive is held at max_torque for
    seconds during the spin-up, so without it the two runs would part)."""
    base = ss.load_config(FULL).replace({"top_drive.speed": "100 rpm", "top_drive.mode": "pi", "top_drive.kp": 2000.0,
                                         "top_drive.ki": 1000.0, "top_drive.max_torque": "18 kN*m",
                                         "simulation.duration": 120.0})
    pi = ss.simulate(base)
    lin = ss.simulate(base.replace({"top_drive.mode": "linear", "top_drive.speed_numerator": [2000.0, 1000.0],
                                    "top_drive.speed_denominator": [1.0, 0.0]}))
    held = np.abs(pi.surface_torque.values) >= 18e3 * (1 - 1e-12)
    assert held.sum() * 0.01 > 1.0  # more than a second at the limit
    np.testing.assert_allclose(lin.bit_speed.values, pi.bit_speed.values, rtol=0, atol=1e-9)
    np.testing.assert_allclose(lin.surface_torque.values, pi.surface_torque.values, rtol=0, atol=1e-6)


def test_linear_anti_windup_only_for_a_minimum_phase_feedthrough():
    from stickslip.models.top_drive import _anti_windup, _canonical

    A, C, d = _canonical([2000.0, 1000.0], [1.0, 0.0], "speed")  # a PI: zero at −0.5
    assert _anti_windup(A, C, d) == pytest.approx([1 / 2000.0])
    A, C, d = _canonical([2000.0, -1000.0], [1.0, 0.0], "speed")  # zero at +0.5: none
    assert list(_anti_windup(A, C, d)) == [0.0]
    A, C, d = _canonical([1000.0], [1.0, 0.0], "speed")  # strictly proper (d = 0): none
    assert list(_anti_windup(A, C, d)) == [0.0]


# ------------------------------------------------------------------ saturation and rate limit
@pytest.mark.parametrize("changes, fraction, proven", [
    ({"top_drive.mode": "pi"}, 0.75, True), ({"top_drive.mode": "soft_torque"}, 0.75, True),
    ({"top_drive.mode": "z_torque"}, 0.75, False),  # stuck; the proof of stuck-for-good may come late
    ({"top_drive.mode": "pi", "top_drive.max_torque_rate": "20 kN*m/s"}, 0.75, True),
    ({"top_drive.mode": "torque", "top_drive.torque": "30 kN*m"}, 0.45, True),  # a torque step overshoots ×2
])
def test_a_drive_limited_below_break_off_stays_stuck(changes, fraction, proven):
    """The limit bounds the motor torque; the string torque can exceed it by what the top's kinetic
    energy adds, Ω √(k J2) (1.4 kN·m at 10 rpm): below break-off with that margin, stuck for good."""
    cfg = ss.load_config(WELL).replace({**changes, "top_drive.speed": "10 rpm", "simulation.duration": 120.0})
    p = cfg.params
    Ts = p.friction.static_torque  # WOB R μs = 9.56 kN·m
    assert fraction * Ts + (10 * math.pi / 30) * math.sqrt(p.stiffness * p.top_inertia) < Ts
    ds = ss.simulate(cfg.replace({"top_drive.max_torque": fraction * Ts}))
    m = ss.metrics(ds)
    assert m["regime"] == "stuck"  # (proven stuck for good, or still stuck at the end: status says which)
    # stuck for good proven (converged) where the drive's saturation lets the proof through early;
    # for Z-Torque it may come after 120 s (status not converged): either way never a NaN, never free
    assert ds.attrs["status"] in (("converged",) if proven else ("converged", "not converged"))
    assert np.all(np.isfinite(ds.bit_speed.values)) and np.all(ds.bit_speed.values == 0.0)
    assert m["bit_speed_mean"] == 0.0 and m["bit_speed_max"] == 0.0
    # (exact when clipped; the rate limit's lagged torque is an integrated state: to the run's rtol)
    assert np.nanmax(np.abs(ds.surface_torque.values)) <= fraction * Ts * (1 + 1e-6)
    if proven:  # and the limit is what holds it (Z-Torque also slows the top as the torque builds)
        free = ss.metrics(ss.simulate(cfg.replace({"top_drive.max_torque": 1.5 * Ts})))
        assert free["regime"] != "stuck"


def test_rate_limit_bounds_the_torque_slew():
    cfg = ss.load_config(WELL).replace({"top_drive.max_torque_rate": "2 kN*m/s", "simulation.duration": 60.0,
                                        "simulation.output_step": 0.01})
    ds = ss.simulate(cfg)
    rate = np.diff(ds.surface_torque.values) / np.diff(ds.time.values)
    assert np.max(np.abs(rate)) <= 2000.0 * (1 + 1e-6)
    assert np.all(np.isfinite(ds.bit_speed.values))


# ------------------------------------------------------------------ maps over the gains
def test_kp_ki_map_through_the_map_engine():
    cfg = ss.load_config(WELL).replace({"simulation.duration": 200.0})
    kp = ["500 N*m*s/rad", "5000 N*m*s/rad", "38000 N*m*s/rad"]
    ki = ["5000 N*m/rad", "100000 N*m/rad"]
    ds = ss.stick_slip_map(cfg, x=("top_drive.kp", kp), y=("top_drive.ki", ki), progress=False)
    assert ds.regime.shape == (3, 2) or ds.regime.shape == (2, 3)
    one = ss.metrics(ss.simulate(cfg.replace({"top_drive.kp": kp[2], "top_drive.ki": ki[1]})))
    point = ds.sel({"top_drive.kp": 38000.0, "top_drive.ki": 100000.0})
    assert str(point.regime.values) == one["regime"] == "stick-slip"
    assert float(point.severity) == pytest.approx(one["severity"], rel=1e-4)


# ------------------------------------------------------------------ user errors
@pytest.mark.parametrize("changes, field", [
    ({"top_drive.max_torque": "10 kN*m"}, "top_drive.max_torque"),  # speed mode
    ({"top_drive.mode": "pi", "top_drive.max_torque": "-1 kN*m"}, "top_drive.max_torque"),
    ({"top_drive.mode": "pi", "top_drive.max_torque_rate": "1 kN*m"}, "top_drive.max_torque_rate"),
    ({"top_drive.mode": "linear", "top_drive.speed_numerator": [1.0, 2.0, 3.0],
      "top_drive.speed_denominator": [1.0, 0.0]}, "top_drive.speed_numerator"),
])
def test_user_errors_name_the_field(changes, field):
    with pytest.raises(ConfigError) as exc:
        ss.load_config(FULL).replace(changes)
    assert exc.value.field == field and "\n" not in str(exc.value)


def test_lumped_string_needs_an_impedance_for_soft_torque():
    lumped = {"model": "drill_string", "lumped": {"stiffness": 500.0, "bit_inertia": 400.0},
              "top_drive": {"mode": "soft_torque", "speed": "60 rpm", "inertia": 2000.0},
              "friction": {"law": "coulomb", "static_torque": 12e3, "dynamic_torque": 8e3}}
    with pytest.raises(ConfigError, match=r"^drill_pipe\.outer_diameter: needed for the pipe's characteristic"):
        ss.load_config(lumped)
    lumped["top_drive"]["impedance"] = 450.0
    cfg = ss.load_config(lumped)
    assert cfg.params.kp == 450.0 and cfg.params.ki == pytest.approx(2000.0 * 500.0 / 400.0)
    with pytest.raises(ConfigError, match="^method: must be one of"):
        ss.tune(cfg, "fast")


def test_cli_controller(tmp_path, capsys):
    from stickslip.cli import main

    png = tmp_path / "r.png"
    assert main(["controller", str(WELL), "--plot", str(png)]) == 0
    out = capsys.readouterr().out
    assert "impedance ζ       498.256 N·m·s/rad" in out and "tuning soft_torque" in out and "stable" in out
    assert png.stat().st_size > 10_000
    assert main(["controller", str(FULL), "--set", "top_drive.max_torque=1"]) == 2
    assert "top_drive.max_torque:" in capsys.readouterr().err


# ------------------------------------------------------------------ the multi-section string (issue 9)
WELL_MS = EXAMPLES / "aarsnes_shor_well_a.toml"


def small_well(elements=3, **changes):
    """The shipped multi-section Aarsnes–Shor well cut into a few elements (one compiled engine per
    element count and drive variant)."""
    import tomllib

    with open(WELL_MS, "rb") as fh:
        d = tomllib.load(fh)
    d["discretization"] = {"elements": elements}
    return ss.load_config(d).replace(changes) if changes else ss.load_config(d)


def top_section_impedance(cfg):
    od, id_ = cfg.get("section[0].outer_diameter"), cfg.get("section[0].inner_diameter")
    return math.pi / 32 * (od**4 - id_**4) * math.sqrt(cfg.get("section[0].shear_modulus") * cfg.get("section[0].density"))


def test_multi_section_soft_torque_minimum_of_R_is_the_strings_first_mode():
    """On the shipped well (101 elements): ζ of the top section, ω1 of the string (top held; its 200
    kg·m² bit inertia lowers the bare string's 0.226-Hz fundamental), the SoftTorque R minimum there."""
    cfg = ss.load_config(WELL_MS)
    f1 = float(ss.natural_frequencies(cfg, n=1, top="fixed")[0])
    bare = float(ss.natural_frequencies(cfg.replace({"bit.inertia": 0.0}), n=1, top="fixed")[0])
    assert bare == pytest.approx(0.226, abs=1e-3) and f1 < bare
    R0 = ss.reflection_coefficient(cfg, [f1])
    assert R0.attrs["impedance"] == pytest.approx(top_section_impedance(cfg), rel=1e-14)
    assert R0.attrs["first_modes"][0] == pytest.approx(f1, rel=1e-12)
    tuned = ss.tune(cfg, "soft_torque")
    assert tuned["top_drive.kp"] == pytest.approx(top_section_impedance(cfg), rel=1e-12)  # damping.top = 0
    assert tuned["top_drive.ki"] == pytest.approx(2900.0 * (2 * math.pi * f1) ** 2, rel=1e-12)
    soft = cfg.replace(tuned)
    res = minimize_scalar(lambda lf: float(ss.reflection_coefficient(soft, [math.exp(lf)])[0]),
                          bracket=(math.log(f1 / 2), math.log(f1 * 2)), tol=1e-10)
    assert math.exp(res.x) == pytest.approx(f1, rel=1e-4)
    assert float(ss.reflection_coefficient(soft, [f1])[0]) < 1e-9
    assert soft.params.kp == tuned["top_drive.kp"] and soft.params.drive.mode == "soft_torque"
    # the stiff PI reflects (R > 0.95 at f1), Z-Torque absorbs from f1/2 to 2 f1
    f = np.array([f1 / 2, f1, 2 * f1])
    assert np.all(ss.reflection_coefficient(cfg.replace(ss.tune(cfg, "stiff")), f).values > 0.95)
    assert np.all(ss.reflection_coefficient(cfg.replace(ss.tune(cfg, "z_torque")), f).values < 0.1)


def z_torque_matrix(p, w):
    """The N-element string + Z-Torque drive linearised about steady rotation at w, by hand:
    states (x_0 … x_{N−1}, ω_0 … ω_N, z_1, z_2). Wall contact slides at w ≫ ε (no slope)."""
    n = int(p.elements)
    k, c, J, d = (np.ravel(a) for a in (p.stiffness, p.structural_damping, p.node_inertia, p.mud_damping))
    g = p.drive.gains
    kp, ki, zeta, tf = g["kp"], g["ki"], g["impedance"], g["torque_filter_time"]
    f = p.friction
    dT = -f.wob * f.radius * (f.static_coefficient - f.dynamic_coefficient) * f.decay * math.exp(-f.decay * w)
    M = np.zeros((2 * n + 3, 2 * n + 3))
    X, W, Z1, Z2 = 0, n, 2 * n + 1, 2 * n + 2
    tau = np.zeros((n, 2 * n + 3))  # τ_e as rows over the states
    for e in range(n):
        tau[e, X + e] = k[e]
        tau[e, W + e] += c[e]
        tau[e, W + e + 1] -= c[e]
        M[X + e, W + e], M[X + e, W + e + 1] = 1.0, -1.0
    e_m = -np.eye(2 * n + 3)[W] - (tau[0] - np.eye(2 * n + 3)[Z2]) / zeta
    M[W] = (kp * e_m + ki * np.eye(2 * n + 3)[Z1] - (p.top_damping + d[0]) * np.eye(2 * n + 3)[W] - tau[0]) / J[0]
    for i in range(1, n + 1):
        M[W + i] = tau[i - 1] - d[i] * np.eye(2 * n + 3)[W + i]
        if i < n:
            M[W + i] -= tau[i]
        else:
            M[W + i, W + n] -= p.bit_damping + dT
        M[W + i] /= J[i]
    M[Z1] = e_m
    M[Z2] = (tau[0] - np.eye(2 * n + 3)[Z2]) / tf
    return M


@pytest.mark.parametrize("rpm", [40.0, 80.0])
def test_multi_section_z_torque_eigenvalues_match_the_hand_linearisation(rpm):
    cfg = small_well(**{"top_drive.speed": f"{rpm} rpm"})
    cfg = cfg.replace(ss.tune(cfg, "z_torque"))
    out = ss.linear_stability(cfg)
    w = rpm * math.pi / 30
    assert out["bit_speed"] == pytest.approx(w, rel=1e-14)
    ref = np.linalg.eigvals(z_torque_matrix(cfg.params, w))
    got = out["eigenvalues"]
    assert got.shape == ref.shape == (9,)
    key = lambda z: (round(z.real, 6), round(z.imag, 6))  # noqa: E731
    for a, b in zip(sorted(got, key=key), sorted(ref, key=key)):
        assert abs(a - b) <= 1e-6 * max(abs(b), 1.0)
    assert out["stable"] == (lead(ref) < 0)


def late_swing(ds, after):
    """Bit-speed swing (max − min) over its mean after ``after`` seconds, and the stuck samples there."""
    late = ds.time.values >= after
    w = ds.bit_speed.values[late]
    assert late.sum() > 100
    return np.ptp(w) / abs(w.mean()), int(ds.stuck.values[late].sum()), w.mean()


def test_multi_section_comparison_z_torque_against_the_stiff_pi():
    """Issue 10's comparison on the multi-section well (3 elements, 60 rpm, 60 kN, wall contact, from
    rest, 300 s): under the paper's stiff field PI the bit keeps sticking (swing > 100 % of the mean after
    the first 150 s); Z-Torque, after a long start-up (it winds the string up softly against the wall
    friction), holds the bit at 60 rpm with a swing below 5 % of its mean, never stuck."""
    base = small_well(**{"simulation.duration": 300.0})
    swing, stuck, _ = late_swing(ss.simulate(base), 150.0)  # kp 38 kN·m·s/rad, ki 100 kN·m/rad
    assert swing > 1.0 and stuck > 0
    z = ss.simulate(base.replace(ss.tune(base, "z_torque")))
    swing, stuck, mean = late_swing(z, 150.0)
    assert swing < 0.05 and stuck == 0
    assert mean == pytest.approx(2 * math.pi, rel=1e-3)  # 60 rpm


def test_cli_controller_on_the_multi_section_well(tmp_path, capsys):
    from stickslip.cli import main

    cfg = small_well()
    path = tmp_path / "well3.toml"
    path.write_text(cfg.to_toml())
    assert main(["controller", str(path)]) == 0
    out = capsys.readouterr().out
    f = ss.natural_frequencies(cfg, n=3, top="fixed")
    assert "impedance ζ       498.256 N·m·s/rad" in out and "tuning z_torque" in out
    assert "first modes       " + ", ".join(f"{x:.4g} Hz" for x in f) in out
    assert "60 rpm, stable" in out


def test_shipped_well_stiff_pi_stick_slips_with_severity_above_one():
    """Issue 10 on the shipped 101-element well (60 rpm, 60 kN, 300 s from rest): under the stiff PI
    (``tune(…, "stiff")``) the bit sticks every cycle; its stick-slip is irregular (wall contact), so
    the run is summarised over its last whole cycles, breakaway to breakaway: severity above 1."""
    base = ss.load_config(WELL_MS).replace({"simulation.duration": 300.0})
    ds = ss.simulate(base.replace(ss.tune(base, "stiff")))
    m = ss.metrics(ds)
    assert m["regime"] == "stick-slip" and m["severity"] > 1.0
    assert m["bit_speed_min"] == 0.0 and m["stick_fraction"] > 0.05
    win = ds.time.values >= ds.attrs["steady_start"]
    assert ds.attrs["steady_start"] < 300.0 - 3 * m["period"]  # several cycles, not one slip phase
    assert ds.bit_speed.values[win].max() <= m["bit_speed_max"] <= ds.bit_speed.values[win].max() * (1 + 1e-3)


@pytest.mark.parametrize("mode", ["pi", "z_torque"])
def test_multi_section_drive_limited_below_the_bits_break_off_stays_stuck(mode):
    """Saturation on the multi-section well (3 elements, wall contact, 10 rpm): a motor limit of 40 %
    of the bit's static torque never breaks the bit free; the run is "stuck" with the bit exactly at
    rest, never NaN. (The limit is set against the bit's static torque alone: the regularised wall
    contact creeps under any load, so torque held by the wall reaches the bit in time.) The same
    drive limited at 1.5 × the whole break-off torque (bit and wall) breaks free."""
    cfg = small_well(**{"top_drive.speed": "10 rpm", "simulation.duration": 120.0})
    cfg = cfg.replace(ss.tune(cfg, "stiff" if mode == "pi" else mode))
    p = cfg.params
    Ts = p.friction.static_torque
    ds = ss.simulate(cfg.replace({"top_drive.max_torque": 0.4 * Ts}))
    m = ss.metrics(ds)
    assert m["regime"] == "stuck" and ds.attrs["status"] in ("converged", "not converged")
    assert np.all(np.isfinite(ds.bit_speed.values)) and np.all(ds.bit_speed.values == 0.0)
    assert m["bit_speed_mean"] == 0.0 and m["bit_speed_max"] == 0.0
    assert np.nanmax(np.abs(ds.surface_torque.values)) <= 0.4 * Ts * (1 + 1e-6)
    wall = float(np.sum(p.wall_static))  # the wall's break-off torque, node by node
    assert wall > Ts
    # (Z-Torque winds the string up softly: at 10 rpm the bit first moves after 312 s, the stiff PI's
    # after 34 s)
    free = ss.simulate(cfg.replace({"top_drive.max_torque": 1.5 * (Ts + wall), "simulation.duration": 400.0}))
    assert np.any(free.bit_speed.values > 0.0)
