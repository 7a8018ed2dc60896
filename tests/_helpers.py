"""Helpers shared by several test files (imported as ``from _helpers import …``; no test
file imports another). Fixtures shared by many files are in ``conftest.py``.

Batch tests: a seeded survey of CSV profiles, reading a result dataset in a stable order,
the processes of a run, a dask scheduler and worker of their own.
"""

from __future__ import annotations

import socket
import subprocess
import sys
from pathlib import Path

import numpy as np
import pyarrow as pa
import pyarrow.dataset as ds

from roadvib.io import write_profile
from roadvib.profile import Profile

DX = 0.025
"""Sample spacing of the batch surveys, m."""

CLI = "import sys; from roadvib.cli import main; sys.exit(main(sys.argv[1:]))"
"""``python -c`` program running the roadvib CLI in a process of its own."""


def iso_road(rng: np.random.Generator, length: float, *, gd_n0: float = 64e-6,
             tracks: int = 2) -> np.ndarray:
    """Seeded ISO 8608 road (w = 2): random phases, amplitudes sqrt(2 Gd(n) Δn), m."""
    n = round(length / DX) + 1
    nf = np.fft.rfftfreq(n, DX)
    dn = nf[1]
    amp = np.zeros_like(nf)
    amp[1:] = np.sqrt(2 * gd_n0 * (nf[1:] / 0.1) ** -2 * dn)
    z = np.empty((tracks, n))
    for k in range(tracks):
        ph = rng.uniform(0, 2 * np.pi, nf.size)
        z[k] = np.fft.irfft(amp * np.exp(1j * ph) * n / 2, n)
    return z


def make_survey(root: Path, *, n_files: int = 4, length: float = 300.0, seed: int = 7) -> Path:
    """Profiles in two route folders (CSV, elevations in mm)."""
    rng = np.random.default_rng(seed)
    for i in range(n_files):
        route = root / ("N1" if i % 2 == 0 else "A 2")
        route.mkdir(parents=True, exist_ok=True)
        z = iso_road(rng, length, gd_n0=(16e-6, 256e-6)[i % 2])
        write_profile(Profile.from_arrays(z, DX, name=f"p{i}"), route / f"p{i}.csv")
    return root


def read_dataset(path: Path) -> pa.Table:
    t = ds.dataset(path, format="parquet", partitioning="hive").to_table()
    keys = [k for k in ("route", "file", "segment", "track", "vehicle", "speed_km_per_h")
            if k in t.column_names]
    t = t.cast(pa.schema([f.with_type(pa.string()) if f.name == "route" else f for f in t.schema]))
    return t.sort_by([(k, "ascending") for k in keys])


def child_pids(pid: int) -> list[int]:
    """Process ids of every descendant of ``pid`` (none when it has ended)."""
    import psutil

    try:
        return [c.pid for c in psutil.Process(pid).children(recursive=True)]
    except psutil.NoSuchProcess:
        return []


def alive_pids(pids: list[int]) -> list[int]:
    """Those of ``pids`` still running (zombies count as ended)."""
    import psutil

    out = []
    for p in pids:
        try:
            if psutil.Process(p).status() != psutil.STATUS_ZOMBIE:
                out.append(p)
        except psutil.NoSuchProcess:
            pass
    return out


def start_scheduler_and_worker() -> tuple[str, subprocess.Popen[bytes], subprocess.Popen[bytes]]:
    """A dask scheduler and one single-thread worker in their own processes (loopback)."""
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    address = f"tcp://127.0.0.1:{port}"
    quiet = {"stdout": subprocess.DEVNULL, "stderr": subprocess.DEVNULL}
    sched = subprocess.Popen([sys.executable, "-m", "distributed.cli.dask_scheduler", "--host",
                              "127.0.0.1", "--port", str(port), "--no-dashboard",
                              "--dashboard-address", "127.0.0.1:0"], **quiet)
    worker = subprocess.Popen([sys.executable, "-m", "distributed.cli.dask_worker", address,
                               "--nthreads", "1", "--no-nanny", "--no-dashboard"], **quiet)
    return address, sched, worker
