"""Model configuration: TOML files (or dicts) with units, validated into parameter records.

A config is a nested mapping ``{section: {key: value}}`` plus ``model``. Values are numbers (SI) or
unit strings read by pint (``"139.7 mm"``, ``"60 rpm"``, ``"210 GPa"``). :class:`Config` is frozen:
:meth:`Config.replace` returns a new, re-validated config, so sweeps derive one per point.
"""

from __future__ import annotations

import copy
import functools
import math
import re
import tomllib
from collections.abc import Sequence

import numpy as np
from dataclasses import dataclass, field
from pathlib import Path

from . import models as _models
from .errors import ConfigError, suggest
from .params import Coulomb, Pavone, Table, Tube, _positive
from .units import to_si

__all__ = ["Config", "load_config", "key_dimension", "key_values", "SCHEMA", "MODELS", "COMMON", "TUBE"]

CHOICES = {
    "friction.law": ("pavone", "coulomb", "table"),
    "simulation.initial": ("rest", "equilibrium"),
}

#: config keys shared by every model: name -> dimension
TUBE = {"length": "length", "outer_diameter": "length", "inner_diameter": "length", "density": "density"}
COMMON = {
    "bit": {"radius": "length", "wob": "force"},
    "friction": {
        "law": "choice", "static_coefficient": "dimensionless", "dynamic_coefficient": "dimensionless",
        "decay": "inverse_angular_speed", "static_torque": "torque", "dynamic_torque": "torque",
        "speeds": "list:angular_speed", "torques": "list:torque", "stick_tolerance": "angular_speed",
    },
    "simulation": {
        "duration": "time", "output_step": "time", "rtol": "dimensionless", "initial": "choice",
        "steady_tolerance": "dimensionless", "max_time": "time",
    },
}
#: documented defaults (SI) of optional settings shared by every model
DEFAULTS = {
    "simulation.duration": 300.0,
    "simulation.output_step": 0.01,
    "simulation.rtol": 1e-8,
    "simulation.initial": "rest",
    "simulation.steady_tolerance": 1e-6,
    "friction.stick_tolerance": 1e-3,
}


class _Schemas(dict):
    """``SCHEMA[model]``: the allowed sections and keys of each registered model."""

    def __missing__(self, model):
        return _models.get(model).schema

    def __contains__(self, model):
        return model in _models.names()

    def __iter__(self):
        return iter(_models.names())


SCHEMA = _Schemas()


class _Names(Sequence):
    """``MODELS``: the names of the registered models (read at each use: models may be registered
    at run time)."""

    def __getitem__(self, i):
        return _models.names()[i]

    def __len__(self):
        return len(_models.names())

    def __repr__(self):
        return repr(_models.names())


MODELS = _Names()


def _model(name):
    return _models.get(name)


def _choices(model, key):
    return _model(model).choices.get(key) or CHOICES[key]


def _default(model, key):
    d = _model(model).defaults
    return d[key] if key in d else DEFAULTS.get(key)


EXAMPLES = Path(__file__).resolve().parent / "examples"


def _parse(key: str, dim: str, value, model=None):
    if dim == "choice":
        opts = _choices(model, key) if model else CHOICES[key]
        if value not in opts:
            raise ConfigError(key, f"must be one of {', '.join(map(repr, opts))}, got {value!r}{suggest(str(value), opts)}")
        return value
    if dim == "boolean":
        if not isinstance(value, bool):
            raise ConfigError(key, f"expected true or false, got {value!r}")
        return value
    if dim == "text":
        if not isinstance(value, str):
            raise ConfigError(key, f"expected a string, got {value!r}")
        return value
    if dim.startswith("list:"):
        if not isinstance(value, (list, tuple)):
            raise ConfigError(key, f"expected a list, got {value!r}")
        return tuple(to_si(v, dim[5:], f"{key}[{i}]") for i, v in enumerate(value))
    if dim.startswith("rows:"):
        return _parse_rows(key, dim[5:].split(","), value)
    if dim in ("survey", "table"):  # a survey's rows, a column map: checked where they are used
        from .well.readers import survey_from_rows

        if dim == "survey":
            s = survey_from_rows(value, key)
            return tuple(zip(s.md, s.inc, s.azi))
        if not isinstance(value, dict):
            raise ConfigError(key, f"expected a table {{key = value, ...}}, got {value!r}")
        return value
    out = to_si(value, dim, key)
    if key in POSITIVE and not out > 0:
        raise ConfigError(key, f"must be positive, got {value!r}")
    return out


