"""Bifurcation diagrams: steady-state bit speeds against one config key.

The paper's bifurcation diagrams plot the extreme bit speeds after the transient against the
surface RPM (or the WOB). :func:`bifurcation` computes them over any numeric config key, from rest
(the paper's initial condition) or by continuation up and/or down the parameter, which reveals
coexisting states: the jump between stick-slip and steady rotation and its hysteresis.

The grid machinery here (:func:`grid_sweep`) is shared with :mod:`.maps`: points are cut into
blocks (:func:`~.runner.plan_blocks`), each block runs in compiled code on all cores (or as a task
on a dask cluster), finished blocks go to a checkpoint (:mod:`.store`), and the result is
assembled into one labelled dataset.
"""

from __future__ import annotations

import numpy as np

from .._kernel.codes import is_failed
from ..config import load_config
from ..errors import ConfigError
from .execute import assemble, execute_blocks
from .runner import BLOCK_SIZE, CHAIN_BLOCK_SIZE, plan_blocks
from .values import key_units, sweep_values

__all__ = ["INITIALS", "VARIABLES", "bifurcation", "grid_sweep"]

INITIALS = ("rest", "up", "down", "both")
#: dataset variables: name -> (units, long name)
VARIABLES = {
    "bit_speed_max": ("rad/s", "maximum bit speed over the steady cycle"),
    "bit_speed_min": ("rad/s", "minimum bit speed over the steady cycle"),
    "bit_speed_mean": ("rad/s", "mean bit speed over the steady cycle"),
    "period": ("s", "stick-slip period"),
    "stick_fraction": ("1", "fraction of the cycle the bit is stuck"),
    "severity": ("1", "stick-slip severity (max - min) / (2 mean)"),
    "regime": ("", "steady regime: steady, stick-slip, stuck, oscillating or unknown"),
    "status": ("", "converged, not converged, or failed: reason"),
    "time_to_steady": ("s", "time at which the steady state was recognised"),
    "bounce_fraction": ("1", "fraction of the time the bit is lifted off (bit bounce)"),
}
#: readable names of common keys (plots, long names)
KEY_NAMES = {
    "top_drive.speed": "surface speed",
    "top_drive.torque": "surface torque",
    "bit.wob": "weight on bit",
    "friction.decay": "friction decay",
    "motor.voltage": "motor voltage",
}


def _check_initial(initial):
    if initial not in INITIALS:
        from ..errors import suggest

        raise ConfigError("initial", f"must be one of {', '.join(INITIALS)}, got {initial!r}{suggest(str(initial), INITIALS)}")


def _check_effect(cfg, key, values):
    """Refuse a key that changes nothing in the configured model (e.g. top_drive.torque in speed mode)."""
    from ..system import pack, run_settings

    if values.size < 2:
        return
    try:
        c = cfg.with_arrays({key: np.array([values[0], values[-1]], dtype=float)})
        P, _, _ = pack(c.params, 2)
        _, G = run_settings(c, stop=True, n=2)
    except ConfigError:
        return  # invalid ends are reported per point
    if np.array_equal(P[0], P[1]) and np.array_equal(G[0], G[1]):
        ctx = ", ".join(f"{k} = '{cfg.get(k)}'" for k in cfg.spec.variant_keys)
        raise ConfigError(key, f"changing it has no effect on this model ({ctx}): nothing to sweep")


def _resolve_axes(cfg, axes):
    out = []
    for key, values, field in axes:
        vals, dim = sweep_values(cfg, key, values, field=field)
        out.append((key, vals, dim))
    if len({a[0] for a in out}) != len(out):
        raise ConfigError(axes[1][2] or axes[1][0], "the two swept keys must differ")
    for key, vals, _ in out:
        _check_effect(cfg, key, vals)
    return out


def _chains(shape, along, branches, values):
    """Continuation chains along axis ``along`` of the grid, for each branch (up: increasing)."""
    ngrid = int(np.prod(shape))
    flat = np.arange(ngrid).reshape(shape)
    moved = np.moveaxis(flat, along, -1).reshape(-1, shape[along])  # (other combinations, steps)
    order = np.argsort(values[along], kind="stable")
    chains = []
    for b, name in enumerate(branches):
        seq = order if name == "up" else order[::-1]
        chains.append(moved[:, seq] + b * ngrid)
    return np.concatenate(chains, axis=0)


FIRSTS = ("rest", "equilibrium")


