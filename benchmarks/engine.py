"""Benchmark of the model-generic engine on whole sweeps, against what a user would write first.

    python benchmarks/engine.py [--grid 40] [--scipy-points 6] [--quick]

Measured in one run (wall time on all cores, numba cache warm; the compile is timed separately):

1. The Navarro-López torque-driven 2-DOF (benchmarks/configs/navarro_lopez.toml), a 40 × 40 map over
   WOB 45–58 kN × surface torque 5–7 kN·m, 300 s at most from rest, through
   ``stickslip.sweep.runner.run_points`` with its cost split per point: preparation (validate and
   pack all points at once), kernel (compiled, parallel), summary (labelled arrays). Once at the
   default rtol 1e-8 and once at rtol 1e-6 (the issue's accuracy target is 1e-4).
2. The same points through a plain ``scipy.integrate.solve_ivp`` loop (LSODA, rtol 1e-6, friction
   sign smoothed by tanh(Ω1/1e-3), 300 s, metrics from the samples of the last 150 s), on a sample of
   the points; and, where it installs, numbalsoda (compiled LSODA) in a numba ``prange`` loop over all
   of them. Same model, same metrics code.
3. Accuracy of each on stick-slip points of the map against the suite's independent reference
   (tests/reference.py: DOP853 at rtol 1e-12 with events): peak bit speed and period.
4. The shipped full-scale example: its RPM × WOB map from rest (46 × 31) and its 181-RPM bifurcation
   up and down; one ``simulate`` of it (300 s, 30 001 samples).
5. A cold compile of the package (fresh numba cache, in a subprocess).
6. With ``--baseline REV`` (``make bench`` passes the engine's last baseline, ``BENCH_BASELINE``):
   the kernels of the two maps against that revision's, interleaved in the same run, and their
   summaries compared exactly (benchmarks/baseline.py).

Not part of the test suite.
"""

from __future__ import annotations

import argparse
import math
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
from scipy.integrate import solve_ivp

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "src"))
sys.path.insert(0, str(ROOT / "tests"))  # the suite's one verification reference

from reference import last_cycle, reference_run  # noqa: E402

import stickslip  # noqa: E402
from stickslip.metrics import sampled_metrics  # noqa: E402
from stickslip.sweep.runner import prepare, run_points, summarize  # noqa: E402
from stickslip.sweep.threads import n_threads, run_chunked  # noqa: E402

NL = ROOT / "benchmarks" / "configs" / "navarro_lopez.toml"
FULL = ROOT / "examples" / "full_scale.toml"
T_END = 300.0
RTOLS = (1e-8, 1e-6, 1e-5)  # the bound is 1e-4 relative error on peak and period
EPS = 1e-3
DT = 0.01


def nl_points(n):
    wob = np.linspace(45e3, 58e3, n)
    tq = np.linspace(5e3, 7e3, n)
    return [{"bit.wob": float(w), "top_drive.torque": float(t)} for w in wob for t in tq]


def timed(fn, repeat=3, times=None):
    """Best wall time of ``repeat`` calls and the last result; every time appended to ``times``."""
    best, out = math.inf, None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        dt = time.perf_counter() - t0
        best = min(best, dt)
        if times is not None:
            times.append(dt)
    return best, out


def split(cfg, pts, repeat=3, totals=None):
    """Wall time per point of preparation, kernel and summary (best of ``repeat``; every total per
    point appended to ``totals``)."""
    eng = cfg.spec.engine_for(cfg.params)
    best = None
    for _ in range(repeat):
        t0 = time.perf_counter()
        Pm, Gm, Y0, M0, tw, tT, errors = prepare(cfg, pts)
        t1 = time.perf_counter()
        R = np.empty((len(pts), eng.NR))
        run_chunked(eng.run_batch, ((Pm,), (Y0, M0, Gm)), R, shared=(tw, tT))
        t2 = time.perf_counter()
        out = summarize(R, errors, eng.NS)
        t3 = time.perf_counter()
        cur = np.array([t1 - t0, t2 - t1, t3 - t2]) / len(pts)
        best = cur if best is None or cur.sum() < best.sum() else best
        if totals is not None:
            totals.append(cur.sum())
    return best, out


