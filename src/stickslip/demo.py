"""``make demo``: the built-in example end to end.

Simulates the paper's Table 1 drill string (examples/full_scale.toml) and the laboratory rig
(examples/test_rig.toml), writes netCDF files and PNG figures to ``--out`` and prints a summary;
then reproduces the paper's Figures 5 and 6 (bifurcation diagrams and limit cycles) and an
RPM × WOB stick-slip map.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

from .cli.common import print_metrics


def main(argv=None) -> int:
    import matplotlib

    matplotlib.use("Agg")
    from . import load_config, metrics, simulate
    from .io import save_dataset
    from .plotting.runs import plot_run

    ap = argparse.ArgumentParser(prog="python -m stickslip.demo", description=__doc__)
    ap.add_argument("--out", default="out", help="output folder (default: out)")
    ap.add_argument("--quick", action="store_true", help="skip the paper figures")
    args = ap.parse_args(argv)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    here = Path(__file__).resolve().parent / "examples"
    written = []
    for name in ("full_scale", "test_rig"):
        t0 = time.perf_counter()
        cfg = load_config(here / f"{name}.toml")
        ds = simulate(cfg)
        dt = time.perf_counter() - t0
        print(f"\n== {name}: {cfg.model}, {ds.time.size} samples, {dt:.2f} s (incl. compilation on first use)")
        print_metrics(metrics(ds))
        written.append(save_dataset(ds, out / f"{name}.nc"))
        written += plot_run(ds, out / name)
    if not args.quick:
        try:
            from .demo_figures import paper_figures
        except ModuleNotFoundError:
            paper_figures = None
        if paper_figures is not None:
            t0 = time.perf_counter()
            written += paper_figures(out)
            print(f"\npaper figures: {time.perf_counter() - t0:.1f} s")
    print("\nwrote:")
    for p in written:
        print(f"  {p}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
