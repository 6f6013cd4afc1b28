"""``stickslip sensitivity CONFIG --param KEY=LOW:HIGH ... --output VAR --method sobol|morris|oat``."""

from __future__ import annotations

import argparse

from .common import add_units_option, finish_status, input_config_path, parse_sets

METHODS = ("sobol", "morris", "oat")


def register(sub):
    p = sub.add_parser("sensitivity", help="which parameters drive stick-slip: Sobol', Morris or one-at-a-time")
    p.add_argument("config", help="nominal model config (TOML)")
    p.add_argument("--param", action="append", default=[], metavar="KEY=LOW:HIGH",
                   help="a parameter and its range, units allowed (e.g. bit.wob=80kN:120kN); repeatable")
    p.add_argument("--metric", dest="variable", metavar="VAR",
                   help="severity, bit_speed_max, bit_speed_min, bit_speed_mean, stick_fraction, period or "
                        "critical_rpm")
    p.add_argument("--output", dest="output_old", metavar="VAR|FILE", help=argparse.SUPPRESS)
    p.add_argument("--method", metavar="METHOD", help="sobol, morris or oat")
    p.add_argument("-n", type=int, default=None,
                   help="Sobol': base samples, a power of 2 (default 128); Morris: trajectories (20); oat: levels (11)")
    p.add_argument("--seed", type=int, default=0, help="seed of the sample and bootstrap (default 0)")
    p.add_argument("-o", dest="file", metavar="FILE", help="write the result dataset (netCDF; --output FILE too)")
    p.add_argument("--plot", metavar="PNG", help="write the method's figure")
    p.add_argument("--scheduler", metavar="ADDRESS", help="dask scheduler address for the sweep runner")
    p.add_argument("--resume", action="store_true",
                   help="continue an interrupted analysis from its checkpoint (FILE.checkpoint, needs -o FILE)")
    p.add_argument("--progress", action=argparse.BooleanOptionalAction, default=None,
                   help="progress bar (default: when stderr is a terminal)")
    p.add_argument("--nan-policy", default="drop", metavar="drop|zero|VALUE",
                   help="NaN outputs of converged runs (stuck bit, no period): drop their block (default) or replace")
    p.add_argument("--rpm-range", metavar="LOW:HIGH", help="critical_rpm: speed grid, e.g. '20 rpm:200 rpm' "
                   "(volts for the rig; default 0.2-3 x nominal)")
    p.add_argument("--rpm-points", type=int, default=15, help="critical_rpm: grid values (default 15)")
    p.add_argument("--set", action="append", metavar="KEY=VALUE", default=[], help="override a nominal config value")
    add_units_option(p)
    p.set_defaults(func=run, checkpoint=lambda a: a.file)


def run(args) -> int:
    from ..config import load_config
    from ..errors import ConfigError
    from ..sensitivity import OUTPUTS, sensitivity
    from ..sensitivity.problem import parse_range_text

    from .outputs import check_outputs, plot_path

    _old_output(args, OUTPUTS)
    outputs = [("-o", args.file, [])] if args.file else []
    if args.plot:
        args.plot = str(plot_path(args.plot))
        outputs.append(("--plot", args.plot, []))
    check_outputs(outputs, inputs=[input_config_path(args.config)])
    if not args.variable:
        raise ConfigError("--metric", f"required: one of {', '.join(OUTPUTS)}")
    if not args.method:
        raise ConfigError("--method", f"required: one of {', '.join(METHODS)}")
    if not args.param:
        raise ConfigError("--param", "give at least one KEY=LOW:HIGH")
    params = dict(parse_range_text(p) for p in args.param)
    if len(params) != len(args.param):
        raise ConfigError("--param", "a key is given more than once")
    cfg = load_config(args.config)
    changes = parse_sets(args.set)
    if changes:
        cfg = cfg.replace(changes)
    if args.resume and not args.file:
        raise ConfigError("--resume", "needs -o FILE (the checkpoint is FILE.checkpoint)")
    from ..sweep.store import default_store, discard

    store = default_store(args.file) if args.file else None
    ds = sensitivity(cfg, params, output=args.variable, method=args.method, n=args.n, seed=args.seed,
                     nan_policy=args.nan_policy, rpm_range=args.rpm_range, rpm_points=args.rpm_points,
                     scheduler=args.scheduler, progress=args.progress, store=store, resume=args.resume)
    print_result(ds)
    if args.file:
        from ..io import save_dataset

        save_dataset(ds, args.file)
        discard(store)
        print(f"wrote {args.file}")
    if args.plot:
        from ..plotting.sensitivity import plot_sensitivity

        plot_sensitivity(ds, args.plot)
        print(f"wrote {args.plot}")
    return finish_status(ds["sample_status"].values, "runs")


