"""FRFs with wheelbase delay: state-space cross-check, limits, reductions, reciprocity."""

import numpy as np
import pytest

from roadvib.response.power import band_rms
from roadvib.vehicle import (
    HalfCar,
    HalfCarParams,
    QuarterCar,
    QuarterCarParams,
    kernels,
    load_vehicle,
)
from roadvib.vehicle.frf import FRF
from roadvib.vehicle.sweep import batch_output_receptance

F = np.geomspace(0.05, 40.0, 400)


def state_space_frf(v, outputs, f, speed):
    """Independent evaluation: C (iωI − A)⁻¹ B + D on inputs [u, u̇], then delays."""
    A, B, Cy, Dy = v.state_space(outputs)
    m = len(v.input_offsets_m())
    out = np.zeros((len(outputs), f.size), dtype=complex)
    for i, fi in enumerate(f):
        w = 2 * np.pi * fi
        T = Cy @ np.linalg.solve(1j * w * np.eye(A.shape[0]) - A, B) + Dy  # (o, 2m)
        per_input = T[:, :m] + 1j * w * T[:, m:]
        out[:, i] = per_input @ np.exp(-1j * w * v.input_offsets_m() / speed)
    return out


@pytest.mark.parametrize("speed", [7.1, 33.3])
def test_direct_solve_equals_state_space(speed):
    v = load_vehicle()
    outs = ["heave", "pitch", "front_suspension_travel", "rear_tyre_force", "body_front_velocity",
            "heave_acceleration", "pitch_acceleration"]
    H = v.frf(F, speed, outs).values[:, 0]
    ref = state_space_frf(v, outs, F, speed)
    np.testing.assert_allclose(H, ref, rtol=1e-9, atol=1e-12 * np.abs(ref).max())


def test_python_control_agrees():
    ct = pytest.importorskip("control")
    v = load_vehicle()
    outs = ["heave", "pitch"]
    A, B, Cy, Dy = v.state_space(outs)
    w = 2 * np.pi * F
    resp = np.asarray(ct.frequency_response(ct.ss(A, B, Cy, Dy), w).complex)
    Hu = resp[:, :2, :] + 1j * w * resp[:, 2:, :]
    ref = np.einsum("ojf,jf->of", Hu, np.exp(-1j * np.outer(v.input_offsets_m(), w) / 20.0))
    np.testing.assert_allclose(v.frf(F, 20.0, outs).values[:, 0], ref, rtol=1e-9)


def test_low_frequency_limits():
    v = load_vehicle()
    f = np.array([1e-4, 1e-3])
    V = 33.3
    res = v.frf(f, V, ["heave", "pitch"])
    np.testing.assert_allclose(res["heave"][0], 1.0, rtol=1e-3)
    np.testing.assert_allclose(res["pitch"][0], 1j * 2 * np.pi * f / V, rtol=1e-3)


def test_inertance_is_omega_squared_receptance():
    v = load_vehicle()
    r = v.frf(F, 30.0, ["heave"], kind="receptance")["heave"]
    i = v.frf(F, 30.0, ["heave"], kind="inertance")["heave"]
    np.testing.assert_allclose(i, r * (2 * np.pi * F) ** 2)
    # and the acceleration output is −ω²H (same magnitude)
    a = v.frf(F, 30.0, ["heave_acceleration"])["heave_acceleration"]
    np.testing.assert_allclose(a, -r * (2 * np.pi * F) ** 2, rtol=1e-10)


def symmetric_half_car(**kw):
    p = dict(body_mass_kg=750.0, pitch_inertia_kg_m2=360.0, cg_to_front_axle_m=1.2,
             cg_to_rear_axle_m=1.2, front_unsprung_mass_kg=30.0, rear_unsprung_mass_kg=30.0,
             front_suspension_stiffness_n_per_m=18250.0, rear_suspension_stiffness_n_per_m=18250.0,
             front_suspension_damping_n_s_per_m=912.5, rear_suspension_damping_n_s_per_m=912.5,
             front_tyre_stiffness_n_per_m=150e3, rear_tyre_stiffness_n_per_m=150e3,
             front_tyre_damping_n_s_per_m=50.0, rear_tyre_damping_n_s_per_m=50.0)
    p.update(kw)
    return HalfCar(HalfCarParams(**p))


def test_symmetric_half_car_at_zero_delay_is_a_quarter_car_with_half_the_body():
    half = symmetric_half_car()
    quarter = QuarterCar(QuarterCarParams(
        sprung_mass_kg=375.0, unsprung_mass_kg=30.0, suspension_stiffness_n_per_m=18250.0,
        suspension_damping_n_s_per_m=912.5, tyre_stiffness_n_per_m=150e3, tyre_damping_n_s_per_m=50.0))
    V = 1e9  # T = L/V → 0
    np.testing.assert_allclose(half.frf(F, V, ["heave"])["heave"], quarter.frf(F, V, ["heave"])["heave"], rtol=1e-6)
    np.testing.assert_allclose(
        half.frf(F, V, ["front_suspension_travel"]).values, quarter.frf(F, V, ["suspension_travel"]).values,
        rtol=1e-6, atol=1e-12)
    assert np.max(np.abs(half.frf(F, V, ["pitch"])["pitch"])) < 1e-6


