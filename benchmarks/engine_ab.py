"""Engines of several source trees against a baseline revision's, interleaved in one run: kernel time
per point of the full-scale RPM x WOB map (and the Navarro-López map at rtol 1e-6), and the same
points cut short at a given end time, which splits a point's cost into its fixed part (``t_end``
0: scales, set-up, summary) and its cost per step.

    python benchmarks/engine_ab.py [--baseline REV] NAME=ROOT[:ENGINE_DIR] ... [--tend 0 --tend 1]

Each tree runs in a server process (its ``src`` on the path; ``ENGINE_DIR``, if given, is its
``STICKSLIP_ENGINE_DIR``, e.g. a fresh directory where a variant was compiled); rounds alternate the
order (A B C, C B A, ...), the best of 5 rounds kept; one thread, CPU time of the thread, like
benchmarks/baseline.py (which also compares the summaries exactly; this script compares step counts).
``CASES=full`` in the environment loads only the full-scale map (one engine to compile per tree).

Not part of the test suite.
"""

import argparse
import json
import math
import os
import subprocess
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent


def serve(root):
    import time

    sys.path.insert(0, root + "/src")
    import numpy as np

    import stickslip
    from stickslip.sweep.runner import prepare

    full = stickslip.load_config(root + "/examples/full_scale.toml")
    nl = stickslip.load_config(root + "/benchmarks/configs/navarro_lopez.toml").replace({"simulation.rtol": 1e-6})
    fpts = [{"top_drive.speed": r * math.pi / 30, "bit.wob": w * 1e3} for r in np.linspace(20, 200, 46)
            for w in np.linspace(40, 160, 31)]
    npts = [{"bit.wob": float(w), "top_drive.torque": float(t)} for w in np.linspace(45e3, 58e3, 40)
            for t in np.linspace(5e3, 7e3, 40)]
    ready = {}
    for key, cfg, pts in (("full", full, fpts), ("nl", nl, npts)):
        if key not in os.environ.get("CASES", "full,nl").split(","):
            continue
        eng = cfg.spec.engine_for(cfg.params)
        Pm, Gm, Y0, M0, tw, tT, _ = prepare(cfg, pts)
        R = np.empty((len(pts), eng.NR))
        eng.run_batch(Pm[:2], tw, tT, Y0[:2], M0[:2], Gm[:2], R[:2])
        ready[key] = (eng, Pm, Gm, Y0, M0, tw, tT, R)
    print("ready", flush=True)
    for line in sys.stdin:
        q = json.loads(line)
        eng, Pm, Gm, Y0, M0, tw, tT, R = ready[q["case"]]
        G = Gm.copy()
        if q.get("tend") is not None:
            G[:, 4] = q["tend"]  # layout.G_TEND
        best = math.inf
        for _ in range(3):
            t0 = time.thread_time()
            eng.run_batch(Pm, tw, tT, Y0, M0, G, R)
            best = min(best, (time.thread_time() - t0) / len(Pm))
        print(json.dumps({"us": best * 1e6, "steps": float(R[:, 8].mean())}), flush=True)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("trees", nargs="+", metavar="NAME=ROOT[:ENGINE_DIR]")
    ap.add_argument("--baseline", default="d27a7dd", help="the baseline revision (default d27a7dd)")
    ap.add_argument("--tend", type=float, action="append", default=[], help="also time the points cut at this end time (s)")
    ap.add_argument("--serve", action="store_true", help=argparse.SUPPRESS)
    args = ap.parse_args(argv)
    if args.serve:
        serve(args.trees[0])
        return 0
    sys.path.insert(0, str(HERE))
    from baseline import baseline_tree

    trees = {"baseline": (str(baseline_tree(args.baseline)), None)}
    for a in args.trees:
        name, spec = a.split("=", 1)
        root, _, d = spec.partition(":")
        trees[name] = (root, d or None)
    cases = [c for c in ("full", "nl") if c in os.environ.get("CASES", "full,nl").split(",")]
    queries = [{"case": c} for c in cases] + [{"case": "full", "tend": t} for t in args.tend]
    procs = {}
    for name, (root, d) in trees.items():
        env = dict(os.environ, PYTHONPATH=root + "/src", STICKSLIP_ANNOUNCE="0")
        env.pop("STICKSLIP_ENGINE_DIR", None)
        if d:
            env["STICKSLIP_ENGINE_DIR"] = d
        procs[name] = subprocess.Popen([sys.executable, __file__, "--serve", root], stdin=subprocess.PIPE,
                                       stdout=subprocess.PIPE, text=True, env=env)
    for name, p in procs.items():
        if p.stdout.readline().strip() != "ready":
            raise RuntimeError(f"the server of {name} failed to start")
    best = {}
    for r in range(5):
        order = list(trees) if r % 2 == 0 else list(trees)[::-1]
        for qi, q in enumerate(queries):
            for name in order:
                procs[name].stdin.write(json.dumps(q) + "\n")
                procs[name].stdin.flush()
                got = json.loads(procs[name].stdout.readline())
                best[(name, qi)] = min(best.get((name, qi), (math.inf, 0.0)), (got["us"], got["steps"]))
    for p in procs.values():
        p.stdin.close()
        p.wait()
    print(f"kernel us/point (best of 5, one thread, CPU time; load average {os.getloadavg()[0]:.2f}); "
          f"ratio to the baseline {args.baseline}; mean steps per point")
    for qi, q in enumerate(queries):
        b = best[("baseline", qi)]
        label = q["case"] + (f", t_end {q['tend']:g} s" if "tend" in q else "")
        row = "  ".join(f"{n} {best[(n, qi)][0]:7.2f} ({best[(n, qi)][0] / b[0]:.3f}, {best[(n, qi)][1]:.1f} steps)"
                        for n in trees if n != "baseline")
        print(f"   {label:22s} baseline {b[0]:7.2f} ({b[1]:.1f} steps)  {row}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
