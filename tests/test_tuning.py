"""Tests of roadvib.decisions.tuning: closed-form optimum of a base-excited oscillator, constraints,
map vs optimiser, Pareto front, sensitivity, tuned TOML."""

from __future__ import annotations

import math

import numpy as np
import pytest

from roadvib.decisions.tuning import design_map, pareto_front, sensitivity, tune
from roadvib.decisions.tuning_problem import TuningProblem
from roadvib.errors import ParameterError
from roadvib.road.input_spectrum import RoadSpectrum
from roadvib.vehicle import QuarterCar, QuarterCarParams, load_vehicle, write_vehicle_toml

M_BODY, K_SUSP, GD0, N0, V = 300.0, 20000.0, 256e-6, 0.1, 20.0


def _rigid_tyre_car(c: float = 1000.0) -> QuarterCar:
    # tyre 1e8 N/m under a 10 g wheel: wheel hop at ~16 kHz, far above the 2 kHz band top,
    # so the car is the single-DOF base-excited oscillator of the closed form
    return QuarterCar(QuarterCarParams(sprung_mass_kg=M_BODY, unsprung_mass_kg=0.01,
                                       suspension_stiffness_n_per_m=K_SUSP, suspension_damping_n_s_per_m=c,
                                       tyre_stiffness_n_per_m=1e8), name="sdof")


def _velocity_weighting(f: np.ndarray) -> np.ndarray:
    # |W|² = 1/ω² turns the acceleration PSD into the body velocity PSD
    return 1.0 / (2 * np.pi * f) ** 2


def _sdof_problem(**kw) -> TuningProblem:
    return TuningProblem(
        _rigid_tyre_car(), RoadSpectrum.power_law(GD0, 2.0), [V],
        variables=["suspension_damping_n_s_per_m"], bounds={"suspension_damping_n_s_per_m": (200.0, 30000.0)},
        weighting=_velocity_weighting, band=(1e-3, 100.0), points_per_decade=400, **kw,
    )


def test_closed_form_optimum_damping_white_velocity():
    """Closed form (Newland 1993, Appendix 1; Crandall & Mark 1963, Table 2.1).

    Base-excited oscillator ``m z̈ + c(ż − u̇) + k(z − u) = 0``. ISO 8608 with w = 2 is white
    road velocity: ``S_u̇(f) = (2πf)² Gd(f/V)/V = 4π² Gd(n0) n0² V`` (one-sided, per Hz).
    With ``s = iω``: body velocity ``ż = (c s + k)/(m s² + c s + k) · u̇`` and suspension
    travel ``z − u = −m s/(m s² + c s + k) · u̇``. The standard integral
    ``∫_{−∞}^{∞} |(b1 s + b0)/(a2 s² + a1 s + a0)|² dω = π (a0 b1² + a2 b0²)/(a0 a1 a2)``
    gives, with ``E[x²] = S_u̇/(4π) ∫_{−∞}^{∞} |H|² dω``,

        E[ż²] = S_u̇/4 · (c/m + k/c),        E[(z − u)²] = S_u̇/4 · m/c.

    ``E[ż²]`` is least at ``c* = √(k m)``, i.e. damping ratio ``ζ = c/(2√(km)) = 0.5``. The
    criterion "Wk-weighted acceleration" with the weighting replaced by ``|W|² = 1/ω²`` is
    exactly ``E[ż²]``, so the tuner must find ``c*``.
    """
    r = tune(_sdof_problem(), map_points=7)
    c_star = math.sqrt(K_SUSP * M_BODY)
    assert r.values[0] == pytest.approx(c_star, rel=0.02)
    s_v = 4 * math.pi**2 * GD0 * N0**2 * V
    ms_closed = s_v / 4 * (c_star / M_BODY + K_SUSP / c_star)
    assert r.optimum.objective[0] ** 2 == pytest.approx(ms_closed, rel=0.01)
    # at an interior optimum the normalised derivative of the criterion vanishes
    assert abs(r.sensitivity.of("suspension_damping_n_s_per_m")[0]) < 0.02


def test_travel_constraint_active_gives_closed_form_bound():
    """With ``3σ_travel ≤ L``: ``9 S_u̇ m /(4 c) ≤ L²`` ⇒ ``c ≥ 9 S_u̇ m /(4 L²)``; choose L so
    that this bound is 2 c*: the optimum sits on it (E[ż²] grows for c > c*)."""
    s_v = 4 * math.pi**2 * GD0 * N0**2 * V
    c_min = 2 * math.sqrt(K_SUSP * M_BODY)
    limit = math.sqrt(9 * s_v * M_BODY / (4 * c_min))
    r = tune(_sdof_problem(travel_limit_m=limit), map_points=7)
    assert r.values[0] == pytest.approx(c_min, rel=0.02)
    assert r.optimum.travel[0] <= limit * (1 + 1e-6)
    assert r.optimum.feasible[0]


