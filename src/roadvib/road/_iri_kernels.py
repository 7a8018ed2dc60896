"""Numba kernels of the IRI golden-car recursion (private; see :mod:`roadvib.road.roughness`).

Every kernel runs the exact discrete golden car of ASTM E1926 over the smoothed slope
``s[j] = (y[j+k] - y[j]) * inv_base`` computed on the fly from the elevations ``y``
(no slope or output array is built):

    z[j] = ST z[j-1] + PR s[j],   rs[j] = |z_0[j] - z_2[j]|

:func:`segment_sums` returns the sum of ``rs`` over each segment of slope indices
``[edges[i], edges[i+1])``. It splits the profile into ``L`` lanes at given cuts and
advances the lanes in lock step, lanes innermost: blocks of 64 steps of elevations are
transposed into a ``(64 + k, L)`` buffer so that LLVM vectorises the lane loop (lanes in
SIMD registers; the transpose is one read of ``y`` and a write into L1). Each lane but
the first starts ``warm`` samples before its cut from the steady state of the local
slope; the golden car forgets its initial state like ``||ST^warm||``, which the caller
makes smaller than 1e-18, so the lanes reproduce a single sequential recursion to
round-off. A lane that has reached the end of its part keeps stepping (discarding) until
the last lane is done, which costs nothing in lock step. The lane kernel lets LLVM fuse
multiply-adds (``fastmath={"contract"}``, nothing else, so every lane is the same
recursion evaluated in the same order): results can differ from the sequential kernel
in the last bits, amplified only by the cancellation in ``z_0 - z_2`` (measured <= 4e-13
relative per segment on a rough random 10 M-sample profile).
"""

from __future__ import annotations

import numpy as np
from numba import njit

__all__ = ["LANE_BLOCK", "LANE_RATE", "MAX_LANES", "auto_lanes", "gc_coefficients", "gc_step", "lane_cuts",
           "rs_series", "segment_sums", "steady_start"]


@njit(inline="always")
def gc_coefficients(st, pr):  # pragma: no cover - compiled
    """The 20 numbers of one golden-car step: ``ST`` row by row (16), then ``PR`` (4)."""
    return (
        st[0, 0], st[0, 1], st[0, 2], st[0, 3],
        st[1, 0], st[1, 1], st[1, 2], st[1, 3],
        st[2, 0], st[2, 1], st[2, 2], st[2, 3],
        st[3, 0], st[3, 1], st[3, 2], st[3, 3],
        pr[0], pr[1], pr[2], pr[3],
    )  # fmt: skip


@njit(inline="always")
def gc_step(c, z0, z1, z2, z3, y, j, k, inv):  # pragma: no cover - compiled
    """One golden-car step ``z <- ST z + PR s`` at slope sample ``j``, ``s = (y[j+k] - y[j]) inv``.

    ``c`` comes from :func:`gc_coefficients`; returns the new state ``(z0, z1, z2, z3)``
    (the rectified slope is ``|z0 - z2|``). Inlined into the calling kernel at compile
    time, so the caller's ``fastmath`` flags apply; the one implementation of the step
    that every IRI and ride kernel uses.
    """
    s = (y[j + k] - y[j]) * inv
    n0 = (c[0] * z0 + c[1] * z1) + (c[2] * z2 + c[3] * z3) + c[16] * s
    n1 = (c[4] * z0 + c[5] * z1) + (c[6] * z2 + c[7] * z3) + c[17] * s
    n2 = (c[8] * z0 + c[9] * z1) + (c[10] * z2 + c[11] * z3) + c[18] * s
    n3 = (c[12] * z0 + c[13] * z1) + (c[14] * z2 + c[15] * z3) + c[19] * s
    return n0, n1, n2, n3


@njit(inline="always")
def steady_start(y, j, k, inv, z):  # pragma: no cover - compiled
    """Set state ``z`` (4,) to the steady state of the constant slope at sample ``j``."""
    s = (y[j + k] - y[j]) * inv
    z[0] = s
    z[1] = 0.0
    z[2] = s
    z[3] = 0.0


