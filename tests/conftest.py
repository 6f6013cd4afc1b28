import copy
import math
import tomllib
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
REPO = ROOT
EXAMPLES = ROOT / "examples"
SHARED_DATA = ROOT.parent / "shared" / "data"
RIG = EXAMPLES / "test_rig.toml"
RIG_MAP = EXAMPLES / "rig_channels.toml"
REAL = SHARED_DATA / "175_completo.mat"  # the measured UFRJ rig run (../shared/data)
EXCERPT = ROOT / "tests" / "data" / "rig_175_excerpt_1-3s.csv"
RPM = math.pi / 30.0


def coulomb_cycle(k, J1, Ts, Td, v):
    """Closed form of the undamped Coulomb stick-slip cycle with imposed top speed v.

    Slip: J1 Ω1' = k x − Td, x' = v − Ω1; stick: x grows at v from (2Td − Ts)/k to Ts/k.
    Returns period, peak bit speed, stick time, slip time.
    """
    w = math.sqrt(k / J1)
    y0 = (Ts - Td) / k
    psi = math.atan2(v / w, y0)
    peak = v + math.sqrt((Ts - Td) ** 2 / (k * J1) + v**2)
    stick = 2.0 * (Ts - Td) / (k * v)
    slip = (math.pi + 2.0 * psi) / w
    return {"period": stick + slip, "peak": peak, "stick": stick, "slip": slip}


def lumped_coulomb(k=500.0, J1=400.0, Ts=12e3, Td=8e3, rpm=60.0, rtol=1e-10, duration=200.0, **extra):
    cfg = {
        "model": "drill_string",
        "lumped": {"stiffness": k, "bit_inertia": J1},
        "top_drive": {"mode": "speed", "speed": f"{rpm} rpm"},
        "friction": {"law": "coulomb", "static_torque": Ts, "dynamic_torque": Td},
        "simulation": {"duration": duration, "rtol": rtol, "output_step": 0.01},
    }
    for key, value in extra.items():
        sec, name = key.split("__")
        cfg.setdefault(sec, {})[name] = value
    return cfg


@pytest.fixture
def full_scale_path():
    return EXAMPLES / "full_scale.toml"


@pytest.fixture
def rig_path():
    return EXAMPLES / "test_rig.toml"


# --- the explorer tests (tests/explore): Small sweeps of the shipped full-scale string with their runs stored, shared by the explorer tests.
@pytest.fixture(scope="session")
def sweeps(tmp_path_factory):
    """``{"map": path, "bifurcation": path, "dir": folder}``: a 4 x 3 RPM x WOB map up and down and a
    5-point bifurcation diagram up and down, every point's run stored (:func:`store_runs`)."""
    import stickslip as ss
    from stickslip.explore import store_runs

    d = tmp_path_factory.mktemp("explore")
    m = ss.stick_slip_map("full_scale.toml", x=("top_drive.speed", "40rpm:160rpm:4"), y=("bit.wob", "60kN:140kN:3"),
                          initial="both")
    b = ss.bifurcation("full_scale.toml", "top_drive.speed", "40rpm:160rpm:5", "both")
    out = {"dir": d}
    for name, ds in (("map", m), ("bifurcation", b)):
        out[name] = store_runs(ds, "all").stickslip.save(d / f"{name}.nc")
    return out


