"""The spectral power kernel (roadvib.response.power) against independent references: a
brute-force per-input double sum, the half car on identical tracks, and the trapezoidal
integral of the PSD."""

import numpy as np
import pytest

from roadvib.errors import ParameterError
from roadvib.response.power import band_rms, clipped_trapezoid_weights, output_spectra
from roadvib.response.spectral import response
from roadvib.road.input_spectrum import RoadSpectrum
from roadvib.vehicle import builtin_vehicle
from roadvib.vehicle.frf import FRF


def random_frf(rng, *, n_out=3, n_in=4, n_tracks=2, speeds=(7.0, 19.0, 31.0), n_f=60, lead=()):
    f = np.sort(rng.uniform(0.2, 30.0, n_f))
    Y = rng.standard_normal((*lead, n_out, n_in, n_f)) + 1j * rng.standard_normal((*lead, n_out, n_in, n_f))
    x = np.concatenate([[0.0], np.sort(rng.uniform(0.1, 5.0, n_in - 1))])
    tracks = np.arange(n_in) % n_tracks
    return FRF(f, np.array(speeds), tuple(f"o{i}" for i in range(n_out)), Y, x, tracks)


def random_csd(rng, g, n_v, n_f):
    """Hermitian, positive semi-definite ``A Aᴴ`` at every speed and frequency, (g, g, V, f)."""
    A = rng.standard_normal((n_v, n_f, g, g)) + 1j * rng.standard_normal((n_v, n_f, g, g))
    S = A @ np.conj(np.swapaxes(A, -1, -2))
    return np.moveaxis(S, (0, 1), (2, 3))


def brute_force_psd(frf, csd):
    """``Σ_j Σ_k H_j S_{t_j t_k} H_k*`` with ``H_j = Y_j exp(−2πi f x_j / V)``, by loops."""
    Y, f, v = frf.receptance, frf.frequency_hz, frf.speeds_m_s
    o, m = Y.shape[-3:-1]
    out = np.zeros((*Y.shape[:-3], o, v.size, f.size), dtype=complex)
    for iv, V in enumerate(v):
        H = [Y[..., :, j, :] * np.exp(-2j * np.pi * f * frf.input_offsets_m[j] / V) for j in range(m)]
        for j in range(m):
            for k in range(m):
                s = csd[frf.input_tracks[j], frf.input_tracks[k], iv]
                out[..., iv, :] += H[j] * s * np.conj(H[k])
    assert np.max(np.abs(out.imag)) <= 1e-9 * np.max(np.abs(out.real))
    return out.real


def trapezoid_on_band(f, g, lo, hi):
    """∫_lo^hi of the piecewise-linear interpolant of ``g`` on ``f`` (independent of the
    kernel's weights): the edges interpolated, then the trapezoid rule."""
    inside = (f > lo) & (f < hi)
    x = np.concatenate([[lo], f[inside], [hi]])
    y = np.concatenate([[np.interp(lo, f, g)], g[inside], [np.interp(hi, f, g)]])
    return np.trapezoid(y, x)


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_spectra_equal_the_per_input_double_sum(seed):
    rng = np.random.default_rng(seed)
    frf = random_frf(rng)
    csd = random_csd(rng, 2, 3, frf.frequency_hz.size)
    ref = brute_force_psd(frf, csd)
    np.testing.assert_allclose(output_spectra(frf, csd), ref, rtol=1e-10, atol=1e-12 * np.abs(ref).max())
    # a PSD: every track that PSD, different tracks uncorrelated (S_ab = δ_ab S)
    S = rng.uniform(0.1, 1.0, (3, frf.frequency_hz.size))
    diag = np.zeros_like(csd)
    diag[0, 0] = diag[1, 1] = S
    ref = brute_force_psd(frf, diag)
    np.testing.assert_allclose(output_spectra(frf, S), ref, rtol=1e-10, atol=1e-12 * np.abs(ref).max())


@pytest.mark.parametrize("seed", [3, 4])
def test_rms_equals_the_trapezoid_integral_of_the_brute_force_psd(seed):
    rng = np.random.default_rng(seed)
    frf = random_frf(rng)
    f, v = frf.frequency_hz, frf.speeds_m_s
    csd = random_csd(rng, 2, v.size, f.size)
    lo, hi = rng.uniform(f[2], f[10], v.size), rng.uniform(f[-10], f[-2], v.size)
    w2 = rng.uniform(0.0, 2.0, f.size)
    psd = brute_force_psd(frf, csd)
    got = band_rms(frf, csd, (lo, hi), weighting=w2)
    for i in range(v.size):
        ref = [trapezoid_on_band(f, w2 * psd[o, i], lo[i], hi[i]) for o in range(psd.shape[0])]
        np.testing.assert_allclose(got[:, i] ** 2, ref, rtol=1e-10)
    # default band: the plain trapezoid rule over the whole grid
    np.testing.assert_allclose(band_rms(frf, csd) ** 2, np.trapezoid(psd, f, axis=-1), rtol=1e-10)


