"""Plots of chord profilometers: ``|H|`` versus wavelength, reconstructed versus true profile.

matplotlib is imported inside the functions; every function takes ``ax=None`` and
returns the axes.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from roadvib.plot._common import axes_or_new
from roadvib.profile import Profile
from roadvib.profilometer.measurement import ChordDevice
from roadvib.profilometer.reconstruct import Reconstruction

if TYPE_CHECKING:
    from matplotlib.axes import Axes

__all__ = ["plot_reconstruction", "plot_transfer"]


def plot_transfer(
    device: ChordDevice,
    *,
    min_wavelength: float = 0.1,
    max_wavelength: float = 500.0,
    points: int = 4000,
    gain: bool = False,
    ax: Axes | None = None,
) -> Any:
    """``|H|`` (or the gain ``1/|H|`` with ``gain=True``) of ``device`` against wavelength (m,
    log axes), with its zeros marked.

    Returns
    -------
    matplotlib.axes.Axes
    """
    ax = axes_or_new(ax)
    wl = np.geomspace(min_wavelength, max_wavelength, points)
    h = np.abs(device.at_wavelength(wl))
    with np.errstate(divide="ignore"):
        y = 1.0 / h if gain else h
    ax.loglog(wl, y, label=" ".join(f"{a:+g}" for a in device.offsets) + " m")
    for z in device.zeros(min_wavelength, max_wavelength):
        ax.axvline(z, color="0.7", lw=0.6, ls=":")
    ax.set_xlabel("wavelength (m)")
    ax.set_ylabel("gain 1/|H|" if gain else "|H|")
    ax.legend()
    return ax


def plot_reconstruction(
    rec: Reconstruction, true: Profile | None = None, *, track: int | str = 0, ax: Axes | None = None
) -> Any:
    """Reconstructed elevation (mm) against chainage, with the true profile if given and
    the unreliable end zones shaded.

    Returns
    -------
    matplotlib.axes.Axes
    """
    ax = axes_or_new(ax)
    p = rec.profile
    if true is not None:
        ax.plot(true.distance, 1e3 * true.track(track), lw=0.8, color="0.5", label="true")
    ax.plot(p.distance, 1e3 * p.track(track), lw=0.8, label="reconstructed")
    lo, hi = rec.valid_range
    ax.axvspan(p.start, lo, color="0.9")
    ax.axvspan(hi, p.end, color="0.9")
    b = rec.filter.band
    ax.set_title(f"band {b.min_wavelength:g}–{b.max_wavelength:g} m; offset and grade not observable")
    ax.set_xlabel("chainage (m)")
    ax.set_ylabel("elevation (mm)")
    ax.legend()
    return ax
