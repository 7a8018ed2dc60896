"""ISO 8608 generator: PSD level against the standard, variance = ∫Gd, seeds, features."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.signal import welch

from roadvib.errors import ParameterError
from roadvib.profile.generate import (
    add_bump,
    add_undulation,
    band_power,
    iso8608_profile,
    paper_undulating_road,
)
from roadvib.standards.iso_8608 import CLASS_GD_N0, class_from_gd_n0, gd, gd_n0_of_class


def test_class_constants_are_the_standard_values() -> None:
    expected = dict(zip("ABCDEFGH", [16, 64, 256, 1024, 4096, 16384, 65536, 262144], strict=True))
    for c, v in expected.items():
        assert gd_n0_of_class(c) == pytest.approx(v * 1e-6, rel=1e-12)
        assert class_from_gd_n0(v * 1e-6) == c
        assert class_from_gd_n0(v * 1e-6 * 1.99) == c
        assert class_from_gd_n0(v * 1e-6 / 1.99) == c
    assert class_from_gd_n0(16e-6 * 2.01) == "B"
    assert list(CLASS_GD_N0) == list("ABCDEFGH")
    with pytest.raises(ParameterError):
        gd_n0_of_class("Z")


@pytest.mark.parametrize("iso_class", list("ABCDEFGH"))
def test_welch_psd_matches_target_level(iso_class: str) -> None:
    dx = 0.1
    p = iso8608_profile(4000.0, dx, iso_class=iso_class, seed=11)
    n, s = welch(p.elevation[0], fs=1 / dx, nperseg=2048)
    sel = (n >= 0.05) & (n <= 2.0)
    ratio = s[sel] / gd(n[sel], gd_n0_of_class(iso_class))
    # deterministic amplitudes: the Welch estimate scatters only through phase mixing
    assert np.exp(np.mean(np.log(ratio))) == pytest.approx(1.0, rel=0.1)
    # fitted level at n0 (least squares in log-log with w = 2) gives back the class
    fit = np.exp(np.mean(np.log(s[sel] * (n[sel] / 0.1) ** 2)))
    assert class_from_gd_n0(fit) == iso_class


def test_variance_equals_integral_over_band() -> None:
    dx, length = 0.05, 1000.0
    for band, w in [((None, None), 2.0), ((0.02, 1.0), 2.0), ((0.05, 3.0), 2.5), ((0.1, 5.0), 1.0)]:
        p = iso8608_profile(length, dx, gd_n0=1e-4, waviness=w, band=band, seed=3)
        nn = p.n_samples
        lo = band[0] if band[0] is not None else 0.5 / (nn * dx)
        hi = band[1] if band[1] is not None else ((nn - 1) // 2 + 0.5) / (nn * dx)
        target = float(band_power(lo, hi, 1e-4, w))
        assert np.var(p.elevation[0]) == pytest.approx(target, rel=1e-9)


def test_band_power_closed_form_against_quadrature() -> None:
    from scipy.integrate import quad

    for w in (1.0, 2.0, 2.7):
        ref, _ = quad(lambda n, w=w: float(gd(n, 2e-4, waviness=w)), 0.03, 2.0)
        assert float(band_power(0.03, 2.0, 2e-4, w)) == pytest.approx(ref, rel=1e-9)


def test_band_limits_the_spectrum() -> None:
    dx = 0.05
    p = iso8608_profile(2000.0, dx, iso_class="C", band=(0.1, 1.0), seed=5)
    spec = np.abs(np.fft.rfft(p.elevation[0])) ** 2
    n = np.fft.rfftfreq(p.n_samples, dx)
    outside = (n < 0.1 - 1e-3) | (n > 1.0 + 1e-3)
    assert spec[outside].max() < 1e-20 * spec.max()


def test_seeds_reproduce_and_differ() -> None:
    a = iso8608_profile(100.0, 0.05, iso_class="B", seed=1)
    b = iso8608_profile(100.0, 0.05, iso_class="B", seed=1)
    c = iso8608_profile(100.0, 0.05, iso_class="B", seed=2)
    np.testing.assert_array_equal(a.elevation, b.elevation)
    assert not np.allclose(a.elevation, c.elevation)
    g = iso8608_profile(100.0, 0.05, iso_class="B", seed=np.random.default_rng(1))
    np.testing.assert_array_equal(a.elevation, g.elevation)


def test_bad_parameters() -> None:
    with pytest.raises(ParameterError, match="exactly one"):
        iso8608_profile(100, 0.1)
    with pytest.raises(ParameterError, match="exactly one"):
        iso8608_profile(100, 0.1, iso_class="A", gd_n0=1e-5)
    with pytest.raises(ParameterError, match="band"):
        iso8608_profile(100, 0.1, iso_class="A", band=(1.0, 0.5))
    with pytest.raises(ParameterError, match="dx"):
        iso8608_profile(100, -0.1, iso_class="A")
    with pytest.raises(ParameterError, match="seed"):
        iso8608_profile(100, 0.1, iso_class="A", seed=-1)


def test_undulation_shape() -> None:
    flat = iso8608_profile(500.0, 0.05, gd_n0=1e-12, seed=0)
    u = add_undulation(flat, amplitude=0.005, wavelength=34.0, start=100.0, end=300.0)
    dz = u.elevation[0] - flat.elevation[0]
    x = u.distance
    assert np.all(dz[(x < 100) | (x > 300)] == 0)
    mid = (x >= 100 + 17) & (x <= 300 - 17)
    ref = 0.005 * np.sin(2 * np.pi * (x[mid] - 100) / 34.0)
    np.testing.assert_allclose(dz[mid], ref, atol=1e-12)
    assert np.ptp(dz) == pytest.approx(0.010, rel=0.01)
    # tapered: continuous at the ends
    assert abs(dz[np.searchsorted(x, 100.0) + 1]) < 1e-5


def test_bumps_and_potholes() -> None:
    flat = iso8608_profile(50.0, 0.01, gd_n0=1e-14, seed=0)
    b = add_bump(flat, chainage=20.0, height=0.05, length=2.0)
    d = b.elevation[0] - flat.elevation[0]
    assert d.max() == pytest.approx(0.05, rel=1e-6)
    assert b.distance[np.argmax(d)] == pytest.approx(20.0)
    assert np.sum(d) * 0.01 == pytest.approx(0.05 * 2.0 / 2, rel=1e-3)  # area of raised cosine
    h = add_bump(flat, chainage=30.0, height=-0.03, length=0.5, shape="box", track="left")
    dh = h.elevation[0] - flat.elevation[0]
    assert dh.min() == pytest.approx(-0.03) and np.count_nonzero(dh) in (50, 51)


def test_paper_road() -> None:
    p = paper_undulating_road(seed=4)
    assert p.length == pytest.approx(500.0) and p.dx == 0.05
    assert p.metadata["iso_class"] == "A"
    feat = p.metadata["features"][0]["undulation"]
    assert feat["wavelength_m"] == 34.0 and feat["amplitude_m"] == 0.005
    # the 34 m component of the section (least squares with offset and grade) is the
    # 5 mm undulation plus class-A background of about sqrt(2 Gd(1/34) / 160 m) = 1.5 mm
    def amp(prof):  # type: ignore[no-untyped-def]
        c = prof.crop(120, 280)
        x = c.distance
        basis = np.column_stack([np.ones_like(x), x, np.sin(2 * np.pi * x / 34), np.cos(2 * np.pi * x / 34)])
        coef = np.linalg.lstsq(basis, c.elevation[0], rcond=None)[0]
        return float(np.hypot(coef[2], coef[3]))

    from roadvib.profile.generate import iso8608_profile as gen

    background = gen(500.0, 0.05, iso_class="A", seed=4)
    assert 0.0035 < amp(p) < 0.0065
    assert amp(background) < 0.003
