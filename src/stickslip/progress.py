"""Progress on stderr for long computations (``simulate``, ``continuation``, ``controller``).

One tqdm line, shown only once the work has taken longer than :data:`PROGRESS_AFTER` seconds, and
by default only when stderr is a terminal: ``progress=None`` (the default), ``True`` (always, e.g.
``--progress``, or ``STICKSLIP_PROGRESS=1``) or ``False`` (never, ``--no-progress`` or
``STICKSLIP_PROGRESS=0``). A fast or piped command prints nothing.
"""

from __future__ import annotations

import os
import sys
import threading
import time

__all__ = ["PROGRESS_AFTER", "Progress", "shown"]

#: wall time (s) after which long work shows its progress
PROGRESS_AFTER = 3.0


def shown(progress) -> bool:
    """Whether progress is shown: ``progress`` if given, else ``STICKSLIP_PROGRESS`` if set, else
    whether stderr is a terminal."""
    if progress is not None:
        return bool(progress)
    return flag_or_terminal("STICKSLIP_PROGRESS")


def flag_or_terminal(name: str) -> bool:
    """The environment flag ``name`` if set (anything but "" or "0" is on), else whether stderr is a
    terminal: the rule for progress lines and the engine's "compiling" line."""
    flag = os.environ.get(name)
    if flag is not None:
        return flag not in ("", "0")
    try:
        return sys.stderr.isatty()
    except (AttributeError, ValueError):
        return False


class Progress:
    """A progress line that appears :data:`PROGRESS_AFTER` s after it is opened (a timer thread),
    if :func:`shown`. ``stage(text)`` names what is being done; ``update(n, text)`` sets the count
    done (of ``total``, if known) and a note. Use as a context manager (closed on exit)."""

    def __init__(self, desc, *, total=None, unit="it", progress=None, after=None):
        self.desc, self.total, self.unit = desc, total, unit
        self.n, self.note, self.bar = 0, "", None
        self._lock = threading.Lock()
        self._timer = None
        if shown(progress):
            wait = PROGRESS_AFTER if after is None else after
            self._timer = threading.Timer(wait, self._show)
            self._timer.daemon = True
            if wait > 0:
                self._timer.start()
            else:
                self._show()

    def _show(self):
        from tqdm.auto import tqdm

        with self._lock:
            if self._timer is None:
                return
            count = "{n_fmt}" if self.total is None else "{n_fmt}/{total_fmt}"
            self.bar = tqdm(total=self.total, initial=self.n, desc=self.desc, unit=self.unit, file=sys.stderr,
                            dynamic_ncols=True, leave=False, bar_format="{desc}: " + count + " {unit}s [{elapsed}]{postfix}")
            self.bar.set_postfix_str(self.note, refresh=True)

    def stage(self, text):
        self.update(self.n, text)

    def update(self, n=None, text=None):
        with self._lock:
            if n is not None:
                self.n = n
            if text is not None:
                self.note = text
            if self.bar is not None:
                self.bar.n = self.n
                self.bar.set_postfix_str(self.note, refresh=False)
                self.bar.refresh()

    def close(self):
        with self._lock:
            if self._timer is not None:
                self._timer.cancel()
                self._timer = None
            if self.bar is not None:
                self.bar.close()
                self.bar = None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
        return False
