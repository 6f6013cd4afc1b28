"""Controller figures: the reflection coefficient R(f) of several drives, with the string's modes."""

from __future__ import annotations

import numpy as np

__all__ = ["plot_reflection"]


def plot_reflection(configs, path=None, *, labels=None, frequencies=None, ax=None):
    """R(f) of each config's top drive on one axis (log frequency), the first modes marked by
    dotted lines; saved atomically to ``path`` if given. Returns the figure."""
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    from ..control import reflection_coefficient
    from ..io import save_figure

    if ax is None:
        fig, ax = plt.subplots(figsize=(7.5, 4.2), constrained_layout=True)
    else:
        fig = ax.figure
    modes = []
    for i, cfg in enumerate(configs):
        r0 = reflection_coefficient(cfg, [1.0])
        modes = list(r0.attrs["first_modes"])
        f = frequencies if frequencies is not None else np.geomspace(0.01, 10.0, 600) * max(modes[0], 1e-3)
        R = reflection_coefficient(cfg, f)
        label = labels[i] if labels else R.attrs["top_mode"]
        ax.semilogx(R.frequency, R.values, lw=1.6, label=label)
    for j, fm in enumerate(modes):
        ax.axvline(fm, color="k", ls=":", lw=1.0, label="first mode" if j == 0 else None)
        ax.annotate(f"{fm:.3g} Hz", (fm, 1.02), textcoords="data", ha="center", va="bottom", fontsize=8)
    ax.set_ylim(0.0, 1.1)
    ax.set_xlabel("frequency (Hz)")
    ax.set_ylabel("reflection coefficient R")
    from .. import display

    zu, zf = display.unit("gain_torque_per_speed")
    ax.set_title(f"Torsional reflection at the top (ζ = {R.attrs['impedance'] * zf:.4g} {zu})")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(loc="lower left", fontsize=8)
    if path is not None:
        save_figure(fig, path)
    return fig
