"""Writes tests/data/rig_runs_a93364f.npz: rig runs of the model as it was before the normal-force
drive (commit a93364f), for tests/models/test_normal_force.py's bit-identity test. Run with that
commit's package on the path:  PYTHONPATH=<checkout of a93364f>/src python tests/data/make_rig_reference.py"""
import sys
from pathlib import Path

import numpy as np

import stickslip as ss

HERE = Path(__file__).resolve().parent
EX = HERE.parent.parent / "examples"
CASES = {
    "coulomb": (EX / "test_rig.toml", {}),
    "table": (EX / "rig_fitted_oe.toml", {}),
    "pavone": (EX / "test_rig.toml", {"friction.law": "pavone", "friction.static_coefficient": 0.068,
                                      "friction.dynamic_coefficient": 0.045, "friction.decay": 0.2,
                                      }),
}


def runs():
    out = {}
    for name, (path, changes) in CASES.items():
        cfg = ss.load_config(path).replace({"simulation.duration": 6.0, "simulation.output_step": 0.005, **changes})
        ds = ss.simulate(cfg)
        for v in ("bit_speed", "twist", "top_speed", "current", "bit_torque", "stuck"):
            out[f"{name}.{v}"] = ds[v].values
    return out


if __name__ == "__main__":
    np.savez_compressed(HERE / "rig_runs_a93364f.npz", **runs())
    print("wrote", HERE / "rig_runs_a93364f.npz", file=sys.stderr)
