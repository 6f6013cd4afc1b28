"""The explorer in a real browser (headless Debian Chromium, Selenium): hover, click, units, export,
side-by-side maps, live mode; no console error and no request leaving the machine."""

from __future__ import annotations

import math
import socket
import threading
import time

import numpy as np
import pytest

from stickslip.explore import browser as B
from stickslip.explore import explore
from stickslip.io import load_dataset

_SKIP = B.skip_reason()
pytestmark = pytest.mark.skipif(_SKIP is not None, reason=f"browser tests: {_SKIP}")
RPM = 30.0 / math.pi


@pytest.fixture(scope="module")
def drv():
    d = B.browser()
    yield d
    d.quit()


@pytest.fixture(scope="module")
def page(sweeps, drv):
    """The page of the map and the bifurcation diagram, opened once; (datasets, driver)."""
    m, b = load_dataset(sweeps["map"]), load_dataset(sweeps["bifurcation"])
    path = sweeps["dir"] / "explore.html"
    explore([m, b], path, ["map", "bifurcation"])
    B.console_errors(drv), B.requests_made(drv)  # drop the logs of the blank start page
    drv.get(path.as_uri())
    B.wait_ready(drv)
    return {"map": m, "bifurcation": b, "path": path}


def js(drv, code, *args):
    return drv.execute_script(code, *args)


PANEL = "const p = window.stickslipExplorer.panels.find((q) => q.name === arguments[0]);"


def cell_position(drv, name, i, j):
    """Viewport pixel of the map cell (i, j) of panel ``name``."""
    return js(drv, PANEL + """
      const gd = p.plot, xa = gd._fullLayout.xaxis, ya = gd._fullLayout.yaxis, r = gd.getBoundingClientRect();
      const t = gd.data[0];
      return [r.left + xa._offset + xa.l2p(t.x[arguments[1]]), r.top + ya._offset + ya.l2p(t.y[arguments[2]])];""",
              name, i, j)


def pointer(drv, x, y, click=False):
    from selenium.webdriver.common.action_chains import ActionChains
    from selenium.webdriver.common.actions.action_builder import ActionBuilder

    a = ActionBuilder(drv)
    a.pointer_action.move_to_location(int(x) + 1, int(y) + 1)  # off the cell's exact centre line
    a.pointer_action.move_to_location(int(x), int(y))
    if click:
        a.pointer_action.click()
    a.perform()
    ActionChains(drv).pause(0.1).perform()


def set_units(drv, system):
    from selenium.webdriver.support.ui import Select

    Select(drv.find_element("id", "units")).select_by_value(system)


def test_page_opens_offline_without_console_errors(page, drv):
    assert js(drv, "return document.body.dataset.ready") == "1"
    assert js(drv, "return document.getElementById('message').textContent") == ""
    assert B.console_errors(drv) == []
    urls = B.requests_made(drv)
    assert any(u.startswith("file:") for u in urls)
    assert B.leaving(urls) == [], urls


def test_hover_a_cell_reads_its_values(page, drv):
    set_units(drv, "metric")
    m = page["map"].sel(branch="up")
    x, y = cell_position(drv, "map", 2, 1)
    pointer(drv, x, y)
    text = js(drv, "return Array.from(document.querySelectorAll('.hoverlayer .hovertext')).map((e) => e.textContent).join('|')")
    rpm = float(m["top_drive.speed"][2]) * RPM
    assert f"surface speed: {rpm:.4g} rpm" in text, text
    assert f"weight on bit: {float(m['bit.wob'][1]) * 1e-3:.4g} kN" in text, text
    assert f"regime: {m.regime.values[2, 1]}" in text, text
    sev = float(m.severity.values[2, 1])
    assert f"severity: {float(f'{sev:.4g}'):g}" in text or sev == 0 and "severity: 0" in text, text


