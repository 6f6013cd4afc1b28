"""The explorer's other pages in a real browser (headless Debian Chromium, Selenium): continuation,
sensitivity, run and torque-and-drag panels open with no console error and no request leaving the
machine; a real mouse hover reads a value with its unit; the units toggle relabels the axes and
rescales the values; a real click on a bifurcation point shows its stored run."""

from __future__ import annotations

import math
import re

import numpy as np
import pytest

from stickslip.explore import browser as B
from stickslip.explore import explore
from stickslip.io import load_dataset
from test_explore_browser import PANEL, js, set_units

_SKIP = B.skip_reason()
pytestmark = pytest.mark.skipif(_SKIP is not None, reason=f"browser tests: {_SKIP}")
RPM = 30.0 / math.pi
LBF, FT_LBF, FT = 4.4482216152605, 1.3558179483314004, 0.3048
NAMES = ["continuation", "sensitivity", "run", "torque and drag", "bifurcation"]
NUMBER = r"(−?-?[0-9.]+(?:e[-+]?[0-9]+)?)"


@pytest.fixture(scope="module")
def drv():
    d = B.browser()
    yield d
    d.quit()


@pytest.fixture(scope="module")
def page(results, sweeps, drv, tmp_path_factory):
    """One page of the five panels, one per row, opened once."""
    ds = {n: load_dataset(p) for n, p in zip(NAMES, [results["continuation"], results["sensitivity"], results["run"],
                                                    results["torque_drag"], sweeps["bifurcation"]])}
    path = tmp_path_factory.mktemp("kinds") / "kinds.html"
    explore(list(ds.values()), path, NAMES, columns=1)
    B.console_errors(drv), B.requests_made(drv)  # the blank start page's logs
    drv.get(path.as_uri())
    B.wait_ready(drv)
    return ds


def hover_at(drv, name, where, click=False):
    """Scroll panel ``name`` into view, move the mouse (and click) where the JS expression ``where``
    (over ``p``) puts it in the viewport; returns the tooltip's text (a space per line)."""
    from selenium.webdriver.common.action_chains import ActionChains
    from selenium.webdriver.common.actions.action_builder import ActionBuilder

    js(drv, PANEL + "p.el.scrollIntoView({block: 'center'});", name)
    x, y = js(drv, PANEL + f"return (() => {{ {where} }})();", name)
    a = ActionBuilder(drv)
    a.pointer_action.move_to_location(int(x) + 2, int(y) + 1)
    a.pointer_action.move_to_location(int(x), int(y))
    if click:
        a.pointer_action.click()
    a.perform()
    ActionChains(drv).pause(0.2).perform()
    text = js(drv, "return Array.from(document.querySelectorAll('.hoverlayer .hovertext')).map((e) => "
                   "Array.from(e.querySelectorAll('tspan.line')).map((l) => l.textContent).join(' ') || e.textContent).join('|')")
    return text


def at_point(fig, trace, k, xaxis="xaxis", yaxis="yaxis"):
    """JS: the viewport pixel of point ``k`` of trace ``trace`` of figure ``fig``."""
    return (f"const gd = {fig}, xa = gd._fullLayout.{xaxis}, ya = gd._fullLayout.{yaxis}, r = gd.getBoundingClientRect();"
            f"const t = gd.data[{trace}]; return [r.left + xa._offset + xa.l2p(t.x[{k}]), r.top + ya._offset + ya.l2p(t.y[{k}])];")


def number(text, before):
    m = re.search(re.escape(before) + r"\s*" + NUMBER, text)
    assert m, (before, text)
    return float(m.group(1).replace("−", "-"))


def close4(got, ref):
    """Equal as shown to 4 significant digits."""
    return math.isclose(got, ref, rel_tol=6e-4, abs_tol=1e-9)


def labels(drv, name, fig="p.plot"):
    return js(drv, PANEL + f"const L = {fig}._fullLayout; return Object.keys(L).filter((k) => /^[xy]axis[0-9]*$/.test(k))"
                           ".sort().map((k) => (L[k].title || {}).text);", name)


