"""The paper's figures from the API and CLI: their data match independent computations."""

from __future__ import annotations

from pathlib import Path

import matplotlib
import numpy as np
import pytest

matplotlib.use("Agg")

from roadvib import paper_figure
from roadvib.cli import main
from roadvib.errors import ParameterError
from roadvib.plot.paper_figures import paper_figure_data, paper_highway
from roadvib.profile.generate import paper_undulating_road
from roadvib.road import spectrum
from roadvib.vehicle import load_vehicle


def _inertance(f: np.ndarray, v: float) -> tuple[np.ndarray, np.ndarray]:
    """|ω²H| of heave and pitch from the matrices (paper notes: H = Z⁻¹ (Ku + iωCu) [1, e^{−iωT}])."""
    M, C, K, Ku, Cu = load_vehicle("barbosa2012").matrices()
    T = 2.4 / v
    out = []
    for fk in f:
        w = 2 * np.pi * fk
        H = np.linalg.solve(-w**2 * M + 1j * w * C + K, (Ku + 1j * w * Cu) @ np.array([1, np.exp(-1j * w * T)]))
        out.append(w**2 * np.abs(H[2:4]))
    a = np.array(out)
    return a[:, 0], a[:, 1]


@pytest.mark.parametrize("number, v", [(5, 7.1), (7, 33.3)])
def test_frf_figures(number: int, v: float) -> None:
    d = paper_figure_data(number)
    f = d["frequency_hz"][::50]
    heave, pitch = _inertance(f, v)
    np.testing.assert_allclose(d["heave_inertance"][::50], heave, rtol=1e-9)
    np.testing.assert_allclose(d["pitch_inertance"][::50], pitch, rtol=1e-9)
    np.testing.assert_allclose(d["bounce_filter"][::50], np.abs(np.cos(np.pi * f * 2.4 / v)), atol=1e-12)


def test_road_figures() -> None:
    d13 = paper_figure_data(13)
    road = paper_highway()
    assert d13["distance_m"][-1] == pytest.approx(2000.0)
    z = road.elevation[0]
    x = road.distance
    np.testing.assert_allclose(d13["elevation_m"], z - np.polyval(np.polyfit(x, z, 1), x), atol=1e-12)
    d15 = paper_figure_data(15)
    assert d15["detail_band_m"] == (20.0, 60.0) and d15["detail_m"].shape == d15["distance_m"].shape
    # the detail view keeps a 34 m wave and removes 300 m and 2 m ones (checked on a sum of sines)
    from roadvib.plot.profile import band_passed
    from roadvib.profile import Profile

    x = np.arange(0, 600.0, 0.05)
    keep = 0.004 * np.sin(2 * np.pi * x / 34.0)
    mixed = Profile.from_arrays(keep + 0.05 * np.sin(2 * np.pi * x / 300.0) + 0.002 * np.sin(2 * np.pi * x / 2.0), 0.05)
    mid = (x > 100) & (x < 500)
    np.testing.assert_allclose(band_passed(mixed, (20.0, 60.0))[0][mid], keep[mid], atol=0.05 * 0.004 + 2e-4)


@pytest.mark.parametrize("number, wave", [(17, 0.85), (19, 34.0)])
def test_psd_figures_show_the_signature(number: int, wave: float) -> None:
    d = paper_figure_data(number)
    road = paper_highway() if number == 17 else paper_undulating_road(seed=2012)
    sp = spectrum.psd(road, longest_wavelength=100.0, shortest_wavelength=0.5)
    ok = sp.valid & (sp.n > 0)
    np.testing.assert_allclose(d["gd_m3"], sp.gd[0][ok])
    assert d["iso_class"] == "A"
    assert d["peaks"] and d["peaks"][0].wavelength_m == pytest.approx(wave, rel=0.06)


def test_response_figure_is_h2_times_road_psd() -> None:
    d = paper_figure_data(23)
    v = 120 / 3.6
    f = d["frequency_hz"]
    assert f.min() >= 0.5 and f.max() <= 20.0
    road = paper_undulating_road(seed=2012)
    n, g = spectrum.record_psd(road.elevation[0], road.dx)
    idx = np.arange(0, f.size, 97)
    heave, pitch = _inertance(f[idx], v)
    s = np.interp(f[idx] / v, n, g) / v  # the record PSD, interpolated linearly in n
    np.testing.assert_allclose(d["heave_acceleration_psd"][idx], heave**2 * s, rtol=1e-6)
    np.testing.assert_allclose(d["pitch_acceleration_psd"][idx], pitch**2 * s, rtol=1e-6)


def test_api_and_cli_draw(tmp_path: Path) -> None:
    fig = paper_figure(5)
    assert fig.roadvib_data["number"] == 5 and len(fig.axes) == 4
    assert "(m/s²)/m" in fig.axes[0].get_ylabel()
    with pytest.raises(ParameterError):
        paper_figure(6)
    out = tmp_path / "fig23.png"
    assert main(["figure", "paper-23", "-o", str(out)]) == 0
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert main(["figure", "paper-6", "-o", str(out)]) == 2
