"""Live mode: the explorer page served on 127.0.0.1, each click or form run made by the engine.

``app(source)`` is a small Starlette application over a config (TOML) or a result (netCDF):

* ``GET /``: the explorer page (as :func:`stickslip.explore.explore` writes it) with a form of the
  keys a user changes most (surface speed, WOB, the drive's gains);
* ``POST /api/run`` with ``{"changes": {key: value}, "branch": ...}``: one run of the config with
  those values (SI numbers or unit strings, ``"70 rpm"``), its last window of samples as JSON, with
  ``elapsed`` (the engine's run, s) and ``server`` (the request's whole time in the server, s).
  A bad value answers 400 with a one-line ``error`` naming the field; the server stays up.

``serve(source, host="127.0.0.1", port=8050)`` runs it with uvicorn until interrupted.

No click compiles or waits for a thread: before serving, :meth:`Live.warm_up` runs the form's
point through the whole request path (values parsed, config changed, the engine compiled or
loaded from numba's cache, the answer encoded; the down branch's stability check too), once in
the main thread and once in the engine's own worker thread, which lives as long as the server.
The page draws that first run at once, so that a click only updates the run's one figure.
"""

from __future__ import annotations

import asyncio
import math
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np

from ..errors import ConfigError, StickSlipError

__all__ = ["app", "serve", "Live", "form_fields"]

#: samples of a live run's window
LIVE_SAMPLES = 1000
#: keys offered in the form, where the config has them
FORM_KEYS = ("top_drive.speed", "bit.wob", "top_drive.kp", "top_drive.ki", "motor.voltage")


def _shown(value, dim):
    """A config value as the form shows it: speeds in rpm, forces in kN, the rest in SI units."""
    from ..units import DIMENSIONS, RPM_PER_RAD_S

    if dim == "angular_speed":
        return f"{value * RPM_PER_RAD_S:.6g} rpm"
    if dim == "force" and abs(value) >= 1e3:
        return f"{value * 1e-3:.6g} kN"
    unit = DIMENSIONS.get(dim, "")
    return f"{value:.6g} {unit}".strip()


def form_fields(cfg):
    """``[{"key", "value"}]`` for the form: the :data:`FORM_KEYS` this config sets and uses."""
    from ..config import _check_key

    out = []
    for key in FORM_KEYS:
        try:
            dim = _check_key(cfg.model, key)
            value = cfg.get(key)
        except (ConfigError, KeyError):
            continue
        if value is None or isinstance(value, str) or (key.startswith("top_drive.k") and cfg.get("top_drive.mode") != "pi"):
            continue
        out.append({"key": key, "value": _shown(float(value), dim)})
    return out


def _value(v):
    if isinstance(v, (int, float)):
        return float(v)
    text = str(v).strip()
    try:
        return float(text)
    except ValueError:
        return text


def _json_list(v):
    """A float array as a JSON-ready list (NaN and infinities as null)."""
    v = np.asarray(v, dtype=float)
    out = v.tolist()
    if not np.isfinite(v).all():
        out = [x if math.isfinite(x) else None for x in out]
    return out


