"""The benchmarks keep working: each runs on its tiny size (``--quick`` / ``--tiny``).

Speed is never asserted here (benchmarks measure it; these machines are shared), only that
a benchmark runs to the end and that the agreement it prints between roadvib and its
baseline holds, so a benchmark comparing against the wrong reference fails.
"""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]

pytestmark = pytest.mark.slow


def _run(name: str, flag: str, *more: str) -> str:
    env = {**os.environ, "PYTHONPATH": str(ROOT / "src")}
    proc = subprocess.run([sys.executable, str(ROOT / "benchmarks" / name), flag, *more], cwd=ROOT,
                          capture_output=True, text=True, timeout=300, env=env)
    assert proc.returncode == 0, f"{name} {flag} exited {proc.returncode}:\n{proc.stderr[-2000:]}"
    return proc.stdout


@pytest.mark.parametrize(("name", "flag"), [("iri.py", "--quick"), ("frf.py", "--quick"),
                                            ("ride.py", "--quick"), ("compare.py", "--tiny"),
                                            ("startup.py", "--quick"), ("cost_curves.py", "--quick"),
                                            ("batch.py", "--quick"), ("analyze.py", "--quick")])
def test_benchmark_runs(name: str, flag: str) -> None:
    assert _run(name, flag).strip()


def test_timesim_benchmark_agrees_with_lsim() -> None:
    out = _run("timesim.py", "--quick")
    m = re.search(r"max relative difference ([0-9.eE+-]+)", out)
    assert m, out
    assert float(m.group(1)) < 1e-9, out


def test_io_streaming_benchmark_reads_as_whole() -> None:
    out = _run("io.py", "--quick", "--part", "stream")
    assert "every streamed read hashes as the whole read: True" in out, out
    ratios = re.findall(r"streaming ([0-9.]+)x \(target", out)
    assert len(ratios) == 3, out  # CSV, ERD text, ERD binary
