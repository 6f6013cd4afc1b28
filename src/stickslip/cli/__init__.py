"""Command line: ``stickslip SUBCOMMAND ...`` — a thin layer over the library, no logic of its own.

Each subcommand lives in its own module exposing ``register(subparsers)``, which adds its parser
and sets ``func`` (called with the parsed namespace, returns an exit status). User errors
(:class:`stickslip.StickSlipError`) print one line and exit with status 2.
"""

from __future__ import annotations

import argparse
import importlib
import sys

from ..errors import StickSlipError

__all__ = ["main"]

SUBCOMMANDS = ("simulate", "sweeps", "experiment", "sensitivity")


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="stickslip", description="Torsional stick-slip of drill strings and test rigs.")
    from .. import __version__

    parser.add_argument("--version", action="version", version=f"stickslip {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for name in SUBCOMMANDS:
        try:
            mod = importlib.import_module(f".{name}", __name__)
        except ModuleNotFoundError as exc:
            if exc.name == f"{__name__}.{name}":
                continue  # subcommand not installed in this build
            raise
        mod.register(sub)
    return parser


def main(argv=None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return int(args.func(args) or 0)
    except StickSlipError as exc:
        print(f"stickslip: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("stickslip: interrupted (finished points are saved; rerun with --resume)", file=sys.stderr)
        return 130


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
