"""Stick-slip maps: regime and severity over two config keys (the operating window RPM × WOB).

A map is a 2-D grid sweep (see :mod:`.bifurcation`, whose engine it shares). With ``initial="both"``
the grid is swept up and down along the x key by continuation (each point starts from the final state
of its neighbour), and the points where the two branches differ are marked ``bistable``: there
steady rotation and stick-slip coexist, and which one the rig settles in depends on its history.
"""

from __future__ import annotations

from .bifurcation import grid_sweep

__all__ = ["DEFAULT_X", "DEFAULT_Y", "stick_slip_map"]

DEFAULT_X = "top_drive.speed"
DEFAULT_Y = "bit.wob"


def stick_slip_map(config, x=(DEFAULT_X, "20rpm:200rpm:19"), y=(DEFAULT_Y, "40kN:200kN:9"), initial="rest", *,
                   along="x", block_size=None, max_time=None, output=None, store=None, resume=False,
                   scheduler=None, progress=None, first=None):
    """Regime and severity map over two config keys (RPM × WOB by default).

    Parameters
    ----------
    config : Config, dict or path
        The base config.
    x, y : (key, values)
        The two swept keys and their values: SI numbers, unit strings, or ``"START:STOP:NUM"``
        specs (``("top_drive.speed", "20rpm:200rpm:19")``, ``("bit.wob", "40kN:200kN:9")``).
    initial : {"rest", "up", "down", "both"}
        As in :func:`stickslip.bifurcation`; continuation runs along ``along`` (default the x key)
        for each value of the other key.

    Other keyword-only parameters as :func:`stickslip.bifurcation` (``max_time``, ``output``,
    ``store``, ``resume``, ``scheduler``, ``block_size``, ``progress``, ``first``), plus ``along``
    ("x" or "y").

    Returns
    -------
    xarray.Dataset
        Dimensions ``x key``, ``y key`` (and ``branch`` with ``both``), the variables of
        :func:`stickslip.bifurcation`, and with ``both`` the boolean ``bistable`` (x, y).
    """
    from ..errors import ConfigError

    axes = []
    for name, spec in (("--x", x), ("--y", y)):
        if not (isinstance(spec, (tuple, list)) and len(spec) == 2):
            raise ConfigError(name.lstrip("-"), f"expected (key, values), got {spec!r}")
        axes.append((spec[0], spec[1], name))
    if along not in ("x", "y"):
        raise ConfigError("along", f"must be 'x' or 'y', got {along!r}")
    return grid_sweep(config, axes, initial, along=0 if along == "x" else 1, block_size=block_size,
                      max_time=max_time, output=output, store=store, resume=resume, scheduler=scheduler,
                      progress=progress, kind="map", first=first)
