"""Harmful wavelengths, critical speeds and the wavelength bands that drive the response."""

from __future__ import annotations

import numpy as np
import pytest

from roadvib.response.critical import (
    critical_speeds,
    dominant_wavelength,
    harmful_wavelengths,
    wavelength_contributions,
)
from roadvib.response.spectral import response
from roadvib.road.input_spectrum import RoadSpectrum
from roadvib.vehicle import load_vehicle

V120 = 120 / 3.6


def test_harmful_wavelengths_are_v_over_f():
    model = load_vehicle()
    hw = harmful_wavelengths(model, V120)
    for h, m in zip(hw, model.modes(), strict=True):
        assert h.wavelength_m == pytest.approx(V120 / m.undamped_hz, rel=1e-12)
        assert h.spatial_frequency_cycles_per_m == pytest.approx(1 / h.wavelength_m, rel=1e-12)
        assert h.to_dict()["frequency_hz"] == m.undamped_hz and h.mode == m.label
    # the paper's "2.85 and 34 m at 120 km/h": bounce ≈ 32 m, wheel hop ≈ 2.8 m
    assert hw[0].mode == "bounce" and hw[0].index == 1 and 30 < hw[0].wavelength_m < 35
    assert 2.7 < hw[-1].wavelength_m < 2.9


def test_critical_speeds_hit_filter_maxima():
    model = load_vehicle()
    L = 2.4
    cs = critical_speeds(model, speed_range_m_s=(1.0, 70.0))
    assert cs
    for c in cs:
        x = np.pi * c.frequency_hz * L / c.speed_m_s
        if c.filter == "bounce":
            assert abs(np.cos(x)) == pytest.approx(1.0, abs=1e-12)
        else:
            assert abs(np.sin(x)) == pytest.approx(1.0, abs=1e-12)
        assert c.wavelength_m == pytest.approx(c.speed_m_s / c.frequency_hz, rel=1e-12)
    pitch0 = [c for c in cs if c.mode == "pitch" and c.filter == "pitch" and c.order == 0.5]
    assert pitch0[0].speed_m_s == pytest.approx(2 * L * model.modes()[1].undamped_hz)
    assert critical_speeds(load_vehicle("quarter_barbosa2012")) == []


def test_wavelength_bands_sum_and_point_at_bounce():
    r = response(load_vehicle("barbosa2012"), RoadSpectrum.iso_class("A"), V120, outputs=["heave_acceleration", "pitch_acceleration"])
    bc = wavelength_contributions(r)
    np.testing.assert_allclose(bc.mean_square.sum(-1), r.mean_square[:, 0], rtol=1e-12)
    lam = dominant_wavelength(r, "heave_acceleration")
    assert lam == pytest.approx(harmful_wavelengths(load_vehicle("barbosa2012"), V120)[0].wavelength_m, rel=0.1)


def test_undulating_road_spectrum_drives_first_body_mode(undulating_road):
    # the paper's finding: a class A road plus ~34 m undulation at 120 km/h — the 34 m band
    # carries most of the body heave acceleration, near the bounce mode's harmful wavelength
    prof = undulating_road(seed=1)
    r = response(load_vehicle("barbosa2012"), prof, V120, outputs=["heave_acceleration"], band=(0.01, 10.0))
    bc = wavelength_contributions(r)
    ranked = bc.ranked("heave_acceleration")
    top = ranked[0]
    assert top.wavelength_min_m <= 34.0 <= top.wavelength_max_m
    assert top.fraction > 0.3
    assert [b.mean_square for b in ranked] == sorted(bc.mean_square[0][bc.mean_square[0] > 0], reverse=True)
    assert dominant_wavelength(r, "heave_acceleration") == pytest.approx(34.0, rel=0.1)
    # without the undulation the same band holds far less
    base = response(load_vehicle("barbosa2012"), RoadSpectrum.iso_class("A"), V120, outputs=["heave_acceleration"])
    assert r.rms_of("heave_acceleration") > 1.2 * base.rms_of("heave_acceleration")
