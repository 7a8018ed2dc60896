"""IRI (ASTM E1926) against published matrices, closed forms and independent computations."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from scipy import signal

from roadvib.errors import AnalysisError, ParameterError
from roadvib.profile import Profile
from roadvib.road import roughness
from roadvib.standards import astm_e1926 as e1926

PROFILE_1 = Path(__file__).parent.joinpath("data/real/sorel-iri-profile/profile_1.txt")


# ---------------------------------------------------------------- references
def slow_reference_rs(y: np.ndarray, dx: float) -> np.ndarray:
    """Plain E1926 recursion written from the standard, in Python (slow, for checks)."""
    st, pr = e1926.state_transition(dx)
    k = max(1, int(0.25 / dx + 0.5 + 1e-9))  # WTP-46: K = INT(0.25/dx + 0.5) + 1 points
    i11 = min(int(11.0 / dx + 0.5), y.size - 1)
    s0 = (y[i11] - y[0]) / (i11 * dx)
    z = np.array([s0, 0.0, s0, 0.0])
    slope = (y[k:] - y[:-k]) / (k * dx)
    out = np.empty(slope.size)
    for j, s in enumerate(slope):
        z = st @ z + pr * s
        out[j] = abs(z[0] - z[2])
    return out


def lsim_rs(y: np.ndarray, dx: float) -> np.ndarray:
    """Continuous golden car through scipy.signal.lsim with the slope held per interval."""
    a, b = e1926.golden_car_state_space()
    k = max(1, int(0.25 / dx + 0.5 + 1e-9))  # WTP-46: K = INT(0.25/dx + 0.5) + 1 points
    i11 = min(int(11.0 / dx + 0.5), y.size - 1)
    s0 = (y[i11] - y[0]) / (i11 * dx)
    slope = (y[k:] - y[:-k]) / (k * dx)
    c = np.array([[1.0, 0.0, -1.0, 0.0]])
    sys = signal.StateSpace(a, b[:, None], c, np.zeros((1, 1)))
    t = np.arange(slope.size + 1) * dx / e1926.SPEED_M_S
    _, out, _ = signal.lsim(sys, np.append(slope, 0.0), t, X0=[s0, 0.0, s0, 0.0], interp=False)
    return np.abs(out[1:])


def golden_car_relative_frf(omega: np.ndarray) -> np.ndarray:
    """Continuous FRF from road slope to relative slope z_s - z_u (per rad/s)."""
    a, b = e1926.golden_car_state_space()
    return np.array(
        [np.linalg.solve(1j * w * np.eye(4) - a, b) @ np.array([1, 0, -1, 0]) for w in omega]
    )


def iso_road(gd_n0: float, length: float, dx: float, seed: int) -> np.ndarray:
    """Tiny random-phase ISO 8608 road (w = 2) for tests, 0.01 … Nyquist cycles/m."""
    rng = np.random.default_rng(seed)
    n = round(length / dx)
    freqs = np.fft.rfftfreq(n, dx)
    dn = freqs[1]
    amp = np.zeros(freqs.size)
    band = freqs >= 0.01
    amp[band] = np.sqrt(2.0 * gd_n0 * (freqs[band] / 0.1) ** -2.0 * dn)
    phase = rng.uniform(0.0, 2.0 * np.pi, freqs.size)
    spec = 0.5 * n * amp * np.exp(1j * phase)
    return np.fft.irfft(spec, n)


# ---------------------------------------------------------------- published values
def test_state_transition_reproduces_wtp46_for_quarter_metre() -> None:
    st, pr = e1926.state_transition(0.25)
    np.testing.assert_allclose(st, e1926.WTP46_ST, rtol=2e-5, atol=1e-9)
    np.testing.assert_allclose(pr, e1926.WTP46_PR, rtol=2e-5)


def test_moving_average_base_rounds_to_whole_intervals() -> None:
    assert e1926.moving_average_samples(0.25) == 1
    assert e1926.moving_average_samples(0.3) == 1
    assert e1926.moving_average_samples(0.025) == 10
    assert e1926.moving_average_samples(0.03) == 8  # 0.24 m base
    assert e1926.moving_average_samples(0.01) == 25
    # WTP-46 rounds ties half up: K = INT(0.25/dx + 0.5) + 1 points (was round-half-even)
    assert e1926.moving_average_samples(0.1) == 3  # 0.3 m base
    assert e1926.moving_average_samples(0.0999999) == 3
    assert e1926.moving_average_samples(0.10000001) == 3
    assert e1926.moving_average_samples(1 / 18) == 5
    assert e1926.moving_average_samples(0.25 / 4.5 * (1 + 1e-8)) == 5
    assert e1926.moving_average_samples(0.6) == 1


# ---------------------------------------------------------------- exact properties
def test_constant_grade_gives_zero() -> None:
    x = np.arange(0.0, 400.0, 0.1)
    r = roughness.iri_segments_array(0.031 * x - 2.0, 0.1)
    assert np.all(np.abs(r[0]) < 1e-12)
    assert abs(r[3]) < 1e-12


def test_offset_invariance_and_linearity() -> None:
    y = iso_road(64e-6, 600.0, 0.05, seed=3)
    base = roughness.iri(y, 0.05)
    assert roughness.iri(y + 250.0, 0.05) == pytest.approx(base, rel=1e-9)
    assert roughness.iri(3.5 * y, 0.05) == pytest.approx(3.5 * base, rel=1e-12)


@pytest.mark.parametrize("periods", [3, 7, 13, 41, 197])  # 100 m / periods = wavelength
def test_sinusoid_matches_closed_form(periods: int) -> None:
    dx, a = 0.01, 2e-3
    lam = 100.0 / periods
    x = np.arange(0.0, 1000.0 + dx / 2, dx)
    y = a * np.sin(2 * np.pi * x / lam + 0.3)
    seg, start, _, _ = roughness.iri_segments_array(y, dx, segment_length=100.0)
    steady = seg[(start >= 500.0) & (start < 900.0)]  # transient gone, whole periods
    k = 25
    slope_amp = a * 2 * np.pi / lam * abs(np.sinc(k * dx / lam))
    # continuous golden car FRF with the moving average (closed form)
    h_cont = abs(golden_car_relative_frf(np.array([2 * np.pi * e1926.SPEED_M_S / lam]))[0])
    closed = 1000.0 * 2.0 / np.pi * h_cont * slope_amp
    np.testing.assert_allclose(steady, closed, rtol=2e-3)
    # exact discrete FRF of the same recursion (slope held per interval)
    st, pr = e1926.state_transition(dx)
    om = 2 * np.pi * dx / lam
    zz = np.linalg.solve(np.eye(4) - st * np.exp(-1j * om), pr)
    exact = 1000.0 * 2.0 / np.pi * abs(zz[0] - zz[2]) * slope_amp
    np.testing.assert_allclose(steady, exact, rtol=1e-7)


# ---------------------------------------------------------------- independent computations
def test_real_profile_matches_lsim_and_slow_recursion() -> None:
    data = np.loadtxt(PROFILE_1)
    x, y = data[:, 0], data[:, 1]
    dx = 0.25
    assert np.allclose(np.diff(x), dx)
    ref_slow = slow_reference_rs(y, dx)
    ref_lsim = lsim_rs(y, dx)
    np.testing.assert_allclose(ref_lsim, ref_slow, rtol=1e-8, atol=1e-12)
    overall = roughness.iri(y, dx)
    assert overall == pytest.approx(1000 * ref_slow.mean(), rel=1e-12)
    assert overall == pytest.approx(1000 * ref_lsim.mean(), rel=1e-9)
    np.testing.assert_allclose(roughness.rectified_slope(y, dx), ref_slow, rtol=1e-11, atol=1e-16)
    # segments of 100 m: slope j (interval j..j+1) belongs to [100 m, 200 m) etc.
    seg, start, end, _ = roughness.iri_segments_array(y, dx, segment_length=100.0)
    np.testing.assert_allclose(start, [0, 100, 200, 300, 400, 500])
    np.testing.assert_allclose(end, [100, 200, 300, 400, 500, 544])
    want = [1000 * ref_slow[i * 400 : (i + 1) * 400].mean() for i in range(6)]
    np.testing.assert_allclose(seg, want, rtol=1e-12)
    assert overall == pytest.approx(3.3355, abs=5e-5)


def test_four_lanes_match_plain_recursion_per_segment() -> None:
    dx = 0.25
    y = iso_road(256e-6, 8000.25, dx, seed=11) + 0.01 * np.arange(32001) * dx
    ref = slow_reference_rs(y, dx)
    seg4, *_ = roughness.iri_segments_array(y, dx, segment_length=100.0, lanes=4)
    seg1, *_ = roughness.iri_segments_array(y, dx, segment_length=100.0, lanes=1)
    want = 1000 * ref.reshape(-1, 400).mean(axis=1)
    np.testing.assert_allclose(seg1, want, rtol=1e-12)
    np.testing.assert_allclose(seg4, want, rtol=1e-12)


@pytest.mark.parametrize("lanes", [2, 3, 8, 32, 64])
def test_simd_lanes_match_one_lane_on_any_length(lanes: int) -> None:
    # short profiles (lanes start at the first sample), lengths not divisible by the lane
    # count or the 64-step block, segments shorter and longer than a lane, 0.1 mi edges
    rng = np.random.default_rng(20240 + lanes)
    dx = 0.25
    for n in (12, 777, 4001, 5003, 40001, 123457, 250001):
        y = np.cumsum(np.cumsum(rng.standard_normal(n)) * 1e-4) * dx + 0.02 * dx * np.arange(n)
        for seg_len in (7.0, 100.0, 160.9344, 5000.0):
            one = roughness.iri_segments_array(y, dx, segment_length=seg_len, lanes=1)
            got = roughness.iri_segments_array(y, dx, segment_length=seg_len, lanes=lanes)
            np.testing.assert_allclose(got[0], one[0], rtol=1e-12, atol=0)
            assert got[3] == pytest.approx(one[3], rel=1e-12)
            np.testing.assert_array_equal(got[1], one[1])
    # a slope base of ten samples (25 mm) and a profile long enough for every lane's warm-up
    y = iso_road(256e-6, 30000.0, 0.025, seed=4)
    seq = roughness.iri_segments_array(y, 0.025, lanes=1)[0]
    np.testing.assert_allclose(roughness.iri_segments_array(y, 0.025, lanes=lanes)[0], seq,
                               rtol=1e-12, atol=0)


def test_lanes_cut_the_work_evenly() -> None:
    from roadvib.road._iri_kernels import lane_cuts

    dx = 0.025
    _, _, warm = roughness._discrete(dx)
    n = 10_000_000
    edges = roughness._segment_edges(n, dx, 100.0)
    cuts = lane_cuts(edges, warm, None)
    count = cuts.size - 1
    assert count in (16, 32) and cuts[0] == 0 and cuts[-1] == n
    assert np.all(np.isin(cuts, edges))  # 100 m segments: every lane starts at an edge
    steps = np.diff(cuts) + np.r_[0, np.full(count - 1, warm)]
    assert steps.max() - steps.min() <= 4000  # within one segment of 4000 samples
    # 5 km segments (200,000 samples) are too long to cut at: lanes cut inside them
    long = roughness._segment_edges(n, dx, 5000.0)
    cuts = lane_cuts(long, warm, 32)
    steps = np.diff(cuts) + np.r_[0, np.full(31, warm)]
    assert steps.max() - steps.min() <= steps.mean() / 32 + 1
    assert not np.all(np.isin(cuts[1:-1], long))
    assert lane_cuts(edges[:11], warm, None).size == 2  # 1 km: one lane
    assert lane_cuts(edges[:11], warm, 8).size == 9  # asked for: eight lanes


def test_non_finite_elevation_raises_with_lanes() -> None:
    y = iso_road(64e-6, 2000.0, 0.25, seed=3)
    for bad in (np.nan, np.inf):
        z = y.copy()
        z[5000] = bad
        with pytest.raises(ParameterError, match="sample 5000"):
            roughness.iri_segments_array(z, 0.25, lanes=8)
        with pytest.raises(ParameterError, match="sample 5000"):
            roughness.iri(z, 0.25)


def test_segments_carry_state_and_any_length() -> None:
    dx = 0.05
    y = iso_road(64e-6, 1000.0, dx, seed=5)
    rs = roughness.rectified_slope(y, dx)
    L = 0.1 * 1609.344  # 0.1 mi
    seg, start, end, overall = roughness.iri_segments_array(y, dx, segment_length=L)
    # EN 13036-5: slope j (samples j … j+k) counts in the segment of sample j
    idx = np.floor(np.arange(rs.size) * dx / L).astype(int)
    want = [1000 * rs[idx == i].mean() for i in range(seg.size)]
    np.testing.assert_allclose(seg, want, rtol=1e-12)
    assert overall == pytest.approx(1000 * rs.mean(), rel=1e-12)
    assert end[-1] == pytest.approx((y.size - 1) * dx)
    assert seg.size == 7 and np.allclose(np.diff(start), L)


# ---------------------------------------------------------------- ISO 8608 roads
@pytest.mark.parametrize(("gd_n0", "seed"), [(16e-6, 1), (256e-6, 2), (4096e-6, 3)])
def test_iso_roads_follow_spectral_prediction(gd_n0: float, seed: int) -> None:
    dx = 0.1
    y = iso_road(gd_n0, 20000.0, dx, seed)
    got = roughness.iri(y, dx)
    # spectral prediction: mean |x| = sqrt(2/pi) sigma, slope PSD (2 pi n)^2 Gd(n)
    n = np.linspace(0.01, 5.0, 20000)
    h = golden_car_relative_frf(2 * np.pi * e1926.SPEED_M_S * n)
    slope_psd = (2 * np.pi * 0.1) ** 2 * gd_n0 * np.sinc(2 * dx * n) ** 2
    predicted = 1000 * np.sqrt(2 / np.pi) * np.sqrt(np.trapezoid(np.abs(h) ** 2 * slope_psd, n))
    assert got == pytest.approx(predicted, rel=0.05)
    assert got == pytest.approx(0.543 * np.sqrt(gd_n0 / 1e-6), rel=0.06)


# ---------------------------------------------------------------- profile wrappers
def test_profile_wrapper_mri_hri() -> None:
    dx = 0.25
    left = iso_road(64e-6, 1000.0, dx, seed=7)
    right = iso_road(64e-6, 1000.0, dx, seed=8)
    p = Profile.from_arrays(np.vstack([left, right]), dx, start=1000.0)
    r = roughness.iri_segments(p, half_car=True)
    assert r.track_names == ("left", "right")
    np.testing.assert_allclose(r.start_m, 1000 + 100 * np.arange(10))
    assert not r.partial[:-1].any() and r.partial[-1]  # 999.75 m long
    np.testing.assert_allclose(r.track("left"), roughness.iri_segments_array(left, dx)[0])
    np.testing.assert_allclose(r.mri_m_per_km, r.iri_m_per_km.mean(axis=0))
    hri = roughness.iri_segments_array(0.5 * (left + right), dx)
    np.testing.assert_allclose(r.hri_m_per_km, hri[0])
    assert r.hri_overall_m_per_km < r.mri_overall_m_per_km  # averaging tracks smooths
    np.testing.assert_allclose(r.in_per_mi(), r.iri_m_per_km * 63.36, rtol=1e-12)
    same = roughness.iri_segments(Profile.from_arrays(np.vstack([left, left]), dx), half_car=True)
    np.testing.assert_allclose(same.hri_m_per_km, same.iri_m_per_km[0], rtol=1e-12)


def test_continuous_iri_is_window_mean_of_rectified_slope() -> None:
    dx = 0.25
    y = iso_road(256e-6, 500.0, dx, seed=9)
    pos, val = roughness.continuous_iri_array(y, dx, window=25.0)
    rs = roughness.rectified_slope(y, dx)
    assert val.size == rs.size - 100 + 1
    assert val[37] == pytest.approx(1000 * rs[37:137].mean(), rel=1e-12)
    assert pos[0] == pytest.approx(12.5)  # slopes 0..99 span 0 … 25 m
    p = Profile.from_arrays(y, dx, start=10.0)
    pos2, val2 = roughness.continuous_iri(p, window=25.0)
    np.testing.assert_allclose(pos2, pos + 10.0)
    np.testing.assert_allclose(val2, val)


def test_classification_fhwa_and_user_table() -> None:
    lab = roughness.classify_iri(np.array([0.9, 1.5, 2.69, 2.7, 2.71, np.nan]))
    assert lab.tolist() == ["good", "fair", "fair", "fair", "poor", ""]
    table = [(1.0, "very good"), (2.0, "ok"), (np.inf, "bad")]
    assert roughness.classify_iri([1.0, 1.01, 5.0], table).tolist() == ["very good", "ok", "bad"]
    with pytest.raises(ParameterError):
        roughness.classify_iri([1.0], [(2.0, "a"), (1.0, "b")])


def test_bad_input_raises_named_errors() -> None:
    with pytest.raises(AnalysisError):
        roughness.iri(np.zeros(2), 0.25)
    with pytest.raises(ParameterError, match="elevation"):
        roughness.iri(np.array([0.0, np.nan, 0.0, 0.0]), 0.25)
    with pytest.raises(ParameterError, match="dx"):
        roughness.iri(np.zeros(10), -1.0)
    with pytest.raises(ParameterError, match="segment_length"):
        roughness.iri_segments_array(np.zeros(100), 0.25, segment_length=0.0)
    for lanes in (0, 257, 2.0, True):
        with pytest.raises(ParameterError, match="lanes"):
            roughness.iri_segments_array(np.zeros(100), 0.25, lanes=lanes)  # type: ignore[arg-type]
