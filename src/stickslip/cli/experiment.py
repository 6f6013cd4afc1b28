"""``stickslip experiment analyze | identify | compare``: measured rig data in, model out.

    stickslip experiment analyze FILE --channels MAP.toml [--window T0:T1] [--plot PNG]
    stickslip experiment identify FILE --channels MAP.toml --model CONFIG.toml --fit KEY,KEY,...
                                  [--window T0:T1] -o FITTED.toml [--plot PNG]
    stickslip experiment compare FILE [FILE ...] --channels MAP.toml --model CONFIG.toml --vary KEY
                                 [--windows SECONDS | --values V1,V2,...] [-o FILE.nc] [--plot PNG]
    stickslip experiment validate FITTED.toml --data FILE --channels MAP.toml --window T0:T1 [--plot PNG]

Speeds are printed in rpm, torques in N·m; the fitted TOML holds SI floats for the fitted keys.
"""

from __future__ import annotations

import math
import sys

from .._kernel.codes import is_failed
from ..errors import ConfigError
from ..units import RPM_PER_RAD_S as RPM
from .common import EXIT_INCOMPLETE, add_units_option, finish_status, input_config_path, parse_sets, parse_window, print_metrics

_EPILOG = """examples:
  stickslip experiment analyze 175_completo.mat --channels examples/rig_channels.toml --window 37:41 --plot rig.png
  stickslip experiment identify 175_completo.mat --channels examples/rig_channels.toml \\
      --model examples/test_rig.toml --window 37:41 -o fitted.toml --plot fit.png \\
      --fit friction.static_torque,friction.dynamic_torque,string.stiffness,rotor.inertia,motor.voltage \\
      --features period,bit_speed_max,bit_speed_mean
  stickslip experiment compare 175_completo.mat --channels examples/rig_channels.toml \\
      --model examples/rig_fitted.toml --vary bit.wob --windows 2 -o wob.nc --plot wob.png"""


def _measurement_options(p, window=True):
    p.add_argument("--channels", required=True, metavar="MAP.toml", help="channel map of the file(s)")
    if window:
        p.add_argument("--window", metavar="T0:T1", action="append",
                       help="time window, seconds or with units (37:41, 37s:41s; default: the whole record); "
                            "identify --method output-error "
                            "takes it repeatedly, to fit several windows jointly")
    p.add_argument("--stick-tolerance", metavar="SPEED",
                   help="stuck when |bit speed| <= this, e.g. '4 rpm' (default: max(4 rpm, 5 x noise))")
    p.add_argument("--cutoff", type=float, metavar="HZ", help="zero-phase low-pass of the signals first (Hz)")
    add_units_option(p)


