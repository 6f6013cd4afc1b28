"""The run of a bit–rock model (``rgd``): WOB, torque on bit, depth of cut and speeds against time,
with the stuck and lifted (bit bounce) phases shaded."""

from __future__ import annotations

from ..units import RPM_PER_RAD_S as RPM

__all__ = ["plot_bit_rock"]


def _shade(ax, t, mask, color, label):
    if mask.any():
        ax.fill_between(t, 0, 1, where=mask, transform=ax.get_xaxis_transform(), color=color, lw=0,
                        alpha=0.35, label=label)


def plot_bit_rock(ds, *, ax=None, window=None):
    """Four panels sharing time: WOB (kN), torque on bit (kN·m), depth of cut per revolution (mm),
    bit speed (rpm) and axial speed (m/h), or the field units of :mod:`stickslip.display`; stuck phases grey, lifted phases red. Returns the figure."""
    import matplotlib.pyplot as plt

    if ax is None:
        fig, ax = plt.subplots(4, 1, figsize=(9, 8), sharex=True, constrained_layout=True)
    else:
        fig = ax[0].figure
    from .. import display

    (fu, ff), (tu, tf), (cu, cf), (vu, vf) = (display.unit(q) for q in ("force", "torque", "depth_of_cut", "speed"))
    d = ds if window is None else ds.sel(time=slice(*window))
    t = d.time.values
    series = ((d.wob * ff, f"WOB ({fu})"), (d.bit_torque * tf, f"torque on bit ({tu})"),
              (d.depth_of_cut * cf, f"depth of cut ({cu})"), (d.bit_speed * RPM, "bit speed (rpm)"))
    for a, (v, label) in zip(ax, series):
        a.plot(t, v, lw=0.9, color="C0")
        a.set_ylabel(label)
        _shade(a, t, d.stuck.values > 0, "0.6", "stuck")
        _shade(a, t, d.lifted.values > 0, "C3", "lifted (bit bounce)")
        a.grid(alpha=0.3)
    ax2 = ax[3].twinx()
    ax2.plot(t, d.bit_axial_speed * vf, lw=0.7, color="C1")
    ax2.set_ylabel(f"axial speed ({vu})", color="C1")
    ax[0].legend(loc="upper right", fontsize=8, ncol=2)
    regime = ds.attrs.get("steady_regime", "")
    frac = (f"stuck {ds.attrs.get('steady_stick_fraction', float('nan')):.0%}, "
            f"lifted {ds.attrs.get('steady_bounce_fraction', float('nan')):.1%} of the last half")
    ax[0].set_title(f"RGD bit at {ds.attrs['surface_speed'] * RPM:.0f} rpm, W₀ = {ds.attrs['load'] * ff:.0f} {fu}"
                    f" — {regime} ({frac})")
    ax[-1].set_xlabel("time (s)")
    return fig


def plot_bit_rock_map(ds, *, ax=None, speeds=20):
    """A map of a bit–rock model over (Ω₀, hook load or ROP): ``stick_fraction`` and
    ``bounce_fraction`` side by side, with the linear stability boundary of steady drilling drawn
    (:func:`stickslip.models.rgd.stability_boundary` at ``speeds`` surface speeds; steady drilling
    is unstable beyond it). Returns the figure."""
    import matplotlib.pyplot as plt
    import numpy as np

    from ..config import load_config
    from ..models.rgd import stability_boundary

    xd, yd = "top_drive.speed", next(d for d in ds.dims if d != "top_drive.speed")
    if ax is None:
        fig, ax = plt.subplots(1, 2, figsize=(11, 4.6), sharey=True, constrained_layout=True)
    else:
        fig = ax[0].figure
    from .. import display

    x, y = ds[xd].values * RPM, ds[yd].values
    yu, yscale = display.unit("force" if yd == "hoist.load" else "speed")
    ylabel = f"hook load W₀ ({yu})" if yd == "hoist.load" else f"ROP ({yu})"
    cfg = load_config(__import__("tomllib").loads(ds.attrs["config"]))
    cfg = cfg.replace({xd: float(ds[xd].values[0]), yd: float(ds[yd].values[0])})
    w = np.linspace(ds[xd].values.min(), ds[xd].values.max(), speeds)
    lo = float(ds[yd].values.min()) if yd == "hoist.rate" else max(float(ds[yd].values.min()), cfg.params.flat_force * 1.001)
    b = stability_boundary(cfg, w, along=yd, bracket=(lo, float(ds[yd].values.max())), n=16)
    for a, name, cmap in zip(ax, ("stick_fraction", "bounce_fraction"), ("Greys", "Reds")):
        v = ds[name].transpose(yd, xd).values
        m = a.pcolormesh(x, y * yscale, v, shading="nearest", cmap=cmap, vmin=0, vmax=max(np.nanmax(v), 1e-9))
        fig.colorbar(m, ax=a, label=name.replace("_", " "))
        ww = np.repeat(w, b[yd].shape[1])  # every crossing at every speed (branches need not connect)
        a.plot(ww * RPM, b[yd].ravel() * yscale, "o", color="C0", ms=3.5,
               label="stability boundary of steady drilling")
        a.set_xlabel("surface speed Ω₀ (rpm)")
        a.set_title(name.replace("_", " "))
        a.set_ylim(y.min() * yscale, y.max() * yscale)
    ax[0].set_ylabel(ylabel)
    ax[0].legend(loc="upper right", fontsize=8)
    return fig
