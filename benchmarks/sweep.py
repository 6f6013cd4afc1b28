"""Benchmark of the sweep engine: cost per point and accuracy, against what a user would write first.

    python benchmarks/sweep.py [--points N] [--scipy-points M]

Measured in the same run, on the full-scale example (examples/full_scale.toml: the paper's Table 1
drill string, Pavone friction, WOB 100 kN) at 60 rpm, a stick-slip point, over 300 s:

Timings: engine and numbalsoda best of 3 (2) repeats, the scipy loop the mean over its points.

* engine: ``stickslip.sweep.runner.run_points`` (compiled event-driven Dormand–Prince, exact stick/slip
  events, stops at the steady state; numba prange over both cores, warm cache), on N copies of the
  point and on an RPM × WOB grid;
* scipy loop: ``scipy.integrate.solve_ivp`` LSODA, rtol 1e-6, friction sign smoothed by
  ``tanh(Ω1/ε)`` (ε = 1e-3 rad/s, the paper's stick tolerance), 300 s sampled every 10 ms, metrics
  from the samples of the last 150 s (``stickslip.metrics.sampled_metrics``) — a Python loop over points;
* numbalsoda (if installed): the same smoothed model and metrics, compiled LSODA called in a numba
  prange loop;
* accuracy of each against the independent tight-tolerance reference of the test suite
  (tests/reference.py, sharing no code with the kernel): scipy DOP853, rtol 1e-12, terminal events at
  every stick/slip switch, maxima of Ω1 located as events.

Not part of the test suite.
"""

from __future__ import annotations

import argparse
import math
import os
import platform
import sys
import time
from pathlib import Path

import numpy as np
from scipy.integrate import solve_ivp

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "src"))
# The accuracy reference is the test suite's one verification reference, tests/reference.py (scipy
# DOP853 with events, independent of the kernel), imported from there rather than written again.
sys.path.insert(0, str(ROOT / "tests"))

from reference import last_cycle, reference_run

import stickslip
from stickslip.metrics import sampled_metrics
from stickslip.sweep.runner import run_points

CONFIG = ROOT / "examples" / "full_scale.toml"
RPM = math.pi / 30.0
T_END = 300.0
EPS = 1e-3  # rad/s: tanh smoothing width of the friction sign (the paper's Tol)
DT = 0.01  # s: output step of the smoothed runs


def model(cfg):
    """The speed-mode drill string's parameters (SI) from a config."""
    p = cfg.params
    f = p.friction
    return {"J1": p.bit_inertia, "k": p.stiffness, "C1": p.bit_damping, "Cs": p.string_damping, "W": p.surface_speed,
                "WR": f.wob * f.radius, "mus": f.static_coefficient, "muc": f.dynamic_coefficient, "gamma": f.decay}


# ------------------------------------------------------------------ what a user writes first
def scipy_point(m):
    """solve_ivp LSODA, rtol 1e-6, tanh-smoothed friction, 300 s; metrics from the samples."""
    J1, k, C1, Cs, W = m["J1"], m["k"], m["C1"], m["Cs"], m["W"]
    WR, mus, muc, g = m["WR"], m["mus"], m["muc"], m["gamma"]

    def rhs(t, y):
        x, w1 = y[0], y[1]
        tb = WR * (muc + (mus - muc) * math.exp(-g * abs(w1))) * math.tanh(w1 / EPS)
        return [W - w1, (k * x + Cs * (W - w1) - C1 * w1 - tb) / J1]

    t = np.arange(0.0, T_END + DT / 2, DT)
    sol = solve_ivp(rhs, (0.0, T_END), [0.0, 0.0], method="LSODA", rtol=1e-6, t_eval=t)
    w = sol.y[1]
    return sampled_metrics(t, w, np.abs(w) <= EPS)


def numbalsoda_runner(m):
    """A compiled LSODA loop (numba prange) over points, or None if numbalsoda is not installed."""
    try:
        import numba as nb
        from numbalsoda import lsoda, lsoda_sig
    except ImportError:
        return None

    @nb.cfunc(lsoda_sig)
    def rhs(t, u, du, p):
        # p: J1, k, C1, Cs, W, WR, mus, muc, gamma, eps
        x = u[0]
        w1 = u[1]
        tb = p[5] * (p[7] + (p[6] - p[7]) * math.exp(-p[8] * abs(w1))) * math.tanh(w1 / p[9])
        du[0] = p[4] - w1
        du[1] = (p[1] * x + p[3] * (p[4] - w1) - p[2] * w1 - tb) / p[0]

    fptr = rhs.address
    t = np.arange(0.0, T_END + DT / 2, DT)

    @nb.njit(parallel=True)
    def run(params, t):
        n = params.shape[0]
        W = np.empty((n, t.size))
        ok = np.empty(n, dtype=np.bool_)
        for i in nb.prange(n):
            u0 = np.zeros(2)
            usol, success = lsoda(fptr, u0, t, data=params[i].copy(), rtol=1e-6, atol=1e-6, mxstep=100000)
            W[i] = usol[:, 1]
            ok[i] = success
        return W, ok

    base = np.array([m["J1"], m["k"], m["C1"], m["Cs"], m["W"], m["WR"], m["mus"], m["muc"], m["gamma"], EPS])

    def go(n):
        W, ok = run(np.tile(base, (n, 1)), t)
        return t, W, ok

    return go


