"""RGD on the engine against saved runs (e.g. of the former separate delay integrator).

    python benchmarks/rgd_agreement.py save REF.npz
    python benchmarks/rgd_agreement.py check REF.npz    # prints the differences
"""

import sys

import numpy as np

import stickslip as ss

EX = __import__("pathlib").Path(ss.__file__).parent / "examples"
RUNS = {
    "equilibrium": {"simulation.initial": "equilibrium", "simulation.duration": "20 s"},
    "rest": {"simulation.initial": "rest", "simulation.duration": "20 s"},
    "bounce": {"top_drive.speed": "40 rpm", "hoist.rate": "120 m/h", "simulation.duration": "40 s"},
}


def _arrays():
    out = {}
    for name, ch in RUNS.items():
        ds = ss.simulate(ss.load_config(EX / "rgd.toml").replace(ch))
        for k in ("wob", "bit_torque", "depth_of_cut", "bit_speed", "bit_axial_speed", "lifted", "stuck",
                  "event_time", "event_kind", "event_torsional_mode", "event_axial_mode"):
            out[f"{name}/{k}"] = ds[k].values
        for k in ("status", "steady_regime", "steady_stick_fraction", "steady_bounce_fraction", "n_steps"):
            out[f"{name}/@{k}"] = np.asarray(ds.attrs[k])
    from stickslip.stability.linear_dde import simulate_linear

    t = np.linspace(0.0, 8 * 0.9, 161)
    x, info = simulate_linear(0.0, -1.3, 0.9, 1.0, t, rtol=1e-10)
    out["linear/x"] = x
    out["linear/@breaking_points"] = np.asarray(info["breaking_points"])
    return out


def main(argv):
    what, path = argv[1], argv[2]
    arrs = _arrays()
    if what == "save":
        np.savez(path, **{k.replace("/", "__"): v for k, v in arrs.items()})
        print(f"saved {len(arrs)} arrays to {path}")
        return 0
    ref = np.load(path, allow_pickle=True)
    for k, v in arrs.items():
        r = ref[k.replace("/", "__")]
        if r.dtype.kind in "fi" and r.shape == np.shape(v) and r.size:
            d = np.nanmax(np.abs(np.asarray(v, float) - r)) if r.size else 0.0
            print(f"{k:40s} max|diff| {d:.3g}  (max|ref| {np.nanmax(np.abs(r)):.3g})")
        elif r.shape != np.shape(v):
            print(f"{k:40s} shape {r.shape} -> {np.shape(v)}")
        else:
            print(f"{k:40s} {'same' if np.array_equal(r, v) else 'DIFFERS'}: {r.ravel()[:3]} / {np.ravel(v)[:3]}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
