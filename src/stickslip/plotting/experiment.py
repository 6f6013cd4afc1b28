"""Plots of measured runs: analysis, identification overlay, experimental vs numerical diagrams.

Speeds in rpm, torques in N·m (the rig; ft·lbf with ``--units field``, :mod:`stickslip.display`). Each function takes ``ax=`` (one axes, or a sequence of
axes for the multi-panel figures) and returns the figure; matplotlib is imported inside.
"""

from __future__ import annotations

import math
from pathlib import Path

from ..units import RPM_PER_RAD_S as RPM

__all__ = ["plot_analysis", "plot_bifurcation_comparison", "plot_identification", "plot_output_fit",
           "plot_validation", "save_figure"]


def save_figure(fig, path, dpi=120) -> Path:
    """Save and close a figure (parent folders created); returns the path."""
    import matplotlib.pyplot as plt

    from ..io import save_figure as write_figure

    path = write_figure(fig, Path(path), dpi=dpi)
    plt.close(fig)
    return path


def _axes(ax, layout, figsize):
    import matplotlib.pyplot as plt

    if ax is not None:
        import numpy as np

        axes = list(np.ravel(np.asarray(ax, dtype=object)))
        if len(axes) != len({k for row in layout for k in row}):
            raise ValueError(f"ax: expected {len({k for row in layout for k in row})} axes, got {len(axes)}")
        return axes[0].figure, axes
    fig = plt.figure(figsize=figsize, constrained_layout=True)
    axes = fig.subplot_mosaic(layout)
    return fig, [axes[k] for k in sorted(axes)]


