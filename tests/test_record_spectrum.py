"""The response on a measured profile uses the whole record, holds still with the band and
agrees with the time-domain simulation (which starts riding on the road, no jolt)."""

from __future__ import annotations

from importlib.resources import files

import numpy as np
import pytest

from roadvib.io import read_profile
from roadvib.profile import Profile
from roadvib.profile.generate import iso8608_profile
from roadvib.response.spectral import response
from roadvib.response.timedomain import simulate
from roadvib.road import spectrum
from roadvib.vehicle import load_vehicle

OUTS = ["heave_acceleration", "pitch_acceleration"]
BANDS = [(0.005, 10.0), (0.01, 10.0), (0.02, 10.0)]  # documented --band options


@pytest.fixture(scope="module")
def sorel() -> Profile:
    path = files("roadvib") / "data" / "sorel" / "profile_1.txt"
    return read_profile(str(path)).detrend("linear")


@pytest.fixture(scope="module")
def car():
    return load_vehicle("barbosa2012")


def test_linear_interpolation_keeps_the_power_of_a_periodogram(car) -> None:
    """Circular steady state of a periodic road = Σ |H|² |Z_k|² exactly; the response on the
    record PSD reproduces it (log-log interpolation between scattered bins read 7 % low)."""
    from roadvib.road.input_spectrum import RoadSpectrum

    rng = np.random.default_rng(11)
    dx, n_per = 0.1, 4000
    z = np.cumsum(rng.standard_normal(n_per + 1)) * 2e-3
    z -= z[0] + (z[-1] - z[0]) * np.arange(n_per + 1) / n_per  # periodic: z[0] = z[-1]
    three = Profile.from_arrays(np.r_[z[:-1], z[:-1], z], dx)
    v = 25.0
    r = simulate(car, three, v, outputs=OUTS)
    last = r.distance_m >= 2 * n_per * dx - 1e-9
    circ = np.sqrt(np.mean(r.values[:, last] ** 2, axis=1))
    n, g = spectrum.record_psd(z, dx, taper=0.0)
    lin = RoadSpectrum.tabulated(n[1:], g[1:], interpolation="linear")
    s = response(car, lin, v, band=(n[1], 5.0), outputs=OUTS).rms[:, 0]
    np.testing.assert_allclose(s, circ, rtol=0.01)


def test_record_psd_parseval_and_whole_record() -> None:
    rng = np.random.default_rng(3)
    z = np.cumsum(rng.standard_normal(4001)) * 1e-3
    n, g = spectrum.record_psd(z, 0.1, taper=0.0)
    # untapered: the integral of the slope spectrum is the slope variance (Parseval)
    s = np.diff(z) / 0.1
    slope = np.sum(g * (2 * np.sin(np.pi * n * 0.1) / 0.1) ** 2) * (n[1] - n[0])
    assert slope == pytest.approx(np.var(s), rel=1e-9)
    # every sample counts: roughening 85-90 % of the record (before the end taper) raises it
    z2 = z.copy()
    z2[-600:-400] += 0.01 * rng.standard_normal(200)
    _, g2 = spectrum.record_psd(z2, 0.1)
    _, g1 = spectrum.record_psd(z, 0.1)
    assert g2[n > 1].mean() > 3 * g1[n > 1].mean()


def test_welch_segments_cover_the_whole_profile(sorel: Profile) -> None:
    starts = spectrum._segment_starts(sorel.n_samples, 1600, 0.5)
    assert starts[0] == 0 and starts[-1] + 1600 == sorel.n_samples
    assert np.all(np.diff(starts) <= 800)
    # roughness at 425-475 m shows in the Welch PSD (one 400 m segment dropped it before)
    z = sorel.elevation[0].copy()
    z[1700:1900] += 0.02 * np.random.default_rng(0).standard_normal(200)
    rough = Profile.from_arrays(z, sorel.dx)
    a = spectrum.psd(sorel, longest_wavelength=200.0)
    b = spectrum.psd(rough, longest_wavelength=200.0)
    assert b.gd[0][b.n > 1].mean() > 1.5 * a.gd[0][a.n > 1].mean()


@pytest.mark.parametrize("kmh", [40, 80, 120])
def test_sorel_spectral_agrees_with_time_domain_default(sorel: Profile, car, kmh: float) -> None:
    v = kmh / 3.6
    t = simulate(car, sorel, v, outputs=OUTS)  # the default start: no skip needed
    ref = None
    for band in BANDS:
        r = response(car, sorel, v, band=band, outputs=OUTS)
        heave, pitch = r.rms[:, 0]
        # measured: heave -3.1 / +1.0 / -3.0 %, pitch +2.5 / +1.2 / +0.1 % at 40 / 80 / 120 km/h
        assert heave == pytest.approx(t.rms_of("heave_acceleration"), rel=0.05)
        assert pitch == pytest.approx(t.rms_of("pitch_acceleration"), rel=0.05)
        if ref is None:
            ref = r.rms[:, 0]
        np.testing.assert_allclose(r.rms[:, 0], ref, rtol=0.05)  # the band adds little


def test_sorel_band_below_the_record_is_said(sorel: Profile, car) -> None:
    r = response(car, sorel, 22.0, band=(0.001, 10.0), outputs=OUTS)
    assert r.band_cycles_per_m[0] == pytest.approx(2 / sorel.length)
    assert "544 m long" in r.note


@pytest.mark.parametrize("seed", [1, 2])
def test_long_seeded_roads_agree_with_time_domain(car, seed: int) -> None:
    p = iso8608_profile(2000.0, 0.05, iso_class="C", seed=seed)
    for kmh in (40, 80, 120):
        v = kmh / 3.6
        t = simulate(car, p, v, outputs=OUTS)
        for band in BANDS:
            r = response(car, p, v, band=band, outputs=OUTS)
            np.testing.assert_allclose(r.rms[:, 0], t.rms, rtol=0.05)


def test_time_domain_start_has_no_jolt(sorel: Profile, car) -> None:
    # the first 20 m hardly change the RMS (a car started at rest added 17 % at 80 km/h)
    r = simulate(car, sorel, 80 / 3.6, outputs=OUTS)
    a, b = r, r.skip(skip_m=20.0)
    assert a.rms_of("heave_acceleration") == pytest.approx(b.rms_of("heave_acceleration"), rel=0.03)