def register(sub):
    p = sub.add_parser("experiment", help="measured rig data: analyse, identify a model, compare diagrams",
                       description="Measured test-rig data: metrics of a window, model identification, and "
                                   "experimental vs numerical bifurcation diagrams.",
                       epilog=_EPILOG, formatter_class=_raw())
    esub = p.add_subparsers(dest="experiment_command", required=True, metavar="ACTION")

    a = esub.add_parser("analyze", help="metrics, stuck stretches and torque-speed curve of a measured run",
                        description="Print the metrics of a measured run (the simulator's definitions), its fully "
                                    "stuck stretches and its torque-speed curve.")
    a.add_argument("file", help="measured file (.mat, .csv, .tdms)")
    _measurement_options(a)
    a.add_argument("--min-stuck", type=float, default=0.5, metavar="SECONDS",
                   help="shortest fully stuck stretch reported (default 0.5 s)")
    a.add_argument("--plot", metavar="PNG", help="write the analysis figure")
    a.set_defaults(func=run_analyze)

    i = esub.add_parser("identify", help="fit model parameters to a measured run",
                        description="Fit config keys to a measured run: friction keys from the torque-speed curve, "
                                    "the others from the stick-slip cycle (period, peak, mean speed, stick fraction, "
                                    "optionally the waveform). Writes the fitted config.")
    i.add_argument("file", help="measured file (.mat, .csv, .tdms)")
    _measurement_options(i)
    i.add_argument("--model", required=True, metavar="CONFIG.toml", help="model config to start from")
    i.add_argument("--fit", required=True, metavar="KEY,KEY,...", help="config keys to fit")
    i.add_argument("-o", "--output", required=True, metavar="FITTED.toml", help="write the fitted config here")
    i.add_argument("--features", metavar="F,F,...", help="cycle features in the residual (default: period,"
                   "bit_speed_max,bit_speed_mean,stick_fraction; also bit_speed_min, severity)")
    i.add_argument("--waveform", action="store_true", help="also fit the mean cycle's waveform")
    i.add_argument("--start", action="append", metavar="KEY=VALUE", default=[],
                   help="starting value of a fitted key (repeatable)")
    i.add_argument("--settle", type=float, default=3.0, metavar="SECONDS",
                   help="simulated transient discarded before the comparison (default 3 s)")
    i.add_argument("--set", action="append", metavar="KEY=VALUE", default=[], help="override a model value (repeatable)")
    i.add_argument("--plot", metavar="PNG", help="write the overlay figure (measured vs fitted model)")
    _output_error_options(i)
    i.set_defaults(func=run_identify)

    _register_validate(esub)

    c = esub.add_parser("compare", help="experimental vs numerical bifurcation diagram",
                        description="Build the experimental bifurcation diagram (one point per file, or per window of "
                                    "one file, keyed by the measured channel mean or by --values), the model's diagram "
                                    "over the same key with the same definitions, and their discrepancy.")
    c.add_argument("files", nargs="+", metavar="FILE", help="measured file(s), one per operating point")
    _measurement_options(c, window=False)
    c.add_argument("--model", required=True, metavar="CONFIG.toml", help="model config (e.g. the identified one)")
    c.add_argument("--vary", required=True, metavar="KEY", help="config key on the axis, e.g. bit.wob or motor.voltage")
    c.add_argument("--windows", type=float, metavar="SECONDS",
                   help="split each file into consecutive windows of this length (default: whole files)")
    c.add_argument("--values", metavar="V1,V2,...", help="the key's value per file (per window with one file); "
                   "default for bit.wob / top_drive.speed / top_drive.torque: the measured channel's mean")
    c.add_argument("--model-values", metavar="START:STOP:NUM",
                   help="the model's sweep (default: the measured range, 21 points)")
    c.add_argument("--settle", type=float, default=5.0, metavar="SECONDS",
                   help="simulated transient discarded per model point (default 5 s)")
    c.add_argument("--span", type=float, metavar="SECONDS", help="analysed span per model point (default: the "
                   "window length, or 4 s)")
    c.add_argument("--no-friction-scaling", action="store_true",
                   help="with --vary bit.wob and a Coulomb/table law: do not scale the friction torques with the WOB")
    c.add_argument("-o", "--output", metavar="FILE.nc",
                   help="write the experimental diagram here and the model's to FILE_model.nc")
    c.add_argument("--plot", metavar="PNG", help="write both diagrams in one figure")
    c.add_argument("--normal-force", choices=("mean", "series"), default="mean",
                   help="'mean': the model swept over constant brake forces (default); 'series' (with --vary bit.wob "
                        "--windows): the model run for each window, driven by the force measured in it")
    c.set_defaults(func=run_compare)