def plot_analysis(ds, window=None, *, stretches=None, metrics=None, curve=None, stick_tolerance=None, cutoff=None,
                  ax=None, title=None):
    """Analysis of a measured run: the record with its stuck stretches, the window's cycles and
    the torque–speed curve.

    Parameters
    ----------
    ds : xarray.Dataset
        The measured run.
    window : (float, float), optional
        The analysed window, s (default: the whole record).
    stretches : list of (t0, t1), optional
        Fully stuck stretches to shade (default: :func:`~stickslip.experiment.metrics.stuck_stretches`).
    metrics, curve : optional
        Precomputed :func:`measured_metrics` dict and :func:`friction_curve` dataset.
    ax : sequence of 3 axes, optional
        Record, window, torque–speed curve.

    Returns
    -------
    matplotlib.figure.Figure
    """
    import numpy as np

    from ..experiment.metrics import (
        friction_curve,
        measured_metrics,
        prepare,
        stuck_stretches,
    )

    opts = {"stick_tolerance": stick_tolerance, "cutoff": cutoff}
    tu, tf = _torque_unit()
    t = ds.time.values
    win = window or (float(t[0]), float(t[-1]))
    if stretches is None:
        stretches = stuck_stretches(ds, **opts)
    if metrics is None:
        metrics = measured_metrics(ds, win, **opts)
    if curve is None and "bit_torque" in ds:
        curve = friction_curve(ds, win, **opts)
    fig, (a0, a1, a2) = _axes(ax, [["A", "A"], ["B", "C"]], (11, 7.5))

    # (a) the record
    a0.plot(t, ds.bit_speed.values * RPM, lw=0.5, color="C0", label="bit speed")
    if "top_speed" in ds:
        a0.plot(t, ds.top_speed.values * RPM, lw=0.3, color="C1", alpha=0.45, label="top (motor) speed")
    for i, (s0, s1) in enumerate(stretches):
        a0.axvspan(s0, s1, color="C3", alpha=0.18, lw=0, label="fully stuck" if i == 0 else None)
    if window is not None:
        a0.axvspan(*win, color="C2", alpha=0.15, lw=0, label=f"window {win[0]:g}–{win[1]:g} s")
    a0.set_xlim(t[0], t[-1])
    a0.set_xlabel("time (s)")
    a0.set_ylabel("speed (rpm)")
    if "bit_torque" in ds:
        tw = a0.twinx()
        tw.plot(t, ds.bit_torque.values * tf, lw=0.4, color="0.35", alpha=0.6, label="torque on bit")
        tw.set_ylabel(f"torque on bit ({tu})")
        tw.set_ylim(0, max(1.0, float(np.nanmax(ds.bit_torque.values * tf))) * 2.6)
        h2, l2 = tw.get_legend_handles_labels()
    else:
        h2, l2 = [], []
    h1, l1 = a0.get_legend_handles_labels()
    a0.legend(h1 + h2, l1 + l2, loc="upper right", fontsize=8, ncol=5)
    top = float(np.nanmax(ds.bit_speed.values * RPM))
    a0.set_ylim(min(-10.0, float(np.nanmin(ds.bit_speed.values * RPM)) - 5), top * 1.3)
    stuck_txt = ", ".join(f"{s0:.1f}–{s1:.1f} s" for s0, s1 in stretches) or "none"
    a0.set_title(title or f"Measured run — fully stuck stretches: {stuck_txt}", fontsize=10)
    a0.grid(alpha=0.3)

    # (b) the window's cycles
    p = prepare(ds, win, **opts)
    show = (t >= win[0]) & (t <= min(win[1], win[0] + 2.0))
    a1.plot(t[show], ds.bit_speed.values[show] * RPM, color="C0", lw=1.2, label="bit speed")
    if "top_speed" in ds:
        a1.plot(t[show], ds.top_speed.values[show] * RPM, color="C1", lw=0.6, alpha=0.8, label="top speed")
    st = np.zeros(t.size, bool)
    idx = np.searchsorted(t, p.t)
    st[idx] = p.stuck
    a1.fill_between(t[show], 0, 1, where=st[show], transform=a1.get_xaxis_transform(), color="C3", alpha=0.25, lw=0,
                    label=f"stuck (|Ω| ≤ {p.tolerance * RPM:.3g} rpm)")
    a1.axhline(metrics["bit_speed_max"] * RPM, color="C0", ls=":", lw=1)
    a1.axhline(metrics["bit_speed_mean"] * RPM, color="C0", ls="--", lw=1)
    a1.set_xlabel("time (s)")
    a1.set_ylabel("speed (rpm)")
    per = f"period {metrics['period']:.3f} s, " if math.isfinite(metrics["period"]) else ""
    a1.set_title(f"Window: {metrics['regime']}, {per}peak {metrics['bit_speed_max'] * RPM:.0f} rpm (dotted), "
                 f"mean {metrics['bit_speed_mean'] * RPM:.0f} rpm (dashed),\nstick fraction "
                 f"{100 * metrics['stick_fraction']:.1f} %", fontsize=9)
    a1.legend(loc="upper right", fontsize=7)
    a1.grid(alpha=0.3)

    # (c) torque-speed curve
    if curve is not None:
        sel = (t >= win[0]) & (t <= win[1])
        a2.plot(ds.bit_speed.values[sel] * RPM, ds.bit_torque.values[sel] * tf, ".", ms=1, color="0.6", alpha=0.5,
                label="samples")
        ok = curve["count"].values > 0
        a2.errorbar(curve.speed.values[ok] * RPM, curve.torque_mean.values[ok] * tf, yerr=curve.torque_std.values[ok] * tf,
                    fmt="o-", ms=3, color="C0", lw=1.2, capsize=2, label="slip: binned mean ± std")
        bt = curve.breakaway_torque.values
        if bt.size:
            a2.plot(np.zeros(bt.size), bt * tf, "v", color="C3", ms=5,
                    label=f"breakaway torque (median {curve.attrs['breakaway_torque_median'] * tf:.2f} {tu})")
        a2.axhline(curve.attrs["slip_torque_dissipation"] * tf, color="C2", ls="--", lw=1,
                   label=f"dissipation-equivalent slip torque {curve.attrs['slip_torque_dissipation'] * tf:.2f} {tu}")
        a2.set_xlabel("bit speed (rpm)")
        a2.set_ylabel(f"torque on bit ({tu})")
        a2.set_title("Torque–speed (friction) curve of the window", fontsize=9)
        a2.legend(loc="lower left", fontsize=7)
        a2.grid(alpha=0.3)
    else:
        a2.set_axis_off()
    return fig


