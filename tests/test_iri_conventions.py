"""IRI conventions at common spacings against a loop written from the standards' text.

The reference below uses none of roadvib's IRI code: the golden car constants are typed
in from ASTM E1926 / WTP-46, the discrete model is built with ``scipy.linalg.expm`` and
the recursion is a plain Python loop. Conventions (checked here per segment):

- 250 mm moving average over K = INT(0.25/dx + 0.5) + 1 points (WTP-46), i.e. a base of
  k = K - 1 intervals, ties rounded half up;
- initial state from the slope over the first 11 m (E1926, WTP-46);
- the slope over samples j … j+k counts in the segment of sample j (EN 13036-5), the
  filter state carried over segment boundaries.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.linalg import expm

from roadvib.road import roughness

# golden car per unit sprung mass (ASTM E1926-08 §7, WTP-46 appendix)
K1, K2, C, MU, V = 653.0, 63.3, 6.0, 0.15, 80.0 / 3.6


def reference_segments(y: np.ndarray, dx: float, seg_len: float) -> list[float]:
    """IRI (m/km) per segment of ``seg_len`` written from the standards' text."""
    a = np.array(
        [
            [0.0, 1.0, 0.0, 0.0],
            [-K2, -C, K2, C],
            [0.0, 0.0, 0.0, 1.0],
            [K2 / MU, C / MU, -(K1 + K2) / MU, -C / MU],
        ]
    )
    b = np.array([0.0, 0.0, 0.0, K1 / MU])
    st = expm(a * dx / V)
    pr = np.linalg.solve(a, (st - np.eye(4)) @ b)
    big_k = int(0.25 / dx + 0.5 + 1e-9) + 1  # points of the moving average
    k = max(1, big_k - 1)  # intervals
    i11 = int(11.0 / dx + 0.5)
    s0 = (y[i11] - y[0]) / (i11 * dx)
    z = [s0, 0.0, s0, 0.0]
    per = round(seg_len / dx)  # slopes per segment (seg_len is a whole number of dx here)
    sums: dict[int, float] = {}
    counts: dict[int, int] = {}
    for j in range(y.size - k):
        s = (y[j + k] - y[j]) / (k * dx)
        z = [sum(st[r][c] * z[c] for c in range(4)) + pr[r] * s for r in range(4)]
        m = j // per  # EN 13036-5: the segment of the slope's first sample
        sums[m] = sums.get(m, 0.0) + abs(z[0] - z[2])
        counts[m] = counts.get(m, 0) + 1
    return [1000.0 * sums[m] / counts[m] for m in sorted(sums)]


def road(length: float, dx: float, seed: int) -> np.ndarray:
    """Random road, class B-C like, with a 1 % grade (m)."""
    rng = np.random.default_rng(seed)
    n = round(length / dx) + 1
    x = np.arange(n) * dx
    y = np.zeros(n)
    for lam in (0.4, 0.9, 2.3, 5.7, 13.0, 31.0):
        y += 0.0015 * np.sqrt(lam) * np.sin(2 * np.pi * x / lam + rng.uniform(0, 2 * np.pi))
    return y + 0.01 * x + np.cumsum(rng.normal(0.0, 2e-4 * np.sqrt(dx), n))


@pytest.mark.parametrize(
    ("dx", "k"), [(0.01, 25), (0.025, 10), (0.05, 5), (0.1, 3), (0.25, 1), (1 / 18, 5)]
)
def test_segments_match_reference_loop(dx: float, k: int) -> None:
    length = 200.0 if dx < 0.02 else 400.0
    y = road(length, dx, seed=round(1 / dx))
    want = reference_segments(y, dx, 20.0)
    got, *_ = roughness.iri_segments_array(y, dx, segment_length=20.0)
    assert got.size == len(want)
    np.testing.assert_allclose(got, want, rtol=1e-10)
    assert roughness.rectified_slope(y, dx).size == y.size - k


def test_twenty_metre_segments_hold_l_over_dx_slopes() -> None:
    dx = 0.05  # EN 13036-5 reference profiles: 50 mm, IRI every 20 m
    y = road(100.2, dx, seed=3)  # slopes 0 … 1999 start before 100 m: five full segments
    rs = roughness.rectified_slope(y, dx)
    seg, *_ = roughness.iri_segments_array(y, dx, segment_length=20.0)
    assert seg.size == 5
    np.testing.assert_allclose(seg, 1000 * rs.reshape(5, 400).mean(axis=1), rtol=1e-12)


def test_float_noise_in_dx_does_not_flip_the_base() -> None:
    y = road(300.0, 0.1, seed=4)
    ref = roughness.iri(y, 0.1)
    for noisy in (0.09999999, 0.10000001, 0.0999999):
        assert roughness.iri(y, noisy) == pytest.approx(ref, rel=1e-5)
    st_ref = reference_segments(y, 0.1, 300.0)
    assert ref == pytest.approx(st_ref[0], rel=1e-10)
