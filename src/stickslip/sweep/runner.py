"""The one runner under every sweep: parameter points → steady-state summaries, per-point status.

``run_points`` turns a base config and a list of changes (one dict per point) into kernel inputs,
runs them in parallel in compiled code (``run_batch``; ``run_chains`` for continuation) and returns
plain arrays keyed by the sweep variable names.
"""

from __future__ import annotations

import numpy as np

from .._kernel import layout as L
from .._kernel.codes import AUTO, ST_FAIL_STEP, decode, is_failed
from ..config import _check_key, _parse, load_config
from ..errors import StickSlipError
from ..metrics import severity
from ..system import run_settings
from .outputs import OUTPUTS
from .threads import run_chunked

__all__ = ["OUTPUTS", "continuation_start", "prepare", "run_points"]

_INITIALS = {"rest": L.INIT_REST, "equilibrium": L.INIT_EQUILIBRIUM, "stable": L.INIT_STABLE}
_NUMBERS = {int, float, np.float64, np.float32, np.int64, np.int32}  # swept values taken as SI numbers


def _columns(base, keys, rows, errors, idx):
    """SI arrays of the swept keys over the points ``idx`` (unit strings parsed; a value that does
    not parse fails its point)."""
    cols = {}
    for k in keys:
        raw = [rows[i][k] for i in idx]
        if set(map(type, raw)) <= _NUMBERS or \
                all(isinstance(v, (int, float, np.floating, np.integer)) and not isinstance(v, bool) for v in raw):
            cols[k] = np.asarray(raw, dtype=float)  # (the common types checked first, in C)
            continue
        dim = _check_key(base.model, k)
        col = np.full(len(idx), np.nan)
        for j, (i, v) in enumerate(zip(idx, raw)):
            try:
                col[j] = _parse(k, dim, v, base.model)
            except StickSlipError as exc:
                errors[i] = f"failed: {exc}"
        cols[k] = col
    return cols


def _point_error(base, changes, exc):
    """The point's own error message (the scalar path names its own value)."""
    try:
        run_settings(base.replace(changes) if changes else base, stop=True)
    except StickSlipError as own:
        return f"failed: {own}"
    return f"failed: {exc}"


def _pack_group(base, keys, cols, alive, init):
    """Pack the alive points of one group at once; raises the first StickSlipError with its mask."""
    m = int(alive.sum())
    cfg = base.with_arrays({k: v[alive] for k, v in cols.items()}) if keys else base
    P, tw, tT = base.spec.pack(cfg.params, m)
    _, G = run_settings(cfg, stop=True, n=m, initial=init)
    return P, tw, tT, G


def prepare(config, points, *, initial="rest"):
    """Engine inputs of every point, evaluated over all points at once (no per-point Python).

    The base config is validated and packed once; the swept keys are evaluated as arrays through
    the model's own builder (derived parameters included: WOB → friction torques, geometry →
    stiffness). A point with invalid values gets its own ``failed: <field>: <reason>``.
    Returns ``(Pm, Gm, Y0, M0, tw, tT, errors)``.
    """
    base = load_config(config)
    eng = base.spec.engine_for(base.params)
    n = len(points)
    P0, tw, tT = base.spec.pack(base.params, 1)
    Pm = np.repeat(P0, n, axis=0)
    Gm = np.zeros((n, L.NG))
    Y0 = np.zeros((n, eng.NS))
    M0 = np.full(n, AUTO, dtype=np.int64)
    errors = [None] * n
    groups = {}
    for i, ch in enumerate(points):
        groups.setdefault(tuple(ch), []).append(i)
    for keys, idx in groups.items():
        idx = np.asarray(idx, dtype=np.int64)
        cols = _columns(base, keys, points, errors, idx)
        alive = np.array([errors[i] is None for i in idx], dtype=bool)
        while alive.any():
            try:
                P, _, _, G = _pack_group(base, keys, cols, alive, initial)
            except StickSlipError as exc:
                live = np.flatnonzero(alive)
                bad = live if exc.where is None or np.shape(exc.where) != live.shape else live[exc.where]
                for j in bad:
                    errors[idx[j]] = _point_error(base, points[idx[j]], exc)
                alive[bad] = False
                continue
            sel = idx[alive]
            Pm[sel], Gm[sel] = P, G
            break
    return Pm, Gm, Y0, M0, tw, tT, errors


