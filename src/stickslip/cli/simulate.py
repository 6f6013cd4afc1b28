"""``stickslip simulate CONFIG.toml [-o run.nc] [--plot PREFIX] [--set key=value ...]``."""

from __future__ import annotations

from .common import finish_status, input_config_path, parse_sets, print_metrics


def register(sub):
    p = sub.add_parser("simulate", help="simulate one run and print its steady-state metrics")
    p.add_argument("config", help="model config (TOML)")
    p.add_argument("-o", "--output", help="write the run to this netCDF file")
    p.add_argument("--plot", metavar="PREFIX", help="write PREFIX_timeseries.png, PREFIX_phase.png, PREFIX_friction.png "
                   "(PREFIX.pdf or PREFIX.svg: those formats)")
    p.add_argument("--set", action="append", metavar="KEY=VALUE", default=[], help="override a config value (repeatable)")
    p.set_defaults(func=run)


def _check_outputs(args):
    from .outputs import check_outputs

    outputs = []
    if args.output:
        outputs.append(("-o", args.output, []))
    if args.plot:
        from ..plotting.runs import run_figure_paths

        figs = run_figure_paths(args.plot)
        outputs.append(("--plot", figs[0], figs[1:]))
    check_outputs(outputs, inputs=[input_config_path(args.config)])


def run(args) -> int:
    import numpy as np

    from .. import load_config, metrics, simulate
    from ..io import save_dataset

    _check_outputs(args)
    cfg = load_config(args.config)
    changes = parse_sets(args.set)
    if changes:
        cfg = cfg.replace(changes)
    ds = simulate(cfg)
    status = str(ds.attrs["status"])
    if not status.startswith("failed") and not np.isfinite(ds["bit_speed"].values).any():
        status = "failed: non-finite state"  # nothing finite to report (e.g. a diverging PI loop)
    if status.startswith("failed"):
        print("regime          unknown (no steady state: the run failed)")
    else:
        print_metrics(metrics(ds))
    print(f"status          {status}")
    if args.output:
        save_dataset(ds, args.output)
        print(f"wrote {args.output}")
    if args.plot:
        from ..plotting.runs import plot_run

        for path in plot_run(ds, args.plot):
            print(f"wrote {path}")
    return finish_status([status], "runs")
