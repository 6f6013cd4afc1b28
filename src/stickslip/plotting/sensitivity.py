"""Plots of sensitivity datasets (:func:`stickslip.sensitivity.sensitivity`).

``plot_indices`` (Sobol' S1/ST or Morris μ* bars with confidence intervals), ``plot_morris`` (the
μ*–σ plane), ``plot_tornado`` and ``plot_curves`` (one-at-a-time), ``plot_sensitivity`` (the right
panels for the dataset's method, optionally saved). Each takes ``ax=`` and returns the figure.
Speeds are shown in rpm; parameter labels carry their range and units.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from ..units import RPM_PER_RAD_S as RPM

__all__ = [
    "output_label",
    "param_label",
    "plot_curves",
    "plot_indices",
    "plot_morris",
    "plot_sensitivity",
    "plot_tornado",
]

_PRETTY = {"N*m": "N·m", "N*m/rad": "N·m/rad", "N*m*s/rad": "N·m·s/rad", "kg*m**2": "kg·m²", "s/rad": "s/rad",
           "N*s/rad": "N·s/rad", "V*s/rad": "V·s/rad", "N*m/A": "N·m/A", "kg/m**3": "kg/m³", "": "–", "1": "–"}


def _scale(units, values=None):
    """(factor, label) to show a quantity of ``units``: rad/s in rpm, the rest as is (pretty); with
    ``--units field`` (:mod:`stickslip.display`) forces, torques, lengths in field units (``values``:
    below 1 kN or 1 kN·m they are shown without the kilo)."""
    from .. import display

    if units == "rad/s":
        return RPM, "rpm"
    if display.current() != "si" and units not in ("", "1"):
        small = values is not None and bool(np.nanmax(np.abs(values)) < 1e3)
        label, factor = display.unit_of(units, small=small)
        return factor, label
    return 1.0, _PRETTY.get(units, units)


def param_label(ds, j, *, with_range=True) -> str:
    """``"friction.static_torque\\n2.4–3.6 N·m"`` for parameter j."""
    key = str(ds.param.values[j])
    if not with_range:
        return key
    f, u = _scale(str(ds.units.values[j]), [float(ds.low[j]), float(ds.high[j])])
    lo, hi = float(ds.low[j]) * f, float(ds.high[j]) * f
    dist = str(ds.distribution.values[j])
    rng = f"{lo:.3g}–{hi:.3g} {u}" if u != "–" else f"{lo:.3g}–{hi:.3g}"
    return f"{key}\n{rng}" + ("" if dist == "unif" else f" ({dist})")


def output_label(ds) -> str:
    out = ds.attrs["output"]
    _, u = _scale(ds.attrs.get("output_units", ""))
    if out == "critical_rpm":
        key = ds.attrs.get("critical_key", "top_drive.speed")
        name = "critical top speed" if key == "top_drive.speed" else f"critical {key}"
        return f"{name} ({u})"
    return f"{out.replace('_', ' ')} ({u})" if u != "–" else out.replace("_", " ")


def _counts(ds) -> str:
    a = ds.attrs
    bad = [f"{a[k]} {k[2:].replace('_', ' ')}" for k in ("n_failed", "n_not_converged", "n_nan") if a.get(k)]
    s = f"{a['n_used']} of {a['n_samples']} runs used"
    return s + (f" ({', '.join(bad)})" if bad else "")


def _axes(ax, figsize):
    import matplotlib.pyplot as plt

    if ax is None:
        _, ax = plt.subplots(figsize=figsize, constrained_layout=True)
    return ax.figure, ax


def plot_indices(ds, *, ax=None, sort=True):
    """Horizontal bars: Sobol' S1 and ST, or Morris μ*, with confidence-interval whiskers."""
    method = ds.attrs["method"]
    if method not in ("sobol", "morris"):
        raise ValueError("plot_indices needs a Sobol' or Morris dataset; use plot_tornado for 'oat'")
    fig, ax = _axes(ax, (7.5, 0.55 * ds.sizes["param"] + 1.6))
    D = ds.sizes["param"]
    key = "ST" if method == "sobol" else "mu_star"
    order = np.argsort(ds[key].values)[::-1] if sort else np.arange(D)
    y = np.arange(D)
    labels = [param_label(ds, j) for j in order]
    cl = round(100 * ds.attrs.get("conf_level", 0.95))
    if method == "sobol":
        h = 0.38
        for off, name, color, lab in ((-h / 2, "S1", "tab:blue", "first order S1"),
                                      (h / 2, "ST", "tab:orange", "total ST")):
            v = ds[name].values[order]
            ax.barh(y + off, v, height=h, color=color, label=lab,
                    xerr=ds[f"{name}_conf"].values[order], capsize=3, error_kw={"lw": 1.0})
        ax.set_xlabel(f"Sobol' index of {output_label(ds)}  (whiskers: {cl} % CI)")
        ax.axvline(0, color="0.3", lw=0.8)
        ax.set_xlim(min(0.0, ax.get_xlim()[0]), max(1.0, ax.get_xlim()[1]))
        ax.legend(loc="lower right", fontsize=8)
    else:
        f, _ = _scale(ds.attrs.get("output_units", ""))
        ax.barh(y, ds.mu_star.values[order] * f, height=0.6, color="tab:green",
                xerr=ds.mu_star_conf.values[order] * f, capsize=3, error_kw={"lw": 1.0})
        ax.set_xlabel(f"Morris μ* of {output_label(ds)}  (whiskers: {cl} % CI)")
    ax.set_yticks(y, labels, fontsize=8)
    ax.invert_yaxis()
    ax.grid(axis="x", alpha=0.3)
    what = f"Sobol' indices (N = {ds.attrs['n']})" if method == "sobol" else f"Morris μ* ({ds.attrs['n']} trajectories)"
    ax.set_title(f"{what} — {_counts(ds)}", fontsize=9)
    return fig