def one_thread(cfg, pts):
    """Kernel wall time per point on one thread (the batch loop called directly), best of 3."""
    eng = cfg.spec.engine_for(cfg.params)
    Pm, Gm, Y0, M0, tw, tT, _ = prepare(cfg, pts)
    R = np.empty((len(pts), eng.NR))
    return timed(lambda: eng.run_batch(Pm, tw, tT, Y0, M0, Gm, R))[0] / len(pts)


# ------------------------------------------------------------------ the peers: smoothed torque-mode 2-DOF
def lumped(cfg):
    p = cfg.params
    f = p.friction
    return np.array([p.bit_inertia, p.top_inertia, p.stiffness, p.bit_damping, p.string_damping, p.top_damping,
                     p.surface_torque, f.wob * f.radius, f.static_coefficient, f.dynamic_coefficient, f.decay, EPS])


def scipy_point(q):
    J1, J2, k, C1, Cs, C2, T2, WR, mus, muc, g, eps = q

    def rhs(t, y):
        x, w1, w2 = y
        tb = WR * (muc + (mus - muc) * math.exp(-g * abs(w1))) * math.tanh(w1 / eps)
        ts = k * x + Cs * (w2 - w1)
        return [w2 - w1, (ts - C1 * w1 - tb) / J1, (T2 - C2 * w2 - ts) / J2]

    t = np.arange(0.0, T_END + DT / 2, DT)
    sol = solve_ivp(rhs, (0.0, T_END), [0.0, 0.0, 0.0], method="LSODA", rtol=1e-6, t_eval=t)
    return sampled_metrics(t, sol.y[1], np.abs(sol.y[1]) <= EPS)


def numbalsoda_runner():
    try:
        import numba as nb
        from numbalsoda import lsoda, lsoda_sig
    except ImportError:
        return None

    @nb.cfunc(lsoda_sig)
    def rhs(t, u, du, p):
        x, w1, w2 = u[0], u[1], u[2]
        tb = p[7] * (p[9] + (p[8] - p[9]) * math.exp(-p[10] * abs(w1))) * math.tanh(w1 / p[11])
        ts = p[2] * x + p[4] * (w2 - w1)
        du[0] = w2 - w1
        du[1] = (ts - p[3] * w1 - tb) / p[0]
        du[2] = (p[6] - p[5] * w2 - ts) / p[1]

    fptr = rhs.address

    @nb.njit(parallel=True)
    def run(params, t):
        n = params.shape[0]
        W = np.empty((n, t.size))
        ok = np.empty(n, dtype=np.bool_)
        for i in nb.prange(n):
            usol, success = lsoda(fptr, np.zeros(3), t, data=params[i].copy(), rtol=1e-6, atol=1e-6, mxstep=500000)
            W[i] = usol[:, 1]
            ok[i] = success
        return W, ok

    return run


def rel(a, b):
    return abs(a - b) / abs(b)