def _output_error_options(i):
    i.add_argument("--method", choices=("features", "output-error"), default="output-error",
                   help="'output-error': all keys jointly on the raw channels, re-synchronised at each breakaway "
                        "(default: on an independent rig run it recovers every key within 0.35 %%, where 'features' "
                        "is 2-8 %% off and the damping 69 %%); 'features': friction from the torque-speed curve, "
                        "structure from cycle features (quicker)")
    i.add_argument("--signals", metavar="S,S,...", help="output-error: channels compared (default: encoder angles "
                   "or speeds, bit torque, current, as recorded)")
    i.add_argument("--local", metavar="KEY,KEY,...", help="output-error: keys with one value per window "
                   "(operating point, e.g. motor.voltage)")
    i.add_argument("--feature-weight", type=float, metavar="W",
                   help="output-error: weight of the --features terms (default 1; each in units of 1 %% of the value)")
    i.add_argument("--bootstrap", type=int, default=0, metavar="N",
                   help="output-error: parametric-bootstrap intervals from N refits")
    _normal_force_option(i)


def _normal_force_option(p):
    p.add_argument("--normal-force", choices=("mean", "series"), default="mean",
                   help="brake force of the model: each window's mean measured force (default), or the measured "
                        "force itself driving the model sample by sample (docs/experiments.md)")


def _register_validate(esub):
    v = esub.add_parser("validate", help="predict a measured window with a fitted model and report the errors",
                        description="Simulate a fitted model at a measured window's operating point (its mean brake "
                                    "force) and compare period, peak, mean, stick fraction, the mean cycle and the raw "
                                    "signals with the measurement.")
    v.add_argument("fitted", metavar="FITTED.toml", help="fitted model config (from `experiment identify`)")
    v.add_argument("--data", required=True, metavar="FILE", help="measured file (.mat, .csv, .tdms)")
    _measurement_options(v)
    v.add_argument("--signals", metavar="S,S,...", help="channels compared cycle by cycle")
    v.add_argument("--settle", type=float, default=8.0, metavar="SECONDS", help="simulated transient (default 8 s)")
    v.add_argument("--plot", metavar="PNG", help="write the measured vs predicted figure")
    _normal_force_option(v)
    v.set_defaults(func=run_validate)


def _raw():
    import argparse

    return argparse.RawDescriptionHelpFormatter


def _check_outputs(args, output=None, derived=()):
    """Outputs before any computation: not an input (data files, channel map, model), writable,
    figures with a known extension (``--plot foo`` writes foo.png)."""
    from .outputs import check_outputs, plot_path

    files = getattr(args, "files", None) or [args.file]
    inputs = [*files, args.channels]
    if getattr(args, "model", None):
        inputs.append(input_config_path(args.model))
    outputs = [("-o", output, list(derived))] if output else []
    if args.plot:
        args.plot = str(plot_path(args.plot))
        outputs.append(("--plot", args.plot, []))
    check_outputs(outputs, inputs=inputs)


def _read(path, channels):
    from ..experiment.readers import read_measurement

    return read_measurement(path, channels)


# ---------------------------------------------------------------------------------------------


def run_analyze(args) -> int:
    from ..experiment.metrics import (
        friction_curve,
        measured_metrics,
        prepare,
        stuck_stretches,
    )

    _check_outputs(args)
    ds = _read(args.file, args.channels)
    window = _one_window(args.window)
    opts = {"stick_tolerance": args.stick_tolerance, "cutoff": args.cutoff}
    m = measured_metrics(ds, window, **opts)
    tol = prepare(ds, window, **opts).tolerance
    t = ds.time.values
    w = window or (float(t[0]), float(t[-1]))
    print(f"file            {args.file}")
    print(f"window          {w[0]:g}–{w[1]:g} s")
    print(f"stick tolerance {tol * RPM:.3g} rpm")
    _print_quality(ds, window, opts)
    print_metrics(m)
    stretches = stuck_stretches(ds, args.min_stuck, **opts)
    if stretches:
        print(f"fully stuck     {len(stretches)} stretch(es) of at least {args.min_stuck:g} s:")
        for a, b in stretches:
            print(f"                {a:.2f}–{b:.2f} s ({b - a:.2f} s)")
    else:
        print(f"fully stuck     none of at least {args.min_stuck:g} s")
    curve = None
    if "bit_torque" in ds:
        curve = friction_curve(ds, window, **opts)
        _print_curve(curve)
    if args.plot:
        from ..plotting.experiment import plot_analysis, save_figure

        _agg()
        fig = plot_analysis(ds, window, stretches=stretches, metrics=m, curve=curve, **opts)
        print(f"wrote {save_figure(fig, args.plot)}")
    return 0


