"""Fuzz the TOML config loader: random configs never give a traceback — either a valid config or
the library's user-error exception (issue 13, item 7)."""

from __future__ import annotations

import tomli_w
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from stickslip.config import CHOICES, MODELS, SCHEMA, Config, load_config
from stickslip.errors import StickSlipError

FUZZ = settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow],
                derandomize=True, database=None)

UNITS = ["", " m", " mm", " kg", " N", " kN", " N*m", " kN*m", " rpm", " rad/s", " s", " GPa", " kg/m^3",
         " N*m/rad", " kg*m^2", " N*m*s/rad", " V", " ohm", " H", " A", " s/rad", " N*s/rad", " blorp", " %"]
numbers = st.one_of(st.floats(allow_nan=True, allow_infinity=True), st.integers(-10**30, 10**30),
                    st.sampled_from([0, -1, 1e-300, 1e308, -0.0, 0.3, 0.5, 1.0]))
quantities = st.builds(lambda x, u: f"{x}{u}", numbers, st.sampled_from(UNITS))
scalars = st.one_of(numbers, quantities, st.text(max_size=12), st.booleans(),
                    st.sampled_from([c for opts in CHOICES.values() for c in opts]))
values = st.one_of(scalars, st.lists(scalars, max_size=5), st.dictionaries(st.text(max_size=5), scalars, max_size=2))

ALL_KEYS = sorted({(sec, key) for m in MODELS for sec, keys in SCHEMA[m].items() for key in keys})


def _examples():
    import tomllib

    from conftest import EXAMPLES, lumped_coulomb

    out = [tomllib.loads((EXAMPLES / f).read_text()) for f in ("full_scale.toml", "test_rig.toml",
                                                                 "rig_fitted_table.toml")]
    return out + [lumped_coulomb()]


EXAMPLE_CONFIGS = _examples()
extreme = st.one_of(st.floats(), st.sampled_from([1e308, -1e308, 1e-308, 5e-324, 1e154, 1e77, 0.0, -1.0]),
                    st.floats(1e-12, 1e12), st.integers(-10**400, 10**400))
new_value = st.one_of(extreme, extreme, quantities, values)


@st.composite
def configs(draw):
    """A shipped example (so that validation goes deep), damaged at random: values replaced by
    random or extreme ones, keys deleted or added, sections replaced, the model changed."""
    import copy

    data = copy.deepcopy(draw(st.sampled_from(EXAMPLE_CONFIGS)))
    for _ in range(draw(st.integers(1, 3))):
        action = draw(st.integers(0, 9))
        sections = [k for k, v in data.items() if isinstance(v, dict) and v]
        if action <= 5 and sections:  # replace a value
            sec = draw(st.sampled_from(sorted(sections)))
            key = draw(st.sampled_from(sorted(data[sec])))
            data[sec][key] = draw(new_value)
        elif action == 6 and sections:  # delete a key
            sec = draw(st.sampled_from(sorted(sections)))
            del data[sec][draw(st.sampled_from(sorted(data[sec])))]
        elif action == 7:  # add a key of any model
            sec, key = draw(st.sampled_from(ALL_KEYS))
            if isinstance(data.get(sec, {}), dict):
                data.setdefault(sec, {})[key] = draw(new_value)
        elif action == 8:
            data[draw(st.one_of(st.sampled_from(["model", "bit", "friction"]), st.text(max_size=6)))] = draw(values)
        else:
            data["model"] = draw(st.one_of(st.sampled_from(MODELS), scalars))
    return data


def _load(obj):
    try:
        cfg = load_config(obj)
    except StickSlipError as exc:
        assert str(exc) and "\n" not in str(exc)
        return None
    assert isinstance(cfg, Config)
    cfg.params  # noqa: B018 - valid: the parameter record is built
    return cfg


@FUZZ
@given(configs())
def test_random_config_dicts(data):
    _load(data)


@FUZZ
@given(configs())
def test_random_config_files(tmp_path_factory, data):
    path = tmp_path_factory.mktemp("fuzz") / "c.toml"
    try:
        text = tomli_w.dumps(data)
    except (TypeError, ValueError):
        return  # not representable in TOML (e.g. NaN keys) - nothing to load
    path.write_text(text)
    _load(path)


@FUZZ
@given(st.text(max_size=300))
def test_random_text_files(tmp_path_factory, text):
    path = tmp_path_factory.mktemp("fuzz") / "t.toml"
    path.write_text(text)
    _load(path)


@FUZZ
@given(st.binary(max_size=200))
def test_random_byte_files(tmp_path_factory, data):
    path = tmp_path_factory.mktemp("fuzz") / "b.toml"
    path.write_bytes(data)
    _load(path)


@FUZZ
@given(st.dictionaries(st.sampled_from([f"{s}.{k}" for s, k in ALL_KEYS] + ["bit.nope", "x", "lumped."]),
                       values, max_size=4))
def test_random_replacements(changes):
    from conftest import EXAMPLES

    base = load_config(EXAMPLES / "full_scale.toml")
    try:
        base.replace(changes).params  # noqa: B018
    except StickSlipError as exc:
        assert "\n" not in str(exc)
