"""The kernel against an independent event-driven scipy integration (DOP853, rtol 1e-12).

Pavone friction with damping, in each top-drive mode, and the test rig.
"""


import numpy as np
import pytest

import stickslip as ss
from reference import reference_run


def pavone_cfg(mode, duration=60.0):
    cfg = {
        "model": "drill_string",
        "lumped": {"stiffness": 522.0, "bit_inertia": 585.8},
        "damping": {"bit": 50.0, "string": 11.0, "top": 425.0},
        "top_drive": {"mode": mode, "inertia": 2122.0, "speed": "60 rpm", "torque": "14 kN*m",
                      "kp": 2000.0, "ki": 1000.0},
        "bit": {"radius": 0.155, "wob": "100 kN"},
        "friction": {"law": "pavone", "static_coefficient": 0.8, "dynamic_coefficient": 0.5, "decay": 0.9},
        "simulation": {"duration": duration, "output_step": 0.05, "rtol": 1e-11},
    }
    return cfg


def ref_params(cfg_obj):
    p = cfg_obj.params
    f = p.friction
    d = {"k": p.stiffness, "J1": p.bit_inertia, "J2": p.top_inertia, "C1": p.bit_damping,
         "Cs": p.string_damping, "C2": p.top_damping}
    if cfg_obj.model == "drill_string":
        d.update(top=p.top_mode, T2=p.surface_torque, W=p.surface_speed, kp=p.kp, ki=p.ki)
    else:
        d.update(top="motor", R=p.resistance, L=p.inductance, ke=p.voltage_constant, kT=p.torque_constant,
                 Tf=p.friction_torque, V=p.voltage)
    if hasattr(f, "decay"):
        d["friction"] = {"law": "pavone", "wob": f.wob, "radius": f.radius, "mus": f.static_coefficient,
                         "muc": f.dynamic_coefficient, "gamma": f.decay}
    else:
        d["friction"] = {"law": "coulomb", "Ts": f.static_torque, "Td": f.dynamic_torque}
    return d


@pytest.mark.parametrize("mode", ["speed", "torque", "pi"])
def test_pavone_with_damping_matches_reference(mode):
    cfg = ss.load_config(pavone_cfg(mode))
    ds = ss.simulate(cfg)
    t = ds.time.values
    tr, Y, M = reference_run(ref_params(cfg), t[-1], t)
    assert tr.size == t.size
    scale_w = float(np.max(np.abs(Y[:, 2])))
    np.testing.assert_allclose(ds.bit_speed.values, Y[:, 2], atol=1e-6 * scale_w)
    np.testing.assert_allclose(ds.top_speed.values, Y[:, 3], atol=1e-6 * scale_w)
    np.testing.assert_allclose(ds.twist.values, Y[:, 1] - Y[:, 0], atol=1e-6 * np.max(np.abs(Y[:, 1] - Y[:, 0])))
    assert np.mean(ds.stuck.values == (M == 0)) > 0.995  # samples right at a switch may differ


RIG_PAVONE = {"friction.law": "pavone", "friction.static_coefficient": 0.068,
              "friction.dynamic_coefficient": 0.045, "friction.decay": "0.3 s/rad"}


@pytest.mark.parametrize("law", ["coulomb", "pavone"])
def test_rig_matches_reference(rig_path, law):
    cfg = ss.load_config(rig_path).replace({"simulation.duration": 5.0, "simulation.output_step": 0.002,
                                            "simulation.rtol": 1e-11, **(RIG_PAVONE if law == "pavone" else {})})
    ds = ss.simulate(cfg)
    t = ds.time.values
    tr, Y, M = reference_run(ref_params(cfg), t[-1], t)
    scale_w = float(np.max(np.abs(Y[:, 2])))
    np.testing.assert_allclose(ds.bit_speed.values, Y[:, 2], atol=1e-6 * scale_w)
    np.testing.assert_allclose(ds.top_speed.values, Y[:, 3], atol=1e-6 * scale_w)
    np.testing.assert_allclose(ds.current.values, Y[:, 4], atol=1e-6 * np.max(np.abs(Y[:, 4])))
    assert ss.metrics(ds)["regime"] == "stick-slip"


def test_results_converge_as_tolerance_tightens():
    """Peak speed and period converge (errors shrink with rtol) to the tight-tolerance value."""
    base = ss.load_config(pavone_cfg("speed", duration=120.0))
    ref = ss.metrics(ss.simulate(base.replace({"simulation.rtol": 1e-12})))
    errs = []
    for rtol in (1e-5, 1e-7, 1e-9):
        m = ss.metrics(ss.simulate(base.replace({"simulation.rtol": rtol})))
        errs.append(max(abs(m["period"] / ref["period"] - 1), abs(m["bit_speed_max"] / ref["bit_speed_max"] - 1)))
    assert errs[0] > errs[1] > errs[2] or errs[2] < 1e-9
    assert errs[1] < 1e-5 and errs[2] < 1e-7


def test_results_do_not_depend_on_output_step():
    base = ss.load_config(pavone_cfg("speed", duration=100.0))
    a = ss.simulate(base.replace({"simulation.output_step": 0.01}))
    b = ss.simulate(base.replace({"simulation.output_step": 0.5}))
    assert ss.metrics(a) == ss.metrics(b)
    # common samples are identical: the steps do not depend on where output is asked for
    np.testing.assert_allclose(a.bit_speed.sel(time=b.time, method="nearest").values, b.bit_speed.values,
                               rtol=0, atol=1e-12)
