"""Model configuration: TOML files (or dicts) with units, validated into parameter records.

A config is a nested mapping ``{section: {key: value}}`` plus ``model``. Values are numbers (SI) or
unit strings read by pint (``"139.7 mm"``, ``"60 rpm"``, ``"210 GPa"``). :class:`Config` is frozen:
:meth:`Config.replace` returns a new, re-validated config, so sweeps derive one per point.
"""

from __future__ import annotations

import copy
import functools
import math
import tomllib
from dataclasses import dataclass, field
from pathlib import Path

from .errors import ConfigError, suggest
from .params import Coulomb, DrillString, Pavone, Table, TestRig, Tube, shear_modulus
from .units import to_si

__all__ = ["Config", "load_config", "SCHEMA", "MODELS"]

MODELS = ("drill_string", "test_rig")
CHOICES = {
    "top_drive.mode": ("torque", "speed", "pi"),
    "friction.law": ("pavone", "coulomb", "table"),
    "simulation.initial": ("rest", "equilibrium"),
}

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
#: allowed sections and keys of each model, with the dimension of each value
SCHEMA = {
    "drill_string": {
        "drill_pipe": {**TUBE, "youngs_modulus": "pressure", "poisson_ratio": "dimensionless"},
        "bha": dict(TUBE),
        "lumped": {"stiffness": "stiffness", "bit_inertia": "inertia"},
        "damping": {"bit": "rotational_damping", "mud_damping_factor": "damping_per_length",
                    "string": "rotational_damping", "structural_damping_ratio": "dimensionless",
                    "top": "rotational_damping"},
        "top_drive": {"inertia": "inertia", "mode": "choice", "torque": "torque", "speed": "angular_speed",
                      "kp": "gain_torque_per_speed", "ki": "gain_torque_per_angle"},
        **COMMON,
    },
    "test_rig": {
        "rotor": {"inertia": "inertia", "damping": "rotational_damping"},
        "string": {"stiffness": "stiffness", "damping": "rotational_damping"},
        "motor": {"inertia": "inertia", "damping": "rotational_damping", "resistance": "resistance",
                  "inductance": "inductance", "voltage_constant": "voltage_constant",
                  "torque_constant": "torque_constant", "friction_torque": "torque", "voltage": "voltage"},
        **COMMON,
    },
}
#: documented defaults (SI) of optional settings
DEFAULTS = {
    "simulation.duration": 300.0,
    "simulation.output_step": 0.01,
    "simulation.rtol": 1e-8,
    "simulation.initial": "rest",
    "simulation.steady_tolerance": 1e-6,
    "friction.stick_tolerance": 1e-3,
    "top_drive.mode": "speed",
}
EXAMPLES = Path(__file__).resolve().parent / "examples"


def _parse(key: str, dim: str, value):
    if dim == "choice":
        opts = CHOICES[key]
        if value not in opts:
            raise ConfigError(key, f"must be one of {', '.join(map(repr, opts))}, got {value!r}{suggest(str(value), opts)}")
        return value
    if dim.startswith("list:"):
        if not isinstance(value, (list, tuple)):
            raise ConfigError(key, f"expected a list, got {value!r}")
        return tuple(to_si(v, dim[5:], f"{key}[{i}]") for i, v in enumerate(value))
    out = to_si(value, dim, key)
    if key in POSITIVE and not out > 0:
        raise ConfigError(key, f"must be positive, got {value!r}")
    return out


#: keys whose value must be positive (the others are checked where they are used)
POSITIVE = {"friction.stick_tolerance"}


def _flatten(data) -> dict:
    """{section: {key: v}} → {"section.key": v}; dotted keys at the top level are accepted too."""
    flat = {}
    for sec, body in data.items():
        if sec == "model":
            continue
        if isinstance(body, dict):
            for key, v in body.items():
                flat[f"{sec}.{key}"] = v
        elif "." in sec:
            flat[sec] = body
        else:
            raise ConfigError(sec, f"expected a [{sec}] table of keys, got {body!r}")
    return flat