def _print_curve(curve):
    """The measured friction curve in the display units (N·m, or ft·lbf with --units field)."""
    from .. import display

    at = curve.attrs
    lab, f = display.unit("torque", small=True)
    lab = "N*m" if display.current() == "si" else lab  # the SI spelling of this table since its first version
    print(f"breakaway torque {at['breakaway_torque_median'] * f:.4g} {lab} (median of "
          f"{curve.sizes['stick_phase']} stick phases)")
    print(f"slip torque     {at['slip_torque_mean'] * f:.4g} {lab} time mean, {at['slip_torque_dissipation'] * f:.4g} "
          f"{lab} dissipation-equivalent")
    print("torque-speed curve (slip samples):")
    print(f"  {'speed (rpm)':>12} {'torque (' + lab + ')':>13} {'std':>7} {'samples':>8}")
    for s, tq, sd, n in zip(curve.speed.values, curve.torque_mean.values, curve.torque_std.values,
                            curve["count"].values):
        if n:
            print(f"  {s * RPM:12.1f} {tq * f:13.4g} {sd * f:7.3g} {int(n):8d}")


def run_identify(args) -> int:
    from .. import load_config
    from ..experiment.identify import DEFAULT_FEATURES, identify

    _check_outputs(args, args.output)
    ds = _read(args.file, args.channels)
    cfg = load_config(args.model)
    changes = parse_sets(args.set)
    if changes:
        cfg = cfg.replace(changes)
    if args.method == "output-error":
        return _run_output_error(args, ds, cfg)
    for opt in ("signals", "local"):
        if getattr(args, opt):
            raise ConfigError(f"--{opt}", "is an option of --method output-error")
    for opt in ("bootstrap", "feature_weight"):
        if getattr(args, opt):
            raise ConfigError("--" + opt.replace("_", "-"), "is an option of --method output-error")
    features = DEFAULT_FEATURES if args.features is None else [f.strip() for f in args.features.split(",") if f.strip()]
    start = parse_sets(args.start)
    window = _one_window(args.window)
    result = identify(ds, cfg, args.fit, window=window, features=features, waveform=args.waveform,
                      stick_tolerance=args.stick_tolerance, cutoff=args.cutoff, settle=args.settle,
                      start=start or None, normal_force=args.normal_force)
    w = result.window
    print(f"window          {w[0]:g}–{w[1]:g} s, stick tolerance {result.stick_tolerance * RPM:.3g} rpm, "
          f"{result.measured_cycle['n_cycles']} measured cycles")
    print(result.summary())
    _write_fitted(result, args)
    print(f"wrote {args.output}")
    if args.plot:
        from ..plotting.experiment import plot_identification, save_figure

        _agg()
        print(f"wrote {save_figure(plot_identification(result), args.plot)}")
    if not result.success:
        print(f"stickslip: the least-squares fit did not converge ({result.message}); exit status "
              f"{EXIT_INCOMPLETE}", file=sys.stderr)
        return EXIT_INCOMPLETE
    return 0


def _one_window(windows):
    if not windows:
        return None
    if len(windows) > 1:
        raise ConfigError("--window", "give one window here (several windows: identify --method output-error)")
    return parse_window(windows[0])


