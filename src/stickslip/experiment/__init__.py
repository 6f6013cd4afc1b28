"""Measured data: channel maps, file readers and synthetic measurements.

Submodules are imported on first use so that ``import stickslip.experiment`` stays light:

- :mod:`.channels` — channel-map TOML parsing and validation;
- :mod:`.readers` — :func:`read_measurement` (``.mat``, ``.csv``, ``.tdms`` → SI dataset);
- :mod:`.synthetic` — :func:`synthesize` and :func:`write_measurement` (simulation → file);
- :mod:`.metrics` — :func:`measured_metrics` (the simulator's metrics on measured data),
  :func:`stuck_stretches`, :func:`friction_curve`, :func:`cycle_features`, :func:`data_quality`;
- :mod:`.identify` — :func:`identify` (fit config keys to a measured run);
- :mod:`.oefit` — :func:`identify_output` (output-error fit on the raw channels, several windows),
  :func:`bootstrap` (:mod:`.uncertainty`); :mod:`.cycles` (cycles re-synchronised at breakaways);
- :mod:`.validate` — :func:`validate` (predict a window not used in the fit);
- :mod:`.compare` — :func:`experimental_bifurcation`, :func:`numerical_bifurcation`,
  :func:`compare_bifurcation`.
"""

from __future__ import annotations

import importlib

__all__ = [
    "Identification",
    "OutputFit",
    "Validation",
    "bootstrap",
    "data_quality",
    "identify_output",
    "validate",
    "compare_bifurcation",
    "cycle_features",
    "experimental_bifurcation",
    "friction_curve",
    "identify",
    "load_channel_map",
    "measured_metrics",
    "numerical_bifurcation",
    "read_measurement",
    "stuck_stretches",
    "synthesize",
    "write_measurement",
]

_LAZY = {
    "read_measurement": "readers",
    "detect_dropouts": "readers",
    "derive_speed": "readers",
    "load_channel_map": "channels",
    "synthesize": "synthetic",
    "write_measurement": "synthetic",
    "measured_metrics": "metrics",
    "stuck_stretches": "metrics",
    "friction_curve": "metrics",
    "cycle_features": "metrics",
    "data_quality": "metrics",
    "identify_output": "oefit",
    "OutputFit": "oefit",
    "bootstrap": "uncertainty",
    "experimental_bifurcation": "compare",
    "numerical_bifurcation": "compare",
    "compare_bifurcation": "compare",
}


# ``identify`` is both a submodule and its main function. Importing a submodule binds it as an
# attribute of the package, which would shadow a lazily exported function of the same name, so
# this one is imported eagerly (it is light: numpy and the config) and the function rebound.
from . import identify as _identify_module

identify = _identify_module.identify
Identification = _identify_module.Identification
del _identify_module
from . import validate as _validate_module  # same reason as identify

validate = _validate_module.validate
Validation = _validate_module.Validation
del _validate_module


def __getattr__(name: str):
    if name in _LAZY:
        return getattr(importlib.import_module(f".{_LAZY[name]}", __name__), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
