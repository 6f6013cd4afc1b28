"""``stickslip modes CONFIG.toml [-n 3] [--top fixed|free|drive] [--bit free|fixed] [--set key=value ...]``."""

from __future__ import annotations

from .common import add_units_option, parse_sets


def register(sub):
    from ..modes import BITS, TOPS

    p = sub.add_parser("modes", help="print the natural frequencies (linear torsional modes) of a string")
    p.add_argument("config", help="model config (TOML)")
    p.add_argument("-n", type=int, default=3, help="number of modes (default 3)")
    p.add_argument("--top", choices=TOPS, default="fixed", help="top boundary: fixed (ideal speed control), "
                   "free, or drive (the top drive with its controller); default fixed")
    p.add_argument("--bit", choices=BITS, default="free", help="bit boundary (default free)")
    p.add_argument("--set", action="append", metavar="KEY=VALUE", default=[], help="override a config value (repeatable)")
    add_units_option(p)
    p.set_defaults(func=run)


def run(args) -> int:
    from .. import load_config, natural_frequencies

    cfg = load_config(args.config)
    changes = parse_sets(args.set)
    if changes:
        cfg = cfg.replace(changes)
    f = natural_frequencies(cfg, n=args.n, top=args.top, bit=args.bit)
    print(f"mode  frequency (Hz)  period (s)    top {args.top}, bit {args.bit}")
    for i, fi in enumerate(f, 1):
        print(f"{i:4d}  {fi:14.6g}  {1.0 / fi:10.6g}")
    if len(f) < args.n:
        print(f"({len(f)} non-zero modes only)")
    return 0
