"""Command line: ``stickslip SUBCOMMAND ...`` — a thin layer over the library, no logic of its own.

Each subcommand lives in its own module exposing ``register(subparsers)``, which adds its parser
and sets ``func`` (called with the parsed namespace, returns an exit status). Exit statuses:
0 when everything converged; 3 when some points did not converge or failed (a one-line summary on
stderr); 2 for a user error (:class:`stickslip.StickSlipError`: one line naming the field, no
traceback); 1 when an output cannot be written (a full disk: the line says what was kept); 130 when
interrupted, 143 on SIGTERM (the message says what was saved). Output to a closed pipe (``| head``)
is dropped quietly. Outputs are checked before any computation (:mod:`.outputs`).
"""

from __future__ import annotations

import argparse
import importlib
import re
import sys
import warnings

from ..errors import OutputError, StickSlipError

__all__ = ["main"]

SUBCOMMANDS = ("simulate", "modes", "sweeps", "continuation", "experiment", "sensitivity", "controller", "torque_drag",
               "log", "explore")


class Parser(argparse.ArgumentParser):
    """An argument parser that reads ``-60rpm:...``, ``-5kN`` or ``-inf`` as a value, not as an
    option: an argument starting with '-' and a digit ('-.' and a digit, '-inf', '-nan') is a value."""

    def __init__(self, *args, **kw):
        super().__init__(*args, **kw)
        self._negative_number_matcher = re.compile(r"^-(\.?\d|(inf|nan)\b)", re.IGNORECASE)


def build_parser() -> argparse.ArgumentParser:
    parser = Parser(prog="stickslip", description="Torsional stick-slip of drill strings and test rigs.")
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


def _interrupted(args, what="interrupted") -> str:
    """The message of an interrupted command: what was actually saved."""
    from pathlib import Path

    from ..sweep.store import default_store, discard, saved_points

    output = getattr(args, "checkpoint", lambda a: None)(args)
    if output is None:
        if hasattr(args, "checkpoint"):
            return f"{what}: nothing saved (without -o FILE a sweep keeps no checkpoint to resume from)"
        return f"{what}: nothing written"
    store = default_store(output)
    n = saved_points(store)
    if n == 0:
        if Path(store).is_dir() and not Path(store).is_symlink():
            discard(store)
        return f"{what} before any point finished: nothing saved"
    return f"{what}: {n} finished points are saved in {store}/; rerun with --resume to continue"


def _kept(args) -> str:
    """What a command that could not write its output keeps: a sweep's finished points."""
    from ..sweep.store import default_store, saved_points

    output = getattr(args, "checkpoint", lambda a: None)(args)
    n = saved_points(default_store(output)) if output is not None else 0
    if n:
        return f"; {n} finished points are kept in {default_store(output)}/ (free space, rerun with --resume)"
    return ""


class Terminated(KeyboardInterrupt):
    """SIGTERM, raised as an interruption: the same clean-up (no partial files), its own message."""


def _on_sigterm(signum, frame):
    raise Terminated()


def _quiet_broken_pipe():
    """stdout's reader went away (``| head -1``): send the rest of the output nowhere, quietly."""
    import os

    devnull = os.open(os.devnull, os.O_WRONLY)
    try:
        os.dup2(devnull, sys.stdout.fileno())
    except (OSError, ValueError):
        pass


def _one_line_warnings(default):
    """``warnings.showwarning`` printing the package's own warnings as one line."""
    from ..sweep.store import CheckpointWarning

    def show(message, category, filename, lineno, file=None, line=None):
        if issubclass(category, CheckpointWarning):
            print(f"stickslip: warning: {message}", file=file or sys.stderr)
        else:
            default(message, category, filename, lineno, file, line)

    return show


def main(argv=None) -> int:
    import signal

    parser = build_parser()
    args = parser.parse_args(argv)
    empty = _empty_option(parser, args)
    if empty:
        print(f"stickslip: error: {empty}: empty value (give a file name or value)", file=sys.stderr)
        return 2
    old = signal.getsignal(signal.SIGTERM)
    mine = old is signal.SIG_DFL and _main_thread()
    if mine:
        signal.signal(signal.SIGTERM, _on_sigterm)
    try:
        code = _run(args)
    finally:
        if mine:
            signal.signal(signal.SIGTERM, old)
    if argv is None and code in (130, 128 + signal.SIGTERM):
        _exit_now(code)
    return code


def _exit_now(code):
    """An interrupted program (``argv is None``) exits at once, without the interpreter's teardown.

    What was finished is on disk already (checkpoint blocks and outputs are written atomically), but
    compiled runs may still be going on worker threads (they cannot be stopped): the teardown would
    wait for them, and tearing down numba's and llvmlite's native objects after an interrupt has
    crashed the process ("double free", SIGABRT instead of exit status 130)."""
    import os

    for stream in (sys.stdout, sys.stderr):
        try:
            stream.flush()
        except (OSError, ValueError):
            pass
    os._exit(code)


def _empty_option(parser, args):
    """The first option given an empty string (``-o ''``, which a plain ``if args.output`` took for
    no output, silently), or None."""
    sub = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction)).choices[args.command]
    for action in sub._actions:
        value = getattr(args, action.dest, None)
        values = value if isinstance(value, list) else [value]
        if action.option_strings and any(isinstance(v, str) and not v.strip() for v in values):
            return "/".join(action.option_strings)
    return None


def _main_thread() -> bool:
    import threading

    return threading.current_thread() is threading.main_thread()


def _run(args) -> int:
    import signal

    with warnings.catch_warnings():
        from ..sweep.store import CheckpointWarning

        warnings.simplefilter("always", CheckpointWarning)
        warnings.showwarning = _one_line_warnings(warnings.showwarning)
        try:
            from .. import display

            with display.use(getattr(args, "units", "si")):  # --units: printed and plotted units
                code = int(args.func(args) or 0)
            sys.stdout.flush()
            return code
        except BrokenPipeError:
            _quiet_broken_pipe()
            return 0
        except OutputError as exc:
            print(f"stickslip: error: {exc}{_kept(args)}", file=sys.stderr)
            return 1
        except StickSlipError as exc:
            print(f"stickslip: error: {exc}", file=sys.stderr)
            return 2
        except Terminated:
            print(f"stickslip: {_interrupted(args, 'terminated (SIGTERM)')}", file=sys.stderr)
            return 128 + signal.SIGTERM
        except KeyboardInterrupt:
            print(f"stickslip: {_interrupted(args)}", file=sys.stderr)
            return 130


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
