"""``stickslip log analyze``: a rig log in, stick-slip along the well out, set against the model.

    stickslip log analyze LOG [LOG ...] --channels MAP.toml [--well WELL.toml] [-o log.nc] [--plot log.png]
"""

from __future__ import annotations

from ..errors import ConfigError
from ..units import RPM_PER_RAD_S as RPM
from .common import add_units_option, input_config_path

_EPILOG = """examples:
  stickslip log analyze run.xml --channels examples/log_channels.toml --plot log.png
  stickslip log analyze run.xml --channels examples/log_channels.toml --well examples/aarsnes_shor_well_a.toml \\
      --operating-window 4x3 -o log.nc --plot log.png"""


def register(sub):
    import argparse

    p = sub.add_parser("log", help="field logs (WITSML, LAS, EDR CSV): stick-slip along the well, against the model",
                       description="Rig logs: activity, both stick-slip severity definitions in windows, per-stand "
                                   "summaries, the bit's speed from surface data and the well model's verdict.",
                       epilog=_EPILOG, formatter_class=argparse.RawDescriptionHelpFormatter)
    lsub = p.add_subparsers(dest="log_command", required=True, metavar="ACTION")
    a = lsub.add_parser("analyze", help="analyse a log", description="Analyse a rig log (several files of one "
                        "log are joined in index order).")
    a.add_argument("files", nargs="+", metavar="LOG", help="log file(s): .xml (WITSML 1.4.1.1), .las, .csv")
    a.add_argument("--channels", required=True, metavar="MAP.toml", help="log channel map")
    a.add_argument("--well", metavar="WELL.toml", help="the well (multi_section): bit-speed estimate and the model "
                   "against the log per stand")
    a.add_argument("--window", type=float, default=10.0, metavar="SECONDS", help="severity window (default 10 s)")
    a.add_argument("--operating-window", metavar="NxM", help="with --well: an N (RPM) x M (WOB) map per stand "
                   "around the log's point, e.g. 4x3")
    a.add_argument("-o", "--output", metavar="FILE.nc", help="write the analysis (netCDF)")
    a.add_argument("--plot", metavar="PNG", help="write the mud-log figure")
    add_units_option(a)
    a.set_defaults(func=run_analyze)


def _grid(text):
    if text is None:
        return None
    a, sep, b = text.lower().partition("x")
    try:
        nx, ny = int(a), int(b)
    except ValueError:
        raise ConfigError("--operating-window", f"expected NxM such as 4x3, got {text!r}") from None
    if not sep or nx < 2 or ny < 2 or nx * ny > 400:
        raise ConfigError("--operating-window", f"expected N, M >= 2 and N*M <= 400, got {text!r}")
    return nx, ny


def run_analyze(args) -> int:
    from ..fieldlog import read_log
    from ..fieldlog.analyze import analyze_log
    from ..fieldlog.severity import SeveritySettings
    from .outputs import check_outputs, plot_path

    grid = _grid(args.operating_window)
    if grid and not args.well:
        raise ConfigError("--operating-window", "needs --well")
    outputs = [("-o", args.output, [])] if args.output else []
    if args.plot:
        args.plot = str(plot_path(args.plot))
        outputs.append(("--plot", args.plot, []))
    inputs = [*args.files, args.channels] + ([input_config_path(args.well)] if args.well else [])
    check_outputs(outputs, inputs=inputs)
    ds = read_log(args.files if len(args.files) > 1 else args.files[0], args.channels)
    result = analyze_log(ds, well=args.well, severity=SeveritySettings(window=args.window))
    if args.well:
        from ..fieldlog.against_model import model_against_log

        result = model_against_log(result, args.well, window=grid)
    _print(result)
    if args.output:
        print(f"wrote {result.stickslip.save(args.output)}")
    if args.plot:
        from ..io import save_figure
        from ..plotting.fieldlog import plot_log_analysis

        print(f"wrote {save_figure(plot_log_analysis(result), args.plot)}")
    return 0


def _print(ds):
    import json

    import numpy as np

    acts = json.loads(ds.attrs["activity_names"])
    regimes = json.loads(ds.attrs["regime_names"])
    code = ds["activity"].values
    print(f"log             {ds.attrs.get('source')} ({ds.attrs.get('format')}), {ds.sizes['time']} samples, "
          f"{float(ds.time.values[-1] - ds.time.values[0]) / 3600:.3g} h")
    print("activity        " + ", ".join(f"{a} {100 * np.mean(code == i):.1f} %" for i, a in enumerate(acts)
                                         if np.any(code == i)))
    if "rig_state_agreement" in ds.attrs:
        agree = ds.attrs["rig_state_agreement"]
        print(f"rig state       {'agrees on ' + format(100 * agree, '.1f') + ' % of samples' if isinstance(agree, float) else agree}")
    print(f"bit speed from  {ds.attrs.get('bit_speed_source')}; regime from {ds.attrs.get('regime_source')}")
    if "bit_speed_estimate_rms_vs_downhole" in ds.attrs:
        print(f"estimate        RMS {ds.attrs['bit_speed_estimate_rms_vs_downhole'] * RPM:.3g} rpm from the downhole RPM "
              f"while drilling ({100 * ds.attrs['bit_speed_estimate_rms_vs_downhole_relative']:.3g} % of its mean)")
    n = ds.sizes.get("stand", 0)
    print(f"stands          {n}")
    if not n:
        return
    from .. import display

    (lu, lf), (fu, ff) = display.unit("length"), display.unit("force")
    pred = "predicted_regime" in ds
    head = (f"  {'#':>3} {'depth (' + lu + ')':>15} {'RPM':>6} {'WOB ' + fu:>7} {'sev ours':>8} {'sev torque':>10} "
            f"{'observed':>11}")
    print(head + (f" {'predicted':>11} {'sev model':>9}" if pred else ""))
    for i in range(n):
        ours = float(ds["stand_severity_bit_speed"].values[i]) if "stand_severity_bit_speed" in ds else float("nan")
        top, bottom = float(ds["stand_depth_top"].values[i]) * lf, float(ds["stand_depth_bottom"].values[i]) * lf
        row = (f"  {i + 1:>3} {top:>7.1f}-{bottom:<7.1f} "
               f"{float(ds['stand_rpm'].values[i]) * RPM:>6.1f} {float(ds['stand_wob'].values[i]) * ff:>7.1f} "
               f"{ours:>8.3f} {float(ds['stand_severity_operator_torque'].values[i]):>10.3f} "
               f"{regimes[int(ds['stand_regime'].values[i])]:>11}")
        if pred:
            row += f" {regimes[int(ds['predicted_regime'].values[i])]:>11} {float(ds['predicted_severity'].values[i]):>9.3f}"
        print(row)
    if pred:
        print(f"model vs log    {ds.attrs['model_against_log']}")
