"""``stickslip simulate CONFIG.toml [-o run.nc] [--plot PREFIX] [--set key=value ...]``."""

from __future__ import annotations

from .common import parse_sets, print_metrics


def register(sub):
    p = sub.add_parser("simulate", help="simulate one run and print its steady-state metrics")
    p.add_argument("config", help="model config (TOML)")
    p.add_argument("-o", "--output", help="write the run to this netCDF file")
    p.add_argument("--plot", metavar="PREFIX", help="write PREFIX_timeseries.png, PREFIX_phase.png, PREFIX_friction.png")
    p.add_argument("--set", action="append", metavar="KEY=VALUE", default=[], help="override a config value (repeatable)")
    p.set_defaults(func=run)


def run(args) -> int:
    from .. import load_config, metrics, simulate
    from ..io import save_dataset

    cfg = load_config(args.config)
    changes = parse_sets(args.set)
    if changes:
        cfg = cfg.replace(changes)
    ds = simulate(cfg)
    print_metrics(metrics(ds))
    print(f"status          {ds.attrs['status']}")
    if args.output:
        save_dataset(ds, args.output)
        print(f"wrote {args.output}")
    if args.plot:
        from ..plotting.runs import plot_run

        for path in plot_run(ds, args.plot):
            print(f"wrote {path}")
    return 0