@njit(cache=True)
def _advance1(y, k, inv, st, pr, z, p, m):  # pragma: no cover - compiled
    """Advance state ``z`` (4,) over slope samples ``p .. p+m-1``; return sum of rs."""
    c = gc_coefficients(st, pr)
    z0, z1, z2, z3 = z[0], z[1], z[2], z[3]
    acc = 0.0
    for j in range(p, p + m):
        z0, z1, z2, z3 = gc_step(c, z0, z1, z2, z3, y, j, k, inv)
        acc += abs(z0 - z2)
    z[0], z[1], z[2], z[3] = z0, z1, z2, z3
    return acc


LANE_BLOCK = 64  # steps per block of transposed elevations ((64 + k) x 32 lanes ~ 19 KiB)


@njit(cache=True, fastmath={"contract"})
def _advance_lanes(yb, m, nl, k, inv, c, zs, run):  # pragma: no cover - compiled
    """Advance ``nl`` lanes ``m`` steps; lane ``l`` reads elevations ``yb[t, l]``.

    The lane loop is innermost over contiguous arrays (state ``zs`` (4, nl), elevations,
    sums), so LLVM vectorises it (lanes in SIMD registers, no reassociation needed:
    every lane is an independent recursion); ``contract`` lets it fuse multiply-adds.
    The rectified slope of each step is added to ``run[l]``.
    """
    for t in range(m):
        for lane in range(nl):
            s = (yb[t + k, lane] - yb[t, lane]) * inv
            z0 = zs[0, lane]
            z1 = zs[1, lane]
            z2 = zs[2, lane]
            z3 = zs[3, lane]
            n0 = (c[0] * z0 + c[1] * z1) + (c[2] * z2 + c[3] * z3) + c[16] * s
            n1 = (c[4] * z0 + c[5] * z1) + (c[6] * z2 + c[7] * z3) + c[17] * s
            n2 = (c[8] * z0 + c[9] * z1) + (c[10] * z2 + c[11] * z3) + c[18] * s
            n3 = (c[12] * z0 + c[13] * z1) + (c[14] * z2 + c[15] * z3) + c[19] * s
            zs[0, lane] = n0
            zs[1, lane] = n1
            zs[2, lane] = n2
            zs[3, lane] = n3
            run[lane] += abs(n0 - n2)


@njit(cache=True)
def _load_block(y, pos, m, m_prev, k, nl, fresh, yb):  # pragma: no cover - compiled
    """Transpose elevations: ``yb[r, l] = y[pos[l] + r]`` for ``r < m + k``.

    Rows ``r < k`` of lanes not ``fresh`` are the last ``k`` rows of the previous block
    of ``m_prev`` steps (moved, not read again).
    """
    for r in range(k):
        for lane in range(nl):
            yb[r, lane] = yb[r + m_prev, lane]
    for lane in range(nl):
        p = pos[lane]
        r0 = 0 if fresh[lane] else k
        for r in range(r0, m + k):
            yb[r, lane] = y[p + r]
        fresh[lane] = False


@njit(cache=True)
def segment_sums(y, k, inv, st, pr, z_init, edges, cuts, warm):  # pragma: no cover
    """Sum of rectified slope per segment of slope indices ``[edges[i], edges[i+1])``.

    ``cuts`` are the slope indices where lanes start, then the slope count (``[0, n]``
    for one sequential lane, ``L + 1`` entries for ``L`` lanes); ``warm`` is the warm-up
    length in samples. A lane that is done keeps stepping over data it discards until
    every lane is done (lock-step costs a lane nothing extra; see the module docstring).
    """
    n_seg = edges.size - 1
    n_slopes = edges[n_seg]
    sums = np.zeros(n_seg)
    nl = cuts.size - 1
    if nl == 1:
        z = z_init.copy()
        for i in range(n_seg):
            sums[i] = _advance1(y, k, inv, st, pr, z, edges[i], edges[i + 1] - edges[i])
        return sums
    c = gc_coefficients(st, pr)
    pos = np.empty(nl, np.int64)
    seg = np.empty(nl, np.int64)  # segment summed, -1 warm-up, -2 done
    ev = np.empty(nl, np.int64)  # next sample where the lane changes segment
    run = np.zeros(nl)
    zs = np.empty((4, nl))
    zl = np.empty(4)
    yb = np.empty((LANE_BLOCK + k, nl))
    fresh = np.ones(nl, np.bool_)
    m = 0
    for lane in range(nl):
        a = cuts[lane]
        b = a - warm
        if lane == 0 or b <= 0:
            b = 0
            zl[:] = z_init
        else:
            steady_start(y, b, k, inv, zl)
        zs[:, lane] = zl
        pos[lane] = b
        seg[lane] = -1
        ev[lane] = a
    running = nl
    while running > 0:
        for lane in range(nl):  # open the lanes' next segments
            if pos[lane] == ev[lane]:
                g = seg[lane]
                if g >= 0:
                    sums[g] += run[lane]
                if g >= 0 and pos[lane] == cuts[lane + 1]:
                    seg[lane] = -2
                    ev[lane] = -1
                    running -= 1
                else:
                    g = np.searchsorted(edges, pos[lane], side="right") - 1 if g < 0 else g + 1
                    seg[lane] = g
                    ev[lane] = min(edges[g + 1], cuts[lane + 1])
                run[lane] = 0.0
        m_prev = m
        m = LANE_BLOCK
        for lane in range(nl):
            if seg[lane] == -2:
                run[lane] = 0.0
                if pos[lane] + LANE_BLOCK > n_slopes:
                    pos[lane] = 0  # any data in range: the result is discarded
                    fresh[lane] = True
            else:
                m = min(m, ev[lane] - pos[lane])
        if running > 0:
            _load_block(y, pos, m, m_prev, k, nl, fresh, yb)
            _advance_lanes(yb, m, nl, k, inv, c, zs, run)
            for lane in range(nl):
                pos[lane] += m
    return sums


