"""IRI throughput: roadvib's kernel vs scipy.signal.lfilter and a plain recursion.

A 10 M-sample random profile at 25 mm (250 km) in 100 m segments, one core. Prints
samples/s of each method, the ratios, and the largest per-segment relative difference
to the plain exact recursion (sequential state-space loop, numba).

Also the read-bandwidth limit of one pass over the same elevations (``y.sum()``) and
the IRI rate as a fraction of it. Times are CPU times of this process (one core).

Run: ``python benchmarks/iri.py [n_samples] [--quick]`` (``--quick``: 400,000 samples).
"""

from __future__ import annotations

import sys

import numpy as np
from numba import njit
from scipy import signal

from _timing import best_of
from roadvib.road import roughness
from roadvib.standards import astm_e1926 as e1926

DX = 0.025
SEGMENT = 100.0


@njit(cache=True)
def plain_recursion(y, k, dx, st, pr, z0, seg_len):  # pragma: no cover - compiled
    """Textbook E1926 loop: z = ST z + PR s; slope j counts in the segment of sample j
    (EN 13036-5)."""
    n_slopes = y.size - k
    n_seg = int(np.floor((n_slopes - 1) * dx / seg_len + 1e-9)) + 1
    sums = np.zeros(n_seg)
    counts = np.zeros(n_seg)
    z = z0.copy()
    zn = np.empty(4)
    for j in range(n_slopes):
        s = (y[j + k] - y[j]) / (k * dx)
        for r in range(4):
            acc = pr[r] * s
            for c in range(4):
                acc += st[r, c] * z[c]
            zn[r] = acc
        z[:] = zn
        m = int(np.floor(j * dx / seg_len + 1e-9))
        sums[m] += abs(z[0] - z[2])
        counts[m] += 1.0
    return 1000.0 * sums / counts


@njit(cache=True, fastmath=True)
def chain_probe(st, pr, n):  # pragma: no cover - compiled
    """Only the recursion ``z = ST z + PR s`` (4 states, s constant) n times, no memory
    traffic: the dependency chain of one lane."""
    z0, z1, z2, z3 = 0.0, 0.0, 0.0, 0.0
    s = 1e-3
    for _ in range(n):
        a = st[0, 0] * z0 + st[0, 1] * z1 + st[0, 2] * z2 + st[0, 3] * z3 + pr[0] * s
        b = st[1, 0] * z0 + st[1, 1] * z1 + st[1, 2] * z2 + st[1, 3] * z3 + pr[1] * s
        c = st[2, 0] * z0 + st[2, 1] * z1 + st[2, 2] * z2 + st[2, 3] * z3 + pr[2] * s
        d = st[3, 0] * z0 + st[3, 1] * z1 + st[3, 2] * z2 + st[3, 3] * z3 + pr[3] * s
        z0, z1, z2, z3 = a, b, c, d
    return z0 + z2