def _check_key(model: str, key: str):
    schema = SCHEMA[model]
    sec, _, name = key.partition(".")
    if sec not in schema:
        other = [m for m in MODELS if m != model and sec in SCHEMA[m]]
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
    parameter record (:class:`~stickslip.params.DrillString` or :class:`~stickslip.params.TestRig`).
    """

    model: str
    values: dict
    _si: dict = field(repr=False)

    @classmethod
    def from_dict(cls, data) -> "Config":
        if not isinstance(data, dict):
            raise ConfigError("config", f"expected a mapping of sections, got {type(data).__name__}")
        model = data.get("model")
        if model is None:
            raise ConfigError("model", f"missing required value (one of {', '.join(MODELS)})")
        if model not in MODELS:
            raise ConfigError("model", f"must be one of {', '.join(MODELS)}, got {model!r}{suggest(str(model), MODELS)}")
        values = _flatten(data)
        si = {k: _parse(k, _check_key(model, k), v) for k, v in values.items()}
        cfg = cls(model, values, si)
        cfg.params  # validate now: errors surface at load time
        return cfg

    # --- access
    def get(self, key: str, default=None):
        """Value of ``"section.key"`` in SI (a float, a string choice, or a tuple)."""
        if key in self._si:
            return self._si[key]
        if key in DEFAULTS:
            return DEFAULTS[key]
        return default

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
            si[key] = _parse(key, dim, v)
        cfg = Config(self.model, values, si)
        cfg.params
        return cfg

    def to_dict(self) -> dict:
        """Nested ``{section: {key: value}}`` as given, with ``model``."""
        out = {"model": self.model}
        for key, v in self.values.items():
            sec, _, name = key.partition(".")
            out.setdefault(sec, {})[name] = list(v) if isinstance(v, tuple) else v
        return copy.deepcopy(out)

    def to_toml(self) -> str:
        import tomli_w

        return tomli_w.dumps(self.to_dict())

    @functools.cached_property
    def params(self):
        """The derived parameter record (validated)."""
        return _build_drill_string(self) if self.model == "drill_string" else _build_test_rig(self)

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
    return Table(speeds, torques, cfg.get("friction.static_torque") or (torques[0] if torques else 0.0))


def _build_drill_string(cfg: Config) -> DrillString:
    pipe_geo = ("drill_pipe.outer_diameter", "drill_pipe.inner_diameter", "drill_pipe.youngs_modulus",
                "drill_pipe.poisson_ratio")
    bha_geo = tuple(f"bha.{k}" for k in TUBE)
    nu = cfg.get("drill_pipe.poisson_ratio")
    if nu is not None and not -1.0 < nu < 0.5:
        raise ConfigError("drill_pipe.poisson_ratio", f"must lie in (-1, 0.5), got {nu:g}")
    G = None
    if cfg.has("drill_pipe.youngs_modulus") or nu is not None:
        E = cfg.require("drill_pipe.youngs_modulus")
        if E <= 0:
            raise ConfigError("drill_pipe.youngs_modulus", f"must be positive, got {E:g}")
        G = shear_modulus(E, cfg.require("drill_pipe.poisson_ratio"))
    pipe = _tube_partial(cfg, "drill_pipe")
    if _either(cfg, "lumped.stiffness", pipe_geo, "stiffness"):
        k = cfg.get("lumped.stiffness")
    else:
        if pipe is None or G is None:
            missing = next(k for k in ("drill_pipe.length", *pipe_geo) if not cfg.has(k))
            raise ConfigError(missing, "missing required value (or give lumped.stiffness)")
        k = _derived("drill_pipe", pipe.torsional_stiffness(G), "torsional stiffness", "N·m/rad")
    bha = _tube(cfg, "bha") if any(cfg.has(k) for k in bha_geo) else None
    if _either(cfg, "lumped.bit_inertia", bha_geo, "bit inertia"):
        J1 = cfg.get("lumped.bit_inertia")
    else:
        if bha is None:
            raise ConfigError("bha.length", "missing required value (or give lumped.bit_inertia)")
        J1 = _derived("bha", bha.rotary_inertia, "rotary inertia", "kg·m²")
    ratio = math.nan
    if bha is not None and G is not None and pipe is not None and not cfg.has("lumped.stiffness"):
        k_bha = bha.torsional_stiffness(G)
        ratio = k / k_bha if k_bha > 0 and math.isfinite(k_bha) else math.nan
    # damping: each either lumped or from its factor
    if _either(cfg, "damping.bit", ("damping.mud_damping_factor",), "bit damping"):
        C1 = cfg.get("damping.bit")
    elif cfg.has("damping.mud_damping_factor"):
        L = cfg.require("drill_pipe.length", "C1 = Dr·L_DP needs the drill-pipe length")
        if L <= 0:
            raise ConfigError("drill_pipe.length", f"must be positive, got {L:g}")
        C1 = cfg.get("damping.mud_damping_factor") * L
    else:
        C1 = 0.0
    if _either(cfg, "damping.string", ("damping.structural_damping_ratio",), "structural damping"):
        Cs = cfg.get("damping.string")
    else:
        Cs = 2.0 * cfg.get("damping.structural_damping_ratio", 0.0) * math.sqrt(max(k * J1, 0.0))
    mode = cfg.get("top_drive.mode")
    kw = dict(top_mode=mode, bit_damping=C1, string_damping=Cs, top_damping=cfg.get("damping.top", 0.0))
    if mode == "torque":
        kw["surface_torque"] = cfg.require("top_drive.torque", "top_drive.mode = 'torque'")
    else:
        kw["surface_speed"] = cfg.require("top_drive.speed", f"top_drive.mode = '{mode}'")
    if mode == "pi":
        kw["kp"] = cfg.require("top_drive.kp", "top_drive.mode = 'pi'")
        kw["ki"] = cfg.require("top_drive.ki", "top_drive.mode = 'pi'")
    J2 = cfg.get("top_drive.inertia")
    if J2 is None:
        J2 = math.nan if mode == "speed" else cfg.require("top_drive.inertia", f"top_drive.mode = '{mode}'")
    return DrillString(bit_inertia=J1, top_inertia=J2, stiffness=k, friction=cfg.friction,
                       stiffness_ratio=ratio, **kw)


def _derived(section: str, value: float, what: str, unit: str) -> float:
    """A quantity derived from a section's values, refused when out of range (0, inf or NaN)."""
    if not (math.isfinite(value) and value > 0):
        raise ConfigError(section, f"the {what} derived from [{section}] is out of range ({value:g} {unit}): "
                                   "check its values and units")
    return value


