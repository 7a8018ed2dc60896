"""Time-domain simulation: exact FOH discretisation vs lsim, solve_ivp, FRF and spectral RMS."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.integrate
import scipy.signal

from roadvib.errors import AnalysisError, ParameterError
from roadvib.profile import Profile
from roadvib.profile.generate import iso8608_profile
from roadvib.response.comfort import spectral_comfort, time_comfort
from roadvib.response.timedomain import (
    discretize_foh,
    quasi_static_state,
    road_inputs,
    simulate,
    simulate_inputs,
)
from roadvib.vehicle import load_vehicle

OUTS = ("heave", "pitch_velocity", "heave_acceleration", "pitch_acceleration", "front_tyre_force",
        "rear_suspension_travel")


def _damped_tyre_car():
    return load_vehicle("barbosa2012").with_params(front_tyre_damping_n_s_per_m=300.0,
                                                   rear_tyre_damping_n_s_per_m=250.0)


def _short_road(n: int = 1500, dx: float = 0.02, seed: int = 3) -> Profile:
    rng = np.random.default_rng(seed)
    return Profile.from_arrays(np.cumsum(rng.normal(size=n)) * 1e-3, dx)


def test_discretisation_matches_scipy_cont2discrete_foh() -> None:
    car = load_vehicle("barbosa2012")
    A, B, _, _ = car.state_space(["heave"])
    m = B.shape[1] // 2
    dt = 1e-3
    Phi, G0, G1 = discretize_foh(A, B, dt)
    Ad, Bd, *_ = scipy.signal.cont2discrete((A, B[:, :m], np.eye(A.shape[0]), 0), dt, method="zoh")
    np.testing.assert_allclose(Phi, Ad, rtol=1e-12, atol=1e-14)
    # constant input (u̇ = 0): FOH and ZOH agree, G0 + G1 = the ZOH input matrix
    np.testing.assert_allclose(G0 + G1, Bd, rtol=1e-10, atol=1e-14 * np.abs(Bd).max())


@pytest.mark.parametrize("car", [load_vehicle("barbosa2012"), _damped_tyre_car(), load_vehicle("golden_car")],
                         ids=["half", "half-tyre-damping", "quarter"])
def test_agrees_with_lsim_sample_by_sample(car) -> None:
    road = _short_road()
    outs = [o for o in OUTS if o in car.output_names()] or ["heave", "heave_acceleration", "tyre_force"]
    if car.model_type == "quarter_car":
        outs = ["heave", "heave_acceleration", "wheel_velocity", "tyre_force"]
    r = simulate(car, road, 15.0, outputs=outs)
    _x, u = road_inputs(car, road)
    A, B, C, D = car.state_space(outs)
    m = u.shape[1]
    B1, B2 = B[:, :m], B[:, m:]
    # riding on the road: simulate's own start (its rule is tested in test_start_state_rule)
    x0 = quasi_static_state(car, u, r.dt)
    # x̃ = x − B2 u turns the u̇ input into a u input that lsim interpolates linearly (FOH)
    sys = scipy.signal.StateSpace(A, A @ B2 + B1, np.eye(A.shape[0]), 0 * (A @ B2 + B1))
    _, xt, _ = scipy.signal.lsim(sys, u, r.time_s, X0=x0 - B2 @ u[0], interp=True)
    X_ref = xt + (B2 @ u.T).T
    _Y, X = simulate_inputs(car, u, r.dt, outs, states=True)
    scale = np.abs(X_ref).max(axis=0) + 1e-300
    np.testing.assert_allclose(X / scale, X_ref / scale, atol=1e-9)
    rate = np.vstack([np.diff(u, axis=0), (u[-1] - u[-2])[None]]) / r.dt
    Y_ref = C @ X_ref.T + D[:, :m] @ u.T + D[:, m:] @ rate.T
    for i in range(len(outs)):
        np.testing.assert_allclose(r.values[i], Y_ref[i], rtol=1e-8, atol=1e-9 * np.abs(Y_ref[i]).max())


def test_agrees_with_solve_ivp_on_a_short_piece() -> None:
    car = _damped_tyre_car()
    road = _short_road(n=400, dx=0.05, seed=5)
    V = 20.0
    outs = ["heave", "pitch", "front_unsprung_velocity", "heave_acceleration"]
    r = simulate(car, road, V, outputs=outs)
    _, u = road_inputs(car, road)
    A, B, C, D = car.state_space(outs)
    m = u.shape[1]
    dt = r.dt
    x = quasi_static_state(car, u, dt)
    X_ref = [x]
    for k in range(u.shape[0] - 1):  # one segment at a time: u linear, u̇ constant
        s = (u[k + 1] - u[k]) / dt

        def rhs(t, y, k=k, s=s):
            return A @ y + B @ np.concatenate([u[k] + s * t, s])

        sol = scipy.integrate.solve_ivp(rhs, (0.0, dt), X_ref[-1], method="DOP853", rtol=1e-11, atol=1e-14)
        X_ref.append(sol.y[:, -1])
    X_ref = np.array(X_ref)
    rate = np.vstack([np.diff(u, axis=0), (u[-1] - u[-2])[None]]) / dt
    Y_ref = C @ X_ref.T + D[:, :m] @ u.T + D[:, m:] @ rate.T
    for i in range(len(outs)):
        np.testing.assert_allclose(r.values[i], Y_ref[i], rtol=1e-7, atol=1e-8 * np.abs(Y_ref[i]).max())


@pytest.mark.parametrize("wavelength", [34.0, 6.0, 2.5])
def test_sinusoidal_road_steady_state_matches_frf(wavelength: float) -> None:
    car = load_vehicle("barbosa2012")
    V, dx, a = 120 / 3.6, 0.01, 0.005
    L = 8.0 * 33.3 + 60 * wavelength  # long enough for transients to die out
    x = np.arange(0.0, L, dx)
    road = Profile.from_arrays(a * np.sin(2 * np.pi * x / wavelength), dx)
    outs = ["heave", "pitch", "heave_acceleration", "front_suspension_travel"]
    r = simulate(car, road, V, outputs=outs)
    f = V / wavelength
    H = car.frf([f], V, outs).values[:, 0, 0]
    tail = r.time_s >= r.time_s[-1] - 20 * wavelength / V
    # the front wheel at time t is at chainage x0 + V t: road phase at the front wheel
    ph = 2 * np.pi * r.distance_m[tail] / wavelength
    basis = np.column_stack([np.sin(ph), np.cos(ph)])
    for i, _o in enumerate(outs):
        coef, *_ = np.linalg.lstsq(basis, r.values[i, tail], rcond=None)
        # u = a sin(ph) = Im(a e^{i ph}); y = Im(a H e^{i ph}) = a(Re H sin + Im H cos)
        assert coef[0] == pytest.approx(a * H[i].real, abs=2e-4 * a * abs(H[i]) + 1e-15)
        assert coef[1] == pytest.approx(a * H[i].imag, abs=2e-4 * a * abs(H[i]) + 1e-15)


def test_random_road_rms_matches_spectral_within_3_percent() -> None:
    car = load_vehicle("barbosa2012")
    V, dx = 25.0, 0.02
    band = (0.02, 12.0)
    gd = 256e-6  # class C
    road = iso8608_profile(3000.0, dx, gd_n0=gd, band=band, seed=2012)
    outs = ["heave_acceleration", "pitch_acceleration", "front_suspension_travel", "front_tyre_force",
            "body_rear"]
    r = simulate(car, road, V, outputs=outs)
    skip = 200.0  # m of initial transient
    rms_t = r.skip(skip_m=skip)
    n = np.geomspace(band[0], band[1], 40001)
    f = n * V
    H = car.frf(f, V, outs).values[:, 0, :]
    G = gd * (n / 0.1) ** -2
    for i, o in enumerate(outs):
        rms_s = float(np.sqrt(np.trapezoid(np.abs(H[i]) ** 2 * G, n)))
        assert rms_t.rms[i] == pytest.approx(rms_s, rel=0.03), o
    # the same for ISO 2631-1 weighted comfort (time vs spectral)
    S = G / V
    spec = spectral_comfort(car, f, V, S)
    hist = simulate(car, road, V, outputs=["heave_acceleration", "pitch_acceleration"]).skip(skip_m=skip).histories
    tim = time_comfort(car, hist, 1.0 / r.dt)
    assert tim.method == "time" and spec.method == "spectral"
    assert tim.a_w_m_s2 == pytest.approx(spec.a_w_m_s2, rel=0.03)
    assert tim.at("cg").a_w_of("ry") == pytest.approx(spec.at("cg").a_w_of("ry"), rel=0.03)


def test_initial_state_is_static_equilibrium_on_a_flat_offset_road() -> None:
    car = load_vehicle("barbosa2012")
    road = Profile.from_arrays(np.full(2000, 0.07), 0.01)
    r = simulate(car, road, 10.0, outputs=["heave", "pitch", "front_unsprung", "heave_acceleration"])
    np.testing.assert_allclose(r["heave"], 0.07, rtol=1e-12)
    np.testing.assert_allclose(r["front_unsprung"], 0.07, rtol=1e-12)
    np.testing.assert_allclose(r["pitch"], 0.0, atol=1e-14)
    np.testing.assert_allclose(r["heave_acceleration"], 0.0, atol=1e-10)


def test_rear_wheel_reads_the_road_L_behind_and_start_when_all_axles_on() -> None:
    car = load_vehicle("barbosa2012")
    L = car.params.L
    road = _short_road(n=1000, dx=0.01)
    x, u = road_inputs(car, road)
    assert x[0] == pytest.approx(road.start + L)
    np.testing.assert_allclose(u[:, 0], np.interp(x, road.distance, road.elevation[0]), atol=1e-15)
    np.testing.assert_allclose(u[:, 1], np.interp(x - L, road.distance, road.elevation[0]), atol=1e-15)
    # an offset that is not on the grid interpolates
    road3 = _short_road(n=1000, dx=0.03)
    x3, u3 = road_inputs(car, road3)
    np.testing.assert_allclose(u3[:, 1], np.interp(x3 - L, road3.distance, road3.elevation[0]), atol=1e-15)


def test_result_object() -> None:
    car = load_vehicle("barbosa2012")
    road = _short_road(n=3000, dx=0.01)
    r = simulate(car, road, 20.0, outputs=["heave_acceleration", "pitch"])
    assert r.values.shape == (2, r.time_s.size) and r.units == ("m/s²", "rad")
    assert r.dt == pytest.approx(0.01 / 20.0)
    after = r.skip(skip_s=0.5)
    tail = r["pitch"][r.time_s >= 0.5 - 1e-12]
    assert after.rms_of("pitch") == pytest.approx(float(np.sqrt(np.mean(tail ** 2))))
    assert after.rms[1] == after.rms_of("pitch") and after.time_s[0] == pytest.approx(0.5)
    assert after.rms.shape == (2,) and r.rms[1] == pytest.approx(float(np.sqrt(np.mean(r["pitch"] ** 2))))
    np.testing.assert_array_equal(after.histories["pitch"], tail)
    d = r.to_dict(histories=True, skip_s=0.5)
    assert set(d["rms"]) == {"heave_acceleration", "pitch"} and d["units"]["pitch"] == "rad"
    assert d["rms"]["pitch"] == after.rms_of("pitch") and d["n_samples"] == r.time_s.size
    assert len(d["histories"]["time_s"]) == r.time_s.size
    df = r.to_frame()
    assert list(df.columns) == ["time_s", "distance_m", "heave_acceleration", "pitch"]
    with pytest.raises(AnalysisError):
        r.skip(skip_s=1e6)
    with pytest.raises(ParameterError):
        r["heave"]


def test_errors() -> None:
    car = load_vehicle("barbosa2012")
    road = _short_road(n=100, dx=0.01)  # 1 m: shorter than the 2.4 m wheelbase
    with pytest.raises(AnalysisError, match="shorter"):
        simulate(car, road, 10.0)
    road = _short_road(n=1000, dx=0.01)
    with pytest.raises(ParameterError, match="speed"):
        simulate(car, road, 0.0)
    with pytest.raises(ParameterError, match="unknown output"):
        simulate(car, road, 10.0, outputs=["nope"])


def test_start_state_rule() -> None:
    """Equilibrium on the first heights; velocity from the least-squares road rate over the
    first 0.1 s: exact on a straight ramp, and not set by one step of texture."""
    car = load_vehicle("barbosa2012")
    _, _, K, Ku, _ = car.matrices()
    dt = 0.003
    t = dt * np.arange(200)
    ramp = np.column_stack([0.01 + 0.02 * t, -0.005 + 0.02 * t])  # 0.02 m/s at both wheels
    x = quasi_static_state(car, ramp, dt)
    n = K.shape[0]
    assert np.allclose(x[:n], np.linalg.solve(K, Ku @ ramp[0]), rtol=1e-12, atol=1e-15)
    assert np.allclose(x[n:], np.linalg.solve(K, Ku @ ramp[1] - Ku @ ramp[0]) / dt, rtol=1e-9, atol=1e-15)
    rough = ramp.copy()
    rough[1] += 0.002  # one 2 mm texture step: its rate alone would be 0.67 m/s
    x2 = quasi_static_state(car, rough, dt)
    v_first = np.linalg.solve(K, Ku @ (rough[1] - rough[0])) / dt
    assert np.max(np.abs(x2[n:] - x[n:])) < 0.05 * np.max(np.abs(v_first - x[n:]))


@pytest.mark.parametrize("name", ["barbosa2012", "fullcar_sedan", "truck_3axle_walking_beam"])
def test_modal_form_is_block_diagonal_at_every_speed_and_equals_the_dense_steps(name, monkeypatch):
    """The fast path (2x2 modal blocks) holds at every speed, not only where round-off
    happens to leave the off-block entries below 1e-13 (at 0.01 m / 33.333 m/s it did not,
    and the dense 8x8 fallback ran 8x slower); its outputs equal the dense recursion's."""
    from roadvib.response import timedomain as td

    car = load_vehicle(name)
    outs = car.output_names()[:2]
    A, B, _, _ = car.state_space(outs)
    for v in [*np.linspace(5.0, 60.0, 120).tolist(), 33.333]:
        Phi, _, _ = discretize_foh(A, B, 0.01 / v)
        _, _, _, lo, hi = td._modal_form(Phi)
        assert np.all(hi - lo <= 2), v
    x = np.arange(0.0, 300.0, 0.01)
    road = Profile.from_arrays(np.vstack([0.01 * np.sin(2 * np.pi * x / 7.0),
                                          0.008 * np.sin(2 * np.pi * x / 11.0)]), 0.01)
    _, u = road_inputs(car, road)
    fast, _ = simulate_inputs(car, u, 0.01 / 33.333, outs)
    eye = np.eye(A.shape[0])
    monkeypatch.setattr(td, "_modal_form", lambda Phi: (eye, eye, np.ascontiguousarray(Phi),
                                                        np.zeros(len(Phi), np.int64),
                                                        np.full(len(Phi), len(Phi), np.int64)))
    dense, _ = simulate_inputs(car, u, 0.01 / 33.333, outs)
    np.testing.assert_allclose(fast, dense, rtol=1e-9, atol=1e-12 * np.abs(dense).max())
