"""One classification for single runs and sweeps: steady rotation is "steady", however long the run.

Before the engine shared its classification, ``simulate`` called stable steady rotation
"oscillating" on runs of 300 s and more (an amplitude of 1e-7 relative: integration noise, shrinking
with rtol), while the sweep engine said "steady" for the same points. A zero-damping string in
torque mode ran into a raw ``brentq`` RuntimeError instead of reporting its runaway.
"""

import numpy as np
import pytest

import stickslip as ss
from conftest import REPO
from stickslip.sweep.runner import run_points

NAVARRO_LOPEZ = REPO / "benchmarks" / "configs" / "navarro_lopez.toml"

CASES = [
    ("full", {"top_drive.speed": "150 rpm"}),
    ("full", {"top_drive.speed": "160 rpm"}),
    ("full", {"top_drive.speed": "200 rpm"}),
    ("full", {"top_drive.mode": "torque", "top_drive.torque": "25 kN*m"}),
    ("full", {"top_drive.mode": "pi", "top_drive.speed": "160 rpm"}),
    ("nl", {"top_drive.torque": "6000 N*m", "bit.wob": "49 kN"}),
    ("nl", {"top_drive.torque": "6000 N*m", "bit.wob": "50 kN"}),
    ("nl", {"top_drive.torque": "6000 N*m", "bit.wob": "51 kN"}),
]


@pytest.mark.parametrize("which,changes", CASES)
@pytest.mark.parametrize("duration", [300.0, 600.0])
def test_stable_steady_rotation_is_steady_in_runs_and_sweeps(full_scale_path, which, changes, duration):
    base = ss.load_config(full_scale_path if which == "full" else NAVARRO_LOPEZ)
    cfg = base.replace({**changes, "simulation.duration": duration})
    ds = ss.simulate(cfg)
    swept = run_points(cfg, [{}])
    assert ds.attrs["status"] == "converged" and swept["status"][0] == "converged"
    assert ds.attrs["steady_regime"] == "steady" == swept["regime"][0]
    assert ds.attrs["steady_bit_speed_max"] == ds.attrs["steady_bit_speed_min"]
    assert ds.attrs["steady_bit_speed_max"] == pytest.approx(swept["bit_speed_max"][0], rel=1e-9)
    assert ds.attrs["steady_severity"] == 0.0
    # the run's own tail: what is left of the motion decays (a transient about a stable equilibrium,
    # not a sustained oscillation), or is integration noise within the steady tolerance
    t, w = ds.time.values, ds.bit_speed.values
    late = np.ptp(w[t > duration - 20.0])
    early = np.ptp(w[(t > duration - 40.0) & (t <= duration - 20.0)])
    assert late < 0.9 * early or late <= 1e-6 * abs(w[-1])


def runaway_config():
    """The issue's repro: lumped k 522.05, J 585.82, no damping, torque mode 9920 N·m, WOB 100 kN."""
    return {"model": "drill_string", "lumped": {"stiffness": 522.05, "bit_inertia": 585.82},
            "top_drive": {"mode": "torque", "torque": "9920 N*m", "inertia": "2122 kg*m^2"},
            "bit": {"radius": "0.155 m", "wob": "100 kN"},
            "friction": {"law": "pavone", "static_coefficient": 0.8, "dynamic_coefficient": 0.5,
                         "decay": "0.9 s/rad"}}