class Live:
    """What the server holds: the base config, the page, and how a run is made."""

    def __init__(self, source):
        from ..config import load_config
        from ..io import load_dataset
        from .stored import config_of, default_window

        path = Path(source)
        if path.suffix.lower() in (".nc", ".nc4", ".netcdf"):
            self.datasets = [load_dataset(path)]
            self.names = [path.stem]
            self.cfg = config_of(self.datasets[0])
            duration = float(self.cfg.get("simulation.duration"))
            self.window = default_window(self.datasets[0], duration) if "period" in self.datasets[0] else min(60.0, duration)
        else:
            from ..simulate import simulate

            self.cfg = load_config(source)
            self.datasets = [simulate(self.cfg)]  # the config's own run, also the engine's warm-up
            self.names = [path.stem or "run"]
            self.window = min(60.0, float(self.cfg.get("simulation.duration")))
        self.warm = self.warm_up()

    def warm_up(self) -> dict:
        """Before the first click: one run through the whole request path (the form's values parsed,
        the config changed, the engine compiled or loaded from numba's cache, the answer encoded),
        and one of the down branch (its linear-stability check) where the result has one. Returns
        the first run, which the page draws at once (so that a click only updates the figure)."""
        values = {f["key"]: f["value"] for f in form_fields(self.cfg)}
        first = self.run(values, None)
        if any("branch" in ds.dims and "down" in ds["branch"].values for ds in self.datasets):
            self.run(values, "down")
        return first

    def page(self) -> str:
        from .page import page_html

        warm = {"series": self.warm["series"], "regime": self.warm["regime"]}
        return page_html(self.datasets, self.names, live={"form": form_fields(self.cfg), "warm": warm},
                         title="stickslip explorer (live)")

    def run(self, changes, branch) -> dict:
        """One run: the JSON the page draws (SI series of the run's last window)."""
        from .stored import _run_point

        if not isinstance(changes, dict):
            raise ConfigError("changes", "expected an object of config keys and values")
        ch = {str(k): _value(v) for k, v in changes.items()}
        for k, v in ch.items():
            if isinstance(v, str) and not v:
                raise ConfigError(k, "empty value")
        cfg = self.cfg.replace(ch) if ch else self.cfg
        t0 = time.perf_counter()
        r = _run_point(cfg, {}, "stable" if branch == "down" else "rest", self.window, LIVE_SAMPLES)
        elapsed = time.perf_counter() - t0
        series = {"time": r["run_time"]}
        series.update({k[len("run_"):]: r[k] for k in r if k.startswith("run_") and isinstance(r[k], np.ndarray)})
        return {"series": {k: _json_list(v) for k, v in series.items()},
                "regime": r["run_regime"], "status": r["run_status"], "elapsed": elapsed}


def app(source):
    """The Starlette application of a config or result file."""
    from starlette.applications import Starlette
    from starlette.requests import Request
    from starlette.responses import HTMLResponse, JSONResponse, Response
    from starlette.routing import Route

    live = Live(source)
    page = live.page()
    # the engine's own thread, kept for the server's life (a pool's idle threads expire, and a new one
    # would make a click wait for it); the warm-up's path is run once more in it
    engine = ThreadPoolExecutor(max_workers=1, thread_name_prefix="stickslip-engine")
    engine.submit(live.warm_up).result()

    async def index(request: Request):
        return HTMLResponse(page)

    async def run(request: Request):
        try:
            body = await request.json()
        except ValueError:
            return JSONResponse({"error": "request body: not JSON"}, status_code=400)
        if not isinstance(body, dict):
            return JSONResponse({"error": "request body: expected a JSON object"}, status_code=400)
        t0 = time.perf_counter()
        try:
            loop = asyncio.get_running_loop()
            out = await loop.run_in_executor(engine, live.run, body.get("changes") or {}, body.get("branch"))
        except StickSlipError as exc:
            return JSONResponse({"error": f"error: {exc}"}, status_code=400)
        except Exception as exc:  # noqa: BLE001 - the server stays up and says what failed, in one line
            return JSONResponse({"error": f"internal error: {type(exc).__name__}: {str(exc).splitlines()[0][:200]}"},
                                status_code=500)
        out["server"] = time.perf_counter() - t0  # the request's time in the server, the engine's run in it
        return JSONResponse(out)

    async def no_icon(request: Request):
        return Response(status_code=204)

    return Starlette(routes=[Route("/", index), Route("/api/run", run, methods=["POST"]), Route("/favicon.ico", no_icon)])


def serve(source, host="127.0.0.1", port=8050):
    """Serve :func:`app` with uvicorn (blocks until interrupted)."""
    import uvicorn

    application = app(source)
    print(f"stickslip explorer on http://{host}:{port}/ (Ctrl-C to stop)", flush=True)
    uvicorn.run(application, host=host, port=port, log_level="warning")
