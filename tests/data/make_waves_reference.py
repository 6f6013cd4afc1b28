"""Writes tests/data/waves_runs_6343fc1.npz: runs of the wave solver (torsional, and axial +
torsional with the 2-D wall contact) as it was before the contact's fast path (commit 6343fc1), for
tests/models/test_waves_axial.py's same-to-rounding test. Run with that commit's package on the
path:  PYTHONPATH=<checkout of 6343fc1>/src python tests/data/make_waves_reference.py

Each case keeps every scalar run variable in full and the fields along the string at every
``FIELD_EVERY``-th output."""
import sys
from pathlib import Path

import numpy as np

import stickslip as ss

HERE = Path(__file__).resolve().parent
EX = HERE.parent.parent / "examples"
FIELD_EVERY = 150
SCALARS = ("bit_speed", "top_speed", "bit_angle", "bit_torque", "surface_torque", "stuck")
AXIAL_SCALARS = ("bit_axial_speed", "wob", "hookload")
FIELDS = ("string_speed", "string_torque", "string_angle")
AXIAL_FIELDS = ("axial_speed", "tension")


def long_string(h):
    """benchmarks/waves.py's 3 000 m string, axial + torsional, lowered at 30 m/h on its Pavone bit at
    60 kN under the field PI, 60° hold below 1 000 m (2-D wall contact), ``h``-m cells."""
    d = ss.load_config(EX / "aarsnes_shor_well_a.toml").to_dict()
    d["section"] = [dict(name="drill pipe", length="2800 m", outer_diameter="127 mm", inner_diameter="108.6 mm",
                         shear_modulus="80 GPa", density="7850 kg/m^3"),
                    dict(name="collars", length="200 m", outer_diameter="171.5 mm", inner_diameter="71.4 mm",
                         shear_modulus="80 GPa", density="7850 kg/m^3")]
    d["contact"]["survey"] = [["0 m", "0 deg"], ["1000 m", "0 deg"], ["1600 m", "60 deg"], ["3000 m", "60 deg"]]
    d["dynamics"] = {"method": "characteristics", "axial": True}
    d["hoist"] = {"mode": "rate", "rate": "30 m/h"}
    d["discretization"] = {"element_length": f"{h} m"}
    d["simulation"].update(duration=8.0, output_step=0.02)
    return d


def well_components(hoist, **changes):
    """The Aarsnes–Shor well as components (vector normal force on the survey), axial + torsional,
    off bottom."""
    d = ss.load_config(EX / "aarsnes_shor_well_a_components.toml").replace({"bit.wob": 0.0, **changes}).to_dict()
    d["dynamics"] = {"method": "characteristics", "axial": True}
    d["hoist"] = hoist
    d["discretization"] = {"element_length": "10 m"}
    d["simulation"].update(duration=8.0, output_step=0.02)
    return d


def cutting():
    """tests/models/test_waves_axial.py's cutting bit on a vertical 500-m pipe, from rest."""
    sec = dict(name="pipe", length="500 m", outer_diameter="146.529 mm", inner_diameter="123.024 mm",
               shear_modulus="61 GPa", density="7850 kg/m^3")
    return {"model": "multi_section", "section": [sec], "discretization": {"element_length": "10 m"},
            "dynamics": {"method": "characteristics", "axial": True},
            "hoist": {"mode": "rate", "rate": "30 m/h"}, "top_drive": {"mode": "pi", "speed": "60 rpm",
                                                                       "kp": "500 N*m*s/rad", "ki": "1 kN*m/rad",
                                                                       "inertia": "500 kg*m^2"},
            "bit": {"radius": "108 mm", "blades": 4, "inertia": "50 kg*m^2"},
            "rock": {"intrinsic_specific_energy": "60 MPa", "cutting_ratio": 0.6, "contact_strength": "60 MPa"},
            "wear_flat": {"length": "11 mm", "friction": 0.6, "geometry": 1.0},
            "friction": {"law": "cutting"},
            "damping": {"mud_damping_factor": "2 N*m*s/rad/m", "axial_mud_damping_factor": "200 N*s/m/m"},
            "simulation": {"duration": 8.0, "output_step": 0.02}}


def build_at_the_collars():
    """tests/models/test_waves_axial.py's build-and-hold well with the build low enough (1400–2000 m,
    to 40°) that the collars' impedance jump (at 1850 m) lies in the curved hole, picked up at
    0.2 m/s while turned at 60 rpm from rest: guests whose normal force takes this step's tension at
    a host across the jump."""
    return {"model": "multi_section",
            "well": {"survey": [["0 m", "0 deg", "0 deg"], ["1400 m", "0 deg", "0 deg"], ["2000 m", "40 deg", "0 deg"]],
                     "mud_density": "1200 kg/m^3", "open_static": 0.3, "open_dynamic": 0.25},
            "component": [{"name": "collars", "length": "150 m", "outer_diameter": "6.75 in",
                           "inner_diameter": "2.8125 in"},
                          {"name": "drill pipe", "outer_diameter": "5 in", "inner_diameter": "4.276 in"}],
            "discretization": {"element_length": "10 m"},
            "dynamics": {"method": "characteristics", "axial": True},
            "hoist": {"mode": "rate", "rate": "-0.2 m/s"},
            "top_drive": {"mode": "speed", "speed": "60 rpm"},
            "bit": {"radius": "0.108 m", "wob": 0.0},
            "friction": {"law": "coulomb", "static_torque": "1 N*m", "dynamic_torque": "0 N*m"},
            "simulation": {"duration": 8.0, "output_step": 0.02}}


def torsional(n, **changes):
    """The shipped Aarsnes–Shor well, torsional only, ``n`` cells, the field PI, on bottom."""
    d = ss.load_config(EX / "aarsnes_shor_well_a.toml").replace(changes).to_dict()
    d["dynamics"] = {"method": "characteristics"}
    d["discretization"] = {"elements": n}
    d["simulation"].update(duration=12.0, output_step=0.02)
    return d


CASES = {
    "axial_3000m_10m": long_string(10),
    "axial_3000m_5m": {**long_string(5), "simulation": {"duration": 3.0, "output_step": 0.02}},
    "axial_well_pickup_pi": well_components({"mode": "rate", "rate": "-0.2 m/s"}),
    "axial_well_load_speed": well_components({"mode": "load", "load": "900 kN"},
                                             **{"top_drive.mode": "speed"}),
    "axial_cutting_pi": cutting(),
    "axial_build_at_the_collars": build_at_the_collars(),
    "torsional_well_pi": torsional(150),
    "torsional_well_off_bottom_speed": torsional(100, **{"bit.wob": 0.0, "top_drive.mode": "speed"}),
}


def variables(ds):
    """name → array: the scalars in full, the fields at every FIELD_EVERY-th output."""
    axial = "wob" in ds
    out = {v: ds[v].values for v in SCALARS + (AXIAL_SCALARS if axial else ())}
    out.update({v: ds[v].values[::FIELD_EVERY] for v in FIELDS + (AXIAL_FIELDS if axial else ())})
    return out


def runs():
    out = {}
    for name, d in CASES.items():
        for v, x in variables(ss.simulate(d)).items():
            out[f"{name}.{v}"] = x
    return out


if __name__ == "__main__":
    np.savez_compressed(HERE / "waves_runs_6343fc1.npz", **runs())
    print("wrote", HERE / "waves_runs_6343fc1.npz", file=sys.stderr)
