"""The RGD drag bit (issue 19): steady drilling against its closed forms, its linear stability (the
delay equation's characteristic roots) against runs on both sides, located bit bounce, invariance
to the output grid, convergence of the history's interpolation, and one-line refusals."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from conftest import EXAMPLES

import stickslip as ss
from stickslip.cli import main
from stickslip.models import rgd
from stickslip.models.delay_base import run_delay

RGD = EXAMPLES / "rgd.toml"
# the published bit, rock and operating point (Richard, Germay & Detournay 2007)
A, EPS, ZETA, SIGMA, L, GAMMA, MU, N = 0.108, 60e6, 0.6, 60e6, 0.011, 1.0, 0.6, 4
OMEGA0, V0 = 30 * math.pi / 30, 30 / 3600
DAMPED = {"string.axial_damping": "1e6 N*s/m", "string.torsional_damping": "500 N*m*s/rad"}


def _cfg(**changes):
    return ss.load_config(RGD).replace(changes)


def _peaks_rate(t, x, lo, hi):
    """Slope of log |x| through its local maxima with lo < |x| < hi (1/s)."""
    ax = np.abs(x)
    pk = [i for i in range(1, len(x) - 1) if ax[i] >= ax[i - 1] and ax[i] > ax[i + 1] and lo < ax[i] < hi]
    assert len(pk) > 10
    return np.polyfit(t[pk], np.log(ax[pk]), 1)[0]


def test_steady_drilling_closed_forms():
    """W = n a ζ ε d_n + a l σ and T = ½ n a² ε d_n + ½ γ μ a (a l σ), d_n = 2π V0/(n Ω0): in the record,
    and in the first sample of a run started in steady drilling, to 1e-9."""
    d_n = 2 * math.pi * V0 / (N * OMEGA0)
    W = N * A * ZETA * EPS * d_n + A * L * SIGMA
    T = 0.5 * N * A ** 2 * EPS * d_n + 0.5 * GAMMA * MU * A * (A * L * SIGMA)
    cfg = _cfg(**{"simulation.duration": "1 s"})
    s = rgd.steady_drilling(cfg.params)
    assert s["wob"] == pytest.approx(W, rel=1e-12) and s["torque"] == pytest.approx(T, rel=1e-12)
    ds = ss.simulate(cfg)
    assert abs(ds.wob.values[0] / W - 1) < 1e-9
    assert abs(ds.bit_torque.values[0] / T - 1) < 1e-9
    assert abs(ds.depth_of_cut.values[0] / (N * d_n) - 1) < 1e-9
    assert abs(ds.bit_speed.values[0] / OMEGA0 - 1) < 1e-12 and abs(ds.bit_axial_speed.values[0] / V0 - 1) < 1e-12
    # load mode at the steady load drills at V0
    load = ss.load_config({**{k: v for k, v in cfg.to_dict().items() if k != "hoist"}, "hoist": {"load": W}})
    assert rgd.steady_drilling(load.params)["rop"] == pytest.approx(V0, rel=1e-12)


def test_published_point_is_unstable_and_the_run_leaves_at_the_rightmost_root():
    """Undamped, steady drilling at the published point is unstable (an axial–torsional pair at
    2.25 ± 20.7i 1/s); the run started there departs from it at that rate and frequency."""
    cfg = _cfg(**{"simulation.duration": "9 s", "simulation.output_step": "0.002 s"})
    st = ss.linear_stability(cfg)
    assert set(st) >= {"stable", "eigenvalues", "bit_speed"} and not st["stable"]
    lam = st["eigenvalues"][0]
    ds = ss.simulate(cfg)
    t, dev = ds.time.values, ds.wob.values - ds.attrs["steady_drilling_wob"]
    rate = _peaks_rate(t, dev, 1e-3, 1e3)  # grown out of the rounding, not yet nonlinear
    assert abs(rate / lam.real - 1) < 0.03
    sel = (t > 4) & (t < 8.5)
    spec = np.abs(np.fft.rfft(dev[sel] * np.hanning(sel.sum())))
    freq = np.fft.rfftfreq(sel.sum(), 0.002)[np.argmax(spec)] * 2 * math.pi
    assert abs(freq / abs(lam.imag) - 1) < 0.05


def test_damped_point_is_stable_and_a_perturbation_decays_at_the_rightmost_root():
    """With string damping the same point is stable; started from the steady state of a 1e-4 lighter
    load, the run relaxes to the new one at the rightmost root's rate."""
    cfg = _cfg(**DAMPED, **{"simulation.duration": "25 s", "simulation.output_step": "0.005 s"})
    st = rgd.linear_stability(cfg, boundary=False)
    assert st["stable"]
    alpha = st["eigenvalues"][0].real
    eng = cfg.spec.dde()
    P = rgd.pack(cfg.params)[0][0]
    P[rgd.P_W0] *= 1 + 1e-4  # the force changes; the state and history are those of the old load
    t = np.arange(0, 25.0, 0.005)
    Y, O = np.full((t.size, eng.NS), np.nan), np.full((t.size, eng.NOUT), np.nan)
    M = np.zeros((t.size, 2), np.int64)
    ev = (np.zeros(100), np.zeros(100, np.int64), np.zeros((100, 2), np.int64))
    res = np.zeros(eng.NR)
    eng.run(P, np.array([1e-10, 25.0, 1e7, 2, 1.0]), t, Y, O, M, *ev, res)
    assert res[0] == 0 and res[3] == 1  # no switch: it stays in steady drilling
    q = dataclasses.replace(cfg.params, load=P[rgd.P_W0])
    dev = O[:, 0] - (P[rgd.P_W0] - q.axial_damping * rgd.steady_rop(q))
    rate = _peaks_rate(t, dev, 1e-6 * abs(dev).max(), 0.5 * abs(dev).max())
    assert abs(rate / alpha - 1) < 0.05