def plot_identification(result, *, ax=None, cycles=4, title=None):
    """Overlay of a fitted model on the measurement: bit speed over a few cycles, the mean cycle,
    and the torque–speed curve.

    Parameters
    ----------
    result : stickslip.experiment.identify.Identification
    ax : sequence of 3 axes, optional
    cycles : int
        Measured cycles shown in the time panel (the simulation aligned at a breakaway).
    """
    import numpy as np

    fig, (a0, a1, a2) = _axes(ax, [["A", "A"], ["B", "C"]], (11, 7.5))
    tu, tf = _torque_unit()
    sim = result.simulation
    mc, sc = result.measured_cycle, result.simulated_cycle
    meas_ds = result.measured_dataset
    # (a) time series aligned at the first breakaway of each
    t0m = mc["start"][0]
    period = float(np.mean(mc["period"]))
    span = cycles * period
    tm = meas_ds.time.values
    sm = (tm >= t0m) & (tm <= t0m + span)
    a0.plot(tm[sm] - t0m, meas_ds.bit_speed.values[sm] * RPM, color="k", lw=1.4, label="measured bit speed")
    if sc["n_cycles"]:
        t0s = sc["start"][0]
        ts = sim.time.values
        ss = (ts >= t0s) & (ts <= t0s + span)
        a0.plot(ts[ss] - t0s, sim.bit_speed.values[ss] * RPM, color="C3", lw=1.4, label="fitted model bit speed")
        if "top_speed" in sim:
            a0.plot(ts[ss] - t0s, sim.top_speed.values[ss] * RPM, color="C3", lw=0.8, ls="--", alpha=0.7,
                    label="fitted model top speed")
    if "top_speed" in meas_ds:
        a0.plot(tm[sm] - t0m, meas_ds.top_speed.values[sm] * RPM, color="0.4", lw=0.5, alpha=0.7,
                label="measured top speed")
    a0.set_xlabel("time from a breakaway (s)")
    a0.set_ylabel("speed (rpm)")
    m, s = result.measured, result.simulated
    pe = 100 * (s["period"] - m["period"]) / m["period"]
    pk = 100 * (s["bit_speed_max"] - m["bit_speed_max"]) / m["bit_speed_max"]
    a0.set_title(title or (f"Identification, window {result.window[0]:g}–{result.window[1]:g} s: period "
                           f"{m['period']:.3f} s measured / {s['period']:.3f} s model ({pe:+.1f} %), peak "
                           f"{m['bit_speed_max'] * RPM:.0f} / {s['bit_speed_max'] * RPM:.0f} rpm ({pk:+.1f} %)"),
                 fontsize=10)
    a0.legend(loc="upper right", fontsize=8, ncol=2)
    a0.grid(alpha=0.3)

    # (b) the mean cycle
    ph = mc["phase"]
    a1.fill_between(ph, (mc["waveform"] - mc["waveform_std"]) * RPM, (mc["waveform"] + mc["waveform_std"]) * RPM,
                    color="0.8", label="measured ± cycle-to-cycle std")
    a1.plot(ph, mc["waveform"] * RPM, color="k", lw=1.5, label=f"measured mean cycle ({mc['n_cycles']} cycles)")
    if sc["n_cycles"]:
        a1.plot(sc["phase"], sc["waveform"] * RPM, color="C3", lw=1.5, label="fitted model")
    a1.set_xlabel("phase in the cycle (0 = breakaway)")
    a1.set_ylabel("bit speed (rpm)")
    a1.set_title(f"Mean stick-slip cycle (waveform rms difference {result.waveform_rms * RPM:.0f} rpm)", fontsize=9)
    a1.legend(loc="upper left", fontsize=7)
    a1.grid(alpha=0.3)

    # (c) torque-speed curve
    curve = result.curve
    ok = curve["count"].values > 0
    w0, w1 = result.window
    sel = (tm >= w0) & (tm <= w1)
    if "bit_torque" in meas_ds:
        a2.plot(meas_ds.bit_speed.values[sel] * RPM, meas_ds.bit_torque.values[sel] * tf, ".", ms=1, color="0.65",
                alpha=0.5, label="measured samples")
    a2.plot(curve.speed.values[ok] * RPM, curve.torque_mean.values[ok] * tf, "o-", color="k", ms=3, lw=1.2,
            label="measured slip curve (binned)")
    ts = sim.time.values
    ss = (ts >= result.sim_window[0]) & (ts <= result.sim_window[1])
    a2.plot(sim.bit_speed.values[ss] * RPM, sim.bit_torque.values[ss] * tf, "-", color="C3", lw=1.0,
            label="fitted model")
    a2.set_xlabel("bit speed (rpm)")
    a2.set_ylabel(f"torque on bit ({tu})")
    a2.set_title("Torque–speed curve", fontsize=9)
    a2.legend(loc="lower left", fontsize=7)
    a2.grid(alpha=0.3)
    return fig