class _ExploreResults:
    """Small results of the explorer's other kinds, each made on first use and saved once (netCDF):
    ``run`` (full-scale, 30 s), ``continuation`` (30–34 rpm), ``sensitivity`` (Morris, 4
    trajectories of 3 runs, 100 s each), ``torque_drag`` (the shipped well, every operation),
    ``log`` (the analysis of a synthetic two-stand log drilled by the full-scale 2-DOF string),
    ``rgd`` (the shipped bit–rock config, 20 s) and ``wave`` (the shipped well on the wave solver, 20 s)."""

    def __init__(self, folder):
        self.folder, self.paths = folder, {}

    def __getitem__(self, name):
        if name not in self.paths:
            ds = getattr(self, f"_{name}")()
            self.paths[name] = ds.stickslip.save(self.folder / f"{name}.nc")
        return self.paths[name]

    @staticmethod
    def _run():
        import stickslip as ss

        return ss.simulate(ss.load_config(EXAMPLES / "full_scale.toml").replace({"simulation.duration": 30.0}))

    @staticmethod
    def _continuation():
        import stickslip as ss

        return ss.continuation(ss.load_config(EXAMPLES / "full_scale.toml"), "top_drive.speed", "30 rpm", "34 rpm")

    @staticmethod
    def _sensitivity():
        import stickslip as ss

        cfg = ss.load_config(EXAMPLES / "full_scale.toml").replace({"simulation.duration": 100.0})
        return ss.sensitivity(cfg, {"bit.wob": ("80 kN", "120 kN"), "top_drive.speed": ("60 rpm", "120 rpm")},
                              output="bit_speed_max", method="morris", n=4, seed=1, progress=False)

    @staticmethod
    def _torque_drag():
        import stickslip as ss

        return ss.torque_drag(ss.load_config(EXAMPLES / "aarsnes_shor_well_a.toml"), "all")

    @staticmethod
    def _log():
        from stickslip.fieldlog.analyze import analyze_log
        from stickslip.fieldlog.synthetic import synthetic_log

        log, _ = synthetic_log(EXAMPLES / "full_scale.toml", [(60 * RPM, 100e3), (150 * RPM, 60e3)], drill_time=60.0,
                               settle=20.0, slips_time=30.0, off_bottom_time=20.0)
        return analyze_log(log)

    @staticmethod
    def _rgd():
        import stickslip as ss

        return ss.simulate(ss.load_config(EXAMPLES / "rgd.toml").replace({"simulation.duration": 20.0}))

    @staticmethod
    def _wave():
        import stickslip as ss

        cfg = tomllib.loads((EXAMPLES / "aarsnes_shor_well_a.toml").read_text())
        cfg["dynamics"] = {"method": "characteristics"}
        cfg.setdefault("simulation", {})["duration"] = 20.0
        return ss.simulate(ss.load_config(cfg))


@pytest.fixture(scope="session")
def results(tmp_path_factory):
    """The explorer's small results of the kinds beside maps and bifurcation diagrams: ``results[name]``
    is the path of its netCDF file, made on first use (see :class:`_ExploreResults`)."""
    return _ExploreResults(tmp_path_factory.mktemp("explore_results"))


# --- the field-log tests (tests/fieldlog)
FIELDLOG_WELL = ROOT / "examples" / "aarsnes_shor_well_a.toml"


def well_dict():
    return tomllib.loads(FIELDLOG_WELL.read_text())


@pytest.fixture
def uniform_well():
    """One drill-pipe section, 2000 m, no mud damping, no wall contact: a uniform lossless string."""
    d = copy.deepcopy(well_dict())
    d["section"] = [dict(d["section"][0], length="2000 m")]
    d.pop("contact")
    d["damping"] = {"mud_damping_factor": "0 N*m*s/rad/m"}
    return d


# --- the suite on two workers (`make test`: pytest-xdist, ``-n 2 --dist loadgroup``)
#: files whose tests share a session fixture: one unit of work (the fixture is built once)
XDIST_GROUPS = {"tests/explore/test_explore_page.py": "explore", "tests/explore/test_explore_browser.py": "explore"}


def pytest_collection_modifyitems(config, items):
    """Under ``--dist loadgroup`` each test file is one unit of work (its module fixtures and the
    engines it compiles stay in one worker), the files of a group in :data:`XDIST_GROUPS` one unit."""
    for item in items:
        path = item.nodeid.split("::")[0]
        item.add_marker(pytest.mark.xdist_group(XDIST_GROUPS.get(path, path)))
