"""Basins of attraction of a model with memory (``rgd``): the regime reached from each start of a grid.

The initial condition of a delay equation is a history, not a point. A start of the grid is a
state — two of the model's states set from the grid, the others at steady drilling (at rest where
there is none) — together with the history the model's ``prehistory`` draws through it. For the
drag bit that history is the straight line of steady drilling at that state: U advancing at the
initial axial speed V, the bit angle turning at Ω₀, so the initial depth of cut is V·2π/(nΩ₀), as
in ``simulation.initial``'s two choices. A pre-history constant at the initial state does not work
here. The lag is the time at which the bit angle was one blade angle behind, and a constant angle
never was.

Each start runs as a sweep point (:func:`stickslip.models.delay_base._point`: segments up to
``simulation.max_time``, judged from the exact event log), on threads. No separatrix is drawn. For
the delay equation it would be a periodic orbit, which shooting does not find.
"""

from __future__ import annotations

import math

import numpy as np
import xarray as xr

__all__ = ["delay_basins", "PREHISTORY"]

#: what each start's history is (the dataset's ``prehistory`` attribute)
PREHISTORY = ("the model's prehistory through each initial state (rgd: steady drilling at that state, U advancing "
              "at the initial axial speed, the bit angle at the surface speed)")


def _base_state(model, cfg):
    """Steady drilling at the config's operating point (rest, imposed values set, where there is none)."""
    eng = model.engine
    P, tw, tT = model.pack(cfg.params, 1)
    y = np.zeros(eng.NS)
    if not eng.steady_rotation(P[0], tw, tT, y):
        y[:] = 0.0
        eng.impose(P[0], y)
    return P[0], y


def delay_basins(cfg, x, y):
    """:func:`stickslip.basins` for a model with memory (see the module doc): a dataset
    (``stickslip_kind = "basins"``) with ``regime``, ``status``, ``bit_speed_max``,
    ``stick_fraction`` and ``bounce_fraction`` over the grid of initial states."""
    from concurrent.futures import ThreadPoolExecutor

    from .._kernel.codes import AUTO
    from ..errors import ConfigError
    from ..io import tag
    from ..models.delay_base import _point
    from ..sweep.threads import n_threads
    from .axes import state_axis as _axis

    model = cfg.spec
    ix, vx, xs = _axis(cfg, model.states, x, "x")
    iy, vy, ys = _axis(cfg, model.states, y, "y")
    if ix == iy:
        raise ConfigError("y", "must be another state than x")
    _, base = _base_state(model, cfg)
    starts = []
    for yv in ys:
        for xv in xs:
            y0 = base.copy()
            y0[ix], y0[iy] = xv, yv
            starts.append((y0, AUTO, None))
    with ThreadPoolExecutor(max_workers=n_threads()) as pool:
        rows = [r for r, _ in pool.map(lambda s: _point(cfg, {}, s), starts)]
    dims = (vy.name, vx.name)
    shape = (ys.size, xs.size)

    def grid(key, text=False):
        v = [r.get(key, "" if text else math.nan) for r in rows]
        return np.array(v, dtype=object).astype(str).reshape(shape) if text else np.array(v, float).reshape(shape)

    ds = xr.Dataset({"regime": (dims, grid("regime", True)), "status": (dims, grid("status", True)),
                     "bit_speed_max": (dims, grid("bit_speed_max"), {"units": "rad/s"}),
                     "stick_fraction": (dims, grid("stick_fraction"), {"units": "1"}),
                     "bounce_fraction": (dims, grid("bounce_fraction"), {"units": "1"})},
                    coords={vx.name: (vx.name, xs, {"units": vx.units, "long_name": vx.long_name}),
                            vy.name: (vy.name, ys, {"units": vy.units, "long_name": vy.long_name})},
                    attrs={"title": f"basins of attraction over {vx.name} x {vy.name}", "x": vx.name, "y": vy.name,
                           "model": cfg.model, "config": cfg.to_toml(), "prehistory": PREHISTORY})
    return tag(ds, "basins")
