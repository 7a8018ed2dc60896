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
(target: within 15 %), the 2-worker rate against the target of 60 files/s, the worker time
per file against reading and parsing alone (target: within 3x), and two extrapolations at
1 km per file (linear scaling assumed): a 10,000 km network on this 2-core machine at the
best measured 2-worker rate, and a 100,000 km national network on a 32-worker cluster at
the measured per-worker rate (the Dask 2-worker rate per worker; the pool's without Dask).
Dask runs a few files per task (:func:`roadvib.batch.runner.dask_files_per_task`) and
sends the configuration to the workers once.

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
tables, and encoding them into the stored Parquet bytes, in the worker) plus the driver's
write, in ms per file and as shares of the run's worker time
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
NATIONAL_KM = 100_000.0
CLUSTER_WORKERS = 32
TARGET_FILES_PER_S = 60.0
TARGET_DASK_OVERHEAD = 0.15
TARGET_READ_RATIO = 3.0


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
STAGES = {"hash": "input hash (--resume)", "read": "read", "check": "checks", "iri": "IRI", "ride": "ride quality",
          "long_wave": "long wave", "spectrum": "PSD", "iso8608": "ISO 8608 fit",
          "response": "response", "comfort": "comfort", "locate": "locate",
          "tables": "tables", "encode": "encode Parquet", "write": "write (driver)"}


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


def timed(label: str, inputs: list, out: Path, n_workers: int, **kw: object
          ) -> tuple[float, list[dict[str, float]], float]:
    """Run the batch, print files/s and the stage breakdown; return files/s, the per-file
    timings and the wall time (s)."""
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
    return rate, timings, dt


def read_alone(paths: list[str]) -> tuple[float, float]:
    """CPU seconds per file of reading and parsing alone, in this process: roadvib's
    :func:`roadvib.io.read_profile` (with its checks, as the batch reads) and, as an
    outside reference, :func:`pyarrow.csv.read_csv` on one thread (the parser the reader
    used before it parsed plain numbers itself); each the best of 3 passes over ``paths``."""
    import pyarrow.csv as pcsv

    from roadvib.io import read_profile

    def best(fn: object) -> float:
        times = []
        for _ in range(3):
            t = time.process_time()
            for p in paths:
                fn(p)  # type: ignore[operator]
            times.append((time.process_time() - t) / len(paths))
        return min(times)

    opts = pcsv.ReadOptions(use_threads=False)
    return best(read_profile), best(lambda p: pcsv.read_csv(p, read_options=opts))


def summary(rates: dict[tuple[str, int], float],
            runs: dict[tuple[str, int], tuple[list[dict[str, float]], float]],
            reference: tuple[float, float] | None = None) -> str:
    """The verdicts against the targets and the two network extrapolations.

    Parameters
    ----------
    rates
        files/s per ``(executor, workers)``.
    runs
        Per-file timings and wall time (s) of each run.
    reference
        :func:`read_alone` (s per file), or ``None``.
    """
    lines = []
    use_dask = ("dask", 2) in rates
    for w in (1, 2) if use_dask else ():
        over = rates["pool", w] / rates["dask", w] - 1.0
        verdict = "within" if over <= TARGET_DASK_OVERHEAD else "OUTSIDE"
        lines.append(f"{w} worker(s): dask overhead vs pool {100 * over:+.1f} % "
                     f"({verdict} the {100 * TARGET_DASK_OVERHEAD:.0f} % target)")
    lines.append(f"2-worker speed-up: pool {rates['pool', 2] / rates['pool', 1]:.2f}x"
                 + (f", dask {rates['dask', 2] / rates['dask', 1]:.2f}x" if use_dask else ""))
    best2 = max(r for (_, w), r in rates.items() if w == 2)
    verdict = "meets" if best2 >= TARGET_FILES_PER_S else f"BELOW ({TARGET_FILES_PER_S / best2:.2f}x to go)"
    lines.append(f"best 2-worker rate {best2:.2f} files/s: {verdict} the target of {TARGET_FILES_PER_S:.0f} files/s")
    for key in (("pool", 1), ("pool", 2)):
        tims, wall = runs[key]
        read = sum(t.get("read", 0.0) for t in tims) / len(tims)
        per_file = wall * key[1] / len(tims)
        ratio = per_file / read if read > 0 else float("inf")
        lines.append(f"{key[0]}, {key[1]} worker(s): {1e3 * per_file:.1f} ms of worker time per file = "
                     f"{ratio:.2f}x reading and parsing it ({1e3 * read:.1f} ms; target <= "
                     f"{TARGET_READ_RATIO:g}x: {'met' if ratio <= TARGET_READ_RATIO else 'NOT met'})")
    if reference is not None:
        own, arrow = reference
        for key in (("pool", 1), ("pool", 2)):
            tims, wall = runs[key]
            per_file = wall * key[1] / len(tims)
            lines.append(f"{key[0]}, {key[1]} worker(s) against reading alone in one process (CPU, "
                         f"the first 50 files): roadvib.io.read_profile {1e3 * own:.1f} ms "
                         f"-> {per_file / own:.2f}x; pyarrow.csv.read_csv of the same file (1 thread, "
                         f"parse only) {1e3 * arrow:.1f} ms -> {per_file / arrow:.2f}x")
    minutes = NETWORK_KM / best2 / 60.0
    lines.append(f"{NETWORK_KM:,.0f} km network (1 km files) on this 2-core machine at {best2:.2f} files/s: "
                 f"{minutes:.1f} min")
    per_worker = rates["dask", 2] / 2 if use_dask else rates["pool", 2] / 2
    source = "dask, 2 workers" if use_dask else "pool, 2 workers"
    national = NATIONAL_KM / (per_worker * CLUSTER_WORKERS) / 60.0
    lines.append(f"{NATIONAL_KM:,.0f} km national network on a {CLUSTER_WORKERS}-worker cluster at "
                 f"{per_worker:.2f} files/s per worker ({source}): {national:.1f} min "
                 f"({NATIONAL_KM / per_worker / 3600.0:.1f} worker-hours; linear scaling assumed)")
    return "\n".join(lines)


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
        runs: dict[tuple[str, int], tuple[list[dict[str, float]], float]] = {}
        for w in (1, 2):
            rate, tims, dt = timed(f"local pool, {w} worker(s)", tasks, tmp / "out", w, workers=w)
            rates["pool", w], runs["pool", w] = rate, (tims, dt)
            if not use_dask:
                continue
            from distributed import LocalCluster

            with dask.config.set(DASK_WORKER_SETTINGS), LocalCluster(n_workers=w, threads_per_worker=1, processes=True,
                              host="127.0.0.1", dashboard_address=None) as cluster:
                # warm the workers (imports, numba caches), as a long-running cluster is
                run_batch(tasks[: 2 * w], tmp / "warm", load_config(),
                          scheduler=cluster.scheduler_address)
                rate, tims, dt = timed(f"dask LocalCluster, {w} worker(s)", tasks,
                                       tmp / "out", w, scheduler=cluster.scheduler_address)
                rates["dask", w], runs["dask", w] = rate, (tims, dt)
        reference = read_alone([t.path for t in tasks[:50]])
        print()
        print(summary(rates, runs, reference))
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
