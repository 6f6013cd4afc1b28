"""Benchmark of the multi-section model: the Aarsnes–Shor well (examples/aarsnes_shor_well_a.toml),
60 s from rest in stick-slip, at 20, 100 and 500 elements, against scipy's BDF on the same model.

* the engine: ms per run (warm numba cache, best of 3) and ns per state per step;
* scipy ``solve_ivp`` BDF with the sparse Jacobian pattern and tanh-smoothed bit friction (the
  wall contact is the same regularised law), on the same equations in numpy;
* accuracy of both: the RMS error of the bit speed over the run against the engine at rtol 1e-10,
  relative to the peak bit speed;
* a 20 × 20 RPM × WOB map of the 100-element well (both cores).

``python benchmarks/multi_section.py [--quick]`` (``--quick``: 20 and 100 elements only).
"""

from __future__ import annotations

import argparse
import math
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "src"))

import stickslip as ss  # noqa: E402
from stickslip._kernel import layout as L  # noqa: E402
from stickslip.models import multi_section as M  # noqa: E402
from stickslip.system import pack, run_settings  # noqa: E402

WELL = ROOT / "examples" / "aarsnes_shor_well_a.toml"
OUT_DT = 0.05
DURATION = 60.0


def config(n, rtol=1e-6):
    d = ss.load_config(WELL).to_dict()
    d["discretization"] = {"elements": n}
    d["simulation"].update(duration=DURATION, rtol=rtol)
    return ss.load_config(d)


def engine_run(cfg, repeats=3):
    p = cfg.params
    eng = cfg.spec.engine_for(p)
    _, G = run_settings(cfg, stop=False)
    G[L.G_TEND] = DURATION
    t = np.arange(0.0, DURATION + 1e-9, OUT_DT)
    P, tw, tT = pack(p)
    best = np.inf
    for _ in range(repeats):
        Y = np.full((t.size, eng.NS), np.nan)
        O = np.full((t.size, eng.NOUT), np.nan)
        md = np.full(t.size, np.nan)
        res = np.empty(eng.NR)
        t0 = time.perf_counter()
        eng.integrate(P, tw, tT, np.zeros(eng.NS), 0, G, t, Y, O, md, res)
        best = min(best, time.perf_counter() - t0)
    return best, int(res[L.R_NSTEPS]), eng.NS, Y[:, 2 * p.elements + 1]


def scipy_rhs(cfg, delta):
    """The same equations in numpy, the bit friction smoothed as T_dyn(|ω|)·tanh(ω/δ)."""
    p = cfg.params
    P, tw, tT = pack(p)
    n = p.elements
    oj, ok, oc, od, os_, odyn, _ = M.offsets(n)
    J, k, c, d = P[oj:oj + n + 1], P[ok:ok + n], P[oc:oc + n], P[od:od + n + 1]
    ts, tdyn, eps = P[os_:os_ + n + 1], P[odyn:odyn + n + 1], P[M.EPS]
    fr = p.friction
    kp, ki, W, Ct = float(p.kp), float(p.ki), float(p.surface_speed), float(p.top_damping)

    def wall(w):
        v = np.abs(w)
        m = np.where(v < eps, ts * v / eps, np.where(v < 2 * eps, ts + (tdyn - ts) * (v - eps) / eps, tdyn))
        return np.sign(w) * m

    def f(t, y):
        x, w, e = y[1:n + 1], y[n + 1:2 * n + 2], y[2 * n + 2]
        te = k * x + c * (w[:-1] - w[1:])
        net = -d * w - wall(w)
        net[:-1] -= te
        net[1:] += te
        net[0] += kp * (W - w[0]) + ki * e - Ct * w[0]
        wb = w[-1]
        net[-1] -= P[M.C_BIT] * wb + fr.torque(abs(wb)) * np.tanh(wb / delta)
        out = np.empty_like(y)
        out[0] = wb
        out[1:n + 1] = w[:-1] - w[1:]
        out[n + 1:2 * n + 2] = net / J
        out[2 * n + 2] = W - w[0]
        return out

    return f


def sparsity(n):
    from scipy.sparse import lil_matrix

    S = lil_matrix((2 * n + 3, 2 * n + 3), dtype=int)
    w0 = n + 1
    S[0, w0 + n] = 1
    for e in range(n):
        S[1 + e, w0 + e] = S[1 + e, w0 + e + 1] = 1
    for i in range(n + 1):
        for j in (i - 1, i, i + 1):
            if 0 <= j <= n:
                S[w0 + i, w0 + j] = 1
        if i > 0:
            S[w0 + i, i] = 1
        if i < n:
            S[w0 + i, 1 + i] = 1
    S[w0, 2 * n + 2] = S[2 * n + 2, w0] = 1
    return S.tocsr()


def scipy_run(cfg, rtol=1e-6, delta=1e-3):
    from scipy.integrate import solve_ivp

    n = cfg.params.elements
    t = np.arange(0.0, DURATION + 1e-9, OUT_DT)
    y0 = np.zeros(2 * n + 3)
    t0 = time.perf_counter()
    sol = solve_ivp(scipy_rhs(cfg, delta), (0, DURATION), y0, method="BDF", t_eval=t, rtol=rtol,
                    atol=rtol * 1e-2, jac_sparsity=sparsity(n))
    dt = time.perf_counter() - t0
    return dt, sol.y[2 * n + 1] if sol.success else np.full(t.size, np.nan), sol.nfev


def rms(a, ref):
    return float(np.sqrt(np.nanmean((a - ref) ** 2)) / np.nanmax(np.abs(ref)))


def table(counts, with_scipy=True):
    print("| elements | states | engine ms/run | steps | ns/state/step | engine error | scipy BDF ms/run | scipy error | speed-up |")
    print("|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
    for n in counts:
        ref = engine_run(config(n, rtol=1e-10), repeats=1)[3]
        dt, steps, ns, w = engine_run(config(n))
        err = rms(w, ref)
        row = f"| {n} | {ns} | {dt * 1e3:.1f} | {steps} | {dt / (steps * ns) * 1e9:.1f} | {err:.1e} |"
        if with_scipy:
            ds, ws, _ = scipy_run(config(n), rtol=1e-6)
            row += f" {ds * 1e3:.0f} | {rms(ws, ref):.1e} | {ds / dt:.0f}× |"
        else:
            row += " — | — | — |"
        print(row, flush=True)


def map_timing():
    cfg = config(100).replace({"simulation.duration": 120.0})
    t0 = time.perf_counter()
    m = ss.stick_slip_map(cfg, x=("top_drive.speed", "30rpm:180rpm:20"), y=("bit.wob", "20kN:120kN:20"))
    dt = time.perf_counter() - t0
    regimes = {str(r): int((m.regime.values == r).sum()) for r in np.unique(m.regime.values)}
    print(f"20 x 20 RPM x WOB map, 100 elements: {dt:.1f} s (regimes {regimes})")
    return m


if __name__ == "__main__":
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--no-scipy", action="store_true")
    ap.add_argument("--no-map", action="store_true")
    a = ap.parse_args()
    table((20, 100) if a.quick else (20, 100, 500), with_scipy=not a.no_scipy)
    if not a.no_map:
        map_timing()
