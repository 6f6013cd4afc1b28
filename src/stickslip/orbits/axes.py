"""A basin grid's axis: one of the model's states and its values (SI), shared by the engine's
basins (:mod:`.basins`) and the delay models' (:mod:`.basins_delay`)."""

from __future__ import annotations

import numpy as np

from ..errors import ConfigError

__all__ = ["state_axis", "UNIT_DIMENSIONS"]

UNIT_DIMENSIONS = {"rad": "angle", "rad/s": "angular_speed", "A": "current", "m": "length", "m/s": "speed"}


def state_axis(cfg, states, spec, field):
    """``(index, state, values)`` of the axis ``spec = (state name, values)`` (unit strings parsed)."""
    if not (isinstance(spec, (tuple, list)) and len(spec) == 2):
        raise ConfigError(field, "expected (state name, values)")
    name, values = spec
    names = [s.name for s in states]
    if name not in names:
        raise ConfigError(field, f"unknown state {name!r}; one of {', '.join(n for n in names)}")
    var = states[names.index(name)]
    dim = UNIT_DIMENSIONS.get(var.units, "dimensionless")
    from ..sweep.limits import check_size
    from ..units import parse_spec, to_si

    if isinstance(values, str):
        v = parse_spec(values, dim, field, limit=check_size)
    else:
        v = np.array([to_si(x, dim, field) for x in np.ravel(values).tolist()], dtype=float)
    if v.size < 1 or not np.all(np.isfinite(v)):
        raise ConfigError(field, "values must be finite, at least one")
    return names.index(name), var, v