def _run_output_error(args, ds, cfg):
    from ..experiment.oefit import bootstrap, identify_output

    if args.waveform:
        raise ConfigError("--waveform", "is an option of --method features")
    if args.feature_weight is not None and not args.feature_weight > 0:
        raise ConfigError("--feature-weight", f"must be a positive number, got {args.feature_weight:g}")
    features = [f.strip() for f in args.features.split(",") if f.strip()] if args.features else ()
    if args.bootstrap < 0 or args.bootstrap == 1:
        raise ConfigError("--bootstrap", f"must be 0 (none) or at least 2 refits, got {args.bootstrap}")
    windows = [parse_window(w) for w in args.window] if args.window else [None]
    local = [k.strip() for k in args.local.split(",") if k.strip()] if args.local else ()
    result = identify_output(ds, cfg, args.fit, windows=windows, local=local, signals=args.signals,
                             settle=args.settle, start=parse_sets(args.start) or None,
                             stick_tolerance=args.stick_tolerance, cutoff=args.cutoff, features=features,
                             feature_weight=args.feature_weight or 1.0, normal_force=args.normal_force)
    if args.bootstrap:
        bootstrap(result, args.bootstrap)
    print(result.summary())
    _write_output_fit(result, args)
    print(f"wrote {args.output}")
    if args.plot:
        from ..plotting.experiment import plot_output_fit, save_figure

        _agg()
        print(f"wrote {save_figure(plot_output_fit(result), args.plot)}")
    return 0


def _write_output_fit(result, args):
    from pathlib import Path

    from ..io import write_text

    wins = ", ".join(f"{a:g}-{b:g} s" for a, b in result.windows)
    lines = [f"# Fitted by `stickslip experiment identify --method output-error` from {args.file}, windows {wins},",
             f"# starting from {args.model}. Key = value +- 1 sigma, 95 % interval, verdict:"]
    for k in result.keys:
        lo, hi = result.interval[k]
        lines.append(f"#   {k} = {result.fitted[k]:.6g} +- {result.uncertainty[k]:.3g}  [{lo:.4g}, {hi:.4g}]  "
                     f"{'identifiable' if result.identifiable[k] else 'NOT identifiable'}")
    for k, vals in result.local.items():
        lines.append(f"#   {k} per window: {', '.join(f'{v:.6g}' for v in vals)} (the first is below)")
    for (a, b), mc in zip(result.windows, result.cycles):
        if math.isfinite(mc.wob):
            lines.append(f"#   window {a:g}-{b:g} s: mean brake force {mc.wob:.6g} N, {mc.n_cycles} whole cycles")
    lines.append(f"# chi2/dof {result.chi2_reduced:.4g}; bit.wob below is the first window's; friction follows "
                 "the brake force (`experiment validate`).")
    lines.append(f"# normal force: {result.normal_force}" + (" (the measured force drove the model: validate with "
                                                            "--normal-force series)" if result.normal_force == "series"
                                                            else " (each window's mean)"))
    write_text(Path(args.output), "\n".join(lines) + "\n\n" + result.config.to_toml())


def run_validate(args) -> int:
    from .. import load_config
    from ..experiment.validate import validate

    cfg = load_config(args.fitted)
    ds = _read(args.data, args.channels)
    window = _one_window(args.window)
    result = validate(cfg, ds, window, signals=args.signals, settle=args.settle,
                      stick_tolerance=args.stick_tolerance, cutoff=args.cutoff, normal_force=args.normal_force)
    print(f"model {args.fitted}, data {args.data}")
    print(result.summary())
    if args.plot:
        from ..plotting.experiment import plot_validation, save_figure

        _agg()
        print(f"wrote {save_figure(plot_validation(result), args.plot)}")
    return 0


def _print_quality(ds, window, opts):
    from ..experiment.metrics import data_quality, describe_quality

    q = data_quality(ds, window, **opts)
    lines = describe_quality(q)
    if not any(q["invalid"].values()):
        lines.insert(0, f"all {q['samples']} samples valid in every channel")
    for i, line in enumerate(lines):
        print(f"{'data' if i == 0 else '':<16}{line}")


