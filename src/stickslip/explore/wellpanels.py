"""The explorer's panels of the well results: torque and drag along the string, and a field log's
analysis (its tracks against depth or time).

* ``torque and drag`` (:func:`stickslip.torque_drag`): tension, normal force per length and torque
  against measured depth for each operation, and the well's plan (east–north) and section
  (departure–TVD) views, as ``stickslip.plotting.well.plot_torque_drag`` draws them.
* ``log analysis`` (:func:`stickslip.fieldlog.analyze_log`; a raw ``field log`` is analysed first):
  the surface (and downhole, estimated bit) RPM, torque, WOB and the severities of every sample,
  against hole depth (on-bottom drilling samples) or time (all samples), the stick-slip windows
  shaded, and the stands' verdicts. The tracks go to the blob as float32 (a log's gaps stay NaN).
"""

from __future__ import annotations

import json

import numpy as np

from .units import unit_table

__all__ = ["torque_drag_panel", "log_panel"]

#: log tracks the page draws: variable -> (track, label, dimension)
LOG_TRACKS = {
    "surface_rpm": ("rpm", "surface", "angular_speed"),
    "downhole_rpm": ("rpm", "downhole", "angular_speed"),
    "bit_speed_estimate": ("rpm", "bit, estimated", "angular_speed"),
    "surface_torque": ("torque", "surface torque", "torque"),
    "wob": ("wob", "WOB", "force"),
    "severity_bit_speed": ("severity", "(max−min)/(2·mean) bit speed (ours)", "dimensionless"),
    "severity_operator_torque": ("severity", "(max−min)/mean surface torque (operator)", "dimensionless"),
    "severity_operator_downhole_rpm": ("severity", "(max−min)/mean downhole RPM (operator)", "dimensionless"),
}


def _num(a):
    a = np.asarray(a, dtype=float)
    return np.where(np.isfinite(a), a, None).tolist()


def _base(ds, name, kind):
    return {"kind": kind, "name": name, "title": str(ds.attrs.get("title", kind)), "model": str(ds.attrs.get("model", "")),
            "units": unit_table(False), "config": str(ds.attrs.get("config", ""))}


def torque_drag_panel(ds, name, blob):
    """The panel of a torque-and-drag result (profiles: float64 in the blob)."""
    p = _base(ds, name, "torque and drag")
    d = ds if "operation" in ds.dims else ds.expand_dims("operation")
    ops = [str(o) for o in np.atleast_1d(d["operation"].values)]
    north, east = ds["north"].values, ds["east"].values
    departure = np.concatenate([[0.0], np.cumsum(np.hypot(np.diff(north), np.diff(east)))])
    p["operations"] = ops
    p["depth"] = blob.f64(ds["depth"].values)
    p["profiles"] = {v: [blob.f64(d[v].values[i]) for i in range(len(ops))] for v in ("tension", "normal_force", "torque")}
    p["path"] = {"north": blob.f64(north), "east": blob.f64(east), "tvd": blob.f64(ds["tvd"].values),
                 "departure": blob.f64(departure)}
    p["summary"] = {v: _num(d[v].values) for v in ("hookload", "surface_torque", "wob")}
    p["casing_shoe"] = float(ds.attrs.get("casing_shoe", 0.0))
    p["subtitle"] = f"{ds.attrs.get('components', '')}; {ds.attrs.get('model', 'soft string')}"
    return p


def log_panel(ds, name, blob):
    """The panel of a log analysis (a raw field log is analysed with the defaults first)."""
    if ds.attrs.get("stickslip_kind") == "field log":
        from ..fieldlog.analyze import analyze_log

        ds = analyze_log(ds)
    p = _base(ds, name, "log analysis")
    p["source"] = str(ds.attrs.get("source", "log"))
    p["regime_names"] = json.loads(ds.attrs.get("regime_names", '["n/a", "steady", "oscillating", "stick-slip"]'))
    p["time"] = blob.f64(ds["time"].values.astype(float))
    p["depth"] = blob.f32(ds["hole_depth"].values)
    p["activity"] = blob.f32(ds["activity"].values)
    p["regime"] = blob.f32(ds["regime"].values)
    p["tracks"] = [{"var": v, "track": t, "label": lab, "dim": dim, "values": blob.f32(ds[v].values)}
                   for v, (t, lab, dim) in LOG_TRACKS.items() if v in ds]
    stands = []
    for i in range(ds.sizes.get("stand", 0)):
        s = {k: float(ds[f"stand_{k}"].values[i]) for k in ("start", "end", "depth_top", "depth_bottom", "rpm", "wob")}
        s["regime"] = p["regime_names"][int(ds["stand_regime"].values[i])]
        if "predicted_regime" in ds:
            s["predicted"] = p["regime_names"][int(ds["predicted_regime"].values[i])]
        stands.append(s)
    p["stands"] = stands
    return p
