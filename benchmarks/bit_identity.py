"""Bit-identity check of the engine: runs of the shipped examples, a small map and a bifurcation,
saved once (``save``) and compared exactly (``check``) after a change to the engine.

    python benchmarks/bit_identity.py save REF.npz     # before the change
    python benchmarks/bit_identity.py check REF.npz    # after: every array equal, bit for bit
"""

import sys

import numpy as np

import stickslip as ss

EX = __import__("pathlib").Path(ss.__file__).parent / "examples"
RUNS = {  # name: (example, changes)
    "full_scale": ("full_scale.toml", {"simulation.duration": "120 s"}),
    "full_scale_pi": ("full_scale.toml", {"simulation.duration": "60 s", "top_drive.mode": "pi"}),
    "test_rig": ("test_rig.toml", {"simulation.duration": "10 s"}),
    "aarsnes_shor_2dof": ("aarsnes_shor_2dof.toml", {"simulation.duration": "120 s"}),
    "multi_section": ("full_scale_multi_section.toml", {"simulation.duration": "20 s"}),
}


def _arrays():
    out = {}
    for name, (ex, ch) in RUNS.items():
        ds = ss.simulate(ss.load_config(EX / ex).replace(ch))
        for k, v in ds.data_vars.items():
            out[f"{name}/{k}"] = v.values
        for k, v in ds.attrs.items():
            if isinstance(v, (int, float, np.floating, np.integer)):
                out[f"{name}/@{k}"] = np.asarray(v)
            elif isinstance(v, str) and k in ("status", "steady_regime"):
                out[f"{name}/@{k}"] = np.asarray(v)
    base = ss.load_config(EX / "full_scale.toml").replace({"simulation.duration": "100 s"})
    m = ss.stick_slip_map(base, x=("top_drive.speed", "40rpm:160rpm:4"), y=("bit.wob", "60kN:160kN:3"))
    for k, v in m.data_vars.items():
        out[f"map/{k}"] = v.values
    b = ss.bifurcation(base, "top_drive.speed", "40rpm:200rpm:6", initial="both")
    for k, v in b.data_vars.items():
        out[f"bif/{k}"] = v.values
    return out


def main(argv):
    what, path = argv[1], argv[2]
    arrs = _arrays()
    if what == "save":
        np.savez(path, **{k.replace("/", "__"): v for k, v in arrs.items()})
        print(f"saved {len(arrs)} arrays to {path}")
        return 0
    ref = np.load(path, allow_pickle=True)
    bad = 0
    for k, v in arrs.items():
        r = ref[k.replace("/", "__")]
        same = r.shape == np.shape(v) and (np.array_equal(r, v, equal_nan=True) if r.dtype.kind == "f"
                                          else np.array_equal(r, v))
        if not same:
            bad += 1
            print("DIFFERS:", k)
    missing = set(ref.files) - {k.replace("/", "__") for k in arrs}
    print(f"{len(arrs) - bad}/{len(arrs)} arrays bit-identical; missing: {sorted(missing)}")
    return 1 if bad or missing else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