def _tube_partial(cfg: Config, sec: str):
    """The drill pipe as a Tube when its geometry is given; None when only a length (or nothing) is."""
    if not any(cfg.has(f"{sec}.{k}") for k in ("outer_diameter", "inner_diameter")):
        length = cfg.get(f"{sec}.length")
        if length is not None and length <= 0:
            raise ConfigError(f"{sec}.length", f"must be positive, got {length:g}")
        return None
    for k in ("length", "outer_diameter", "inner_diameter"):
        cfg.require(f"{sec}.{k}")
    return Tube(cfg.get(f"{sec}.length"), cfg.get(f"{sec}.outer_diameter"), cfg.get(f"{sec}.inner_diameter"),
                cfg.get(f"{sec}.density", math.nan), section=sec)


def _build_test_rig(cfg: Config) -> TestRig:
    r = cfg.require
    return TestRig(
        bit_inertia=r("rotor.inertia"), top_inertia=r("motor.inertia"), stiffness=r("string.stiffness"),
        friction=cfg.friction, resistance=r("motor.resistance"), inductance=r("motor.inductance"),
        voltage_constant=r("motor.voltage_constant"), torque_constant=r("motor.torque_constant"),
        voltage=r("motor.voltage"), friction_torque=cfg.get("motor.friction_torque", 0.0),
        string_damping=cfg.get("string.damping", 0.0), bit_damping=cfg.get("rotor.damping", 0.0),
        top_damping=cfg.get("motor.damping", 0.0),
    )