def test_click_a_cell_shows_its_stored_run(page, drv):
    m = page["map"]
    x, y = cell_position(drv, "map", 2, 1)
    pointer(drv, x, y, click=True)
    got = js(drv, PANEL + "const ts = p.el.querySelector('.ts');"  # the phase portrait: its fifth trace
                  "return [ts.data.slice(0, 4).map((t) => [t.x, t.y]), ts.data[4].x, p.run.title];", "map")
    k = int(np.flatnonzero((m.run_branch.values == "up") & (m.run_index.values == [2, 1]).all(axis=1))[0])
    for (tx, ty), var, f in zip(got[0], ("bit_speed", "top_speed", "bit_torque", "surface_torque"),
                                (RPM, RPM, 1e-3, 1e-3)):
        ref = m[f"run_{var}"].values[k].astype(float)
        tol = (ref.max() - ref.min()) / 65535 / 2 * (1 + 1e-6) + 1e-9  # the page's 16-bit levels
        assert np.max(np.abs(np.array(ty, float) / f - ref)) <= tol, var
        t = m.run_time.values[k].astype(float)
        assert np.max(np.abs(np.array(tx, float) - t)) <= (t.max() - t.min()) / 65535 / 2 * (1 + 1e-6)
    twist = m.run_twist.values[k].astype(float)
    assert np.max(np.abs(np.array(got[1], float) - twist)) <= np.ptp(twist) / 65535 / 2 * (1 + 1e-6) + 1e-12
    assert str(m.run_regime.values[k]) in got[2]
    assert B.console_errors(drv) == []


def test_units_toggle_relabels_and_rescales(page, drv):
    m = page["map"]
    labels = "return [p.plot._fullLayout.xaxis.title.text, p.plot._fullLayout.yaxis.title.text, p.plot.data[0].x, p.plot.data[0].y," \
             " p.el.querySelector('.ts')._fullLayout.yaxis.title.text];"
    set_units(drv, "SI")
    xl, yl, xs, ys, run_label = js(drv, PANEL + labels, "map")
    assert (xl, yl, run_label) == ("surface speed (rad/s)", "weight on bit (kN)", "speed (rad/s)")
    assert np.allclose(xs, m["top_drive.speed"].values, rtol=1e-12)
    set_units(drv, "US")
    xl, yl, xs, ys, run_label = js(drv, PANEL + labels, "map")
    assert (xl, yl, run_label) == ("surface speed (rpm)", "weight on bit (klbf)", "speed (rpm)")
    assert np.allclose(ys, m["bit.wob"].values / 4448.2216152605, rtol=1e-12)  # 100 kN = 22.48 klbf
    assert np.allclose(xs, m["top_drive.speed"].values * RPM, rtol=1e-12)
    set_units(drv, "metric")


def test_bifurcation_click_and_csv(page, drv):
    b = page["bifurcation"]
    i = 3
    js(drv, PANEL + "const t = p.plot.data.findIndex((d) => d.customdata && d.customdata.some((c) => c[0] === arguments[1] && c[1] === 'down'));"
                    "const n = p.plot.data[t].customdata.findIndex((c) => c[0] === arguments[1]);"
                    "p.plot.emit('plotly_click', {points: [{customdata: p.plot.data[t].customdata[n], data: p.plot.data[t]}]});",
       "bifurcation", i)
    k = int(np.flatnonzero((b.run_branch.values == "down") & (b.run_index.values[:, 0] == i))[0])
    y = np.array(js(drv, PANEL + "return p.el.querySelector('.ts').data[0].y;", "bifurcation"), float) / RPM
    ref = b.run_bit_speed.values[k].astype(float)
    assert np.max(np.abs(y - ref)) <= np.ptp(ref) / 65535 / 2 * (1 + 1e-6) + 1e-9
    text = js(drv, PANEL + "return csv(p);", "bifurcation")
    rows = text.strip().splitlines()
    assert rows[0].startswith("top_drive.speed (rpm),branch,regime,severity") and len(rows) == 1 + b["regime"].size
    first = rows[1].split(",")
    assert math.isclose(float(first[0]), float(b["top_drive.speed"][0]) * RPM, rel_tol=1e-12)
    assert first[2] == str(b.regime.sel(branch="up").values[0])