def test_parameter_sets_on_leading_axes():
    rng = np.random.default_rng(5)
    frf = random_frf(rng, lead=(4,))
    csd = random_csd(rng, 2, 3, frf.frequency_hz.size)
    psd, rms = output_spectra(frf, csd), band_rms(frf, csd)
    assert psd.shape == (4, 3, 3, frf.frequency_hz.size) and rms.shape == (4, 3, 3)
    for p in range(4):
        one = FRF(frf.frequency_hz, frf.speeds_m_s, frf.outputs, frf.receptance[p], frf.input_offsets_m,
                  frf.input_tracks)
        np.testing.assert_allclose(psd[p], brute_force_psd(one, csd), rtol=1e-10, atol=1e-12 * np.abs(psd).max())
        np.testing.assert_allclose(rms[p], band_rms(one, csd), rtol=1e-12)


@pytest.mark.parametrize("name", ["fullcar_barbosa2012", "fullcar_sedan"])
def test_identical_tracks_give_the_half_car_equivalent(name):
    car = builtin_vehicle(name)
    half = car.half_car_equivalent()
    f = np.geomspace(0.3, 40.0, 500)
    v = np.array([12.0, 27.0])
    S = 1e-5 / (1 + f[None, :] / v[:, None]) ** 2 / v[:, None]  # any PSD, (V, f)
    identical = np.broadcast_to(S, (2, 2, *S.shape)).astype(complex)
    outs = ["heave_acceleration", "pitch_acceleration", "heave"]
    full = car.frf(f, v, outs)
    ref_frf = half.frf(f, v, outs)
    explicit = np.abs(ref_frf.values) ** 2 * S  # |Σ_j H_j|² S of the half car
    np.testing.assert_allclose(output_spectra(full, identical), explicit, rtol=1e-8, atol=1e-14)
    np.testing.assert_allclose(output_spectra(ref_frf, S), explicit, rtol=1e-12)
    band = (v * 0.02, v * 2.0)
    np.testing.assert_allclose(band_rms(full, identical, band), band_rms(ref_frf, S, band), rtol=1e-8)
    # no roll on identical tracks; with independent tracks the roll is excited
    roll = car.frf(f, v, ["roll_acceleration"])
    # (the mean square cancels to round-off, ~1e-16 of the independent one: RMS ~1e-8)
    assert np.all(band_rms(roll, identical, band) < 1e-6 * band_rms(roll, S, band))


def test_response_rms_is_the_trapezoid_integral_of_its_psd():
    """Parseval on the response grid: RMS² from the kernel against the trapezoid integral of
    the kept PSD between each speed's band edges (one- and two-track vehicles)."""
    for vehicle in ("barbosa2012", "fullcar_sedan"):
        r = response(builtin_vehicle(vehicle), RoadSpectrum.iso_class("C"), [15.0, 30.0],
                     outputs=["heave_acceleration", "pitch"], points_per_decade=200)
        n1, n2 = r.band_cycles_per_m
        for k, v in enumerate(r.speeds_m_s):
            for i in range(len(r.outputs)):
                ref = trapezoid_on_band(r.frequency_hz, r.psd[i, k], v * n1, v * n2)
                assert r.rms[i, k] ** 2 == pytest.approx(ref, rel=1e-10)


def test_inertance_kind_scales_by_omega_squared():
    car = builtin_vehicle("barbosa2012")
    f = np.geomspace(0.5, 20.0, 300)
    rec = car.frf(f, 20.0, ["heave"])
    ine = car.frf(f, 20.0, ["heave"], kind="inertance")
    S = np.full(f.size, 1e-6)
    np.testing.assert_allclose(output_spectra(ine, S), output_spectra(rec, S) * (2 * np.pi * f) ** 4, rtol=1e-12)
    acc = car.frf(f, 20.0, ["heave_acceleration"])
    np.testing.assert_allclose(band_rms(ine, S), band_rms(acc, S), rtol=1e-10)


