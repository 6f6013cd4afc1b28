"""``stickslip simulate CONFIG.toml [-o run.nc] [--plot run.png] [--set key=value ...]
[--normal-force DATA --channels MAP [--from T0]]``."""

from __future__ import annotations

from .._kernel.codes import is_failed
from .common import add_units_option, finish_status, input_config_path, parse_sets, print_metrics


def register(sub):
    p = sub.add_parser("simulate", help="simulate one run and print its steady-state metrics")
    p.add_argument("config", help="model config (TOML)")
    p.add_argument("-o", "--output", help="write the run to this netCDF file")
    p.add_argument("--plot", metavar="FILE", help="write the run's three figures, named after FILE as every --plot "
                   "names its figure (extension .png, .pdf or .svg; none: .png): run.png writes run_timeseries.png, "
                   "run_phase.png, run_friction.png")
    p.add_argument("--set", action="append", metavar="KEY=VALUE", default=[], help="override a config value (repeatable)")
    add_units_option(p)
    p.add_argument("--normal-force", metavar="DATA", help="rig model: drive the brake friction with the normal force "
                   "(wob channel) measured in this file (.mat, .csv, .tdms; needs --channels)")
    p.add_argument("--channels", metavar="MAP.toml", help="channel map of the --normal-force file")
    p.add_argument("--from", dest="start", type=float, metavar="SECONDS",
                   help="record time of the run's t = 0 (default: the record's start)")
    g = p.add_mutually_exclusive_group()
    g.add_argument("--progress", dest="progress", action="store_true", default=None,
                   help="always show a progress bar (default: on a terminal, for a run longer than 3 s)")
    g.add_argument("--no-progress", dest="progress", action="store_false", help="never show a progress bar")
    p.set_defaults(func=run)


def _drive(args, cfg):
    """The measured normal force of --normal-force over the run, on its clock (None without it)."""
    from ..errors import ConfigError

    if not args.normal_force:
        for opt, v in (("--channels", args.channels), ("--from", args.start)):
            if v is not None:
                raise ConfigError(opt, "is an option of --normal-force")
        return None
    if not args.channels:
        raise ConfigError("--channels", "--normal-force needs the file's channel map")
    from ..experiment.drive import record_drive
    from ..experiment.readers import read_measurement

    ds = read_measurement(args.normal_force, args.channels)
    start = float(ds["time"].values[0]) if args.start is None else args.start
    return record_drive(ds, start, cfg.get("simulation.duration"))


def _check_outputs(args):
    from .outputs import check_outputs

    outputs = []
    if args.output:
        outputs.append(("-o", args.output, []))
    if args.plot:
        from ..plotting.runs import run_figure_paths

        figs = run_figure_paths(args.plot)
        outputs.append(("--plot", figs[0], figs[1:]))
    extra = [p for p in (args.normal_force, args.channels) if p]
    check_outputs(outputs, inputs=[input_config_path(args.config), *extra])


def run(args) -> int:
    import numpy as np

    from .. import load_config, metrics, simulate
    from ..io import save_dataset

    _check_outputs(args)
    cfg = load_config(args.config)
    changes = parse_sets(args.set)
    if changes:
        cfg = cfg.replace(changes)
    drive = _drive(args, cfg)
    ds = simulate(cfg, progress=args.progress) if drive is None else simulate(cfg, normal_force=drive,
                                                                              progress=args.progress)
    status = str(ds.attrs["status"])
    if not is_failed(status) and not np.isfinite(ds["bit_speed"].values).any():
        status = "failed: non-finite state"  # nothing finite to report (e.g. a diverging PI loop)
    if is_failed(status):
        print("regime          unknown (no steady state: the run failed)")
    else:
        print_metrics(metrics(ds))
    print(f"status          {status}" + (" (driven by a measured normal force: never steady)"
                                             if "normal_force" in ds.attrs else ""))
    if args.output:
        save_dataset(ds, args.output)
        print(f"wrote {args.output}")
    if args.plot:
        from ..plotting.runs import plot_run

        for path in plot_run(ds, args.plot):
            print(f"wrote {path}")
    return finish_status([status], "runs")