@pytest.fixture(scope="module")
def half_problem() -> TuningProblem:
    return TuningProblem(load_vehicle("barbosa2012"), [RoadSpectrum.iso_class("C"), RoadSpectrum.iso_class("B")], np.array([60.0, 120.0]) / 3.6, road_weights=[1, 3],
                         variables=["front_suspension_damping_n_s_per_m", "rear_suspension_damping_n_s_per_m"],
                         travel_limit_m=0.05, tyre_load_limit=0.25, points_per_decade=60)


def test_constraints_honoured_and_map_agrees(half_problem):
    p = half_problem
    r = tune(p, map_points=4)
    e = r.optimum
    assert e.travel[0] <= 0.05 * (1 + 1e-6) and e.tyre[0] <= 0.25 * (1 + 1e-6)
    dm = design_map(p, p.variables, points=25)
    feasible = dm.evaluation.feasible
    assert feasible.any()
    best_map = dm.evaluation.objective[dm.best_index]
    # the optimiser is at least as good as any feasible map point, and not far from the best
    assert e.objective[0] <= best_map * (1 + 1e-6)
    assert e.objective[0] >= best_map * 0.97
    ratio = r.values / dm.values[dm.best_index]
    cell = (p.upper / p.lower) ** (1 / 24)
    assert np.all(ratio < cell**1.5) and np.all(ratio > cell**-1.5)
    # the evaluation of a single set equals the batched one
    one = p.evaluate(dm.values[7])
    assert one.objective[0] == pytest.approx(dm.evaluation.objective[7], rel=1e-12)


def test_weighting_matches_response_and_comfort(half_problem):
    """J for one road and speed equals roadvib.response.comfort's spectral a_w at the CG."""
    from roadvib.response.comfort import spectral_comfort

    p = TuningProblem(load_vehicle("barbosa2012"), RoadSpectrum.iso_class("C"), [25.0], points_per_decade=200)
    aw = p.evaluate(p.start).comfort[0, 0, 0]
    f = np.geomspace(0.25, 250.0, 6000)
    ref = spectral_comfort(load_vehicle("barbosa2012"), f, 25.0, RoadSpectrum.iso_class("C").temporal_psd(f, 25.0))
    assert aw == pytest.approx(ref.a_w_m_s2, rel=3e-3)


def test_pareto_front_is_a_trade_off(half_problem):
    front = pareto_front(half_problem, n=4)
    assert len(front) >= 2
    tyre = np.array([q.tyre_load_rms for q in front])
    comfort = np.array([q.comfort_m_s2 for q in front])
    assert np.all(np.diff(tyre) > 0) and np.all(np.diff(comfort) < 0)
    assert all(q.travel_m <= 0.05 * (1 + 1e-6) for q in front)


def test_sensitivity_matches_finite_difference(half_problem):
    p = half_problem
    x = p.start
    s = sensitivity(p, x)
    h = 1e-3
    x2 = x.copy()
    x2[0] *= math.exp(h)
    j0, j1 = p.evaluate(np.array([x, x2])).objective
    assert s.of(p.variables[0])[0] == s.objective[0] == pytest.approx((math.log(j1) - math.log(j0)) / h, rel=0.02, abs=1e-3)


def test_tuned_vehicle_toml_round_trip(tmp_path, half_problem):
    r = tune(half_problem, map_points=3)
    path = write_vehicle_toml(r.vehicle, tmp_path / "tuned.toml")
    car = load_vehicle(str(path))
    assert car.name == "barbosa2012-tuned"
    for k, v in zip(half_problem.variables, r.values, strict=True):
        assert car.params.model_dump()[k] == pytest.approx(v)
    d = r.to_dict()
    # the starting car breaks both limits; the tuned one meets them
    assert not d["start"]["feasible"] and d["optimum"]["feasible"]
    assert set(d["sensitivity"]) == set(half_problem.variables)


def test_bad_inputs():
    with pytest.raises(ParameterError):
        TuningProblem(load_vehicle("barbosa2012"), RoadSpectrum.iso_class("C"), [20.0], bounds={"body_mass_kg": (1.0, 2.0)})
    with pytest.raises(ParameterError):
        TuningProblem(load_vehicle("barbosa2012"), RoadSpectrum.iso_class("C"), [20.0], bounds={"front_suspension_damping_n_s_per_m": (3.0, 2.0)})
    with pytest.raises(ParameterError):
        TuningProblem(load_vehicle("barbosa2012"), RoadSpectrum.iso_class("C"), [-1.0])
