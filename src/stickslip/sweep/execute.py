"""Running a plan of blocks: progress bar, checkpoint/resume, local cores or a dask cluster.

Every sweep — grids and bifurcations (:mod:`.bifurcation`), sensitivity samples
(:mod:`stickslip.sensitivity`) — runs its blocks here, and every block goes through the one
runner (:func:`.runner.run_block` → :func:`.runner.run_points`).
"""

from __future__ import annotations

import contextlib
import signal
import sys
import threading

import numpy as np

from .runner import BLOCK_SIZE, OUTPUTS, plan_blocks, run_block

__all__ = ["execute_blocks", "assemble", "run_many", "progress_bar"]


def progress_bar(total, initial, progress, desc):
    """A tqdm bar on stderr (``progress=None``: shown when stderr is a terminal)."""
    if progress is None:
        progress = sys.stderr.isatty()
    from tqdm.auto import tqdm

    return tqdm(total=total, initial=initial, disable=not progress, file=sys.stderr, unit="pt",
                desc=desc, dynamic_ncols=True, leave=False)


def execute_blocks(cfg, blocks, changes_of, *, initial="rest", spec=None, store=None, resume=False,
                   scheduler=None, progress=None, desc="sweep") -> dict:
    """Run every block of a plan not already finished in the checkpoint; returns {block id: result}.

    ``changes_of(block)`` gives the config changes of the block's points; ``initial`` the initial
    state of points that do not continue a predecessor ("rest" or "equilibrium"). With ``store`` (a
    folder), each finished block is saved as it completes, under ``spec`` (a resumed run must have
    the same spec: :class:`.store.Checkpoint`). ``scheduler``: a dask address, Client or cluster.
    """
    from .store import Checkpoint

    ck = Checkpoint.open(store, spec, resume=resume) if store is not None else None
    done = ck.finished() if ck is not None else {}
    done = {b: r for b, r in done.items() if b < len(blocks) and len(r["status"]) == len(blocks[b]["points"])}
    todo = [b["id"] for b in blocks if b["id"] not in done]
    total = sum(len(b["points"]) for b in blocks)
    bar = progress_bar(total, sum(len(blocks[b]["points"]) for b in done), progress, desc)

    def on_result(bid, result):
        if ck is not None:
            ck.save(bid, result)
        done[bid] = result
        bar.update(len(blocks[bid]["points"]))

    try:
        if todo and scheduler is not None:
            from .distributed import run_blocks_dask

            run_blocks_dask(scheduler, cfg, blocks, todo, changes_of, done, on_result, initial=initial)
        else:
            with _interrupts_kept() as interrupted:
                for bid in todo:
                    block = blocks[bid]
                    prev = None if block["after"] is None else blocks[block["after"]]
                    res = run_block(cfg, changes_of(block), block, prev, done.get(prev["id"]) if prev else None,
                                    initial=initial)
                    on_result(bid, res)
                    if interrupted:
                        raise KeyboardInterrupt
    finally:
        bar.close()
    return done


@contextlib.contextmanager
def _interrupts_kept():
    """Ctrl-C during the block loop raises KeyboardInterrupt as usual, and is also remembered: one
    that lands where Python swallows exceptions (a destructor run by numba's compiler prints
    "Exception ignored" and goes on) still stops the sweep after the block that is running, with its
    result saved. Only in the main thread, and only over Python's default handler."""
    interrupted = []
    if threading.current_thread() is not threading.main_thread() or \
            signal.getsignal(signal.SIGINT) is not signal.default_int_handler:
        yield interrupted
        return

    def handler(signum, frame):
        interrupted.append(signum)
        raise KeyboardInterrupt

    signal.signal(signal.SIGINT, handler)
    try:
        yield interrupted
    finally:
        signal.signal(signal.SIGINT, signal.default_int_handler)


def assemble(blocks, done, n) -> dict:
    """Block results → flat arrays of length n keyed as :data:`.runner.OUTPUTS`."""
    flat = {k: (np.full(n, "", dtype=object) if k in ("regime", "status") else np.full(n, np.nan)) for k in OUTPUTS}
    for bid, res in done.items():
        idx = blocks[bid]["points"]
        for k in OUTPUTS:
            flat[k][idx] = res[k]
    flat["regime"] = flat["regime"].astype(str)
    flat["status"] = flat["status"].astype(str)
    return flat


def run_many(config, points, *, initial="rest", block_size=None, store=None, resume=False, scheduler=None,
             progress=None, desc="points", spec=None) -> dict:
    """Independent points (each from its config's initial state) in blocks: as
    :func:`.runner.run_points`, with a progress bar, checkpoints and dask. Returns OUTPUTS arrays."""
    from ..config import load_config

    cfg = load_config(config)
    block_size = BLOCK_SIZE if block_size is None else int(block_size)
    blocks = plan_blocks(len(points), None, block_size)

    def changes_of(block):
        return [points[p] for p in block["points"]]

    if store is not None and spec is None:
        from .. import __version__

        spec = {"kind": "points", "engine": __version__, "config": cfg.to_toml(), "block_size": block_size,
                "initial": initial,
                "points": [{k: (float(v) if not isinstance(v, str) else v) for k, v in p.items()} for p in points]}
    done = execute_blocks(cfg, blocks, changes_of, initial=initial, spec=spec, store=store, resume=resume,
                          scheduler=scheduler, progress=progress, desc=desc)
    return assemble(blocks, done, len(points))
