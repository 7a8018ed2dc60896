"""The batched helpers of a batch give the single-segment library calls: bit for bit (spectra,
ISO 8608 fits, one road on the response grid) or to round-off (many roads in one kernel call)."""

from __future__ import annotations

import numpy as np
import pytest

from roadvib.errors import AnalysisError
from roadvib.profile import Profile
from roadvib.profile.generate import iso8608_profile
from roadvib.response import comfort
from roadvib.response.spectral import response
from roadvib.road import spectrum
from roadvib.road.input_spectrum import RoadSpectrum
from roadvib.vehicle.library import load_vehicle


def _profiles(lengths: list[float], dx: float = 0.025, tracks: int = 2) -> list[Profile]:
    out = []
    for i, length in enumerate(lengths):
        z = np.vstack([iso8608_profile(length, dx, iso_class="CDB"[(i + k) % 3], seed=40 + 3 * i + k).elevation[0]
                       for k in range(tracks)])
        out.append(Profile.from_arrays(z, dx, name=f"p{i}"))
    return out


def _same(a: object, b: object) -> bool:
    return bool(np.array_equal(np.asarray(a), np.asarray(b)))


@pytest.mark.parametrize("options", [
    {"longest_wavelength": 100.0, "shortest_wavelength": 0.1, "tracks": [0, 1]},
    {"longest_wavelength": 20.0, "shortest_wavelength": 0.2},  # several Welch segments each
    {"longest_wavelength": 20.0, "detrend": "constant", "window": "boxcar", "overlap": 0.6},
])
def test_psd_many_is_psd_of_each(options: dict[str, object]) -> None:
    profs = _profiles([100.0, 100.0, 60.0, 100.0, 60.0, 250.0])
    got = spectrum.psd_many(profs, **options)
    assert len(got) == len(profs)
    for p, sp in zip(profs, got, strict=True):
        ref = spectrum.psd(p, **options)  # type: ignore[arg-type]
        assert _same(sp.gd, ref.gd) and _same(sp.n, ref.n)
        assert (sp.band, sp.notes, sp.n_averages, sp.segment_length_m, sp.name) == (
            ref.band, ref.notes, ref.n_averages, ref.segment_length_m, ref.name)


def test_psd_many_raises_as_psd() -> None:
    short = Profile.from_arrays(np.zeros((1, 5)), 0.025)
    with pytest.raises(AnalysisError, match="too short"):
        spectrum.psd_many([*_profiles([100.0], tracks=1), short])


def test_classify_many_is_classify_of_each() -> None:
    sps = spectrum.psd_many(_profiles([100.0, 100.0, 60.0, 100.0, 250.0]), longest_wavelength=100.0,
                            shortest_wavelength=0.1)
    classes, gd = spectrum.classify_many(sps)
    for i, sp in enumerate(sps):
        ref = list(spectrum.classify(sp).values())
        assert classes[i] == [f.iso_class for f in ref]
        assert _same(gd[i], [f.gd_n0_m3 for f in ref])


def test_classify_many_tells_grids_apart_beyond_size_and_end() -> None:
    from dataclasses import replace

    sp = spectrum.psd_many(_profiles([100.0]), longest_wavelength=100.0, shortest_wavelength=0.1)[0]
    n = sp.n.copy()
    n[1:-1] *= 1.05  # the same size and last bin, other frequencies
    other = replace(sp, n=n)
    classes, gd = spectrum.classify_many([sp, other, sp])
    for got_c, got_g, s in zip(classes, gd, [sp, other, sp], strict=True):
        ref = list(spectrum.classify(s).values())
        assert got_c == [f.iso_class for f in ref]
        assert _same(got_g, [f.gd_n0_m3 for f in ref])
    assert not _same(gd[0], gd[1])


def test_classify_many_raises_as_classify() -> None:
    sps = spectrum.psd_many(_profiles([100.0]), longest_wavelength=100.0)
    flat = spectrum.psd(Profile.from_arrays(np.zeros((2, 4001)), 0.025), longest_wavelength=100.0)
    with pytest.raises(AnalysisError, match="zero in a band"):
        spectrum.classify(flat)
    with pytest.raises(AnalysisError, match="zero in a band"):
        spectrum.classify_many([*sps, flat])


@pytest.mark.parametrize("name", ["barbosa2012", "golden_car", "fullcar_sedan", "truck_3axle",
                                  "barbosa2012_seat"])
