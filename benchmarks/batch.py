"""Batch throughput: local process pool vs a dask LocalCluster on the same machine.

Generates ``N`` (default 500) seeded two-track ISO 8608 profiles of 1 km at 25 mm
(classes A–D, CSV in mm) into a temporary folder, then runs the same batch (default
configuration: 100 m segments, IRI, ISO 8608, long wave, the paper's car at 60 and
120 km/h with comfort) four times:

* the local pool (``ProcessPoolExecutor``, spawn) with 1 and 2 workers,
* a ``dask.distributed.LocalCluster`` (processes, 1 thread each) with 1 and 2 workers,
  started and warmed (two files per worker) before the timing, since ``--scheduler``
  points at an existing, running cluster.

The 1-worker pool runs in the driver process (as ``--workers 1`` does); the 2-worker pool
starts its processes inside the timing (as every ``roadvib batch`` run does).

Prints files/s, the Dask overhead versus the pool with the same number of workers
(target: within 20 %), and the extrapolation to a 10,000 km network at 1 km per file.

The cluster's workers use the settings docs/batch.md recommends for roadvib
(:data:`DASK_WORKER_SETTINGS`): dask's defaults sample every worker's stack every 10 ms
(``distributed.worker.profile``) and set ``MALLOC_TRIM_THRESHOLD_=65536`` in the
workers, which together made each file's computation 20–50 % slower than in the pool
(measured with cProfile inside a worker: large numpy temporaries and pure-Python parsing
both slowed).

Each timed run also prints where the time goes (:func:`stage_breakdown`): the seconds per
stage that every worker measured around each stage of
:func:`roadvib.batch.compute.compute_file` (``FileResult.timings``: read, checks, IRI,
ride quality, long wave, PSD, ISO 8608 fit, response, comfort, locate, building the
tables) plus the driver's write, in ms per file and as shares of the run's worker time
(wall time x workers); the rest is the executor's overhead (starting processes, pickling,
scheduling, and with 2 workers on 2 cores the driver's share of the CPUs).

Run: ``python benchmarks/batch.py [n_files] [--quick] [--no-dask]``; ``--quick`` is
12 files and the pool only (well under 30 s), as CI runs it.
"""

from __future__ import annotations

import argparse
import shutil
import tempfile
import time
from pathlib import Path

import dask
import numpy as np

from roadvib.batch import load_config, run_batch
from roadvib.batch.executors import run_local
from roadvib.batch.inputs import collect_inputs
from roadvib.io import write_profile
from roadvib.profile import Profile
from roadvib.profile.generate import iso8608_profile

DASK_WORKER_SETTINGS = {
    "distributed.worker.profile.enabled": False,
    "distributed.nanny.pre-spawn-environ.MALLOC_TRIM_THRESHOLD_": None,
}
DX = 0.025
LENGTH = 1000.0
NETWORK_KM = 10_000.0


def _write_one(args: tuple[int, str]) -> str:
    i, folder = args
    cls = "ABCD"[i % 4]
    tracks = [iso8608_profile(LENGTH, DX, iso_class=cls, seed=10_000 + 2 * i + k).elevation[0]
              for k in range(2)]
    path = Path(folder) / f"route{i % 10:02d}" / f"survey{i:04d}.csv"
    path.parent.mkdir(parents=True, exist_ok=True)
    write_profile(Profile.from_arrays(np.vstack(tracks), DX, name=path.stem), path,
                  elevation_unit="mm")
    return str(path)


def generate(folder: Path, n: int) -> None:
    """Write ``n`` seeded profiles (two worker processes)."""
    list(run_local(_write_one, [(i, str(folder)) for i in range(n)], workers=2))


#: Stages in the order of the computation (names of ``FileResult.timings``) and labels.
STAGES = {"read": "read", "check": "checks", "iri": "IRI", "ride": "ride quality",
          "long_wave": "long wave", "spectrum": "PSD", "iso8608": "ISO 8608 fit",
          "response": "response", "comfort": "comfort", "locate": "locate",
          "tables": "tables", "write": "write (driver)"}


