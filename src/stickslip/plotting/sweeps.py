"""Plots of sweeps: bifurcation diagrams (the paper's Fig. 5 style) and stick-slip maps.

Axes in engineer's units (rpm, kN, kN·m; N and N·m for a laboratory rig), converted here at the
edge from the datasets' SI coordinates.
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["BRANCH_STYLE", "REGIME_COLORS", "axis_label", "plot_bifurcation", "plot_map"]

RPM = 30.0 / math.pi
#: regime -> fill colour of a map cell
REGIME_COLORS = {
    "steady": "#b8e0a8",
    "stick-slip": "#f4a582",
    "oscillating": "#fde28b",
    "stuck": "#7f7f7f",
    "unknown": "#ffffff",
    "bit bounce": "#b2182b",  # (bit–rock models: the bit lifts off)
}
#: branch -> (colour, marker size, label)
BRANCH_STYLE = {
    "rest": ("k", 22, "from rest"),
    "up": ("C0", 34, "sweep up"),
    "down": ("C3", 11, "sweep down"),
}


def _coord_info(ds, dim):
    from ..sweep.bifurcation import KEY_NAMES
    from ..sweep.values import display_units

    c = ds[dim]
    phys = c.attrs.get("dimension", "")
    label, factor = display_units(phys, c.values) if phys else (c.attrs.get("units", ""), 1.0)
    name = c.attrs.get("long_name", KEY_NAMES.get(dim, dim))
    return c.values * factor, name, label


def axis_label(ds, dim) -> str:
    """``"surface speed (rpm)"``, ``"weight on bit (kN)"``, … for a swept dimension."""
    _, name, label = _coord_info(ds, dim)
    return f"{name} ({label})" if label else name


def _swept_dims(ds):
    return [d for d in ds["regime"].dims if d != "branch"]


def _branches(ds):
    if "branch" in ds.dims:
        return [str(b) for b in ds["branch"].values]
    ini = ds.attrs.get("initial", "rest")
    return [ini if ini in BRANCH_STYLE else "rest"]


def _sel(ds, branch):
    return ds.sel(branch=branch) if "branch" in ds.dims else ds


def _cell_edges(x):
    """Edges of cells centred on sorted points ``x`` (half-way between neighbours)."""
    x = np.asarray(x, float)
    if x.size == 1:
        d = abs(x[0]) * 0.05 or 0.5
        return np.array([x[0] - d, x[0] + d])
    mid = 0.5 * (x[1:] + x[:-1])
    return np.concatenate([[x[0] - (mid[0] - x[0])], mid, [x[-1] + (x[-1] - mid[-1])]])


def plot_bifurcation(ds, ax=None, *, title=None, legend=True, identity=None):
    """Bifurcation diagram: max and min steady bit speed (dots) against the swept key.

    One colour per branch (from rest: black; sweep up: blue; sweep down: red, smaller dots drawn on
    top, so where the branches agree the red dot sits inside the blue one). Ranges where the up and
    down sweeps differ are shaded grey ("bistable"); points that did not converge are drawn as
    crosses. For a sweep of the surface speed, the dashed line is bit speed = surface speed.

    Returns the figure.
    """
    import matplotlib.pyplot as plt
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    dims = _swept_dims(ds)
    if len(dims) != 1:
        raise ValueError(f"plot_bifurcation needs a 1-D sweep, got dimensions {dims}")
    dim = dims[0]
    if ax is None:
        fig, ax = plt.subplots(figsize=(7.5, 4.8), constrained_layout=True)
    else:
        fig = ax.figure
    x, name, xunit = _coord_info(ds, dim)
    handles = []
    if "bistable" in ds:
        order = np.argsort(x)
        xs, m = x[order], ds["bistable"].values[order].astype(bool)
        edges = _cell_edges(xs)
        first = True
        for i in np.flatnonzero(m):
            ax.axvspan(edges[i], edges[i + 1], color="0.88", lw=0, zorder=0)
            first = False
        if not first:
            handles.append(Patch(color="0.88", label="bistable (up ≠ down)"))
    if identity is None:
        identity = dim == "top_drive.speed"
    if identity:
        lo, hi = float(np.nanmin(x)), float(np.nanmax(x))
        ax.plot([lo, hi], [lo, hi], ls="--", lw=0.8, color="0.5", zorder=1)
        handles.append(Line2D([], [], ls="--", lw=0.8, color="0.5", label="bit speed = surface speed"))
    bad_any = False
    for br in _branches(ds):
        d = _sel(ds, br)
        color, size, label = BRANCH_STYLE[br]
        ok = d["status"].values == "converged"
        bad_any |= bool((~ok).any())
        for var, marker in (("bit_speed_max", "o"), ("bit_speed_min", "o")):
            y = d[var].values * RPM
            ax.scatter(x[ok], y[ok], s=size, color=color, marker=marker, lw=0, zorder=3 if br != "down" else 4)
            ax.scatter(x[~ok], y[~ok], s=size * 1.3, color=color, marker="x", lw=1.0, zorder=4)
        handles.append(Line2D([], [], ls="", marker="o", ms=math.sqrt(size) + 1, color=color,
                              label=f"{label}: max and min"))
    if bad_any:
        handles.append(Line2D([], [], ls="", marker="x", color="0.3", label="not converged / failed"))
    ax.axhline(0.0, color="0.3", lw=0.6, zorder=1)
    ax.set_xlabel(f"{name} ({xunit})" if xunit else name)
    ax.set_ylabel("bit speed after transients (rpm)")
    ax.set_title(title or f"Bifurcation diagram: bit speed vs {name}")
    ax.grid(alpha=0.3)
    if legend:
        ax.legend(handles=handles, fontsize=8, loc="upper left", framealpha=0.9)
    return fig


def plot_map(ds, ax=None, *, branch=None, title=None, levels=None, legend=True):
    """Stick-slip map over two keys: regime colours, severity contours, bistable hatching.

    With a ``both`` map the cells are coloured by the ``branch`` given (default ``"up"``: the
    state reached coming from low values of the continuation key) and the cells where the up and
    down sweeps differ are hatched. Severity contours (``levels``, default chosen from the data)
    are drawn over the stick-slip and oscillating cells only. Returns the figure.
    """
    import matplotlib.pyplot as plt
    from matplotlib.colors import ListedColormap
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch, Rectangle

    if "bounce_fraction" in ds and "top_drive.speed" in ds.dims and len(ds.dims) == 2:
        from .bit_rock import plot_bit_rock_map  # a bit–rock model: stick and bounce, stability boundary

        return plot_bit_rock_map(ds, ax=ax)
    dims = _swept_dims(ds)
    if len(dims) != 2:
        raise ValueError(f"plot_map needs a 2-D sweep, got dimensions {dims}")
    xd, yd = dims
    if branch is None:
        branch = "up" if "branch" in ds.dims else None
    d = _sel(ds, branch) if branch else ds
    d = d.transpose(yd, xd)
    if ax is None:
        fig, ax = plt.subplots(figsize=(9, 5.4), constrained_layout=True)
    else:
        fig = ax.figure
    x, xname, xunit = _coord_info(ds, xd)
    y, yname, yunit = _coord_info(ds, yd)
    ox, oy = np.argsort(x), np.argsort(y)
    x, y = x[ox], y[oy]
    d = d.isel({xd: ox, yd: oy})
    regimes = list(REGIME_COLORS)
    codes = np.vectorize(lambda r: regimes.index(r) if r in regimes else regimes.index("unknown"))(d["regime"].values)
    cmap = ListedColormap([REGIME_COLORS[r] for r in regimes])
    xe, ye = _cell_edges(x), _cell_edges(y)
    ax.pcolormesh(xe, ye, codes, cmap=cmap, vmin=-0.5, vmax=len(regimes) - 0.5, shading="flat")
    handles = [Patch(facecolor=REGIME_COLORS[r], edgecolor="0.5", label=r) for r in regimes
               if (d["regime"].values == r).any()]
    sev = d["severity"].values.astype(float)
    sev = np.where(np.isin(d["regime"].values, ["stick-slip", "oscillating"]), sev, np.nan)
    if np.isfinite(sev).sum() >= 4 and len(x) >= 2 and len(y) >= 2:
        cand = levels if levels is not None else (0.25, 0.5, 1.0, 1.25, 1.5, 2.0, 3.0, 5.0, 10.0)
        lv = [lv for lv in cand if np.nanmin(sev) < lv < np.nanmax(sev)]
        if lv:
            cs = ax.contour(x, y, sev, levels=lv, colors="k", linewidths=0.8)
            # one label per level, half-way along its longest line (readable, away from the edges)
            spots = []
            for segs in cs.allsegs:
                if segs:
                    seg = max(segs, key=len)
                    spots.append(tuple(seg[len(seg) // 2]))
            ax.clabel(cs, fmt="%g", fontsize=7, manual=spots)
            handles.append(Line2D([], [], color="k", lw=0.8, label="severity (max − min)/(2 mean)"))
    if "bistable" in ds:
        bi = ds["bistable"].transpose(yd, xd).isel({xd: ox, yd: oy}).values.astype(bool)
        for j, i in zip(*np.nonzero(bi)):
            ax.add_patch(Rectangle((xe[i], ye[j]), xe[i + 1] - xe[i], ye[j + 1] - ye[j], fill=False,
                                   hatch="///", edgecolor="0.15", lw=0))
        if bi.any():
            handles.append(Patch(facecolor="none", edgecolor="0.15", hatch="///", label="bistable (up ≠ down)"))
    notc = d["status"].values != "converged"
    if notc.any():
        jj, ii = np.nonzero(notc)
        ax.plot(x[ii], y[jj], "x", color="0.2", ms=4, lw=0.8)
        handles.append(Line2D([], [], ls="", marker="x", color="0.2", label="not converged / failed"))
    ax.set_xlim(xe[0], xe[-1])
    ax.set_ylim(ye[0], ye[-1])
    ax.set_xlabel(f"{xname} ({xunit})" if xunit else xname)
    ax.set_ylabel(f"{yname} ({yunit})" if yunit else yname)
    what = f" (colours: {branch} sweep)" if branch in ("up", "down") and "branch" in ds.dims else ""
    ax.set_title(title or f"Stick-slip map{what}")
    if legend:
        ax.legend(handles=handles, fontsize=8, loc="center left", bbox_to_anchor=(1.01, 0.5), framealpha=0.95)
    return fig