def test_runaway_is_reported_not_raised():
    ds = ss.simulate(runaway_config())
    assert ds.attrs["status"] == "not converged: runaway"
    assert ds.attrs["steady_regime"] == "unknown"
    w = ds.bit_speed.values
    assert w[-1] > 4 * w[len(w) // 10] > 0  # it does run away
    swept = run_points(runaway_config(), [{}])
    assert swept["status"][0] == "not converged: runaway" and swept["regime"][0] == "unknown"


def test_damped_torque_mode_still_converges(full_scale_path):
    """The runaway test must not catch a damped string accelerating to its steady speed."""
    cfg = ss.load_config(full_scale_path).replace({"top_drive.mode": "torque", "top_drive.torque": "40 kN*m"})
    ds = ss.simulate(cfg)
    assert ds.attrs["status"] == "converged" and ds.attrs["steady_regime"] == "steady"


@pytest.mark.parametrize("rtol", [1e-6, 1e-5])
def test_loose_rtol_steady_rotation_is_steady_in_runs_and_sweeps(rtol):
    """At rtol 1e-6 or 1e-5 the integration's own noise exceeds the default steady tolerance
    (1e-6): an amplitude below 10·rtol is noise, not an oscillation, in runs and sweeps alike. (At
    these tolerances this point leaves its fragile stick-slip cycle for steady rotation near 50-100 s;
    at rtol 1e-8 it stays on it, as the DOP853 reference does.)"""
    cfg = ss.load_config(NAVARRO_LOPEZ).replace({"bit.wob": 51666.666666666664, "top_drive.torque": 6025.641025641025,
                                                 "simulation.rtol": rtol})
    ds = ss.simulate(cfg)
    swept = run_points(cfg, [{}])
    assert ds.attrs["status"] == "converged" == swept["status"][0]
    assert ds.attrs["steady_regime"] == swept["regime"][0] == "steady"
    assert ds.attrs["steady_bit_speed_max"] == pytest.approx(swept["bit_speed_max"][0], rel=1e-9)
    t, w = ds.time.values, ds.bit_speed.values  # what is left decays, or is within the noise
    late, early = np.ptp(w[t > 280.0]), np.ptp(w[(t > 260.0) & (t <= 280.0)])
    assert late < 0.9 * early or late <= 10 * rtol * abs(w[-1])


def test_decaying_stick_slip_is_proven_stuck_within_the_run():
    """A stick-slip that decays into a stick for good before 250 s (the DOP853 reference stays stuck
    from there to 300 s): the stick phase that outlasts every earlier one is tried at once, so the
    proof comes within the run, not after the step-doubled wait of the earlier attempts (~190 s)."""
    from reference import reference_run

    cfg = ss.load_config(NAVARRO_LOPEZ).replace({"bit.wob": 57333.33333333333, "top_drive.torque": 5974.358974358975})
    ref = reference_run(cfg, 300.0, t_eval=np.arange(150.0, 300.0, 0.01))
    stuck_from = ref.time[np.flatnonzero(np.abs(ref.bit_speed) > 0)[-1] + 1]
    assert stuck_from < 270.0 and np.all(ref.bit_speed[ref.time >= stuck_from] == 0.0)
    swept = run_points(cfg, [{}])
    assert swept["status"][0] == "converged" and swept["regime"][0] == "stuck"
    assert stuck_from <= swept["time_to_steady"][0] < 300.0


AARSNES_2DOF = REPO / "examples" / "aarsnes_shor_2dof.toml"


def linear_drive(path, numerator, duration=300.0):
    """A linear speed controller N(s)/s on the string, ``numerator`` = (kp, ki) in SI."""
    return ss.load_config(path).replace({"top_drive.mode": "linear", "top_drive.speed_numerator": list(numerator),
                                         "top_drive.speed_denominator": [1.0, 0.0], "simulation.duration": duration})


@pytest.mark.parametrize("path,gains", [
    # the reviewer's kind (issue 24 §1.2): a negative proportional gain on the 2-DOF well; the bit
    # reverses every 3.37 s and each cycle's maximum is 4.8 times the last (to 5e61 rad/s at 300 s)
    (AARSNES_2DOF, (-3000.0, 1e4)),
    # irregular stick-slip that breaks into an oscillation growing 35-fold a cycle (to 4e4 rad/s)
    (REPO / "examples" / "full_scale.toml", (-1000.0, 100.0)),
])
def test_growing_oscillation_is_a_runaway_in_runs_and_sweeps(path, gains):
    """An oscillation growing without bound is ``not converged: runaway`` (regime unknown), not a
    stick-slip cycle of astronomical maximum, in ``simulate`` and the sweep engine alike."""
    cfg = linear_drive(path, gains)
    assert not ss.linear_stability(cfg)["stable"]
    ds = ss.simulate(cfg)
    t, w = ds.time.values, ds.bit_speed.values
    assert np.abs(w[t > 250.0]).max() > 1e3 * np.abs(w[(t > 100.0) & (t < 150.0)]).max()  # it does grow
    swept = run_points(cfg, [{}])
    assert ds.attrs["status"] == "not converged: runaway" == swept["status"][0]
    assert ds.attrs["steady_regime"] == "unknown" == swept["regime"][0]
    assert np.isnan(ds.attrs["steady_period"]) and np.isnan(swept["period"][0])


@pytest.mark.parametrize("path,gains", [(AARSNES_2DOF, (-3000.0, 1e4)), (REPO / "examples" / "full_scale.toml", (-1000.0, 100.0))])
def test_growing_oscillation_that_never_sticks_is_a_runaway(path, gains):
    """The slip-phase side of the trend test: with a WOB of 1 N the bit never holds (its static
    torque is 0.12 N·m), so the unstable drive's oscillation grows through zero speed in both
    directions without a stick; it is a runaway in ``simulate`` and the sweep engine alike."""
    cfg = linear_drive(path, gains).replace({"bit.wob": "1 N"})
    assert not ss.linear_stability(cfg)["stable"]
    ds = ss.simulate(cfg)
    t, w, stuck = ds.time.values, ds.bit_speed.values, ds.stuck.values
    assert not stuck[1:].any() and (w < 0).any() and (w > 0).any()  # reverses, never sticks after the start
    assert np.abs(w[t > 250.0]).max() > 1e3 * np.abs(w[(t > 100.0) & (t < 150.0)]).max()  # it does grow
    swept = run_points(cfg, [{}])
    assert ds.attrs["status"] == "not converged: runaway" == swept["status"][0]
    assert ds.attrs["steady_regime"] == "unknown" == swept["regime"][0]


@pytest.mark.parametrize("path,gains,status", [
    (AARSNES_2DOF, (1000.0, 1e6), "converged"),  # a stick-slip limit cycle
    (AARSNES_2DOF, (0.0, 1e5), "not converged"),  # stick-slip, not yet periodic at 300 s
    (REPO / "examples" / "full_scale.toml", (-500.0, 100.0), "not converged"),  # irregular, bounded
])
def test_bounded_stick_slip_is_not_a_runaway(path, gains, status):
    """The trend test must not catch a bounded stick-slip, periodic or irregular, nor its growth from rest."""
    cfg = linear_drive(path, gains)
    ds = ss.simulate(cfg)
    swept = run_points(cfg, [{}])
    assert ds.attrs["status"] == status == swept["status"][0]
    assert ds.attrs["steady_regime"] == "stick-slip" == swept["regime"][0]
    w = ds.bit_speed.values
    assert np.abs(w).max() < 5.0 * ds.attrs["steady_bit_speed_mean"]  # bounded: a few times the mean speed
