"""Small argument helpers shared by the subcommands."""

from __future__ import annotations

from .._kernel.codes import failure_reason, is_failed
from ..errors import ConfigError


def parse_sets(items) -> dict:
    """``["bit.wob=55 kN", ...]`` → ``{"bit.wob": "55 kN"}`` (numbers stay numbers)."""
    out = {}
    for item in items or ():
        key, sep, value = item.partition("=")
        if not sep or not key.strip():
            raise ConfigError("--set", f"expected KEY=VALUE, got {item!r}")
        value = value.strip()
        try:
            out[key.strip()] = float(value)
        except ValueError:
            out[key.strip()] = value
    return out


def parse_window(text):
    """``"37:41"`` (seconds) or ``"37s:41s"``, ``"37 s:41 s"``, ``"0.5min:1min"`` → ``(37.0, 41.0)``
    seconds; None passes through."""
    if text is None:
        return None
    from ..units import to_si

    a, sep, b = text.partition(":")
    try:
        t0, t1 = (float(x) if _bare(x) else to_si(x.strip(), "time", "--window") for x in (a, b))
    except ConfigError:
        raise ConfigError("--window", f"expected T0:T1 in seconds (or with time units, e.g. 37s:41s), "
                                      f"got {text!r}") from None
    if not sep or not t1 > t0:
        raise ConfigError("--window", f"expected T0:T1 with T1 > T0, got {text!r}")
    return t0, t1


def _bare(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True


def add_units_option(p):
    """``--units si|field``: the printed and plotted units (:mod:`stickslip.display`); checked when
    the command runs (a bad value is one line, exit status 2)."""
    p.add_argument("--units", default="si", metavar="si|field", help="printed and plotted units: si (rpm, m, kN, "
                   "kN·m; default) or field (rpm, ft, klbf, kft·lbf); inputs take any unit either way, files stay SI")


def deprecated(old: str, new: str):
    """One line on stderr: an option spelling that still works but is on its way out."""
    import sys

    print(f"stickslip: warning: {old} is deprecated: use {new}", file=sys.stderr)


def print_metrics(m: dict, file=None):
    """Print a metrics dict in engineer's units (rpm, s, %)."""

    from ..units import RPM_PER_RAD_S as rpm
    lines = [
        f"regime          {m['regime']}",
        f"period          {m['period']:.4g} s" if m['period'] == m['period'] else "period          -",
        f"bit speed max   {m['bit_speed_max'] * rpm:.4g} rpm",
        f"bit speed min   {m['bit_speed_min'] * rpm:.4g} rpm",
        f"bit speed mean  {m['bit_speed_mean'] * rpm:.4g} rpm",
        f"stick fraction  {100 * m['stick_fraction']:.3g} %",
        f"severity        {m['severity']:.4g}",
    ]
    if "bounce_fraction" in m:
        lines.insert(6, f"bounce fraction {100 * m['bounce_fraction']:.3g} %")
    print("\n".join(lines), file=file)


# ------------------------------------------------------------------ exit statuses
#: exit status when some points did not converge or failed (documented in the README)
EXIT_INCOMPLETE = 3


def status_summary(statuses, what="points") -> tuple[int, str]:
    """``(exit status, one-line summary)`` of per-point statuses: 0 and "" when all converged,
    :data:`EXIT_INCOMPLETE` and e.g. "3 of 40 points did not converge, 1 failed" otherwise."""
    import numpy as np

    from .._kernel.codes import is_converged, is_failed

    st = np.asarray(statuses).astype(str).ravel()
    n = st.size
    failed = int(is_failed(st).sum())
    not_conv = int(n - failed - is_converged(st).sum())
    if not (failed or not_conv):
        return 0, ""
    if n == 1:
        what = str(st[0]) if failed else ("ran away (not converged: runaway)" if st[0].endswith("runaway")
                                          else "did not reach its steady state (not converged)")
        return EXIT_INCOMPLETE, f"the run {what} (exit status {EXIT_INCOMPLETE})"
    parts = []
    if not_conv:
        parts.append(f"{not_conv} did not converge")
    if failed:
        reasons = sorted({failure_reason(s) for s in st if is_failed(s)})
        parts.append(f"{failed} failed ({'; '.join(reasons[:3])})")
    return EXIT_INCOMPLETE, (f"of {n} {what}, {' and '.join(parts)}: see their status "
                             f"(exit status {EXIT_INCOMPLETE})")


def finish_status(statuses, what="points") -> int:
    """Print the summary of :func:`status_summary` on stderr when not all converged; return the
    exit status."""
    import sys

    code, text = status_summary(statuses, what)
    if code:
        print(f"stickslip: {text}", file=sys.stderr)
    return code


def input_config_path(source):
    """The file a config argument reads (as :func:`stickslip.load_config` resolves it)."""
    from pathlib import Path

    from ..config import EXAMPLES

    path = Path(source)
    if not path.exists() and (EXAMPLES / path.name).exists() and not path.parent.parts:
        return EXAMPLES / path.name
    return path


def add_progress_flags(p):
    """``--progress`` / ``--no-progress``, as ``simulate`` has them (default None: on a terminal,
    for work longer than 3 s; ``STICKSLIP_PROGRESS=1`` forces it: :mod:`stickslip.progress`)."""
    g = p.add_mutually_exclusive_group()
    g.add_argument("--progress", dest="progress", action="store_true", default=None,
                   help="always show a progress line on stderr (default: on a terminal, for work longer than 3 s)")
    g.add_argument("--no-progress", dest="progress", action="store_false", help="never show a progress line")
