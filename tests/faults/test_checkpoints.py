"""Damaged and foreign checkpoint blocks: resume never crashes, never accepts them, and ends equal
to an uninterrupted sweep (issue 13, item 1)."""

from __future__ import annotations

import json
import shutil
import warnings

import numpy as np
import pytest
import xarray as xr
from conftest import EXAMPLES

from stickslip.cli import main
from stickslip.io import load_dataset
from stickslip.sweep import store as store_mod
from stickslip.sweep.bifurcation import bifurcation
from stickslip.sweep.store import Checkpoint, CheckpointWarning, block_identity, saved_points

FULL = str(EXAMPLES / "full_scale.toml")
# a continuation sweep (up): a wrong block would also start its successors from wrong states
KW = {"initial": "up", "block_size": 2, "progress": False}
ARGS = (FULL, "top_drive.speed", "30rpm:150rpm:12")
N_BLOCKS = 6  # 12 points, one chain, 2 steps a block


@pytest.fixture(scope="module")
def reference():
    return bifurcation(*ARGS, **KW)


def _interrupted(tmp_path, monkeypatch, after):
    """A checkpoint with the first ``after`` blocks on disk (the sweep interrupted there)."""
    out = tmp_path / "b.nc"
    real_save = store_mod.Checkpoint.save
    calls = []

    def flaky(self, bid, result):
        if len(calls) == after:
            raise KeyboardInterrupt
        calls.append(bid)
        real_save(self, bid, result)

    monkeypatch.setattr(store_mod.Checkpoint, "save", flaky)
    with pytest.raises(KeyboardInterrupt):
        bifurcation(*ARGS, **KW, output=out)
    monkeypatch.setattr(store_mod.Checkpoint, "save", real_save)
    ck = tmp_path / "b.nc.checkpoint"
    assert len(list(ck.glob("block_*.npz"))) == after
    return out, ck


def _resume(out, reference, n_warnings):
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        res = bifurcation(*ARGS, **KW, output=out, resume=True)
    mine = [w for w in caught if issubclass(w.category, CheckpointWarning)]
    assert len(mine) == n_warnings, [str(w.message) for w in mine]
    for w in mine:
        assert "\n" not in str(w.message) and "running it again" in str(w.message)
    xr.testing.assert_identical(res, reference)
    return mine


def _truncate(p):
    data = p.read_bytes()
    p.write_bytes(data[: len(data) // 2])


def _zero(p):
    p.write_bytes(b"")


def _flip_middle(p):
    data = bytearray(p.read_bytes())
    data[len(data) // 2] ^= 0xFF
    p.write_bytes(bytes(data))


def _garbage(p):
    p.write_bytes(b"\x00" * 100)


@pytest.mark.parametrize("damage", [_truncate, _zero, _flip_middle, _garbage])
def test_damaged_block_is_rerun_with_one_warning(tmp_path, monkeypatch, reference, damage):
    out, ck = _interrupted(tmp_path, monkeypatch, 4)
    damage(ck / "block_000002.npz")
    (msg,) = _resume(out, reference, 1)
    assert "block 2" in str(msg.message)
    assert not ck.exists() and out.exists()


def test_every_flipped_byte_is_caught_or_harmless(tmp_path, monkeypatch, reference):
    """A single flipped byte anywhere in a block never crashes resume nor changes the result."""
    out, ck = _interrupted(tmp_path, monkeypatch, 2)
    good = (ck / "block_000001.npz").read_bytes()
    ckpt = Checkpoint(ck, None, json.loads((ck / "manifest.json").read_text())["hash"])
    for i in range(0, len(good), max(1, len(good) // 97)):
        bad = bytearray(good)
        bad[i] ^= 0x55
        (ck / "block_000001.npz").write_bytes(bytes(bad))
        result, problem = ckpt._verify(ck / "block_000001.npz", 1)
        if problem is None:  # a byte the format ignores: the content must be the original one
            ref, _ = ckpt._verify_bytes(good, 1)
            for k in ref:
                np.testing.assert_array_equal(result[k], ref[k])
    (ck / "block_000001.npz").write_bytes(good)


def test_foreign_block_is_not_accepted(tmp_path, monkeypatch, reference):
    """Block 0 copied over block 3 (the repro: points silently wrong) is detected and rerun."""
    out, ck = _interrupted(tmp_path, monkeypatch, 4)
    shutil.copyfile(ck / "block_000000.npz", ck / "block_000003.npz")
    (msg,) = _resume(out, reference, 1)
    assert "block 3" in str(msg.message) and "foreign" in str(msg.message)


def test_block_of_another_sweep_is_not_accepted(tmp_path, monkeypatch, reference):
    out, ck = _interrupted(tmp_path, monkeypatch, 3)
    other = tmp_path / "other"
    other.mkdir()
    o_out = other / "o.nc"
    real_save = store_mod.Checkpoint.save

    def stop(self, bid, result):
        real_save(self, bid, result)
        raise KeyboardInterrupt

    monkeypatch.setattr(store_mod.Checkpoint, "save", stop)
    with pytest.raises(KeyboardInterrupt):
        bifurcation(FULL, "top_drive.speed", "40rpm:160rpm:12", **KW, output=o_out)
    monkeypatch.undo()
    shutil.copyfile(other / "o.nc.checkpoint" / "block_000000.npz", ck / "block_000000.npz")
    _resume(out, reference, 1)


def test_block_identity_depends_on_sweep_and_index():
    assert block_identity("a" * 64, 0) != block_identity("a" * 64, 1) != block_identity("b" * 64, 1)


def test_damaged_manifest_is_rewritten_blocks_still_verified(tmp_path, monkeypatch, reference):
    out, ck = _interrupted(tmp_path, monkeypatch, 3)
    (ck / "manifest.json").write_text('{"format": 2, "ha')
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        res = bifurcation(*ARGS, **KW, output=out, resume=True)
    msgs = [str(w.message) for w in caught if issubclass(w.category, CheckpointWarning)]
    assert len(msgs) == 1 and "manifest" in msgs[0]
    xr.testing.assert_identical(res, reference)


def test_no_temporary_files_left_and_writes_atomic(tmp_path, monkeypatch):
    out, ck = _interrupted(tmp_path, monkeypatch, 2)
    assert sorted(p.name for p in ck.iterdir()) == ["block_000000.npz", "block_000001.npz", "manifest.json"]
    assert saved_points(ck) == 4


def test_cli_resume_warns_in_one_line_and_succeeds(tmp_path, monkeypatch, capsys, reference):
    out, ck = _interrupted(tmp_path, monkeypatch, 4)
    _zero(ck / "block_000001.npz")
    shutil.copyfile(ck / "block_000000.npz", ck / "block_000002.npz")
    argv = ["bifurcation", FULL, "--vary", "top_drive.speed", "--values", "30rpm:150rpm:12", "--initial", "up",
            "--block-size", "2", "--no-progress", "-o", str(out), "--resume"]
    rc = main(argv)
    err = capsys.readouterr().err
    assert rc == 0, err
    lines = [ln for ln in err.splitlines() if ln.startswith("stickslip: warning:")]
    assert len(lines) == 2 and "block 1" in lines[0] and "block 2" in lines[1], err
    assert "Traceback" not in err
    xr.testing.assert_identical(load_dataset(out), reference)
