"""Two-track spectra, isotropic coherence, multi-input response and the coherence CLI."""

import json

import numpy as np
import pytest
import scipy.integrate
import scipy.signal

from roadvib.cli import main
from roadvib.profile import Profile
from roadvib.response.power import band_rms, output_spectra
from roadvib.road.coherence import (
    TwoTrackSpectrum,
    generate_two_track,
    isotropic_coherence,
    two_track_spectrum,
)
from roadvib.standards import iso_8608
from roadvib.vehicle import builtin_vehicle

GD_C = iso_8608.gd_n0_of_class("C")


@pytest.mark.parametrize("w", [2.0, 2.5, 3.0])
@pytest.mark.parametrize("nb", [0.05, 0.3, 1.0])
def test_isotropic_coherence_against_numerical_integral(w, nb):
    """γ(n) = ∫ S2(√(n²+m²)) cos(2π m B) dm / ∫ S2 dm for S2 ∝ |κ|^-(w+1) (B = 1)."""
    n = nb

    def s2(m):
        return (n * n + m * m) ** (-(w + 1) / 2)

    num = scipy.integrate.quad(s2, 0, np.inf, weight="cos", wvar=2 * np.pi)[0]
    den = scipy.integrate.quad(s2, 0, np.inf)[0]
    assert isotropic_coherence(n, 1.0, waviness=w) == pytest.approx(num / den, rel=1e-6)


def test_isotropic_coherence_w2_is_x_k1():
    n = np.array([0.0, 0.01, 0.1, 1.0])
    x = 2 * np.pi * n * 1.5
    import scipy.special

    ref = np.where(x > 0, x * scipy.special.k1(np.where(x > 0, x, 1)), 1.0)
    np.testing.assert_allclose(isotropic_coherence(n, 1.5), ref, rtol=1e-12)


def test_profile_spectrum_matches_scipy_coherence_and_generator_model():
    prof, _ = generate_two_track(2000.0, 0.1, GD_C, track_width_m=1.5, band=(0.02, 5.0), seed=3)
    spec = two_track_spectrum(prof, segment_length_m=100.0)
    _, c_ref = scipy.signal.coherence(prof.track(0), prof.track(1), fs=10.0, nperseg=1000, detrend="linear")
    np.testing.assert_allclose(spec.coherence, c_ref[1:], rtol=1e-9, atol=1e-12)
    # measured coherence follows the isotropic model (averaged over bands)
    iso = isotropic_coherence(spec.n, 1.5) ** 2
    for lo, hi in ((0.03, 0.1), (0.2, 0.4), (1.0, 3.0)):
        sel = (spec.n >= lo) & (spec.n <= hi)
        assert np.mean(spec.coherence[sel]) == pytest.approx(np.mean(iso[sel]), abs=0.12)
    assert spec.segments > 30


def test_cross_spectrum_convention_with_a_shifted_track():
    """Right track = left track 0.8 m behind: the full car on [L, R] equals the full car
    on one track with its right wheels 0.8 m further back."""
    rng = np.random.default_rng(0)
    dx = 0.05
    z = np.cumsum(rng.standard_normal(40016)) * 1e-4
    d = 16  # 0.8 m
    left, right = z[d:], z[:-d]  # right(x) = left(x - 0.8): the same road 0.8 m later
    prof = Profile.from_arrays(np.vstack([left, right]), dx, track_names=("left", "right"))
    spec = two_track_spectrum(prof, segment_length_m=102.4)
    sel = spec.n < 2.0
    np.testing.assert_allclose(np.angle(spec.S[0, 1][sel] * np.exp(-2j * np.pi * spec.n[sel] * 0.8)), 0,
                               atol=0.05)
    car = builtin_vehicle("fullcar_sedan")
    V = 15.0
    f = V * spec.n
    psd = output_spectra(car.frf(f, V, ["roll", "heave"]), spec.S / V)[:, 0]  # S(f) = S(n)/V
    # reference: single track, right wheels delayed by 0.8 m extra
    Y = car.output_receptance(f, ["roll", "heave"])
    x = car.input_offsets_m() + np.array([0, 0.8, 0, 0.8])
    H = np.einsum("kom,km->ok", Y, np.exp(-2j * np.pi * f[:, None] * x[None, :] / V))
    ref = np.abs(H) ** 2 * spec.S[0, 0].real / V
    np.testing.assert_allclose(psd[:, sel], ref[:, sel], rtol=0.05, atol=1e-3 * ref[:, sel].max())


def test_general_sum_equals_weighted_power_and_half_car_special_case():
    n = np.linspace(0.01, 3.0, 300)
    spec = TwoTrackSpectrum.from_iso8608(GD_C, n, track_width_m=1.5)
    car = builtin_vehicle("fullcar_sedan_seat")
    outs = ["heave_acceleration", "roll_acceleration", "seat_acceleration"]
    for V in (10.0, 25.0):
        f = V * n
        frf = car.frf(f, V, outs)
        psd = output_spectra(frf, spec.S / V)[:, 0]
        fast = band_rms(frf, spec.S / V)[:, 0] ** 2
        np.testing.assert_allclose(np.trapezoid(psd, f), fast, rtol=1e-10)
    # a single-track model (half car): only S_ll matters
    half = builtin_vehicle("barbosa2012")
    f = 20.0 * n
    psd = output_spectra(half.frf(f, 20.0, ["heave"]), spec.S / 20.0)[:, 0]
    H = half.frf(f, 20.0, ["heave"]).values[0, 0]
    np.testing.assert_allclose(psd[0], np.abs(H) ** 2 * spec.S[0, 0].real / 20.0, rtol=1e-10)


def test_generator_statistics():
    prof, spec = generate_two_track(1000.0, 0.05, GD_C, coherence=0.5, band=(0.05, 2.0), seed=1)
    assert prof.track_names == ("left", "right")
    var = np.sum(spec.S[0, 0].real) / 1000.0
    assert np.var(prof.track(0)) == pytest.approx(var, rel=1e-9)  # deterministic amplitudes
    r = np.corrcoef(prof.track(0), prof.track(1))[0, 1]
    assert r == pytest.approx(0.5, abs=0.15)
    with pytest.raises(Exception, match="coherence"):
        generate_two_track(100.0, 0.05, GD_C, coherence=1.5, seed=1)


def test_cli_coherence_json_table_and_plot(tmp_path, capsys):
    prof, _ = generate_two_track(600.0, 0.1, GD_C, track_width_m=1.5, band=(0.02, 5.0), seed=2)
    path = tmp_path / "road.csv"
    rows = "\n".join(f"{x:.2f},{a:.6e},{b:.6e}" for x, a, b in zip(prof.distance, prof.track(0), prof.track(1),
                                                                  strict=True))
    path.write_text("distance_m,left_m,right_m\n" + rows + "\n")
    assert main(["coherence", str(path), "--format", "json", "--segment", "60m", "--track-width", "1.5m"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert len(data["coherence"]) == len(data["wavelength_m"]) > 10
    assert data["tracks"] == ["left", "right"]
    png = tmp_path / "coh.png"
    assert main(["coherence", str(path), "--plot", str(png)]) == 0
    assert png.stat().st_size > 1000
    assert "coherence" in capsys.readouterr().out
    assert main(["coherence", str(path), "--tracks", "left"]) == 2
    assert "--tracks" in capsys.readouterr().err
