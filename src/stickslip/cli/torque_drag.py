"""``stickslip torque-drag CONFIG [--operation OP|all] [-o td.nc] [--plot td.png] [--units si|field]
[--set key=value ...]``: soft-string torque and drag of the config's string in its well."""

from __future__ import annotations

from .common import add_units_option, parse_sets


def register(sub):
    from ..well.torque_drag import OPERATIONS

    p = sub.add_parser("torque-drag", help="torque and drag (soft string): hook loads, surface torques, "
                                           "tension, normal force and torque along the string")
    p.add_argument("config", help="model config (TOML) with [well] and [[component]] (or [contact] and [[section]])")
    p.add_argument("--operation", default="all", choices=(*OPERATIONS, "all"),
                   help="operation (default all: every one that applies; rotating_on_bottom needs bit.wob)")
    p.add_argument("-o", "--output", help="write the result dataset (netCDF)")
    p.add_argument("--plot", help="write the figure: profiles against depth, plan and section views (PNG/PDF/SVG)")
    add_units_option(p)
    p.add_argument("--set", action="append", metavar="KEY=VALUE", default=[], help="override a config value (repeatable)")
    p.set_defaults(func=run)


def run(args) -> int:
    from .. import load_config
    from ..display import display_units
    from ..well.torque_drag import torque_drag
    from .common import input_config_path
    from .outputs import check_outputs, plot_path

    u = display_units(args.units)
    plot = plot_path(args.plot) if args.plot else None
    outs = [(o, p, ()) for o, p in (("-o", args.output), ("--plot", plot)) if p is not None]
    check_outputs(outs, inputs=[input_config_path(args.config)])
    cfg = load_config(args.config)
    changes = parse_sets(args.set)
    if changes:
        cfg = cfg.replace(changes)
    ds = torque_drag(cfg, args.operation)
    _print(ds, u)
    if args.output:
        print(f"wrote {ds.stickslip.save(args.output)}")
    if plot is not None:
        from ..io import save_figure
        from ..plotting.well import plot_torque_drag

        print(f"wrote {save_figure(plot_torque_drag(ds, units=args.units), plot)}")
    return 0


def _print(ds, u):
    import numpy as np

    d = ds if "operation" in ds.dims else ds.expand_dims("operation")
    F, M, L = u["force"], u["torque"], u["length"]
    print(f"{'operation':20s} {'hook load (' + F[1] + ')':>18s} {'surface torque (' + M[1] + ')':>24s} "
          f"{'WOB (' + F[1] + ')':>12s}")
    for i, op in enumerate(np.atleast_1d(d.operation.values)):
        print(f"{str(op):20s} {float(d.hookload[i]) / F[0]:18.4g} {float(d.surface_torque[i]) / M[0]:24.4g} "
              f"{float(d.wob[i]) / F[0]:12.4g}")
    print(f"string {ds.attrs['bit_depth'] / L[0]:.6g} {L[1]} to the bit ({ds.attrs['components']}); casing shoe "
          f"{ds.attrs['casing_shoe'] / L[0]:.6g} {L[1]}; soft string (Johancsik et al. 1984)")
