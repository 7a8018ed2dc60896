"""Profilometer plots return their axes (Agg backend)."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")

import numpy as np

from roadvib.plot.measurement import plot_reconstruction, plot_transfer
from roadvib.profile import Profile
from roadvib.profilometer.measurement import ChordDevice, measure
from roadvib.profilometer.reconstruct import reconstruct


def test_plots() -> None:
    import matplotlib.pyplot as plt

    dev = ChordDevice.three_wheel(-0.5, 1.5)
    ax = plot_transfer(dev)
    assert ax.get_xscale() == "log"
    assert len(ax.lines) == 1 + dev.zeros(0.1, 500.0).size  # curve + one marker per zero
    x = np.arange(0, 400, 0.05)
    road = Profile.from_arrays(0.003 * np.sin(2 * np.pi * x / 20), 0.05)
    rec = reconstruct(measure(road, dev), dev, max_wavelength=25.0)
    ax2 = plot_reconstruction(rec, road)
    assert len(ax2.lines) == 2
    plt.close("all")