def plot_bifurcation_comparison(exp, num=None, *, comparison=None, ax=None, title=None):
    """Experimental (open markers) and numerical (dots and lines) bifurcation diagrams together.

    Marker shape: the measured regime (○ stick-slip, □ oscillating, ◇ steady, ✕ stuck); colour:
    peak (blue), minimum (green), mean (grey +). Model points not settled within the simulated
    time (status "not converged") are drawn as open dots.

    Parameters
    ----------
    exp : xarray.Dataset
        :func:`~stickslip.experiment.compare.experimental_bifurcation`.
    num : xarray.Dataset, optional
        The numerical diagram over the same key.
    comparison : dict, optional
        :func:`~stickslip.experiment.compare.compare_bifurcation`; its discrepancy goes in the title.
    ax : sequence of 2 axes, optional
        Bit speeds; stick fraction.
    """
    import matplotlib.pyplot as plt
    import numpy as np
    from matplotlib.lines import Line2D

    key = next(iter(exp.dims))
    if ax is None:
        fig, ax = plt.subplots(2, 1, figsize=(11, 7), sharex=True, constrained_layout=True,
                               gridspec_kw={"height_ratios": [2.2, 1]})
    else:
        fig = ax[0].figure
    a0, a1 = ax[0], ax[1]
    from .. import display

    xu = exp[key].attrs.get("units", "")
    name = exp[key].attrs.get("long_name", key)
    xscale, xlabel = 1.0, f"{name}, {key} ({xu})"
    if xu == "rad/s" or display.current() != "si":
        shown, xscale = display.unit_of(xu, small=True)
        xlabel = f"{name}, {key} ({shown})"
    xe = exp[key].values * xscale
    regimes = exp["regime"].values
    markers = {"stick-slip": "o", "oscillating": "s", "steady": "D", "stuck": "X", "unknown": "x"}
    for reg, mk in markers.items():
        m = regimes == reg
        if not m.any():
            continue
        a0.plot(xe[m], exp.bit_speed_max.values[m] * RPM, mk, mfc="none", color="C0", ms=7)
        a0.plot(xe[m], exp.bit_speed_min.values[m] * RPM, mk, mfc="none", color="C2", ms=7)
        a1.plot(xe[m], exp.stick_fraction.values[m], mk, mfc="none", color="C0", ms=7)
    a0.plot(xe, exp.bit_speed_mean.values * RPM, "+", color="0.4", ms=6)
    handles = [Line2D([], [], marker="o", ls="", mfc="none", color="C0", label="measured peak"),
               Line2D([], [], marker="o", ls="", mfc="none", color="C2", label="measured minimum"),
               Line2D([], [], marker="+", ls="", color="0.4", label="measured mean")]
    handles += [Line2D([], [], marker=mk, ls="", mfc="none", color="k", label=f"measured: {reg}")
                for reg, mk in markers.items() if (regimes == reg).any()]
    if num is not None:
        n = num.sel(branch=num["branch"].values[0]) if "branch" in num.dims else num
        xn = n[key].values * xscale
        o = np.argsort(xn)
        settled = np.asarray(n["status"].values)[o] == "converged"
        for var, colour, lab in (("bit_speed_max", "C3", "model peak"), ("bit_speed_min", "C1", "model minimum")):
            y = n[var].values[o] * RPM
            a0.plot(xn[o], y, "-", color=colour, lw=1)
            a0.plot(xn[o][settled], y[settled], ".", color=colour, ms=7)
            a0.plot(xn[o][~settled], y[~settled], "o", color=colour, ms=4, mfc="white")
            handles.append(Line2D([], [], marker=".", ms=7, color=colour, label=lab))
        a0.plot(xn[o], n.bit_speed_mean.values[o] * RPM, ":", color="0.3", lw=1)
        handles.append(Line2D([], [], ls=":", color="0.3", label="model mean"))
        if (~settled).any():
            handles.append(Line2D([], [], marker="o", ls="", ms=4, mfc="white", color="C3",
                                  label="model: not settled"))
        sf = n.stick_fraction.values[o]
        a1.plot(xn[o], sf, "-", color="C3", lw=1)
        a1.plot(xn[o][settled], sf[settled], ".", color="C3", ms=7, label="model")
        a1.plot(xn[o][~settled], sf[~settled], "o", color="C3", ms=4, mfc="white")
    a1.plot([], [], "o", mfc="none", color="C0", label="measured")
    a0.set_ylabel("bit speed (rpm)")
    a1.set_ylabel("stick fraction")
    a1.set_xlabel(xlabel)
    txt = title or f"Bifurcation diagram over {key}: measured windows vs model"
    if comparison is not None:
        txt += (f"\nRMS difference / mean measured peak: peak {100 * comparison['bit_speed_max_rms']:.0f} %, "
                f"minimum {100 * comparison['bit_speed_min_rms']:.0f} %; regimes agree at "
                f"{100 * comparison['regime_agreement']:.0f} % of {comparison['n_points']} points")
    a0.set_title(txt, fontsize=10)
    a0.legend(handles=handles, fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0)
    a1.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0)
    for a in (a0, a1):
        a.grid(alpha=0.3)
    return fig