def test_spectral_comfort_rows_is_spectral_comfort_of_each(name: str) -> None:
    model = load_vehicle(name)
    v = 80 / 3.6
    f = np.geomspace(v * 0.02, v * 10.0, 1200)
    rng = np.random.default_rng(3)
    rows = rng.uniform(0.5, 2.0, (4, f.size)) * 1e-5 * (f / f[0]) ** -2
    seats = (comfort.SeatPoint("driver", 0.4), comfort.SeatPoint("cg")) if name != "golden_car" else comfort.DEFAULT_SEATS
    a_v, classes = comfort.spectral_comfort_rows(model, f, v, rows, seats=seats)
    assert a_v.shape == (rows.shape[0],) and len(classes) == rows.shape[0]
    for i in range(rows.shape[0]):
        ref = comfort.spectral_comfort(model, f, v, rows[i], seats=seats)
        # all rows in one kernel call: its matrix product has more columns (round-off only)
        assert a_v[i] == pytest.approx(ref.vibration_total_value_m_s2, rel=1e-13, abs=0)
        assert classes[i] == ref.comfort_class


def test_weighting_squared_is_the_magnitude_squared() -> None:
    from roadvib.standards.iso_2631_1 import weighting_magnitude

    f = np.geomspace(0.1, 100, 777)
    for w in ("Wk", "We", "Wd"):
        assert _same(comfort.weighting_squared(f, w), weighting_magnitude(f, w) ** 2)
        assert _same(comfort.weighting_squared(f, w), weighting_magnitude(f, w) ** 2)  # cached


@pytest.mark.parametrize("name", ["barbosa2012", "golden_car", "truck_3axle", "barbosa2012_seat"])
def test_batch_response_grid_is_the_response_module(name: str) -> None:
    from roadvib.batch.response_stage import _Grid

    model = load_vehicle(name)
    outs = [o for o in ("heave_acceleration", "pitch_acceleration") if o in model.output_names()]
    v = np.array([40 / 3.6, 60 / 3.6, 120 / 3.6])
    sps = spectrum.psd_many(_profiles([100.0, 100.0, 60.0]), longest_wavelength=100.0,
                            shortest_wavelength=0.1)
    roads = [RoadSpectrum.from_psd(sp, track=k) for sp in sps for k in (0, 1)]
    refs = [response(model, road, v, outputs=outs, band=(0.01, 10.0), keep_psd=False) for road in roads]
    grid = _Grid(model, outs, v, (0.01, 10.0), roads[0].support)
    assert all(road.support == roads[0].support for road in roads[:4])  # the 100 m segments
    for road, ref in zip(roads, refs, strict=True):
        one = _Grid(model, outs, v, (0.01, 10.0), road.support)
        assert _same(one.rms(road.temporal_psd(one.f[None, :], v[:, None])), ref.rms)  # one road: same bits
        assert (one.n1e, one.n2e) == ref.band_cycles_per_m
    # the four 100 m segment tracks in one call: round-off of a wider matrix product only
    many = grid.rms(np.stack([road.temporal_psd(grid.f[None, :], v[:, None]) for road in roads[:4]]))
    assert many.shape == (4, len(outs), v.size)
    np.testing.assert_allclose(many, np.stack([ref.rms for ref in refs[:4]]), rtol=1e-13, atol=0)


def test_batch_tables_are_the_road_spectra() -> None:
    from roadvib.batch.response_stage import _Tables

    sps = spectrum.psd_many(_profiles([100.0, 100.0, 100.0]), longest_wavelength=100.0,
                            shortest_wavelength=0.1)
    tab = _Tables(sps[0].n, [sp.gd[k] for sp in sps for k in (0, 1)])
    roads = [RoadSpectrum.from_psd(sp, track=k) for sp in sps for k in (0, 1)]
    assert tab.support == roads[0].support
    v = np.array([30 / 3.6, 130 / 3.6])
    f = np.geomspace(0.05, 400.0, 3000)  # beyond the support at both ends
    for got, ref in zip(tab.temporal_psd(f[None, :], v[:, None]), roads, strict=True):
        assert _same(got, ref.temporal_psd(f[None, :], v[:, None]))
    for got, ref in zip(tab.temporal_psd(f, v[1]), roads, strict=True):
        assert _same(got, ref.temporal_psd(f, v[1]))