#: keys whose value must be positive (the others are checked where they are used)
POSITIVE = {"friction.stick_tolerance"}


def _parse_rows(key, dims, value):
    """A table of rows ``[[a, b], ...]`` (``rows:DIM,DIM`` keys, e.g. a survey), each column in SI."""
    if not isinstance(value, (list, tuple)) or not value:
        raise ConfigError(key, f"expected a non-empty list of [{', '.join(dims)}] rows, got {value!r}")
    rows = []
    for i, row in enumerate(value):
        if not isinstance(row, (list, tuple)) or len(row) != len(dims):
            raise ConfigError(f"{key}[{i}]", f"expected a row of {len(dims)} values ({', '.join(dims)}), got {row!r}")
        rows.append(tuple(to_si(v, d, f"{key}[{i}][{j}]") for j, (v, d) in enumerate(zip(row, dims))))
    return tuple(rows)


_LISTED = re.compile(r"^([A-Za-z_][A-Za-z0-9_]*)\[(\d+)\]$")


def _lists(model) -> tuple:
    return _model(model).lists if model in MODELS else ()


def _flatten(data, model=None) -> dict:
    """{section: {key: v}} → {"section.key": v}; dotted keys at the top level are accepted too.

    A section the model declares a list (``[[section]]``, :attr:`Model.lists`) becomes
    ``"section[i].key"`` for its i-th table (from 0)."""
    flat = {}
    lists = _lists(model) if model else ()
    for sec, body in data.items():
        if sec == "model":
            continue
        if sec in lists:
            if not isinstance(body, list):
                raise ConfigError(sec, f"expected an array of tables [[{sec}]] (one per {sec}), got {body!r}")
            for i, table in enumerate(body):
                if not isinstance(table, dict):
                    raise ConfigError(f"{sec}[{i}]", f"expected a [[{sec}]] table of keys, got {table!r}")
                for key, v in table.items():
                    flat[f"{sec}[{i}].{key}"] = v
        elif isinstance(body, dict):
            for key, v in body.items():
                flat[f"{sec}.{key}"] = v
        elif "." in sec:
            flat[sec] = body
        else:
            raise ConfigError(sec, f"expected a [{sec}] table of keys, got {body!r}")
    return flat


def _section(model: str, sec: str) -> str:
    """The schema section of a key's section part: ``name[i]`` for a list section, else as is."""
    m = _LISTED.match(sec)
    lists = _lists(model)
    if m and m.group(1) in lists:
        return m.group(1)
    if sec in lists:
        raise ConfigError(sec, f"[[{sec}]] is an array of tables: name its entries {sec}[0], {sec}[1], ...")
    return sec


def _check_key(model: str, key: str):
    schema = SCHEMA[model]
    sec, _, name = key.partition(".")
    sec = _section(model, sec)
    if sec not in schema:
        other = [m for m in tuple(MODELS) if m != model and sec in SCHEMA[m]]
        if other:
            raise ConfigError(sec, f"section [{sec}] is not used by model '{model}' (it belongs to '{other[0]}')")
        raise ConfigError(sec, f"unknown section [{sec}]{suggest(sec, schema)}")
    if name not in schema[sec]:
        allkeys = [f"{s}.{k}" for s in schema for k in schema[s]]
        hint = suggest(name, schema[sec]) or suggest(key, allkeys)
        raise ConfigError(key, f"unknown key '{name}' in [{sec}]{hint}")
    return schema[sec][name]


