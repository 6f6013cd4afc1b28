"""Measured data: channel maps, file readers and synthetic measurements.

Submodules are imported on first use so that ``import stickslip.experiment`` stays light:

- :mod:`.channels` — channel-map TOML parsing and validation;
- :mod:`.readers` — :func:`read_measurement` (``.mat``, ``.csv``, ``.tdms`` → SI dataset);
- :mod:`.synthetic` — :func:`synthesize` and :func:`write_measurement` (simulation → file).
"""

from __future__ import annotations

import importlib

__all__ = ["read_measurement", "load_channel_map", "synthesize", "write_measurement"]

_LAZY = {
    "read_measurement": "readers",
    "detect_dropouts": "readers",
    "derive_speed": "readers",
    "load_channel_map": "channels",
    "synthesize": "synthetic",
    "write_measurement": "synthetic",
}


def __getattr__(name: str):
    if name in _LAZY:
        return getattr(importlib.import_module(f".{_LAZY[name]}", __name__), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
