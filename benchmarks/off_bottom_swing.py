"""The Aarsnes–Shor well off bottom at 60 rpm: the bit speed's swing under each friction law.

    python benchmarks/off_bottom_swing.py [--plot docs/figures/off_bottom_swing.png]

The shipped well (examples/aarsnes_shor_well_a.toml), WOB 0, field PI, 120 s from rest; the swing
(max − min of the bit speed) over 60–120 s. See docs/waves.md, "Off bottom: the > 100 rpm swing".
"""

from __future__ import annotations

import argparse
import time

import numpy as np

RPM = np.pi / 30
CASES = {
    "exact law (wave solver), 0.885/0.425": ("characteristics", 0.885, {}),
    "exact law, no mud damping": ("characteristics", 0.885, {"damping.mud_damping_factor": 0.0}),
    "exact law, the code's damping (pipe 0.030, collars 0.111 N·m·s/rad/m)": (
        "characteristics", 0.885, {"section[0].mud_damping_factor": 0.0298, "section[1].mud_damping_factor": 0.111}),
    "static band to 0.5-1 rad/s (lumped, eps 0.5), 0.885/0.425": ("lumped", 0.885, {"contact.regularization_speed": 0.5}),
    "static band to 0.5-1 rad/s, mu_s = mu_k = 0.425": ("lumped", 0.425, {"contact.regularization_speed": 0.5}),
}


def run(method, mus, change):
    import stickslip as ss

    cfg = ss.load_config("aarsnes_shor_well_a.toml").replace(
        {"dynamics.method": method, "bit.wob": 0.0, "top_drive.mode": "pi", "contact.static_friction_coefficient": mus,
         "simulation.duration": 120.0, "simulation.output_step": 0.01, **change})
    return ss.simulate(cfg)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--plot", default=None)
    args = ap.parse_args(argv)
    runs = {}
    for name, (method, mus, change) in CASES.items():
        t0 = time.perf_counter()
        ds = run(method, mus, change)
        w = ds.bit_speed.sel(time=slice(60.0, 120.0)).values / RPM
        runs[name] = (ds, w.max() - w.min())
        print(f"{name:75s} swing {w.max() - w.min():7.2f} rpm ({w.min():6.1f} .. {w.max():6.1f}), mean {w.mean():5.1f}"
              f"  [{time.perf_counter() - t0:.1f} s]", flush=True)
    if args.plot:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        fig, ax = plt.subplots(len(runs), 1, figsize=(10, 1.9 * len(runs)), sharex=True, sharey=True)
        for a, (name, (ds, sw)) in zip(ax, runs.items()):
            a.plot(ds.time.values, ds.bit_speed.values / RPM, lw=0.8)
            a.axvspan(60, 120, color="0.92", zorder=0)
            a.set_title(f"{name}: swing over 60-120 s {sw:.1f} rpm", fontsize=9)
            a.set_ylabel("bit rpm")
        ax[-1].set_xlabel("time (s)")
        fig.tight_layout()
        fig.savefig(args.plot, dpi=100)
        print("wrote", args.plot)


if __name__ == "__main__":
    main()
