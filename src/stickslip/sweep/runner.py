"""The one runner under every sweep: parameter points → steady-state summaries, per-point status.

``run_points`` turns a base config and a list of changes (one dict per point) into kernel inputs,
runs them in parallel in compiled code (``run_batch``; ``run_chains`` for continuation) and returns
plain arrays keyed by the sweep variable names.
"""

from __future__ import annotations

import math
import threading

import numpy as np

from .._kernel import layout as L
from .._kernel.integrate import continuation_start as _kernel_continuation_start
from .._kernel.integrate import run_batch, run_chains
from ..config import load_config
from ..errors import StickSlipError
from ..metrics import severity
from ..simulate import run_settings
from ..system import REGIMES, STATUSES, initial_state, pack

__all__ = ["OUTPUTS", "continuation_start", "prepare", "run_points"]

# the compiled batch entry points are not re-entrant under every numba threading layer: one call at a
# time per process (dask workers with several threads, user threads)
_KERNEL_LOCK = threading.RLock()

#: per-point outputs: name -> units
OUTPUTS = {
    "bit_speed_max": "rad/s", "bit_speed_min": "rad/s", "bit_speed_mean": "rad/s", "period": "s",
    "stick_fraction": "1", "severity": "1", "regime": "", "status": "", "time_to_steady": "s",
}


def prepare(config, points, *, initial="rest"):
    """Kernel arrays for each point; a point whose config is invalid gets its error message."""
    base = load_config(config)
    n = len(points)
    Pm = np.zeros((n, L.NP))
    Gm = np.zeros((n, L.NG))
    Y0 = np.zeros((n, L.NS))
    M0 = np.full(n, L.AUTO, dtype=np.int64)
    errors = [None] * n
    tw = tT = None
    for i, changes in enumerate(points):
        try:
            cfg = base.replace(changes) if changes else base
            duration, G = run_settings(cfg, stop=True)
            P, tw_i, tT_i = pack(cfg.params)
            y0, m0 = initial_state(cfg.params, "rest" if initial != "equilibrium" else "equilibrium")
        except StickSlipError as exc:
            errors[i] = f"failed: {exc}"
            continue
        if tw is None:
            tw, tT = tw_i, tT_i
        elif not (np.array_equal(tw, tw_i) and np.array_equal(tT, tT_i)):
            errors[i] = "failed: friction.speeds/torques: a batch shares one friction table"
            continue
        G[L.G_TEND] = cfg.get("simulation.max_time") or duration
        Pm[i], Gm[i], Y0[i], M0[i] = P, G, y0, m0
    if tw is None:
        tw, tT = np.zeros(2), np.zeros(2)
    return Pm, Gm, Y0, M0, tw, tT, errors


def continuation_start(P, state, mode):
    """``(y0, mode0)`` of a continuation step from a predecessor's final ``state`` and ``mode``:
    the kernel's own rule (:func:`stickslip._kernel.integrate.continuation_start`, which
    ``run_chains`` applies along a chain), for chains cut into blocks."""
    y0 = np.empty(L.NS)
    m0 = _kernel_continuation_start(P, np.asarray(state, dtype=float), int(mode), y0)
    return y0, int(m0)


def run_points(config, points, *, initial="rest", chains=None, start=None) -> dict:
    """Run parameter points to their steady state.

    Parameters
    ----------
    config : Config, dict or path
        The base config.
    points : list of dict
        One ``{"section.key": value}`` per point (SI numbers or unit strings).
    initial : {"rest", "equilibrium"}
        Initial state of each point (of the first point of each chain with ``chains``).
    chains : list of list of int, optional
        Continuation: along each chain a point starts from the final state of the previous one.
    start : sequence of (state, mode) or None, optional
        Keyword-only. Per point, ``None`` or the final ``(state, mode)`` of a predecessor run
        elsewhere (e.g. the last point of the previous block of a chain): the point then starts from
        it by the continuation rule (:func:`continuation_start`) instead of from ``initial``. With
        ``chains``, only a chain's first point can use it (the others follow their chain).

    Returns
    -------
    dict
        Arrays of length ``len(points)`` keyed as :data:`OUTPUTS`, plus ``final_state`` (n, 5) and
        ``final_mode`` (n,), the state and mode each run ended in (to continue from).
    """
    Pm, Gm, Y0, M0, tw, tT, errors = prepare(config, points, initial=initial)
    n = len(points)
    if start is not None:
        if len(start) != n:
            raise ValueError("start must have one entry per point")
        for i, s0 in enumerate(start):
            if s0 is not None and errors[i] is None:
                Y0[i], M0[i] = continuation_start(Pm[i], s0[0], s0[1])
    R = np.full((n, L.NR), np.nan)
    ok = np.array([e is None for e in errors], dtype=bool)
    if chains is None:
        idx = np.flatnonzero(ok)
        if idx.size:
            Rb = np.empty((idx.size, L.NR))
            with _KERNEL_LOCK:
                run_batch(Pm[idx], tw, tT, Y0[idx], M0[idx], Gm[idx], Rb)
            R[idx] = Rb
    else:
        lens = {len(c) for c in chains}
        if len(lens) != 1:
            raise ValueError("chains must have equal lengths")
        nc, nj = len(chains), lens.pop()
        ci = np.asarray(chains, dtype=np.int64).reshape(nc, nj)
        Rc = np.full((nc, nj, L.NR), np.nan)
        Rc[:, :, L.R_STATUS] = L.ST_FAIL_STEP  # so that a failed predecessor restarts its successor
        bad = np.flatnonzero(~ok)
        if bad.size and ok.any():
            # an invalid point inside a chain: a valid stand-in allowed no step, so the kernel marks it
            # failed at once (the successor restarts from its own initial state); its message is kept
            j = int(np.flatnonzero(ok)[0])
            Pm[bad], Gm[bad], Y0[bad], M0[bad] = Pm[j], Gm[j], Y0[j], L.AUTO
            Gm[bad, L.G_MAXSTEPS] = 0.0
        if nc and nj and ok.any():
            with _KERNEL_LOCK:
                run_chains(Pm[ci], tw, tT, Y0[ci], M0[ci], Gm[ci], Rc)
            R[ci.ravel()] = Rc.reshape(nc * nj, L.NR)
    return summarize(R, errors)


