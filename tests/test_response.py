"""Spectral response: closed forms, scaling laws, sweeps, convergence."""

from __future__ import annotations

import numpy as np
import pytest
from scipy import integrate

from roadvib.errors import AnalysisError, ParameterError
from roadvib.response.spectral import response
from roadvib.road.input_spectrum import RoadSpectrum
from roadvib.standards import iso_8608
from roadvib.vehicle import QuarterCar, QuarterCarParams, load_vehicle

M, K, C = 400.0, 20000.0, 1500.0


def sdof_car() -> QuarterCar:
    """Quarter car with a rigid tyre and a negligible wheel: a base-excited 1-DOF oscillator."""
    return QuarterCar(QuarterCarParams(
        sprung_mass_kg=M, unsprung_mass_kg=1e-3, suspension_stiffness_n_per_m=K,
        suspension_damping_n_s_per_m=C, tyre_stiffness_n_per_m=1e12, tyre_damping_n_s_per_m=0.0))


def test_white_velocity_road_closed_form():
    # w = 2 gives a white road velocity PSD: (2πf)² Gd(f/V)/V = 4π² Gd(n0) n0² V.
    # For T = (k + icω)/(k − mω² + icω), ∫_0^∞ |T|² df = (k m + c²)/(4 c m)   (Newland's I2 integral),
    # so E[ż²] = 4π² Gd(n0) n0² V (k m + c²)/(4 c m) over all frequencies.
    g0, v = 64e-6, 20.0
    r = response(sdof_car(), RoadSpectrum.power_law(g0, 2.0), v, outputs=["heave_velocity", "wheel"],
                 band=(1e-5, 1e3))
    sv = 4 * np.pi**2 * g0 * iso_8608.N0**2 * v
    expect = sv * (K * M + C**2) / (4 * C * M)
    assert r.rms_of("heave_velocity") ** 2 == pytest.approx(expect, rel=2e-3)
    # the wheel follows the road exactly: its mean square is the road's band mean square
    road_ms = RoadSpectrum.power_law(g0).mean_square((1e-5, 1e3))
    assert r.rms_of("wheel") ** 2 == pytest.approx(road_ms, rel=1e-5)  # trapezoid on a log grid


def test_displacement_against_direct_quadrature():
    g0, v, band = 256e-6, 25.0, (0.01, 10.0)
    r = response(sdof_car(), RoadSpectrum.power_law(g0, 2.5), v, outputs=["heave", "heave_acceleration"], band=band)

    def T2(f):
        w = 2 * np.pi * f
        return abs((K + 1j * C * w) / (K - M * w**2 + 1j * C * w)) ** 2

    def S(f):
        return iso_8608.gd(f / v, g0, waviness=2.5) / v

    lo, hi = v * band[0], v * band[1]
    pts = [np.sqrt(K / M) / (2 * np.pi)]
    ms_z = integrate.quad(lambda f: T2(f) * S(f), lo, hi, points=pts, limit=500)[0]
    ms_a = integrate.quad(lambda f: (2 * np.pi * f) ** 4 * T2(f) * S(f), lo, hi, points=pts, limit=500)[0]
    assert r.rms_of("heave") ** 2 == pytest.approx(ms_z, rel=1e-5)
    assert r.rms_of("heave_acceleration") ** 2 == pytest.approx(ms_a, rel=1e-5)


@pytest.mark.filterwarnings("ignore::roadvib.response.spectral.ModelValidityWarning")  # class E lifts wheels
def test_rms_scales_as_sqrt_gd_n0_exactly():
    ra = response(load_vehicle("barbosa2012"), RoadSpectrum.iso_class("A"), 120 / 3.6)
    for k, c in enumerate("BCDE", start=1):
        rc = response(load_vehicle("barbosa2012"), RoadSpectrum.iso_class(c), 120 / 3.6)
        np.testing.assert_allclose(rc.rms / ra.rms, 2.0**k, rtol=1e-12)


def test_sweep_equals_single_speed_calls():
    speeds = np.array([20.0, 55.0, 86.0, 140.0]) / 3.6
    sweep = response(load_vehicle("barbosa2012"), RoadSpectrum.iso_class("C"), speeds)
    for k, s in enumerate(speeds):
        single = response(load_vehicle("barbosa2012"), RoadSpectrum.iso_class("C"), s)
        np.testing.assert_allclose(sweep.rms[:, k], single.rms[:, 0], rtol=1e-6)
    # the RMS from weighted_power equals Σ psd · weights
    np.testing.assert_allclose(np.sqrt((sweep.psd * sweep.weights).sum(-1)), sweep.rms, rtol=1e-10)


def test_low_frequency_limits():
    # wavelengths of 5–10 km: the body follows the road, pitch = road slope (H_θ → iω/V)
    band = (1e-4, 2e-4)
    r = response(load_vehicle("barbosa2012"), RoadSpectrum.iso_class("C"), 30.0, outputs=["heave", "pitch"], band=band)
    spec = RoadSpectrum.iso_class("C")
    assert r.rms_of("heave") ** 2 == pytest.approx(spec.mean_square(band), rel=1e-3)
    n = np.geomspace(*band, 4001)
    slope_ms = np.trapezoid((2 * np.pi * n) ** 2 * spec.gd(n), n)
    assert r.rms_of("pitch") ** 2 == pytest.approx(slope_ms, rel=1e-3)


def test_grid_convergence():
    coarse = response(load_vehicle("barbosa2012"), RoadSpectrum.iso_class("C"), 120 / 3.6, points_per_decade=250)
    default = response(load_vehicle("barbosa2012"), RoadSpectrum.iso_class("C"), 120 / 3.6)
    fine = response(load_vehicle("barbosa2012"), RoadSpectrum.iso_class("C"), 120 / 3.6, points_per_decade=8000)
    np.testing.assert_allclose(default.rms, fine.rms, rtol=5e-6)
    np.testing.assert_allclose(coarse.rms, fine.rms, rtol=1e-4)


