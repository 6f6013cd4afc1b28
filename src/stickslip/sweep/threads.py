"""Running compiled batches on all cores: chunks of points on threads, the GIL released.

The engine's batch entry points (``run_batch``, ``run_chains``) are plain compiled loops that
release the GIL (``nogil``); here a batch is cut into chunks, handed to a pool of threads
dynamically (so a chunk of slow points does not hold up the others), and written back in place.
This keeps numba's parallel compiler (slow to compile) out of the engine.
"""

from __future__ import annotations

import os
import threading
from concurrent.futures import ThreadPoolExecutor

import numpy as np

__all__ = ["n_threads", "run_chunked"]

#: fewest points (or chains) per task
CHUNK = 16


def n_threads() -> int:
    """Threads to use: ``NUMBA_NUM_THREADS`` if set, else the cores this process may run on."""
    env = os.environ.get("NUMBA_NUM_THREADS")
    if env and env.isdigit() and int(env) > 0:
        return int(env)
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # not on Linux
        return max(1, os.cpu_count() or 1)


def run_chunked(kernel, inputs, out, *, shared=(), chunk=CHUNK):
    """``kernel(*per_chunk_inputs[:k], *shared, *per_chunk_inputs[k:], out_chunk)`` over chunks of
    the leading axis, on threads; ``inputs`` is a tuple of arrays split along axis 0, inserted
    around ``shared`` as ``(before, after)``; ``out`` (split the same way) is filled in place."""
    before, after = inputs
    n = out.shape[0]
    if n == 0:
        return out
    cuts = _cuts(n, chunk, n_threads())

    def task(ab):
        # every array a chunk's kernel sees is its own copy: numba reference-counts arrays with
        # atomic operations on the array's base, and a base shared by the threads would be
        # contended on every count (the copies are a few kB)
        a, b = ab
        o = out[a:b].copy()
        kernel(*(x[a:b].copy() for x in before), *(x.copy() for x in shared), *(x[a:b].copy() for x in after), o)
        out[a:b] = o

    if len(cuts) <= 1:
        for ab in cuts:
            task(ab)
        return out
    list(_pool().map(task, cuts))
    return out


def _cuts(n, chunk, workers):
    """Guided scheduling: each task takes ``1 / (2 workers)`` of the points still left, at least
    ``chunk`` (few large tasks first, small ones at the end to even out the threads' finish; a task
    costs ~50 µs of Python and copies). One task for one worker."""
    if workers <= 1:
        return [(0, n)]
    cuts, a = [], 0
    while a < n:
        b = min(n, a + max(chunk, -(-(n - a) // (2 * workers))))
        cuts.append((a, b))
        a = b
    return cuts


_POOL: list = []  # [(threads, executor)]: one pool per process, started once (a thread start costs ~1 ms)
_POOL_LOCK = threading.Lock()


def _pool() -> ThreadPoolExecutor:
    n = n_threads()
    with _POOL_LOCK:
        if not _POOL or _POOL[0][0] != n:
            if _POOL:
                _POOL.pop()[1].shutdown(wait=False)
            _POOL.append((n, ThreadPoolExecutor(max_workers=n, thread_name_prefix="stickslip")))
        return _POOL[0][1]
