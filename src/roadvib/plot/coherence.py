"""Plot of the left/right coherence of a two-track profile (matplotlib imported lazily)."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from roadvib.plot._common import axes_or_new
from roadvib.road.coherence import TwoTrackSpectrum

if TYPE_CHECKING:
    from matplotlib.axes import Axes

__all__ = ["plot_coherence"]


def plot_coherence(spectrum: TwoTrackSpectrum, *, ax: Axes | None = None, model: TwoTrackSpectrum | None = None,
                   label: str | None = None) -> Any:
    """Magnitude-squared coherence versus wavelength (log axis, long waves left).

    Parameters
    ----------
    spectrum
        Measured (or model) two-track spectrum.
    ax
        Matplotlib axes (default: a new figure).
    model
        Optional model spectrum drawn as a dashed line (e.g. the isotropic model).
    label
        Legend label of ``spectrum``.

    Returns
    -------
    matplotlib.axes.Axes
    """
    ax = axes_or_new(ax, figsize=(7, 4))
    ax.semilogx(spectrum.wavelength_m, spectrum.coherence, label=label or spectrum.source or "coherence")
    if model is not None:
        ax.semilogx(model.wavelength_m, model.coherence, "--", label=model.source or "model")
    ax.set_xlim(float(np.max(spectrum.wavelength_m)), float(np.min(spectrum.wavelength_m)))
    ax.set_ylim(0.0, 1.05)
    ax.set_xlabel("wavelength, m")
    ax.set_ylabel(f"coherence γ² ({spectrum.track_names[0]}/{spectrum.track_names[1]})")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    return ax
