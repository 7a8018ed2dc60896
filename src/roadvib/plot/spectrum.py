"""Plots of road spectra (matplotlib imported lazily; every function takes ``ax=None``
and returns the axes)."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from roadvib.plot._common import axes_or_new
from roadvib.road.spectrum import ISO8608Fit, Peak, SpatialSpectrum
from roadvib.standards import iso_8608

if TYPE_CHECKING:
    from matplotlib.axes import Axes

__all__ = ["plot_psd"]


def plot_psd(
    spectrum: SpatialSpectrum,
    *,
    ax: Axes | None = None,
    fits: Mapping[str, ISO8608Fit] | None = None,
    peaks: Mapping[str, Sequence[Peak]] | None = None,
    classes: bool = True,
    bands: int | None = None,
) -> Any:
    """Displacement PSD ``Gd(n)`` (m³) versus spatial frequency (cycles/m), log-log.

    Parameters
    ----------
    spectrum
        Result of :func:`roadvib.road.spectrum.psd`; only its valid band is drawn.
    ax
        Matplotlib axes to draw into (a new figure when ``None``).
    fits
        ISO 8608 fits per track (:func:`roadvib.road.spectrum.classify`): drawn dashed (w = 2).
    peaks
        Signature peaks per track (:func:`roadvib.road.spectrum.peaks`): marked and labelled
        with their wavelength.
    classes
        Draw the ISO 8608 class limits (w = 2) as thin grey lines labelled A–H.
    bands
        Also draw octave (1) or third-octave (3) band averages as steps.

    Returns
    -------
    matplotlib.axes.Axes
    """
    ax = axes_or_new(ax, figsize=(7, 4.5))
    v = spectrum.valid & (spectrum.n > 0)
    n = spectrum.n[v]
    for i, name in enumerate(spectrum.track_names):
        (line,) = ax.loglog(n, spectrum.gd[i][v], lw=1.0, label=name)
        if bands:
            c, gb, _ = spectrum.bands(bands)
            ax.loglog(c, gb[i], "o-", ms=3, lw=0.8, color=line.get_color(), alpha=0.8)
        if fits and name in fits:
            f = fits[name]
            ax.loglog(n, f.trend(n, free=False), "--", lw=1.0, color=line.get_color(),
                      label=f"{name}: ISO 8608 {f.iso_class}, Gd(n0)={f.gd_n0_m3 * 1e6:.3g}e-6 m³")
        for p in (peaks or {}).get(name, ()):
            y = float(np.interp(p.n_cycles_per_m, n, spectrum.gd[i][v]))
            ax.plot([p.n_cycles_per_m], [y], "v", color=line.get_color())
            ax.annotate(f"{p.wavelength_m:.3g} m", (p.n_cycles_per_m, y), textcoords="offset points",
                        xytext=(0, 6), ha="center", fontsize=8)
    if classes:
        lo, hi = n.min(), n.max()
        xx = np.array([lo, hi])
        for letter in iso_8608.CLASSES[:-1]:
            ax.loglog(xx, iso_8608.gd(xx, iso_8608.class_limits(letter)[1]), color="0.8", lw=0.6,
                      zorder=0)
        for letter in iso_8608.CLASSES:
            ax.annotate(letter, (hi, float(iso_8608.gd(hi, iso_8608.gd_n0_of_class(letter)))),
                        fontsize=7, color="0.5", ha="left", va="center", annotation_clip=False)
    ax.set_xlabel("spatial frequency n (cycles/m)")
    ax.set_ylabel("Gd(n) (m³), one-sided")
    ax.set_title(f"Displacement PSD{' – ' + spectrum.name if spectrum.name else ''}")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    return ax
