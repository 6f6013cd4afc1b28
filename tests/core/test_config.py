"""Parameters from files and geometry; validation errors are one clear line naming the field."""

import math

import pytest

import stickslip as ss
from stickslip.cli import main
from stickslip.models.drill_string import DrillString
from stickslip.params import Pavone, Tube


def test_table1_geometry(full_scale_path):
    p = ss.load_config(full_scale_path).params
    assert p.stiffness == pytest.approx(522.05, abs=0.01)
    assert p.bit_inertia == pytest.approx(585.82, abs=0.01)
    # Cs = 2 ξ √(k J1) with ξ = 0.01; C1 = Dr L_DP
    assert p.string_damping == pytest.approx(2 * 0.01 * math.sqrt(p.stiffness * p.bit_inertia), rel=1e-12)
    assert p.bit_damping == pytest.approx(0.018 * 2780, rel=1e-12)
    # K_DP / K_BHA from the same formulas
    G = 210e9 / 2.6
    k_bha = G * math.pi / 32 * (0.2095**4 - 0.0714**4) / 400
    assert p.stiffness_ratio == pytest.approx(p.stiffness / k_bha, rel=1e-12)


def test_from_geometry_equals_config(full_scale_path):
    cfg = ss.load_config(full_scale_path)
    pipe = Tube(2780.0, 0.1397, 0.1186, 7850.0, section="drill_pipe")
    bha = Tube(400.0, 0.2095, 0.0714, 7850.0, section="bha")
    p = DrillString.from_geometry(pipe, bha, youngs_modulus=210e9, poisson_ratio=0.3, mud_damping_factor=0.018,
                                  structural_damping_ratio=0.01, top_inertia=2122.0, top_damping=425.0,
                                  top_mode="speed", surface_speed=2 * math.pi, friction=cfg.params.friction)
    assert p.stiffness == pytest.approx(cfg.params.stiffness, rel=1e-12)
    assert p.bit_inertia == pytest.approx(cfg.params.bit_inertia, rel=1e-12)
    assert p.string_damping == pytest.approx(cfg.params.string_damping, rel=1e-12)


def test_units_are_converted_to_si(full_scale_path):
    cfg = ss.load_config(full_scale_path)
    assert cfg.get("top_drive.speed") == pytest.approx(2 * math.pi)
    assert cfg.get("drill_pipe.outer_diameter") == pytest.approx(0.1397)
    assert cfg.get("drill_pipe.youngs_modulus") == pytest.approx(210e9)
    assert cfg.replace({"bit.wob": "55 kN"}).get("bit.wob") == pytest.approx(55e3)
    assert cfg.replace({"bit.wob": 55e3}).params.friction.wob == 55e3


def test_replace_returns_new_config(full_scale_path):
    cfg = ss.load_config(full_scale_path)
    new = cfg.replace({"bit.wob": "55 kN", "top_drive.speed": "90 rpm"})
    assert cfg.get("bit.wob") == pytest.approx(100e3)
    assert new.get("bit.wob") == pytest.approx(55e3)
    with pytest.raises(Exception):
        cfg.model = "test_rig"


def test_toml_round_trip(full_scale_path, tmp_path):
    cfg = ss.load_config(full_scale_path).replace({"bit.wob": "77 kN"})
    path = tmp_path / "c.toml"
    path.write_text(cfg.to_toml())
    again = ss.load_config(path)
    assert again.params == cfg.params


def test_lumped_override(full_scale_path):
    d = ss.load_config(full_scale_path).to_dict()
    for key in ("outer_diameter", "inner_diameter", "youngs_modulus", "poisson_ratio"):
        d["drill_pipe"].pop(key)
    d["lumped"] = {"stiffness": "600 N*m/rad"}
    p = ss.load_config(d).params
    assert p.stiffness == 600.0
    assert math.isnan(p.stiffness_ratio)
    assert p.bit_damping == pytest.approx(0.018 * 2780)


def _bad(full_scale_path, section, key, value):
    d = ss.load_config(full_scale_path).to_dict()
    if value is None:
        d[section].pop(key)
    else:
        d.setdefault(section, {})[key] = value
    with pytest.raises(ss.ConfigError) as err:
        ss.load_config(d)
    msg = str(err.value)
    assert "\n" not in msg
    return msg


@pytest.mark.parametrize(
    "section,key,value,expect",
    [
        ("drill_pipe", "inner_diameter", "150 mm", "drill_pipe.inner_diameter: must be smaller than outer_diameter"),
        ("drill_pipe", "length", "-5 m", "drill_pipe.length: must be positive"),
        ("bha", "length", 0, "bha.length: must be positive"),
        ("drill_pipe", "poisson_ratio", 0.6, "drill_pipe.poisson_ratio: must lie in (-1, 0.5)"),
        ("drill_pipe", "outer_diameter", "139.7 kg", "drill_pipe.outer_diameter: '139.7 kg' has units of kg"),
        ("drill_pipe", "outer_diamter", "139.7 mm", "did you mean 'outer_diameter'?"),
        ("bit", "wob", None, "bit.wob: missing required value"),
        ("friction", "static_coefficient", 0.3, "friction.static_coefficient: must not be below dynamic_coefficient"),
        ("lumped", "stiffness", 500.0, "lumped.stiffness: given together with drill_pipe.outer_diameter"),
        ("top_drive", "mode", "sped", "top_drive.mode: must be one of"),
        ("frction", "law", "pavone", "unknown section [frction] (did you mean 'friction'?)"),
    ],
)
def test_bad_input_is_one_clear_line(full_scale_path, section, key, value, expect):
    assert expect in _bad(full_scale_path, section, key, value)


def test_static_torque_below_dynamic_is_an_error():
    with pytest.raises(ss.ConfigError, match="friction.static_torque: must not be below dynamic_torque"):
        ss.load_config({"model": "drill_string", "lumped": {"stiffness": 1.0, "bit_inertia": 1.0},
                        "top_drive": {"speed": 1.0},
                        "friction": {"law": "coulomb", "static_torque": 1.0, "dynamic_torque": 2.0}})


def test_unknown_model_and_missing_model():
    with pytest.raises(ss.ConfigError, match="model: must be one of"):
        ss.load_config({"model": "drillstring"})
    with pytest.raises(ss.ConfigError, match="model: missing required value"):
        ss.load_config({})


def test_section_of_other_model_is_named(rig_path):
    d = ss.load_config(rig_path).to_dict()
    d["top_drive"] = {"speed": "60 rpm"}
    with pytest.raises(ss.ConfigError, match="not used by model 'test_rig'"):
        ss.load_config(d)


def test_pavone_law_values():
    f = Pavone(wob=100e3, radius=0.155, static_coefficient=0.8, dynamic_coefficient=0.5, decay=0.9)
    assert f.static_torque == pytest.approx(12400.0)
    assert float(f.torque(0.0)) == pytest.approx(12400.0)
    assert float(f.torque(1e6)) == pytest.approx(100e3 * 0.155 * 0.5)
    assert float(f.torque(2.0)) == pytest.approx(15500 * (0.5 + 0.3 * math.exp(-1.8)))


def test_cli_bad_input_exit_2_no_traceback(full_scale_path, capsys):
    rc = main(["simulate", str(full_scale_path), "--set", "drill_pipe.inner_diameter=200 mm"])
    err = capsys.readouterr().err
    assert rc == 2
    assert err.count("\n") == 1 and "Traceback" not in err
    assert "drill_pipe.inner_diameter" in err


def test_cli_missing_file(capsys):
    assert main(["simulate", "no/such/file.toml"]) == 2
    assert "file not found" in capsys.readouterr().err
