"""Bad multi-section input: one line naming the field, exit status 2; [[section]] configs round-trip;
``stickslip modes``; the depth–time figure."""

import copy

import numpy as np
import pytest

import stickslip as ss
from stickslip.cli import main

BASE = {
    "model": "multi_section",
    "section": [{"length": "2000 m", "outer_diameter": "139.7 mm", "inner_diameter": "118.6 mm",
                 "shear_modulus": "80 GPa", "density": "7850 kg/m^3"},
                {"length": "200 m", "outer_diameter": "209.5 mm", "inner_diameter": "71.4 mm",
                 "youngs_modulus": "210 GPa", "poisson_ratio": 0.3, "density": "7850 kg/m^3"}],
    "top_drive": {"mode": "speed", "speed": "60 rpm"},
    "bit": {"radius": "0.155 m", "wob": "100 kN"},
    "friction": {"law": "pavone", "static_coefficient": 0.8, "dynamic_coefficient": 0.5, "decay": 0.9},
    "contact": {"static_friction_coefficient": 0.3, "survey": [["0 m", "0 deg"], ["2200 m", "60 deg"]]},
}


def _with(path, value):
    cfg = copy.deepcopy(BASE)
    node = cfg
    for part in path[:-1]:
        node = node[part]
    node[path[-1]] = value
    return cfg


BAD = [
    (("section", 1, "inner_diameter"), "220 mm", "section[1].inner_diameter: must be smaller than outer_diameter"),
    (("section", 0, "length"), "0 m", "section[0].length: must be positive"),
    (("discretization",), {"element_length": "3000 m"}, "discretization.element_length: an element (3000 m) longer than the string (2200 m)"),
    (("discretization",), {"elements": 1}, "discretization.elements: must be at least the number of sections (2)"),
    (("contact", "survey"), [["0 m", "0 deg"], ["1500 m", "10 deg"], ["1500 m", "20 deg"]],
     "contact.survey[2]: measured depths must increase, got 1500 m after 1500 m"),
    (("contact", "survey"), [["0 m", "0 deg"], ["1500 m", "190 deg"]], "contact.survey[1]: inclination 190° outside 0–180°"),
    (("contact", "survey"), [["0 m", "0 deg"], ["1500 m", "-5 deg"]], "contact.survey[1]: inclination -5° outside 0–180°"),
    (("section", 0, "colour"), "red", "section[0].colour: unknown key 'colour' in [section]"),
    (("section", 0, "outer_diameter"), "139.7 kg", "section[0].outer_diameter: '139.7 kg' has units of kg"),
    (("section", 1), "pipe", "section[1]: expected a [[section]] table of keys"),
]


