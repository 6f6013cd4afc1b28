"""``stickslip bifurcation`` and ``stickslip map``: sweeps over one or two config keys.

    stickslip bifurcation CONFIG --vary KEY --values START:STOP:NUM [--initial rest|up|down|both]
                          [-o FILE] [--plot PNG] [--resume] [--scheduler ADDRESS]
    stickslip map CONFIG --x KEY START:STOP:NUM --y KEY START:STOP:NUM [same options]

START and STOP may carry units (``40kN``, ``20rpm``). With ``-o`` finished blocks of points are
checkpointed in ``FILE.checkpoint/``; after an interruption ``--resume`` continues from there.
"""

from __future__ import annotations

import math
import sys

from .._kernel.codes import is_failed
from ..errors import ConfigError
from .common import add_units_option, finish_status, input_config_path, parse_sets

_EPILOG_B = ("example: stickslip bifurcation examples/full_scale.toml --vary top_drive.speed "
             "--values 20rpm:200rpm:37 --initial both -o bif.nc --plot bif.png")
_EPILOG_M = ("example: stickslip map examples/full_scale.toml --x top_drive.speed 20rpm:200rpm:19 "
             "--y bit.wob 40kN:200kN:9 --initial both -o map.nc --plot map.png")


def _common(p):
    p.add_argument("config", help="model config (TOML)")
    p.add_argument("--initial", default="rest", choices=("rest", "up", "down", "both"),
                   help="rest: every point from rest (the paper's); up/down: continuation from the neighbour; "
                        "both: up and down (hysteresis)")
    p.add_argument("--first", choices=("rest", "equilibrium"), help="start of the first point of each continuation "
                   "sweep (default: up from rest, down from steady rotation)")
    p.add_argument("-o", "--output", metavar="FILE", help="write the result to this netCDF file "
                   "(finished blocks are checkpointed in FILE.checkpoint/)")
    p.add_argument("--plot", metavar="PNG", help="write the diagram to this image")
    p.add_argument("--resume", action="store_true", help="continue an interrupted sweep from FILE.checkpoint/")
    p.add_argument("--scheduler", metavar="ADDRESS", help="run on a dask.distributed scheduler (default: local cores)")
    p.add_argument("--max-time", metavar="TIME", help="longest simulated time per point, e.g. '600 s' "
                   "(default: simulation.max_time or duration)")
    p.add_argument("--block-size", type=int, metavar="N", help="points per checkpointed block / dask task (default 256; 512 with continuation)")
    p.add_argument("--set", action="append", metavar="KEY=VALUE", default=[], help="override a config value (repeatable)")
    add_units_option(p)
    p.add_argument("--store-runs", metavar="N", help="after the sweep, simulate up to N points (evenly spread; 'all': "
                   "every point) with the same config and store their time series in the result, for "
                   "'stickslip explore' (a click on a point shows its run)")
    g = p.add_mutually_exclusive_group()
    g.add_argument("--progress", dest="progress", action="store_true", default=None, help="always show a progress bar")
    g.add_argument("--no-progress", dest="progress", action="store_false", help="never show a progress bar")
    p.set_defaults(checkpoint=lambda a: a.output)  # where an interrupted run's finished points are


def register(sub):
    p = sub.add_parser("bifurcation", help="bifurcation diagram: steady bit speeds against one config key",
                       description="Bifurcation diagram: max/min/mean bit speed, period, stick fraction, severity and "
                                   "regime after transients, against one numeric config key.", epilog=_EPILOG_B)
    _common(p)
    p.add_argument("--vary", required=True, metavar="KEY", help="config key to sweep, e.g. top_drive.speed or bit.wob")
    p.add_argument("--values", required=True, metavar="START:STOP:NUM", help="values, e.g. 20rpm:200rpm:37 or 40kN:160kN:13")
    p.set_defaults(func=run_bifurcation)

    m = sub.add_parser("map", help="stick-slip map: regime and severity over two config keys",
                       description="Stick-slip map: regime and severity over two config keys (default surface RPM x WOB); "
                                   "with --initial both, bistable points are marked.", epilog=_EPILOG_M)
    _common(m)
    m.add_argument("--x", nargs=2, metavar=("KEY", "START:STOP:NUM"), default=["top_drive.speed", "20rpm:200rpm:19"],
                   help="x key and values (default: top_drive.speed 20rpm:200rpm:19)")
    m.add_argument("--y", nargs=2, metavar=("KEY", "START:STOP:NUM"), default=["bit.wob", "40kN:200kN:9"],
                   help="y key and values (default: bit.wob 40kN:200kN:9)")
    m.set_defaults(func=run_map)


def _check_outputs(args):
    """Outputs first, before any computation (see :mod:`.outputs`); ``--plot foo`` is foo.png."""
    from .outputs import check_outputs, plot_path

    outputs = []
    if args.output:
        outputs.append(("-o", args.output, []))
    if args.plot:
        args.plot = str(plot_path(args.plot))
        outputs.append(("--plot", args.plot, []))
    check_outputs(outputs, inputs=[input_config_path(args.config)])