def stage_breakdown(timings: list[dict[str, float]], wall_s: float, workers: int) -> str:
    """Table of ms per file and share per stage of one run.

    Parameters
    ----------
    timings
        ``FileResult.timings`` of every file, s.
    wall_s
        Wall time of the run, s.
    workers
        Worker processes; the run's worker time is ``wall_s * workers``.

    Returns
    -------
    str
        One line per stage plus the executor overhead (worker time minus the measured
        stages) and the total.
    """
    n = len(timings)
    total = wall_s * workers
    sums = {k: sum(t.get(k, 0.0) for t in timings) for k in STAGES}
    sums["overhead"] = total - sum(sums.values())
    names = {**STAGES, "overhead": "executor overhead (rest)"}
    lines = [f"  {'stage':<26} {'ms/file':>9} {'share':>7}"]
    lines += [f"  {names[k]:<26} {1e3 * v / n:9.1f} {100 * v / total:6.1f}%"
              for k, v in sums.items() if k == "overhead" or v > 0]
    lines.append(f"  {'total (wall x workers)':<26} {1e3 * total / n:9.1f} {100.0:6.1f}%")
    return "\n".join(lines)


def timed(label: str, inputs: list, out: Path, n_workers: int, **kw: object) -> float:
    """Run the batch, print files/s and the stage breakdown; return files/s."""
    shutil.rmtree(out, ignore_errors=True)
    timings: list[dict[str, float]] = []

    def collect(res: object, _report: object) -> None:
        if res is not None:
            timings.append(res.timings)  # type: ignore[attr-defined]

    t0 = time.perf_counter()
    rep = run_batch(inputs, out, load_config(), on_result=collect, **kw)  # type: ignore[arg-type]
    dt = time.perf_counter() - t0
    assert rep.n_failed == 0, rep.errors[:3]
    rate = rep.n_done / dt
    print(f"{label:<28} {rep.n_done:5d} files  {dt:8.1f} s  {rate:7.2f} files/s", flush=True)
    print(stage_breakdown(timings, dt, n_workers), flush=True)
    return rate


def main(n_files: int = 500, use_dask: bool = True) -> None:
    """Generate ``n_files`` profiles, time the pool (and dask) with 1 and 2 workers."""
    tmp = Path(tempfile.mkdtemp(prefix="roadvib-bench-batch-"))
    try:
        t0 = time.perf_counter()
        generate(tmp / "in", n_files)
        print(f"generated {n_files} files of {LENGTH / 1000:g} km at {DX * 1000:g} mm, 2 tracks, "
              f"in {time.perf_counter() - t0:.1f} s")
        tasks = collect_inputs([tmp / "in"])
        # warm the numba on-disk caches once, outside the timings
        run_batch(tasks[:1], tmp / "warm", load_config(), workers=1)
        rates: dict[tuple[str, int], float] = {}
        for w in (1, 2):
            rates["pool", w] = timed(f"local pool, {w} worker(s)", tasks, tmp / "out", w, workers=w)
            if not use_dask:
                continue
            from distributed import LocalCluster

            with dask.config.set(DASK_WORKER_SETTINGS), LocalCluster(n_workers=w, threads_per_worker=1, processes=True,
                              host="127.0.0.1", dashboard_address=None) as cluster:
                # warm the workers (imports, numba caches), as a long-running cluster is
                run_batch(tasks[: 2 * w], tmp / "warm", load_config(),
                          scheduler=cluster.scheduler_address)
                rates["dask", w] = timed(f"dask LocalCluster, {w} worker(s)", tasks,
                                         tmp / "out", w, scheduler=cluster.scheduler_address)
        print()
        for w in (1, 2) if use_dask else ():
            over = rates["pool", w] / rates["dask", w] - 1.0
            verdict = "within" if over <= 0.20 else "OUTSIDE"
            print(f"{w} worker(s): dask overhead vs pool {100 * over:+.1f} % ({verdict} the 20 % target)")
        best = max(rates.values())
        per_worker = max(r for (_, w), r in rates.items() if w == 1)
        print(f"2-worker speed-up: pool {rates['pool', 2] / rates['pool', 1]:.2f}x"
              + (f", dask {rates['dask', 2] / rates['dask', 1]:.2f}x" if use_dask else ""))
        hours = NETWORK_KM / best / 3600.0
        print(f"10,000 km network (1 km files): {hours:.2f} h on this 2-core machine at "
              f"{best:.2f} files/s; about {NETWORK_KM / per_worker / 3600.0:.1f} core-hours, "
              f"i.e. {NETWORK_KM / per_worker / 3600.0 / 64:.2f} h on a 64-core dask cluster "
              "(linear scaling assumed)")
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description="roadvib batch throughput and stage breakdown")
    ap.add_argument("n_files", nargs="?", type=int, default=None, help="files (default 500)")
    ap.add_argument("--quick", action="store_true", help="12 files, pool only (CI size)")
    ap.add_argument("--no-dask", action="store_true", help="time the local pool only")
    a = ap.parse_args()
    n = a.n_files if a.n_files is not None else (12 if a.quick else 500)
    main(n, use_dask=not (a.quick or a.no_dask))