@dataclass(frozen=True, eq=False)
class Config:
    """A validated model configuration.

    Build with :func:`load_config`. ``values`` holds every given value as given (unit strings kept),
    keyed ``"section.key"``; :meth:`get` returns it in SI. :attr:`params` is the derived, frozen
    parameter record the model builds (``Model.build``: e.g.
    :class:`~stickslip.models.drill_string.DrillString`, :class:`~stickslip.models.test_rig.TestRig`),
    :attr:`spec` the model's declaration (:class:`~stickslip.models.base.Model`).
    """

    model: str
    values: dict
    _si: dict = field(repr=False)

    @classmethod
    def from_dict(cls, data) -> "Config":
        if not isinstance(data, dict):
            raise ConfigError("config", f"expected a mapping of sections, got {type(data).__name__}")
        model = data.get("model")
        names = tuple(MODELS)
        if model is None:
            raise ConfigError("model", f"missing required value (one of {', '.join(names)})")
        if model not in names:
            raise ConfigError("model", f"must be one of {', '.join(names)}, got {model!r}{suggest(str(model), names)}")
        values = _flatten(data, model)
        si = {k: _parse(k, _check_key(model, k), v, model) for k, v in values.items()}
        cfg = cls(model, values, si)
        cfg.params  # validate now: errors surface at load time
        return cfg

    # --- access
    def get(self, key: str, default=None):
        """Value of ``"section.key"`` in SI (a float, a string choice, or a tuple)."""
        if key in self._si:
            return self._si[key]
        d = _default(self.model, key)
        return default if d is None else d

    def require(self, key: str, why: str = ""):
        v = self.get(key)
        if v is None:
            raise ConfigError(key, "missing required value" + (f" ({why})" if why else ""))
        return v

    def has(self, key: str) -> bool:
        return key in self._si

    def replace(self, changes: dict) -> "Config":
        """A new config with ``{"section.key": value}`` changed (values SI or unit strings)."""
        values = dict(self.values)
        si = dict(self._si)
        for key, v in changes.items():
            dim = _check_key(self.model, key)
            values[key] = v
            si[key] = _parse(key, dim, v, self.model)
        cfg = Config(self.model, values, si)
        cfg.params
        return cfg

    def with_arrays(self, arrays: dict) -> "Config":
        """A config whose numeric keys ``arrays`` hold SI arrays over points (a batch of points,
        evaluated at once by the sweep engine). Its :attr:`params` is a record of arrays; it is not
        written to TOML (``values`` keep the base's)."""
        si = dict(self._si)
        for key, v in arrays.items():
            dim = _check_key(self.model, key)
            if dim == "choice" or dim.startswith("list:"):
                raise ConfigError(key, "is not a number: it cannot be swept")
            si[key] = np.asarray(v, dtype=float)
        cfg = Config(self.model, dict(self.values), si)
        cfg.params
        return cfg

    def to_dict(self) -> dict:
        """Nested ``{section: {key: value}}`` as given, with ``model``."""
        out = {"model": self.model}
        listed = {}
        for key, v in self.values.items():
            sec, _, name = key.partition(".")
            v = list(v) if isinstance(v, tuple) else v
            m = _LISTED.match(sec)
            if m and m.group(1) in _lists(self.model):
                listed.setdefault(m.group(1), {}).setdefault(int(m.group(2)), {})[name] = v
            else:
                out.setdefault(sec, {})[name] = v
        for sec, tables in listed.items():
            out[sec] = [tables[i] for i in sorted(tables)]
        return copy.deepcopy(out)

    def to_toml(self) -> str:
        import tomli_w

        return tomli_w.dumps(self.to_dict())

    @functools.cached_property
    def params(self):
        """The derived parameter record (validated), built by the model's declaration."""
        return _model(self.model).build(self)

    @property
    def spec(self):
        """The model's declaration (:class:`stickslip.models.base.Model`)."""
        return _model(self.model)

    @functools.cached_property
    def friction(self):
        return _build_friction(self)


def load_config(source) -> Config:
    """Read a config from a TOML file path, a dict, or a :class:`Config` (returned as is)."""
    if isinstance(source, Config):
        return source
    if isinstance(source, dict):
        return Config.from_dict(source)
    path = Path(source)
    if not path.exists() and (EXAMPLES / path.name).exists() and not path.parent.parts:
        path = EXAMPLES / path.name
    try:
        text = path.read_text()
    except FileNotFoundError:
        raise ConfigError("config", f"file not found: {path}") from None
    except OSError as exc:
        raise ConfigError("config", f"cannot read {path}: {exc.strerror}") from None
    except UnicodeDecodeError as exc:
        raise ConfigError(str(path), f"not a text (UTF-8) file: byte {exc.start} cannot be decoded") from None
    try:
        data = tomllib.loads(text)
    except ValueError as exc:  # TOMLDecodeError, and integers too long to convert
        raise ConfigError(str(path), f"not valid TOML: {exc}") from None
    return Config.from_dict(data)


