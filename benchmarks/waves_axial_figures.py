"""Depth–time pictures of the axial–torsional wave solver (docs/waves.md): the Aarsnes–Shor well as
components (examples/aarsnes_shor_well_a_components.toml), 10-m cells, picked up at 0.2 m/s while
turned at 60 rpm from rest, bit off bottom, 8 s.

``python benchmarks/waves_axial_figures.py`` writes docs/figures/waves_axial_depth_time_*.png.
"""

from __future__ import annotations

import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "src"))

import matplotlib  # noqa: E402

matplotlib.use("Agg")

import stickslip as ss  # noqa: E402
from stickslip.plotting.depth import plot_depth_time  # noqa: E402


def run():
    cfg = ss.load_config(ROOT / "examples" / "aarsnes_shor_well_a_components.toml").replace(
        {"dynamics.method": "characteristics", "dynamics.axial": True, "hoist.mode": "rate", "hoist.rate": -0.2,
         "top_drive.mode": "speed", "bit.wob": 0.0, "discretization.element_length": 10.0,
         "simulation.duration": 8.0, "simulation.output_step": 0.005})
    return ss.simulate(cfg)


def main():
    ds = run()
    out = ROOT / "docs" / "figures"
    for var, name in (("axial_speed", "axial_speed"), ("tension", "tension"), ("string_speed", "speed")):
        fig = plot_depth_time(ds, variable=var)
        fig.savefig(out / f"waves_axial_depth_time_{name}.png", dpi=110)
        print(out / f"waves_axial_depth_time_{name}.png")


if __name__ == "__main__":
    main()
