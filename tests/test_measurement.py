"""Chord profilometer: transfer function, zeros, forward model (roadvib.profilometer.measurement)."""

from __future__ import annotations

import numpy as np
import pytest

from roadvib.errors import ParameterError
from roadvib.profile import Profile
from roadvib.profilometer.measurement import ChordDevice, chord_readings, measure, parse_chord


@pytest.mark.parametrize("a", [0.5, 1.0, 2.5])
def test_symmetric_closed_form(a: float) -> None:
    dev = ChordDevice.symmetric(a)
    wl = np.geomspace(0.05, 1000.0, 2000)
    h = dev.at_wavelength(wl)
    np.testing.assert_allclose(np.abs(h), 2 * np.sin(np.pi * a / wl) ** 2, atol=1e-12)
    np.testing.assert_allclose(h.imag, 0.0, atol=1e-12)  # symmetric chord: real, >= 0
    z = dev.zeros(0.1)
    expected = a / np.arange(1, int(np.floor(a / 0.1 + 1e-9)) + 1)
    np.testing.assert_allclose(z, expected, rtol=1e-12)
    np.testing.assert_allclose(dev.zeros(0.1, method="numeric"), expected, rtol=1e-9)


def test_paper_weights_and_transfer() -> None:
    dev = ChordDevice.three_wheel(-0.5, 1.5)
    assert dev.weights == pytest.approx((0.75, 0.25))
    p = np.linspace(0.01, 40, 50)
    ref = 1 - 0.75 * np.exp(-0.5j * p) - 0.25 * np.exp(1.5j * p)
    np.testing.assert_allclose(dev.transfer(p), ref, rtol=1e-13)


@pytest.mark.parametrize(
    ("a1", "a2", "g"),
    [(-0.5, 1.5, 0.5), (-1.0, 1.5, 0.5), (-0.6, 0.9, 0.3), (-1.2, 2.0, 0.4), (-0.7, 1.1, 0.1)],
)
def test_asymmetric_zeros_are_common_divisors(a1: float, a2: float, g: float) -> None:
    dev = ChordDevice.three_wheel(a1, a2)
    assert dev.common_divisor() == pytest.approx(g, rel=1e-12)
    analytic = dev.zeros(0.04)
    numeric = dev.zeros(0.04, method="numeric")
    expected = g / np.arange(1, int(np.floor(g / 0.04 + 1e-9)) + 1)
    np.testing.assert_allclose(analytic, expected, rtol=1e-12)
    np.testing.assert_allclose(numeric, expected, rtol=1e-7)
    assert np.all(np.abs(dev.at_wavelength(expected)) < 1e-9)
    # the divisors of one offset alone are not zeros: |H| stays clear of 0 there
    only_a2 = np.array([a2 / k for k in range(1, 8)])
    not_common = only_a2[~np.isclose(np.round(abs(a1) / only_a2), abs(a1) / only_a2, atol=1e-9)]
    assert np.all(np.abs(dev.at_wavelength(not_common)) > 1e-3)


def test_incommensurate_offsets_have_no_zeros() -> None:
    dev = ChordDevice.three_wheel(-1.0, np.sqrt(2.0))
    assert dev.zeros(0.05, method="numeric").size == 0


def test_four_wheel_device() -> None:
    dev = ChordDevice.from_offsets([-2, -1, 1, 2], [0.25, 0.25, 0.25, 0.25])
    p = np.linspace(0.01, 30, 100)
    np.testing.assert_allclose(dev.transfer(p), 1 - 0.5 * np.cos(p) - 0.5 * np.cos(2 * p), atol=1e-13)
    np.testing.assert_allclose(dev.zeros(0.2), 1 / np.arange(1, 6), rtol=1e-12)
    np.testing.assert_allclose(dev.zeros(0.2, method="numeric"), 1 / np.arange(1, 6), rtol=1e-8)
    # mixed-sign weights: other zeros exist, found numerically and checked
    mixed = ChordDevice.from_offsets([-2, -1, 1, 2], [-1 / 6, 2 / 3, 2 / 3, -1 / 6])
    z = mixed.zeros(0.3)
    assert np.all(np.abs(mixed.at_wavelength(z)) < 1e-9)
    assert mixed.long_wave_order == 4  # Σλa² = 0 too: a 4th-order zero at p = 0


def test_long_wave_double_zero_and_gain() -> None:
    dev = ChordDevice.symmetric(1.0)
    assert dev.long_wave_order == 2
    for wl in (100.0, 500.0):
        exact = dev.gain(wl)
        assert dev.long_wave_gain(wl) == pytest.approx(exact, rel=2e-3)
    assert dev.gain(100.0) == pytest.approx(506.77, rel=1e-4)
    asym = ChordDevice.three_wheel(-0.5, 1.5)
    assert asym.long_wave_order == 2
    assert asym.moment(2) == pytest.approx(0.75)  # -a1·a2
    small = np.abs(asym.transfer(np.array([1e-4, 2e-4])))
    assert small[1] / small[0] == pytest.approx(4.0, rel=1e-3)  # |H| ∝ p²


def test_bad_devices() -> None:
    with pytest.raises(ParameterError, match="sum to 1"):
        ChordDevice((-1.0, 1.0), (0.5, 0.4))
    with pytest.raises(ParameterError, match="graded"):
        ChordDevice((-1.0, 2.0), (0.5, 0.5))
    with pytest.raises(ParameterError, match="offset 0"):
        ChordDevice.from_offsets([0.0, 1.0])
    with pytest.raises(ParameterError, match="--chord"):
        parse_chord("1m")
    assert parse_chord("-100cm,1m").offsets == (-1.0, 1.0)


def test_forward_model_matches_harmonic_response() -> None:
    dx = 0.01
    x = np.arange(0, 50, dx)
    wl = 3.7
    dev = ChordDevice.three_wheel(-0.5, 1.5)
    road = Profile.from_arrays(np.cos(2 * np.pi * x / wl), dx, start=10.0)
    r = measure(road, dev)
    assert r.start == pytest.approx(10.5)
    assert r.end == pytest.approx(road.end - 1.5)
    h = dev.at_wavelength(wl)
    xr = r.distance - 10.0
    expected = np.real(h * np.exp(2j * np.pi * xr / wl))
    np.testing.assert_allclose(r.track(0), expected, atol=1e-12)
    assert r.metadata["quantity"] == "chord_reading"


def test_forward_model_off_grid_offsets_interpolate() -> None:
    dx = 0.01
    x = np.arange(0, 20, dx)
    dev = ChordDevice.three_wheel(-0.505, 1.0)  # not a multiple of dx
    z = 0.3 * x + 0.01 * x**2  # linear interpolation of a parabola: error ≤ dx²/8·curvature
    m, first = chord_readings(z, dx, dev)
    xm = x[first : first + m.size]
    exact = -0.01 * dev.moment(2) * np.ones_like(xm)  # reading of a parabola: -c Σλa²
    np.testing.assert_allclose(m, exact, atol=0.5 * 0.02 * dx**2 * 0.75 + 1e-12)


def test_chord_wider_than_profile() -> None:
    road = Profile.from_arrays(np.zeros(100), 0.01)
    with pytest.raises(ParameterError, match="longer than the profile"):
        measure(road, ChordDevice.symmetric(1.0))
