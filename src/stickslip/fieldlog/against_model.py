"""The well model against the log, stand by stand: predicted and observed regime and severity,
and the operating window (RPM × WOB) at the stand's depth with the log's point in it.

For each on-bottom stand of an analysis (:func:`stickslip.fieldlog.analyze_log`) the well
(``model = "multi_section"``) is set to the stand: its first section (the drill pipe) lengthened or
shortened so that the string reaches the stand's bit depth — with a ``[well]`` and
``[[component]]`` config, ``well.bit_depth`` set to it, so the top component is stretched to the
surface and the wall contact follows the well's torque and drag at that depth — the element count held at the
well's own (so one compiled engine serves every stand), the top-drive speed and the WOB at the
stand's means. It is simulated from rest (the config's ``[simulation]``) and its steady-state
metrics (:func:`stickslip.metrics`) give the predicted regime and severity (stickslip's
definition). With ``window=(n_rpm, n_wob)`` a stick-slip map around the log's point
(``span`` × its RPM and WOB, e.g. 0.5 → from 50 % to 150 %) is computed per stand.
"""

from __future__ import annotations

import numpy as np

from ..errors import DataError
from .severity import REGIMES

__all__ = ["model_against_log", "stand_config"]

_REGIME_CODE = {"steady": 1, "oscillating": 2, "stick-slip": 3, "stuck": 3}


def _predicted(m, threshold):
    """The model's regime by the log's rules: stick-slip (or stuck) as the engine finds it, else
    oscillating when its severity exceeds the log's ``oscillation_threshold``, else steady (a slowly
    decaying oscillation the engine calls "oscillating" reads as steady on the log, as it would)."""
    if m["regime"] in ("stick-slip", "stuck"):
        return 3
    if m["regime"] == "unknown" or not np.isfinite(m["severity"]):
        return 0
    return 2 if m["severity"] > threshold else 1


def stand_config(config, depth, rpm, wob):
    """The well reaching ``depth`` (m) at surface speed ``rpm`` (rad/s) and ``wob`` (N)."""
    from ..config import load_config

    cfg = load_config(config)
    if cfg.model != "multi_section":
        raise DataError("well", f"the model against the log needs a multi_section well, got {cfg.model!r}")
    n = int(cfg.params.elements)
    d = cfg.to_dict()
    if "component" in d:  # [well] + [[component]]: the well's own string reaching the bit depth
        _reach_components(d, depth)
    else:
        lengths = [s.length for s in _sections(cfg)]
        pipe = depth - sum(lengths[1:])
        if not pipe > 0:
            raise DataError("well", f"a bit depth of {depth:.1f} m is above the bottom-hole assembly "
                                    f"({sum(lengths[1:]):.1f} m)")
        d["section"][0]["length"] = float(pipe)
    d["discretization"] = {"elements": n}
    d.setdefault("top_drive", {})["speed"] = float(rpm)
    d.setdefault("bit", {})["wob"] = float(wob)
    return load_config(d)


def _reach_components(d, depth):
    """``[[component]]`` listed from the bit up, the top one stretched to the surface: the string at
    bit depth ``depth`` is the same components with ``well.bit_depth = depth`` (the survey extended
    along its last direction below its last station); its wall contact comes from that well's
    torque and drag, as for the whole well. A depth above the components below the top one is
    refused when the config is loaded (one line naming the component)."""
    d["well"]["bit_depth"] = float(depth)


def _sections(cfg):
    from types import SimpleNamespace

    p = cfg.params
    lengths = np.diff(p.depth)
    sec = np.asarray(p.element_section)
    return [SimpleNamespace(length=float(lengths[sec == s].sum())) for s in np.unique(sec)]


def model_against_log(analysis, config, *, window=None, span=0.5, severity=None):
    """Predicted against observed, per on-bottom stand (see the module docstring).

    Returns
    -------
    xarray.Dataset
        The analysis with, on ``stand``: ``predicted_regime`` (codes of ``regime_names``),
        ``predicted_severity`` (stickslip's definition), ``predicted_stick_fraction``,
        ``regime_agrees``; with ``window``: ``window_rpm`` (stand, window_x), ``window_wob``
        (stand, window_y), ``window_regime`` and ``window_severity`` (stand, window_x, window_y).
    """
    from .. import metrics, simulate
    from .severity import SeveritySettings

    threshold = (severity or SeveritySettings()).oscillation_threshold
    out = analysis.copy()
    n = out.sizes.get("stand", 0)
    reg, sev, stick = np.zeros(n, np.int8), np.full(n, np.nan), np.full(n, np.nan)
    maps = []
    for i in range(n):
        depth = float(out["stand_depth_bottom"].values[i])
        rpm, wob = float(out["stand_rpm"].values[i]), float(out["stand_wob"].values[i])
        cfg = stand_config(config, depth, rpm, wob)
        m = metrics(simulate(cfg))
        reg[i] = _predicted(m, threshold)
        sev[i], stick[i] = m["severity"], m["stick_fraction"]
        if window is not None:
            maps.append(_window(cfg, rpm, wob, window, span, threshold))
    names = ", ".join(f"{i} {r}" for i, r in enumerate(REGIMES))
    out["predicted_regime"] = ("stand", reg, {"long_name": f"the well model's regime: {names}"})
    out["predicted_severity"] = ("stand", sev, {"units": "1", "long_name": "the model's (max - min)/(2 mean) of the bit speed"})
    out["predicted_stick_fraction"] = ("stand", stick, {"units": "1"})
    out["regime_agrees"] = ("stand", reg == out["stand_regime"].values, {"long_name": "predicted regime = observed"})
    if maps:
        for k, dims in (("window_rpm", ("stand", "window_x")), ("window_wob", ("stand", "window_y")),
                        ("window_regime", ("stand", "window_x", "window_y")),
                        ("window_severity", ("stand", "window_x", "window_y"))):
            out[k] = (dims, np.stack([m[k] for m in maps]))
    out.attrs["model_against_log"] = f"{int(np.sum(reg == out['stand_regime'].values))} of {n} stands agree"
    return out


def _window(cfg, rpm, wob, window, span, threshold):
    from ..sweep.maps import stick_slip_map

    nx, ny = window
    xs = np.linspace(rpm * (1 - span), rpm * (1 + span), nx)
    ys = np.linspace(wob * (1 - span), wob * (1 + span), ny)
    m = stick_slip_map(cfg, x=("top_drive.speed", list(xs)), y=("bit.wob", list(ys)), progress=False)
    reg = m["regime"].transpose("top_drive.speed", "bit.wob").values
    sev = m["severity"].transpose("top_drive.speed", "bit.wob").values
    regime = np.vectorize(lambda r, s: _predicted({"regime": str(r), "severity": s}, threshold))(reg, sev)
    return {"window_rpm": xs, "window_wob": ys, "window_regime": regime.astype(np.int8),
            "window_severity": sev}