@njit(cache=True)
def rs_series(y, k, inv, st, pr, z_init, out):  # pragma: no cover - compiled
    """Rectified slope of every slope sample into ``out`` (size ``y.size - k``)."""
    c = gc_coefficients(st, pr)
    z0, z1, z2, z3 = z_init[0], z_init[1], z_init[2], z_init[3]
    for j in range(out.size):
        z0, z1, z2, z3 = gc_step(c, z0, z1, z2, z3, y, j, k, inv)
        out[j] = abs(z0 - z2)
    return out


# Lane steps per second of segment_sums by lane count (M/s; 10 M samples at 25 mm, one
# core of the development machine, 2026-12-16, mean of 4 runs on a loaded machine; only
# the ratios matter); 64 lanes measured slower than 32 (364 M/s), so automatic stops at 32
LANE_RATE = {1: 150.0, 2: 175.0, 4: 230.0, 8: 230.0, 16: 405.0, 32: 440.0}
MAX_LANES = 256  # the most lanes lane_cuts (and iri_segments_array) accept


def lane_cuts(edges: np.ndarray, warm: int, lanes: int | None) -> np.ndarray:
    """Slope indices where the kernel's lanes start, then the slope count.

    ``L`` lanes share the work evenly: lane 0 starts at the first slope, every other lane
    ``warm`` samples before its first slope, so each lane steps ``(n + (L-1) warm) / L``
    times. A cut moves to the nearest segment edge when that is within 1/64 of a lane
    (lanes then change segment at the same steps, which keeps the lock-step blocks long;
    segments too long for that are few per lane, so their edges end few blocks).
    """
    n = int(edges[-1])
    count = auto_lanes(n, warm) if lanes is None else int(lanes)
    if count == 1 or n < count * LANE_BLOCK:
        return np.array([0, n], dtype=np.int64)
    per = (n + (count - 1) * warm) / count
    if per > 2 * warm:
        exact = np.arange(1, count) * per - np.arange(count - 1) * warm
    else:  # short profile: lanes whose warm-up would reach the start begin there exactly
        per = n / count
        exact = np.arange(1, count) * per
    near = np.clip(np.searchsorted(edges, exact), 1, edges.size - 1)
    near = np.where(exact - edges[near - 1] < edges[near] - exact, near - 1, near)
    cuts = np.where(np.abs(edges[near] - exact) <= per / 64, edges[near], np.rint(exact))
    cuts = np.concatenate(([0], cuts.astype(np.int64), [n]))
    if np.any(np.diff(cuts) <= 0):
        return np.array([0, n], dtype=np.int64)
    return cuts


def auto_lanes(n: int, warm: int) -> int:
    """The lane count of least modelled time ``(n + (L-1) warm) / rate(L)`` (1 if none wins)."""
    best, best_time = 1, n / LANE_RATE[1]
    for count, rate in LANE_RATE.items():
        if count > 1 and (n + (count - 1) * warm) / count > 2 * warm:
            time = (n + (count - 1) * warm) / rate
            if time < best_time:
                best, best_time = count, time
    return best
