"""Depth–time picture of a string's run: speed (or torque) along the string against time, so that the
torsional waves show as the diagonals they run along."""

from __future__ import annotations

from ..units import RPM_PER_RAD_S as RPM

__all__ = ["plot_depth_time"]


def plot_depth_time(ds, *, variable="string_speed", window=None, ax=None):
    """Colour map of ``string_speed`` (rpm) or ``string_torque`` (kN·m) over time (x) and measured
    depth (y, downwards), with the wave's travel time Σ L/c marked; returns the figure."""
    import matplotlib.pyplot as plt

    if variable not in ("string_speed", "string_torque"):
        raise ValueError(f"variable must be string_speed or string_torque, got {variable!r}")
    d = ds if window is None else ds.sel(time=slice(*window))
    scale, label = (RPM, "speed (rpm)") if variable == "string_speed" else (1e-3, "torque (kN·m)")
    if ax is None:
        fig, ax = plt.subplots(figsize=(9, 4.5), constrained_layout=True)
    else:
        fig = ax.figure
    z = d[variable].values.T * scale
    mesh = ax.pcolormesh(d.time.values, d.depth.values, z, shading="auto", cmap="viridis", rasterized=True)
    ax.invert_yaxis()
    ax.set_xlabel("time (s)")
    ax.set_ylabel("measured depth (m)")
    fig.colorbar(mesh, ax=ax, label=label)
    tw = ds.attrs.get("wave_time")
    if tw:
        t0 = float(d.time.values[0])
        L = float(d.depth.values[-1])
        ax.plot([t0, t0 + tw, t0 + 2 * tw], [0, L, 0], "w--", lw=0.8, label=f"Σ L/c = {tw:.3g} s, down and back")
        ax.legend(loc="lower right", fontsize=8)
    ax.set_title(f"{label.split(' ')[0]} along the string ({ds.attrs.get('elements', '?')} elements)")
    return fig
