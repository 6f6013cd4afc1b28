"""The size guard: a sweep whose result would not fit in memory is refused before it starts.

The estimate is points × variables: every point of a sweep holds :data:`VARIABLES_PER_POINT`
numbers (8 bytes) and two strings (regime and status, up to 40 characters of 4 bytes), and the
runner and the assembly into a dataset hold about :data:`COPIES` copies of that at once.
"""

from __future__ import annotations

import os

from ..errors import ConfigError

__all__ = ["BYTES_PER_POINT", "available_memory", "check_size"]

VARIABLES_PER_POINT = 16  # 7 outputs, final state (5) and mode, grid indices, block plan
COPIES = 3
BYTES_PER_POINT = COPIES * (VARIABLES_PER_POINT * 8 + 2 * 4 * 40)


def available_memory() -> int:
    """Bytes of memory available to a new allocation (MemAvailable on Linux, else physical memory)."""
    try:
        with open("/proc/meminfo") as f:
            for line in f:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except (OSError, ValueError, IndexError):
        pass
    try:
        return int(os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES"))
    except (ValueError, OSError, AttributeError):
        return 1 << 62  # unknown: do not refuse


def _bytes(n: float) -> str:
    for unit in ("B", "kB", "MB", "GB", "TB", "PB"):
        if n < 1000 or unit == "PB":
            return f"{n:.3g} {unit}"
        n /= 1000.0
    return f"{n:.3g} PB"  # pragma: no cover


def check_size(n_points: int, field: str, hint: str, available: int | None = None):
    """Refuse (:class:`~stickslip.errors.ConfigError` on ``field``) a sweep of ``n_points`` whose
    estimated result (``n_points`` × :data:`BYTES_PER_POINT`) exceeds the available memory."""
    need = int(n_points) * BYTES_PER_POINT
    avail = available_memory() if available is None else int(available)
    if need > avail:
        raise ConfigError(field, f"{int(n_points):,} points would need about {_bytes(need)} of memory for the "
                                 f"result ({BYTES_PER_POINT} B a point), more than the {_bytes(avail)} available; "
                                 f"{hint}")
