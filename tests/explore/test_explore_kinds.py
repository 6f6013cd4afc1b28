"""The explorer's panels of the result kinds added after it (no browser): torque and drag, a log
analysis, a bit–rock (rgd) run and a wave-solver run carry the dataset's numbers into the page."""

from __future__ import annotations

import base64
import gzip
import json
import re

import numpy as np
import pytest

from stickslip.cli import main
from stickslip.explore import explore_html
from stickslip.explore.blob import LEVELS
from stickslip.io import load_dataset


def page_data(text):
    """The page's panels (JSON) and its decoded binary blob."""
    data = json.loads(re.search(r'id="explorer-data">(.*?)</script>', text, re.S).group(1))
    blob = gzip.decompress(base64.b64decode(re.search(r'id="explorer-blob">(.*?)</script>', text, re.S).group(1)))
    return data, blob


def read(blob, spec):
    """An array of the blob as the page reads it (f64, f32, or the rows of a 16-bit series)."""
    if "f64" in spec:
        return np.frombuffer(blob, "<f8", spec["n"], spec["f64"])
    if "f32" in spec:
        return np.frombuffer(blob, "<f4", spec["n"], spec["f32"])
    d = np.frombuffer(blob, "<u2", spec["rows"] * spec["cols"], spec["q16"]).reshape(spec["rows"], spec["cols"])
    q = np.cumsum(d.astype(np.int64), axis=1) % 65536
    lo, hi = read(blob, spec["lo"]), read(blob, spec["hi"])
    return lo[:, None] + q * ((hi - lo) / LEVELS)[:, None]


def within_a_level(got, ref):
    ref = np.asarray(ref, float)
    return np.max(np.abs(got - ref)) <= np.ptp(ref) / LEVELS / 2 * (1 + 1e-6) + 1e-12


def one_panel(path):
    ds = load_dataset(path)
    data, blob = page_data(explore_html(ds))
    (p,) = data["panels"]
    return ds, p, blob


def test_torque_drag_profiles_and_path(results):
    ds, p, blob = one_panel(results["torque_drag"])
    assert p["kind"] == "torque and drag" and p["operations"] == [str(o) for o in ds.operation.values]
    assert np.array_equal(read(blob, p["depth"]), ds.depth.values)
    for v in ("tension", "normal_force", "torque"):
        for i, op in enumerate(p["operations"]):
            assert np.array_equal(read(blob, p["profiles"][v][i]), ds[v].sel(operation=op).values), (v, op)
    dep = read(blob, p["path"]["departure"])
    assert dep[0] == 0 and np.all(np.diff(dep) >= 0)
    assert dep[-1] == pytest.approx(np.sum(np.hypot(np.diff(ds.north.values), np.diff(ds.east.values))), rel=1e-12)
    assert p["summary"]["hookload"] == pytest.approx(ds.hookload.values.tolist(), rel=1e-15)
    assert p["units"]["length"]["US"] == ["ft", pytest.approx(1 / 0.3048)]
    assert p["units"]["force_per_length"]["US"][0] == "lbf/ft" and p["units"]["force"]["metric"] == ["kN", 1e-3]


def test_log_tracks_keep_their_gaps(results):
    ds = load_dataset(results["log"])
    gap = ds.copy(deep=True)
    gap["wob"].values[5:9] = np.nan  # a log's nulls
    data, blob = page_data(explore_html(gap))
    (p,) = data["panels"]
    tracks = {t["var"]: read(blob, t["values"]) for t in p["tracks"]}
    assert {"surface_rpm", "surface_torque", "wob", "severity_bit_speed"} <= set(tracks)
    w = tracks["wob"]
    assert np.isnan(w[5:9]).all() and np.array_equal(np.isnan(w), np.isnan(gap.wob.values))
    assert np.allclose(w, gap.wob.values.astype(np.float32), equal_nan=True, rtol=0)
    assert np.array_equal(read(blob, p["depth"]), ds.hole_depth.values.astype(np.float32))
    assert np.array_equal(read(blob, p["time"]), ds.time.values.astype(float))
    names = json.loads(ds.attrs["regime_names"])
    assert [s["regime"] for s in p["stands"]] == [names[int(r)] for r in ds.stand_regime.values]
    assert [s["depth_bottom"] for s in p["stands"]] == ds.stand_depth_bottom.values.tolist()


def test_raw_field_log_is_analysed_first(results):
    """A ``field log`` (read_log) is analysed with the defaults, as its plot is."""
    from stickslip.fieldlog.analyze import analyze_log

    ds = load_dataset(results["log"])
    raw = ds[["surface_rpm", "surface_torque", "wob", "hookload", "bit_depth", "hole_depth", "block_position",
              "downhole_rpm"]].assign_attrs(stickslip_kind="field log", source="raw")
    data, blob = page_data(explore_html(raw))
    (p,) = data["panels"]
    ref = analyze_log(raw)
    assert p["kind"] == "log analysis" and len(p["stands"]) == ref.sizes["stand"] > 0
    assert np.array_equal(read(blob, p["regime"]), ref.regime.values.astype(np.float32))


def test_rgd_run_carries_wob_depth_of_cut_and_phases(results):
    ds, p, blob = one_panel(results["rgd"])
    assert p["kind"] == "run" and p["variant"] == "rgd"
    s = {k: read(blob, v)[0] for k, v in p["series"].items()}
    for k in ("time", "wob", "bit_torque", "depth_of_cut", "bit_speed", "twist"):
        assert within_a_level(s[k], ds[k].values), k
    for k in ("lifted", "stuck"):  # 0/1 exactly: the shaded phases
        assert np.array_equal(s[k], ds[k].values.astype(float)), k
    assert ds.stuck.values.any()
    assert p["units"]["force"]["metric"][0] == "kN" and p["units"]["depth_of_cut"]["metric"] == ["mm/rev", 1e3]


def test_wave_run_depth_time_picture(results, monkeypatch):
    from stickslip.explore import panels

    ds, p, blob = one_panel(results["wave"])
    assert p["variant"] == "wave"
    dt = p["depth_time"]
    speed = read(blob, dt["speed"])
    assert speed.shape == (ds.sizes["depth"], ds.sizes["time"]) and dt["depth"] == ds.depth.values.tolist()
    ref = ds.string_speed.transpose("depth", "time").values
    assert all(within_a_level(speed[j], ref[j]) for j in range(ref.shape[0]))
    assert dt["wave_time"] == ds.attrs["wave_time"] and dt["elements"] == ds.attrs["elements"]
    monkeypatch.setattr(panels, "DEPTH_TIME_MAX", 300)  # a long run: decimated evenly in time
    data, blob = page_data(explore_html(ds))
    dt = data["panels"][0]["depth_time"]
    t = read(blob, dt["time"])
    assert len(t) <= 300 and np.array_equal(t, ds.time.values[::dt["step"]])


def test_cli_writes_the_new_kinds_side_by_side(results, tmp_path):
    out = tmp_path / "kinds.html"
    paths = [str(results[k]) for k in ("torque_drag", "log", "rgd", "wave")]
    assert main(["explore", *paths, "-o", str(out)]) == 0
    data, _ = page_data(out.read_text(encoding="utf-8"))
    assert [q["kind"] for q in data["panels"]] == ["torque and drag", "log analysis", "run", "run"]
