"""Reconstruction of the road from chord readings (roadvib.profilometer.reconstruct)."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.fft as sfft

from roadvib.errors import AnalysisError, ParameterError
from roadvib.profile import Profile
from roadvib.profilometer.measurement import ChordDevice, measure
from roadvib.profilometer.reconstruct import Band, InverseFilter, band_error, reconstruct

DX = 0.01


def iso_road(n: int, dx: float, *, gd_n0: float, shortest: float, longest: float, seed: int) -> np.ndarray:
    """Random-phase ISO 8608 road (w = 2), periodic over n samples, waves in [shortest, longest] m.

    Each FFT bin gets the amplitude whose expected power matches the one-sided PSD
    ``Gd(n) = gd_n0 (n/0.1)^-2``: E|Y_k|² = n·Gd/(2·dx) for an unnormalised DFT.
    """
    rng = np.random.default_rng(seed)
    f = sfft.rfftfreq(n, dx)
    keep = (f >= 1 / longest) & (f <= 1 / shortest)
    amp = np.zeros(f.size)
    amp[keep] = np.sqrt(gd_n0 * (f[keep] / 0.1) ** -2 * n / (2 * dx))
    return sfft.irfft(amp * np.exp(2j * np.pi * rng.random(f.size)), n)



def round_trip(dev: ChordDevice, *, noise: float, seed: int, length_m: float = 9000.0, **kw):
    """Road = waves 0.05–400 m (the comparison reference) + 400–2000 m waves (unobservable,
    still in the readings). Returns (reference, reconstruction) on the valid range."""
    n = round(length_m / DX)
    keep = iso_road(n, DX, gd_n0=16e-6, shortest=0.05, longest=400.0, seed=seed)
    long = iso_road(n, DX, gd_n0=16e-6, shortest=400.0, longest=2000.0, seed=seed + 100)
    road = Profile.from_arrays(keep + long, DX)
    readings = measure(road, dev, noise=noise, seed=seed + 1)
    rec = reconstruct(readings, dev, noise=max(noise, 1e-6), **kw)
    i0 = round((readings.start - road.start) / DX)
    ref = keep[i0 : i0 + readings.n_samples]
    e = round(rec.edge_m / DX)
    return ref[e:-e], rec.profile.track(0)[e:-e], rec


@pytest.mark.parametrize("dev", [ChordDevice.symmetric(1.0), ChordDevice.three_wheel(-0.5, 1.5)],
                         ids=["sym1m", "asym-0.5+1.5"])
def test_round_trip_band_errors(dev: ChordDevice) -> None:
    ref, est, rec = round_trip(dev, noise=1e-5, seed=3)
    e_2_100 = band_error(ref, est, DX, (2.0, 100.0), segment_m=1600.0)
    e_30_100 = band_error(ref, est, DX, (30.0, 100.0), segment_m=1600.0)
    e_2_30 = band_error(ref, est, DX, (2.0, 30.0), segment_m=1600.0)
    assert e_2_100 < 0.03
    assert e_30_100 < 0.03
    assert e_2_30 < 0.01
    # offset and grade: not observable, reported, and zero in the result
    assert "not observable" in rec.to_dict()["unobservable"]
    assert abs(np.mean(rec.profile.track(0))) < 5e-3


def test_noise_prediction_matches_simulation() -> None:
    """Pure white noise through the inverse: output RMS = σ·sqrt(Σ fir²) (a second method:
    Parseval on the designed FIR vs the simulated output)."""
    dev = ChordDevice.symmetric(1.0)
    filt = InverseFilter.design(dev, DX, band=Band(0.2, 50.0), noise=1e-5)
    x = np.random.default_rng(0).normal(0, 1e-5, 200_000)
    y = filt.apply(x)
    mid = y[filt.half : -filt.half] if y.size > 2 * filt.half else y
    assert np.std(mid) == pytest.approx(1e-5 * filt.noise_gain(), rel=0.05)


def test_overlap_save_equals_direct_convolution() -> None:
    dev = ChordDevice.three_wheel(-0.5, 1.5)
    filt = InverseFilter.design(dev, 0.05, band=Band(0.2, 20.0), noise=1e-5)
    x = np.random.default_rng(1).normal(size=30_000)
    a = filt.apply(x, chunk=filt.fir.size + 1000)  # many small blocks
    b = filt.apply(x)  # default block
    c = filt.half
    xp = np.concatenate([x[1 : c + 1][::-1], x, x[-c - 1 : -1][::-1]])  # even reflection
    direct = np.convolve(xp, filt.fir, mode="valid")
    np.testing.assert_allclose(a, direct, atol=1e-9 * np.abs(direct).max())
    np.testing.assert_allclose(b, direct, atol=1e-9 * np.abs(direct).max())


def test_fir_response_is_the_designed_inverse() -> None:
    dev = ChordDevice.symmetric(1.0)
    filt = InverseFilter.design(dev, 0.02, band=Band(0.2, 100.0), noise=1e-5)
    wl = np.array([0.3, 0.7, 2.0, 10.0, 30.0, 60.0, 90.0])
    t = filt.response(1 / wl) * dev.at_wavelength(wl)
    np.testing.assert_allclose(t, filt.recovery(wl), atol=2e-3)
    assert np.all(np.abs(t[2:] - 1) < 2e-3)
    # far outside the band nothing passes
    far = np.array([1000.0, 3000.0])
    assert np.all(np.abs(filt.response(1 / far) * dev.at_wavelength(far)) < 1e-3)


def test_zeros_reported_as_stop_bands() -> None:
    dev = ChordDevice.symmetric(1.0)
    filt = InverseFilter.design(dev, DX, band=Band(0.2, 100.0), noise=1e-5)
    sb = filt.stop_bands()
    assert [round(s[0], 6) for s in sb] == [1.0, 0.5, 0.333333, 0.25, 0.2]
    for z, lo, hi in sb:
        assert lo < z < hi
        assert filt.recovery(lo * 0.999) > 0.4 or lo < 0.21
    assert filt.recovery(1.0) == pytest.approx(0.0, abs=1e-12)


def test_error_grows_with_noise_and_regularisation() -> None:
    dev = ChordDevice.symmetric(1.0)
    errs = []
    for noise in (1e-5, 1e-4):
        ref, est, _ = round_trip(dev, noise=noise, seed=4, length_m=5000.0, max_wavelength=50.0)
        errs.append(band_error(ref, est, DX, (2.0, 50.0), segment_m=800.0))
    assert errs[0] < errs[1]
    # Tikhonov with a 100x larger epsilon than the default biases the long waves down
    ref, est, rec = round_trip(dev, noise=1e-5, seed=4, length_m=5000.0, max_wavelength=50.0,
                               method="tikhonov")
    eps = rec.filter.epsilon
    ref2, est2, _ = round_trip(dev, noise=1e-5, seed=4, length_m=5000.0, max_wavelength=50.0,
                               method="tikhonov", epsilon=100 * eps)
    assert band_error(ref2, est2, DX, (20.0, 50.0), segment_m=800.0) > band_error(ref, est, DX, (20.0, 50.0), segment_m=800.0)


def test_resample_half_metre() -> None:
    dev = ChordDevice.symmetric(1.0)
    n = round(1000 / 0.05)
    road = Profile.from_arrays(iso_road(n, 0.05, gd_n0=64e-6, shortest=0.2, longest=200, seed=2), 0.05)
    r = measure(road, dev)
    rec = reconstruct(r, dev, max_wavelength=50.0, resample=0.5)
    assert rec.profile.dx == 0.5
    assert rec.filter.band.min_wavelength == pytest.approx(1.25)
    assert "anti-aliased" in rec.resample
    avg = reconstruct(r, dev, max_wavelength=50.0, resample=0.5, resample_method="average")
    assert avg.profile.dx == 0.5


def test_errors() -> None:
    dev = ChordDevice.symmetric(1.0)
    z = np.zeros(100_000)
    z[5000:5010] = np.nan
    with pytest.raises(ParameterError, match="missing"):
        reconstruct(Profile.from_arrays(z, DX), dev)
    with pytest.raises(AnalysisError, match="needs a record"):
        reconstruct(Profile.from_arrays(np.zeros(10_000), DX), dev, max_wavelength=100.0)
    with pytest.raises(ParameterError, match="Nyquist"):
        reconstruct(Profile.from_arrays(np.zeros(10_000), 0.25), dev, max_wavelength=10.0)
    with pytest.raises(ParameterError, match="noise"):
        reconstruct(Profile.from_arrays(np.zeros(100_000), DX), dev, noise=0.0, max_wavelength=10.0)
    with pytest.raises(ParameterError, match="band"):
        Band(10.0, 5.0)