def _unit(units):
    from ..units import RPM_PER_RAD_S

    return (RPM_PER_RAD_S, "rpm") if units == "rad/s" else (1.0, units if units not in ("", "1") else "-")


def _groups(a) -> str:
    if "n_groups" not in a:
        return ""
    what = "Saltelli blocks" if a["method"] == "sobol" else "trajectories"
    return f"; {what} used {a['n_groups_used']} of {a['n_groups']}"


def _old_output(args, names):
    """``--output``: the file, as everywhere else; the old spelling ``--output VAR`` (a variable
    name: no extension, no folder) still means ``--metric VAR``, with a deprecation line."""
    from ..errors import ConfigError
    from .common import deprecated

    value = args.output_old
    if value is None:
        return
    from pathlib import Path

    if value in names or not (Path(value).suffix or "/" in value):  # a name, not a file
        if args.variable is not None:
            raise ConfigError("--output", "the variable is given by --metric already")
        deprecated(f"sensitivity --output {value}", f"--metric {value} (--output names the output file)")
        args.variable = value
    elif args.file is not None:
        raise ConfigError("--output", "the output file is given by -o already")
    else:
        args.file = value


def print_result(ds, file=None):
    """A table of the indices, most important first, with the run counts."""
    import numpy as np

    a = ds.attrs
    f, u = _unit(a["output_units"])
    method = a["method"]
    if method == "sobol":
        head = f"Sobol' indices of {a['output']} (N = {a['n']})"
    elif method == "morris":
        head = f"Morris screening of {a['output']} ({a['n']} trajectories; mu*, sigma in {u})"
    else:
        head = f"One at a time: {a['output']} ({u}) at LOW / HIGH, nominal {float(ds['nominal_value']) * f:.4g}"
    lines = [head,
             f"runs {a['n_samples']}, used {a['n_used']}; failed {a['n_failed']}, not converged "
             f"{a['n_not_converged']}, NaN output {a['n_nan']}" + _groups(a)]
    w = max(len(str(k)) for k in ds.param.values) + 2
    cl = round(100 * a.get("conf_level", 0.95))
    if method == "sobol":
        order, cols = np.argsort(-ds.ST.values), ("S1", "S1_conf", "ST", "ST_conf")
        lines.append(f"{'parameter':<{w}}{'S1':>8}{f'±{cl}%':>8}{'ST':>8}{f'±{cl}%':>8}")
        fmt, scale = "{:>8.3f}", 1.0
    elif method == "morris":
        order, cols = np.argsort(-ds.mu_star.values), ("mu_star", "mu_star_conf", "sigma", "mu")
        lines.append(f"{'parameter':<{w}}{'mu*':>10}{f'±{cl}%':>10}{'sigma':>10}{'mu':>10}")
        fmt, scale = "{:>10.4g}", f
    else:
        order = np.argsort(-np.nan_to_num(ds.swing.values, nan=-1))
        cols = ("low_value", "high_value", "swing")
        lines.append(f"{'parameter':<{w}}{'at LOW':>10}{'at HIGH':>10}{'swing':>10}")
        fmt, scale = "{:>10.4g}", f
    for j in order:
        lines.append(f"{ds.param.values[j]!s:<{w}}" + "".join(fmt.format(float(ds[c][j]) * scale) for c in cols))
    print("\n".join(lines), file=file)
