"""Interrupted sweeps resume from their checkpoint and end equal to an uninterrupted sweep.

The main test kills real processes running the CLI: first Ctrl-C (SIGINT) once the first block is
on disk, then SIGKILL of the resumed process a few blocks later, then a final resume; the result
must be identical, bit for bit, to an uninterrupted run. The sweep is a continuation (``both``), so
the resumed chains must restart from the stored final states of their last finished blocks.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from stickslip.cli import main
from stickslip.errors import ConfigError
from stickslip.io import load_dataset
from stickslip.sweep import store as store_mod
from stickslip.sweep.bifurcation import bifurcation
from stickslip.sweep.maps import stick_slip_map

FULL = str(Path(__file__).resolve().parents[2] / "examples" / "full_scale.toml")
# slow points on purpose, so the kills land mid-sweep: no cycle recognised (a tolerance below
# rounding; the PI drive, whose state converges geometrically, so that no breakaway repeats the one
# before it to the last bit, as under imposed speed), long max time;
# 2 x 200 points in 20 blocks of 2 chains (up, down) x 10 steps
SWEEP = ["bifurcation", FULL, "--vary", "top_drive.speed", "--values", "20rpm:200rpm:200", "--initial", "both",
         "--block-size", "20", "--max-time", "6000 s", "--set", "simulation.steady_tolerance=1e-300",
         "--set", "top_drive.mode=pi", "--no-progress"]
N_BLOCKS = 20


def _blocks(ck: Path) -> int:
    return len(list(ck.glob("block_*.npz")))


def _default_sigint():
    """In the child before exec: Ctrl-C as at a terminal. A suite started as a background job of a
    non-interactive shell runs with SIGINT ignored, and an ignored signal stays ignored across exec."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def _start(argv, tmp_path):
    env = dict(os.environ, PYTHONUNBUFFERED="1")
    return subprocess.Popen([sys.executable, "-m", "stickslip.cli", *argv], cwd=tmp_path, env=env,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            preexec_fn=_default_sigint)


def _wait_for_blocks(proc, ck, n, timeout=60.0):
    t0 = time.monotonic()
    while _blocks(ck) < n:
        if proc.poll() is not None:
            _out, err = proc.communicate()
            pytest.fail(f"sweep ended before {n} blocks were on disk (rc {proc.returncode}): {err[-2000:]}")
        if time.monotonic() - t0 > timeout:
            proc.kill()
            pytest.fail("timeout waiting for blocks")
        time.sleep(0.005)


def test_kill_and_resume_equals_uninterrupted(tmp_path):
    ref_out = tmp_path / "ref.nc"
    # the points are slow on purpose (see SWEEP): many do not converge, so exit status 3
    assert main(SWEEP + ["-o", str(ref_out)]) == 3
    ref = load_dataset(ref_out)
    assert ref.attrs["n_points"] == 400 and ref.attrs["block_size"] == 20

    out = tmp_path / "run.nc"
    ck = tmp_path / "run.nc.checkpoint"
    # 1. Ctrl-C after the first block is on disk
    p = _start(SWEEP + ["-o", str(out)], tmp_path)
    _wait_for_blocks(p, ck, 1)
    p.send_signal(signal.SIGINT)
    _, err = p.communicate(timeout=60)
    assert p.returncode == 130, err
    assert "interrupted" in err and "--resume" in err
    n1 = _blocks(ck)
    assert 1 <= n1 < N_BLOCKS and not out.exists()
    # 2. resumed, then killed hard a few blocks later
    p = _start(SWEEP + ["-o", str(out), "--resume"], tmp_path)
    _wait_for_blocks(p, ck, n1 + 2)
    p.kill()
    p.wait(timeout=30)
    assert p.returncode == -signal.SIGKILL
    n2 = _blocks(ck)
    assert n1 + 2 <= n2 < N_BLOCKS, (n1, n2)
    print(f"blocks on disk after Ctrl-C: {n1}, after SIGKILL: {n2} of {N_BLOCKS}")
    # 3. resume to the end (in process)
    assert main(SWEEP + ["-o", str(out), "--resume"]) == 3
    assert not ck.exists()
    res = load_dataset(out)
    xr.testing.assert_identical(res, ref)
    for v in ("bit_speed_max", "bit_speed_min", "period", "time_to_steady"):
        assert np.array_equal(res[v].values, ref[v].values, equal_nan=True)


