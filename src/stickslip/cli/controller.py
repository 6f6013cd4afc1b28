"""``stickslip controller CONFIG [--plot PNG] [--set key=value ...] [--[no-]progress]``: the drive, its tunings, R(f)
and the linear stability of steady rotation."""

from __future__ import annotations

from .common import add_progress_flags, add_units_option, input_config_path, parse_sets


def register(sub):
    p = sub.add_parser("controller", help="top-drive controller: tunings, reflection coefficient, stability")
    p.add_argument("config", help="model config (TOML)")
    p.add_argument("--plot", metavar="PNG", help="write the reflection coefficient R(f) with the first modes marked")
    p.add_argument("--set", action="append", metavar="KEY=VALUE", default=[], help="override a config value (repeatable)")
    add_units_option(p)
    add_progress_flags(p)
    p.set_defaults(func=run)


#: the dimension of each printed gain (:mod:`stickslip.display` shows it in SI or field units)
_GAIN_DIMENSIONS = {"kp": "gain_torque_per_speed", "ki": "gain_torque_per_angle", "impedance": "gain_torque_per_speed",
                    "torque_filter_time": "time"}


def _gains(d):
    from .. import display

    out = []
    for k, v in d.items():
        if isinstance(v, (str, tuple)):
            continue
        name = k.removeprefix("top_drive.")
        label, f = display.unit(_GAIN_DIMENSIONS[name]) if name in _GAIN_DIMENSIONS else ("", 1.0)
        out.append(f"{name} = {v * f:.6g} {label}".rstrip())
    return ", ".join(out)


def run(args) -> int:
    import numpy as np

    from .. import load_config
    from ..control import controller_summary
    from ..units import RPM_PER_RAD_S
    from .outputs import check_outputs, plot_path

    if args.plot:
        args.plot = str(plot_path(args.plot))
        check_outputs([("--plot", args.plot, [])], inputs=[input_config_path(args.config)])
    cfg = load_config(args.config)
    changes = parse_sets(args.set)
    if changes:
        cfg = cfg.replace(changes)
    s = controller_summary(cfg, progress=args.progress)
    print(f"mode              {s['mode']}" + (f" ({_gains(s['gains'])})" if s["gains"] else ""))
    print("first modes       " + ", ".join(f"{f:.4g} Hz" for f in s["modes"]))
    if s["impedance"] is None:
        print(f"impedance         - ({s['impedance_error']})")
    else:
        from .. import display

        zu, zf = display.unit("gain_torque_per_speed")
        print(f"impedance ζ       {s['impedance'] * zf:.6g} {zu}")
        print("R at first modes  " + ", ".join(f"{r:.4g}" for r in s["reflection_at_modes"]))
        for method, t in s.get("tunings", {}).items():
            print(f"tuning {method:<12}{t['top_drive.mode']}: {_gains(t)}")
    st = s["stability"]
    if np.isfinite(st["bit_speed"]):
        lead = st["eigenvalues"][0]
        print(f"steady rotation   {st['bit_speed'] * RPM_PER_RAD_S:.6g} rpm, "
              f"{'stable' if st['stable'] else 'unstable'} (leading eigenvalue {lead.real:.4g}{lead.imag:+.4g}j 1/s)")
    else:
        print("steady rotation   none")
    if args.plot:
        from ..plotting.controllers import plot_reflection

        plot_reflection([cfg], args.plot)
        print(f"wrote {args.plot}")
    return 0