@njit(cache=True, fastmath={"contract"})
def lanes_probe(st, pr, n):  # pragma: no cover - compiled
    """Four independent lanes of the recursion with the rectified-slope sum (the arithmetic
    of the 4-lane kernel step for step: 16 multiply-adds, 4 input terms, 2 subtractions,
    an abs and an add per lane), constant input, no memory traffic: the arithmetic
    throughput of the kernel's step."""
    a0 = b0 = c0 = d0 = 0.0
    a1 = b1 = c1 = d1 = 1e-6
    a2 = b2 = c2 = d2 = 2e-6
    a3 = b3 = c3 = d3 = 3e-6
    r0 = r1 = r2 = r3 = 0.0
    s = 1e-3
    for _ in range(n // 4):
        a0, b0, c0, d0 = (st[0, 0] * a0 + st[0, 1] * b0 + st[0, 2] * c0 + st[0, 3] * d0 + pr[0] * s,
                          st[1, 0] * a0 + st[1, 1] * b0 + st[1, 2] * c0 + st[1, 3] * d0 + pr[1] * s,
                          st[2, 0] * a0 + st[2, 1] * b0 + st[2, 2] * c0 + st[2, 3] * d0 + pr[2] * s,
                          st[3, 0] * a0 + st[3, 1] * b0 + st[3, 2] * c0 + st[3, 3] * d0 + pr[3] * s)
        a1, b1, c1, d1 = (st[0, 0] * a1 + st[0, 1] * b1 + st[0, 2] * c1 + st[0, 3] * d1 + pr[0] * s,
                          st[1, 0] * a1 + st[1, 1] * b1 + st[1, 2] * c1 + st[1, 3] * d1 + pr[1] * s,
                          st[2, 0] * a1 + st[2, 1] * b1 + st[2, 2] * c1 + st[2, 3] * d1 + pr[2] * s,
                          st[3, 0] * a1 + st[3, 1] * b1 + st[3, 2] * c1 + st[3, 3] * d1 + pr[3] * s)
        a2, b2, c2, d2 = (st[0, 0] * a2 + st[0, 1] * b2 + st[0, 2] * c2 + st[0, 3] * d2 + pr[0] * s,
                          st[1, 0] * a2 + st[1, 1] * b2 + st[1, 2] * c2 + st[1, 3] * d2 + pr[1] * s,
                          st[2, 0] * a2 + st[2, 1] * b2 + st[2, 2] * c2 + st[2, 3] * d2 + pr[2] * s,
                          st[3, 0] * a2 + st[3, 1] * b2 + st[3, 2] * c2 + st[3, 3] * d2 + pr[3] * s)
        a3, b3, c3, d3 = (st[0, 0] * a3 + st[0, 1] * b3 + st[0, 2] * c3 + st[0, 3] * d3 + pr[0] * s,
                          st[1, 0] * a3 + st[1, 1] * b3 + st[1, 2] * c3 + st[1, 3] * d3 + pr[1] * s,
                          st[2, 0] * a3 + st[2, 1] * b3 + st[2, 2] * c3 + st[2, 3] * d3 + pr[2] * s,
                          st[3, 0] * a3 + st[3, 1] * b3 + st[3, 2] * c3 + st[3, 3] * d3 + pr[3] * s)
        r0 += abs(a0 - c0)
        r1 += abs(a1 - c1)
        r2 += abs(a2 - c2)
        r3 += abs(a3 - c3)
    return r0 + r1 + r2 + r3


def lfilter_baseline(y: np.ndarray, dx: float, seg_len: float) -> np.ndarray:
    """The same exact discrete filter applied with scipy.signal.lfilter (+ numpy)."""
    st, pr = e1926.state_transition(dx)
    k = e1926.moving_average_samples(dx)
    c = np.array([[1.0, 0.0, -1.0, 0.0]])
    # output after the update: C (ST z + PR s) -> transfer function with feed-through
    b, a = signal.ss2tf(st, pr[:, None], c @ st, c @ pr[:, None])
    slope = (y[k:] - y[:-k]) / (k * dx)
    out = signal.lfilter(b[0], a, slope)
    i11 = e1926.initial_slope_samples(dx, y.size)
    s0 = (y[i11] - y[0]) / (i11 * dx)
    z = np.array([s0, 0.0, s0, 0.0])  # free response of the initial state (decays)
    m = min(out.size, 20000)
    free = np.empty(m)
    for j in range(m):
        z = st @ z
        free[j] = z[0] - z[2]
    out[:m] += free
    rs = np.abs(out)
    per = seg_len / dx
    edges = np.ceil(np.arange(0, rs.size, per) - 1e-9).astype(int)
    edges = np.clip(edges, 0, rs.size - 1)
    sums = np.add.reduceat(rs, edges)
    counts = np.diff(np.append(edges, rs.size))
    return 1000.0 * sums / counts


def main(n: int = 10_000_000) -> None:
    rng = np.random.default_rng(2024)
    # a rough random profile (class C-ish random walk of slopes) plus a grade
    y = np.cumsum(np.cumsum(rng.standard_normal(n)) * 2e-5) * DX + 0.01 * DX * np.arange(n)
    st, pr, _ = roughness._discrete(DX)
    k = e1926.moving_average_samples(DX)
    z0 = roughness._initial_state(y, DX)
    # compile / warm caches
    roughness.iri_segments_array(y[:200_000], DX)
    plain_recursion(y[:20_000], k, DX, st, pr, z0, SEGMENT)

    _, t_rv, res = best_of(lambda: roughness.iri_segments_array(y, DX, segment_length=SEGMENT))
    seg = res[0]  # type: ignore[index]
    _, t_seq, res1 = best_of(
        lambda: roughness.iri_segments_array(y, DX, segment_length=SEGMENT, lanes=1)
    )
    _, t_lf, seg_lf = best_of(lambda: lfilter_baseline(y, DX, SEGMENT))
    _, t_pl, seg_pl = best_of(lambda: plain_recursion(y, k, DX, st, pr, z0, SEGMENT), repeats=1)
    # the read-bandwidth limit: one pass over the same float64 elevations
    _, t_read, _ = best_of(lambda: y.sum(), repeats=5)
    chain_probe(st, pr, 10)
    _, t_chain, _ = best_of(lambda: chain_probe(st, pr, n), repeats=3)
    lanes_probe(st, pr, 16)
    _, t_lanes, _ = best_of(lambda: lanes_probe(st, pr, n), repeats=3)

    def rel(a: np.ndarray) -> float:
        return float(np.max(np.abs(a - seg_pl) / np.abs(seg_pl)))

    print(f"profile: {n:,} samples at {DX * 1000:g} mm ({n * DX / 1000:g} km), "
          f"{seg.size} segments of {SEGMENT:g} m, one core")
    print(f"roadvib (4 lanes)      : {n / t_rv / 1e6:8.1f} M samples/s  ({t_rv * 1e3:7.1f} ms)")
    print(f"roadvib (1 lane)       : {n / t_seq / 1e6:8.1f} M samples/s  ({t_seq * 1e3:7.1f} ms)")
    print(f"scipy.signal.lfilter   : {n / t_lf / 1e6:8.1f} M samples/s  ({t_lf * 1e3:7.1f} ms)")
    print(f"plain recursion (numba): {n / t_pl / 1e6:8.1f} M samples/s  ({t_pl * 1e3:7.1f} ms)")
    print(f"read limit (y.sum())   : {n / t_read / 1e6:8.1f} M samples/s  ({t_read * 1e3:7.1f} ms,"
          f" {8 * n / t_read / 1e9:.1f} GB/s)")
    frac = t_read / t_rv
    print(f"roadvib / read limit   : {frac:6.1%}   (target >= 50 %) -> {'OK' if frac >= 0.5 else 'MISSED'}")
    if frac < 0.5:
        per = t_rv / n * 1e9
        print(f"  bound: {per:.2f} ns per sample against {t_read / n * 1e9:.2f} ns to read it; the 4-state"
              f" recursion alone (one lane, no memory) takes {t_chain / n * 1e9:.2f} ns per step,"
              f" {t_chain / n / 4 * 1e9:.2f} ns per sample if 4 lanes overlap perfectly:")
        print(f"  the same arithmetic in 4 lanes without any memory traffic takes {t_lanes / n * 1e9:.2f} ns per"
              f" sample ({t_lanes / t_rv:.0%} of the kernel's time): the kernel is bound by the"
              " throughput of its scalar floating-point arithmetic (about 22 operations a sample),"
              " not by reading and not by the dependency chain")
    print(f"speed-up vs lfilter    : {t_lf / t_rv:6.2f}x   (target >= 2x)")
    print(f"speed-up vs plain      : {t_pl / t_rv:6.2f}x")
    print(f"max per-segment rel. difference to plain recursion: roadvib {rel(seg):.2e}, "
          f"1 lane {rel(res1[0]):.2e}, lfilter {rel(seg_lf):.2e}   (target <= 1e-12)")  # type: ignore[index]
    rate = n / t_rv
    print(f"issue-17 target >= 350 M samples/s: {rate / 1e6:.0f} M/s -> {'OK' if rate >= 350e6 else 'MISSED'};"
          f" exactness (<= 1e-12) and >= 2x lfilter -> "
          f"{'OK' if t_lf / t_rv >= 2.0 and rel(seg) <= 1e-12 else 'MISSED'}")


if __name__ == "__main__":
    args = [a for a in sys.argv[1:] if a != "--quick"]
    main(int(args[0]) if args else (400_000 if "--quick" in sys.argv[1:] else 10_000_000))
