"""How well `estimate_bit_speed` finds the bit's speed from surface data, at the run's rate and at 1 Hz.

    python benchmarks/bit_speed_estimate.py [--plot docs/figures/bit_speed_estimate_1hz.png]

The truth is the wave solver (``[dynamics] method = "characteristics"``, 10-m cells: exact waves,
exact Coulomb contact at every node), 120 s from rest, outputs every 20 ms; errors over t > 30 s, as
RMS of the mean bit speed. Cases:

* (a) **uniform**: the shipped well's drill pipe alone, 2000 m, no mud damping, no wall contact,
  Pavone bit on bottom at 60 kN, field PI at 60 rpm (stick-slip);
* (b) **components**: ``examples/aarsnes_shor_well_a_components.toml`` (six BHA components, the
  drill pipe, survey, wall friction μs/μk 0.885/0.425 from its torque and drag, mud damping);
* (b0) the same without wall friction (μ = 0), to isolate what the wall contact costs.

Rates: the full 50 Hz; **1 Hz point samples** (a log that keeps one value a second) against the
true bit speed at those instants; **1-s means** (a log of averages) against the 1-s mean of the true
bit speed; and the **band floor**: the truth against itself limited to the 0.5-Hz band of a 1-Hz
record, the error of the best band-limited estimate from point samples, whatever the estimator.
"""

from __future__ import annotations

import argparse
import copy
import math
import time
import tomllib
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
SECTIONS = ROOT / "examples" / "aarsnes_shor_well_a.toml"
COMPONENTS = ROOT / "examples" / "aarsnes_shor_well_a_components.toml"


def cases():
    uniform = tomllib.loads(SECTIONS.read_text())
    uniform["section"] = [dict(uniform["section"][0], length="2000 m")]
    uniform.pop("contact")
    uniform["damping"] = {"mud_damping_factor": "0 N*m*s/rad/m"}
    comp = tomllib.loads(COMPONENTS.read_text())
    bare = copy.deepcopy(comp)
    for key in ("cased_static", "cased_dynamic", "open_static", "open_dynamic"):
        bare["well"][key] = 0.0
    out = {"(a) uniform": uniform, "(b) components": comp, "(b0) components, mu = 0": bare}
    for d in out.values():
        d["dynamics"] = {"method": "characteristics"}
        d.setdefault("discretization", {})["element_length"] = "10 m"
        d["simulation"] = dict(d["simulation"], duration="120 s", output_step="0.02 s")
    return out


def rms(a, b, mean):
    return float(np.sqrt(np.mean((a - b) ** 2)) / mean)


def band_floor(w, dt, f_max):
    W = np.fft.rfft(np.concatenate([w, w[::-1]]))
    f = np.fft.rfftfreq(2 * w.size, dt)
    return np.fft.irfft(W * (f < f_max), 2 * w.size)[: w.size]


def errors(cfg, run, t_from=30.0):
    from stickslip.fieldlog import estimate_bit_speed

    t, w = run.time.values, run.bit_speed.values
    dt = float(t[1] - t[0])
    k = int(round(1.0 / dt))
    est = estimate_bit_speed(run, cfg).values
    sel = (t > t_from) & np.isfinite(est)
    mean = float(np.mean(w[sel]))
    r1 = run.isel(time=slice(None, None, k))
    e1 = estimate_bit_speed(r1, cfg).values
    s1 = (r1.time.values > t_from) & np.isfinite(e1)
    n = (t.size // k) * k
    rm = run.isel(time=slice(0, n)).coarsen(time=k).mean().assign_coords(time=r1.time.values[: n // k])
    em = estimate_bit_speed(rm, cfg).values
    sm = (rm.time.values > t_from) & np.isfinite(em)
    floor = band_floor(w, dt, 0.5)
    tol = 5 * math.pi / 30
    return {"full rate": rms(est[sel], w[sel], mean), "1 Hz points": rms(e1[s1], r1.bit_speed.values[s1], mean),
            "1-s means": rms(em[sm], rm.bit_speed.values[sm], mean), "band floor": rms(floor[sel], w[sel], mean),
            "stick fraction": (float(np.mean(np.abs(w[sel]) <= tol)), float(np.mean(np.abs(est[sel]) <= tol)),
                               float(np.mean(np.abs(e1[s1]) <= tol))),
            "mean rpm": mean * 30 / math.pi}, (est, r1, e1)


def plot(results, path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(len(results), 1, figsize=(10, 3.0 * len(results)), sharex=True)
    for ax, (name, (run, est, r1, e1, err)) in zip(axes, results.items()):
        t, rpm = run.time.values, 30 / math.pi
        ax.plot(t, run.bit_speed.values * rpm, color="0.3", lw=2.2, label="bit speed, wave solver (truth)")
        ax.plot(t, est * rpm, color="C0", lw=1.0, label=f"estimate from 50-Hz surface data ({100 * err['full rate']:.1f} %)")
        ax.plot(r1.time.values, e1 * rpm, "o-", color="C3", ms=3.5, lw=1.0,
                label=f"estimate from 1-Hz point samples ({100 * err['1 Hz points']:.1f} %)")
        ax.set_xlim(80, 110)
        win = (t >= 80) & (t <= 110)
        ax.set_ylim(-20, 1.15 * np.nanmax(run.bit_speed.values[win]) * rpm)
        ax.set_ylabel("rpm")
        ax.set_title(f"{name}: band floor at 1 Hz {100 * err['band floor']:.1f} % (RMS of the mean)", fontsize=10)
        ax.legend(fontsize=8, loc="upper right")
    axes[-1].set_xlabel("time (s)")
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def main(argv=None):
    import stickslip as ss

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--plot", default=None)
    args = ap.parse_args(argv)
    results = {}
    for name, cfg in cases().items():
        t0 = time.perf_counter()
        run = ss.simulate(cfg)
        err, (est, r1, e1) = errors(cfg, run)
        results[name] = (run, est, r1, e1, err)
        print(f"{name:26s} {ss.metrics(run)['regime']:10s} {time.perf_counter() - t0:5.1f} s  "
              + "  ".join(f"{k} {100 * v:.2f} %" for k, v in err.items() if isinstance(v, float) and k != "mean rpm")
              + f"  stick fraction true/est/est 1 Hz {err['stick fraction'][0]:.3f}/{err['stick fraction'][1]:.3f}"
              f"/{err['stick fraction'][2]:.3f}  mean {err['mean rpm']:.1f} rpm", flush=True)
    if args.plot:
        plot({k: v for k, v in results.items() if not k.startswith("(b0)")}, args.plot)
        print("wrote", args.plot)


if __name__ == "__main__":
    main()
