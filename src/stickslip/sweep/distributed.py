"""Scale-out: run the blocks of a sweep as tasks on a dask.distributed cluster.

Each block is one task calling :func:`stickslip.sweep.runner.run_block` on a worker (which imports
stickslip; numba's on-disk cache makes the compile a one-off per machine). Continuation blocks
depend on the previous block of their chain group: the dependency is passed as a future, so the
cluster chains them without a round trip. Results come back as they finish and are checkpointed by
the caller, in completion order.
"""

from __future__ import annotations

import contextlib

from ..errors import ConfigError
from .runner import run_block

__all__ = ["client_for", "run_blocks_dask"]

#: how long to try to reach a scheduler given by address
CONNECT_TIMEOUT = "10s"


@contextlib.contextmanager
def client_for(scheduler):
    """A ``distributed.Client`` for ``scheduler``: a Client (used as is), a cluster object (e.g. a
    ``LocalCluster``) or a scheduler address such as ``"tcp://10.0.0.5:8786"`` (connected, and
    closed afterwards)."""
    try:
        from distributed import Client
    except ImportError:  # pragma: no cover - a dependency
        raise ConfigError("--scheduler", "needs dask.distributed: pip install 'dask[distributed]'") from None
    if isinstance(scheduler, Client):
        yield scheduler
        return
    if isinstance(scheduler, str):
        address = scheduler.strip()
        if not address:
            raise ConfigError("--scheduler", "empty scheduler address")
        try:
            client = Client(address, timeout=CONNECT_TIMEOUT, set_as_default=False)
        except (OSError, TimeoutError) as exc:
            raise ConfigError("--scheduler", f"cannot connect to the dask scheduler at {address!r}: {exc}") from None
        except ValueError as exc:
            raise ConfigError("--scheduler", f"not a dask scheduler address: {address!r} ({exc})") from None
    elif hasattr(scheduler, "scheduler_address"):
        client = Client(scheduler, set_as_default=False)
    else:
        raise ConfigError("scheduler", f"expected an address string, a distributed.Client or a cluster, got {type(scheduler).__name__}")
    try:
        yield client
    finally:
        client.close()


def _task(config, changes, block, prev_block, prev_result, initial):
    return run_block(config, changes, block, prev_block, prev_result, initial=initial)


def run_blocks_dask(scheduler, config, blocks, todo, changes_of, done, on_result, *, initial="rest"):
    """Run the blocks ``todo`` (ids, in order) on a cluster; ``done`` holds finished results (the
    predecessors of resumed continuation blocks); ``on_result(block_id, result)`` is called for
    each block as it completes. ``changes_of(block)`` gives a block's point changes."""
    from distributed import as_completed

    cfg = config.to_dict()
    with client_for(scheduler) as client:
        futures = {}
        try:
            for bid in todo:
                block = blocks[bid]
                prev = None if block["after"] is None else blocks[block["after"]]
                if prev is None:
                    prev_result = None
                elif prev["id"] in futures:
                    prev_result = futures[prev["id"]]
                else:
                    prev_result = done[prev["id"]]
                futures[bid] = client.submit(_task, cfg, changes_of(block), block, prev, prev_result, initial,
                                             key=f"stickslip-block-{bid}-{id(futures):x}", pure=False)
            index = {f.key: bid for bid, f in futures.items()}
            for fut in as_completed(list(futures.values()), loop=client.loop):
                on_result(index[fut.key], fut.result())
        finally:
            for f in futures.values():
                f.cancel()
