"""The mud-log figure of a log analysis: depth down; tracks for RPM, torque, WOB and severity, the
stick-slip intervals shaded, a predicted-vs-observed track per stand, and the stands' operating
windows (RPM × WOB, the log's point marked) when the model was run."""

from __future__ import annotations

import json

import numpy as np

from ..units import RPM_PER_RAD_S as RPM

__all__ = ["plot_log_analysis"]

_REGIME_COLOURS = {0: "0.85", 1: "tab:green", 2: "tab:orange", 3: "tab:red"}


def _runs(mask):
    m = np.concatenate([[False], mask, [False]]).astype(np.int8)
    d = np.diff(m)
    return list(zip(np.flatnonzero(d == 1), np.flatnonzero(d == -1) - 1))


def plot_log_analysis(ds, *, max_windows=4):
    """The figure (see the module docstring); on-bottom drilling samples against hole depth (a log
    without on-bottom drilling: every sample against bit depth), in the
    display units in use (:mod:`stickslip.display`: m, kN, kN·m or ft, klbf, kft·lbf)."""
    import matplotlib.pyplot as plt

    from .. import display

    (lu, lf), (fu, ff), (tu, tf) = (display.unit(q) for q in ("length", "force", "torque"))

    names = json.loads(ds.attrs.get("regime_names", '["n/a", "steady", "oscillating", "stick-slip"]'))
    windows = "window_regime" in ds and ds.sizes.get("stand", 0) > 0
    n_win = min(ds.sizes.get("stand", 0), max_windows) if windows else 0
    fig = plt.figure(figsize=(13, 8.5 if n_win else 7), constrained_layout=True)
    grid = fig.add_gridspec(2 if n_win else 1, 5, height_ratios=[3, 1.2] if n_win else [1])
    tracks = [fig.add_subplot(grid[0, 0])]
    tracks += [fig.add_subplot(grid[0, i], sharey=tracks[0]) for i in range(1, 5)]
    drill = ds["activity"].values == 1
    depth, against = ds["hole_depth"].values * lf, "hole depth"
    if not drill.any():  # no on-bottom drilling (a trip, a workover): every sample, at the bit
        depth, against = ds["bit_depth"].values * lf, "bit depth"
        drill = np.isfinite(depth)
    d = depth[drill]
    _track(tracks[0], d, [(ds["surface_rpm"].values[drill] * RPM, "surface", "k")]
           + [(ds[v].values[drill] * RPM, label, c) for v, label, c in
              (("downhole_rpm", "downhole", "tab:blue"), ("bit_speed_estimate", "bit, estimated", "tab:purple"))
              if v in ds], "RPM (rpm)")
    _track(tracks[1], d, [(ds["surface_torque"].values[drill] * tf, "surface", "k")], f"torque ({tu})")
    _track(tracks[2], d, [(ds["wob"].values[drill] * ff, "WOB", "k")], f"WOB ({fu})")
    sev = [(ds[v].values[drill], label, c) for v, label, c in
           (("severity_bit_speed", "(max−min)/(2·mean) bit speed (ours)", "tab:red"),
            ("severity_operator_torque", "(max−min)/mean surface torque (operator)", "k"),
            ("severity_operator_downhole_rpm", "(max−min)/mean downhole RPM (operator)", "tab:blue")) if v in ds]
    _track(tracks[3], d, sev, "severity (1)")
    _shade(tracks[:4], d, ds["regime"].values[drill] == 3)
    _verdicts(tracks[4], ds, names, lf)
    tracks[0].invert_yaxis()
    tracks[0].set_ylabel(f"{against} ({lu})")
    for ax in tracks[1:]:
        ax.tick_params(labelleft=False)
    what = "on-bottom drilling" if against == "hole depth" else "no on-bottom drilling: every sample at its bit depth"
    fig.suptitle(f"{ds.attrs.get('source', 'log')}: {what} ({int(drill.sum())} samples); stick-slip windows shaded")
    for i in range(n_win):
        _window(fig.add_subplot(grid[1, i]), ds, i, names, (lu, lf), (fu, ff))
    return fig


def _track(ax, depth, series, label):
    for values, name, colour in series:
        ax.plot(values, depth, ".", ms=1.5, color=colour, label=name)
    ax.set_xlabel(label)
    ax.grid(alpha=0.3)
    if len(series) > 1 or label.startswith("severity"):
        ax.legend(fontsize=7, loc="lower right", markerscale=5)


def _shade(axes, depth, stick):
    order = np.argsort(depth)
    d, s = depth[order], stick[order]
    for a, b in _runs(s):
        for ax in axes:
            ax.axhspan(d[a], d[b], color="tab:red", alpha=0.12, lw=0)


def _verdicts(ax, ds, names, lf):
    ax.set_xlim(0, 2)
    ax.set_xticks([0.5, 1.5], ["observed", "predicted"] if "predicted_regime" in ds else ["observed", ""])
    ax.set_xlabel("regime per stand")
    for i in range(ds.sizes.get("stand", 0)):
        top, bottom = float(ds["stand_depth_top"].values[i]) * lf, float(ds["stand_depth_bottom"].values[i]) * lf
        obs = int(ds["stand_regime"].values[i])
        ax.axhspan(top, bottom, xmin=0, xmax=0.5, color=_REGIME_COLOURS[obs])
        text = f"{names[obs]}\n{float(ds['stand_severity_bit_speed'].values[i]):.2f}" if "stand_severity_bit_speed" in ds \
            else names[obs]
        ax.text(0.5, 0.5 * (top + bottom), text, ha="center", va="center", fontsize=7)
        if "predicted_regime" in ds:
            pred = int(ds["predicted_regime"].values[i])
            ax.axhspan(top, bottom, xmin=0.5, xmax=1, color=_REGIME_COLOURS[pred])
            ax.text(1.5, 0.5 * (top + bottom), f"{names[pred]}\n{float(ds['predicted_severity'].values[i]):.2f}",
                    ha="center", va="center", fontsize=7)


def _window(ax, ds, i, names, length, force):
    from matplotlib.colors import ListedColormap

    (lu, lf), (fu, ff) = length, force
    x, y = ds["window_rpm"].values[i] * RPM, ds["window_wob"].values[i] * ff
    cmap = ListedColormap([_REGIME_COLOURS[k] for k in range(4)])
    ax.pcolormesh(x, y, ds["window_regime"].values[i].T, cmap=cmap, vmin=-0.5, vmax=3.5, shading="nearest")
    ax.plot(float(ds["stand_rpm"].values[i]) * RPM, float(ds["stand_wob"].values[i]) * ff, "k*", ms=12,
            label="the log")
    ax.set_xlabel("surface RPM (rpm)")
    ax.set_ylabel(f"WOB ({fu})")
    ax.set_title(f"stand {i + 1}, {float(ds['stand_depth_bottom'].values[i]) * lf:.0f} {lu}", fontsize=9)
    if i == 0:
        from matplotlib.patches import Patch

        ax.legend(handles=[Patch(color=_REGIME_COLOURS[k], label=names[k]) for k in (1, 2, 3)]
                  + ax.get_legend_handles_labels()[0], fontsize=6, loc="upper right")
