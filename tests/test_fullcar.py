"""Full car (7 DOF): reduction to the half car, roll, two-track time simulation vs spectral RMS."""

import numpy as np
import pytest

from roadvib.response import timedomain as timesim
from roadvib.road.coherence import TwoTrackSpectrum, generate_two_track, mean_square
from roadvib.standards import iso_8608
from roadvib.vehicle import FullCar, builtin_vehicle, load_vehicle
from roadvib.vehicle.library import vehicle_from_dict, vehicle_to_dict, vehicle_to_toml

F = np.geomspace(0.3, 30, 80)


@pytest.mark.parametrize("name", ["fullcar_barbosa2012", "fullcar_sedan"])
def test_identical_tracks_reduce_to_half_car(name):
    car = builtin_vehicle(name)
    half = car.half_car_equivalent()
    for out in ("heave", "pitch", "heave_acceleration", "front_suspension_travel"):
        full_out = {"front_suspension_travel": "front_left_suspension_travel"}.get(out, out)
        # same road under both sides: the left and right inputs of an axle add up (frf sums inputs)
        Hf = car.frf(F, [10.0, 30.0], [full_out]).values
        Hh = half.frf(F, [10.0, 30.0], [out]).values
        np.testing.assert_allclose(Hf, Hh, rtol=1e-9, atol=1e-12)
    Hroll = car.frf(F, [10.0, 30.0], ["roll", "roll_acceleration"]).values
    assert np.max(np.abs(Hroll)) < 1e-10


def test_barbosa_full_car_modes_contain_half_car_modes():
    car = builtin_vehicle("fullcar_barbosa2012")
    half = builtin_vehicle("barbosa2012")
    f_full = sorted(m.undamped_hz for m in car.modes())
    for m in half.modes():
        assert min(abs(f - m.undamped_hz) for f in f_full) < 1e-9
    labels = [m.label for m in car.modes()]
    assert {"bounce", "pitch", "roll"} <= set(labels)


def test_roll_appears_with_independent_tracks():
    car = builtin_vehicle("fullcar_sedan")
    n = np.linspace(0.01, 2.0, 400)
    g = iso_8608.gd(n, iso_8608.gd_n0_of_class("C"))
    coh1 = TwoTrackSpectrum.from_iso8608(iso_8608.gd_n0_of_class("C"), n, track_width_m=1.5,
                                         coherence=lambda n: np.ones_like(n))
    coh0 = TwoTrackSpectrum.from_iso8608(iso_8608.gd_n0_of_class("C"), n, track_width_m=1.5,
                                         coherence=lambda n: np.zeros_like(n))
    iso = TwoTrackSpectrum.from_iso8608(iso_8608.gd_n0_of_class("C"), n, track_width_m=1.5)
    outs = ["roll", "heave"]
    r1, r0, ri = (mean_square(car, s, 20.0, outs)[:, 0] for s in (coh1, coh0, iso))
    assert r1[0] < 1e-12 * r0[0]
    assert r0[0] > ri[0] > 0
    # heave with independent tracks: half the power of the coherent sum minus ... bounded
    assert r0[1] < r1[1]
    assert g.size == n.size


def test_anti_roll_bar_raises_roll_frequency_only():
    car = builtin_vehicle("fullcar_sedan")
    soft = car.with_params(front_anti_roll_bar_n_m_per_rad=0.0, rear_anti_roll_bar_n_m_per_rad=0.0)
    def freq(m, label):
        return next(x.undamped_hz for x in m.modes() if x.label == label)
    assert freq(car, "roll") > freq(soft, "roll") * 1.05
    assert freq(car, "bounce") == pytest.approx(freq(soft, "bounce"), rel=1e-9)


def test_static_loads_and_outputs():
    car = builtin_vehicle("fullcar_sedan")
    p = car.params
    total = (p.body_mass_kg + 2 * p.front_unsprung_mass_kg + 2 * p.rear_unsprung_mass_kg) * 9.80665
    assert car.static_tyre_loads_n().sum() == pytest.approx(total)
    names = car.output_names()
    for o in ("roll", "roll_acceleration", "body_rear_right", "front_left_tyre_load_ratio",
              "rear_right_suspension_travel"):
        assert o in names
    # low-frequency limit: the body follows a uniform lift of all four wheels
    Y = car.output_receptance(np.array([1e-3]), ["heave", "roll", "front_right_tyre_load_ratio"])
    np.testing.assert_allclose(Y[0, 0].sum(), 1.0, rtol=1e-5)
    assert abs(Y[0, 1].sum()) < 1e-8


def test_toml_round_trip():
    for name in ("fullcar_sedan", "fullcar_barbosa2012"):
        car = builtin_vehicle(name)
        import tomllib
        back = vehicle_from_dict(tomllib.loads(vehicle_to_toml(car)))
        assert isinstance(back, FullCar)
        for a, b in zip(car.matrices(), back.matrices(), strict=True):
            np.testing.assert_array_equal(a, b)
        assert vehicle_to_dict(back) == vehicle_to_dict(car)


def test_time_simulation_two_track_agrees_with_spectral_rms():
    car = load_vehicle("fullcar_sedan")
    prof, spec = generate_two_track(3000.0, 0.05, iso_8608.gd_n0_of_class("C"), track_width_m=1.55,
                                    band=(0.02, 4.0), seed=7)
    V = 20.0
    outs = ["heave_acceleration", "pitch_acceleration", "roll_acceleration",
            "front_left_suspension_travel", "rear_right_tyre_load_ratio"]
    ms = mean_square(car, spec, V, outs, dn=1.0 / (prof.n_samples * prof.dx))[:, 0]
    sim = timesim.simulate(car, prof, V, outputs=outs).skip(skip_s=10.0)
    for i, o in enumerate(outs):
        assert sim.rms_of(o) == pytest.approx(np.sqrt(ms[i]), rel=0.03), o