BOUNCE = {"top_drive.speed": "40 rpm", "hoist.rate": "120 m/h", "simulation.duration": "40 s"}


@pytest.fixture(scope="module")
def bounce():
    return ss.simulate(_cfg(**BOUNCE))


def test_bit_bounce_is_located_and_weightless(bounce):
    """Lift-off and touch-down are located events; while lifted the WOB and torque are exactly 0."""
    ds = bounce
    assert ds.attrs["steady_regime"] == "bit bounce" and ds.attrs["steady_bounce_fraction"] > 0
    assert ds.attrs["steady_stick_fraction"] > 0  # stick-slip and bounce in one run
    lifted = ds.lifted.values == 1
    assert lifted.sum() > 5
    assert np.all(ds.wob.values[lifted] == 0.0) and np.all(ds.bit_torque.values[lifted] == 0.0)
    assert np.all(ds.depth_of_cut.values[lifted] <= 0.0) and np.all(ds.wob.values[~lifted] > 0.0)
    kinds, times = ds.event_kind.values, ds.event_time.values
    off = times[kinds == "lift-off"]
    down = times[(kinds == "axial") & (np.roll(ds.event_axial_mode.values, 1) == rgd.A_LIFT)]
    assert off.size >= 3 and down.size >= 3
    # the depth of cut at the located instants, read on an output grid made of them: 0 at every
    # lift-off; at a touch-down 0, or the bit lands on the step a stuck blade left (d_n jumps up)
    cfg = _cfg(**BOUNCE)
    scale = ds.attrs["steady_drilling_depth_of_cut"]
    for at, kind in ((off, "lift-off"), (down, "touch-down")):
        Y, O, M, ev, _ = run_delay(cfg, at)
        np.testing.assert_array_equal(ev[0], times)  # the output grid changed nothing
        assert np.all(M[:, 1] != rgd.A_LIFT) if kind == "lift-off" else np.all(M[:, 1] == rgd.A_LIFT)
        if kind == "lift-off":
            assert np.max(np.abs(O[:, 2])) < 1e-8 * scale
        else:
            assert np.all(O[:, 2] < 1e-8 * scale) and np.sum(np.abs(O[:, 2]) < 1e-8 * scale) >= 1
            _, after, _, _, _ = run_delay(cfg, at + 1e-9)
            assert np.all(after[:, 2] > 0) and np.all(after[:, 0] > 0)


def test_halved_output_step_gives_the_same_events(bounce):
    """The output grid does not steer the integrator: the same events, to 1e-9 s."""
    half = ss.simulate(_cfg(**BOUNCE, **{"simulation.output_step": "0.005 s"}))
    assert half.time.size == 2 * bounce.time.size - 1
    np.testing.assert_array_equal(half.event_kind.values, bounce.event_kind.values)
    assert np.max(np.abs(half.event_time.values - bounce.event_time.values)) <= 1e-9
    np.testing.assert_allclose(half.wob.values[::2], bounce.wob.values, rtol=0, atol=1e-9 * 3e5)


def _perturbed_run(cfg, rtol, t):
    """The damped point started from the steady state of a 1e-3 lighter load (it relaxes to its own)."""
    eng = cfg.spec.dde()
    P = rgd.pack(cfg.params)[0][0]
    P[rgd.P_W0] *= 1 + 1e-3
    Y, O = np.full((t.size, eng.NS), np.nan), np.full((t.size, eng.NOUT), np.nan)
    M = np.zeros((t.size, 2), np.int64)
    ev = (np.zeros(100), np.zeros(100, np.int64), np.zeros((100, 2), np.int64))
    res = np.zeros(eng.NR)
    eng.run(P, np.array([rtol, t[-1], 1e7, 2, 1.0]), t, Y, O, M, *ev, res)
    assert res[0] == 0
    return O[:, 2]


