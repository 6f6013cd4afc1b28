"""The kernel against the independent event-driven scipy reference (tests/reference.py: DOP853, rtol 1e-12).

Pavone friction with damping, in each top-drive mode, and the test rig.
"""

import numpy as np
import pytest
from reference import reference_run

import stickslip as ss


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


@pytest.mark.parametrize("mode", ["speed", "torque", "pi"])
def test_pavone_with_damping_matches_reference(mode):
    cfg = ss.load_config(pavone_cfg(mode))
    ds = ss.simulate(cfg)
    t = ds.time.values
    ref = reference_run(cfg, t[-1], t)
    assert ref.time.size == t.size
    scale_w = float(np.max(np.abs(ref.bit_speed)))
    np.testing.assert_allclose(ds.bit_speed.values, ref.bit_speed, atol=1e-6 * scale_w)
    np.testing.assert_allclose(ds.top_speed.values, ref.top_speed, atol=1e-6 * scale_w)
    np.testing.assert_allclose(ds.twist.values, ref.twist, atol=1e-6 * np.max(np.abs(ref.twist)))
    assert np.mean(ds.stuck.values == (ref.mode == 0)) > 0.995  # samples right at a switch may differ


RIG_PAVONE = {"friction.law": "pavone", "friction.static_coefficient": 0.068,
              "friction.dynamic_coefficient": 0.045, "friction.decay": "0.3 s/rad"}


@pytest.mark.parametrize("law", ["coulomb", "pavone"])
def test_rig_matches_reference(rig_path, law):
    cfg = ss.load_config(rig_path).replace({"simulation.duration": 5.0, "simulation.output_step": 0.002,
                                            "simulation.rtol": 1e-11, **(RIG_PAVONE if law == "pavone" else {})})
    ds = ss.simulate(cfg)
    t = ds.time.values
    ref = reference_run(cfg, t[-1], t)
    scale_w = float(np.max(np.abs(ref.bit_speed)))
    np.testing.assert_allclose(ds.bit_speed.values, ref.bit_speed, atol=1e-6 * scale_w)
    np.testing.assert_allclose(ds.top_speed.values, ref.top_speed, atol=1e-6 * scale_w)
    np.testing.assert_allclose(ds.current.values, ref.current, atol=1e-6 * np.max(np.abs(ref.current)))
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


def test_reference_sees_a_stop_in_a_shallow_dip():
    """Near the end of the full-scale stick-slip branch the slipping bit's speed dips below zero
    and back within one DOP853 step, so the stop event, which only sees sign changes at a step's
    ends, missed it (at 149.97701 rpm and rtol 1e-11 the run went on slipping at -5e-4 rad/s). The
    dip's least value is an event of its own: every speed below the branch's end now stops, at rtol
    1e-11 as at 1e-13, at the same time; the next speeds up do not."""
    import math
    from pathlib import Path

    cfg = ss.load_config(Path(__file__).resolve().parents[2] / "examples" / "full_scale.toml")
    f = cfg.params.friction
    for rpm, stops in ((149.97701, True), (149.9772, True), (149.97735, True), (149.97736, False)):
        w = rpm * math.pi / 30
        c = cfg.replace({"top_drive.speed": w})
        p = c.params
        y0 = [0.0, (f.wob * f.radius * f.static_coefficient - p.string_damping * w) / p.stiffness, 1e-12, w, 0.0]
        t_stop = []
        for rtol in (1e-11, 1e-13):
            ref = reference_run(c, 8.0, y0=y0, rtol=rtol)
            assert (len(ref.breakaways) > 0) is stops, (rpm, rtol)
            t_stop.append(ref.breakaways[0, 0] if stops else np.nan)
        if stops:
            assert abs(t_stop[0] - t_stop[1]) < 1e-7
