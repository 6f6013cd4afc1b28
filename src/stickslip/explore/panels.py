"""Result datasets → the page's panels: plain dicts (SI values, unit dimensions) for the browser.

One builder per result kind. Every value stays SI; the page converts to the chosen unit system
with the panel's ``units`` table (:mod:`.units`). Long arrays (runs) go to the binary
:class:`~.blob.Blob`; a panel only holds their offsets.
"""

from __future__ import annotations

import numpy as np

from ..io import result_kind
from .units import unit_table

__all__ = ["panel", "SUPPORTED", "RUN_VARS"]

#: the kinds the explorer draws
SUPPORTED = ("map", "bifurcation", "continuation", "run", "sensitivity", "torque and drag", "log analysis", "field log")
#: run variables the page plots (dataset name in a run / stored-run name in a sweep)
RUN_VARS = {"time": "run_time", "bit_speed": "run_bit_speed", "top_speed": "run_top_speed",
            "bit_torque": "run_bit_torque", "surface_torque": "run_surface_torque", "twist": "run_twist"}
_CELL = ("bit_speed_max", "bit_speed_min", "bit_speed_mean", "period", "stick_fraction", "severity")
#: a bit–rock (rgd) run's further series: WOB, depth of cut, the lifted and stuck phases
RGD_VARS = ("wob", "depth_of_cut", "lifted", "stuck")
#: most samples of a run kind drawn (a longer run is decimated evenly)
RUN_MAX_SAMPLES = 20000
#: most instants of a wave run's depth–time picture (a longer run is decimated evenly)
DEPTH_TIME_MAX = 1500


def _num(a):
    """A list (nested like ``a``) with non-finite values as None (JSON null)."""
    a = np.asarray(a, dtype=float)
    return np.where(np.isfinite(a), a, None).tolist() if a.ndim else (float(a) if np.isfinite(a) else None)


def _small(ds) -> bool:
    """A laboratory-sized model: torques in N·m (``Model.torque_scale``), not kN·m."""
    from ..plotting.runs import small_torques

    return small_torques(ds)


def _axis(ds, key):
    from ..sweep.bifurcation import KEY_NAMES

    c = ds[key]
    return {"key": key, "name": str(c.attrs.get("long_name", KEY_NAMES.get(key, key))),
            "dim": str(c.attrs.get("dimension", "dimensionless")), "values": _num(c.values)}


def _edges(x):
    x = np.asarray(x, float)
    if x.size == 1:
        d = abs(x[0]) * 0.05 or 0.5
        return np.array([x[0] - d, x[0] + d])
    mid = 0.5 * (x[1:] + x[:-1])
    return np.concatenate([[x[0] - (mid[0] - x[0])], mid, [x[-1] + (x[-1] - mid[-1])]])


def _base(ds, name, kind):
    return {"kind": kind, "name": name, "title": str(ds.attrs.get("title", kind)), "model": str(ds.attrs.get("model", "")),
            "units": unit_table(_small(ds)), "config": str(ds.attrs.get("config", ""))}


def _branches(ds):
    return [str(b) for b in ds["branch"].values] if "branch" in ds.dims else [str(ds.attrs.get("initial", "rest"))]


def _stored(ds, blob):
    """The stored runs of a sweep (:mod:`.stored`), or None."""
    if "run_time" not in ds:
        return None
    return {"index": ds["run_index"].values.astype(int).tolist(), "branch": ds["run_branch"].values.astype(str).tolist(),
            "regime": ds["run_regime"].values.astype(str).tolist(), "status": ds["run_status"].values.astype(str).tolist(),
            "initial": ds["run_initial"].values.astype(str).tolist() if "run_initial" in ds else None,
            "series": {k: blob.q16(ds[v].values) for k, v in RUN_VARS.items()}}


def _map(ds, name, blob, overlays):
    keys = str(ds.attrs["swept_keys"]).split()
    xk, yk = keys
    p = _base(ds, name, "map")
    p.update(x=_axis(ds, xk), y=_axis(ds, yk), branches=_branches(ds), keys=keys)
    p["x"]["edges"], p["y"]["edges"] = _num(_edges(ds[xk].values)), _num(_edges(ds[yk].values))
    cells = {}
    for br in p["branches"]:
        d = ds.sel(branch=br) if "branch" in ds.dims else ds
        c = {v: _num(d[v].transpose(yk, xk).values) for v in _CELL}
        c["regime"] = d["regime"].transpose(yk, xk).values.astype(str).tolist()
        c["status"] = d["status"].transpose(yk, xk).values.astype(str).tolist()
        cells[br] = c
    p["cells"] = cells
    p["bistable"] = ds["bistable"].transpose(yk, xk).values.astype(bool).tolist() if "bistable" in ds else None
    p["overlays"] = [line for w in overlays for line in _overlay(w, xk, yk)]
    p["runs"] = _stored(ds, blob)
    return p


def _overlay(win, xk, yk):
    """Window curves over a map: a :func:`~stickslip.orbits.curves.window_curves` or
    :func:`~stickslip.orbits.window.bistable_window` dataset, as named polylines in (x key, y key)."""
    out = []
    if "curve" in win and win.attrs.get("parameter") == xk and win.attrs.get("y") == yk:
        for kind in dict.fromkeys(win["curve"].values.astype(str)):
            sel = win["curve"].values == kind
            out.append({"name": f"{kind} curve", "x": _num(win[xk].values[sel]), "y": _num(win[yk].values[sel])})
    elif "hopf" in win and win.attrs.get("parameter") == xk and yk in win.coords:
        for v, label in (("hopf", "Hopf (window's lower end)"), ("stick_slip_end", "end of stick-slip (fold)")):
            out.append({"name": label, "x": _num(win[v].values), "y": _num(win[yk].values)})
    return out


