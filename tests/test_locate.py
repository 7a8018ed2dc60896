"""Where to repair: response along the road, moving windows, sections."""

from __future__ import annotations

import json

import numpy as np
import pytest

from roadvib.cli import main
from roadvib.decisions.locate import locate, response_along
from roadvib.errors import AnalysisError, ParameterError
from roadvib.profile import Profile
from roadvib.response.spectral import response
from roadvib.road.input_spectrum import RoadSpectrum
from roadvib.vehicle import load_vehicle

V120 = 120 / 3.6


def test_sine_response_matches_frf():
    # steady state on a pure sine: amplitude = |H| · road amplitude (away from the ends)
    dx, lam, a = 0.05, 20.0, 0.004
    x = np.arange(int(2000 / dx)) * dx
    prof = Profile.from_arrays(a * np.sin(2 * np.pi * x / lam), dx)
    v = 25.0
    al = response_along(load_vehicle("barbosa2012"), prof, v, outputs=["heave_acceleration", "pitch"])
    h = load_vehicle().frf([v / lam], v, ["heave_acceleration", "pitch"]).values[:, 0, 0]
    mid = (al.chainage_m > 500) & (al.chainage_m < 1500)
    for i in range(2):
        rms = np.sqrt(np.mean(al.values[i, mid] ** 2))
        assert rms == pytest.approx(abs(h[i]) * a / np.sqrt(2), rel=2e-3)


def test_along_road_rms_matches_spectral_rms(iso_road):
    # a long random road: the RMS of the filtered response agrees with the spectral method
    z = iso_road("C", 6000.0, 0.05, seed=11, n_min=0.01)
    prof = Profile.from_arrays(z, 0.05)
    al = response_along(load_vehicle("barbosa2012"), prof, 20.0, outputs=["heave_acceleration"], band=(0.01, 10.0))
    sp = response(load_vehicle("barbosa2012"), RoadSpectrum.iso_class("C"), 20.0, outputs=["heave_acceleration"], band=(0.01, 10.0))
    assert np.sqrt(np.mean(al.values[0] ** 2)) == pytest.approx(sp.rms_of("heave_acceleration"), rel=0.05)


def test_paper_undulating_road_top_section(undulating_road):
    # the undulation lifts the comfort value a_v from the class-A background (about 0.19 m/s²)
    # to 0.30–0.37 m/s²; an absolute threshold between the two finds it
    res = locate(load_vehicle("barbosa2012"), undulating_road(seed=1), V120, threshold_m_s2=0.25)
    assert res.sections
    top = res.sections[0]
    centre = 0.5 * (top.start_m + top.end_m)
    assert 100 <= centre <= 300
    inside = max(0.0, min(top.end_m, 300.0) - max(top.start_m, 100.0))
    assert inside >= 0.6 * (top.end_m - top.start_m)
    assert top.dominant_wavelength_m == pytest.approx(34.0, rel=0.1)
    assert top.score >= 1.0 and top.comfort
    # the 34 m band is flagged only where the undulation is (plus the car's ring-out)
    for s in res.sections:
        assert s.end_m > 100 and s.start_m < 340


def test_clean_sine_section_exact_location(iso_road):
    # a quiet road (class A at 1 %) with a strong undulation 200–300 m
    dx = 0.05
    z = 0.1 * iso_road("A", 1000.0, dx, seed=5)
    x = np.arange(z.size) * dx
    z = z + np.where((x >= 200) & (x <= 302), 0.005 * np.sin(2 * np.pi * (x - 200) / 34.0), 0.0)
    res = locate(load_vehicle("barbosa2012"), Profile.from_arrays(z, dx), V120, threshold_m_s2=0.1)  # about half the peak a_v (0.19)
    top = res.sections[0]
    assert 180 <= top.start_m <= 215 and 290 <= top.end_m <= 350
    assert len(res.sections) == 1


def test_thresholds_and_json_layout(undulating_road):
    prof = undulating_road(seed=2)
    strict = locate(load_vehicle("barbosa2012"), prof, V120, relative_threshold=5.0)
    assert strict.sections == ()
    loose = locate(load_vehicle("barbosa2012"), prof, V120, relative_threshold=1.0)
    assert len(loose.sections) >= 1
    scores = [s.score for s in loose.sections]
    assert scores == sorted(scores, reverse=True)
    d = loose.to_dict()
    assert set(d) >= {"speed_m_s", "sections"}
    assert set(d["sections"][0]) >= {"start_m", "end_m", "dominant_wavelength_m", "rms", "score"}
    with pytest.raises(ParameterError):
        locate(load_vehicle("barbosa2012"), prof, V120, window_m=-1)
    with pytest.raises(ParameterError):
        locate(load_vehicle("barbosa2012"), prof, V120, focus="bogus")
    with pytest.raises(AnalysisError):
        locate(load_vehicle("barbosa2012"), prof.crop(0, 20), V120)


