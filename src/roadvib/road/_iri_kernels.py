"""Numba kernels of the IRI golden-car recursion (private; see :mod:`roadvib.road.roughness`).

Every kernel runs the exact discrete golden car of ASTM E1926 over the smoothed slope
``s[j] = (y[j+k] - y[j]) * inv_base`` computed on the fly from the elevations ``y``
(no slope or output array is built):

    z[j] = ST z[j-1] + PR s[j],   rs[j] = |z_0[j] - z_2[j]|

:func:`segment_sums` returns the sum of ``rs`` over each segment of slope indices
``[edges[i], edges[i+1])``. It splits the profile into four lanes at segment edges and
advances the four lanes in lock step (four independent recursions the CPU overlaps).
Each lane but the first starts ``warm`` samples before its first segment from the
steady state of the local slope; the golden car forgets its initial state like
``||ST^warm||``, which the caller makes smaller than 1e-18, so the lanes reproduce a
single sequential recursion to round-off. The lock-step kernel lets LLVM fuse
multiply-adds (``fastmath={"contract"}``, nothing else): results can differ from the
sequential kernel in the last bits (~1e-16 relative), never more.
"""

from __future__ import annotations

import numpy as np
from numba import njit

__all__ = ["gc_coefficients", "gc_step", "rs_series", "segment_sums", "steady_start"]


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


@njit(cache=True, fastmath={"contract"})
def _advance4(y, k, inv, st, pr, zz, pos, m, run):  # pragma: no cover - compiled
    """Advance four lanes ``zz[c]`` by ``m`` samples from ``pos[c]``; add sums to ``run``."""
    c = gc_coefficients(st, pr)
    a0, b0, c0, d0 = zz[0, 0], zz[0, 1], zz[0, 2], zz[0, 3]
    a1, b1, c1, d1 = zz[1, 0], zz[1, 1], zz[1, 2], zz[1, 3]
    a2, b2, c2, d2 = zz[2, 0], zz[2, 1], zz[2, 2], zz[2, 3]
    a3, b3, c3, d3 = zz[3, 0], zz[3, 1], zz[3, 2], zz[3, 3]
    q0, q1, q2, q3 = pos[0], pos[1], pos[2], pos[3]
    r0 = 0.0
    r1 = 0.0
    r2 = 0.0
    r3 = 0.0
    for t in range(m):
        a0, b0, c0, d0 = gc_step(c, a0, b0, c0, d0, y, q0 + t, k, inv)
        a1, b1, c1, d1 = gc_step(c, a1, b1, c1, d1, y, q1 + t, k, inv)
        a2, b2, c2, d2 = gc_step(c, a2, b2, c2, d2, y, q2 + t, k, inv)
        a3, b3, c3, d3 = gc_step(c, a3, b3, c3, d3, y, q3 + t, k, inv)
        r0 += abs(a0 - c0)
        r1 += abs(a1 - c1)
        r2 += abs(a2 - c2)
        r3 += abs(a3 - c3)
    zz[0, 0], zz[0, 1], zz[0, 2], zz[0, 3] = a0, b0, c0, d0
    zz[1, 0], zz[1, 1], zz[1, 2], zz[1, 3] = a1, b1, c1, d1
    zz[2, 0], zz[2, 1], zz[2, 2], zz[2, 3] = a2, b2, c2, d2
    zz[3, 0], zz[3, 1], zz[3, 2], zz[3, 3] = a3, b3, c3, d3
    run[0] += r0
    run[1] += r1
    run[2] += r2
    run[3] += r3


@njit(cache=True)
def segment_sums(y, k, inv, st, pr, z_init, edges, lane_seg, warm):  # pragma: no cover
    """Sum of rectified slope per segment of slope indices ``[edges[i], edges[i+1])``.

    ``lane_seg`` holds the segment indices where lanes start (``[0, S]`` for one
    lane, five entries for four lanes); ``warm`` is the warm-up length in samples.
    """
    n_seg = edges.size - 1
    sums = np.zeros(n_seg + 1)  # last entry collects the discarded warm-up
    if lane_seg.size != 5:
        z = z_init.copy()
        for i in range(n_seg):
            sums[i] = _advance1(y, k, inv, st, pr, z, edges[i], edges[i + 1] - edges[i])
        return sums[:n_seg]
    pos = np.empty(4, np.int64)
    seg = np.empty(4, np.int64)
    ev = np.empty(4, np.int64)
    run = np.zeros(4)
    zz = np.empty((4, 4))
    for c in range(4):
        a = edges[lane_seg[c]]
        b = a - warm
        if c == 0 or b <= 0:
            b = 0
            zz[c, :] = z_init
        else:
            steady_start(y, b, k, inv, zz[c])
        pos[c] = b
        if b < a:
            seg[c] = -1
            ev[c] = a
        else:
            seg[c] = lane_seg[c]
            ev[c] = edges[seg[c] + 1]
    finished = False
    while not finished:
        m = ev[0] - pos[0]
        for c in range(1, 4):
            m = min(m, ev[c] - pos[c])
        if m > 0:
            _advance4(y, k, inv, st, pr, zz, pos, m, run)
            for c in range(4):
                pos[c] += m
        for c in range(4):
            if pos[c] == ev[c] and seg[c] < lane_seg[c + 1]:
                idx = seg[c] if seg[c] >= 0 else n_seg
                sums[idx] += run[c]
                run[c] = 0.0
                seg[c] = lane_seg[c] if seg[c] < 0 else seg[c] + 1
                if seg[c] >= lane_seg[c + 1]:
                    finished = True
                else:
                    ev[c] = edges[seg[c] + 1]
    for c in range(4):
        z = zz[c].copy()
        while seg[c] < lane_seg[c + 1]:
            run[c] += _advance1(y, k, inv, st, pr, z, pos[c], ev[c] - pos[c])
            pos[c] = ev[c]
            idx = seg[c] if seg[c] >= 0 else n_seg
            sums[idx] += run[c]
            run[c] = 0.0
            seg[c] = lane_seg[c] if seg[c] < 0 else seg[c] + 1
            if seg[c] < lane_seg[c + 1]:
                ev[c] = edges[seg[c] + 1]
    return sums[:n_seg]


@njit(cache=True)
def rs_series(y, k, inv, st, pr, z_init, out):  # pragma: no cover - compiled
    """Rectified slope of every slope sample into ``out`` (size ``y.size - k``)."""
    c = gc_coefficients(st, pr)
    z0, z1, z2, z3 = z_init[0], z_init[1], z_init[2], z_init[3]
    for j in range(out.size):
        z0, z1, z2, z3 = gc_step(c, z0, z1, z2, z3, y, j, k, inv)
        out[j] = abs(z0 - z2)
    return out
