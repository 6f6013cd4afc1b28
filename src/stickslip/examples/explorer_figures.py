"""The explorer's screenshots in docs/figures/: a map, a clicked run, three controllers side by side.

    python examples/explorer_figures.py [--out docs/figures] [--rpm 20:200:19] [--wob 20:200:10]
    python examples/explorer_figures.py --kinds     # only the panels of the other kinds (seconds)

Computes an RPM x WOB map (up and down) of the shipped full-scale string and the maps of the
Aarsnes-Shor 2-DOF well under the stiff PI, SoftTorque and Z-Torque drives (stickslip.tune), each
with up to 60 runs stored, writes them and their explorer pages next to the figures (explorer_*.nc, explorer_*.html) and
screenshots them in headless Chromium (stickslip.explore.browser). With ``--kinds``: the panels of
a torque-and-drag result, a log analysis, an rgd run and a wave-solver run instead
(explorer_torque_drag.png, explorer_log.png, explorer_rgd.png, explorer_wave.png).
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import stickslip as ss
from stickslip.explore import browser as B
from stickslip.explore import explore, store_runs

METHODS = {"stiff": "stiff PI", "soft_torque": "SoftTorque", "z_torque": "Z-Torque"}


def hover(drv, i, j):
    """Move the mouse over cell (i, j) of the first map, as a user does."""
    from selenium.webdriver.common.actions.action_builder import ActionBuilder

    x, y = drv.execute_script("""const gd = window.stickslipExplorer.panels[0].plot, r = gd.getBoundingClientRect();
      const xa = gd._fullLayout.xaxis, ya = gd._fullLayout.yaxis, t = gd.data[0];
      return [r.left + xa._offset + xa.l2p(t.x[arguments[0]]), r.top + ya._offset + ya.l2p(t.y[arguments[1]])];""", i, j)
    a = ActionBuilder(drv)
    a.pointer_action.move_to_location(int(x) + 1, int(y) + 1)
    a.pointer_action.move_to_location(int(x), int(y))
    a.perform()
    time.sleep(0.5)


def shoot(drv, page, png, click=None, height=1000, at=None):
    drv.set_window_size(1500, height)
    drv.get(Path(page).resolve().as_uri())
    B.wait_ready(drv)
    if at is not None:
        hover(drv, *at)
    if click is not None:  # stored run number `click` of each map, as a click on its point shows it
        drv.execute_script("window.stickslipExplorer.panels.forEach((p) => showPoint(p, p.runs.index[arguments[0]], "
                           "p.runs.branch[arguments[0]]));", click)
        time.sleep(1.0)
    errors = B.console_errors(drv)
    assert not errors, errors
    drv.save_screenshot(str(png))
    print(f"wrote {png}")


def kinds(out):
    """The torque-and-drag, log-analysis, rgd and wave-run panels: one page, each panel's screenshot."""
    import math
    import tomllib

    from stickslip.fieldlog.analyze import analyze_log
    from stickslip.fieldlog.synthetic import synthetic_log

    rpm = math.pi / 30
    here = Path(__file__).resolve().parent

    def example(name):
        return here / name

    well = ss.load_config(example("aarsnes_shor_well_a.toml"))
    log, _ = synthetic_log(example("full_scale.toml"), [(60 * rpm, 100e3), (150 * rpm, 60e3)], drill_time=120.0)
    wave = tomllib.loads(example("aarsnes_shor_well_a.toml").read_text())
    wave["dynamics"] = {"method": "characteristics"}
    wave.setdefault("simulation", {})["duration"] = 30.0
    results = {"torque_drag": ss.torque_drag(well, "all"), "log": analyze_log(log),
               "rgd": ss.simulate(ss.load_config(example("rgd.toml")).replace({"simulation.duration": 30.0})),
               "wave": ss.simulate(ss.load_config(wave))}
    names = {"torque_drag": "Aarsnes-Shor well A", "log": "synthetic two-stand log", "rgd": "rgd bit, 30 rpm, 30 m/h",
             "wave": "well A on the wave solver"}
    page = out / "explorer_kinds.html"
    explore(list(results.values()), page, list(names.values()), columns=1)
    drv = B.browser()
    try:
        drv.set_window_size(1400, 1500)  # the tallest panel (the wave run's) whole
        drv.get(page.resolve().as_uri())
        B.wait_ready(drv)
        for key, el in zip(results, drv.find_elements("css selector", "section.panel")):
            drv.execute_script("arguments[0].scrollIntoView()", el)
            time.sleep(0.5)
            el.screenshot(str(out / f"explorer_{key}.png"))
            print(f"wrote {out / f'explorer_{key}.png'}")
        errors = B.console_errors(drv)
        assert not errors, errors
    finally:
        drv.quit()


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="docs/figures")
    ap.add_argument("--rpm", default="20:200:19", help="START:STOP:NUM in rpm")
    ap.add_argument("--wob", default="20:200:10", help="START:STOP:NUM in kN")
    ap.add_argument("--kinds", action="store_true", help="only the torque-and-drag, log, rgd and wave panels")
    args = ap.parse_args(argv)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    if args.kinds:
        return kinds(out)
    a, b, n = args.rpm.split(":")
    rpm = ("top_drive.speed", f"{a}rpm:{b}rpm:{n}")
    a, b, n = args.wob.split(":")
    wob = ("bit.wob", f"{a}kN:{b}kN:{n}")
    m = store_runs(ss.stick_slip_map("full_scale.toml", x=rpm, y=wob, initial="both", progress=False), 60)
    m.stickslip.save(out / "explorer_map.nc")
    explore([m], out / "explorer_map.html", ["full-scale string, RPM x WOB"])
    base = ss.load_config("aarsnes_shor_2dof.toml")
    maps = [store_runs(ss.stick_slip_map(base.replace(ss.tune(base, k)), x=rpm, y=wob, progress=False), 60)
            for k in METHODS]
    for k, ds in zip(METHODS, maps):
        ds.stickslip.save(out / f"explorer_{k}.nc")
    explore(maps, out / "explorer_controllers.html", list(METHODS.values()))
    drv = B.browser()
    try:
        shoot(drv, out / "explorer_map.html", out / "explorer_map.png", height=780, at=(7, 5))
        shoot(drv, out / "explorer_map.html", out / "explorer_run.png", click=27, height=1200)
        shoot(drv, out / "explorer_controllers.html", out / "explorer_controllers.png", click=27, height=1200)
    finally:
        drv.quit()


if __name__ == "__main__":
    main()