@pytest.mark.parametrize("initial", ["rest", "up"])
def test_interrupted_in_process_resumes_equal(tmp_path, monkeypatch, initial):
    """Python API: an interruption after 3 blocks, then resume=True; equal to one uninterrupted call."""
    kw = {"x": ("top_drive.speed", "30rpm:150rpm:13"), "y": ("bit.wob", "60kN:140kN:5"), "initial": initial, "block_size": 7}
    ref = stick_slip_map(FULL, **kw)
    out = tmp_path / "m.nc"
    real_save = store_mod.Checkpoint.save
    calls = []

    def flaky(self, bid, result):
        if len(calls) == 3:
            raise KeyboardInterrupt
        calls.append(bid)
        real_save(self, bid, result)

    monkeypatch.setattr(store_mod.Checkpoint, "save", flaky)
    with pytest.raises(KeyboardInterrupt):
        stick_slip_map(FULL, **kw, output=out)
    monkeypatch.setattr(store_mod.Checkpoint, "save", real_save)
    ck = out.with_name("m.nc.checkpoint")
    assert _blocks(ck) == 3 and not out.exists()
    manifest = json.loads((ck / "manifest.json").read_text())
    assert manifest["spec"]["initial"] == initial and manifest["spec"]["block_size"] == 7
    res = stick_slip_map(FULL, **kw, output=out, resume=True)
    xr.testing.assert_identical(res, ref)
    xr.testing.assert_identical(load_dataset(out), ref)
    assert not ck.exists()


def test_resume_refuses_another_sweep(tmp_path, monkeypatch):
    out = tmp_path / "b.nc"

    def boom(self, bid, result):
        raise KeyboardInterrupt

    monkeypatch.setattr(store_mod.Checkpoint, "save", boom)
    with pytest.raises(KeyboardInterrupt):
        bifurcation(FULL, "bit.wob", "40kN:160kN:7", initial="up", output=out, block_size=2)
    monkeypatch.undo()
    with pytest.raises(ConfigError, match="different sweep .*axes"):
        bifurcation(FULL, "bit.wob", "40kN:160kN:8", initial="up", output=out, block_size=2, resume=True)
    with pytest.raises(ConfigError, match="different sweep .*initial"):
        bifurcation(FULL, "bit.wob", "40kN:160kN:7", initial="down", output=out, block_size=2, resume=True)
    with pytest.raises(ConfigError, match="different sweep .*config"):
        bifurcation(FULL, "bit.wob", "40kN:160kN:7", initial="up", output=out, block_size=2, resume=True,
                    max_time="100 s")
    with pytest.raises(ConfigError, match="unfinished sweep"):
        bifurcation(FULL, "bit.wob", "40kN:160kN:7", initial="up", output=out, block_size=2)
    ds = bifurcation(FULL, "bit.wob", "40kN:160kN:7", initial="up", output=out, block_size=2, resume=True)
    assert ds.sizes["bit.wob"] == 7 and out.exists()


@pytest.mark.parametrize("config,key,values", [
    (FULL, "top_drive.speed", "20rpm:200rpm:37"),
    (str(Path(FULL).with_name("test_rig.toml")), "motor.voltage", "6V:30V:25"),
])
def test_blocks_do_not_change_continuation(config, key, values):
    """A chain cut into blocks (its state carried over by runner.continuation_start) equals the chain
    run in one kernel call (run_chains' own rule): bit for bit."""
    one = bifurcation(config, key, values, initial="both", block_size=10_000)
    cut = bifurcation(config, key, values, initial="both", block_size=2)  # 2 chains x 1 step per block
    for v in one.data_vars:
        np.testing.assert_array_equal(cut[v].values, one[v].values)
