"""examples/batch_on_dask.py on a LocalCluster of 2 worker processes: the gathered results equal
one local check_motion_batch call (itself checked against single calls in
test_feasibility_batch.py) and, on a few demands, a fresh MotionChecker's check; the command line
runs against the same cluster through --scheduler."""
import importlib
import os
import pathlib
import re
import subprocess
import sys

import numpy as np
import pytest

import dynbal

distributed = pytest.importorskip("distributed", reason="Dask is not installed (pip install 'dask[distributed]')")

EXAMPLE = pathlib.Path(__file__).resolve().parents[2] / "examples" / "batch_on_dask.py"


@pytest.fixture(scope="module")
def example():
    # Dask pickles functions by reference unless they come from __main__: the workers import the
    # example as a module, found through PYTHONPATH (their processes inherit the environment).
    saved_path, saved_env = list(sys.path), os.environ.get("PYTHONPATH")
    sys.path.insert(0, str(EXAMPLE.parent))
    os.environ["PYTHONPATH"] = os.pathsep.join(filter(None, [str(EXAMPLE.parent), saved_env]))
    yield importlib.import_module("batch_on_dask")
    sys.path[:] = saved_path
    if saved_env is None:
        del os.environ["PYTHONPATH"]
    else:
        os.environ["PYTHONPATH"] = saved_env
    sys.modules.pop("batch_on_dask", None)


@pytest.fixture(scope="module")
def client(example):  # after `example`: the workers start with its PYTHONPATH
    cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None)
    with cluster, distributed.Client(cluster) as c:
        yield c


def test_cluster_results_equal_the_local_batch(example, client):
    r = example.run(client, n=1500, chunk=400, probes=2, seed=3, timeout=60)  # 4 tasks, the last one short
    assert r["tasks"] == 4 and r["slots"] == 2 and r["equal"]
    g, local = r["gathered"], r["local"]
    assert g["margin"].shape == (1500,) and g["wrenches"].shape == (1500, local.wrenches.shape[1])
    np.testing.assert_array_equal(g["feasible"], local.feasible)
    np.testing.assert_array_equal(g["margin"], local.margin)
    np.testing.assert_array_equal(g["wrenches"], local.wrenches)
    assert g["status"].tolist() == list(local.status)
    assert 0.2 < np.mean(g["feasible"]) < 0.95  # both verdicts are exercised
    stance = example.build_stance(example.STANCE)
    for i in (0, 399, 400, 1499):  # chunk boundaries
        single = dynbal.MotionChecker(stance).check(mass=example.MASS, com=r["coms"][i], com_acc=r["com_accs"][i],
                               angmom_rate=r["angmom_rates"][i])
        assert g["margin"][i] == single.margin and g["feasible"][i] == single.feasible
        np.testing.assert_array_equal(g["wrenches"][i], single.wrenches)
    assert r["overhead_s"] > 0 and r["check_s"] > 0 and r["wall_s"] > 0


def test_bad_sizes_raise(example, client):
    with pytest.raises(ValueError, match="chunk=0"):
        example.run(client, n=10, chunk=0)


def test_command_line_on_a_scheduler(example, client):
    address = client.scheduler.address
    result = subprocess.run([sys.executable, str(EXAMPLE), "--scheduler", address, "--n", "600", "--chunk", "200",
                             "--probes", "1"], capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, result.stderr
    assert "600 demands in 3 tasks of 200 on 2 worker threads" in result.stdout
    assert "cluster results equal to the local batch: True" in result.stdout
    assert re.search(r"overhead [0-9.]+ ms", result.stdout)