def plot_morris(ds, *, ax=None):
    """The μ*–σ plane: important inputs right, non-linear or interacting inputs high."""
    fig, ax = _axes(ax, (6.5, 5.0))
    f, _ = _scale(ds.attrs.get("output_units", ""))
    mu, conf, sig = ds.mu_star.values * f, ds.mu_star_conf.values * f, ds.sigma.values * f
    top = max(float(np.nanmax(mu + conf)), float(np.nanmax(sig)), 1e-300) * 1.15
    x = np.linspace(0, top, 2)
    for r, style in ((0.1, ":"), (0.5, "--"), (1.0, "-.")):
        ax.plot(x, r * x, color="0.6", lw=0.8, ls=style, label=f"σ/μ* = {r:g}")
    for j in range(len(mu)):  # one colour per parameter, as in plot_curves
        ax.errorbar(mu[j], sig[j], xerr=conf[j], fmt="o", color=f"C{j % 10}", ecolor="0.45", capsize=3, ms=7,
                    zorder=3)
    ax.set_xlim(0, top)
    ax.set_ylim(0, top)
    _label_points(ax, mu, sig, [param_label(ds, j, with_range=False) for j in range(len(mu))], order=np.argsort(-mu))
    u = _scale(ds.attrs.get("output_units", ""))[1]
    unit = "" if u == "–" else f" ({u})"
    ax.set_xlabel(f"μ* — mean |elementary effect|{unit}")
    ax.set_ylabel(f"σ — spread of elementary effects{unit}")
    ax.legend(loc="upper left", fontsize=8)
    ax.grid(alpha=0.3)
    ax.set_title(f"Morris screening of {output_label(ds)}\n{_counts(ds)}", fontsize=9)
    return fig


def _label_points(ax, x, y, labels, order):
    """Annotate points, trying a few offsets so that labels overlap neither each other nor points."""
    fig = ax.figure
    renderer = fig.canvas.get_renderer()
    pts = ax.transData.transform(np.column_stack([x, y]))
    boxes = []
    offsets = ((6, 4), (6, -12), (-6, 4), (-6, -12), (0, 10), (0, -16), (6, 16), (6, -24), (-6, 16), (-6, -24))
    axbox = ax.get_window_extent(renderer)
    for j in order:
        best = None
        for dx, dy in offsets:
            t = ax.annotate(labels[j], (x[j], y[j]), xytext=(dx, dy), textcoords="offset points", fontsize=8,
                            ha="left" if dx >= 0 else "right", va="bottom")
            bb = t.get_window_extent(renderer).expanded(1.05, 1.15)
            hits = sum(bb.overlaps(b) for b in boxes)
            hits += sum(bb.contains(px, py) for k, (px, py) in enumerate(pts) if k != j)
            hits += 0 if (axbox.x0 <= bb.x0 and bb.x1 <= axbox.x1 and axbox.y0 <= bb.y0 and bb.y1 <= axbox.y1) else 1
            if best is None or hits < best[0]:
                if best is not None:
                    best[1].remove()
                best = (hits, t, bb)
            else:
                t.remove()
            if hits == 0:
                break
        boxes.append(best[2])


