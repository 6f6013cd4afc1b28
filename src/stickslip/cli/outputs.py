"""Output files of the subcommands, checked before any computation and written atomically.

Every output (``-o``, ``--plot``) is checked up front: its folder can be written, it is not a
directory, a figure has a known image extension (``.png``, ``.pdf``, ``.svg``; none means ``.png``,
which is appended, so the printed name is the written one), and it is not one of the command's
inputs (config, ``--model``, ``--channels``, data files) or another of its outputs. An existing
output file is replaced, atomically (a temporary file in the same folder, then ``os.replace``).
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

from ..errors import ConfigError

__all__ = ["PLOT_EXTENSIONS", "check_outputs", "plot_path"]

PLOT_EXTENSIONS = (".png", ".pdf", ".svg")


def plot_path(path, option="--plot") -> Path:
    """A figure path with a known extension: ``foo`` → ``foo.png``; ``foo.xyz`` is refused."""
    p = Path(path)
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


def _writable_folder(path: Path, option: str):
    """Refuse a path whose nearest existing ancestor is not a writable directory (probed)."""
    parent = path.parent if str(path.parent) else Path(".")
    folder = parent
    while not folder.exists():
        if folder.parent == folder:
            break
        folder = folder.parent
    if not folder.is_dir():
        raise ConfigError(option, f"cannot write {path}: {folder} is not a directory")
    try:
        fd, probe = tempfile.mkstemp(prefix=".stickslip-probe-", dir=folder)
    except OSError as exc:
        raise ConfigError(option, f"cannot write {path}: {folder} is not writable ({exc.strerror})") from None
    os.close(fd)
    os.unlink(probe)


def check_output(path, option: str) -> Path:
    """Check one output path (see module doc) except for clashes; returns it as a Path."""
    p = Path(path)
    if not str(path).strip():
        raise ConfigError(option, "empty file name")
    if p.is_dir():
        raise ConfigError(option, f"{p} is a directory; give a file name")
    if p.exists() and not p.is_file():
        raise ConfigError(option, f"{p} exists and is not a regular file")
    _writable_folder(p, option)
    return p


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