def test_clipped_trapezoid_is_exact_for_piecewise_linear_integrands():
    rng = np.random.default_rng(6)
    f = np.sort(rng.uniform(0.0, 10.0, 40))
    g = rng.standard_normal(f.size)
    lo, hi = np.array([f[3] + 0.3 * (f[4] - f[3]), f[0]]), np.array([f[30] + 0.6 * (f[31] - f[30]), f[-1]])
    w = clipped_trapezoid_weights(f, lo, hi)
    for i in range(2):
        assert w[i] @ g == pytest.approx(trapezoid_on_band(f, g, lo[i], hi[i]), rel=1e-12)


def test_bad_road_input_is_a_parameter_error():
    rng = np.random.default_rng(7)
    frf = random_frf(rng)
    with pytest.raises(ParameterError, match="road_csd"):
        output_spectra(frf, np.ones(frf.frequency_hz.size + 1))
    with pytest.raises(ParameterError, match="road_csd"):
        band_rms(frf, np.ones((1, 1, frf.frequency_hz.size)))  # one track for a vehicle on two
    with pytest.raises(ParameterError, match="weighting"):
        band_rms(frf, np.ones(frf.frequency_hz.size), weighting=np.ones(3))


def _each_road(fn, frf, road, n_axes, **kw):
    """``fn`` of every road of ``road`` (``n_axes`` leading road axes) alone, stacked."""
    shape = road.shape[:n_axes]
    flat = road.reshape(-1, *road.shape[n_axes:])
    return np.stack([fn(frf, r, **kw) for r in flat]).reshape(*shape, *fn(frf, flat[0], **kw).shape)


@pytest.mark.parametrize("seed", [8, 9])
def test_many_roads_at_once_equal_each_road_alone_and_the_brute_force_sum(seed):
    rng = np.random.default_rng(seed)
    frf = random_frf(rng, lead=(2,))
    f, v = frf.frequency_hz, frf.speeds_m_s
    band = (rng.uniform(f[2], f[10], v.size), rng.uniform(f[-10], f[-2], v.size))
    w2 = rng.uniform(0.0, 2.0, f.size)
    csd = np.stack([random_csd(rng, 2, v.size, f.size) for _ in range(5)])  # (R, g, g, V, f)
    psd = rng.uniform(0.1, 1.0, (5, v.size, f.size))  # (R, V, f)
    cases = [(csd, 1), (csd[:, :, :, 0], 1), (csd.reshape(5, 1, 2, 2, v.size, f.size), 2),
             (psd, 1), (psd[:, 1], 1), (psd.reshape(1, 5, v.size, f.size), 2)]
    for road, k in cases:
        got = band_rms(frf, road, band, weighting=w2, road_axes=k)
        alone = _each_road(band_rms, frf, road, k, band_hz=band, weighting=w2)
        assert got.shape == (*road.shape[:k], 2, 3, v.size) == alone.shape
        # the same arithmetic, in one matrix product with R·V columns instead of V (BLAS may
        # block it differently: round-off only)
        np.testing.assert_allclose(got, alone, rtol=1e-14, atol=0)
        spectra = output_spectra(frf, road, road_axes=k)
        assert np.array_equal(spectra, _each_road(output_spectra, frf, road, k))  # elementwise: exact
    # against the per-input double sum, integrated independently of the kernel's weights
    for r in range(csd.shape[0]):
        ref = brute_force_psd(frf, csd[r])  # (2, o, V, f)
        for i in range(v.size):
            want = [[trapezoid_on_band(f, w2 * ref[p, o, i], band[0][i], band[1][i]) for o in range(3)]
                    for p in range(2)]
            np.testing.assert_allclose(band_rms(frf, csd, band, weighting=w2, road_axes=1)[r, :, :, i] ** 2,
                                       want, rtol=1e-10)
    for r in range(psd.shape[0]):
        diag = np.zeros((2, 2, v.size, f.size), dtype=complex)
        diag[0, 0] = diag[1, 1] = psd[r]
        np.testing.assert_allclose(band_rms(frf, psd, road_axes=1)[r] ** 2,
                                   np.trapezoid(brute_force_psd(frf, diag), f, axis=-1), rtol=1e-10)


def test_many_roads_on_a_vehicle_model():
    """A built-in car (delayed inputs on two tracks, one speed or several) and the batch's
    case: the PSDs of many segments at one speed, ``(R, f)``."""
    car = builtin_vehicle("fullcar_sedan")
    f = np.geomspace(0.3, 40.0, 800)
    rng = np.random.default_rng(10)
    for v in (np.array([20.0]), np.array([12.0, 27.0, 35.0])):
        frf = car.frf(f, v, ["heave_acceleration", "pitch_acceleration", "roll_acceleration"])
        S = rng.uniform(0.5, 2.0, (7, f.size)) * 1e-6 / (1 + f) ** 2
        got = band_rms(frf, S, (v * 0.02, v * 2.0), road_axes=1)
        assert got.shape == (7, 3, v.size)
        for r in range(S.shape[0]):
            np.testing.assert_allclose(got[r], band_rms(frf, S[r], (v * 0.02, v * 2.0)), rtol=1e-14, atol=0)