@pytest.mark.parametrize("path,value,message", BAD, ids=[b[2].split(":")[0] for b in BAD])
def test_bad_input_is_one_line_naming_the_field(path, value, message, tmp_path, capsys):
    import tomli_w

    cfg = _with(path, value)
    with pytest.raises(ss.ConfigError) as exc:
        ss.load_config(cfg)
    assert str(exc.value).startswith(message), str(exc.value)
    f = tmp_path / "bad.toml"
    f.write_text(tomli_w.dumps(cfg))
    assert main(["modes", str(f)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith(f"stickslip: error: {message}"), err


def test_section_must_be_an_array_of_tables():
    cfg = copy.deepcopy(BASE)
    cfg["section"] = BASE["section"][0]
    with pytest.raises(ss.ConfigError, match=r"^section: expected an array of tables \[\[section\]\]"):
        ss.load_config(cfg)


def test_material_given_twice_or_not_at_all():
    with pytest.raises(ss.ConfigError, match=r"^section\[1\].youngs_modulus: given together with shear_modulus"):
        ss.load_config(_with(("section", 1, "shear_modulus"), "80 GPa"))
    cfg = copy.deepcopy(BASE)
    del cfg["section"][0]["shear_modulus"]
    with pytest.raises(ss.ConfigError, match=r"^section\[0\].shear_modulus: missing required value"):
        ss.load_config(cfg)


def test_sections_round_trip_through_toml_and_replace():
    cfg = ss.load_config(BASE)
    again = ss.load_config(__import__("tomllib").loads(cfg.to_toml()))
    assert again.to_dict() == cfg.to_dict()
    assert again.params.elements == cfg.params.elements == 80 + 8
    other = cfg.replace({"section[1].length": "300 m"})
    assert other.params.elements == 80 + 12
    assert np.isclose(other.params.depth[-1], 2300.0)
    # elements = N are shared out so that the longest element is as short as possible
    p = ss.load_config(_with(("discretization",), {"elements": 11})).params
    assert p.elements == 11 and np.ptp(np.diff(p.depth)) < 200.0 + 1e-9


def test_modes_cli_prints_the_frequencies(capsys):
    assert main(["modes", "examples/aarsnes_shor_well_a.toml", "-n", "2"]) == 0
    out = capsys.readouterr().out
    f = ss.natural_frequencies("examples/aarsnes_shor_well_a.toml", n=2)
    assert f"{f[0]:14.6g}" in out and f"{f[1]:14.6g}" in out


def test_two_dof_closed_forms():
    cfg = ss.load_config("examples/full_scale.toml")
    p = cfg.params
    assert ss.natural_frequencies(cfg)[0] == pytest.approx(np.sqrt(p.stiffness / p.bit_inertia) / (2 * np.pi), rel=1e-14)
    free = ss.natural_frequencies(cfg, top="free")
    assert free[0] == pytest.approx(np.sqrt(p.stiffness * (1 / p.bit_inertia + 1 / p.top_inertia)) / (2 * np.pi))
    with pytest.raises(ss.ConfigError, match="^top: must be one of"):
        ss.natural_frequencies(cfg, top="clamped")


def test_run_with_depth_saves_loads_and_plots(tmp_path):
    from stickslip.io import load_dataset

    cfg = copy.deepcopy(BASE)
    cfg["discretization"] = {"elements": 3}
    cfg["simulation"] = {"duration": "5 s", "output_step": "0.01 s"}
    ds = ss.simulate(cfg)
    assert ds.string_speed.dims == ("time", "depth") and ds.depth.values[-1] == pytest.approx(2200.0)
    assert np.allclose(ds.string_speed.isel(depth=-1), ds.bit_speed) and np.allclose(ds.string_speed.isel(depth=0), ds.top_speed)
    ds.stickslip.save(tmp_path / "run.nc")
    back = load_dataset(tmp_path / "run.nc")
    assert back.string_torque.dims == ("time", "depth")
    paths = ds.stickslip.plot(tmp_path / "run")
    assert (tmp_path / "run_depth.png") in [type(tmp_path)(p) for p in paths]
    assert (tmp_path / "run_depth.png").stat().st_size > 10_000


def test_sweeps_run_on_the_multi_section_model_unchanged():
    cfg = copy.deepcopy(BASE)
    del cfg["contact"]  # (wall contact at the bit node can stall the bit's events: docs/multi_section.md)
    cfg["discretization"] = {"elements": 3}
    cfg["simulation"] = {"duration": "60 s"}
    m = ss.stick_slip_map(cfg, x=("top_drive.speed", "30rpm:150rpm:3"), y=("bit.wob", "50kN:150kN:2"))
    assert m.regime.shape == (2, 3) or m.regime.shape == (3, 2)
    assert not any(str(s).startswith("failed") for s in np.ravel(m.status.values))
    b = ss.bifurcation(cfg, "top_drive.speed", "30rpm:150rpm:4", initial="both")
    assert not any(str(s).startswith("failed") for s in np.ravel(b.status.values))
    # a swept length that changes the element count is refused; one that keeps it (elements = N) runs
    ss.stick_slip_map(cfg, x=("section[0].length", "1000m:2000m:2"), y=("bit.wob", "50kN:150kN:2"))
    cfg["discretization"] = {"element_length": "1000 m"}
    bad = ss.stick_slip_map(cfg, x=("section[0].length", "1000m:3000m:2"), y=("bit.wob", "50kN:150kN:2"))
    assert all("section[0].length: cannot be swept" in str(s) for s in np.ravel(bad.status.values))
