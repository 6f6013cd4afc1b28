"""The continuation diagram in the paper's style: stable branches solid, unstable dashed, special
points marked; optionally over a brute-force bifurcation result."""

from __future__ import annotations

import math

import numpy as np

__all__ = ["plot_continuation"]

RPM = 30.0 / math.pi
MARKERS = {"hopf": ("s", "C2", "Hopf"), "fold": ("D", "C1", "fold"), "grazing": ("^", "C3", "grazing"),
           "period_doubling": ("v", "C4", "period doubling"), "end": ("o", "C1", "branch end")}


def _runs(mask):
    """(start, stop) index ranges of equal values in a boolean array (stop inclusive of the joint)."""
    edges = np.flatnonzero(np.diff(mask.astype(int))) + 1
    bounds = np.concatenate([[0], edges, [len(mask)]])
    return [(a, min(b + 1, len(mask))) for a, b in zip(bounds[:-1], bounds[1:])]


def _branch_lines(ax, x, d, color):
    st = d["stable"].values.astype(bool)
    for a, b in _runs(st):
        ls = "-" if st[a] else "--"
        for var in ("bit_speed_max", "bit_speed_min"):
            ax.plot(x[a:b], d[var].values[a:b] * RPM, ls=ls, color=color, lw=1.4)


def plot_continuation(ds, ax=None, *, overlay=None, title=None):
    """Max and min bit speed of every branch against the varied key; returns the figure."""
    import matplotlib.pyplot as plt
    from matplotlib.lines import Line2D

    from ..sweep.values import display_units

    if ax is None:
        fig, ax = plt.subplots(figsize=(7.5, 4.8), constrained_layout=True)
    else:
        fig = ax.figure
    key = ds.attrs["parameter"]
    unit, factor = display_units(ds.attrs.get("dimension", ""), ds[key].values)
    if overlay is not None:
        from .sweeps import plot_bifurcation

        plot_bifurcation(overlay, ax=ax, legend=False)
    handles = []
    for b in np.unique(ds.branch.values):
        d = ds.isel(point=np.flatnonzero(ds.branch.values == b))
        color = "k" if d.kind.values[0] == "equilibrium" else ("C0" if d.stick_fraction.values.max() > 0 else "C3")
        _branch_lines(ax, d[key].values * factor, d, color)
    for kind in np.unique(ds.special_kind.values):
        m, c, label = MARKERS.get(str(kind), ("o", "C5", str(kind)))
        sel = ds.special_kind.values == kind
        for v, b in zip(ds.special_value.values[sel], ds.special_branch.values[sel]):
            d = ds.isel(point=np.flatnonzero(ds.branch.values == b))
            i = int(np.argmin(np.abs(d[key].values - v)))
            for var in ("bit_speed_max", "bit_speed_min"):
                ax.plot(v * factor, d[var].values[i] * RPM, m, color=c, ms=7, mec="k", zorder=6)
        handles.append(Line2D([], [], ls="", marker=m, color=c, mec="k", label=label))
    handles = [Line2D([], [], color="k", label="steady rotation"),
               Line2D([], [], color="C3", label="slip orbit (max, min)"),
               Line2D([], [], color="C0", label="stick-slip orbit (max, min)"),
               Line2D([], [], color="0.4", ls="--", label="unstable")] + handles
    ax.axhline(0.0, color="0.3", lw=0.6)
    ax.set_xlabel(f"{key} ({unit})" if unit else key)
    ax.set_ylabel("bit speed (rpm)")
    ax.set_title(title or f"Continuation: bit speed vs {key}")
    ax.grid(alpha=0.3)
    ax.legend(handles=handles, fontsize=8, loc="upper left", framealpha=0.9)
    return fig


def plot_basins(ds, ax=None, *, title=None):
    """Regime reached from each initial state, with the separatrix (the unstable slip orbit)."""
    import matplotlib.pyplot as plt
    from matplotlib.colors import ListedColormap
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    from .sweeps import REGIME_COLORS

    if ax is None:
        fig, ax = plt.subplots(figsize=(6.8, 5.0), constrained_layout=True)
    else:
        fig = ax.figure
    xn, yn = ds.attrs["x"], ds.attrs["y"]
    names = list(REGIME_COLORS)
    codes = np.vectorize(lambda r: names.index(r) if r in names else names.index("unknown"))(ds.regime.values)
    fx, fy = (RPM if ds[n].attrs.get("units") == "rad/s" else 1.0 for n in (xn, yn))
    ax.pcolormesh(ds[xn].values * fx, ds[yn].values * fy, codes, cmap=ListedColormap(list(REGIME_COLORS.values())),
                  vmin=-0.5, vmax=len(names) - 0.5, shading="nearest")
    handles = [Patch(color=REGIME_COLORS[r], label=r) for r in names if (ds.regime.values == r).any()]
    if f"separatrix_{xn}" in ds:
        ax.plot(ds[f"separatrix_{xn}"].values * fx, ds[f"separatrix_{yn}"].values * fy, "k--", lw=1.6)
        handles.append(Line2D([], [], color="k", ls="--", label="unstable slip orbit (separatrix)"))
    ux, uy = ("rpm" if f == RPM else ds[n].attrs.get("units", "") for f, n in ((fx, xn), (fy, yn)))
    ax.set_xlabel(f"initial {xn} ({ux})")
    ax.set_ylabel(f"initial {yn} ({uy})")
    ax.set_title(title or "Basins of attraction")
    ax.legend(handles=handles, fontsize=8, loc="upper right", framealpha=0.9)
    return fig


def overlay_window(ax, win, x_factor=RPM, y_factor=1e-3):
    """Draw a :func:`~stickslip.orbits.window.bistable_window` result on a map's axes."""
    yk = list(win.coords)[0]
    yv = win[yk].values * y_factor
    ax.plot(win.hopf.values * x_factor, yv, "-s", color="C2", ms=4, lw=1.6, label="Hopf (steady rotation stable to the right)")
    ax.plot(win.stick_slip_end.values * x_factor, yv, "-D", color="C1", ms=4, lw=1.6,
            label="end of stick-slip (fold)")
    return ax


def overlay_curves(ax, curves, x_factor=RPM, y_factor=1e-3):
    """Draw a :func:`~stickslip.orbits.curves.window_curves` result (two-parameter continuation of
    the Hopf and grazing points) on a map's axes, as lines."""
    key, ykey = curves.attrs["parameter"], curves.attrs["y"]
    style = {"hopf": ("C2", "Hopf curve (two-parameter continuation)"),
             "grazing": ("C3", "grazing curve: stick-slip exists to the left")}
    for kind, (color, label) in style.items():
        sel = curves.curve.values == kind
        if sel.any():
            ax.plot(curves[key].values[sel] * x_factor, curves[ykey].values[sel] * y_factor, "-", color=color,
                    lw=2.2, alpha=0.8, label=label)
    return ax
