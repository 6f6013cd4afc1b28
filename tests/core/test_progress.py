"""Progress of the long commands (issue 24 §5): ``simulate`` had a progress bar; ``continuation``
and ``controller`` show a line on stderr too when they run long, the same way (stickslip.progress:
after 3 s, on a terminal or when forced), and print exactly the same results with it."""

from __future__ import annotations

import io

import xarray as xr
from conftest import EXAMPLES

import stickslip.progress as prog
from stickslip.cli import main

FULL = str(EXAMPLES / "full_scale.toml")


def _run(capsys, argv):
    rc = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return rc, out, err


def test_progress_is_shown_only_when_forced_or_on_a_terminal(monkeypatch):
    monkeypatch.delenv("STICKSLIP_PROGRESS", raising=False)
    monkeypatch.setattr("sys.stderr", io.StringIO())  # not a terminal
    assert prog.shown(None) is False and prog.shown(True) is True and prog.shown(False) is False
    monkeypatch.setenv("STICKSLIP_PROGRESS", "1")
    assert prog.shown(None) is True and prog.shown(False) is False
    monkeypatch.setenv("STICKSLIP_PROGRESS", "0")
    assert prog.shown(None) is False


def test_fast_work_prints_nothing(capsys):
    with prog.Progress("fast", total=2, progress=True) as bar:  # the default delay of 3 s
        bar.update(1, "half")
        bar.update(2, "done")
    assert capsys.readouterr().err == ""


def test_controller_shows_its_stages_and_prints_the_same(capsys, monkeypatch):
    monkeypatch.setattr(prog, "PROGRESS_AFTER", 0.0)  # as if the work had run long
    rc0, quiet, err0 = _run(capsys, ["controller", FULL, "--no-progress"])
    rc1, shown, err1 = _run(capsys, ["controller", FULL, "--progress"])
    assert rc0 == rc1 == 0 and quiet == shown and "steady rotation" in shown
    assert err0 == ""
    assert "controller" in err1 and "modes and impedance" in err1 and "linear stability" in err1


def test_continuation_counts_its_points_and_writes_the_same(capsys, monkeypatch, tmp_path):
    monkeypatch.setattr(prog, "PROGRESS_AFTER", 0.0)
    argv = ["continuation", FULL, "--vary", "top_drive.speed", "--from", "40rpm", "--to", "50rpm", "-o"]
    rc0, quiet, err0 = _run(capsys, argv + [tmp_path / "quiet.nc", "--no-progress"])
    rc1, shown, err1 = _run(capsys, argv + [tmp_path / "shown.nc", "--progress"])
    assert rc0 == rc1 == 0 and err0 == ""
    assert quiet.replace("quiet.nc", "shown.nc") == shown
    assert "continuation" in err1 and "pt" in err1 and "equilibrium branch, top_drive.speed = " in err1
    with xr.open_dataset(tmp_path / "quiet.nc") as a, xr.open_dataset(tmp_path / "shown.nc") as b:
        xr.testing.assert_identical(a, b)  # every variable, coordinate and attribute