# ------------------------------------------------------------------ sections of the report
def navarro_lopez(n, scipy_points):
    base = stickslip.load_config(NL)
    pts = nl_points(n)
    rows = {}
    for rtol in RTOLS:
        cfg = base.replace({"simulation.rtol": rtol})
        run_points(cfg, pts[:4])  # warm
        cost, out = split(cfg, pts)
        rows[rtol] = (cost, out)
    out8 = rows[1e-8][1]
    ss = np.flatnonzero((out8["regime"] == "stick-slip") & (out8["status"] == "converged"))
    rng = np.random.default_rng(0)
    sample = rng.choice(ss, size=min(scipy_points, ss.size), replace=False)
    cfgs = [base.replace(pts[i]) for i in sample]
    refs = [last_cycle(reference_run(c, T_END)) for c in cfgs]
    err = {}
    for rtol, (cost, out) in rows.items():
        err[rtol] = (max(rel(out["bit_speed_max"][i], r["bit_speed_max"]) for i, r in zip(sample, refs)),
                     max(rel(out["period"][i], r["period"]) for i, r in zip(sample, refs)))
    t0 = time.perf_counter()
    sres = [scipy_point(lumped(c)) for c in cfgs]
    t_scipy = (time.perf_counter() - t0) / len(cfgs)
    s_err = (max(rel(m["bit_speed_max"], r["bit_speed_max"]) for m, r in zip(sres, refs)),
             max(rel(m["period"], r["period"]) for m, r in zip(sres, refs)))
    nbl = None
    run = numbalsoda_runner()
    if run is not None:
        t = np.arange(0.0, T_END + DT / 2, DT)
        Q = np.array([lumped(base.replace(p)) for p in pts])
        run(Q[:2], t)
        t_nbl, (W, ok) = timed(lambda: run(Q, t), repeat=2)
        ms = [sampled_metrics(t, W[i], np.abs(W[i]) <= EPS) for i in sample]
        nbl = (t_nbl / len(pts), max(rel(m["bit_speed_max"], r["bit_speed_max"]) for m, r in zip(ms, refs)),
               max(rel(m["period"], r["period"]) for m, r in zip(ms, refs)), bool(ok.all()))
    print(f"1. Navarro-López torque-driven 2-DOF, {n} x {n} map (WOB 45-58 kN x torque 5-7 kN*m), 300 s max from rest")
    regimes = {k: int(v) for k, v in zip(*np.unique(out8["regime"], return_counts=True))}
    print(f"   regimes at rtol 1e-8: {regimes}; converged {np.mean(out8['status'] == 'converged'):.1%}")
    print(f"   {'method':44s} {'us/point':>9s} {'prep':>6s} {'kernel':>7s} {'summary':>8s} {'scipy/x':>8s} "
          f"{'peak err':>9s} {'period err':>10s} {'regimes as 1e-8':>16s}")
    for rtol, (cost, out) in rows.items():
        tot = cost.sum()
        same = np.mean(out["regime"] == out8["regime"])
        print(f"   {'engine rtol ' + format(rtol, 'g') + ' (event-driven DP5, 2 cores)':44s} {tot * 1e6:9.1f} "
              f"{cost[0] * 1e6:6.1f} {cost[1] * 1e6:7.1f} {cost[2] * 1e6:8.1f} {t_scipy / tot:8.0f} "
              f"{err[rtol][0]:9.1e} {err[rtol][1]:10.1e} {same:16.2%}")
    print(f"   {'scipy solve_ivp LSODA tanh, Python loop':44s} {t_scipy * 1e6:9.0f} {'':6s} {'':7s} {'':8s} "
          f"{1:8.0f} {s_err[0]:9.1e} {s_err[1]:10.1e}")
    if nbl is None:
        print("   numbalsoda: not installed (needs gfortran)")
    else:
        print(f"   {'numbalsoda LSODA tanh, numba prange':44s} {nbl[0] * 1e6:9.0f} {'':6s} {'':7s} {'':8s} "
              f"{t_scipy / nbl[0]:8.0f} {nbl[1]:9.1e} {nbl[2]:10.1e}" + ("" if nbl[3] else "  (LSODA failures)"))
        for rtol, (cost, _) in rows.items():
            print(f"   engine rtol {rtol:g} is {nbl[0] / cost.sum():.0f}x numbalsoda")
    serial = one_thread(base.replace({"simulation.rtol": 1e-6}), pts)
    print(f"   kernel on one thread at rtol 1e-6: {serial * 1e6:.1f} us/point; on {n_threads()} threads "
          f"{serial / rows[1e-6][0][1]:.2f}x faster")
    print(f"   accuracy on {len(sample)} stick-slip points against DOP853 rtol 1e-12 with events\n")


