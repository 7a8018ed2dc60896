"""I/O and generator benchmark: 10 M samples, 2 tracks, CSV and ERD; ISO 8608 generation.

Targets (issue 3): CSV reading within 2x of ``pyarrow.csv.read_csv`` on the same file in
the same run; peak memory of reading <= 3x the final arrays; generation >= 5 M samples/s.

Run: ``python benchmarks/io.py [--samples 10000000] [--dir /tmp]``. Each read runs in a
fresh subprocess so that its peak resident memory (VmHWM) can be measured against the
memory the process had before the read; tracemalloc's peak (numpy allocations) is
printed too. Big files are written to ``--dir`` and deleted at the end.
"""

from __future__ import annotations

import argparse
import json
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

CHILD = r"""
import json, sys, time, tracemalloc
def rss(key):
    for line in open("/proc/self/status"):
        if line.startswith(key):
            return int(line.split()[1]) * 1024
    return 0
import numpy, pyarrow, pyarrow.csv
from roadvib.io import read_profile
path, mode = sys.argv[1], sys.argv[2]
base = rss("VmRSS:")
tracemalloc.start()
t = time.perf_counter()
if mode == "pyarrow":
    tab = pyarrow.csv.read_csv(path)
    nbytes = tab.nbytes
else:
    p = read_profile(path)
    nbytes = p.elevation.nbytes
dt = time.perf_counter() - t
peak_traced = tracemalloc.get_traced_memory()[1]
print(json.dumps({"seconds": dt, "final_bytes": nbytes, "peak_rss_delta": rss("VmHWM:") - base,
                  "peak_traced": peak_traced}))
"""


def _child(path: Path, mode: str) -> dict[str, float]:
    out = subprocess.run([sys.executable, "-c", CHILD, str(path), mode], check=True,
                         capture_output=True, text=True)
    return json.loads(out.stdout.strip().splitlines()[-1])


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--samples", type=int, default=10_000_000)
    ap.add_argument("--dir", default=tempfile.gettempdir())
    args = ap.parse_args()
    n = args.samples

    import numpy as np

    from roadvib.io import write_profile
    from roadvib.profile import Profile
    from roadvib.profile.generate import iso8608_profile

    work = Path(tempfile.mkdtemp(prefix="roadvib-bench-", dir=args.dir))
    try:
        dx = 0.01
        times = []
        for seed in (1, 2, 3):
            t = time.perf_counter()
            prof_g = iso8608_profile((n - 1) * dx, dx, iso_class="C", seed=seed)
            times.append(time.perf_counter() - t)
            if seed == 1:
                left = prof_g
            elif seed == 2:
                right = prof_g
            del prof_g
        t_gen = min(times)
        print(f"generate  : runs {', '.join(f'{t:.2f}' for t in times)} s (first run includes "
              "page faults of fresh memory)")
        prof = Profile.from_arrays(np.vstack([left.elevation[0], right.elevation[0]]), dx,
                                   track_names=["left", "right"], name="bench")
        del left, right
        print(f"generate  : {n:,} samples in {t_gen:.3f} s = {n / t_gen / 1e6:.1f} M samples/s "
              f"(target >= 5)")

        results = {}
        for label, fname, opts in [
            ("CSV", "bench.csv", {}),
            ("ERD text", "bench.erd", {}),
            ("ERD binary", "benchb.erd", {"binary": True}),
        ]:
            f = work / fname
            t = time.perf_counter()
            write_profile(prof, f, **opts)
            t_w = time.perf_counter() - t
            size = f.stat().st_size + (f.with_name(f.name + ".bin").stat().st_size
                                       if opts.get("binary") else 0)
            r = _child(f, "roadvib")
            results[label] = r
            print(f"{label:10s}: write {t_w:6.2f} s ({n / t_w / 1e6:5.2f} M samples/s, "
                  f"{size / 1e6:.0f} MB); read {r['seconds']:6.2f} s "
                  f"({n / r['seconds'] / 1e6:5.2f} M samples/s); peak memory "
                  f"{r['peak_rss_delta'] / 1e6:.0f} MB RSS, {r['peak_traced'] / 1e6:.0f} MB "
                  f"traced = {r['peak_rss_delta'] / r['final_bytes']:.2f}x / "
                  f"{r['peak_traced'] / r['final_bytes']:.2f}x the final "
                  f"{r['final_bytes'] / 1e6:.0f} MB")
        # the machine may be shared: alternate roadvib and pyarrow runs, keep the best of each
        ours, theirs = [results["CSV"]["seconds"]], []
        pa = _child(work / "bench.csv", "pyarrow")
        theirs.append(pa["seconds"])
        for _ in range(2):
            ours.append(_child(work / "bench.csv", "roadvib")["seconds"])
            theirs.append(_child(work / "bench.csv", "pyarrow")["seconds"])
        print(f"CSV reads : roadvib {', '.join(f'{t:.2f}' for t in ours)} s; pyarrow "
              f"{', '.join(f'{t:.2f}' for t in theirs)} s")
        pa["seconds"] = min(theirs)
        ratio = min(ours) / pa["seconds"]
        print(f"baseline  : pyarrow.csv.read_csv {pa['seconds']:.2f} s on the same CSV "
              f"(peak {pa['peak_rss_delta'] / 1e6:.0f} MB RSS); roadvib/pyarrow = {ratio:.2f} "
              "(target <= 2)")
        print(f"targets   : generation {'ok' if n / t_gen >= 5e6 else 'MISSED'}, CSV speed "
              f"{'ok' if ratio <= 2 else 'MISSED'}, CSV memory "
              f"{'ok' if results['CSV']['peak_rss_delta'] <= 3 * results['CSV']['final_bytes'] else 'MISSED'}")
    finally:
        shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    main()