def test_bad_road_axes_is_a_parameter_error():
    rng = np.random.default_rng(11)
    frf = random_frf(rng)
    S = np.ones((4, frf.frequency_hz.size))
    for bad in (-1, 2, 1.0, True):
        with pytest.raises(ParameterError, match="road_axes"):
            band_rms(frf, S, road_axes=bad)
    with pytest.raises(ParameterError, match="road_csd"):
        band_rms(frf, S, road_axes=0)  # four rows are not the FRF's three speeds
    with pytest.raises(ParameterError, match="road_csd"):
        output_spectra(frf, np.ones((4, 2, frf.frequency_hz.size)), road_axes=1)  # 2 speeds for 3


def test_a_weighting_per_output_equals_each_output_with_its_own():
    """``weighting`` ``(o, f)``: output ``o`` weighted by its own ``|W_o|²`` (the seat axes of
    a comfort evaluation in one call), as each output alone and as the brute-force sum."""
    rng = np.random.default_rng(12)
    frf = random_frf(rng, lead=(2,))
    f, v = frf.frequency_hz, frf.speeds_m_s
    w2 = rng.uniform(0.0, 2.0, (3, f.size))
    csd = np.stack([random_csd(rng, 2, v.size, f.size) for _ in range(3)])
    psd = rng.uniform(0.1, 1.0, (3, v.size, f.size))
    for road in (csd, psd):
        got = band_rms(frf, road, weighting=w2, road_axes=1)
        for o, name in enumerate(frf.outputs):
            alone = band_rms(frf.select([name]), road, weighting=w2[o], road_axes=1)[..., 0, :]
            np.testing.assert_allclose(got[..., o, :], alone, rtol=1e-13, atol=0)
    ref = brute_force_psd(frf, csd[1])  # (2, o, V, f)
    want = np.trapezoid(w2[None, :, None, :] * ref, f, axis=-1)
    np.testing.assert_allclose(band_rms(frf, csd[1], weighting=w2) ** 2, want, rtol=1e-10)
    with pytest.raises(ParameterError, match="weighting"):
        band_rms(frf, psd, weighting=w2[:2], road_axes=1)


@pytest.mark.parametrize("seed", [0, 1])
def test_prepared_band_rms_is_band_rms_call_after_call(seed):
    """BandRms keeps the pair products and phases between calls: every call (PSDs of one or
    many roads, per-output or common weighting, a cross-spectral matrix) gives band_rms's bits,
    and the RMS against the independent brute-force double sum integrated by trapezoids."""
    from roadvib.response.power import BandRms

    rng = np.random.default_rng(seed)
    frf = random_frf(rng, lead=(2,))
    f, v = frf.frequency_hz, frf.speeds_m_s
    band = (np.maximum(v * 0.05, f[0]), np.minimum(v * 0.8, f[-1]))  # inside the grid
    per_out = rng.uniform(0.1, 2.0, (len(frf.outputs), f.size))
    common = rng.uniform(0.1, 2.0, f.size)
    for weighting in (None, common, per_out):
        prepared = BandRms(frf, band, weighting=weighting)
        for _ in range(2):
            many = rng.uniform(0.0, 1e-3, (5, v.size, f.size))
            got = prepared(many, road_axes=1)
            assert np.array_equal(got, band_rms(frf, many, band, weighting=weighting, road_axes=1))
            one = rng.uniform(0.0, 1e-3, f.size)
            assert np.array_equal(prepared(one), band_rms(frf, one, band, weighting=weighting))
            csd = random_csd(rng, 2, v.size, f.size)
            assert np.array_equal(prepared(csd), band_rms(frf, csd, band, weighting=weighting))
    prepared = BandRms(frf, band)
    S = rng.uniform(0.0, 1e-3, (v.size, f.size))
    ref = brute_force_psd(frf, np.eye(2)[:, :, None, None] * S[None, None])
    for iv in range(v.size):
        want = np.sqrt([[trapezoid_on_band(f, ref[p, o, iv], band[0][iv], band[1][iv])
                         for o in range(len(frf.outputs))] for p in range(2)])
        np.testing.assert_allclose(prepared(S)[..., iv], want, rtol=1e-10)