def _rel(a, b):
    return abs(a - b) / abs(b)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--points", type=int, default=2000, help="engine points to time (default 2000)")
    ap.add_argument("--scipy-points", type=int, default=5, help="scipy loop points to time (default 5)")
    args = ap.parse_args(argv)

    import numba

    cfg = stickslip.load_config(CONFIG).replace({"top_drive.speed": "60 rpm", "simulation.duration": T_END})
    m = model(cfg)
    print(f"stickslip {stickslip.__version__}, numba {numba.__version__} ({numba.get_num_threads()} threads), "
          f"{os.cpu_count()} cores, {platform.machine()}")
    print(f"point: {CONFIG.name}, 60 rpm, WOB 100 kN, {T_END:g} s from rest (stick-slip)\n")

    t0 = time.perf_counter()
    ref = last_cycle(reference_run(cfg, T_END))
    t_ref = time.perf_counter() - t0
    ref_peak, ref_period = ref["bit_speed_max"], ref["period"]

    # engine: warm (compile or load the cache), then time
    run_points(cfg, [{}] * 4)
    n = args.points
    t_engine = math.inf
    for _ in range(3):  # best of 3 (the machine may be shared)
        t0 = time.perf_counter()
        out = run_points(cfg, [{}] * n)
        t_engine = min(t_engine, (time.perf_counter() - t0) / n)
    assert (out["status"] == "converged").all() and (out["regime"] == "stick-slip").all()
    e_peak, e_period = float(out["bit_speed_max"][0]), float(out["period"][0])
    grid = [{"top_drive.speed": r * RPM, "bit.wob": w * 1e3} for r in np.linspace(20, 200, 37)
            for w in np.linspace(40, 200, 17)]
    t_grid = math.inf
    for _ in range(3):
        t0 = time.perf_counter()
        gout = run_points(cfg, grid)
        t_grid = min(t_grid, (time.perf_counter() - t0) / len(grid))
    from stickslip.sweep.bifurcation import bifurcation

    bifurcation(cfg, "top_drive.speed", "20rpm:200rpm:37", initial="both")
    t_both = math.inf
    for _ in range(3):
        t0 = time.perf_counter()
        bif = bifurcation(cfg, "top_drive.speed", "20rpm:200rpm:181", initial="both")
        t_both = min(t_both, (time.perf_counter() - t0) / bif.attrs["n_points"])

    # scipy loop
    res = []
    t0 = time.perf_counter()
    for _ in range(args.scipy_points):
        res.append(scipy_point(m))
    t_scipy = (time.perf_counter() - t0) / args.scipy_points
    s_peak, s_period = res[0]["bit_speed_max"], res[0]["period"]

    # numbalsoda
    go = numbalsoda_runner(m)
    nbl = None
    if go is not None:
        go(2)  # compile
        k = 4 * numba.get_num_threads()
        t_nbl = math.inf
        for _ in range(2):
            t0 = time.perf_counter()
            tt, W, ok = go(k)
            t_nbl = min(t_nbl, (time.perf_counter() - t0) / k)
        mm = sampled_metrics(tt, W[0], np.abs(W[0]) <= EPS)
        nbl = (t_nbl, mm["bit_speed_max"], mm["period"], bool(ok.all()))

    rows = [
        ("engine: event-driven DP5, 2 cores", t_engine, e_peak, e_period),
        ("scipy solve_ivp LSODA tanh loop", t_scipy, s_peak, s_period),
    ]
    if nbl is not None:
        rows.append(("numbalsoda LSODA tanh, prange", nbl[0], nbl[1], nbl[2]))
    print(f"{'method':38s} {'ms/point':>10s} {'vs engine':>10s} {'peak err':>9s} {'period err':>10s}")
    for name, t, pk, per in rows:
        print(f"{name:38s} {t * 1e3:10.4g} {t / t_engine:9.3g}x {_rel(pk, ref_peak):9.1e} {_rel(per, ref_period):10.1e}")
    print(f"{'reference: DOP853 rtol 1e-12, events':38s} {t_ref * 1e3:10.4g} {t_ref / t_engine:9.3g}x "
          f"{'(peak ' + format(ref_peak / RPM, '.6f') + ' rpm, period ' + format(ref_period, '.6f') + ' s)'}")
    if nbl is None:
        print("numbalsoda: not installed")
    elif not nbl[3]:
        print("numbalsoda: LSODA reported failure")
    print(f"\nscipy loop / engine, per point: {t_scipy / t_engine:,.0f}x faster "
          f"(target >= 1000x); engine accuracy: peak {_rel(e_peak, ref_peak):.1e}, period {_rel(e_period, ref_period):.1e}"
          " (target 1e-4)")
    print(f"engine on a sweep: {t_grid * 1e3:.3g} ms/point on a 37 x 17 RPM x WOB grid from rest "
          f"({(gout['status'] == 'converged').mean():.0%} converged); {t_both * 1e3:.3g} ms/point for a 181-RPM "
          "bifurcation up and down (continuation: one chain per core, with dataset assembly)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