def test_cli_locate_and_response(tmp_path, capsys, undulating_road):
    prof = undulating_road(seed=1)
    path = tmp_path / "road.csv"
    np.savetxt(path, np.column_stack([prof.distance, prof.elevation[0]]), delimiter=",",
               header="distance_m,elevation_m", comments="")
    assert main(["locate", str(path), "--speed", "120km/h", "--threshold", "0.25", "--format", "json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["speed_m_s"] == pytest.approx(V120)
    assert 100 <= 0.5 * (out["sections"][0]["start_m"] + out["sections"][0]["end_m"]) <= 300
    assert main(["locate", str(path), "--speed", "120km/h", "--format", "csv"]) == 0
    assert capsys.readouterr().out.startswith("rank,start_m")
    assert main(["response", str(path), "--speed", "120km/h", "--format", "json",
                 "--outputs", "heave_acceleration,pitch_acceleration"]) == 0
    r = json.loads(capsys.readouterr().out)
    assert set(r) >= {"speed_m_s", "band_cycles_per_m", "rms", "units", "comfort", "modes",
                      "harmful_wavelengths", "psd"}
    assert main(["response", "--iso-class", "C", "--speeds", "20..140km/h/60", "--format", "json"]) == 0
    s = json.loads(capsys.readouterr().out)
    assert len(s["rms"]["heave_acceleration"]) == 3 and len(s["comfort"]["a_w_m_s2"]) == 3
    assert main(["response", "--iso-class", "C", "--gd-n0", "1e-4", "--speed", "50"]) == 2
    assert "exactly one" in capsys.readouterr().err
    assert main(["response", "--iso-class", "C", "--speed", "50", "--band", "1,0.1"]) == 2


def _refined(prof: Profile, fs_min_hz: float, v: float) -> Profile:
    """The same road (straight between its samples) on a grid fine enough that the time
    domain samples the response at ``fs >= fs_min_hz`` (the simulation's output is exact at
    its samples, but on a coarse grid the weighting's range above fs/2 is not simulated)."""
    f = max(int(np.ceil(fs_min_hz * prof.dx / v)), 1)
    xf = np.arange(prof.elevation.shape[1] * f - f + 1) * (prof.dx / f)
    return Profile.from_arrays(np.interp(xf, np.arange(prof.elevation.shape[1]) * prof.dx, prof.elevation[0]),
                               prof.dx / f)


@pytest.mark.parametrize("road", ["real", "iso_c"])
def test_comfort_along_energy_average_matches_time_domain(road):
    # the energy average of the along-road comfort value (the whole-road a_v the windows,
    # segments and plan are judged against) is the time-domain vibration total value, an
    # independent method exact for the linear model: within 3 % at 40-120 km/h. Before the
    # along synthesis read the road as straight between samples and met the road's start
    # with its slope, the shipped profile gave +4 % at 40 km/h and +8 % at 120 km/h (and
    # +15 % at 40 km/h against the time domain on the profile's own 0.25 m grid).
    from roadvib.data import example_profile_path
    from roadvib.io import read_profile
    from roadvib.profile.generate import iso8608_profile
    from roadvib.response.along import comfort_along, comfort_outputs
    from roadvib.response.comfort import time_comfort
    from roadvib.response.timedomain import simulate

    if road == "real":  # the whole road: the start is where the closing ramp mattered
        prof = read_profile(example_profile_path()).detrend("linear")
        prof = Profile.from_arrays(prof.elevation[0], prof.dx)
        skip = 0.0
    else:  # a long seeded road; the time domain's own start (a rate from one 0.1 m step of
        # texture) jolts the car over its first ~50 m, so both are compared after 100 m
        prof = iso8608_profile(2000.0, 0.1, iso_class="C", seed=7)
        skip = 100.0
    model = load_vehicle()
    for kmh in (40, 80, 120):
        v = kmh / 3.6
        ca = comfort_along(load_vehicle("barbosa2012"), prof, v)
        along = float(np.sqrt(np.mean(ca.a_v2[ca.chainage_m >= skip])))
        r = simulate(model, _refined(prof, 160.0, v), v, outputs=comfort_outputs(model))
        hist = {o: h[r.distance_m >= skip] for o, h in r.histories.items()}
        ref = time_comfort(model, hist, 1.0 / r.dt).vibration_total_value_m_s2
        assert along == pytest.approx(ref, rel=0.03), kmh
