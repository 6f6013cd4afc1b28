"""Depth–time picture of a string's run: speed (or torque) along the string against time, so that the
torsional waves show as the diagonals they run along."""

from __future__ import annotations

import numpy as np

from ..units import RPM_PER_RAD_S as RPM

__all__ = ["plot_depth_time"]


def plot_depth_time(ds, *, variable="string_speed", window=None):
    """Colour map of ``string_speed`` (rpm), ``string_torque`` (kN·m), or of an axial run's
    ``axial_speed`` (m/s) or ``tension`` (kN) over time (x) and measured depth (y, downwards): the
    whole run (or ``window``), and beside it its first five travel times Σ L/c (the axial wave's
    for the axial variables), where the wave from the top runs down and back along the dashed line;
    returns the figure."""
    import matplotlib.pyplot as plt

    from .. import display

    tq, tf = display.unit("torque")
    fu, ff = display.unit("force")
    lu, lf = display.unit("length")
    units = {"string_speed": (RPM, "speed (rpm)"), "string_torque": (tf, f"torque ({tq})"),
             "axial_speed": (lf, f"axial speed ({lu}/s)"), "tension": (ff, f"tension ({fu})")}
    if variable not in units:
        raise ValueError(f"variable must be one of {', '.join(units)}, got {variable!r}")
    axial = variable in ("axial_speed", "tension")
    tw = float(ds.attrs.get("axial_wave_time" if axial else "wave_time") or 0.0)
    t0 = float(ds.time.values[0])
    zoom = tw > 0 and float(ds.time.values[-1]) - t0 > 10 * tw
    fig, axes = plt.subplots(1, 2 if zoom else 1, figsize=(12 if zoom else 9, 4.5), constrained_layout=True,
                             squeeze=False, gridspec_kw={"width_ratios": [2, 1]} if zoom else None)
    scale, label = units[variable]
    spans = [window] + ([(t0, t0 + 5 * tw)] if zoom else [])
    whole = (ds if window is None else ds.sel(time=slice(*window)))[variable].values * scale
    lim = dict(vmin=float(np.nanmin(whole)), vmax=float(np.nanmax(whole)))
    for ax, span in zip(axes[0], spans):
        d = ds if span is None else ds.sel(time=slice(*span))
        mesh = ax.pcolormesh(d.time.values, d.depth.values * lf, d[variable].values.T * scale, shading="auto",
                             cmap="viridis", rasterized=True, **lim)
        ax.set_ylim(float(d.depth.values[-1]) * lf, 0.0)
        ax.set_xlabel("time (s)")
        ax.set_ylabel(f"measured depth ({lu})")
        if tw > 0 and span is not None:
            L = float(d.depth.values[-1]) * lf
            ax.plot([span[0] + q * tw for q in range(5)], [0, L, 0, L, 0], "w--", lw=0.8,
                    label=f"Σ L/c = {tw:.3g} s, down and back")
            ax.legend(loc="lower right", fontsize=8)
    fig.colorbar(mesh, ax=axes[0].tolist(), label=label)
    name = label.rsplit(" ", 1)[0]
    axes[0, 0].set_title(f"{name} along the string ({ds.attrs.get('elements', '?')} elements)")
    if zoom:
        axes[0, 1].set_title(f"the first {5 * tw:.2g} s: the wave from the top")
    return fig