def _resynchronised(ax, ds, sim, t_breaks, sim_breaks, name, scale, n, label_model):
    """Measured ``name`` over ``n`` cycles from a breakaway, and the model restarted at each one."""
    import numpy as np

    tm = ds.time.values
    t0 = t_breaks[0]
    end = t_breaks[min(n, len(t_breaks) - 1)] if len(t_breaks) > 1 else t0 + 1.0
    sel = (tm >= t0) & (tm <= end)
    ax.plot(tm[sel] - t0, ds[name].values[sel] * scale, color="k", lw=1.2, label=f"measured {name}")
    ts, vs = sim.time.values, sim[name].values * scale
    for i, tb in enumerate(t_breaks[:n]):
        tn = t_breaks[i + 1] if i + 1 < len(t_breaks) else tb + (end - t0) / n
        tau = np.linspace(0.0, tn - tb, 200)
        sb = sim_breaks[i % max(len(sim_breaks) - 1, 1)]
        ax.plot(tb - t0 + tau, np.interp(sb + tau, ts, vs), color="C3", lw=1.2,
                label=label_model if i == 0 else None)
    ax.grid(alpha=0.3)
    ax.legend(loc="upper right", fontsize=7)


def _mean_cycles(ax, mcyc, pcyc, label):
    ph = mcyc["phase"]
    ax.fill_between(ph, (mcyc["waveform"] - mcyc["waveform_std"]) * RPM,
                    (mcyc["waveform"] + mcyc["waveform_std"]) * RPM, color="0.8", label="measured ± cycle std")
    ax.plot(ph, mcyc["waveform"] * RPM, color="k", lw=1.5, label=f"measured mean cycle ({mcyc['n_cycles']})")
    if pcyc["n_cycles"]:
        ax.plot(pcyc["phase"], pcyc["waveform"] * RPM, color="C3", lw=1.5, label=label)
    ax.set_xlabel("phase in the cycle (0 = breakaway)")
    ax.set_ylabel("bit speed (rpm)")
    ax.legend(loc="upper left", fontsize=7)
    ax.grid(alpha=0.3)