def _options(args):
    from .. import load_config

    _check_outputs(args)
    if args.store_runs is not None:
        from ..explore.stored import parse_store_runs

        parse_store_runs(args.store_runs)  # a bad N is refused before the sweep
    if args.resume and not args.output:
        raise ConfigError("--resume", "needs -o FILE: the checkpoint lives next to the output (FILE.checkpoint/)")
    if args.block_size is not None and args.block_size < 1:
        raise ConfigError("--block-size", f"must be a positive integer, got {args.block_size}")
    cfg = load_config(args.config)
    changes = parse_sets(args.set)
    if changes:
        cfg = cfg.replace(changes)
    kw = {"output": args.output, "resume": args.resume, "scheduler": args.scheduler, "progress": args.progress,
              "block_size": args.block_size, "max_time": args.max_time, "first": args.first}
    return cfg, kw


def run_bifurcation(args) -> int:
    from ..sweep.bifurcation import bifurcation

    cfg, kw = _options(args)
    ds = _stored(bifurcation(cfg, args.vary, args.values, args.initial, **kw), args)
    _report(ds)
    _finish(ds, args, "bifurcation")
    return finish_status(ds["status"].values)


def run_map(args) -> int:
    from ..sweep.maps import stick_slip_map

    cfg, kw = _options(args)
    ds = _stored(stick_slip_map(cfg, tuple(args.x), tuple(args.y), args.initial, **kw), args)
    _report(ds)
    _finish(ds, args, "map")
    return finish_status(ds["status"].values)


def _stored(ds, args):
    """With ``--store-runs N``: the result with its points' runs (:func:`stickslip.explore.store_runs`),
    written over the sweep's output."""
    if args.store_runs is None:
        return ds
    from ..explore.stored import parse_store_runs, store_runs
    from ..io import save_dataset

    ds = store_runs(ds, parse_store_runs(args.store_runs))
    if args.output:
        save_dataset(ds, args.output)
    return ds


def _finish(ds, args, kind):
    if args.output:
        print(f"wrote {args.output}")
    if args.plot:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        from ..plotting.sweeps import plot_bifurcation, plot_map

        from ..io import save_figure

        fig = plot_bifurcation(ds) if kind == "bifurcation" else plot_map(ds)
        save_figure(fig, args.plot, dpi=130)
        plt.close(fig)
        print(f"wrote {args.plot}")


def _fmt(v, factor):
    if not math.isfinite(v):
        return "        -"
    v = v * factor
    return f"{0.0 if abs(v) < 1e-9 else v:9.4g}"  # rounding-level values (-1e-29 rpm at a stick) as 0


def _status_counts(statuses) -> str:
    """"7 converged, 2 not converged (1 runaway), 0 failed": by the status's kind (its prefix,
    :mod:`stickslip._kernel.codes`), so every point is counted once."""
    from .._kernel.codes import is_converged, is_failed

    st = [str(s) for s in statuses.ravel()]
    conv = sum(map(is_converged, st))
    failed = sum(map(is_failed, st))
    runaway = sum(s.endswith("runaway") for s in st)
    extra = f" ({runaway} runaway)" if runaway else ""
    return f"{conv} converged, {len(st) - conv - failed} not converged{extra}, {failed} failed"


def _report(ds, file=None):
    """A table per point for short 1-D sweeps, else counts; bistable ranges in engineer's units."""
    import numpy as np

    from ..sweep.bifurcation import bistable_ranges
    from ..sweep.values import display_units

    file = file or sys.stdout
    dims = [d for d in ds["regime"].dims if d != "branch"]
    from ..units import RPM_PER_RAD_S as rpm
    units = {d: display_units(ds[d].attrs.get("dimension", ""), ds[d].values) for d in dims}
    branches = [str(b) for b in ds["branch"].values] if "branch" in ds.dims else [ds.attrs.get("initial", "rest")]
    n = int(ds.attrs.get("n_points", ds["regime"].size))
    if len(dims) == 1 and ds[dims[0]].size <= 60:
        d0 = dims[0]
        lab, f = units[d0]
        print(f"{d0 + ' (' + lab + ')':>22} {'branch':>6} {'regime':>11} {'max rpm':>9} {'min rpm':>9} "
              f"{'mean rpm':>9} {'period s':>9} {'stick %':>8} {'severity':>8}  status", file=file)
        for i, xv in enumerate(ds[d0].values):
            for br in branches:
                p = (ds.sel(branch=br) if "branch" in ds.dims else ds).isel({d0: i})
                print(f"{xv * f:22.5g} {br:>6} {p.regime.values!s:>11} {_fmt(float(p.bit_speed_max), rpm)} "
                      f"{_fmt(float(p.bit_speed_min), rpm)} {_fmt(float(p.bit_speed_mean), rpm)} "
                      f"{_fmt(float(p.period), 1.0)} {_fmt(float(p.stick_fraction), 100.0):>8} "
                      f"{_fmt(float(p.severity), 1.0):>8}  {p.status.values}", file=file)
    reg, cnt = np.unique(ds["regime"].values, return_counts=True)
    print(f"{n} points: " + ", ".join(f"{c} {r}" for r, c in zip(reg, cnt)) + "; " + _status_counts(ds["status"].values),
          file=file)
    if "bistable" in ds:
        nb = int(ds["bistable"].sum())
        if len(dims) == 1:
            lab, f = units[dims[0]]
            rngs = bistable_ranges(ds)
            txt = ", ".join(f"{a * f:.4g}–{b * f:.4g} {lab}" for a, b in rngs) or "none"
            print(f"bistable (up and down sweeps differ): {txt}", file=file)
        else:
            print(f"bistable (up and down sweeps differ) at {nb} of {ds['bistable'].size} grid points", file=file)
