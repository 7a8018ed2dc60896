"""ISO 2631-1 weightings, weighted RMS and the comfort scale."""

from __future__ import annotations

import math

import numpy as np
import pytest
import scipy.integrate
import scipy.signal

from roadvib.errors import ParameterError
from roadvib.response.comfort import (
    SeatPoint,
    comfort_summary,
    seat_axes,
    spectral_comfort,
    time_comfort,
    vibration_total_value,
    weighted_rms_from_psd,
    weighted_rms_from_time,
    weighting_sos,
)
from roadvib.standards.iso_2631_1 import (
    comfort_class,
    comfort_classes,
    weighting_analog_ba,
    weighting_magnitude,
)
from roadvib.vehicle import load_vehicle

# Nominal one-third-octave centres (Hz) and the exact centres 10^(n/10) the tables refer to.
NOMINAL = [0.5, 0.63, 0.8, 1, 1.25, 1.6, 2, 2.5, 3.15, 4, 5, 6.3, 8, 10, 12.5, 16, 20, 25,
           31.5, 40, 50, 63, 80]
EXACT = 10.0 ** (np.arange(-3, 20) / 10.0)

# ISO 2631-1:1997 Table 3 weighting factors (published values as transcribed in public
# sources: Wk and Wd columns, 0.5–80 Hz). ISO 8041-1:2017 Table B.8 gives Wk(6.31 Hz) = 1.054.
TABLE3_WK = [0.418, 0.459, 0.477, 0.482, 0.484, 0.494, 0.531, 0.631, 0.804, 0.967, 1.039, 1.054,
             1.036, 0.988, 0.902, 0.768, 0.636, 0.513, 0.405, 0.314, 0.246, 0.186, 0.132]
TABLE3_WD = [0.853, 0.944, 0.992, 1.011, 1.008, 0.968, 0.890, 0.776, 0.642, 0.512, 0.409, 0.323,
             0.253, 0.212, 0.161, 0.125, 0.100, 0.0800, 0.0632, 0.0494, 0.0388, 0.0295, 0.0211]


@pytest.mark.parametrize("i", range(len(NOMINAL)))
def test_wk_matches_table3(i: int) -> None:
    assert weighting_magnitude(EXACT[i], "Wk") == pytest.approx(TABLE3_WK[i], rel=0.01, abs=0.002)


@pytest.mark.parametrize("i", [j for j in range(len(NOMINAL)) if NOMINAL[j] != 10])
def test_wd_matches_table3(i: int) -> None:
    assert weighting_magnitude(EXACT[i], "Wd") == pytest.approx(TABLE3_WD[i], rel=0.015, abs=0.001)


def test_wd_10hz_follows_the_definition_not_the_transcribed_0212() -> None:
    # Above f4 = 2 Hz Wd falls as 1/f: from 8 Hz (0.253) the 10 Hz value is ~0.202, not the
    # 0.212 some transcriptions print; the filter definition gives 0.2017.
    w = float(weighting_magnitude(EXACT[13], "Wd"))
    assert w == pytest.approx(0.253 * EXACT[12] / EXACT[13], rel=0.01)


def _closed_form(f: float, f1: float, f2: float, f3: float, f4: float, q4: float,
                 f5: float = math.inf, q5: float = 1, f6: float = math.inf, q6: float = 1) -> float:
    """|W| from the magnitude formulas of ISO 2631-1 Annex A written out independently."""
    hh = 1 / math.sqrt(1 + (f1 / f) ** 4)  # Butterworth 2nd order, Q = 1/√2
    hl = 1 / math.sqrt(1 + (f / f2) ** 4)
    num = 1 + (f / f3) ** 2 if math.isfinite(f3) else 1.0
    ht = math.sqrt(num / ((1 - (f / f4) ** 2) ** 2 + (f / (q4 * f4)) ** 2))
    if math.isfinite(f5):
        hs = math.sqrt(((1 - (f / f5) ** 2) ** 2 + (f / (q5 * f5)) ** 2)
                       / ((1 - (f / f6) ** 2) ** 2 + (f / (q6 * f6)) ** 2)) * (f5 / f6) ** 2
    else:
        hs = 1.0
    return hh * hl * ht * hs