def test_tabulated_power_law_equals_analytic():
    n = np.geomspace(0.005, 20, 60)
    tab = RoadSpectrum.tabulated(n, iso_8608.gd(n, 256e-6))
    a = response(load_vehicle("barbosa2012"), tab, 25.0)
    b = response(load_vehicle("barbosa2012"), RoadSpectrum.iso_class("C"), 25.0)
    np.testing.assert_allclose(a.rms, b.rms, rtol=1e-9)


def test_band_contributions_sum_to_total():
    r = response(load_vehicle("barbosa2012"), RoadSpectrum.iso_class("B"), [15.0, 30.0])
    _, contrib = r.band_mean_square()
    np.testing.assert_allclose(contrib.sum(-1), r.mean_square, rtol=1e-12)


def test_measured_profile_psd_route():
    rng = np.random.default_rng(7)
    from roadvib.profile import Profile

    z = np.cumsum(rng.normal(size=20000)) * 1e-3 * np.sqrt(0.05)  # random walk: w = 2
    prof = Profile.from_arrays(z, 0.05, name="walk")
    r = response(load_vehicle("barbosa2012"), prof, 20.0, outputs=["heave_acceleration"], band=(0.01, 5.0))
    assert r.rms.shape == (1, 1) and np.isfinite(r.rms).all() and r.rms[0, 0] > 0


def test_result_object_frozen_and_exports():
    r = response(load_vehicle("barbosa2012"), RoadSpectrum.iso_class("C"), 120 / 3.6, outputs=["heave_acceleration", "pitch_acceleration"])
    with pytest.raises(ValueError):
        r.rms[0, 0] = 1.0
    d = r.to_dict()
    assert set(d) >= {"speed_m_s", "band_cycles_per_m", "rms", "units", "psd"}
    assert len(d["psd"]["frequency_hz"]) == len(d["psd"]["heave_acceleration"])
    assert d["units"]["pitch_acceleration"] == "rad/s²"
    f = r.to_frame()
    assert list(f.columns) == ["speed_m_s", "output", "rms", "unit"] and len(f) == 2


def test_errors():
    with pytest.raises(ParameterError):
        response(load_vehicle("barbosa2012"), RoadSpectrum.iso_class("C"), -1.0)
    with pytest.raises(ParameterError):
        response(load_vehicle("barbosa2012"), RoadSpectrum.iso_class("C"), 10.0, band=(1.0, 0.1))
    with pytest.raises(ParameterError):
        response(load_vehicle("barbosa2012"), RoadSpectrum.iso_class("Z"), 10.0)
    tab = RoadSpectrum.tabulated([0.5, 1.0], [1e-6, 1e-6])
    with pytest.raises(AnalysisError):
        response(load_vehicle("barbosa2012"), tab, 10.0, band=(0.01, 0.1))


def _compute_calls():
    """Every compute function that takes a vehicle, called with the given vehicle and road."""
    from roadvib.decisions.condition import road_condition
    from roadvib.decisions.locate import locate
    from roadvib.decisions.plan import candidate_repairs, plan
    from roadvib.decisions.tuning_problem import TuningProblem
    from roadvib.profile import Profile
    from roadvib.response.along import comfort_along, response_along
    from roadvib.response.comfort import time_comfort
    from roadvib.response.critical import critical_speeds, harmful_wavelengths
    from roadvib.response.timedomain import simulate

    prof = Profile.from_arrays(np.zeros(2001), 0.1)
    return {
        "response": lambda veh, road: response(veh, road, 20.0),
        "response_along": lambda veh, road: response_along(veh, prof, 20.0),
        "comfort_along": lambda veh, road: comfort_along(veh, prof, 20.0),
        "simulate": lambda veh, road: simulate(veh, prof, 20.0),
        "time_comfort": lambda veh, road: time_comfort(veh, {"heave_acceleration": np.zeros(10)}, 100.0),
        "harmful_wavelengths": lambda veh, road: harmful_wavelengths(veh, 20.0),
        "critical_speeds": lambda veh, road: critical_speeds(veh),
        "locate": lambda veh, road: locate(veh, prof, 20.0),
        "road_condition": lambda veh, road: road_condition(veh, prof, [20.0]),
        "candidate_repairs": lambda veh, road: candidate_repairs(veh, prof, 20.0),
        "plan": lambda veh, road: plan(veh, prof, [20.0]),
        "TuningProblem": lambda veh, road: TuningProblem(veh, road, [20.0]),
    }


@pytest.mark.parametrize("name", sorted(_compute_calls()))
def test_compute_functions_take_a_vehicle_model_not_a_name(name):
    call = _compute_calls()[name]
    with pytest.raises(ParameterError, match=r"vehicle: expected a VehicleModel \(use roadvib.load_vehicle"):
        call("barbosa2012", RoadSpectrum.iso_class("C"))
    with pytest.raises(ParameterError, match="got NoneType"):
        call(None, RoadSpectrum.iso_class("C"))


@pytest.mark.parametrize("road", ["C", (64e-6, 2.0), None])
def test_response_takes_a_road_spectrum_or_profile_not_a_description(road):
    for name in ("barbosa2012", "fullcar_sedan"):  # one track; two tracks (track_inputs)
        with pytest.raises(ParameterError, match="road: expected a RoadSpectrum"):
            response(load_vehicle(name), road, 20.0)
    car = load_vehicle("barbosa2012")
    with pytest.raises(ParameterError, match="expected RoadSpectrum objects"):
        _compute_calls()["TuningProblem"](car, [road])
