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
    ap.add_argument("--map", help="also write the RPM x WOB map with the window's exact ends per WOB row")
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
    if args.map:
        window_map(cfg, args.map)
    return ds


def window_map(cfg, path, wobs="60kN:160kN:6"):
    """The brute-force RPM x WOB map (both sweep directions) with the Hopf and stick-slip-end
    curves from one continuation per WOB row."""
    import matplotlib

    matplotlib.use("Agg")
    from stickslip.io import save_figure
    from stickslip.orbits.window import bistable_window
    from stickslip.plotting.orbits import overlay_window
    from stickslip.plotting.sweeps import plot_map

    t0 = time.perf_counter()
    win = bistable_window(cfg, "top_drive.speed", "20 rpm", "250 rpm", ("bit.wob", wobs))
    print(f"window edges at {win.sizes['bit.wob']} WOB rows: {time.perf_counter() - t0:.1f} s")
    for w, a, b, g in zip(win["bit.wob"].values, win.hopf.values, win.stick_slip_end.values,
                          win.slip_orbit_grazing.values):
        print(f"  WOB {w / 1e3:5.0f} kN: Hopf {a * 30 / math.pi:.6f} rpm, stick-slip ends {b * 30 / math.pi:.6f} rpm, "
              f"slip orbit grazes {g * 30 / math.pi:.6f} rpm")
    from stickslip.orbits.curves import window_curves
    from stickslip.plotting.orbits import overlay_curves

    t0 = time.perf_counter()
    lo, hi = wobs.split(":")[:2]
    curves = window_curves(cfg, "top_drive.speed", "20 rpm", "250 rpm", ("bit.wob", lo, hi))
    print(f"two-parameter continuation {lo}-{hi}: {time.perf_counter() - t0:.1f} s, "
          + ", ".join(f"{k} {int((curves.curve.values == k).sum())} points" for k in ("hopf", "grazing")))
    m = ss.stick_slip_map(cfg, x=("top_drive.speed", "20rpm:250rpm:47"), y=("bit.wob", "55kN:165kN:12"),
                          initial="both", progress=False)
    fig = plot_map(m, legend=False, title="RPM x WOB: brute force (up sweep colours, bistable hatched) and exact ends")
    ax = fig.axes[0]
    overlay_curves(ax, curves)
    overlay_window(ax, win)
    ax.legend(fontsize=8, loc="upper left", framealpha=0.9)
    save_figure(fig, path)


if __name__ == "__main__":
    main()