def _torque_unit():
    """(label, factor) of the rig's torques: N·m, or ft·lbf with ``--units field``."""
    from .. import display

    return display.unit("torque", small=True)


def plot_output_fit(result, *, ax=None, cycles=4, title=None):
    """An output-error fit (:func:`stickslip.experiment.oefit.identify_output`), first window: bit
    speed and bit torque over a few cycles with the model re-synchronised at each breakaway, and
    the mean cycle."""
    import numpy as np

    from ..experiment.metrics import cycle_features

    fig, (a0, a1, a2) = _axes(ax, [["A", "A"], ["B", "C"]], (11, 7.5))
    ds, mc, sim = result.measured[0], result.cycles[0], result.simulations[0]
    sb = result.sim_breaks[0]
    _resynchronised(a0, ds, sim, mc.breaks, sb, "bit_speed", RPM, cycles, "model, restarted at each breakaway")
    a0.set_ylabel("bit speed (rpm)")
    a0.set_xlabel("time from a breakaway (s)")
    t0, t1 = result.windows[0]
    a0.set_title(title or f"Output-error fit, window {t0:g}–{t1:g} s ({len(result.windows)} window(s) jointly, "
                          f"χ²/dof {result.chi2_reduced:.3g})", fontsize=10)
    if "bit_torque" in ds:
        tu, tf = _torque_unit()
        _resynchronised(a1, ds, sim, mc.breaks, sb, "bit_torque", tf, cycles, "model")
        a1.set_ylabel(f"torque on bit ({tu})")
        a1.set_xlabel("time from a breakaway (s)")
    opts = {"stick_tolerance": mc.tolerance}
    mcyc = cycle_features(ds, mc.window, **opts)
    pcyc = cycle_features(sim, (result.settle, float(sim.time.values[-1])), **opts)
    rms = float(np.sqrt(np.mean((mcyc["waveform"] - pcyc["waveform"]) ** 2))) if pcyc["n_cycles"] else math.nan
    _mean_cycles(a2, mcyc, pcyc, "fitted model")
    a2.set_title(f"Mean cycle (RMS difference {rms * RPM:.1f} rpm)", fontsize=9)
    return fig


def plot_validation(result, *, ax=None, cycles=4, title=None):
    """A prediction (:func:`stickslip.experiment.validate.validate`): bit speed over a few cycles
    (model aligned at its first breakaway) and the mean cycle."""
    import numpy as np

    fig, (a0, a1) = _axes(ax, [["A", "B"]], (12, 4.2))
    v = result
    tm, wm = v.measured_dataset_time, v.measured_dataset_speed
    mb = v.measured_cycle["start"]
    pb = v.predicted_cycle["start"]
    if len(mb) and len(pb):
        span = cycles * float(np.mean(v.measured_cycle["period"]))
        sel = (tm >= mb[0]) & (tm <= mb[0] + span)
        a0.plot(tm[sel] - mb[0], wm[sel] * RPM, color="k", lw=1.2, label="measured")
        ts = v.simulation.time.values
        ss = (ts >= pb[0]) & (ts <= pb[0] + span)
        a0.plot(ts[ss] - pb[0], v.simulation.bit_speed.values[ss] * RPM, color="C3", lw=1.2, label="predicted")
    a0.set_xlabel("time from a breakaway (s)")
    a0.set_ylabel("bit speed (rpm)")
    a0.legend(loc="upper right", fontsize=8)
    a0.grid(alpha=0.3)
    e = v.errors
    a0.set_title(title or (f"Prediction of {v.window[0]:g}–{v.window[1]:g} s at {v.wob:.0f} N: period "
                           f"{100 * e['period']:+.1f} %, peak {100 * e['bit_speed_max']:+.1f} %, stick "
                           f"{100 * e['stick_fraction']:+.1f} pt"), fontsize=9)
    _mean_cycles(a1, v.measured_cycle, v.predicted_cycle, "predicted")
    a1.set_title(f"Mean cycle (RMS difference {v.waveform_rms * RPM:.1f} rpm)", fontsize=9)
    return fig
