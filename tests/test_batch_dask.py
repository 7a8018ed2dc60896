"""The same batch on a real dask.distributed LocalCluster (loopback) and on the local
process pool gives identical Parquet contents."""

from __future__ import annotations

import time
from pathlib import Path

import pytest

from roadvib.batch import load_config, run_batch
from roadvib.cli import main

distributed = pytest.importorskip("distributed")

from _helpers import make_survey, read_dataset  # noqa: E402


@pytest.fixture(scope="module")
def cluster():  # type: ignore[no-untyped-def]
    with distributed.LocalCluster(
        n_workers=1, threads_per_worker=2, processes=False, host="127.0.0.1",
        dashboard_address="127.0.0.1:0", protocol="tcp",  # any free port: 8787 may be taken
    ) as c:
        yield c


def test_dask_cluster_and_local_pool_give_identical_parquet(
    tmp_path: Path, cluster: distributed.LocalCluster, capsys: pytest.CaptureFixture[str]
) -> None:
    src = make_survey(tmp_path / "in", n_files=4, length=300.0, seed=5)
    (src / "N1" / "broken.csv").write_text("distance_m,left_mm\n0,1\n1,oops\n")
    cfg = load_config()
    pool = run_batch([src], tmp_path / "pool", cfg, workers=2)
    assert address_is_loopback(cluster.scheduler_address)
    rc = main(["batch", str(src), "-o", str(tmp_path / "dask"), "--scheduler",
               cluster.scheduler_address, "--quiet"])
    capsys.readouterr()
    assert rc == 1  # the broken file
    assert pool.n_done == 4 and pool.n_failed == 1
    for table in ("segments", "response"):
        a, b = read_dataset(tmp_path / "pool" / table), read_dataset(tmp_path / "dask" / table)
        assert a.num_rows > 0 or table == "response"
        assert a.equals(b), table
    assert (tmp_path / "pool" / "errors.csv").read_text() == (tmp_path / "dask" / "errors.csv").read_text()


def address_is_loopback(address: str) -> bool:
    return address.startswith("tcp://127.0.0.1:")


def test_unreachable_scheduler_is_a_clear_error(tmp_path: Path, capsys: pytest.CaptureFixture[str]
                                                ) -> None:
    """Audit: an unreachable scheduler left batch.json behind; "not a url" waited 60 s and
    ended in a TimeoutError traceback."""
    src = make_survey(tmp_path / "in", n_files=1, length=100.0)
    out = tmp_path / "o"
    t0 = time.monotonic()
    # a loopback port nobody listens on (the cluster fixture is not used here)
    rc = main(["batch", str(src), "-o", str(out), "--scheduler", "tcp://127.0.0.1:9",
               "--scheduler-timeout", "1", "--quiet"])
    err = capsys.readouterr().err
    assert time.monotonic() - t0 < 8
    assert rc == 2 and err.count("\n") == 1 and "--scheduler" in err and "127.0.0.1:9" in err
    assert "within 1 s" in err and not out.exists()
    t0 = time.monotonic()
    rc = main(["batch", str(src), "-o", str(out), "--scheduler", "not a url", "--quiet"])
    err = capsys.readouterr().err
    assert time.monotonic() - t0 < 2
    assert rc == 2 and err == ("roadvib: error: --scheduler: 'not a url' is not a scheduler address "
                               "(give tcp://HOST:PORT, e.g. tcp://scheduler-host:8786)\n")
    assert not out.exists()


def _fail_on_two(x: int) -> int:
    if x == 2:
        raise RuntimeError("boom")
    return x


def test_dask_task_errors_go_to_on_error(cluster: distributed.LocalCluster) -> None:
    from roadvib.batch.executors import connect_dask, run_dask

    out = list(run_dask(_fail_on_two, [1, 2, 3], client=connect_dask(cluster.scheduler_address),
                        on_error=lambda item, exc: f"{item}:{exc}"))
    assert sorted(map(str, out)) == ["1", "2:boom", "3"]