def test_pages_open_offline_without_console_errors(page, drv):
    assert js(drv, "return document.getElementById('message').textContent") == ""
    drawn = js(drv, "return window.stickslipExplorer.panels.map((p) => [p.kind, (p.plot || p.el.querySelector('.ts')).data.length]);")
    assert [k for k, _ in drawn] == ["continuation", "sensitivity", "run", "torque and drag", "bifurcation"]
    assert all(n > 0 for _, n in drawn), drawn
    assert B.console_errors(drv) == []
    urls = B.requests_made(drv)
    assert any(u.startswith("file:") for u in urls) and B.leaving(urls) == [], urls


def test_continuation_hover_and_units(page, drv):
    """In SI units: the axes relabelled, the values rescaled, and a hover reads rad/s."""
    c = page["continuation"]
    set_units(drv, "SI")
    k = js(drv, PANEL + "return p.plot.data.findIndex((t) => / (un)?stable$/.test(t.name));", "continuation")
    assert k >= 0
    xl, yl = labels(drv, "continuation")
    assert (xl, yl) == ("surface speed (rad/s)", "bit speed (max, min over the orbit) (rad/s)")
    xs = js(drv, PANEL + f"return p.plot.data[{k}].x;", "continuation")
    assert np.allclose(xs, c["top_drive.speed"].values, rtol=1e-12)
    j = int(np.flatnonzero(js(drv, PANEL + f"return p.plot.data[{k}].y.map((v) => v !== null);", "continuation"))[3])
    text = hover_at(drv, "continuation", at_point("p.plot", k, j))
    x, y = number(text, "surface speed:"), number(text, "bit speed:")
    assert text.count(" rad/s") == 2, text
    w, bs = c["top_drive.speed"].values, c.bit_speed_max.values
    assert any(close4(x, a) and close4(y, b) for a, b in zip(w, bs)), (text, x, y)


def test_sensitivity_hover_and_units(page, drv):
    """Morris' μ* of the bit speed: SI, then field units (rpm) relabel, rescale, and a hover reads rpm."""
    s = page["sensitivity"]
    set_units(drv, "SI")
    (yl,) = [lab for lab in labels(drv, "sensitivity") if lab.startswith("index")]
    assert yl == "index (rad/s)"
    assert np.allclose(js(drv, PANEL + "return p.plot.data[0].y;", "sensitivity"), s.mu_star.values, rtol=1e-12)
    set_units(drv, "metric")
    (yl,) = [lab for lab in labels(drv, "sensitivity") if lab.startswith("index")]
    assert yl == "index (rpm)"
    j = int(np.argmax(s.mu_star.values))
    bar = f"const b = p.plot.querySelectorAll('.barlayer .trace')[0].querySelectorAll('.point path')[{j}].getBoundingClientRect();" \
          "return [b.left + b.width / 2, b.top + b.height / 2];"
    text = hover_at(drv, "sensitivity", bar)
    param = str(s.param.values[j])
    assert f"{param}:" in text and " rpm" in text, text
    assert close4(number(text, f"{param}:"), float(s.mu_star.values[j]) * RPM), text
    assert close4(number(text, "±"), float(s.mu_star_conf.values[j]) * RPM), text


def test_run_hover_and_units(page, drv):
    """In US field units: the torque axis in kft·lbf with its values; a hover on the bit speed reads rpm."""
    r = page["run"]
    set_units(drv, "US")
    got = js(drv, PANEL + "const ts = p.el.querySelector('.ts'); return [ts._fullLayout.yaxis2.title.text, ts.data[3].y];", "run")
    assert got[0] == "torque (kft·lbf)"
    ref = r.surface_torque.values
    assert np.max(np.abs(np.array(got[1]) * 1e3 * FT_LBF - ref)) <= np.ptp(ref) / 65535 / 2 * (1 + 1e-6)
    k = int(np.argmax(r.bit_speed.values))  # at the peak: far from the top speed's line
    assert js(drv, PANEL + "return p.el.querySelector('.ts').data[0].x.length;", "run") == r.sizes["time"]
    text = hover_at(drv, "run", at_point("p.el.querySelector('.ts')", 0, k))
    t, v = number(text, "time:"), number(text, "bit speed:")
    assert "rpm" in text and " s" in text, text
    i = int(np.argmin(np.abs(r.time.values - t)))
    assert close4(t, float(r.time.values[i])) and close4(v, float(r.bit_speed.values[i]) * RPM), (text, i)