def test_rigid_car_shows_the_pure_wheelbase_filters():
    # very stiff suspension and tyres: the body follows the road, so at frequencies far below
    # the modes heave = (u1 + u2)/2 → |cos(π f L / V)| and pitch = (u1 − u2)/L → (2/L)|sin(π f L/V)|
    stiff = symmetric_half_car(front_suspension_stiffness_n_per_m=1e12, rear_suspension_stiffness_n_per_m=1e12,
                               front_tyre_stiffness_n_per_m=1e12, rear_tyre_stiffness_n_per_m=1e12)
    f = np.linspace(0.1, 20.0, 300)
    V, L = 7.1, 2.4
    res = stiff.frf(f, V, ["heave", "pitch"])
    np.testing.assert_allclose(np.abs(res["heave"][0]), np.abs(np.cos(np.pi * f * L / V)), atol=1e-5)
    np.testing.assert_allclose(np.abs(res["pitch"][0]), 2 / L * np.abs(np.sin(np.pi * f * L / V)), atol=1e-5)


def test_reciprocity_of_the_dynamic_stiffness():
    v = load_vehicle()
    M, C, K, _, _ = v.matrices()
    for A in (M, C, K):
        np.testing.assert_array_equal(A, A.T)
    for fi in (0.7, 1.9, 11.8):
        w = 2 * np.pi * fi
        Hm = np.linalg.inv(K - w**2 * M + 1j * w * C)
        np.testing.assert_allclose(Hm, Hm.T, rtol=1e-12, atol=1e-18)


def test_speed_sweep_equals_single_speeds():
    v = load_vehicle()
    speeds = [5.0, 17.0, 33.3]
    sweep = v.frf(F, speeds, ["heave", "pitch"]).values
    for k, s in enumerate(speeds):
        np.testing.assert_allclose(sweep[:, k], v.frf(F, s, ["heave", "pitch"]).values[:, 0])


def test_weighted_power_equals_direct_sum():
    rng = np.random.default_rng(3)
    v = load_vehicle()
    outs = ["heave_acceleration", "pitch_acceleration"]
    speeds = np.array([7.1, 24.0, 33.3])
    W = rng.uniform(0, 1, (speeds.size, F.size))
    Y = v.output_receptance(F, outs)
    got = kernels.weighted_power(Y, 2 * np.pi * F, v.input_offsets_m(), speeds, W)
    H = v.frf(F, speeds, outs).values
    ref = np.sum(np.abs(H) ** 2 * W[None], axis=-1)
    np.testing.assert_allclose(got, ref, rtol=1e-10)


def test_parameter_batch_equals_one_by_one():
    base = load_vehicle()
    models = [base.with_params(front_suspension_stiffness_n_per_m=k) for k in (15e3, 18.25e3, 22e3)]
    outs = ["heave_acceleration", "rear_tyre_load_ratio"]
    Y = batch_output_receptance(models, F, outs)
    for i, m in enumerate(models):
        np.testing.assert_allclose(Y[i], m.output_receptance(F, outs), rtol=1e-12)
    # an FRF of the parameter sets (one geometry) through the power kernel: the RMS of each
    # set equals the trapezoid integral of its own |H|² S
    S = np.ones((2, F.size))
    frf = FRF.from_model(base, F, np.array([10.0, 30.0]), outs, receptance=Y)
    P = band_rms(frf, S)
    for i, m in enumerate(models):
        ref = np.trapezoid(np.abs(m.frf(F, [10.0, 30.0], outs).values) ** 2, F, axis=-1)
        np.testing.assert_allclose(P[i] ** 2, ref, rtol=1e-10)


def test_tyre_force_and_load_ratio():
    v = load_vehicle()
    f = np.array([1e-3])
    # at very low frequency the whole car follows the road: the tyres carry its inertia force,
    # F_front + F_rear = m_total z̈ = −ω² m_total per metre of road
    r = v.frf(f, 1e6, ["front_tyre_force", "rear_tyre_force"])
    total = r["front_tyre_force"][0, 0] + r["rear_tyre_force"][0, 0]
    w0 = 2 * np.pi * f[0]
    assert total.real == pytest.approx(-(750 + 60) * w0**2, rel=1e-3)
    w = v.static_tyre_loads_n()
    assert w.sum() == pytest.approx((750 + 60) * 9.80665)
    assert w[0] == pytest.approx((30 + 750 * 1.4 / 2.4) * 9.80665)
    r = v.frf(F, 30.0, ["front_tyre_force", "front_tyre_load_ratio"])
    np.testing.assert_allclose(r["front_tyre_load_ratio"], r["front_tyre_force"] / w[0])


def test_bad_frequencies_and_speeds():
    from roadvib.errors import ParameterError

    v = load_vehicle()
    with pytest.raises(ParameterError, match="speed"):
        v.frf(F, 0.0)
    with pytest.raises(ParameterError, match="frequenc"):
        v.frf([0.0, 1.0], 10.0)
    with pytest.raises(ParameterError, match="unknown output 'roll'"):
        v.frf(F, 10.0, ["roll"])
