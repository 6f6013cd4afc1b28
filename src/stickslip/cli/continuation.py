"""``stickslip continuation``: the complete bifurcation diagram in one config key.

    stickslip continuation CONFIG --vary KEY --from START --to STOP [-o FILE] [--plot PNG]
                           [--overlay BIF.nc] [--set KEY=VALUE] [--[no-]progress]

Prints the located special points (Hopf, fold, grazing, period doubling) and writes the branches.
"""

from __future__ import annotations

from .common import add_progress_flags, add_units_option, input_config_path, parse_sets

_EPILOG = ("example: stickslip continuation examples/full_scale.toml --vary top_drive.speed "
           "--from 20rpm --to 250rpm -o cont.nc --plot cont.png")


def register(sub):
    p = sub.add_parser("continuation", help="complete bifurcation diagram: equilibria, periodic orbits, special points",
                       description="Pseudo-arclength continuation of steady rotation and of periodic orbits (stable and "
                                   "unstable) in one numeric config key, with Hopf points, folds, grazing and period "
                                   "doubling located.", epilog=_EPILOG)
    p.add_argument("config", help="model config (TOML)")
    p.add_argument("--vary", required=True, metavar="KEY", help="numeric config key, e.g. top_drive.speed")
    p.add_argument("--from", dest="start", required=True, metavar="START", help="first value, e.g. 20rpm")
    p.add_argument("--to", dest="stop", required=True, metavar="STOP", help="last value, e.g. 250rpm")
    p.add_argument("-o", "--output", metavar="FILE", help="write the result to this netCDF file")
    p.add_argument("--plot", metavar="PNG", help="write the diagram to this image")
    p.add_argument("--overlay", metavar="BIF.nc", help="draw the diagram over this brute-force bifurcation result")
    p.add_argument("--set", action="append", metavar="KEY=VALUE", default=[], help="override a config value (repeatable)")
    add_units_option(p)
    add_progress_flags(p)
    p.set_defaults(func=run)


def run(args) -> int:
    from .. import load_config
    from ..io import load_dataset
    from ..orbits import continuation
    from .outputs import check_outputs, plot_path

    outputs = [("-o", args.output, [])] if args.output else []
    if args.plot:
        args.plot = str(plot_path(args.plot))
        outputs.append(("--plot", args.plot, []))
    ins = [input_config_path(args.config)] + ([args.overlay] if args.overlay else [])
    check_outputs(outputs, inputs=ins)
    overlay = _overlay(load_dataset(args.overlay), args) if args.overlay else None
    cfg = load_config(args.config)
    changes = parse_sets(args.set)
    if changes:
        cfg = cfg.replace(changes)
    ds = continuation(cfg, args.vary, args.start, args.stop, progress=args.progress)
    _report(ds)
    if args.output:
        ds.stickslip.save(args.output)
        print(f"wrote {args.output}")
    if args.plot:
        import matplotlib

        matplotlib.use("Agg")
        ds.stickslip.plot(args.plot, overlay=overlay)
        print(f"wrote {args.plot}")
    return 0


def _overlay(ds, args):
    """The --overlay result, checked before computing: a 1-D bifurcation over the --vary key."""
    from ..errors import ConfigError
    from ..io import result_kind

    kind = result_kind(ds, args.overlay)
    if kind != "bifurcation":
        raise ConfigError("--overlay", f"{args.overlay} is a {kind} result; --overlay takes a bifurcation diagram "
                                       f"(stickslip bifurcation CONFIG --vary {args.vary} --values ... -o BIF.nc)")
    swept = str(ds.attrs.get("swept_keys", "")).split() or [d for d in ds["regime"].dims if d != "branch"]
    if swept != [args.vary]:
        raise ConfigError("--overlay", f"{args.overlay} sweeps {', '.join(swept) or 'nothing'}, not --vary {args.vary}")
    return ds


def _report(ds):
    from ..sweep.values import display_units

    key = ds.attrs["parameter"]
    label, factor = display_units(ds.attrs["dimension"], ds[key].values)
    n = int(ds.sizes["point"])
    print(f"{n} points on {len(set(ds.branch.values.tolist()))} branches; special points:")
    for kind, v, b in zip(ds.special_kind.values, ds.special_value.values, ds.special_branch.values):
        print(f"  {kind:<16s} {key} = {v * factor:.9g} {label}  (branch {b})")