def _bifurcation(ds, name, blob):
    key = str(ds.attrs["swept_keys"]).split()[0]
    p = _base(ds, name, "bifurcation")
    p.update(x=_axis(ds, key), branches=_branches(ds), keys=[key])
    p["x"]["edges"] = _num(_edges(ds[key].values))
    cells = {}
    for br in p["branches"]:
        d = ds.sel(branch=br) if "branch" in ds.dims else ds
        cells[br] = {v: _num(d[v].values) for v in _CELL}
        cells[br]["regime"] = d["regime"].values.astype(str).tolist()
        cells[br]["status"] = d["status"].values.astype(str).tolist()
    p["cells"] = cells
    p["bistable"] = ds["bistable"].values.astype(bool).tolist() if "bistable" in ds else None
    p["runs"] = _stored(ds, blob)
    return p


def _continuation(ds, name):
    key = str(ds.attrs["parameter"])
    p = _base(ds, name, "continuation")
    from ..sweep.bifurcation import KEY_NAMES

    p["x"] = {"key": key, "name": KEY_NAMES.get(key, key), "dim": str(ds.attrs.get("dimension", "dimensionless"))}
    pts = {v: _num(ds[v].values) for v in ("bit_speed_max", "bit_speed_min", "period", "stick_fraction", "multiplier")}
    pts.update(value=_num(ds[key].values), branch=ds["branch"].values.astype(int).tolist(),
               kind=ds["kind"].values.astype(str).tolist(), stable=ds["stable"].values.astype(bool).tolist())
    p["points"] = pts
    sp = []
    for k, v, b in zip(ds["special_kind"].values.astype(str), ds["special_value"].values, ds["special_branch"].values):
        on = np.flatnonzero(ds["branch"].values == b)
        j = on[np.argmin(np.abs(ds[key].values[on] - v))] if on.size else None
        sp.append({"kind": k, "value": float(v), "branch": int(b),
                   "bit_speed_max": None if j is None else _num(ds["bit_speed_max"].values[j])})
    p["special"] = sp
    return p


def run_series(ds, blob):
    """A run dataset's plotted series (decimated evenly to at most :data:`RUN_MAX_SAMPLES`), packed."""
    n = ds.sizes["time"]
    step = max(1, int(np.ceil(n / RUN_MAX_SAMPLES)))
    d = ds.isel(time=slice(None, None, step))
    series = {"time": d["time"].values}
    for k in (*RUN_VARS, *RGD_VARS):
        if k != "time" and k in d:
            series[k] = d[k].values
    return {k: blob.q16(np.asarray(v, dtype=float)[None, :]) for k, v in series.items()}


def _run(ds, name, blob):
    p = _base(ds, name, "run")
    p["series"] = run_series(ds, blob)
    p["regime"] = str(ds.attrs.get("steady_regime", ""))
    p["status"] = str(ds.attrs.get("status", ""))
    p["period"] = _num(ds.attrs.get("steady_period", np.nan))
    p["variant"] = "rgd" if ds.attrs.get("model") == "rgd" else "wave" if "string_speed" in ds else "torsional"
    if "string_speed" in ds:
        p["depth_time"] = depth_time(ds, blob)
    return p


def depth_time(ds, blob):
    """A string run's speed along the string (depth × time, decimated to :data:`DEPTH_TIME_MAX` instants)."""
    n = ds.sizes["time"]
    step = max(1, int(np.ceil(n / DEPTH_TIME_MAX)))
    d = ds.isel(time=slice(None, None, step))
    return {"depth": _num(d["depth"].values), "time": blob.f64(d["time"].values),
            "speed": blob.q16(d["string_speed"].transpose("depth", "time").values), "step": step,
            "wave_time": _num(ds.attrs.get("wave_time", np.nan)), "elements": int(ds.attrs.get("elements", d.sizes["depth"]))}


def _sensitivity(ds, name):
    p = _base(ds, name, "sensitivity")
    p["method"] = str(ds.attrs.get("method", ""))
    p["output"] = str(ds.attrs.get("output", ""))
    p["output_units"] = str(ds.attrs.get("output_units", ""))
    p["params"] = ds["param"].values.astype(str).tolist()
    idx = {}
    for v in ("S1", "ST", "mu_star", "sigma", "mu"):
        if v in ds and ds[v].dims == ("param",):
            conf = f"{v}_conf"
            idx[v] = {"value": _num(ds[v].values), "conf": _num(ds[conf].values) if conf in ds else None}
    if not idx:  # one-at-a-time: the output's swing over each range
        for v in ds.data_vars:
            if ds[v].dims == ("param",) and np.issubdtype(ds[v].dtype, np.number) and v not in ("low", "high"):
                idx[str(v)] = {"value": _num(ds[v].values), "conf": None}
    p["indices"] = idx
    return p


def panel(ds, name, blob, overlays=()):
    """The page's panel of one result dataset (its ``stickslip_kind`` decides which)."""
    from ..errors import DataError

    kind = result_kind(ds, name)
    if kind == "map":
        return _map(ds, name, blob, overlays)
    if kind == "bifurcation":
        return _bifurcation(ds, name, blob)
    if kind == "continuation":
        return _continuation(ds, name)
    if kind == "run":
        return _run(ds, name, blob)
    if kind == "sensitivity":
        return _sensitivity(ds, name)
    if kind == "torque and drag":
        from .wellpanels import torque_drag_panel

        return torque_drag_panel(ds, name, blob)
    if kind in ("log analysis", "field log"):
        from .wellpanels import log_panel

        return log_panel(ds, name, blob)
    raise DataError(name, f"the explorer draws {', '.join(SUPPORTED)} results, not a {kind} result")
