"""Profile comparison speed: cross-correlation of two IRI-filtered runs (roadvib.profilometer.compare).

Two runs of the same seeded ISO 8608 road (1 km at 25 mm by default: 40 001 samples each),
the second shifted by 2.3 m and noisy. Times :func:`roadvib.profilometer.compare.cross_correlate`
(IRI filter of both runs + FFT correlation over ±15 m + alignment), its parts, and, for
scale, the same correlation by direct sums over the searched lags. Target (issue 14):
< 1 s for two 1 km runs at 25 mm.

Run: ``python benchmarks/compare.py [--length 1000] [--dx 0.025] [--tiny]``
(``--tiny``: 100 m, a quick smoke run).
"""

from __future__ import annotations

import argparse

import numpy as np

from _timing import best_of
from roadvib.profile import Profile
from roadvib.profile.generate import iso8608_profile
from roadvib.profilometer.compare import cross_correlate, filtered_run


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--length", type=float, default=1000.0, help="run length, m")
    ap.add_argument("--dx", type=float, default=0.025, help="spacing, m")
    ap.add_argument("--tiny", action="store_true", help="100 m runs (smoke test)")
    a = ap.parse_args()
    length = 100.0 if a.tiny else a.length
    road = iso8608_profile(length + 40.0, a.dx, iso_class="B", seed=1)
    n = round(length / a.dx) + 1
    x = 10.0 + np.arange(n) * a.dx
    ref = Profile.from_arrays(np.interp(x, road.distance, road.elevation[0]), a.dx)
    noisy = np.interp(x + 2.3, road.distance, road.elevation[0])
    run = Profile.from_arrays(noisy + np.random.default_rng(0).normal(0, 2e-4, n), a.dx)
    cross_correlate(ref, run)  # warm caches (matrix exponential, FFT plans)
    t_all = best_of(lambda: cross_correlate(ref, run), 5)[0]
    t_filter = best_of(lambda: (filtered_run(ref), filtered_run(run)), 5)[0]
    c = cross_correlate(ref, run)
    _, p = filtered_run(ref)
    _, q = filtered_run(run)
    lags = np.round(c.offsets_m / a.dx).astype(int)

    def direct() -> None:
        for lag in lags[:: max(1, lags.size // 200)]:  # a sample of the lags, scaled below
            i0, i1 = max(0, -lag), min(p.size, q.size - lag)
            np.dot(p[i0:i1], q[i0 + lag:i1 + lag])

    t_direct = best_of(direct, 2)[0] * lags.size / lags[:: max(1, lags.size // 200)].size
    print(f"two runs of {length:g} m at {a.dx * 1e3:g} mm ({n} samples each), "
          f"{lags.size} lags searched")
    print(f"  found offset {c.offset_m:+.4f} m (imposed -2.3000), rating {c.correlation:.4f}")
    print(f"  cross_correlate total   {t_all * 1e3:8.2f} ms  (target < 1000 ms)")
    print(f"    IRI filter, two runs  {t_filter * 1e3:8.2f} ms")
    print(f"    FFT correlation+align {(t_all - t_filter) * 1e3:8.2f} ms")
    print(f"  direct sums, same lags  {t_direct * 1e3:8.2f} ms (numpy dot per lag; "
          f"FFT is {t_direct / max(t_all - t_filter, 1e-9):.0f}x faster)")


if __name__ == "__main__":
    main()
