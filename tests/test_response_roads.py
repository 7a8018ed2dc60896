"""The seeded test roads of conftest.py (FFT synthesis from ISO 8608) have the class variance."""

from __future__ import annotations


def test_iso_road_helper_has_the_class_variance(iso_road):
    from roadvib.road.input_spectrum import RoadSpectrum

    z = iso_road("C", 2000.0, 0.05, seed=3)
    expect = RoadSpectrum.iso_class("C").mean_square((0.002, 10.0))
    assert z.var() == __import__("pytest").approx(expect, rel=0.25)  # one realisation
