"""Plots of one run: time series, phase portrait (limit cycle), friction torque vs bit speed.

Axes in engineer's units: rpm for speeds, kN·m (drill string) or N·m (rig) for torques, or the field
units of :mod:`stickslip.display` (kft·lbf, ft·lbf).
"""

from __future__ import annotations

import math
from pathlib import Path

from ..units import RPM_PER_RAD_S as RPM

__all__ = ["plot_timeseries", "plot_phase", "plot_friction", "plot_run", "torque_unit", "small_torques", "plot_label"]


def _declared(ds):
    """The model declaration a dataset was made by (``attrs["model"]``), or None."""
    from .. import models

    try:
        return models.get(ds.attrs.get("model"))
    except KeyError:
        return None


def torque_unit(ds):
    """(scale, label) for torques, in the size the model declares (``Model.torque_scale``: kN·m for a
    drill string, N·m for the rig) and the unit system in use (kft·lbf, ft·lbf with ``--units field``,
    :mod:`stickslip.display`)."""
    from .. import display

    label, scale = display.unit("torque", small=small_torques(ds))
    return scale, label


def small_torques(ds) -> bool:
    """A laboratory-sized model: torques in N·m (``Model.torque_scale``), not kN·m."""
    model = _declared(ds)
    return (tuple(model.torque_scale) if model is not None else (1.0, "N·m"))[0] == 1.0


def plot_label(ds, name, default):
    """A variable's plot label: the model's own (``Model.plot_labels``), else ``default``."""
    model = _declared(ds)
    return model.plot_labels.get(name, default) if model is not None else default


def _title(ds, what):
    m = ds.attrs.get("steady_regime")
    extra = f" — {m}" if m else ""
    if m == "stick-slip":
        extra += f", period {ds.attrs['steady_period']:.3g} s"
    return f"{what}{extra}"


def plot_timeseries(ds, *, ax=None, window=None):
    """Bit and top speed (rpm) and bit and surface torque against time; returns the figure.
    A bit–rock run (``wob`` in it) gets :func:`~.bit_rock.plot_bit_rock` instead."""
    import matplotlib.pyplot as plt

    if "wob" in ds and "lifted" in ds:
        from .bit_rock import plot_bit_rock

        return plot_bit_rock(ds, ax=ax, window=window)

    if ax is None:
        fig, ax = plt.subplots(2, 1, figsize=(9, 5.5), sharex=True, constrained_layout=True)
    else:
        fig = ax[0].figure
    d = ds if window is None else ds.sel(time=slice(*window))
    t = d.time.values
    s, unit = torque_unit(ds)
    ax[0].plot(t, d.bit_speed * RPM, lw=1.0, label="bit speed Ω1")
    ax[0].plot(t, d.top_speed * RPM, lw=1.0, label="top speed Ω2")
    if "stuck" in d and int(d.stuck.sum()) > 0:
        ax[0].fill_between(t, 0, 1, where=d.stuck.values > 0, transform=ax[0].get_xaxis_transform(),
                           color="0.85", lw=0, label="bit stuck")
    ax[0].set_ylabel("speed (rpm)")
    ax[0].legend(loc="upper right", fontsize=8, ncol=3)
    ax[0].set_title(_title(ds, "Time series"))
    ax[1].plot(t, d.bit_torque * s, lw=1.0, label="torque on bit")
    if "surface_torque" in d:
        ax[1].plot(t, d.surface_torque * s, lw=1.0, label=plot_label(ds, "surface_torque", "surface torque"))
    ax[1].set_ylabel(f"torque ({unit})")
    ax[1].set_xlabel("time (s)")
    ax[1].legend(loc="upper right", fontsize=8)
    for a in ax:
        a.grid(alpha=0.3)
    return fig


def plot_phase(ds, *, ax=None, steady_only=True):
    """Phase portrait: bit speed (rpm) against twist φ2 − φ1 (rad); the limit cycle in bold."""
    import matplotlib.pyplot as plt

    if ax is None:
        fig, ax = plt.subplots(figsize=(6, 4.5), constrained_layout=True)
    else:
        fig = ax.figure
    t0 = float(ds.attrs.get("steady_start", math.nan))
    ax.plot(ds.twist, ds.bit_speed * RPM, lw=0.6, color="0.6", label="transient")
    if steady_only and math.isfinite(t0):
        tail = ds.sel(time=slice(t0, None))
        ax.plot(tail.twist, tail.bit_speed * RPM, lw=1.6, color="C3", label="steady state (limit cycle)")
    ax.set_xlabel("twist φ2 − φ1 (rad)")
    ax.set_ylabel("bit speed (rpm)")
    ax.set_title(_title(ds, "Phase portrait"))
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    return fig


def plot_friction(ds, *, ax=None):
    """Friction torque on the bit against bit speed, as the run visits it (the law and the stick)."""
    import matplotlib.pyplot as plt

    if ax is None:
        fig, ax = plt.subplots(figsize=(6, 4.5), constrained_layout=True)
    else:
        fig = ax.figure
    s, unit = torque_unit(ds)
    ax.plot(ds.bit_speed * RPM, ds.bit_torque * s, ".", ms=1.5, color="C0", label="run")
    if "static_torque" in ds.attrs:
        Ts = ds.attrs["static_torque"] * s
        ax.axhline(Ts, color="C3", ls="--", lw=1, label=f"static limit {Ts:.3g} {unit}")
    ax.set_xlabel("bit speed (rpm)")
    ax.set_ylabel(f"friction torque ({unit})")
    ax.set_title("Friction torque vs bit speed")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    return fig


RUN_FIGURES = ("timeseries", "phase", "friction")


def run_figure_paths(prefix) -> list[Path]:
    """PREFIX_timeseries.png, PREFIX_phase.png, PREFIX_friction.png; a prefix ending in .png, .pdf
    or .svg gives that format instead (``run.pdf`` → run_timeseries.pdf, ...)."""
    prefix = Path(prefix)
    ext = ".png"
    if prefix.suffix.lower() in (".png", ".pdf", ".svg"):
        prefix, ext = prefix.with_suffix(""), prefix.suffix
    return [prefix.with_name(f"{prefix.name}_{name}{ext}") for name in RUN_FIGURES]


def plot_run(ds, prefix) -> list[Path]:
    """Write the run's figures (:func:`run_figure_paths`: PREFIX_timeseries.png, PREFIX_phase.png,
    PREFIX_friction.png) atomically; return the paths."""
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    from ..io import save_figure

    out = []
    for fn, path in zip((plot_timeseries, plot_phase, plot_friction), run_figure_paths(prefix)):
        fig = fn(ds)
        save_figure(fig, path, dpi=120)
        plt.close(fig)
        out.append(path)
    if "depth" in ds.dims:  # a string model: also its depth–time picture, PREFIX_depth.png
        from .depth import plot_depth_time

        first = run_figure_paths(prefix)[0]
        path = first.with_name(first.name.replace("_timeseries", "_depth"))
        fig = plot_depth_time(ds)
        save_figure(fig, path, dpi=120)
        plt.close(fig)
        out.append(path)
    return out