@pytest.mark.parametrize("f", [0.1, 0.4, 1.0, 2.0, 5.0, 12.5, 40.0, 100.0, 300.0])
def test_weightings_match_closed_form_magnitude(f: float) -> None:
    assert weighting_magnitude(f, "Wk") == pytest.approx(
        _closed_form(f, 0.4, 100, 12.5, 12.5, 0.63, 2.37, 0.91, 3.35, 0.91), rel=1e-12)
    assert weighting_magnitude(f, "Wd") == pytest.approx(_closed_form(f, 0.4, 100, 2, 2, 0.63), rel=1e-12)
    assert weighting_magnitude(f, "We") == pytest.approx(_closed_form(f, 0.4, 100, 1, 1, 0.63), rel=1e-12)


def test_we_at_its_transition_is_sqrt2_q4_times_band_limits() -> None:
    # at f = f3 = f4 = 1 Hz: |Ht| = |1 + i| / (1/Q4) = √2·0.63; high pass 1/√(1 + 0.4⁴)
    assert weighting_magnitude(1.0, "We") == pytest.approx(math.sqrt(2) * 0.63 / math.sqrt(1 + 0.4 ** 4), rel=1e-4)


def test_analog_polynomials_agree_with_sections() -> None:
    f = np.geomspace(0.05, 500, 50)
    for name in ("Wk", "Wd", "We", "Wc", "Wj"):
        b, a = weighting_analog_ba(name)
        _, h = scipy.signal.freqs(b, a, worN=2 * np.pi * f)
        np.testing.assert_allclose(np.abs(h), weighting_magnitude(f, name), rtol=1e-9)


def test_digital_filter_matches_analog_in_band() -> None:
    fs = 2000.0
    f = np.array([0.5, 1, 2, 4, 8, 16, 31.5, 63])
    for name in ("Wk", "Wd", "We"):
        _, h = scipy.signal.sosfreqz(weighting_sos(name, fs), worN=f, fs=fs)
        np.testing.assert_allclose(np.abs(h), weighting_magnitude(f, name), rtol=0.01)
    with pytest.raises(ParameterError):
        weighting_sos("Wk", 100.0)


def test_unknown_weighting() -> None:
    with pytest.raises(ParameterError, match="weighting"):
        weighting_magnitude(1.0, "Wz")


def test_weighted_rms_of_sines_time_and_psd() -> None:
    fs, n = 500.0, 2 ** 16
    t = np.arange(n) / fs
    freqs = (1.0, 6.0, 20.0)
    f0 = [round(f * n / fs) * fs / n for f in freqs]  # on FFT bins: no leakage
    amps = (0.3, 0.5, 0.2)
    a = sum(A * np.sin(2 * np.pi * f * t) for A, f in zip(amps, f0, strict=True))
    expected = math.sqrt(sum((A * float(weighting_magnitude(f, "Wk"))) ** 2 / 2
                             for A, f in zip(amps, f0, strict=True)))
    assert weighted_rms_from_time(a, fs, "Wk") == pytest.approx(expected, rel=1e-9)
    assert weighted_rms_from_time(a, fs, "Wk", method="filter") == pytest.approx(expected, rel=0.02)
    # PSD: a band-limited white acceleration G0 (m/s²)²/Hz over 1..20 Hz
    f = np.linspace(0.01, 200, 200001)
    g = np.where((f >= 1) & (f <= 20), 0.01, 0.0)
    ref = math.sqrt(0.01 * scipy.integrate.quad(lambda x: float(weighting_magnitude(x, "Wk")) ** 2, 1, 20,
                                                limit=200)[0])
    assert weighted_rms_from_psd(f, g, "Wk") == pytest.approx(ref, rel=2e-3)


def test_comfort_scale_band_edges() -> None:
    assert comfort_class(0.0) == "not uncomfortable"
    assert comfort_class(0.3149) == "not uncomfortable"
    assert comfort_class(0.315) == "a little uncomfortable"
    assert comfort_classes(0.315) == ["a little uncomfortable"]
    assert comfort_classes(0.55) == ["a little uncomfortable", "fairly uncomfortable"]
    assert comfort_class(0.55) == "a little uncomfortable"  # below √(0.5·0.63) = 0.561
    assert comfort_class(0.57) == "fairly uncomfortable"
    assert comfort_class(math.sqrt(0.5 * 0.63)) == "fairly uncomfortable"  # on the boundary: higher
    assert comfort_class(0.89) == "fairly uncomfortable"
    assert comfort_class(0.90) == "uncomfortable"
    assert comfort_class(1.41) == "uncomfortable"
    assert comfort_class(1.42) == "very uncomfortable"
    assert comfort_classes(2.2) == ["very uncomfortable", "extremely uncomfortable"]
    assert comfort_class(2.2) == "very uncomfortable"
    assert comfort_class(2.24) == "extremely uncomfortable"
    assert comfort_class(10.0) == "extremely uncomfortable"
    assert comfort_classes(1.0) == ["uncomfortable"]  # 0.5–1 excludes 1.0
    with pytest.raises(ParameterError):
        comfort_class(-1.0)
    with pytest.raises(ParameterError):
        comfort_class(float("nan"))


