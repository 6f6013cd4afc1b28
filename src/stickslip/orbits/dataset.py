"""The continuation result: one labelled dataset (dimensions ``point`` and ``special``)."""

from __future__ import annotations

import numpy as np
import xarray as xr

__all__ = ["to_dataset"]

POINT_VARS = {
    "bit_speed_max": ("rad/s", "greatest bit speed over the orbit (the equilibrium's speed)"),
    "bit_speed_min": ("rad/s", "least bit speed over the orbit"),
    "bit_speed_mean": ("rad/s", "mean bit speed"),
    "period": ("s", "period of the orbit (NaN for an equilibrium)"),
    "stick_fraction": ("1", "fraction of the period the bit is stuck"),
    "multiplier": ("1", "largest nontrivial |Floquet multiplier| (orbit) or largest eigenvalue real part "
                        "in 1/s (equilibrium)"),
}


def _dedupe(special, tol):
    out = []
    for s in sorted(special, key=lambda s: s[1]):
        if not any(o[0] == s[0] and o[2] == s[2] and abs(o[1] - s[1]) <= tol for o in out):
            out.append(s)
    return out


def to_dataset(fam, brs, dim):
    """Points of every branch along ``point``; special points along ``special``."""
    cols = {k: [] for k in ("branch", "kind", "stable", "value", *POINT_VARS)}
    special = []
    for b, br in enumerate(brs):
        for z, _, rec, _ in br.points:
            cols["branch"].append(b)
            cols["kind"].append(rec["kind"])
            cols["stable"].append(bool(rec["stable"]))
            cols["value"].append(fam.p(z))
            for k in POINT_VARS:
                cols[k].append(float(rec[k]))
        special += [(kind, fam.p(z), b) for kind, z, _ in br.special]
    special = _dedupe(special, 1e-9 * fam.span)
    from ..units import si_units as key_units

    key = fam.key
    units = key_units(dim)
    ds = xr.Dataset(
        {"branch": ("point", np.array(cols["branch"], dtype=np.int64)),
         "kind": ("point", np.array(cols["kind"], dtype=str)),
         "stable": ("point", np.array(cols["stable"], dtype=bool)),
         key: ("point", np.array(cols["value"]), {"units": units, "long_name": key}),
         **{k: ("point", np.array(cols[k]), {"units": u, "long_name": ln}) for k, (u, ln) in POINT_VARS.items()},
         "special_kind": ("special", np.array([s[0] for s in special], dtype=str)),
         "special_value": ("special", np.array([s[1] for s in special], dtype=float),
                           {"units": units, "long_name": f"{key} at the special point"}),
         "special_branch": ("special", np.array([s[2] for s in special], dtype=np.int64))},
        attrs={"title": f"continuation in {key}", "parameter": key, "dimension": dim, "start": fam.p0, "stop": fam.p1,
               "branch_ends": ";".join(f"{b}:{br.problem.kind}:{br.end}" for b, br in enumerate(brs))},
    )
    from ..io import tag

    return tag(ds, "continuation")