def summarize(R, errors) -> dict:
    """Kernel summaries → named arrays (strings for regime and status)."""
    n = R.shape[0]
    out = {k: np.full(n, np.nan) for k in OUTPUTS if k not in ("regime", "status")}
    regime = np.empty(n, dtype=object)
    status = np.empty(n, dtype=object)
    for i in range(n):
        if errors[i] is not None:
            regime[i], status[i] = "unknown", errors[i]
            continue
        r = R[i]
        status[i] = STATUSES[int(r[L.R_STATUS])]
        regime[i] = REGIMES[int(r[L.R_REGIME])] if math.isfinite(r[L.R_REGIME]) else "unknown"
        if status[i].startswith("failed"):
            regime[i] = "unknown"
            continue
        out["bit_speed_max"][i] = r[L.R_MAX]
        out["bit_speed_min"][i] = r[L.R_MIN]
        out["bit_speed_mean"][i] = r[L.R_MEAN]
        out["period"][i] = r[L.R_PERIOD] if regime[i] == "stick-slip" else np.nan
        out["stick_fraction"][i] = r[L.R_STICK]
        out["severity"][i] = severity(regime[i], r[L.R_MAX], r[L.R_MIN], r[L.R_MEAN])
        out["time_to_steady"][i] = r[L.R_TSTEADY]
    out["regime"] = regime.astype(str)
    out["status"] = status.astype(str)
    out["final_state"] = R[:, L.R_Y:L.R_Y + L.NS].copy()
    out["final_mode"] = R[:, L.R_MODE].copy()
    return out


# ---------------------------------------------------------------- blocks (checkpointing, scale-out)
#: chains advanced together in one continuation block (parallel inside the block)
CHAIN_GROUP = 32
#: default number of points per block
BLOCK_SIZE = 256


def plan_blocks(n_points, chains=None, block_size=BLOCK_SIZE):
    """Cut a sweep into blocks: a list of dicts with ``points`` (flat indices, in run order),
    ``chains`` (None, or the block's chains as an int array (group, steps) of positions in
    ``points``) and ``after`` (the id of the block whose final states this one continues, or None).

    Independent points (``chains=None``) make consecutive blocks of ``block_size``. Continuation
    chains (equal lengths) are grouped by :data:`CHAIN_GROUP`; each group advances block by block,
    ``block_size // group`` steps at a time. Blocks are numbered step-major, so groups progress
    side by side. The plan depends only on its arguments (a resumed sweep cuts identically).
    """
    block_size = int(block_size)
    if block_size < 1:
        raise ValueError("block_size must be positive")
    blocks = []
    if chains is None:
        for a in range(0, n_points, block_size):
            idx = np.arange(a, min(a + block_size, n_points), dtype=np.int64)
            blocks.append({"id": len(blocks), "points": idx, "chains": None, "after": None})
        return blocks
    ch = np.asarray(chains, dtype=np.int64)
    nc, nj = ch.shape
    gs = min(nc, CHAIN_GROUP)
    steps = max(1, block_size // gs)
    groups = [ch[g:g + gs] for g in range(0, nc, gs)]
    nq = -(-nj // steps)
    for q in range(nq):
        for g, grp in enumerate(groups):
            sub = grp[:, q * steps:(q + 1) * steps]
            local = np.arange(sub.size, dtype=np.int64).reshape(sub.shape)
            after = (q - 1) * len(groups) + g if q > 0 else None
            blocks.append({"id": len(blocks), "points": sub.ravel(), "chains": local, "after": after})
    return blocks


def block_start(block, prev_block, prev_result):
    """Per-point ``start`` for :func:`run_points`: each chain's first point continues from the final
    state of the same chain's last point in ``prev_result`` (unless that one failed); in a chain's
    first block, from the block's ``seed`` ({position: (state, mode)}) where given."""
    n = len(block["points"])
    start = [None] * n
    if prev_block is None:
        for pos, s0 in (block.get("seed") or {}).items():
            start[int(pos)] = s0
        return start
    last = prev_block["chains"][:, -1]
    first = block["chains"][:, 0]
    for r in range(first.size):
        j = last[r]
        if not str(prev_result["status"][j]).startswith("failed"):
            start[first[r]] = (prev_result["final_state"][j], prev_result["final_mode"][j])
    return start


def run_block(config, point_changes, block, prev_block=None, prev_result=None, *, initial="rest") -> dict:
    """Run one block of a plan (:func:`plan_blocks`): ``point_changes`` are the block's points'
    changes (in block order). Locally and on dask workers alike."""
    chains = None if block["chains"] is None else block["chains"].tolist()
    start = block_start(block, prev_block, prev_result) if block["chains"] is not None else None
    return run_points(config, point_changes, initial=initial, chains=chains, start=start)
