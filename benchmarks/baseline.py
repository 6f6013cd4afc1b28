"""The engine against a baseline git revision's, in one run: kernel time per point, interleaved.

    python benchmarks/baseline.py REV [--rounds 5]       (or: python benchmarks/engine.py --baseline REV)

The baseline's source (``git archive REV``) is unpacked once into the user cache directory
(``~/.cache/stickslip/baseline/REV``; its compiled engines are cached there too, so only the first
run compiles it). Two server processes, this tree's and the baseline's, each load their package and
prepare the same cases; then each case is timed in turn on both, the order alternating from round to
round (A B, B A, ...) so that a drift of the machine's load falls on both alike, and the best of the
rounds is kept. Kernel time only (``run_batch`` on the prepared points, one thread, CPU time of the
thread: a shared machine's waiting does not count). The step counts and the summaries (status, regime,
metrics, final state: the layout both revisions share) are compared exactly.

Cases: the Navarro-López 40 × 40 map at rtol 1e-6 and 1e-8, and the full-scale RPM × WOB map (46 × 31).

Not part of the test suite.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import subprocess
import sys
import tarfile
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
CASES = ("nl1e-06", "nl1e-08", "full")
LABEL = {"nl1e-06": "Navarro-López 40 x 40, rtol 1e-6", "nl1e-08": "Navarro-López 40 x 40, rtol 1e-8",
         "full": "full-scale RPM x WOB 46 x 31"}
SHARED = 11 + 4  # the summary entries both layouts share: the header (NRH) and, at least, 4 states


def serve(root: Path):
    """Load ``root``'s package, prepare the cases, then time requests ``CASE`` from stdin (one JSON line each)."""
    import time

    sys.path.insert(0, str(root / "src"))
    import numpy as np

    import stickslip
    from stickslip.sweep.runner import prepare

    nl = stickslip.load_config(root / "benchmarks" / "configs" / "navarro_lopez.toml")
    full = stickslip.load_config(root / "examples" / "full_scale.toml")
    nl_pts = [{"bit.wob": float(w), "top_drive.torque": float(t)}
              for w in np.linspace(45e3, 58e3, 40) for t in np.linspace(5e3, 7e3, 40)]
    full_pts = [{"top_drive.speed": r * math.pi / 30, "bit.wob": w * 1e3}
                for r in np.linspace(20, 200, 46) for w in np.linspace(40, 160, 31)]
    cases = {"nl1e-06": (nl.replace({"simulation.rtol": 1e-6}), nl_pts),
             "nl1e-08": (nl.replace({"simulation.rtol": 1e-8}), nl_pts), "full": (full, full_pts)}
    ready = {}
    for key, (cfg, pts) in cases.items():
        eng = cfg.spec.engine_for(cfg.params)
        Pm, Gm, Y0, M0, tw, tT, _ = prepare(cfg, pts)
        R = np.empty((len(pts), eng.NR))
        eng.run_batch(Pm[:2], tw, tT, Y0[:2], M0[:2], Gm[:2], R[:2])  # load (or compile) it
        ready[key] = (eng, Pm, Gm, Y0, M0, tw, tT, R)
    print("ready", flush=True)
    for line in sys.stdin:
        eng, Pm, Gm, Y0, M0, tw, tT, R = ready[line.strip()]
        t0 = time.thread_time()
        eng.run_batch(Pm, tw, tT, Y0, M0, Gm, R)
        dt = (time.thread_time() - t0) / len(Pm)
        print(json.dumps({"us": dt * 1e6, "R": R[:, :SHARED].tolist()}), flush=True)


def baseline_tree(rev: str) -> Path:
    """The baseline revision's files, unpacked once into the user cache directory."""
    sha = subprocess.run(["git", "-C", str(ROOT), "rev-parse", "--verify", f"{rev}^{{commit}}"], check=True,
                         capture_output=True, text=True).stdout.strip()
    cache = Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache")
    dest = cache / "stickslip" / "baseline" / sha[:12]
    if not (dest / "src" / "stickslip").is_dir():
        dest.parent.mkdir(parents=True, exist_ok=True)
        with tempfile.TemporaryDirectory(dir=dest.parent) as tmp:
            archive = Path(tmp) / "src.tar"
            subprocess.run(["git", "-C", str(ROOT), "archive", "-o", str(archive), sha, "src", "benchmarks/configs",
                            "examples"], check=True)
            with tarfile.open(archive) as tar:
                tar.extractall(Path(tmp) / "tree", filter="data")
            os.replace(Path(tmp) / "tree", dest)
    return dest


def _server(root: Path):
    env = dict(os.environ, PYTHONPATH=str(root / "src"), STICKSLIP_ANNOUNCE="0")
    env.pop("STICKSLIP_ENGINE_DIR", None)
    return subprocess.Popen([sys.executable, str(Path(__file__).resolve()), "--serve", str(root)],
                            stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True, env=env)


def compare(rev: str, rounds: int = 5, out=print):
    """Time every case on this tree and on ``rev``'s, interleaved; print the table. Returns the ratios."""
    trees = {"baseline": baseline_tree(rev), "this tree": ROOT}
    procs = {name: _server(root) for name, root in trees.items()}
    for name, p in procs.items():
        if p.stdout.readline().strip() != "ready":
            raise RuntimeError(f"the {name}'s benchmark server failed to start")
    best = {(n, c): math.inf for n in trees for c in CASES}
    summary = {}
    for r in range(rounds):
        order = list(trees) if r % 2 == 0 else list(trees)[::-1]
        for case in CASES:
            for name in order:
                p = procs[name]
                p.stdin.write(case + "\n")
                p.stdin.flush()
                got = json.loads(p.stdout.readline())
                best[(name, case)] = min(best[(name, case)], got["us"])
                summary[(name, case)] = got["R"]
    for p in procs.values():
        p.stdin.close()
        p.wait()
    import numpy as np

    out(f"Kernel time per point against the baseline {rev} (one thread, CPU time; best of {rounds} rounds, "
        f"interleaved; load average {os.getloadavg()[0]:.1f})")
    out(f"   {'case':36s} {'baseline':>9s} {'this tree':>10s} {'ratio':>6s}  summaries (status, regime, metrics, steps, state)")
    ratios = {}
    for case in CASES:
        b, a = best[("baseline", case)], best[("this tree", case)]
        same = np.array_equal(summary[("baseline", case)], summary[("this tree", case)], equal_nan=True)
        ratios[case] = a / b
        out(f"   {LABEL[case]:36s} {b:9.1f} {a:10.1f} {a / b:6.3f}  {'bit-identical' if same else 'DIFFER'}")
    return ratios


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("rev", nargs="?", help="the baseline git revision")
    ap.add_argument("--rounds", type=int, default=5, help="interleaved rounds, the best kept (default 5)")
    ap.add_argument("--serve", metavar="ROOT", help=argparse.SUPPRESS)
    args = ap.parse_args(argv)
    if args.serve:
        serve(Path(args.serve))
        return 0
    if not args.rev:
        ap.error("a baseline revision is required")
    compare(args.rev, args.rounds)
    return 0


if __name__ == "__main__":
    sys.exit(main())
