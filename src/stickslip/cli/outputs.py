"""Output files of the subcommands, checked before any computation and written atomically.

Every output (``-o``, ``--plot``) is checked up front: its folder can be written, it is not a
directory, a figure has a known image extension (``.png``, ``.pdf``, ``.svg``; none means ``.png``,
which is appended, so the printed name is the written one), and it is not one of the command's
inputs (config, ``--model``, ``--channels``, data files) or another of its outputs. An existing
output file is replaced, atomically (a temporary file in the same folder, then ``os.replace``).
"""

from __future__ import annotations

import os
from pathlib import Path

from ..errors import ConfigError

__all__ = ["PLOT_EXTENSIONS", "check_outputs", "plot_path"]

PLOT_EXTENSIONS = (".png", ".pdf", ".svg")


def plot_path(path, option="--plot") -> Path:
    """A figure path with a known extension: ``foo`` → ``foo.png``; ``foo.xyz`` is refused."""
    p = Path(path)
    if p.is_dir() or not p.name:
        raise ConfigError(option, f"{path} is a directory; give a file name")
    ext = p.suffix.lower()
    if not ext:
        return p.with_name(p.name + ".png")
    if ext not in PLOT_EXTENSIONS:
        raise ConfigError(option, f"unknown image format {p.suffix!r} of {p}; use "
                                  f"{', '.join(PLOT_EXTENSIONS[:-1])} or {PLOT_EXTENSIONS[-1]}")
    return p


def _same(a: Path, b: Path) -> bool:
    try:
        if a.exists() and b.exists():
            return os.path.samefile(a, b)
    except OSError:
        pass
    return os.path.realpath(a) == os.path.realpath(b)


def check_output(path, option: str) -> Path:
    """Check one output path (see module doc) except for clashes; returns it as a Path."""
    from ..io import check_writable

    return check_writable(path, option)


def check_outputs(outputs, inputs=()):
    """Check ``outputs`` (``[(option, path, derived paths)]``) against each other and ``inputs``.

    ``derived paths``: the other files an output stands for (a plot prefix's figures, a sweep's
    checkpoint). Raises :class:`~stickslip.errors.ConfigError` naming the option.
    """
    seen = []
    ins = [Path(i) for i in inputs if i is not None]
    for option, path, derived in outputs:
        p = check_output(path, option)
        for q in [p, *map(Path, derived)]:
            for i in ins:
                if _same(q, i):
                    raise ConfigError(option, f"{q} is an input of this command; it would be overwritten "
                                              "(choose another output file)")
            for other, o in seen:
                if _same(q, o):
                    raise ConfigError(option, f"{q} is also the output of {other}")
        seen.extend((option, q) for q in [p, *map(Path, derived)])
