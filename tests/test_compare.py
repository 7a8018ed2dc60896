"""Profile comparison by cross-correlation of IRI-filtered profiles (roadvib.profilometer.compare)."""

from __future__ import annotations

import numpy as np
import pytest

from roadvib.errors import ParameterError
from roadvib.profile import Profile
from roadvib.profile.generate import iso8608_profile
from roadvib.profilometer.compare import (
    R56_ACCURACY_MIN,
    compare_runs,
    cross_correlate,
    filtered_run,
)
from roadvib.road.roughness import iri_filtered_slope, rectified_slope

DX = 0.025
ROAD = iso8608_profile(460.0, DX, iso_class="B", seed=11)


def _run(shift_m: float = 0.0, noise_m: float = 0.0, scale: float = 1.0, seed: int = 0,
         length: float = 400.0, gain: float = 1.0) -> Profile:
    """A 'measurement' of ROAD starting ``shift_m`` further on, read with a distance scale
    error, white noise and a gain; its own chainage starts at 0."""
    x = 20.0 + shift_m + np.arange(round(length / DX) + 1) * DX * scale
    z = gain * np.interp(x, ROAD.distance, ROAD.elevation[0])
    z = z + np.random.default_rng(seed).normal(0.0, noise_m, z.size) if noise_m else z
    return Profile.from_arrays(z, DX, name=f"run{seed}")


def test_filtered_slope_is_the_signed_rectified_slope():
    for dx in (0.01, 0.05, 0.25):
        z = iso8608_profile(200.0, dx, iso_class="C", seed=2).elevation[0]
        f, rs = iri_filtered_slope(z, dx), rectified_slope(z, dx)
        np.testing.assert_allclose(np.abs(f), rs, rtol=0, atol=1e-11 * rs.max())
        assert np.any(f < 0) and np.any(f > 0)


def test_identical_runs_agree_perfectly_at_zero_offset():
    c = cross_correlate(_run(), _run())
    assert c.correlation == pytest.approx(1.0, abs=1e-12)
    assert c.offset_m == pytest.approx(0.0, abs=1e-9)
    assert c.gain == pytest.approx(1.0)


@pytest.mark.parametrize("shift", [-3.7, 0.5, 6.25])
def test_found_offset_is_the_imposed_one(shift):
    # the run starts `shift` further along the road: a feature at reference chainage x
    # is at x - shift in the run
    c = cross_correlate(_run(), _run(shift, noise_m=2e-4, seed=3))
    assert c.offset_m == pytest.approx(-shift, abs=DX / 5)
    assert c.correlation > 0.9


def test_correlation_falls_with_noise_and_with_a_scale_error():
    ref = _run()
    noisy = [cross_correlate(ref, _run(noise_m=s, seed=5)).correlation for s in (1e-4, 1e-3, 3e-3)]
    assert noisy[0] > noisy[1] > noisy[2]
    assert noisy[0] > 0.99 and noisy[2] < R56_ACCURACY_MIN
    scaled = [cross_correlate(ref, _run(scale=s)).correlation for s in (1.0, 1.0005, 1.002)]
    assert scaled[0] == pytest.approx(1.0, abs=1e-12) and scaled[0] > scaled[1] > scaled[2]


def test_a_gain_error_is_penalised_by_the_std_ratio():
    # closed form: q = g p gives pearson 1 and rating sum(pq)/max(sum p², sum q²) = 1/g
    c = cross_correlate(_run(), _run(gain=1.25))
    assert c.pearson == pytest.approx(1.0, abs=1e-12)
    assert c.correlation == pytest.approx(1 / 1.25, rel=1e-12)
    assert c.gain == pytest.approx(1.25, rel=1e-12)


def test_fft_curve_matches_a_direct_sum():
    a, b = _run(length=60.0), _run(1.0, noise_m=3e-4, seed=7, length=50.0)
    c = cross_correlate(a, b, max_offset_m=4.0)
    _, p = filtered_run(a)
    _, q = filtered_run(b)
    for idx in (0, 17, c.curve.size // 2, c.curve.size - 1):
        lag = round(c.offsets_m[idx] / DX)
        i = np.arange(max(0, -lag), min(p.size, q.size - lag))
        pp, qq = p[i], q[i + lag]
        direct = np.sum(pp * qq) / max(np.sum(pp * pp), np.sum(qq * qq))
        assert c.curve[idx] == pytest.approx(direct, rel=1e-9, abs=1e-12)


def test_repeatability_and_accuracy_are_means_of_the_pairs():
    runs = [_run(0.3 * k, noise_m=2e-4, seed=k) for k in range(3)]
    ref = _run(noise_m=5e-5, seed=9)
    r = compare_runs(runs, reference=ref)
    pairs = [cross_correlate(runs[i], runs[j]).correlation for i, j in ((0, 1), (0, 2), (1, 2))]
    assert r.repeatability == pytest.approx(np.mean(pairs), rel=1e-12)
    acc = [cross_correlate(ref, x).correlation for x in runs]
    assert r.accuracy == pytest.approx(np.mean(acc), rel=1e-12)
    np.testing.assert_allclose(r.accuracy_offsets_m, [0.0, -0.3, -0.6], atol=DX / 5)
    np.testing.assert_allclose(r.pair_gains * r.pair_gains.T, 1.0, rtol=1e-12)
    assert r.accuracy_gains is not None and np.all(np.abs(r.accuracy_gains - 1) < 0.01)
    assert r.passed and r.repeatability_passed and r.accuracy_passed
    d = r.to_dict()
    assert d["passed"] is True and len(d["pairs"]) == 3 and d["runs"][1]["accuracy"] == acc[1]
    assert list(r.to_frame()["name"]) == ["run0", "run1", "run2"]
    assert "repeatability=" in repr(r) and "passed" in repr(r)
    fig = r.plot()
    assert fig.axes and len(fig.axes[0].lines) == 4


def test_noisy_runs_fail_the_r56_thresholds():
    r = compare_runs([_run(noise_m=3e-3, seed=k) for k in range(3)])
    assert r.repeatability is not None and r.repeatability < 0.92
    assert r.repeatability_passed is False and not r.passed and r.accuracy is None


def test_bad_input():
    with pytest.raises(ParameterError, match="two runs"):
        compare_runs([_run()])
    other = _run().resample(0.05)
    with pytest.raises(ParameterError, match="resample"):
        compare_runs([_run(), other])