def test_history_interpolation_error_against_tighter_runs():
    """The delayed state is read from the stored DP5 interpolants: the depth of cut
    d_n = U(t) − U(t − t_n) (both terms, and the lag, from the history) of a relaxing run, against an
    rtol 1e-12 run: its error shrinks with the tolerance, and is below 1e-7 of the depth at rtol 1e-8."""
    cfg = _cfg(**DAMPED)
    t = np.arange(0.0, 10.0, 0.01)
    ref = _perturbed_run(cfg, 1e-12, t)
    scale = cfg.params and rgd.steady_drilling(cfg.params)["depth_of_cut"]
    err = {r: np.max(np.abs(_perturbed_run(cfg, r, t) - ref)) / scale for r in (1e-6, 1e-8, 1e-10)}
    assert err[1e-8] < 1e-7
    assert err[1e-10] < err[1e-8] < err[1e-6]
    assert err[1e-6] / err[1e-10] > 100


@pytest.mark.parametrize("change, field", [
    ("rock.intrinsic_specific_energy=-60MPa", "rock.intrinsic_specific_energy"),
    ("bit.blades=0", "bit.blades"),
    ("hoist.load=140kN", "hoist.load"),  # the example gives hoist.rate already
])
def test_bad_input_is_refused_in_one_line(capsys, change, field):
    rc = main(["simulate", str(RGD), "--set", change])
    err = capsys.readouterr().err.strip()
    assert rc == 2 and len(err.splitlines()) == 1 and err.startswith(f"stickslip: error: {field}:")


def test_stability_boundary_is_where_the_rightmost_root_crosses():
    """On each side of the computed boundary load (damped string, load mode, 30 rpm) the verdict flips."""
    d = _cfg(**DAMPED).to_dict()
    d["hoist"] = {"mode": "load", "load": "140 kN"}
    cfg = ss.load_config(d)
    b = rgd.stability_boundary(cfg, [OMEGA0], bracket=(80e3, 400e3), n=16)
    w_c = b["hoist.load"][0]
    w_c = w_c[np.isfinite(w_c)]
    assert w_c.size >= 1
    for w in w_c:
        lo, hi = (rgd.linear_stability(cfg.replace({"hoist.load": w * f}), boundary=False) for f in (1 - 1e-3, 1 + 1e-3))
        assert lo["stable"] != hi["stable"]


@pytest.mark.parametrize("argv", [
    ["continuation", str(RGD), "--vary", "top_drive.speed", "--from", "20rpm", "--to", "60rpm"],
])
def test_analyses_that_need_a_carried_state_refuse_in_one_line(capsys, argv):
    """Shooting and continuation of periodic orbits do not carry the history: a one-line refusal.
    (Continuation sweeps do: tests/sweep/test_rgd_continuation.py.)"""
    rc = main(argv)
    err = capsys.readouterr().err.strip()
    assert rc == 2 and len(err.splitlines()) == 1 and ("model" in err or "initial" in err)
    with pytest.raises(ss.ConfigError, match="periodic_orbit does not apply to model 'rgd': the RGD model is a delay equation: its state is a history"):
        ss.periodic_orbit(RGD)
    with pytest.raises(ss.ConfigError, match="continuation does not apply to model 'rgd': the RGD model is a delay"):
        ss.continuation(RGD, "top_drive.speed", "20 rpm", "60 rpm")


def test_map_over_speed_and_hook_load(tmp_path):
    """stick_slip_map runs the delay model point by point: stick and bounce fractions, the same
    regime as a single run at that point, saved and plotted with the stability boundary."""
    d = _cfg(**{"simulation.duration": "40 s"}).to_dict()
    d["hoist"] = {"mode": "load", "load": "140 kN"}
    m = ss.stick_slip_map(d, x=("top_drive.speed", "40rpm:150rpm:2"), y=("hoist.load", "140kN:266kN:2"))
    assert {"stick_fraction", "bounce_fraction", "regime"} <= set(m.data_vars)
    one = ss.simulate(ss.load_config(d).replace({"top_drive.speed": "40 rpm", "hoist.load": "266 kN"}))
    cell = m.sel({"top_drive.speed": 40 * math.pi / 30, "hoist.load": 266e3}, method="nearest")
    assert str(cell.regime.values) == one.attrs["steady_regime"]
    assert float(cell.bounce_fraction) == pytest.approx(one.attrs["steady_bounce_fraction"], abs=1e-12)
    m.stickslip.save(tmp_path / "m.nc")
    from stickslip.plotting.bit_rock import plot_bit_rock_map  # (ds.stickslip.plot(): 64 speeds)

    fig = plot_bit_rock_map(m, speeds=3)
    assert len(fig.axes) >= 2 and any(ln.get_label().startswith("stability boundary") for ln in fig.axes[0].lines)
