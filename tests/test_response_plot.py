"""Smoke tests of the response plots (Agg backend)."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")

from roadvib.decisions.locate import locate
from roadvib.plot.response import plot_locate, plot_response_psd, plot_rms_vs_speed
from roadvib.response.spectral import response
from roadvib.road.input_spectrum import RoadSpectrum
from roadvib.vehicle import load_vehicle


def test_plots_return_axes(undulating_road):
    import matplotlib.pyplot as plt

    r = response(load_vehicle("barbosa2012"), RoadSpectrum.iso_class("A"), [20.0, 33.3], outputs=["heave_acceleration", "pitch_acceleration"])
    ax = plot_response_psd(r, speed_index=1, modes=load_vehicle().modes())
    assert ax.get_xscale() == "log"
    assert len(plot_rms_vs_speed(r).lines) == 1
    ax3 = plot_locate(locate(load_vehicle("barbosa2012"), undulating_road(seed=1), 33.3))
    assert ax3.get_xlabel() == "chainage (m)"
    plt.close("all")


def test_response_psd_plot_comfort_band_units_and_resolution():
    import matplotlib.pyplot as plt
    import numpy as np
    import pytest

    from roadvib.errors import ParameterError

    car = load_vehicle()
    r = response(car, RoadSpectrum.iso_class("A"), [33.3], outputs=["heave_acceleration", "pitch_acceleration"])
    ax = plot_response_psd(r, ["heave_acceleration"], modes=car.modes())
    assert ax.get_ylabel() == "Heave acceleration PSD ((m/s²)²/Hz)"
    assert ax.get_xlabel() == "Frequency (Hz)"
    f = ax.lines[0].get_xdata()
    assert f.min() >= 0.5 and f.max() <= 20.0
    # >= 50 points across each body mode's half-power width 2 zeta f
    for m in car.modes()[:2]:
        lo, hi = m.undamped_hz * (1 - m.damping_ratio), m.undamped_hz * (1 + m.damping_ratio)
        assert np.count_nonzero((f >= lo) & (f <= hi)) >= 50
    wide = plot_response_psd(r, ["pitch_acceleration"], f_range=None)
    assert wide.lines[0].get_xdata().max() > 100.0
    with pytest.raises(ParameterError):
        plot_response_psd(r, ["heave_acceleration", "pitch_acceleration"])
    # RMS vs speed: m/s² and rad/s² on two y axes
    ax2 = plot_rms_vs_speed(r, ["heave_acceleration", "pitch_acceleration"])
    axes = ax2.figure.axes
    assert len(axes) == 2 and "(m/s²)" in axes[0].get_ylabel() and "(rad/s²)" in axes[1].get_ylabel()
    plt.close("all")


def test_roundoff_not_drawn():
    import matplotlib.pyplot as plt
    import numpy as np

    from roadvib.plot.response import ROUNDOFF

    r = response(load_vehicle("fullcar_sedan"), RoadSpectrum.iso_class("C"), [25.0], outputs=["roll_acceleration", "heave_acceleration"],
                 coherence="identical")
    ax = plot_response_psd(r, ["roll_acceleration"])
    y = ax.lines[0].get_ydata()
    assert np.all(np.isnan(y) | (y > ROUNDOFF * np.nanmax(np.abs(r.psd[0, 0]))))
    plt.close("all")


def test_critical_speed_figure_marks_every_critical_speed():
    import matplotlib.pyplot as plt
    import numpy as np
    import pytest

    from roadvib.plot.vehicle import plot_critical_speeds
    from roadvib.response.critical import critical_speeds

    car = load_vehicle()
    rng = (20 / 3.6, 140 / 3.6)
    ax = plot_critical_speeds(car, 120 / 3.6, speed_range_m_s=rng)
    pts = next(ln for ln in ax.lines if ln.get_label() == "critical speed")
    want = [c for c in critical_speeds(car, speed_range_m_s=rng) if 0.5 <= c.frequency_hz <= 20]
    np.testing.assert_allclose(sorted(pts.get_xdata()), sorted(c.speed_m_s * 3.6 for c in want))
    design = next(ln for ln in ax.lines if str(ln.get_label()).startswith("design speed"))
    assert design.get_xdata()[0] == pytest.approx(120.0)
    assert ax.get_xlabel() == "Speed (km/h)" and ax.get_ylabel() == "Frequency (Hz)"
    plt.close("all")
