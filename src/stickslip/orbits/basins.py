"""``stickslip.basins``: which initial states end in stick-slip, with the separatrix drawn.

A grid of initial states over two of the model's states (the others at steady rotation, imposed
values set), each run to its steady state by the batch engine (in parallel, compiled). The
unstable slip orbit — the boundary between the basins of steady rotation and of stick-slip in the
bistable window — is found by shooting on the smooth slip flow from guesses between steady
rotation and the stick-slip orbit, and stored as the ``separatrix`` trajectory.
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from .._kernel import layout as L
from .._kernel.codes import decode
from ..errors import ConfigError
from ..system import model_of, run_settings
from . import _flow
from .axes import state_axis as _axis
from .shooting import _simulated_guess, newton

__all__ = ["basins", "unstable_slip_orbit"]




def _runs(cfg, pt, base, ix, xs, iy, ys):
    e = pt.eng
    n = xs.size * ys.size
    Y0 = np.tile(base, (n, 1))
    gy, gx = np.meshgrid(ys, xs, indexing="ij")
    Y0[:, ix], Y0[:, iy] = gx.ravel(), gy.ravel()
    _, G = run_settings(cfg, stop=True, n=n)
    G[:, L.G_INIT] = L.INIT_GIVEN
    R = np.empty((n, e.NR))
    from ..sweep.threads import run_chunked

    run_chunked(e.run_batch, ((np.tile(pt.P, (n, 1)),), (Y0, np.full(n, e.AUTO, dtype=np.int64), G)), R,
                shared=(pt.tw, pt.tT))
    return R.reshape(ys.size, xs.size, e.NR)


def unstable_slip_orbit(cfg, pt=None, tries=12):
    """Section state and period of the unstable slip orbit between steady rotation and the
    stick-slip orbit (None where there is none: outside the bistable window)."""
    pt = pt or _flow.point(cfg)
    y_eq = pt.equilibrium()
    try:
        y_ss, mode = _simulated_guess(cfg, pt)
    except ConfigError:
        return None
    if y_eq is None or y_eq[pt.eng.SPEED] <= 0:
        return None
    y_ss = pt.flow(y_ss, mode, pt.eng.SEC_MAX, 1)[0]
    for f in np.linspace(0.05, 0.95, tries):
        guess = y_eq + f * (y_ss - y_eq)
        try:
            y, _ = newton(pt, guess, 1, sec=pt.eng.SEC_MAX_SLIP)
            _, out, _ = pt.flow(y, 1, pt.eng.SEC_MAX_SLIP, 1)
        except (_flow.ReturnFailed, np.linalg.LinAlgError):
            continue
        amp = out[pt.eng.FL_MAX] - out[pt.eng.FL_MIN]
        if out[pt.eng.FL_MIN] > 0.0 and amp > 1e-6 * pt.sc[pt.eng.SPEED]:
            return y, float(out[pt.eng.FL_T])
    return None


def _trajectory(pt, y, T, n=400):
    e = pt.eng
    t = np.linspace(0.0, T, n)
    oy, oo, om = np.empty((n, e.NS)), np.empty((n, e.NOUT)), np.empty((n, e.NC))
    G = np.zeros(L.NG)
    G[L.G_RTOL], G[L.G_SSTOL], G[L.G_MAXSTEPS], G[L.G_TEND] = pt.rtol, 1e-9, 1e8, T
    R = np.empty(e.NR)
    e.integrate(pt.P, pt.tw, pt.tT, y.copy(), 1, G, t, oy, oo, om, R)
    return oy


def basins(cfg, x, y):
    """Regime reached from each initial state of a grid ``x = (state, values)``, ``y = (state,
    values)`` (values SI, a ``"START:STOP:NUM"`` spec with units, or a list), the model's other
    states at steady rotation. Returns a dataset (``stickslip_kind = "basins"``) with ``regime``,
    ``status``, ``bit_speed_max``, ``stick_fraction`` on the grid and the unstable slip orbit (the
    separatrix, where it exists) along ``separatrix``."""
    from ..config import load_config
    from ..io import tag

    cfg = load_config(cfg)
    if getattr(cfg.spec, "delay_kernel", ""):  # a model with memory: each start with its pre-history
        from .basins_delay import delay_basins

        return delay_basins(cfg, x, y)
    states = model_of(cfg.params).states
    ix, vx, xs = _axis(cfg, states, x, "x")
    iy, vy, ys = _axis(cfg, states, y, "y")
    if ix == iy:
        raise ConfigError("y", "must be another state than x")
    pt = _flow.point(cfg)
    base = pt.equilibrium()
    base = np.zeros(pt.eng.NS) if base is None else base
    pt.eng.impose(pt.P, base)
    R = _runs(cfg, pt, base, ix, xs, iy, ys)
    dims = (vy.name, vx.name)
    d = decode(R)
    ds = xr.Dataset({"regime": (dims, d["regime"]), "status": (dims, d["status"]),
                     "bit_speed_max": (dims, d["bit_speed_max"], {"units": "rad/s"}),
                     "stick_fraction": (dims, d["stick_fraction"], {"units": "1"})},
                    coords={vx.name: (vx.name, xs, {"units": vx.units, "long_name": vx.long_name}),
                            vy.name: (vy.name, ys, {"units": vy.units, "long_name": vy.long_name})},
                    attrs={"title": f"basins of attraction over {vx.name} x {vy.name}", "x": vx.name, "y": vy.name})
    sep = unstable_slip_orbit(cfg, pt)
    if sep is not None:
        traj = _trajectory(pt, *sep)
        ds["separatrix_" + vx.name] = ("separatrix", traj[:, ix], {"units": vx.units})
        ds["separatrix_" + vy.name] = ("separatrix", traj[:, iy], {"units": vy.units})
        ds.attrs["separatrix_period"] = sep[1]
    return tag(ds, "basins")