def continuation_start(config, state, mode):
    """``(y0, mode0)`` of a continuation step from a predecessor's final ``state`` and ``mode``:
    the engine's own rule (``continuation_start``, which ``run_chains`` applies along a chain), for
    chains cut into blocks. ``config`` gives the model and the new point's parameters (as ``P``)."""
    eng, P = config
    y0 = np.empty(eng.NS)
    m0 = eng.continuation_start(P, np.asarray(state, dtype=float), int(mode), y0)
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
        Arrays of length ``len(points)`` keyed as :data:`OUTPUTS`, plus ``final_state`` (n, NS: the
        model's state count) and ``final_mode`` (n,: contact 0's mode), the state and mode each run
        ended in (to continue from).
    """
    base = load_config(config)
    from ..models.waves_points import is_wave_config, run_points_waves

    if is_wave_config(base):  # the wave solver: each point a run from its own initial state
        return run_points_waves(base, points, initial=initial, chains=chains, start=start)
    if getattr(base.spec, "delay_kernel", ""):  # a model with memory: point by point, each from its own history
        from ..models.delay_base import run_points_delay

        return run_points_delay(base, points, initial=initial, chains=chains, start=start)
    eng = base.spec.engine_for(base.params)
    Pm, Gm, Y0, M0, tw, tT, errors = prepare(base, points, initial=initial)
    n = len(points)
    if start is not None:
        if len(start) != n:
            raise ValueError("start must have one entry per point")
        for i, s0 in enumerate(start):
            if s0 is None or errors[i] is not None:
                continue
            if isinstance(s0, str):
                Gm[i, L.G_INIT] = _INITIALS[s0]
            else:
                Y0[i], M0[i] = continuation_start((eng, Pm[i]), s0[0], s0[1])
                Gm[i, L.G_INIT] = L.INIT_GIVEN
    R = np.full((n, eng.NR), np.nan)
    ok = np.array([e is None for e in errors], dtype=bool)
    if chains is None:
        idx = np.flatnonzero(ok)
        if idx.size:
            Rb = np.empty((idx.size, eng.NR))
            run_chunked(eng.run_batch, ((Pm[idx],), (Y0[idx], M0[idx], Gm[idx])), Rb, shared=(tw, tT))
            R[idx] = Rb
    else:
        lens = {len(c) for c in chains}
        if len(lens) != 1:
            raise ValueError("chains must have equal lengths")
        nc, nj = len(chains), lens.pop()
        ci = np.asarray(chains, dtype=np.int64).reshape(nc, nj)
        Rc = np.full((nc, nj, eng.NR), np.nan)
        Rc[:, :, L.R_STATUS] = ST_FAIL_STEP  # a failure until run: a failed predecessor restarts its successor
        bad = np.flatnonzero(~ok)
        if bad.size and ok.any():
            # an invalid point inside a chain: a valid stand-in allowed no step, so the engine marks it
            # failed at once (the successor restarts from its own initial state); its message is kept
            j = int(np.flatnonzero(ok)[0])
            Pm[bad], Gm[bad], Y0[bad], M0[bad] = Pm[j], Gm[j], Y0[j], AUTO
            Gm[bad, L.G_MAXSTEPS] = 0.0
            Gm[bad, L.G_INIT] = L.INIT_REST
        if nc and nj and ok.any():
            run_chunked(eng.run_chains, ((Pm[ci],), (Y0[ci], M0[ci], Gm[ci])), Rc, shared=(tw, tT), chunk=1)
            R[ci.ravel()] = Rc.reshape(nc * nj, eng.NR)
    return summarize(R, errors, eng.NS)


def summarize(R, errors, ns) -> dict:
    """Engine summaries → named arrays (strings for regime and status), vectorised."""
    d = decode(R, errors)
    keep = ~d["failed"]
    out = {k: d[k] for k in OUTPUTS if k not in ("severity", "bounce_fraction")}
    out["bounce_fraction"] = np.full(R.shape[0], np.nan)  # bit–rock (delay) models only
    out["severity"] = np.full(R.shape[0], np.nan)
    out["severity"][keep] = severity(d["regime"][keep], R[keep, L.R_MAX], R[keep, L.R_MIN], R[keep, L.R_MEAN])
    out["failure_reason"] = d["reason"]
    out["final_state"] = R[:, L.R_Y:L.R_Y + ns].copy()
    out["final_mode"] = R[:, L.R_MODE].copy()
    return out


# ---------------------------------------------------------------- blocks (checkpointing, scale-out)
#: chains advanced together in one continuation block (parallel inside the block)
CHAIN_GROUP = 32
#: default number of points per block
BLOCK_SIZE = 256
#: ... of a continuation sweep: its chains advance side by side on the threads, and a longer stretch
#: per block keeps them balanced (an up and a down branch cost differently along the sweep)
CHAIN_BLOCK_SIZE = 512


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
    ragged = "final_history_offsets" in prev_result  # a model with memory: the state is (state, history)
    for r in range(first.size):
        j = last[r]
        if not is_failed(str(prev_result["status"][j])):
            start[first[r]] = (prev_result["final_state"][j], prev_result["final_mode"][j])
            if ragged:
                from ..models.delay_carry import unpack_ragged

                hist = unpack_ragged(prev_result["final_history"], prev_result["final_history_offsets"], j)
                start[first[r]] = None if hist is None else start[first[r]] + (hist,)
    return start


def run_block(config, point_changes, block, prev_block=None, prev_result=None, *, initial="rest") -> dict:
    """Run one block of a plan (:func:`plan_blocks`): ``point_changes`` are the block's points'
    changes (in block order). Locally and on dask workers alike."""
    chains = None if block["chains"] is None else block["chains"].tolist()
    start = block_start(block, prev_block, prev_result) if block["chains"] is not None else None
    return run_points(config, point_changes, initial=initial, chains=chains, start=start)