# ---------------------------------------------------------------- builders
def _tube(cfg: Config, sec: str) -> Tube:
    vals = [cfg.require(f"{sec}.{k}") for k in TUBE]
    return Tube(*vals, section=sec)


def _either(cfg: Config, lumped: str, geometry: tuple, what: str):
    """Raise if a lumped value and its geometry are both given; say which one is in use."""
    given = [k for k in geometry if cfg.has(k)]
    if cfg.has(lumped) and given:
        raise ConfigError(lumped, f"given together with {given[0]}: give the {what} either lumped or by its geometry, not both")
    return cfg.has(lumped)


def _build_friction(cfg: Config):
    law = cfg.require("friction.law", "pavone, coulomb or table")
    if law == "pavone":
        return Pavone(
            wob=cfg.require("bit.wob", "the Pavone law needs the weight on bit"),
            radius=cfg.require("bit.radius", "the Pavone law needs the bit radius"),
            static_coefficient=cfg.require("friction.static_coefficient"),
            dynamic_coefficient=cfg.require("friction.dynamic_coefficient"),
            decay=cfg.require("friction.decay"),
        )
    if law == "coulomb":
        return Coulomb(cfg.require("friction.static_torque"), cfg.require("friction.dynamic_torque"))
    speeds = cfg.require("friction.speeds")
    torques = cfg.require("friction.torques")
    static = cfg.get("friction.static_torque")
    if static is None or (np.ndim(static) == 0 and static == 0):
        static = torques[0] if torques else 0.0
    return Table(speeds, torques, static)


def _derived(section: str, value, what: str, unit: str):
    """A quantity derived from a section's values, refused when out of range (0, inf or NaN)."""
    from .params import check, first_bad

    v = np.asarray(value, dtype=float)
    with np.errstate(invalid="ignore"):
        ok = np.isfinite(v) & (v > 0)
    check(section, ok, lambda: f"the {what} derived from [{section}] is out of range ({first_bad(v, ok):g} {unit}): "
                               "check its values and units")
    return value


def _tube_partial(cfg: Config, sec: str):
    """The drill pipe as a Tube when its geometry is given; None when only a length (or nothing) is."""
    if not any(cfg.has(f"{sec}.{k}") for k in ("outer_diameter", "inner_diameter")):
        length = cfg.get(f"{sec}.length")
        if length is not None:
            _positive(f"{sec}.length", length)
        return None
    for k in ("length", "outer_diameter", "inner_diameter"):
        cfg.require(f"{sec}.{k}")
    return Tube(cfg.get(f"{sec}.length"), cfg.get(f"{sec}.outer_diameter"), cfg.get(f"{sec}.inner_diameter"),
                cfg.get(f"{sec}.density", math.nan), section=sec)


def key_dimension(config, key: str) -> str:
    """Dimension name of a numeric config key (a key of :data:`stickslip.units.DIMENSIONS`).

    Raises :class:`~stickslip.errors.ConfigError` for an unknown key (with the nearest suggestion)
    or a non-numeric one (a choice such as ``friction.law``, or a list such as ``friction.speeds``).
    """
    cfg = load_config(config)
    if not isinstance(key, str) or "." not in key:
        raise ConfigError(str(key), "expected a config key 'section.key', e.g. 'top_drive.speed' or 'bit.wob'")
    dim = _check_key(cfg.model, key)
    if dim == "choice" or dim.startswith("list:"):
        kind = "a choice" if dim == "choice" else "a list"
        raise ConfigError(key, f"is {kind}, not a number: a sweep needs a numeric key "
                               "(e.g. top_drive.speed, top_drive.torque, bit.wob, friction.decay)")
    return dim


def key_values(config, key: str, values, field: str | None = None, *, limit=None):
    """``(values, dimension)``: the SI values of an axis over a numeric config key (a spec string or a
    sequence; :func:`stickslip.units.axis_values`), and the key's dimension (:func:`key_dimension`)."""
    from .units import axis_values

    dim = key_dimension(config, key)
    return axis_values(values, dim, field or key, limit=limit), dim
