"""The Aarsnes–Shor well off bottom under the paper's own scheme and friction law, written out
independently in numpy (read from the published Matlab code, Open-Source-Drilling-Community/
Aarsnes-and-Shor-Torsional-Model, `torsionalWaveStep.m`; not copied): a cross-check of
docs/off_bottom_swing.md that needs neither of our solvers.

    python benchmarks/aarsnes_shor_scheme.py

The scheme: first-order upwind on the Riemann invariants α, β = ω ± c·γ (γ the shear strain) of the
pipe and the collar section, Courant 0.99 of the pipe's c for both (as published), the top drive
`I ω' = τ_m − τ(0)`, a free bit (τ = 0), the PI `τ_m = 38e3·e + 100e3·∫e` evaluated every 10 ms on a
set point ramped from 0 with a 1-s lag. The wall friction of each cell: **while |ω| < o_thres** the
torque that stops the cell this step, clipped to ± the static limit; above, the dynamic limit
`sign(ω)`. Limits per metre `μ g sin θ ρ A r_o` (as the paper's Well A file, with g), times the
buoyancy factor 1 − ρ_mud/ρ of our shipped well unless `--no-buoyancy`. Damping `d` per metre
(N·m·s/rad/m): our shipped 0.05, or the published code's effective `ρJ·2·k_t·dt` (k_t = 100).
`o_thres` → 0 is the exact stick-at-zero law of our solvers.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

RPM = np.pi / 30
# the paper's BHA (top down) and pipe, G, density; survey of Fig. 4
BHA_L = np.array([19.080, 10.240, 57.240, 9.750, 95.400, 38.750])
BHA_OD = np.array([0.150167, 0.206375, 0.150167, 0.206248, 0.150167, 0.222392])
BHA_ID = np.array([0.096799, 0.076200, 0.096799, 0.069850, 0.096799, 0.095964])


def well(cells=1000, md=2500.0, mus=0.885, muk=0.425, buoyancy=True):
    p = {"rho": 7850.0, "Gp": 61e9, "Gc": 67e9, "I_td": 2900.0, "mus": mus, "muk": muk}
    p["Ac"] = np.sum(BHA_L * np.pi * ((BHA_OD / 2) ** 2 - (BHA_ID / 2) ** 2)) / BHA_L.sum()
    p["Jc"] = np.sum(BHA_L * np.pi * (BHA_OD ** 4 - BHA_ID ** 4) / 32) / BHA_L.sum()
    rc = np.sum(BHA_L * BHA_OD / 2) / BHA_L.sum()
    rp, rpi = 0.146529 / 2, 0.123024 / 2
    p["Jp"], p["Ap"] = np.pi / 2 * (rp ** 4 - rpi ** 4), np.pi * (rp ** 2 - rpi ** 2)
    p["c"] = np.sqrt(p["Gp"] / p["rho"])
    Lc = 230.0
    Lp = md - Lc
    Pp = round(cells * Lp / md)
    Pc = cells - Pp
    p["dxp"], p["dxc"] = Lp / Pp, Lc / Pc
    xp, xc = (np.arange(Pp) + 0.5) * p["dxp"], Lp + (np.arange(Pc) + 0.5) * p["dxc"]
    inc = lambda x: np.interp(x, [0, 1500, 2100, 4000], [0, 0, 60, 60]) * np.pi / 180  # noqa: E731
    b = 1 - 1200 / 7850 if buoyancy else 1.0
    p["Fp"] = 9.81 * b * np.sin(inc(xp)) * p["rho"] * p["Ap"] * rp  # per unit μ, N·m/m
    p["Fc"] = 9.81 * b * np.sin(inc(xc)) * p["rho"] * p["Ac"] * rc
    p["Pp"], p["Pc"] = Pp, Pc
    return p


def _friction(need, omega, Fs, Fk, o_thres):
    return np.where(np.abs(omega) < o_thres, np.clip(need, -Fs, Fs), np.sign(omega) * Fk)


def simulate(p, duration=120.0, o_thres=1.0, d_pipe=0.05, d_collar=0.05, setpoint=60 * RPM, ramp=1.0, dt_out=0.01):
    c, rho = p["c"], p["rho"]
    n = int(np.ceil(dt_out / (min(p["dxp"], p["dxc"]) / c * 0.99)))
    dt = dt_out / n
    ap, bp = np.zeros(p["Pp"]), np.zeros(p["Pp"])
    ac, bc = np.zeros(p["Pc"]), np.zeros(p["Pc"])
    zbar = p["Jc"] * p["Gc"] / (p["Jp"] * p["Gp"])
    w_td, integ, sp = 0.0, 0.0, 0.0
    steps = int(round(duration / dt_out))
    bit = np.empty(steps)
    for k in range(steps):
        sp = sp + (setpoint - sp) * dt_out / ramp if ramp else setpoint
        tau_m = 38e3 * (sp - w_td) + 100e3 * integ
        integ += dt_out * (sp - w_td)
        for _ in range(n):
            wp, wc = 0.5 * (ap + bp), 0.5 * (ac + bc)
            a0 = -bp[0] + 2 * w_td
            bpN = ((1 - zbar) * ap[-1] + 2 * zbar * bc[0]) / (1 + zbar)
            ac0 = (2 * ap[-1] - (1 - zbar) * bc[0]) / (1 + zbar)
            dap, dbp = np.diff(np.concatenate([[a0], ap])), np.diff(np.concatenate([bp, [bpN]]))
            dac, dbc = np.diff(np.concatenate([[ac0], ac])), np.diff(np.concatenate([bc, [ac[-1]]]))
            sv_p, sv_c = d_pipe / (rho * p["Jp"]) * wp, d_collar / (rho * p["Jc"]) * wc
            need_p = rho * p["Jp"] * (wp / dt - c / (2 * p["dxp"]) * (dap - dbp) - sv_p)
            need_c = rho * p["Jc"] * (wc / dt - c / (2 * p["dxc"]) * (dac - dbc) - sv_c)
            fp = _friction(need_p, wp, p["mus"] * p["Fp"], p["muk"] * p["Fp"], o_thres)
            fc = _friction(need_c, wc, p["mus"] * p["Fc"], p["muk"] * p["Fc"], o_thres)
            sp_src, sc_src = sv_p + fp / (rho * p["Jp"]), sv_c + fc / (rho * p["Jc"])
            ap = ap - dt * c / p["dxp"] * dap - dt * sp_src
            bp = bp + dt * c / p["dxp"] * dbp - dt * sp_src
            ac = ac - dt * c / p["dxc"] * dac - dt * sc_src
            bc = bc + dt * c / p["dxc"] * dbc - dt * sc_src
            tau_top = p["Jp"] * p["Gp"] / (2 * c) * (ap[0] - bp[0])
            w_td += dt / p["I_td"] * (tau_m - tau_top)
        bit[k] = 0.5 * (ac[-1] + bc[-1])
    simulate.top_speed = w_td
    return np.arange(1, steps + 1) * dt_out, bit, dt


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cells", type=int, default=500)
    ap.add_argument("--duration", type=float, default=120.0)
    ap.add_argument("--only", default="", help="comma-separated row numbers")
    args = ap.parse_args(argv)
    rows = [("exact law (o_thres 1e-9), mud 0.05", dict(o_thres=1e-9)),
            ("o_thres 1.0 rad/s (the paper's synthetic case), mud 0.05", dict(o_thres=1.0)),
            ("o_thres 0.3 rad/s, mud 0.05", dict(o_thres=0.3)),
            ("o_thres 0.1 rad/s, mud 0.05", dict(o_thres=0.1)),
            ("o_thres 1.0 rad/s, mu_s = mu_k", dict(o_thres=1.0, mus=0.425)),
            ("o_thres 1.0 rad/s, the code's damping 2 k_t dt rho J", dict(o_thres=1.0, code_damping=True)),
            ("exact law, the code's damping", dict(o_thres=1e-9, code_damping=True)),
            ("exact law, no set-point ramp (a step, as our runs)", dict(o_thres=1e-9, ramp=0)),
            ("o_thres 0.3 rad/s, no set-point ramp", dict(o_thres=0.3, ramp=0)),
            ("o_thres 1.0 rad/s, no set-point ramp", dict(o_thres=1.0, ramp=0))]
    if args.only:
        rows = [r for i, r in enumerate(rows) if str(i) in args.only.split(",")]
    for name, opt in rows:
        p = well(args.cells, mus=opt.pop("mus", 0.885))
        if opt.pop("code_damping", False):  # k_t = 100 at the published 1000-cell grid's inner step
            dt_pub = 0.01 / np.ceil(0.01 / (2.5 / p["c"] * 0.99))
            opt.update(d_pipe=p["rho"] * p["Jp"] * 2 * 100 * dt_pub, d_collar=p["rho"] * p["Jc"] * 2 * 100 * dt_pub)
        t0 = time.perf_counter()
        t, w, dt = simulate(p, duration=args.duration, **opt)
        late = w[t >= 60.0] / RPM
        print(f"{name:58s} swing 60-{args.duration:.0f} s {late.max() - late.min():7.2f} rpm "
              f"({late.min():6.1f} .. {late.max():6.1f}), mean {late.mean():5.1f}  [{time.perf_counter() - t0:.1f} s, "
              f"{args.cells} cells, dt {dt * 1e3:.3f} ms; top {simulate.top_speed / RPM:.2f} rpm at the end]", flush=True)


if __name__ == "__main__":
    main()