def test_side_by_side_maps_share_their_axes(sweeps, drv, tmp_path):
    m = load_dataset(sweeps["map"])
    path = tmp_path / "three.html"
    explore([m, m, m], path, ["stiff PI", "SoftTorque", "Z-Torque"])
    drv.get(path.as_uri())
    B.wait_ready(drv)
    js(drv, PANEL + "Plotly.relayout(p.plot, {'xaxis.range[0]': 60, 'xaxis.range[1]': 120});", "stiff PI")
    ranges = js(drv, "return window.stickslipExplorer.panels.map((p) => p.plot._fullLayout.xaxis.range);")
    assert np.allclose(ranges, [[60, 120]] * 3)
    tops = js(drv, "return window.stickslipExplorer.panels.map((p) => Math.round(p.el.getBoundingClientRect().top));")
    assert len(set(tops)) == 1  # in one row
    assert B.console_errors(drv) == [] and B.leaving(B.requests_made(drv)) == []


def _free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.fixture(scope="module")
def server(sweeps):
    import uvicorn

    from stickslip.explore.serve import app

    port = _free_port()
    srv = uvicorn.Server(uvicorn.Config(app(str(sweeps["map"])), host="127.0.0.1", port=port, log_level="warning"))
    th = threading.Thread(target=srv.run, daemon=True)
    th.start()
    for _ in range(200):
        if srv.started:
            break
        time.sleep(0.05)
    yield f"http://127.0.0.1:{port}/"
    srv.should_exit = True
    th.join(10)


def test_live_click_runs_the_engine_within_a_second(server, drv, sweeps):
    B.console_errors(drv), B.requests_made(drv)
    drv.get(server)
    B.wait_ready(drv)
    x, y = cell_position(drv, "map", 1, 2)
    # the page says when the run is drawn (one wait, no WebDriver polling beside the drawing)
    js(drv, "window.__shown = new Promise((r) => document.addEventListener('stickslip:run-shown', (e) => r(e.detail), {once: true}));")
    t0 = time.perf_counter()
    pointer(drv, x, y, click=True)
    drv.set_script_timeout(30)
    timing = drv.execute_async_script("window.__shown.then(arguments[arguments.length - 1]);")
    wall = time.perf_counter() - t0  # with the WebDriver's own round trips
    assert js(drv, PANEL + "return p.run.source === 'live' && p.el.querySelector('.ts').data.length === 5;", "map")
    shown = js(drv, PANEL + "return (p.run.shownAt - p.clickedAt) / 1e3;", "map")  # the page's clock: click to drawn
    assert shown == pytest.approx(timing["total"] / 1e3, abs=2e-3)
    parts = ", ".join(f"{k} {timing[k]:.0f} ms" for k in ("engine", "server", "answer", "draw"))
    print(f"live click: drawn {shown * 1e3:.0f} ms after the click ({parts}; {wall:.2f} s through WebDriver)")
    assert 0 < shown < 1.0, f"live run shown {shown:.2f} s after the click ({parts}; {wall:.2f} s through WebDriver)"
    title = js(drv, PANEL + "return p.run.title;", "map")
    m = load_dataset(sweeps["map"])
    assert f"{float(m['top_drive.speed'][1]) * RPM:.4g} rpm" in title and "live run" in title
    urls = B.requests_made(drv)
    assert B.leaving(urls, allowed_hosts=("127.0.0.1",)) == [], urls
    assert any(u.endswith("/api/run") for u in urls)


def test_live_form_error_is_one_line_and_server_stays_up(server, drv):
    from selenium.webdriver.support.ui import WebDriverWait

    if not drv.current_url.startswith(server):
        drv.get(server)
        B.wait_ready(drv)
    box = drv.find_element("css selector", "#live-form input[name='bit.wob']")
    box.clear()
    box.send_keys("heavy")
    drv.find_element("css selector", "#live-form button").click()
    WebDriverWait(drv, 10).until(lambda d: js(d, "return document.getElementById('message').className") == "error")
    msg = js(drv, "return document.getElementById('message').textContent")
    assert "bit.wob" in msg and "\n" not in msg, msg
    box.clear()
    box.send_keys("120 kN")
    drv.find_element("css selector", "#live-form button").click()
    WebDriverWait(drv, 10).until(lambda d: js(d, "return document.getElementById('message').textContent").startswith("ran "))
    assert "bit.wob = 120 kN" in js(drv, "return window.stickslipExplorer.panels[0].run.title")
    # the console shows the 400 answer of the refused value as a failed resource load, and nothing else
    errs = [e for e in B.console_errors(drv) if "/api/run" not in e or "400" not in e]
    assert errs == []
