"""The real rig run with the brake's normal force as the window mean or as the measured series.

Fits examples/rig_fitted_table.toml on 37–41 s by output error (the docs/experiments.md command)
once with each ``normal_force``, validates each fit on 37–41 s and 44–48 s the way it was fitted,
prints the table of docs/experiments.md and draws docs/figures/rig_normal_force.png:

    python benchmarks/normal_force.py [--plot docs/figures/rig_normal_force.png]
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np

import stickslip as ss
from stickslip.experiment.oefit import identify_output
from stickslip.experiment.validate import validate

ROOT = Path(__file__).resolve().parent.parent
DATA = ROOT.parent / "shared" / "data" / "175_completo.mat"
FIT = ["string.stiffness", "rotor.inertia", "motor.inertia", "motor.voltage", "friction.static_torque",
       "friction.torques"]
WINDOWS = ((37.0, 41.0), (44.0, 48.0))
RPM = 30 / np.pi


def fit(ds, mode):
    t0, c0 = time.perf_counter(), time.process_time()
    r = identify_output(ds, ROOT / "examples" / "rig_fitted_table.toml", FIT, windows=WINDOWS[0],
                        signals="bit_speed,bit_torque", features=("period", "bit_speed_max", "stick_fraction"),
                        feature_weight=20, settle=20.0, normal_force=mode)
    print(f"{mode}: fit {time.perf_counter() - t0:.1f} s wall, {time.process_time() - c0:.1f} s CPU, "
          f"chi2/dof {r.chi2_reduced:.3g}")
    return r.config


def rows(cfg, ds, mode):
    out = []
    for w in WINDOWS:
        try:
            out.append(validate(cfg, ds, w, signals="bit_speed,bit_torque", settle=20.0, normal_force=mode))
        except ss.errors.StickSlipError as exc:
            print(f"{mode} {w}: {exc}")
            out.append(None)
    return out


def table(results):
    print("| | measured | mean force | error | measured series | error |")
    print("|---|---|---|---|---|---|")
    for i, w in enumerate(WINDOWS):
        a, b = results["mean"][i], results["series"][i]
        ref = a or b
        for k, unit in (("period", "s"), ("bit_speed_max", "rpm"), ("stick_fraction", "%"), ("bit_speed_mean", "rpm")):
            m = ref.measured[k]
            cells = []
            for v in (a, b):
                if v is None:
                    cells += ["no stick-slip", "–"]
                    continue
                p, e = v.predicted[k], v.errors[k]
                if k == "stick_fraction":
                    cells += [f"{100 * p:.1f} %", f"{100 * e:+.1f} pt"]
                elif k == "period":
                    cells += [f"{p:.4f} s", f"{100 * e:+.1f} %"]
                else:
                    cells += [f"{p * RPM:.1f} rpm", f"{100 * e:+.1f} %"]
            mm = f"{100 * m:.1f} %" if k == "stick_fraction" else f"{m:.4f} s" if k == "period" else f"{m * RPM:.1f} rpm"
            print(f"| {w[0]:g}–{w[1]:g} s {k} | {mm} | {cells[0]} | {cells[1]} | {cells[2]} | {cells[3]} |")
        cells = [f"{v.waveform_rms * RPM:.1f} rpm" if v else "–" for v in (a, b)]
        print(f"| {w[0]:g}–{w[1]:g} s mean cycle RMS | | {cells[0]} | | {cells[1]} | |")


def plot(ds, results, path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(2, 2, figsize=(12, 7), constrained_layout=True)
    t = ds.time.values
    for col, w in enumerate(WINDOWS):
        ax = axes[0, col]
        s = (t >= w[0]) & (t <= w[0] + 1.6)
        ax.plot(t[s], ds.bit_speed.values[s] * RPM, color="k", lw=1.0, label="measured bit speed")
        ax.set_ylabel("bit speed (rpm)")
        ax.set_xlabel("time (s)")
        ax2 = ax.twinx()
        ax2.plot(t[s], ds.wob.values[s], color="C0", lw=1.0, label="measured normal force")
        ax2.set_ylabel("normal force (N)", color="C0")
        ax.set_title(f"{w[0]:g}–{w[1]:g} s: the brake force swings with the cycle", fontsize=9)
        ax.legend(loc="upper left", fontsize=7)
        ax2.legend(loc="upper right", fontsize=7)
        ax = axes[1, col]
        ref = results["mean"][col] or results["series"][col]
        mc = ref.measured_cycle
        ax.fill_between(mc["phase"], (mc["waveform"] - mc["waveform_std"]) * RPM,
                        (mc["waveform"] + mc["waveform_std"]) * RPM, color="0.85", label="measured ± cycle std")
        ax.plot(mc["phase"], mc["waveform"] * RPM, color="k", lw=1.5, label="measured mean cycle")
        for mode, color in (("mean", "C3"), ("series", "C0")):
            v = results[mode][col]
            if v is not None and v.predicted_cycle["n_cycles"]:
                e = v.errors
                ax.plot(v.predicted_cycle["phase"], v.predicted_cycle["waveform"] * RPM, color=color, lw=1.5,
                        label=f"{mode} force: period {100 * e['period']:+.1f} %, peak {100 * e['bit_speed_max']:+.1f} %, "
                              f"RMS {v.waveform_rms * RPM:.1f} rpm")
            elif v is None:
                ax.plot([], [], color=color, label=f"{mode} force: no stick-slip")
        ax.set_xlabel("phase in the cycle (0 = breakaway)")
        ax.set_ylabel("bit speed (rpm)")
        ax.set_title(f"mean cycle, {w[0]:g}–{w[1]:g} s ({'fitted' if col == 0 else 'predicted'})", fontsize=9)
        ax.legend(loc="upper right", fontsize=7)
        ax.grid(alpha=0.3)
    fig.savefig(path, dpi=110)
    print(f"wrote {path}")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--plot", metavar="PNG")
    args = ap.parse_args()
    ds = ss.read_measurement(DATA, channels=ROOT / "examples" / "rig_channels.toml")
    results = {}
    for mode in ("mean", "series"):
        results[mode] = rows(fit(ds, mode), ds, mode)
    table(results)
    if args.plot:
        plot(ds, results, args.plot)


if __name__ == "__main__":
    main()