def test_torque_drag_hover_and_units(page, drv):
    """In US field units: klbf, ft, lbf/ft on the axes with the values rescaled; a hover reads them."""
    td = page["torque and drag"]
    set_units(drv, "US")
    got = js(drv, PANEL + "return [p.plot._fullLayout.xaxis.title.text, p.plot._fullLayout.yaxis.title.text, "
                          "p.plot._fullLayout.xaxis2.title.text, p.plot.data[1].x, p.plot.data[1].y];", "torque and drag")
    assert got[:3] == ["tension (klbf)", "measured depth (ft)", "normal force (lbf/ft)"]
    tension = td.tension.sel(operation="pick_up").values  # (rotating and break-off share theirs: no axial friction)
    assert np.allclose(got[3], tension / LBF / 1e3, rtol=1e-12)
    assert np.allclose(got[4], td.depth.values / FT, rtol=1e-12)
    j = int(np.searchsorted(td.depth.values, 1000.0))
    text = hover_at(drv, "torque and drag", at_point("p.plot", 1, j))  # trace 1: pick-up, tension
    assert text.startswith("pick up: tension") and " klbf" in text and " ft" in text, text
    d = number(text, "measured depth:") * FT
    i = int(np.argmin(np.abs(td.depth.values - d)))
    assert close4(d, float(td.depth.values[i]))
    assert close4(number(text, "tension"), float(tension[i]) / LBF / 1e3), text
    assert B.console_errors(drv) == []


def test_bifurcation_real_click_shows_the_stored_run(page, drv):
    b = page["bifurcation"]
    set_units(drv, "metric")
    t = js(drv, PANEL + "return p.plot.data.findIndex((d) => d.name === 'down: max');", "bifurcation")
    cd = js(drv, PANEL + f"return p.plot.data[{t}].customdata.map((c) => c[0]);", "bifurcation")
    n = cd.index(3)
    hover_at(drv, "bifurcation", at_point("p.plot", t, n), click=True)
    from selenium.webdriver.support.ui import WebDriverWait

    WebDriverWait(drv, 5).until(lambda d: js(d, PANEL + "return !!(p.run && p.sel);", "bifurcation"))
    idx, branch = js(drv, PANEL + "return [p.sel.idx[0], p.sel.branch];", "bifurcation")
    assert idx == 3  # the clicked point (its up twin, drawn at the same place, may be the one hit)
    k = int(np.flatnonzero((b.run_branch.values == branch) & (b.run_index.values[:, 0] == idx))[0])
    got = js(drv, PANEL + "const ts = p.el.querySelector('.ts'); return [ts.data.map((d) => d.y), ts.data[0].x, p.run.title];",
             "bifurcation")
    for y, var, f in zip(got[0], ("bit_speed", "top_speed", "bit_torque", "surface_torque"), (RPM, RPM, 1e-3, 1e-3)):
        ref = b[f"run_{var}"].values[k].astype(float)
        assert np.max(np.abs(np.array(y, float) / f - ref)) <= np.ptp(ref) / 65535 / 2 * (1 + 1e-6) + 1e-9, var
    tt = b.run_time.values[k].astype(float)
    assert np.max(np.abs(np.array(got[1]) - tt)) <= np.ptp(tt) / 65535 / 2 * (1 + 1e-6)
    assert f"{branch}: {b.run_regime.values[k]}" in got[2]
    assert B.console_errors(drv) == []
