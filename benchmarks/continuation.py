"""Benchmark: the complete bifurcation diagram of the shipped drill string, 20–250 rpm, one run.

    python benchmarks/continuation.py [--plot PNG]

Prints the wall time (warm numba cache: a first warm-up call on a short range), the number of
branch points and every located special point.
"""

from __future__ import annotations

import argparse
import math
import time
from pathlib import Path

import stickslip as ss

ROOT = Path(__file__).resolve().parents[1]


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--plot", help="write the diagram to this image")
    args = ap.parse_args(argv)
    cfg = ss.load_config(ROOT / "examples" / "full_scale.toml")
    ss.continuation(cfg, "top_drive.speed", "40 rpm", "50 rpm")  # warm-up (compiled engine, caches)
    t0 = time.perf_counter()
    ds = ss.continuation(cfg, "top_drive.speed", "20 rpm", "250 rpm")
    dt = time.perf_counter() - t0
    print(f"continuation 20-250 rpm: {dt:.1f} s, {ds.sizes['point']} points, branches: {ds.attrs['branch_ends']}")
    for kind, v, b in zip(ds.special_kind.values, ds.special_value.values, ds.special_branch.values):
        print(f"  {kind:<16s} {v * 30 / math.pi:.6f} rpm  (branch {b})")
    if args.plot:
        import matplotlib

        matplotlib.use("Agg")
        ds.stickslip.plot(args.plot)
    return ds


if __name__ == "__main__":
    main()