def _write_fitted(result, args):
    from pathlib import Path

    lines = [(f"# Fitted by `stickslip experiment identify` from {args.file}, window "
             f"{result.window[0]:g}-{result.window[1]:g} s, starting from {args.model}."),
             "# Fitted keys (SI values below), 1-sigma uncertainty, and how:"]
    for k, v in result.fitted.items():
        u = result.uncertainty[k]
        if isinstance(v, tuple):
            lines.append(f"#   {k} = [{', '.join(f'{x:.5g}' for x in v)}] +- [{', '.join(f'{x:.2g}' for x in u)}] "
                         f"{result.units[k]}  ({result.method[k]})")
        else:
            lines.append(f"#   {k} = {v:.6g} +- {u:.3g} {result.units[k]}  ({result.method[k]})")
    for k, v in result.operating.items():
        lines.append(f"#   {k} = {v:.6g} N  (operating point: the window's mean measured WOB)")
    m, s = result.measured, result.simulated
    lines.append(f"# Residual norm {result.residual_norm:.4g} (feature sigmas). Measured vs model: period "
                 f"{m['period']:.4g} / {s['period']:.4g} s, peak {m['bit_speed_max'] * RPM:.4g} / "
                 f"{s['bit_speed_max'] * RPM:.4g} rpm,")
    lines.append(f"# mean {m['bit_speed_mean'] * RPM:.4g} / {s['bit_speed_mean'] * RPM:.4g} rpm, stick fraction "
                 f"{m['stick_fraction']:.3f} / {s['stick_fraction']:.3f} (stuck: |bit speed| <= "
                 f"{result.stick_tolerance * RPM:.3g} rpm).")
    text = "\n".join(lines) + "\n\n" + result.config.to_toml()
    from ..io import write_text

    write_text(Path(args.output), text)


def run_compare(args) -> int:
    import numpy as np

    from .. import load_config
    from ..experiment.compare import (
        compare_bifurcation,
        experimental_bifurcation,
        numerical_bifurcation,
    )

    _check_outputs(args, args.output, [_model_output(args.output)] if args.output else [])
    if args.windows is not None and not args.windows > 0:
        raise ConfigError("--windows", f"must be a positive number of seconds, got {args.windows:g}")
    runs = [_read(f, args.channels) for f in args.files]
    cfg = load_config(args.model)
    values = None
    if args.values:
        values = [v.strip() for v in args.values.split(",") if v.strip()]
        values = [float(v) if _is_number(v) else v for v in values]
    exp = experimental_bifurcation(runs if len(runs) > 1 else runs[0], args.vary, values, windows=args.windows,
                                   stick_tolerance=args.stick_tolerance, cutoff=args.cutoff)
    tol = args.stick_tolerance
    if tol is None:
        from ..experiment.metrics import stick_tolerance

        tol = max(stick_tolerance(r, cutoff=args.cutoff) for r in runs)
    x = exp[args.vary].values
    if args.model_values:
        model_values = args.model_values
    else:
        lo, hi = float(np.nanmin(x)), float(np.nanmax(x))
        model_values = np.linspace(lo, hi, 21) if hi > lo else np.array([lo])
    span = args.span or (args.windows if args.windows else 4.0)
    rate = float(runs[0].attrs.get("sample_rate", 1000.0))
    if args.normal_force == "series":
        from ..experiment.compare_driven import driven_bifurcation

        if args.model_values:
            raise ConfigError("--model-values", "the model runs at the measured windows with --normal-force series")
        num = driven_bifurcation(cfg, exp, runs, stick_tolerance=tol, settle=args.settle, sample_rate=rate,
                                 scale_friction=not args.no_friction_scaling, cutoff=args.cutoff)
    else:
        num = numerical_bifurcation(cfg, args.vary, model_values, stick_tolerance=tol, settle=args.settle, span=span,
                                    scale_friction=not args.no_friction_scaling, cutoff=args.cutoff, sample_rate=rate)
    cmp = compare_bifurcation(exp, num)
    _print_points(exp, args.vary)
    print(f"model: {args.model}, {num.sizes[args.vary]} points, stick tolerance {_tol_rpm(tol):.3g} rpm"
          + (", friction torques scaled with the WOB" if num.attrs.get("friction_scaled_with_wob") else "")
          + (", each window driven by its measured normal force" if num.attrs.get("normal_force") else ""))
    _print_discrepancy(cmp)
    _write_comparison(exp, num, cmp, args)
    measured = [s for s in exp["status"].values.astype(str) if is_failed(s)]
    return finish_status([*num["status"].values.astype(str), *measured], "points")