def grid_sweep(config, axes, initial="rest", *, along=0, block_size=None, max_time=None, output=None,
               store=None, resume=False, scheduler=None, progress=None, kind="bifurcation", first=None):
    """Sweep a grid of one or more config keys; returns a labelled :class:`xarray.Dataset`.

    ``axes``: list of ``(key, values, field)`` (field names the option in error messages).
    See :func:`bifurcation` and :func:`stickslip.sweep.maps.stick_slip_map` for the options.
    """
    import xarray as xr

    from .. import __version__
    from .store import default_store, discard

    _check_initial(initial)
    if output is not None:
        from ..io import check_writable

        check_writable(output, "output")  # before any work, not after the sweep
    if first is not None and first not in FIRSTS:
        raise ConfigError("first", f"must be one of {', '.join(FIRSTS)}, got {first!r}")
    first_of = {"up": "rest", "down": "equilibrium"} if first is None else {"up": first, "down": first}
    cfg = load_config(config)
    if max_time is not None:
        cfg = cfg.replace({"simulation.max_time": max_time})
    t_max = cfg.get("simulation.max_time")
    if t_max is not None and not t_max > 0:
        raise ConfigError("simulation.max_time", f"must be positive, got {t_max:g} s")
    axes = _resolve_axes(cfg, axes)
    keys = [a[0] for a in axes]
    values = [a[1] for a in axes]
    shape = tuple(v.size for v in values)
    if not 0 <= along < len(axes):
        raise ConfigError("along", f"must name one of the swept keys {', '.join(keys)}")
    branches = ["up", "down"] if initial == "both" else [initial]
    ngrid = int(np.prod(shape))
    ntot = ngrid * len(branches)
    from .limits import check_size

    check_size(ntot, " x ".join(a[0] for a in axes),
               "sweep fewer values (a coarser START:STOP:NUM), or split the range into several sweeps")
    if block_size is None:
        block_size = BLOCK_SIZE if initial == "rest" else CHAIN_BLOCK_SIZE
    block_size = int(block_size)
    if block_size < 1:
        raise ConfigError("--block-size", f"must be a positive integer, got {block_size}")

    chains = None if initial == "rest" else _chains(shape, along, branches, values)
    blocks = plan_blocks(ntot, chains, block_size)
    grid_index = np.indices(shape).reshape(len(shape), -1).T  # flat grid position -> per-axis index

    def changes_of(block):
        out = []
        for p in block["points"]:
            ix = grid_index[p % ngrid]
            out.append({k: float(values[a][ix[a]]) for a, k in enumerate(keys)})
        return out

    if chains is not None:
        # the first point of each chain: from rest, or (by default for down sweeps) from steady
        # rotation where it exists and is linearly stable (the engine's Newton solve and eigenvalues)
        for block in blocks:
            if block["after"] is None:
                seed = {}
                for r in range(block["chains"].shape[0]):
                    pos = int(block["chains"][r, 0])
                    p = int(block["points"][pos])
                    if first_of[branches[p // ngrid]] == "equilibrium":
                        seed[pos] = "stable"
                block["seed"] = seed

    toml = cfg.to_toml()
    spec = {
        "kind": kind, "engine": __version__, "config": toml,
        "axes": [[k, [float(x) for x in v]] for k, v in zip(keys, values)],
        "initial": initial, "along": keys[along] if chains is not None else None, "block_size": block_size,
        "first": [first_of[b] for b in branches] if chains is not None else None,
    }
    if store is None and output is not None:
        store = default_store(output)
    done = execute_blocks(cfg, blocks, changes_of, spec=spec, store=store, resume=resume, scheduler=scheduler,
                          progress=progress, desc=f"{kind} {' x '.join(keys)}")
    flat = assemble(blocks, done, ntot)
    dims = list(keys)
    bshape = (len(branches),) + shape
    data = {}
    for k, (units, long_name) in VARIABLES.items():
        if k == "bounce_fraction" and not getattr(cfg.spec, "delay_kernel", ""):
            continue  # only bit–rock (delay) models lift off
        arr = flat[k].reshape(bshape)
        if k in ("regime", "status"):
            arr = arr.astype(str)
        attrs = {"long_name": long_name}
        if units:
            attrs["units"] = units
        data[k] = (["branch"] + dims, arr, attrs) if initial == "both" else (dims, arr[0], attrs)
    if initial == "both":
        up, down = ({k: data[k][1][b] for k in ("status", "regime", "bit_speed_mean", "bit_speed_max")}
                    for b in (0, 1))
        data["bistable"] = (dims, bistable_mask(up, down),
                            {"long_name": "up and down branches differ (coexisting steady states)"})
    coords = {}
    for k, v, dim in axes:
        coords[k] = (k, v, {"units": key_units(dim), "long_name": KEY_NAMES.get(k, k), "dimension": dim})
    if initial == "both":
        coords["branch"] = ("branch", np.array(branches), {"long_name": "continuation direction of the swept key"})
    ds = xr.Dataset(data, coords=coords)
    status = ds["status"].values
    ds.attrs.update({
        "title": f"stickslip {kind}: {' x '.join(keys)}",
        "model": cfg.model,
        "config": toml,
        "swept_keys": " ".join(keys),
        "initial": initial,
        "continuation_key": keys[along] if chains is not None else "",
        "first_point": " ".join(f"{b}: {first_of[b]}" for b in branches) if chains is not None else "rest",
        "max_time": float(cfg.get("simulation.max_time") or cfg.get("simulation.duration")),
        "rtol": float(cfg.get("simulation.rtol")),
        "steady_tolerance": float(cfg.get("simulation.steady_tolerance")),
        "block_size": block_size,
        "n_points": ntot,
        "n_not_converged": int(np.sum(np.char.startswith(status.astype(str), "not converged"))),
        "n_failed": int(np.sum(is_failed(status))),
        "stickslip_version": __version__,
    })
    from ..io import tag

    tag(ds, kind)
    if output is not None:
        from ..io import save_dataset

        save_dataset(ds, output)
        if store is not None:
            discard(store)
    return ds


def bistable_mask(up, down, rtol=0.01):
    """Where the up and down branches differ: other regimes, or peak bit speeds more than ``rtol``
    (of the mean speed) apart. Only where both branches converged (a point still on its way is not
    evidence of a second state). ``up``, ``down``: the branches' ``status``, ``regime``,
    ``bit_speed_mean`` and ``bit_speed_max`` arrays over the grid; a boolean array over the grid."""
    ok = (up["status"] == "converged") & (down["status"] == "converged")
    with np.errstate(invalid="ignore"):
        gap = np.abs(up["bit_speed_max"] - down["bit_speed_max"])
        differ = (up["regime"] != down["regime"]) | \
            (gap > rtol * np.maximum(np.abs(up["bit_speed_mean"]), np.abs(down["bit_speed_mean"])))
    return ok & differ


def bifurcation(config, key, values, initial="rest", *, block_size=None, max_time=None, output=None, store=None,
                resume=False, scheduler=None, progress=None, first=None):
    """Bifurcation diagram: steady-state bit speeds against one config key.

    Parameters
    ----------
    config : Config, dict or path
        The base config (e.g. ``"examples/full_scale.toml"``).
    key : str
        Any numeric config key: ``"top_drive.speed"``, ``"top_drive.torque"``, ``"bit.wob"``,
        ``"friction.decay"``, ...
    values : sequence or str
        The values, SI numbers or unit strings (``["40 kN", "60 kN"]``), or a ``"START:STOP:NUM"``
        spec (``"20rpm:200rpm:37"``).
    initial : {"rest", "up", "down", "both"}
        ``rest``: each point starts from zero angles and speeds (the paper's). ``up`` / ``down``:
        continuation, each point starts from the final state of its neighbour, sweeping the key up
        or down. ``both``: up and down together (dimension ``branch``), revealing hysteresis: where
        they differ, two steady states coexist. The first point of an up sweep starts from rest,
        that of a down sweep from steady rotation at its operating point where that is stable
        (else from rest), see ``first``.

    Other parameters (keyword-only)
    -------------------------------
    max_time : float or str, optional
        Longest simulated time of a point (default: ``simulation.max_time`` or ``duration``); a
        point not at its steady state by then is reported ``not converged``.
    output : path, optional
        Write the dataset there (netCDF). Finished blocks are checkpointed next to it, in
        ``OUTPUT.checkpoint/``, deleted once the output is written.
    store : path, optional
        The checkpoint directory (default with ``output``: ``OUTPUT.checkpoint``; else none).
    resume : bool
        Continue the sweep checkpointed in ``store``: finished blocks are not run again, and the
        result equals an uninterrupted sweep's. Refused if the checkpoint is of another sweep.
    scheduler : str, distributed.Client or cluster, optional
        Run the blocks on a dask.distributed cluster (address like ``"tcp://host:8786"``);
        default: the local cores.
    block_size : int, optional
        Points per block (default 256): the unit of checkpointing and of dask tasks.
    progress : bool, optional
        Progress bar on stderr (default: when stderr is a terminal).
    first : {"rest", "equilibrium"}, optional
        Start of the first point of every continuation sweep (default: up from rest, down from
        stable steady rotation); "equilibrium" falls back to rest where steady rotation is unstable.

    Returns
    -------
    xarray.Dataset
        Dimension ``key`` (SI coordinate with ``units``) and, with ``initial="both"``, ``branch`` =
        ["up", "down"]. Variables ``bit_speed_max``, ``bit_speed_min``, ``bit_speed_mean``
        (rad/s), ``period`` (s, NaN unless stick-slip), ``stick_fraction``, ``severity``,
        ``regime`` (steady / stick-slip / stuck / oscillating / unknown), ``status`` (converged /
        not converged / failed: reason), ``time_to_steady`` (s), and with ``both`` ``bistable``.
        Attributes: the base config as TOML (``config``) and the sweep settings.
    """
    return grid_sweep(config, [(key, values, "values")], initial, along=0, block_size=block_size,
                      max_time=max_time, output=output, store=store, resume=resume, scheduler=scheduler,
                      progress=progress, kind="bifurcation", first=first)


def bistable_ranges(ds) -> list[tuple[float, float]]:
    """Contiguous ranges (SI, inclusive) of the swept key where a 1-D ``both`` sweep is bistable."""
    if "bistable" not in ds or ds["bistable"].ndim != 1:
        return []
    dim = ds["bistable"].dims[0]
    x = ds[dim].values
    order = np.argsort(x)
    m = ds["bistable"].values[order]
    xs = x[order]
    out, start = [], None
    for i, flag in enumerate(m):
        if flag and start is None:
            start = i
        if start is not None and (not flag or i == len(m) - 1):
            end = i if flag else i - 1
            out.append((float(xs[start]), float(xs[end])))
            start = None
    return out