def test_vibration_total_value_and_summary() -> None:
    assert vibration_total_value({"z": 0.3, "ry": 0.5}) == pytest.approx(math.hypot(0.3, 0.4 * 0.5))
    d = comfort_summary({"cg": {"z": 0.4, "ry": 0.2}, "rear": {"z": 0.7}}, method="time",
                        x_m={"cg": 0.0, "rear": -1.0})
    assert d.a_w_m_s2 == 0.4 and d.comfort_class == "a little uncomfortable" and d.point == "cg"
    assert d.at("rear").comfort_class == "fairly uncomfortable" and d.at("rear").x_m == -1.0
    assert d.at("cg").a_w_of("ry") == 0.2 and d.at("cg").weightings == ("Wk", "We")
    assert d.vibration_total_value_m_s2 == pytest.approx(math.hypot(0.4, 0.4 * 0.2))
    j = d.to_dict()
    assert j["a_w_m_s2"] == 0.4 and j["class"] == "a little uncomfortable" and j["point"] == "cg"
    assert j["points"]["rear"]["class"] == "fairly uncomfortable"
    assert j["points"]["cg"]["axes"]["ry"] == {"weighting": "We", "k": 0.4, "a_w": 0.2}
    assert list(j) == ["standard", "method", "point", "a_w_m_s2", "class", "classes",
                       "vibration_total_value_m_s2", "points"]
    assert list(j["points"]["cg"]) == ["x_m", "a_w_m_s2", "class", "classes",
                                       "vibration_total_value_m_s2", "axes"]
    assert j["method"] == "time" and j["standard"] == "ISO 2631-1:1997"
    f = d.to_frame()
    assert f["a_w"].tolist() == [0.4, 0.2, 0.7] and f["point"].tolist() == ["cg", "cg", "rear"]
    with pytest.raises(ParameterError, match="no seat point"):
        d.at("driver")


def test_seat_axes_half_and_quarter() -> None:
    half = load_vehicle("barbosa2012")
    assert seat_axes(half, SeatPoint("d", 0.5)) == {
        "z": {"heave_acceleration": 1.0, "pitch_acceleration": 0.5}, "ry": {"pitch_acceleration": 1.0}}
    quarter = load_vehicle("golden_car")
    assert seat_axes(quarter, SeatPoint("cg")) == {"z": {"heave_acceleration": 1.0}}
    with pytest.raises(ParameterError):
        seat_axes(quarter, SeatPoint("d", 0.5))
    assert SeatPoint.parse("driver=0.3") == SeatPoint("driver", 0.3)
    assert SeatPoint.parse("-1.2").x_m == -1.2
    with pytest.raises(ParameterError):
        SeatPoint.parse("driver=front")


def test_seat_above_front_axle_equals_body_front_output() -> None:
    """Spectral comfort at x = b equals the Wk-weighted body_front_acceleration."""
    car = load_vehicle("barbosa2012")
    V = 25.0
    f = np.linspace(0.05, 100, 8001)
    S = 64e-6 * (f / V / 0.1) ** -2 / V
    b = car.params.cg_to_front_axle_m
    d = spectral_comfort(car, f, V, S, seats=[SeatPoint("front", b)])
    H = car.frf(f, V, ["body_front_acceleration"]).values[0, 0]
    ref = weighted_rms_from_psd(f, np.abs(H) ** 2 * S, "Wk")
    assert d.a_w_m_s2 == pytest.approx(ref, rel=1e-10)


def test_time_comfort_needs_outputs() -> None:
    car = load_vehicle("barbosa2012")
    with pytest.raises(ParameterError, match="pitch_acceleration"):
        time_comfort(car, {"heave_acceleration": np.zeros(10)}, 100.0)
