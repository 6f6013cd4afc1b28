"""The cross-process lock on an engine's compiles (stickslip._kernel.build._CompileLock): a second
process waits while the first holds it, gives up after LOCK_WAIT (never a deadlock), and gets it
once the first lets go; re-entrant within a process (a compile nests its callees')."""

import subprocess
import sys
import time

import pytest

pytest.importorskip("fcntl")

from stickslip._kernel import build  # noqa: E402

OTHER = """
import sys, time
from pathlib import Path
from stickslip._kernel import build
build.LOCK_WAIT = float(sys.argv[2])
t = time.monotonic()
fd = build._acquire(Path(sys.argv[1]))
print("got" if fd is not None else "gave up", round(time.monotonic() - t, 2))
"""


def _other(path, wait):
    out = subprocess.run([sys.executable, "-c", OTHER, str(path), str(wait)], capture_output=True, text=True,
                         check=True, env={**__import__("os").environ, "PYTHONPATH": ":".join(sys.path)})
    word, seconds = out.stdout.rsplit(None, 1)
    return word, float(seconds)


def test_a_second_process_waits_then_gives_up_and_gets_it_once_released(tmp_path):
    path = tmp_path / "engine.lock"
    lock = build._CompileLock(path)
    with lock:
        with lock:  # re-entrant: the nested compile of a callee
            assert lock.depth == 2 and lock.fd is not None
        assert lock.depth == 1 and lock.fd is not None  # still held by the outer compile
        word, seconds = _other(path, 0.6)
        assert word == "gave up" and seconds >= 0.6
    assert lock.depth == 0 and lock.fd is None
    t = time.monotonic()
    word, seconds = _other(path, 30.0)
    assert word == "got" and seconds < 1.0 and time.monotonic() - t < 30.0


def test_no_lock_where_the_file_cannot_be_made(tmp_path):
    assert build._acquire(tmp_path / "missing" / "engine.lock") is None
    lock = build._CompileLock(tmp_path / "missing" / "engine.lock")
    with lock:  # compiles go on, unlocked
        assert lock.fd is None
