"""Small argument helpers shared by the subcommands."""

from __future__ import annotations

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
    """``"37:41"`` → ``(37.0, 41.0)`` seconds; None passes through."""
    if text is None:
        return None
    a, sep, b = text.partition(":")
    try:
        t0, t1 = float(a), float(b)
    except ValueError:
        raise ConfigError("--window", f"expected T0:T1 in seconds, got {text!r}") from None
    if not sep or not t1 > t0:
        raise ConfigError("--window", f"expected T0:T1 with T1 > T0, got {text!r}")
    return t0, t1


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
    print("\n".join(lines), file=file)