def plot_tornado(ds, *, ax=None):
    """One-at-a-time tornado: the output at LOW and at HIGH of each input (others nominal)."""
    fig, ax = _axes(ax, (7.5, 0.55 * ds.sizes["param"] + 1.6))
    f, _ = _scale(ds.attrs.get("output_units", ""))
    nom = float(ds.nominal_value) * f
    D = ds.sizes["param"]
    order = np.argsort(np.nan_to_num(ds.swing.values, nan=-1.0))[::-1]
    y = np.arange(D)
    lo, hi = ds.low_value.values[order] * f, ds.high_value.values[order] * f
    cmin, cmax = ds.curve_min.values[order] * f, ds.curve_max.values[order] * f
    base = nom if math.isfinite(nom) else 0.0
    ax.barh(y - 0.18, np.nan_to_num(lo - base), left=base, height=0.36, color="tab:blue", label="input at LOW")
    ax.barh(y + 0.18, np.nan_to_num(hi - base), left=base, height=0.36, color="tab:orange", label="input at HIGH")
    ax.hlines(y, cmin, cmax, color="k", lw=1.2, zorder=3, label="min–max along the range")
    if math.isfinite(nom):
        ax.axvline(nom, color="0.3", lw=0.8)
    ax.set_yticks(y, [param_label(ds, j) for j in order], fontsize=8)
    ax.invert_yaxis()
    ax.set_xlabel(output_label(ds) + (f"  (nominal {nom:.4g})" if math.isfinite(nom) else ""))
    ax.legend(loc="best", fontsize=8)
    ax.grid(axis="x", alpha=0.3)
    ax.set_title(f"One at a time — {_counts(ds)}", fontsize=9)
    return fig


def plot_curves(ds, *, ax=None):
    """Bifurcation-style curves: the output along each input's range (others nominal).

    x is the change from the nominal value in %, or the position in the range (0–1) when an input
    has no nominal value in the config.
    """
    fig, ax = _axes(ax, (7.0, 4.5))
    f, _ = _scale(ds.attrs.get("output_units", ""))
    nominal = ds.nominal.values
    relative = bool(np.all(np.isfinite(nominal) & (nominal != 0)))
    for j in range(ds.sizes["param"]):
        v = ds.value.values[j]
        x = 100 * (v / nominal[j] - 1) if relative else (v - v[0]) / (v[-1] - v[0])
        ax.plot(x, ds.curve.values[j] * f, "o-", ms=3, lw=1.2, label=param_label(ds, j, with_range=False))
    ax.set_xlabel("change from nominal (%)" if relative else "position in the range (LOW = 0, HIGH = 1)")
    ax.set_ylabel(output_label(ds))
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    ax.set_title(f"One at a time — {_counts(ds)}", fontsize=9)
    return fig


def plot_sensitivity(ds, path=None):
    """The method's figure (Sobol': indices; Morris: bars + μ*–σ; OAT: curves + tornado)."""
    import matplotlib.pyplot as plt

    method = ds.attrs["method"]
    D = ds.sizes["param"]
    if method == "sobol":
        fig, ax = plt.subplots(figsize=(7.5, 0.55 * D + 1.8), constrained_layout=True)
        plot_indices(ds, ax=ax)
    else:
        fig, axs = plt.subplots(1, 2, figsize=(13, max(4.5, 0.55 * D + 1.8)), constrained_layout=True)
        if method == "morris":
            plot_morris(ds, ax=axs[0])
            plot_indices(ds, ax=axs[1])
        else:
            plot_curves(ds, ax=axs[0])
            plot_tornado(ds, ax=axs[1])
    if path is not None:
        from ..io import save_figure

        save_figure(fig, Path(path), dpi=130)
        plt.close(fig)
    return fig
