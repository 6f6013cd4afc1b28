"""Torque-and-drag and survey figures: tension, normal force and torque against depth, and the
well's plan (east–north) and section (horizontal departure–TVD) views."""

from __future__ import annotations

import numpy as np

from ..display import display_units

__all__ = ["plot_torque_drag", "plot_survey"]

COLOURS = {"rotating": "C0", "pick_up": "C3", "slack_off": "C2", "rotating_on_bottom": "C1", "break_off": "C4"}


def _path_views(ax_plan, ax_sec, north, east, tvd, u):
    L = u["length"]
    ax_plan.plot(east / L[0], north / L[0], "k-")
    ax_plan.plot([0], [0], "ko", ms=4)
    ax_plan.set_xlabel(f"east ({L[1]})")
    ax_plan.set_ylabel(f"north ({L[1]})")
    ax_plan.set_title("plan")
    ax_plan.set_aspect("equal", adjustable="datalim")
    dep = np.concatenate([[0.0], np.cumsum(np.hypot(np.diff(north), np.diff(east)))])
    ax_sec.plot(dep / L[0], tvd / L[0], "k-")
    ax_sec.invert_yaxis()
    ax_sec.set_xlabel(f"horizontal departure along the path ({L[1]})")
    ax_sec.set_ylabel(f"TVD ({L[1]})")
    ax_sec.set_title("section")
    ax_sec.set_aspect("equal", adjustable="datalim")


def plot_torque_drag(ds, *, units=None):
    """Tension, normal force per length and torque against measured depth for each operation, and
    the plan and section views of the well; ``units`` "si" (m, kN, kN·m) or "field" (ft, klbf,
    kft·lbf); default: the system in use (:func:`stickslip.display.use`). Returns the figure."""
    import matplotlib.pyplot as plt

    u = display_units(units)
    fig, axes = plt.subplots(1, 5, figsize=(17, 5.2), constrained_layout=True,
                             gridspec_kw={"width_ratios": [1, 1, 1, 1.1, 1.1]})
    ops = [str(o) for o in np.atleast_1d(ds["operation"].values)]
    d = ds if "operation" in ds.dims else ds.expand_dims("operation")
    L = u["length"]
    depth = ds.depth.values / L[0]
    for name, ax, (scale, unit), label in (("tension", axes[0], u["force"], "tension"),
                                           ("normal_force", axes[1], u["force_per_length"], "normal force"),
                                           ("torque", axes[2], u["torque"], "torque")):
        for i, op in enumerate(ops):
            ax.plot(d[name].values[i] / scale, depth, color=COLOURS.get(op), label=op.replace("_", " "))
        ax.set_xlabel(f"{label} ({unit})")
        ax.set_ylim(depth[-1], 0)
        ax.grid(alpha=0.3)
        ax.axhline(float(ds.attrs.get("casing_shoe", 0.0)) / L[0], color="0.5", ls=":", lw=0.8)
    axes[0].axvline(0, color="0.6", lw=0.6)
    axes[0].set_ylabel(f"measured depth ({L[1]})")
    axes[0].legend(fontsize=8, loc="lower left")
    _path_views(axes[3], axes[4], ds.north.values, ds.east.values, ds.tvd.values, u)
    F, M = u["force"], u["torque"]
    lines = [f"{op.replace('_', ' ')}: hook load {float(d.hookload.values[i]) / F[0]:.4g} {F[1]}, surface torque "
             f"{float(d.surface_torque.values[i]) / M[0]:.4g} {M[1]}" for i, op in enumerate(ops)]
    fig.suptitle("torque and drag (soft string): " + "; ".join(lines[:3]) + ("\n" + "; ".join(lines[3:]) if len(lines) > 3 else ""),
                 fontsize=9)
    return fig


def plot_survey(ds, *, units=None):
    """Plan and section views of a survey dataset, with its dogleg severity against depth."""
    import matplotlib.pyplot as plt

    u = display_units(units)
    fig, axes = plt.subplots(1, 3, figsize=(13, 4.5), constrained_layout=True)
    _path_views(axes[0], axes[1], ds.north.values, ds.east.values, ds.tvd.values, u)
    L = u["length"]
    axes[2].plot(np.degrees(ds.dogleg_severity.values), ds.md.values / L[0], "k.-")
    axes[2].set_ylim(ds.md.values[-1] / L[0], 0)
    axes[2].set_xlabel("dogleg severity (°/30 m)")
    axes[2].set_ylabel(f"measured depth ({L[1]})")
    fig.suptitle(f"survey {ds.attrs.get('source', '')} (minimum curvature)", fontsize=9)
    return fig
