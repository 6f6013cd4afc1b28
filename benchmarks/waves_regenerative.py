"""The regenerative bit on the axial–torsional wave solver (docs/waves.md, "The regenerative bit"):
a bouncing run's figure, and the step's effect measured against a halved time step.

The run: the 500-m pipe of tests/models/test_waves_regenerative.py (1 mm wear flats, 80 kN held by
the hook, 60 rpm), axial mud damping 30 N·s/m/m (bouncing) or 3000 (steady). Halving the element
length halves Δt = h/c (the wave grid is exact at both).

``python benchmarks/waves_regenerative.py`` writes docs/figures/waves_regenerative_bounce.png and
prints the comparison.
"""

from __future__ import annotations

import math
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "src"))
sys.path.insert(0, str(ROOT / "tests"))
sys.path.insert(0, str(ROOT / "tests" / "models"))

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import stickslip as ss  # noqa: E402
from test_waves_regenerative import regen  # noqa: E402


def run(damping, h, duration=60.0):
    cfg = regen(damping, duration=duration)
    cfg["discretization"] = {"element_length": f"{h} m"}
    t0 = time.perf_counter()
    ds = ss.simulate(cfg)
    return ds, time.perf_counter() - t0


def stats(ds):
    s = ds.sel(time=slice(30.0, None))
    return {"lifted": float(np.mean(s.wob.values == 0)), "mean WOB kN": float(s.wob.mean()) / 1e3,
            "std/mean WOB": f"{float(s.wob.std() / s.wob.mean()):.2e}",
            "ROP m/h": float(s.bit_axial_speed.mean()) * 3600,
            "stuck": float(s.stuck.mean())}


def record_error(damping, duration=40.0):
    """The linear rule's error on the bit's own record: each entry against the linear interpolation
    of its two neighbours (the record at 2Δt), relative to the mean depth of cut; the rule at Δt
    errs about a quarter of that where U is smooth (second order)."""
    from stickslip.models import multi_section as ms
    from stickslip.models import waves_regen as wr
    from stickslip.models.waves_axial_run import initial_axial, march_axial

    cfg = ss.load_config(regen(damping, duration=duration))
    p = cfg.params
    P, tw, tT = ms.pack(p, 1)
    P = np.ascontiguousarray(P[0])
    state = initial_axial(cfg, p, P, tw, tT)
    _, osc = march_axial(p, P, tw, tT, state, np.array([duration]), duration)
    hist, hs = state[-2], state[-1]
    L, head, cnt = hist.shape[1], int(hs[wr.H_HEAD]), int(hs[wr.H_COUNT])
    order = (head - np.arange(cnt)[::-1]) % L
    phi, u = hist[0, order], hist[1, order]
    mid = u[:-2] + (phi[1:-1] - phi[:-2]) / (phi[2:] - phi[:-2]) * (u[2:] - u[:-2])
    err = np.abs(mid - u[1:-1])
    dn = 2 * math.pi / 4 * (u[-1] - u[0]) / (phi[-1] - phi[0])  # the mean depth of cut over the record
    return float(np.median(err)) / dn, float(np.percentile(err, 99)) / dn, float(np.max(err)) / dn


def figure(ds, path):
    s = ds.sel(time=slice(40.0, 44.0))
    t = s.time.values
    fig, ax = plt.subplots(3, 1, figsize=(8, 7), sharex=True)
    ax[0].plot(t, s.wob.values / 1e3, lw=0.8)
    ax[0].set_ylabel("WOB (kN)")
    ax[1].plot(t, s.depth_of_cut.values * 1e3, lw=0.8)
    ax[1].axhline(0.0, color="k", lw=0.5)
    ax[1].set_ylabel("depth of cut d_n (mm)")
    ax[2].plot(t, s.bit_axial_speed.values, lw=0.8, label="axial (m/s, down)")
    ax[2].plot(t, s.bit_speed.values / (2 * math.pi), lw=0.8, label="angular (rev/s)")
    ax[2].set_ylabel("bit speed")
    ax[2].legend(loc="upper right", fontsize=8)
    ax[2].set_xlabel("time (s)")
    lifted = s.wob.values == 0
    for a in ax:
        a.fill_between(t, 0, 1, where=lifted, transform=a.get_xaxis_transform(), color="0.85", lw=0)
    ax[0].set_title("regenerative bit, lightly damped (30 N·s/m/m): lifted (grey) "
                    f"{100 * stats(ds)['lifted']:.0f} % of 30–60 s", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def main():
    run(30, 10.0, 1.0)  # compile
    for damping in (3000, 30):
        res = {}
        for h in (10.0, 5.0):
            ds, el = run(damping, h)
            res[h] = ds
            print(f"damping {damping} N*s/m/m, cells {h} m (dt {ds.attrs['time_step'] * 1e3:.3f} ms, {el:.2f} s):",
                  {k: (round(v, 5) if isinstance(v, float) else v) for k, v in stats(ds).items()})
        a, b = res[10.0].sel(time=slice(0.0, 10.0)), res[5.0].sel(time=slice(0.0, 10.0))
        gap = float(np.max(np.abs(a.wob - b.wob)) / b.wob.mean())
        print(f"  0–10 s, max |WOB(dt) − WOB(dt/2)| / mean: {gap:.3g}")
        med, p99, mx = record_error(damping)
        print(f"  record at 2dt vs dt, error / mean d_n: median {med:.2e}, 99th percentile {p99:.2e}, max {mx:.2e}")
        if damping == 30:
            figure(res[10.0], ROOT / "docs" / "figures" / "waves_regenerative_bounce.png")
            print(ROOT / "docs" / "figures" / "waves_regenerative_bounce.png")


if __name__ == "__main__":
    main()