def _model_output(output):
    """``FILE_model.nc`` next to the experimental diagram's ``FILE.nc``."""
    from pathlib import Path

    out = Path(output)
    return out.with_name(out.stem + "_model" + (out.suffix or ".nc"))


def _print_discrepancy(cmp):
    print(f"discrepancy over {cmp['n_points']} measured points inside the model's range:")
    print(f"  peak bit speed  RMS difference {100 * cmp['bit_speed_max_rms']:.1f} % of the mean measured peak")
    print(f"  min bit speed   RMS difference {100 * cmp['bit_speed_min_rms']:.1f} % of the mean measured peak")
    print(f"  mean bit speed  RMS difference {100 * cmp['bit_speed_mean_rms']:.1f} % of the mean measured peak")
    print(f"  period          RMS relative difference {_pct(cmp['period_rms'])}")
    print(f"  stick fraction  RMS difference {_pct(cmp['stick_fraction_rms'], 'pt')}")
    print(f"  regime          agrees at {100 * cmp['regime_agreement']:.0f} % of the points")


def _write_comparison(exp, num, cmp, args):
    if args.output:
        from pathlib import Path

        from ..io import save_dataset

        out = Path(args.output)
        save_dataset(exp, out)
        model_out = _model_output(out)
        save_dataset(num, model_out)
        print(f"wrote {out} and {model_out}")
    if args.plot:
        from ..plotting.experiment import plot_bifurcation_comparison, save_figure

        _agg()
        fig = plot_bifurcation_comparison(exp, num, comparison=cmp)
        print(f"wrote {save_figure(fig, args.plot)}")


def _print_points(exp, key):
    from .. import display

    units = exp[key].attrs.get("units", "")
    shown, scale = display.unit_of(units, small=True) if display.current() == "field" or units == "rad/s" \
        else (units, 1.0)
    print(f"{key + ' (' + shown + ')':>16} {'regime':>12} {'max rpm':>8} {'min rpm':>8} {'mean rpm':>8} "
          f"{'period s':>8} {'stick':>6} {'window s':>12}")
    for j in range(exp.sizes[key]):
        p = exp.isel({key: j})
        per = float(p.period)
        print(f"{float(p[key]) * scale:16.4g} {p.regime.values!s:>12} {float(p.bit_speed_max) * RPM:8.1f} "
              f"{float(p.bit_speed_min) * RPM:8.1f} {float(p.bit_speed_mean) * RPM:8.1f} "
              f"{(f'{per:.3f}' if math.isfinite(per) else '-'):>8} {float(p.stick_fraction):6.2f} "
              f"{float(p.window_start):5.1f}–{float(p.window_end):<5.1f}")


def _tol_rpm(tol):
    from ..experiment.metrics import _tolerance_value

    return _tolerance_value(tol) * RPM


def _pct(v, unit="%"):
    return f"{100 * v:.1f} {unit}" if math.isfinite(v) else "-"


def _is_number(text):
    try:
        float(text)
        return True
    except ValueError:
        return False


def _agg():
    import matplotlib

    matplotlib.use("Agg", force=False)
