"""Benchmark of the wave solver (``[dynamics] method = "characteristics"``, docs/waves.md).

* (times: the best of 3 in wall and in process cpu time — on a loaded shared host the cpu time is
  the solver's cost; the ratios use it)
* the shipped Aarsnes–Shor well (examples/aarsnes_shor_well_a.toml), torsional, 60 s from rest, at
  500 cells (and 100, 1000): wall time (warm numba cache, best of 3), real-time ratio, ns per cell
  per step;
* a 3 000 m string (2 800 m of 5-in drill pipe, 200 m of collars, the well's drive and contact
  coefficients over a 60° hold) at 10 m and 5 m cells, torsional, and axial + torsional (the block
  lowered at 30 m/h, the 2-D wall contact at every node; cells: torsional + axial);
* in the same run, the plain scipy ``solve_ivp`` loop (BDF, sparse Jacobian, rtol 1e-6) on the
  lumped 100-element well (benchmarks/multi_section.py's equations), its real-time ratio;
* ``--spread K``: the 500-cell well's perturbed runs (the top node starting at k nrad/s, k = 1 … K)
  against the run from rest, exact wall contact at every node: for how long each follows it (within
  5 % of the peak bit speed), the measure benchmarks/multi_section.py ``--spread`` gives the
  engine's regularised contact.

* ``--profile``: only the axial runs' split, ns per cell per step: both waves' update (no wall
  contact, one output), + the 2-D contact, + the outputs every 10 ms.

``python benchmarks/waves.py [--spread K] [--no-scipy] [--scipy-duration 10] [--profile]``
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "src"))
sys.path.insert(0, str(ROOT / "benchmarks"))

import stickslip as ss  # noqa: E402
from stickslip.models import multi_section as ms  # noqa: E402
from stickslip.models import waves_run as wr  # noqa: E402

WELL = ROOT / "examples" / "aarsnes_shor_well_a.toml"
DURATION = 60.0
OUT_DT = 0.01


def well(n=None, length=None):
    d = ss.load_config(WELL).to_dict()
    d["dynamics"] = {"method": "characteristics"}
    d["discretization"] = {"elements": n} if n else {"element_length": length}
    d["simulation"].update(duration=DURATION, output_step=OUT_DT)
    return ss.load_config(d)


def long_string(h, axial=False):
    """3 000 m: 2 800 m of 5-in drill pipe and 200 m of 6.75-in collars, 60° hold below 1 000 m
    (``axial``: and the axial wave, the block lowered at 30 m/h, the bit on its WOB)."""
    d = ss.load_config(WELL).to_dict()
    d["section"] = [dict(name="drill pipe", length="2800 m", outer_diameter="127 mm", inner_diameter="108.6 mm",
                         shear_modulus="80 GPa", density="7850 kg/m^3"),
                    dict(name="collars", length="200 m", outer_diameter="171.5 mm", inner_diameter="71.4 mm",
                         shear_modulus="80 GPa", density="7850 kg/m^3")]
    d["contact"]["survey"] = [["0 m", "0 deg"], ["1000 m", "0 deg"], ["1600 m", "60 deg"], ["3000 m", "60 deg"]]
    d["dynamics"] = {"method": "characteristics", **({"axial": True} if axial else {})}
    if axial:
        d["hoist"] = {"mode": "rate", "rate": "30 m/h"}
    d["discretization"] = {"element_length": f"{h} m"}
    d["simulation"].update(duration=DURATION, output_step=OUT_DT)
    return ss.load_config(d)


def timed_axial(cfg, repeats=3):
    """(best wall time (s), steps, torsional + axial cells) of an axial–torsional run from rest."""
    from stickslip.models import waves_axial_run as war

    p = cfg.params
    P, tw, tT = ms.pack(p, 1)
    P = np.ascontiguousarray(P[0])
    t = np.arange(0.0, DURATION + 1e-9, OUT_DT)
    best, cpu = np.inf, np.inf
    for _ in range(repeats):
        state = war.initial_axial(cfg, p, P, tw, tT)
        t0, c0 = time.perf_counter(), time.process_time()
        war.march_axial(p, P, tw, tT, state, t, DURATION)
        best, cpu = min(best, time.perf_counter() - t0), min(cpu, time.process_time() - c0)
    timed.cpu = cpu
    return best, int(np.ceil(DURATION / p.time_step * (1 - 1e-12))), int(p.elements) + int(p.axial.cells)


def profile_axial(name, cfg, repeats=3):
    """Where an axial–torsional run's cpu time goes, ns per cell per step: both waves' update with no
    wall contact and one output; with the 2-D contact, one output; with the outputs every OUT_DT.
    The sliding nodes: the share of (contact node, output) pairs with the node turning."""
    import dataclasses

    from stickslip.models import waves_axial_run as war

    p = cfg.params
    P, tw, tT = ms.pack(p, 1)
    P = np.ascontiguousarray(P[0])
    steps = int(np.ceil(DURATION / p.time_step * (1 - 1e-12)))
    cells = int(p.elements) + int(p.axial.cells) + 1
    free = dataclasses.replace(p, axial=dataclasses.replace(p.axial, force_static=0 * p.axial.force_static,
                                                             force_dynamic=0 * p.axial.force_dynamic))
    t_all, t_end = np.arange(0.0, DURATION + 1e-9, OUT_DT), np.array([DURATION])
    ns = []
    for q, t in ((free, t_end), (p, t_end), (p, t_all)):
        cpu = np.inf
        for _ in range(repeats):
            state = war.initial_axial(cfg, q, P, tw, tT)
            c0 = time.process_time()
            out, _ = war.march_axial(q, P, tw, tT, state, t, DURATION)
            cpu = min(cpu, time.process_time() - c0)
        ns.append(cpu / (steps * cells) * 1e9)
    fk = np.asarray(p.axial.force_dynamic)
    node = np.flatnonzero(fk > 0)
    sliding = float(np.mean(out[:, 0, node] != 0.0))
    print(f"{name:44s} update {ns[0]:5.1f}  + contact {ns[1] - ns[0]:5.1f} ({node.size} contact nodes, "
          f"{sliding:.0%} turning: {(ns[1] - ns[0]) * cells / max(sliding * node.size, 1):5.1f} ns per turning "
          f"node)  + outputs {ns[2] - ns[1]:5.1f}  = {ns[2]:5.1f} ns/cell/step (cpu)", flush=True)


def timed(cfg, repeats=3, top_speed=0.0):
    """(best wall time (s), steps, cells, bit speed) of a run from rest (top node at top_speed)."""
    p = cfg.params
    P, tw, tT = ms.pack(p, 1)
    P = np.ascontiguousarray(P[0])
    t = np.arange(0.0, DURATION + 1e-9, OUT_DT)
    best, cpu = np.inf, np.inf
    for _ in range(repeats):
        state = wr.initial_state(cfg, p, P, tw, tT)
        state[2][0] += top_speed
        state[5][0] += top_speed
        t0, c0 = time.perf_counter(), time.process_time()
        W, *_ = wr.march(p, P, tw, tT, state, t, DURATION)
        best, cpu = min(best, time.perf_counter() - t0), min(cpu, time.process_time() - c0)
    steps = int(np.ceil(DURATION / p.time_step * (1 - 1e-12)))
    timed.cpu = cpu
    return best, steps, int(p.elements), W[:, -1]


def row(name, cfg):
    if cfg.params.axial is not None:
        dt, steps, cells = timed_axial(cfg)
    else:
        dt, steps, cells, _ = timed(cfg)
    cpu = timed.cpu
    ns = cpu / (steps * (cells + 1)) * 1e9
    print(f"{name:44s} {cells:5d} cells  Δt {cfg.params.time_step * 1e3:6.3f} ms  wall {dt * 1e3:7.1f} ms "
          f"({DURATION / dt:5.0f}x real time)  cpu {cpu * 1e3:7.1f} ms ({DURATION / cpu:5.0f}x)  "
          f"{ns:5.2f} ns/cell/step (cpu)", flush=True)
    return DURATION / cpu


def scipy_ratio(duration):
    """Real-time ratio of the plain scipy solve_ivp loop (BDF, rtol 1e-6) on the lumped 100-element well."""
    import multi_section as bm

    bm.DURATION = duration
    cfg = bm.config(100, rtol=1e-6)
    c0 = time.process_time()
    dt, w, nfev = bm.scipy_run(cfg, rtol=1e-6)
    cpu = time.process_time() - c0
    print(f"{'scipy solve_ivp BDF, lumped 100 elements':44s} {duration:g} s simulated: wall {dt:.1f} s, cpu {cpu:.1f} s: "
          f"{duration / cpu:.2f}x real time (cpu; {nfev} rhs calls)", flush=True)
    return duration / cpu


def spread(members):
    cfg = well(500)
    t = np.arange(0.0, DURATION + 1e-9, OUT_DT)
    ref = timed(cfg, repeats=1)[3]
    peak = np.max(np.abs(ref))
    for k in range(1, members + 1):
        w = timed(cfg, repeats=1, top_speed=k * 1e-9)[3]
        off = np.flatnonzero(np.abs(w - ref) > 0.05 * peak)
        follows = t[off[0]] if off.size else DURATION
        print(f"  perturbed {k} nrad/s: follows the run from rest to {follows:.1f} s "
              f"(largest difference {np.max(np.abs(w - ref)) / peak:.2e} of the peak)", flush=True)
    fine = timed(well(1000), repeats=1)[3]
    off = np.flatnonzero(np.abs(fine - ref) > 0.05 * peak)
    print(f"  1000 cells against 500: follows to {t[off[0]] if off.size else DURATION:.1f} s "
          f"(largest difference {np.max(np.abs(fine - ref)) / peak:.2e} of the peak)")


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("--spread", type=int, default=0, metavar="K")
    ap.add_argument("--no-scipy", action="store_true")
    ap.add_argument("--scipy-duration", type=float, default=10.0)
    ap.add_argument("--profile", action="store_true", help="only the axial runs' split: update, contact, outputs")
    args = ap.parse_args(argv)
    print(f"load {os.getloadavg()[0]:.2f}; {DURATION:g} s from rest, outputs every {OUT_DT * 1e3:g} ms")
    if args.profile:
        timed_axial(long_string(10, axial=True), repeats=1)  # compile (or load the cache)
        for h in (10, 5):
            profile_axial(f"3000 m string, axial + torsional, {h} m", long_string(h, axial=True))
        return
    timed(well(100), repeats=1)  # compile (or load the cache)
    r = {}
    for n in (100, 500, 1000):
        r[f"well {n}"] = row(f"Aarsnes–Shor well, torsional, {n} cells", well(n))
    for h in (10, 5):
        r[f"3000 m {h}"] = row(f"3000 m string, torsional, {h} m cells", long_string(h))
    timed_axial(long_string(10, axial=True), repeats=1)  # compile (or load the cache)
    for h in (10, 5):
        r[f"3000 m {h} axial"] = row(f"3000 m string, axial + torsional, {h} m", long_string(h, axial=True))
    if not args.no_scipy:
        s = scipy_ratio(args.scipy_duration)
        for k, v in r.items():
            print(f"  {k}: {v / s:.0f}x the scipy loop (cpu time)")
    if args.spread:
        spread(args.spread)


if __name__ == "__main__":
    main()
