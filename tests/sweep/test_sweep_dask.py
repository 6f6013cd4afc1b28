"""Scale-out: blocks as tasks on a real dask.distributed LocalCluster equal the local result."""

from __future__ import annotations

from pathlib import Path

import pytest
import xarray as xr

from stickslip.cli import main
from stickslip.io import load_dataset
from stickslip.sweep.bifurcation import bifurcation
from stickslip.sweep.maps import stick_slip_map

distributed = pytest.importorskip("distributed")

FULL = str(Path(__file__).resolve().parents[2] / "examples" / "full_scale.toml")


@pytest.fixture(scope="module")
def cluster():
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None,
                                  silence_logs=40) as c:
        yield c


@pytest.fixture
def client(cluster):
    with distributed.Client(cluster) as cl:
        yield cl


def test_continuation_on_cluster_equals_local(client):
    # 2 chains x 25 steps in blocks of 2 x 3: chained tasks whose dependency is the previous block
    kw = {"initial": "both", "block_size": 6}
    local = bifurcation(FULL, "top_drive.speed", "20rpm:200rpm:25", **kw)
    with distributed.get_task_stream(client) as ts:
        remote = bifurcation(FULL, "top_drive.speed", "20rpm:200rpm:25", scheduler=client, **kw)
    xr.testing.assert_identical(remote, local)
    keys = [t["key"] for t in ts.data]
    assert sum("stickslip-block" in str(k) for k in keys) == 9  # ceil(25 / 3) blocks, all on the workers


def test_map_on_cluster_equals_local(cluster):
    with pytest.raises(ValueError):
        distributed.default_client()  # no client around: the sweep makes its own
    kw = {"x": ("top_drive.speed", "30rpm:180rpm:11"), "y": ("bit.wob", "60kN:160kN:6"), "block_size": 10}
    local = stick_slip_map(FULL, **kw)
    remote = stick_slip_map(FULL, **kw, scheduler=cluster)  # a cluster object works too
    xr.testing.assert_identical(remote, local)
    local_up = stick_slip_map(FULL, **kw, initial="up")
    remote_up = stick_slip_map(FULL, **kw, initial="up", scheduler=cluster.scheduler_address)
    xr.testing.assert_identical(remote_up, local_up)


def test_cli_scheduler_address(cluster, tmp_path):
    out = tmp_path / "b.nc"
    argv = ["bifurcation", FULL, "--vary", "bit.wob", "--values", "40kN:200kN:9", "--initial", "both",
            "--block-size", "4", "-o", str(out)]
    assert main(argv + ["--scheduler", cluster.scheduler_address]) == 0
    local = bifurcation(FULL, "bit.wob", "40kN:200kN:9", initial="both", block_size=4)
    xr.testing.assert_identical(load_dataset(out), local)


def test_interrupted_cluster_sweep_resumes_equal(cluster, tmp_path, monkeypatch):
    from stickslip.sweep import store

    kw = {"initial": "both", "block_size": 6}
    local = bifurcation(FULL, "top_drive.speed", "20rpm:200rpm:31", **kw)
    real, saved = store.Checkpoint.save, []

    def flaky(self, bid, result):
        if len(saved) == 3:
            raise KeyboardInterrupt
        saved.append(bid)
        real(self, bid, result)

    monkeypatch.setattr(store.Checkpoint, "save", flaky)
    out = tmp_path / "b.nc"
    with pytest.raises(KeyboardInterrupt):
        bifurcation(FULL, "top_drive.speed", "20rpm:200rpm:31", output=out, scheduler=cluster, **kw)
    monkeypatch.setattr(store.Checkpoint, "save", real)
    res = bifurcation(FULL, "top_drive.speed", "20rpm:200rpm:31", output=out, scheduler=cluster.scheduler_address,
                      resume=True, **kw)
    xr.testing.assert_identical(res, local)