def full_scale():
    cfg = stickslip.load_config(FULL)
    grid = [{"top_drive.speed": r * math.pi / 30, "bit.wob": w * 1e3} for r in np.linspace(20, 200, 46)
            for w in np.linspace(40, 160, 31)]
    run_points(cfg, grid[:4])
    map_t, bif_t = [], []
    cost, out = split(cfg, grid, repeat=7, totals=map_t)
    from stickslip.sweep.bifurcation import bifurcation

    bifurcation(cfg, "top_drive.speed", "20rpm:200rpm:19", initial="both", progress=False)
    t_both, bif = timed(lambda: bifurcation(cfg, "top_drive.speed", "20rpm:200rpm:181", initial="both",
                                            progress=False), repeat=7, times=bif_t)
    n_bif = bif.attrs["n_points"]
    stickslip.simulate(cfg)
    t_sim, ds = timed(lambda: stickslip.simulate(cfg), repeat=5)
    print("2. Shipped full-scale example (examples/full_scale.toml)")
    print(f"   RPM x WOB map 46 x 31 from rest: {cost.sum() * 1e6:.1f} us/point (prep {cost[0] * 1e6:.1f}, "
          f"kernel {cost[1] * 1e6:.1f}, summary {cost[2] * 1e6:.1f}); converged {np.mean(out['status'] == 'converged'):.1%}"
          f"; best of 7, median {np.median(map_t) * 1e6:.1f}, worst {max(map_t) * 1e6:.1f}")
    print(f"   bifurcation 20-200 rpm x 181, up and down: {t_both / n_bif * 1e6:.1f} us/point "
          f"(whole call: blocks, continuation chains, dataset); best of 7, median {np.median(bif_t) / n_bif * 1e6:.1f}, "
          f"worst {max(bif_t) / n_bif * 1e6:.1f}")
    print(f"   simulate, 300 s, {ds.time.size} samples: {t_sim * 1e3:.1f} ms ({ds.attrs['steady_regime']}, "
          f"period {ds.attrs['steady_period']:.4f} s)\n")


COLD = """
import time
t0 = time.perf_counter()
import stickslip as ss
from stickslip.sweep.runner import run_points
ss.simulate("{full}")
run_points("{full}", [{{}}, {{}}])
ss.bifurcation("{full}", "top_drive.speed", "40rpm:60rpm:3", initial="both", progress=False)
ss.simulate("{rig}")
run_points("{rig}", [{{}}])
print(time.perf_counter() - t0)
"""


def cold_compile():
    with tempfile.TemporaryDirectory() as tmp:
        env = dict(os.environ, NUMBA_CACHE_DIR=tmp, STICKSLIP_ENGINE_DIR=tmp)
        code = COLD.format(full=FULL, rig=ROOT / "examples" / "test_rig.toml")
        cold = float(subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True,
                                    check=True).stdout.split()[-1])
        warm = float(subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True,
                                    check=True).stdout.split()[-1])
    print(f"3. Compile: both built-in models, every entry point, from a cold numba cache: {cold:.1f} s; "
          f"the same from the warm cache: {warm:.1f} s")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--grid", type=int, default=40, help="Navarro-López map size per axis (default 40)")
    ap.add_argument("--scipy-points", type=int, default=6, help="points of the scipy loop (default 6)")
    ap.add_argument("--quick", action="store_true", help="skip the cold-compile measurement")
    ap.add_argument("--baseline", metavar="REV", help="also time the kernels against git revision REV's engine, "
                    "interleaved in this run (benchmarks/baseline.py)")
    args = ap.parse_args(argv)
    import numba

    print(f"stickslip {stickslip.__version__}, numba {numba.__version__} ({numba.get_num_threads()} threads), "
          f"{os.cpu_count()} cores; load average {os.getloadavg()[0]:.2f}\n")
    navarro_lopez(args.grid, args.scipy_points)
    full_scale()
    if not args.quick:
        cold_compile()
    if args.baseline:
        import baseline

        print()
        baseline.compare(args.baseline)
    return 0


if __name__ == "__main__":
    sys.exit(main())
